"""Child process of test_state.py: run an FMU N steps and save its serialized state, or restore
a serialized state and continue N steps saving the outputs.

    python state_child.py save    FMU_NAME STEPS STATE_FILE
    python state_child.py restore FMU_NAME FIRST_STEP STEPS STATE_FILE OUTPUTS.npy
"""

import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

from helpers import instance  # noqa: E402
from state_run import PARAMETERS, step_outputs  # noqa: E402


def main(argv):
    mode, name = argv[0], argv[1]
    inst = instance(name, PARAMETERS.get(name))
    try:
        if mode == "save":
            steps, state_file = int(argv[2]), Path(argv[3])
            step_outputs(inst, name, 0, steps)
            state = inst.fmu.getFMUstate()
            state_file.write_bytes(inst.fmu.serializeFMUstate(state))
            inst.fmu.freeFMUstate(state)
        else:
            first, steps, state_file, out = int(argv[2]), int(argv[3]), Path(argv[4]), Path(argv[5])
            state = inst.fmu.deSerializeFMUstate(state_file.read_bytes())
            inst.fmu.setFMUstate(state)
            inst.fmu.freeFMUstate(state)
            np.save(out, step_outputs(inst, name, first, steps))
    finally:
        inst.free()


if __name__ == "__main__":
    main(sys.argv[1:])
