"""One falsification run: a pure function of its task (robot, family, sample time, a point of
[0, 1]^k). The worker builds the family's motion, writes the replay CSV itself into a
temporary folder, runs the robot's case study with the Human FMU replaying it and the
controller's `dt` (= the communication step) set, and returns the robustness of every
specification (`stl.py`) with where `no_approach` is least robust.
"""

from __future__ import annotations

import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

from . import cases, cluster, families, stl
from .campaign_runs import controller_robot

#: The case study each robot runs in.
CASE_OF = {"planar2": "A", "m16ib": "B"}
#: Item of the Human FMU's `Scenario` enumeration that replays a CSV.
REPLAY = "replay"


@dataclass(frozen=True)
class Task:
    """One simulation of the falsifier."""

    robot: str
    family: str
    dt: float
    u: tuple[float, ...]
    #: "cma" or "random", and the evaluation's index within its search.
    method: str = "random"
    index: int = 0


def simulate(robot: str, dt: float, replay: Path, duration: float, fmu_dir, bypass=False):
    """The robot's case study with the human replaying `replay`, at controller `dt` (with
    `bypass`, the controller is evaluated but out of the loop)."""
    case = cases.CASES[CASE_OF[robot]]
    parameters = {
        cases.HUMAN: {"scenario": REPLAY, "replay_file": str(replay)},
        cases.CONTROLLER: {"dt": dt},
    }
    return cases.run_case(
        case,
        fmu_dir,
        bypass=bypass,
        duration=duration,
        parameters=parameters,
        system=cases.case_system(case),
    )


def run_task(task: Task, fmu_dir, keep_signals: bool = False, bypass: bool = False) -> dict:
    """Simulate one task; its robustness values and the worst `no_approach` sample (and the
    `stl.Signals` under "signals" when `keep_signals`; `bypass` for tests)."""
    start = time.perf_counter()
    arena = families.arena(task.robot, str(fmu_dir))
    params, samples = families.trajectory(task.family, arena, task.u)
    duration = float(samples[0][-1])
    with tempfile.TemporaryDirectory(prefix="corobot_replay_") as folder:
        replay = families.write_replay(Path(folder) / "replay.csv", samples)
        result = simulate(task.robot, task.dt, replay, duration, fmu_dir, bypass)
    signals = stl.signals(result, controller_robot(str(fmu_dir), task.robot))
    out = {
        "robot": task.robot,
        "family": task.family,
        "dt": task.dt,
        "method": task.method,
        "index": task.index,
        "u": list(task.u),
        "params": params,
        "duration": duration,
        **stl.robustness(signals, stl.A_BRAKE_M_S2[task.robot]),
        "worst": stl.worst_no_approach(signals),
        "wall_s": time.perf_counter() - start,
    }
    if keep_signals:
        out["signals"] = signals
    return out


def run_shipped(task: Task, archive_name: str) -> dict:
    """On a worker: one run with the FMUs shipped by `cluster` (see `cluster.run_tasks`)."""
    return run_task(task, cluster.shipped_fmu_dir(archive_name))
