"""Helpers of the FMU tests: instances with a capturing logger, named value access, and
deterministic input sequences (a robot swaying near home, a body10 human walking in)."""

from __future__ import annotations

import math

import numpy as np

from conftest import REPO_ROOT, fmu_path
from corobot import enumerations
from corobot.cosim import Instance
from corobot.geometry import body10_capsules, load_robot

#: The safety methods of the controllers (the `method` parameter), in the order of their codes:
#: the items of the committed model description's Method type, so that a new method joins
#: every test parametrized over them.
METHODS = [
    item.name
    for item in enumerations.enumeration(
        REPO_ROOT / "modelDescription" / "SafetyController_m16ib.xml", "Method"
    )
]
#: The controller FMUs with one human (both robots).
CONTROLLERS = ["SafetyController_m16ib", "SafetyController_planar2"]


def instance(
    name: str,
    parameters: dict | None = None,
    instance_name: str | None = None,
    initialize: bool = True,
) -> Instance:
    """An instance of a packaged FMU (logging on), initialized with `parameters` unless told not."""
    inst = Instance(instance_name or name, fmu_path(name), logging_on=True)
    if initialize:
        inst.initialize(0.0, parameters or {})
    return inst


def names_of(inst: Instance, causality: str, type_: str = "Real") -> list[str]:
    """Variable names of one causality and type, in modelDescription order."""
    return [v.name for v in inst.md.modelVariables if v.causality == causality and v.type == type_]


def set_reals(inst: Instance, values: dict[str, float]) -> None:
    """fmi2SetReal by name."""
    vs = [inst.variable(n) for n in values]
    inst.fmu.setReal([v.valueReference for v in vs], [float(x) for x in values.values()])


def get_outputs(inst: Instance) -> np.ndarray:
    """Every output (Real, Integer, Boolean) as one float array, modelDescription order."""
    inst.read_outputs()
    return np.concatenate(
        [inst.output_values[t].astype(float) for t in ("Real", "Integer", "Boolean")]
    )


def walking_human(x: float, speed: float = 1.0, y: float = 0.0) -> dict[str, float]:
    """Inputs human[i].a/b/va/vb of the reference body10 human standing at planar offset (x, y),
    walking along -x at `speed` (m/s)."""
    values = {}
    for i, cap in enumerate(body10_capsules((x, y)), start=1):
        for k in range(3):
            values[f"human[{i}].a[{k + 1}]"] = cap.a[k]
            values[f"human[{i}].b[{k + 1}]"] = cap.b[k]
            values[f"human[{i}].va[{k + 1}]"] = -speed if k == 0 else 0.0
            values[f"human[{i}].vb[{k + 1}]"] = -speed if k == 0 else 0.0
    return values


def approaching_disk(robot, gap: float, speed: float, capsule: int = 1) -> dict[str, float]:
    """Inputs human[capsule].a/b/va/vb of a disk human (a point, as Human_disk gives) `gap` m
    beyond the arm's tip at home, on the horizontal line from the base through the tip, walking
    towards the tip at `speed` (m/s)."""
    tip = robot.frames(robot.home)[-1][1]
    out = tip - robot.base
    out[2] = 0.0
    out /= np.linalg.norm(out)
    p = tip + gap * out
    values = {}
    for k in range(3):
        for end, vel in (("a", "va"), ("b", "vb")):
            values[f"human[{capsule}].{end}[{k + 1}]"] = p[k]
            values[f"human[{capsule}].{vel}[{k + 1}]"] = -speed * out[k]
    return values


def controller_inputs(robot, step: int, h: float) -> dict[str, float]:
    """Deterministic inputs of SafetyController_m16ib at `step`: the robot sways about home, a
    human walks in along -x from 3 m at 1 m/s, the baseline pushes joint 2."""
    t = step * h
    values = {}
    for j in range(robot.n):
        values[f"q[{j + 1}]"] = robot.home[j] + 0.1 * math.sin(0.7 * t + j)
        values[f"dq[{j + 1}]"] = 0.07 * math.cos(0.7 * t + j)
        values[f"u_ref[{j + 1}]"] = 1.5 if j == 1 else 0.2 * math.sin(t + j)
    values.update(walking_human(3.0 - t))
    return values


def generic_inputs(inst: Instance, step: int) -> dict[str, float]:
    """Deterministic smooth Real inputs for any FMU (for state round trips). A goal-seeking
    baseline is told every other step that the arm stands on its current goal, so it walks
    through its goal sequence (state worth restoring)."""
    values = {
        name: 0.3 * math.sin(0.05 * step + 0.7 * i)
        for i, name in enumerate(names_of(inst, "input"))
    }
    if "goal[1]" in inst.variables and step % 2 == 1:
        for name in list(values):
            if name.startswith("q["):
                values[name] = inst.get("goal" + name[1:])
            elif name.startswith("dq["):
                values[name] = 0.0
    return values


def m16ib_robot():
    """Robot description shipped in SafetyController_m16ib.fmu."""
    return load_robot(fmu_path("SafetyController_m16ib"))
