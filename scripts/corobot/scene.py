"""Robot and human capsules of a recorded run at one step, for plots and campaign metrics."""

from __future__ import annotations

import numpy as np

from .cosim import CoSimResult
from .geometry import Capsule, Robot


def human_capsules(result: CoSimResult, step: int) -> list[Capsule]:
    """Human capsules at `step` from the recorded human outputs and the controller's radii."""
    caps = []
    i = 1
    while result.has("Human", f"human[{i}].a[1]"):
        a = np.array([result.role("Human", f"human[{i}].a[{k}]")[step] for k in (1, 2, 3)])
        b = np.array([result.role("Human", f"human[{i}].b[{k}]")[step] for k in (1, 2, 3)])
        caps.append(
            Capsule(a, b, float(result.parameter("SafetyController", f"human[{i}].radius")))
        )
        i += 1
    return caps


def robot_capsules(result: CoSimResult, robot: Robot, step: int) -> list[Capsule]:
    """Robot capsules at `step` from the recorded plant joint angles."""
    q = [result.role("ArmPlant", f"q[{j}]")[step] for j in range(1, robot.n + 1)]
    return robot.capsules_world(q)
