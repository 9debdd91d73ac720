"""Child process of test_state.py: run an FMU N steps and save its serialized state, or restore
a serialized state and continue N steps saving the outputs; once per safety method given.

    python state_child.py save    FMU_NAME STEPS DIR [METHOD...]
    python state_child.py restore FMU_NAME FIRST_STEP STEPS DIR [METHOD...]

Each METHOD (a controller's safety method, set before initialization) runs on its own instance;
none: one instance with the default parameters. The state of a run is DIR/<METHOD>.bin (or
DIR/default.bin), the outputs after restoring it DIR/<METHOD>.npy.
"""

import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

from helpers import instance  # noqa: E402
from state_run import parameters, step_outputs  # noqa: E402


def main(argv):
    mode, name = argv[0], argv[1]
    if mode == "save":
        steps, folder, methods = int(argv[2]), Path(argv[3]), argv[4:]
    else:
        first, steps, folder, methods = int(argv[2]), int(argv[3]), Path(argv[4]), argv[5:]
    for method in methods or [None]:
        stem = folder / (method or "default")
        inst = instance(name, parameters(name, method))
        try:
            if mode == "save":
                step_outputs(inst, name, 0, steps)
                state = inst.fmu.getFMUstate()
                stem.with_suffix(".bin").write_bytes(inst.fmu.serializeFMUstate(state))
                inst.fmu.freeFMUstate(state)
            else:
                state = inst.fmu.deSerializeFMUstate(stem.with_suffix(".bin").read_bytes())
                inst.fmu.setFMUstate(state)
                inst.fmu.freeFMUstate(state)
                np.save(stem.with_suffix(".npy"), step_outputs(inst, name, first, steps))
        finally:
            inst.free()


if __name__ == "__main__":
    main(sys.argv[1:])
