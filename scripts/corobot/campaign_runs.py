"""One run of the validation campaign: a pure function of its task.

A task names the case, the seed of the Human FMU's random-goal scenario, whether the safety
controller is bypassed, the simulated time and the parameters of the configuration under test.
`run_task` loads its own FMU instances from an FMU directory and returns the run's metrics, so
the same task gives the same numbers on any worker (the safety-step times aside, which are
measured wall times).
"""

from __future__ import annotations

import functools
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from . import cases, geometry, safety_metrics, scene
from .cosim import CoSimResult

#: Item of the Human FMU's `Scenario` enumeration the campaign runs.
RANDOM_GOALS = "random_goals"

#: A step counts as the robot closing in when its own motion over the sample, the human held
#: where it was, shrinks the distance by more than this (m).
CLOSING_TOLERANCE_M = 1e-3

#: Prefix of the CSV columns holding a component's scalar parameters as read after initialization.
PARAMETER_PREFIXES = {cases.CONTROLLER: "controller.", cases.HUMAN: "human."}


@dataclass(frozen=True)
class Task:
    """One run of the campaign."""

    case: str
    seed: int
    bypass: bool
    #: Simulated time (s).
    duration: float
    #: Parameter values of the configuration, by component name (cases.CONTROLLER, cases.HUMAN).
    parameters: dict[str, dict] = field(default_factory=dict)
    #: Label of the configuration, e.g. "gamma=0.1, dmin=0.2" ("default" without a sweep).
    configuration: str = "default"
    #: In a campaign of several methods (`--methods`): the safety method's name, "" for the
    #: bypass runs (no method acts); its code is among the controller's parameters. None: a
    #: campaign without `--methods`, the FMU's own method.
    method: str | None = None

    @property
    def mode(self) -> str:
        """ "bypass" without the safety controller in the loop, else "safe"."""
        return "bypass" if self.bypass else "safe"


def robot_closing_steps(result: CoSimResult, robot: geometry.Robot, dmin: float) -> int:
    """Steps below `dmin` in which the robot's own motion brings it closer to the human.

    Separates what the controller could have prevented from the human walking into the arm:
    for each step k with d < dmin, the distance of the robot at k + 1 to the human as it stood
    at k, against the distance at k."""
    d = result.role("SafetyController", "d")
    count = 0
    for k in np.flatnonzero(d[:-1] < dmin):
        human = scene.human_capsules(result, k)
        now = geometry.min_capsule_distance(scene.robot_capsules(result, robot, k), human)[0]
        moved = geometry.min_capsule_distance(scene.robot_capsules(result, robot, k + 1), human)[0]
        count += moved < now - CLOSING_TOLERANCE_M
    return int(count)


@functools.cache
def controller_robot(fmu_dir: str, robot: str) -> geometry.Robot:
    """The robot description shipped in a SafetyController FMU (read once per process)."""
    return geometry.load_robot(Path(fmu_dir) / f"SafetyController_{robot}.fmu")


def task_parameters(task: Task) -> dict[str, dict]:
    """Parameters of the run by component: the configuration's, the scenario and the seed."""
    parameters = {name: dict(values) for name, values in task.parameters.items()}
    parameters.setdefault(cases.HUMAN, {}).update(scenario=RANDOM_GOALS, seed=task.seed)
    return parameters


def scalar_parameters(result: CoSimResult) -> dict[str, object]:
    """The controller's and the human's non-indexed parameters as the instances read them back."""
    out = {}
    for component, prefix in PARAMETER_PREFIXES.items():
        for name, value in result.parameter_values[component].items():
            if "[" not in name:
                out[prefix + name] = value
    return out


def method_metrics(result: CoSimResult) -> dict:
    """What a comparison of methods adds to a run's metrics: the share of steps stopped
    (braking: no_feasible or invalid_input), the longest time from a stop back to pass-through
    or modified (s; None without a stop), and the RMS tracking error over every step (m; None
    without the signal), the task's loss while the method holds the robot back."""
    status = result.role("SafetyController", "status")
    codes = result.enumeration("SafetyController", "status")
    stopped = (codes.no_feasible, codes.invalid_input)
    step = float(result.time[1] - result.time[0])
    resume = safety_metrics.stop_resume_times(
        status, step, stopped, (codes.pass_through, codes.modified)
    )
    tracking = None
    if result.has("Baseline", "tracking_error"):
        tracking = float(np.sqrt(np.mean(result.role("Baseline", "tracking_error") ** 2)))
    return {
        "share_stopped": float(np.mean(np.isin(status, stopped))),
        "stop_resume_s": max(resume) if resume else None,
        "rms_tracking": tracking,
    }


def run_task(task: Task, fmu_dir: str | Path) -> dict:
    """Run one seeded scenario; returns its metrics, its parameters and the per-step safety
    times (µs)."""
    case = cases.CASES[task.case]
    # The system from its generator, equal to the committed .ssd (a test keeps them so): a
    # worker needs no file but the FMUs.
    result = cases.run_case(
        case,
        fmu_dir,
        bypass=task.bypass,
        duration=task.duration,
        parameters=task_parameters(task),
        system=cases.case_system(case),
    )
    m = cases.metrics(result)
    robot = controller_robot(str(fmu_dir), case.robot)
    m.update(
        case=task.case,
        configuration=task.configuration,
        seed=task.seed,
        mode=task.mode,
        safety_us=result.safety_step_ns / 1e3,
        steps_robot_closing=robot_closing_steps(result, robot, m["dmin"]),
        **safety_metrics.run_safety_metrics(result, robot),
        **scalar_parameters(result),
    )
    if task.method is not None:
        m.update(method=task.method, **method_metrics(result))
    return m
