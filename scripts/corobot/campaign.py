"""Validation campaign: N seeded random human scenarios per case, with and without the safety
controller, run in parallel worker processes.

Each run uses the Human FMU's scenario 3 (random goals) with `seed` = base seed + run index.
Each worker process loads its own FMU instances. Writes a Markdown table per case
(`campaign.md`) and one CSV row per run (`campaign.csv`).

    python -m corobot.campaign --cases A B --n 200 --jobs 2 --seed 0 --duration 20
"""

from __future__ import annotations

import argparse
import csv
import functools
import multiprocessing as mp
import sys
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from . import cases, geometry, plots
from .cosim import CoSimResult

RANDOM_GOALS_SCENARIO = 3

#: A step counts as the robot closing in when its own motion over the sample, the human held
#: where it was, shrinks the distance by more than this (m).
CLOSING_TOLERANCE_M = 1e-3


def robot_closing_steps(result: CoSimResult, robot: geometry.Robot, dmin: float) -> int:
    """Steps below `dmin` in which the robot's own motion brings it closer to the human.

    Separates what the controller could have prevented from the human walking into the arm:
    for each step k with d < dmin, the distance of the robot at k + 1 to the human as it stood
    at k, against the distance at k."""
    d = result.role("SafetyController", "d")
    count = 0
    for k in np.flatnonzero(d[:-1] < dmin):
        human = plots.human_capsules(result, k)
        now = geometry.min_capsule_distance(plots.robot_capsules(result, robot, k), human)[0]
        moved = geometry.min_capsule_distance(plots.robot_capsules(result, robot, k + 1), human)[0]
        count += moved < now - CLOSING_TOLERANCE_M
    return int(count)


@functools.lru_cache(maxsize=None)
def controller_robot(fmu_dir: str, robot: str) -> geometry.Robot:
    """The robot description shipped in a SafetyController FMU (read once per process)."""
    return geometry.load_robot(Path(fmu_dir) / f"SafetyController_{robot}.fmu")


@dataclass(frozen=True)
class Task:
    """One run of the campaign."""

    case: str
    seed: int
    bypass: bool
    duration: float
    fmu_dir: str


def run_task(task: Task) -> dict:
    """Run one seeded scenario; returns its metrics and the per-step safety times (µs)."""
    case = cases.CASES[task.case]
    result = cases.run_case(case, task.fmu_dir, bypass=task.bypass, duration=task.duration,
                            parameters={cases.HUMAN: {"scenario": RANDOM_GOALS_SCENARIO, "seed": task.seed}})
    m = cases.metrics(result)
    robot = controller_robot(task.fmu_dir, case.robot)
    m.update(case=task.case, seed=task.seed, mode="bypass" if task.bypass else "safe",
             safety_us=result.safety_step_ns / 1e3,
             steps_robot_closing=robot_closing_steps(result, robot, m["dmin"]))
    return m


def run_campaign(case_keys, n: int, seed: int, duration: float | None, jobs: int, fmu_dir, progress: bool = True) -> list[dict]:
    """All runs of the campaign (safe and bypass for every seed and case), in `jobs` processes."""
    tasks = [Task(k, seed + i, bypass, duration if duration is not None else cases.CASES[k].duration, str(fmu_dir))
             for k in case_keys for i in range(n) for bypass in (False, True)]
    from tqdm import tqdm

    bar = tqdm(total=len(tasks), desc="campaign", unit="run", disable=not progress, file=sys.stderr)
    results = []
    try:
        if jobs <= 1:
            for t in tasks:
                results.append(run_task(t))
                bar.update()
        else:
            # spawn: every worker is a fresh interpreter that loads its own FMU instances. A
            # process pool executor (unlike multiprocessing.Pool) fails with BrokenProcessPool
            # instead of hanging when a worker dies.
            with ProcessPoolExecutor(max_workers=jobs, mp_context=mp.get_context("spawn")) as pool:
                for future in as_completed([pool.submit(run_task, t) for t in tasks]):
                    results.append(future.result())
                    bar.update()
    finally:
        bar.close()
    results.sort(key=lambda r: (r["case"], r["mode"], r["seed"]))
    return results


