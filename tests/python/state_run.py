"""The deterministic stepping shared by test_state.py and its child processes."""

import numpy as np

from helpers import controller_inputs, generic_inputs, get_outputs, m16ib_robot, set_reals

H = 0.05  # s, the 20 Hz of both case studies
#: Parameters that give each FMU internal state worth restoring.
PARAMETERS = {
    # Enumeration items by name (the instance maps them to codes through the declared types).
    "SafetyController_m16ib": {"velocity_source": "estimated"},  # the predictor keeps history
    "Human_body10": {"scenario": "random_goals", "seed": 5},  # random goals: generator state
    "Human_disk": {"scenario": "random_goals", "seed": 9},
}


def parameters(name: str, method: str | None = None) -> dict:
    """The PARAMETERS of `name`, with the controller's safety `method` when given."""
    return {**PARAMETERS.get(name, {}), **({"method": method} if method else {})}


def step_outputs(inst, name: str, first: int, steps: int) -> np.ndarray:
    """Steps `first`..`first + steps - 1`: set inputs, record every output, fmi2DoStep."""
    robot = m16ib_robot() if name == "SafetyController_m16ib" else None
    rows = []
    for k in range(first, first + steps):
        values = controller_inputs(robot, k, H) if robot is not None else generic_inputs(inst, k)
        if values:
            set_reals(inst, values)
        rows.append(get_outputs(inst))
        inst.fmu.doStep(k * H, H)
    return np.array(rows)
