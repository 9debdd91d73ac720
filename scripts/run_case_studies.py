#!/usr/bin/env python3
"""Run the paper's case studies with and without the safety controller.

Case A: planar 2-link arm + disk human (about 60 s); case B: Fanuc M16iB + 10-capsule human on
the ellipse walk (about 30 s). Writes out/case_a.csv, out/case_b.csv (the runs with the
controller), out/case_*_bypass.csv, the figures out/case_*.png and out/case_*_snapshots.png,
and out/summary.md; prints the summary table.

`--dt 0.001 0.01` adds runs with the controller at those sample times (the communication step
is the controller's `dt`, so both change together); they appear in the table beside the runs at
the FMU's own sample time, which alone get CSVs and figures.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from corobot import cases, plots, safety_metrics  # noqa: E402
from corobot.geometry import load_robot  # noqa: E402


def run_row(case, fmu_dir, bypass: bool, duration, dt=None):
    """One run of a case and its summary row (the case metrics and the independent safety
    metrics); `dt` (s) overrides the controller's sample time and with it the step."""
    parameters = {cases.CONTROLLER: {"dt": dt}} if dt is not None else None
    t0 = time.perf_counter()
    result = cases.run_case(case, fmu_dir, bypass=bypass, duration=duration, parameters=parameters)
    wall = time.perf_counter() - t0
    robot = load_robot(fmu_dir / f"SafetyController_{case.robot}.fmu")
    row = {
        "case": case.key,
        "mode": "without (bypass)" if bypass else "with safety controller",
        "dt_ms": 1e3 * float(result.parameter("SafetyController", "dt")),
        **cases.metrics(result),
        **safety_metrics.run_safety_metrics(result, robot),
    }
    label = "bypass" if bypass else "safe"
    print(
        f"  {label:6s} at {row['dt_ms']:g} ms: {len(result.time)} steps in {wall:.1f} s wall",
        flush=True,
    )
    return result, row


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument(
        "--cases",
        nargs="+",
        default=["A", "B"],
        choices=sorted(cases.CASES),
        help="which cases to run",
    )
    parser.add_argument(
        "--fmu-dir",
        type=Path,
        default=cases.DEFAULT_FMU_DIR,
        help="directory with the packaged FMUs (default: target/fmu)",
    )
    parser.add_argument(
        "--out", type=Path, default=cases.REPO_ROOT / "out", help="output directory (default: out/)"
    )
    parser.add_argument(
        "--duration",
        type=float,
        default=None,
        help="simulated time per run, s (default: per case, 60 s for A, 30 s for B)",
    )
    parser.add_argument(
        "--dt",
        type=float,
        nargs="+",
        default=[],
        metavar="S",
        help="also run the controller at these sample times, s (communication step = dt)",
    )
    parser.add_argument("--no-plots", action="store_true", help="skip the figures")
    args = parser.parse_args(argv)

    args.out.mkdir(parents=True, exist_ok=True)
    rows = []
    for key in args.cases:
        case = cases.CASES[key]
        print(f"{case.title}: {case.ssd.name}, FMUs from {args.fmu_dir}", flush=True)
        runs = {}
        for mode, bypass in (("safe", False), ("bypass", True)):
            runs[mode], row = run_row(case, args.fmu_dir, bypass, args.duration)
            rows.append(row)
        own_dt = float(runs["safe"].parameter("SafetyController", "dt"))
        for dt in sorted(args.dt, reverse=True):
            if abs(dt - own_dt) > 1e-12:
                rows.append(run_row(case, args.fmu_dir, False, args.duration, dt)[1])
        stem = f"case_{key.lower()}"
        runs["safe"].write_csv(args.out / f"{stem}.csv")
        runs["bypass"].write_csv(args.out / f"{stem}_bypass.csv")
        if not args.no_plots:
            plots.case_figure(case.title, runs["safe"], runs["bypass"], args.out / f"{stem}.png")
            robot = load_robot(args.fmu_dir / f"SafetyController_{case.robot}.fmu")
            steps = plots.snapshot_steps(runs["safe"])
            plots.snapshot_figure(
                f"{case.title}: snapshots (with safety controller)",
                runs["safe"],
                robot,
                steps,
                args.out / f"{stem}_snapshots.png",
            )
            steps_b = plots.snapshot_steps(runs["bypass"])[-1:]
            plots.snapshot_figure(
                f"{case.title}: closest approach without the safety controller",
                runs["bypass"],
                robot,
                steps_b,
                args.out / f"{stem}_bypass_snapshot.png",
            )
    table = cases.format_table(rows, cases.SUMMARY_COLUMNS)
    notes = (
        "\n\nsteps d < dmin counts steps whose minimum capsule distance is below the controller's "
        "`dmin` parameter. Goals reached = goal switches of the baseline. The RMS tracking "
        f"error is over steps where d stayed above {cases.FAR_DISTANCE_M} m with the controller "
        f"passive for the previous {cases.FAR_SETTLE_S} s. The safety step time is the wall time "
        "of the controller's fmi2Set* + fmi2Get* calls through fmpy/ctypes per step. "
        "dt is the controller's sample time and the communication step. min d (independent) and "
        "robot-caused steps are computed from the recorded plant and human signals "
        "(scripts/corobot/geometry.py), not from the controller's d: robot-caused steps are steps "
        "below dmin in which the robot's own motion closed a pair faster than "
        f"{safety_metrics.CLOSING_SPEED_M_S} m/s, "
        "the first step of each entry excepted; joint-limit excursions count steps with a joint "
        "beyond its position limit.\n"
    )
    (args.out / "summary.md").write_text("# Case studies\n\n" + table + notes)
    print()
    print(table)
    print(f"\nwrote {args.out}/summary.md, CSVs and figures")
    return 0


if __name__ == "__main__":
    sys.exit(main())
