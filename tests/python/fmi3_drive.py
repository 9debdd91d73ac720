"""Drive an FMI 3.0 safety controller through fmpy with seeded random inputs and print, as
JSON, every step's inputs and outputs: the record another importer replays to compare with
(tests/fmi3_import.rs, through the `fmi` crate).

Usage: fmi3_drive.py FMU HUMANS STEPS SEED
"""

from __future__ import annotations

import json
import sys

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi3 import FMU3Slave

#: Outputs recorded (Float64 arrays and scalars, then the Int64 status).
FLOAT_OUTPUTS = ("u", "phi", "d", "d_dot")
#: Communication step (s), the controllers' default dt.
STEP = 0.05


def main(fmu: str, humans: int, steps: int, seed: int) -> None:
    md = read_model_description(fmu)
    by_name = {v.name: v for v in md.modelVariables}
    n = int(by_name["q"].dimensions[0].start)
    capsules = humans * int(by_name["human_a"].dimensions[1].start)
    slave = FMU3Slave(
        guid=md.guid,
        unzipDirectory=extract(fmu),
        modelIdentifier=md.coSimulation.modelIdentifier,
        instanceName="drive",
    )
    slave.instantiate()
    slave.enterConfigurationMode()
    slave.setUInt64([by_name["humans"].valueReference], [humans])
    slave.exitConfigurationMode()
    slave.enterInitializationMode(startTime=0.0)
    slave.exitInitializationMode()
    rng = np.random.default_rng(seed)
    record = []
    for k in range(steps):
        centre = rng.uniform(-1.5, 1.5, size=(capsules, 3)) + [0.0, 0.0, 1.0]
        inputs = {
            "q": rng.uniform(-1.0, 1.0, n).tolist(),
            "dq": rng.uniform(-0.5, 0.5, n).tolist(),
            "u_ref": rng.uniform(-2.0, 2.0, n).tolist(),
            "human_a": (centre - [0.0, 0.0, 0.3]).ravel().tolist(),
            "human_b": (centre + [0.0, 0.0, 0.3]).ravel().tolist(),
            "human_va": rng.uniform(-1.0, 1.0, 3 * capsules).tolist(),
            "human_vb": rng.uniform(-1.0, 1.0, 3 * capsules).tolist(),
        }
        for name, values in inputs.items():
            slave.setFloat64([by_name[name].valueReference], values)
        outputs = {
            name: slave.getFloat64([by_name[name].valueReference], nValues=len_of(name, n))
            for name in FLOAT_OUTPUTS
        }
        outputs["status"] = slave.getInt64([by_name["status"].valueReference])
        record.append({"inputs": inputs, "outputs": outputs})
        slave.doStep(k * STEP, STEP)
    slave.terminate()
    slave.freeInstance()
    json.dump({"humans": humans, "step": STEP, "steps": record}, sys.stdout)


def len_of(name: str, n: int) -> int:
    """How many values an output array has."""
    return n if name == "u" else 1


if __name__ == "__main__":
    fmu_arg, humans_arg, steps_arg, seed_arg = sys.argv[1:5]
    main(fmu_arg, int(humans_arg), int(steps_arg), int(seed_arg))