def aggregate(results: list[dict]) -> list[dict]:
    """One row per (case, mode): distances over runs, violations, activity, efficiency, timing."""
    rows = []
    for key in sorted({r["case"] for r in results}):
        for mode in ("safe", "bypass"):
            rs = [r for r in results if r["case"] == key and r["mode"] == mode]
            if not rs:
                continue
            min_d = np.array([r["min_d"] for r in rs])
            below = np.array([r["steps_below_dmin"] for r in rs])
            us = np.concatenate([r["safety_us"] for r in rs])
            goals = [r["goals_reached"] for r in rs if r["goals_reached"] is not None]
            track = [r["rms_tracking_far"] for r in rs if r["rms_tracking_far"] is not None and np.isfinite(r["rms_tracking_far"])]
            rows.append({
                "case": key,
                "mode": "with safety controller" if mode == "safe" else "without (bypass)",
                "runs": len(rs),
                "min_d_min": float(min_d.min()),
                "min_d_median": float(np.median(min_d)),
                "runs_below": int(np.count_nonzero(below)),
                "steps_below": int(below.sum()),
                "steps_closing": int(sum(r["steps_robot_closing"] for r in rs)),
                "steps": int(sum(r["steps"] for r in rs)),
                "share_active": float(np.mean([r["share_active"] for r in rs])),
                "goals_median": float(np.median(goals)) if goals else None,
                "track_median": float(np.median(track)) if track else None,
                "us_median": float(np.median(us)),
                "us_p99": float(np.percentile(us, 99)),
            })
    return rows


COLUMNS = [
    ("mode", "mode", ""),
    ("runs", "runs", "{}"),
    ("min_d_min", "min d, worst run (m)", "{:.3f}"),
    ("min_d_median", "min d, median run (m)", "{:.3f}"),
    ("runs_below", "runs with d < dmin", "{}"),
    ("steps_below", "steps with d < dmin", "{}"),
    ("steps_closing", "of those, robot closing in", "{}"),
    ("steps", "steps", "{}"),
    ("share_active", "share of steps active", "{:.1%}"),
    ("goals_median", "goals reached (median)", "{:.1f}"),
    ("track_median", "RMS tracking error, human far (median, m)", "{:.4f}"),
    ("us_median", "safety step median (µs)", "{:.1f}"),
    ("us_p99", "safety step p99 (µs)", "{:.1f}"),
]


def write_reports(results: list[dict], out_dir: Path, n: int, seed: int) -> tuple[Path, Path]:
    """campaign.md (a table per case) and campaign.csv (one row per run)."""
    out_dir.mkdir(parents=True, exist_ok=True)
    rows = aggregate(results)
    parts = ["# Validation campaign", "",
             f"{n} random-goal human scenarios per case (Human scenario {RANDOM_GOALS_SCENARIO}, seeds {seed}..{seed + n - 1}), "
             "each run with and without the safety controller. \"Robot closing in\": steps below dmin in which the robot's own "
             f"motion over the sample (the human held where it stood) shrank the distance by more than {CLOSING_TOLERANCE_M * 1e3:g} mm; "
             "in the other steps below dmin the human walked into the arm.", ""]
    for key in sorted({r["case"] for r in rows}):
        case = cases.CASES[key]
        parts += [f"## Case {key}: {case.robot} with the {case.human} human on random goals", "", cases.format_table([r for r in rows if r["case"] == key], COLUMNS), ""]
    md = out_dir / "campaign.md"
    md.write_text("\n".join(parts))
    fields = ["case", "mode", "seed", "dmin", "min_d", "steps", "steps_below_dmin", "steps_robot_closing", "share_active", "share_modified",
              "goals_reached", "rms_tracking_far", "safety_us_mean", "safety_us_median", "safety_us_p99", "safety_us_max"]
    path = out_dir / "campaign.csv"
    with path.open("w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=fields, extrasaction="ignore")
        w.writeheader()
        w.writerows(results)
    return md, path


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--cases", nargs="+", default=["A", "B"], choices=sorted(cases.CASES))
    parser.add_argument("--n", type=int, default=200, help="scenarios per case")
    parser.add_argument("--jobs", type=int, default=2, help="worker processes")
    parser.add_argument("--seed", type=int, default=0, help="seed of the first scenario")
    parser.add_argument("--duration", type=float, default=None, help="simulated time per run, s (default: the case's)")
    parser.add_argument("--fmu-dir", type=Path, default=cases.DEFAULT_FMU_DIR)
    parser.add_argument("--out", type=Path, default=cases.REPO_ROOT / "out")
    parser.add_argument("--no-progress", action="store_true")
    args = parser.parse_args(argv)
    results = run_campaign(args.cases, args.n, args.seed, args.duration, args.jobs, args.fmu_dir, not args.no_progress)
    md, path = write_reports(results, args.out, args.n, args.seed)
    print(md.read_text())
    print(f"wrote {md} and {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
