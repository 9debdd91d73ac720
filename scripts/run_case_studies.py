#!/usr/bin/env python3
"""Run the paper's case studies with and without the safety controller.

Case A: planar 2-link arm + disk human (about 60 s); case B: Fanuc M16iB + 10-capsule human on
the ellipse walk (about 30 s). Writes out/case_a.csv, out/case_b.csv (the runs with the
controller), out/case_*_bypass.csv, the figures out/case_*.png and out/case_*_snapshots.png,
and out/summary.md; prints the summary table.

Each case also runs with every safety method of the controller (`--methods` picks some,
`--no-methods` none) at the FMU's own sample time: summary.md gets a table with a row per case
and method, and out/case_*_methods.png overlays the distance of every method's run.

`--dt 0.001 0.01` adds runs with the controller at those sample times (the communication step
is the controller's `dt`, so both change together); they appear in the table beside the runs at
the FMU's own sample time, which alone get CSVs and figures.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

from corobot import (  # noqa: E402
    campaign_methods,
    campaign_runs,
    cases,
    enumerations,
    plots,
    safety_metrics,
)
from corobot.geometry import load_robot  # noqa: E402

#: Columns of the FMI 3.0 agreement table.
FMI3_COLUMNS = cases.columns(
    "{}",
    case="case",
    dt_ms="dt (ms)",
    steps="steps",
    max_difference="max abs difference",
    wall_s="wall (s)",
)


def fmi3_row(case, fmu3_dir, duration, dt, fmi2_result) -> dict:
    """The safe run of `case` at `dt` from the FMI 3.0 FMUs against its FMI 2.0 run: the
    largest absolute difference over every recorded signal."""
    parameters = {cases.CONTROLLER: {"dt": dt}}
    t0 = time.perf_counter()
    result = cases.run_case(case, fmu3_dir, duration=duration, parameters=parameters)
    wall = time.perf_counter() - t0
    if set(result.signals) != set(fmi2_result.signals):
        raise RuntimeError(f"case {case.key}: the FMI 3.0 run records other signals")
    worst = max(
        float(np.max(np.abs(result.signals[n].astype(float) - s.astype(float))))
        for n, s in fmi2_result.signals.items()
    )
    print(f"  FMI 3.0 at {1e3 * dt:g} ms: max difference {worst:g} ({wall:.1f} s wall)", flush=True)
    return {
        "case": case.key,
        "dt_ms": f"{1e3 * dt:g}",
        "steps": len(result.time),
        "max_difference": f"{worst:.3g}",
        "wall_s": f"{wall:.1f}",
    }


def run_row(case, fmu_dir, bypass: bool, duration, dt=None, method=None):
    """One run of a case and its summary row (the case metrics, the independent safety metrics
    and the method's); `dt` (s) overrides the controller's sample time and with it the step,
    `method` (a code of the controller's `method`) the safety method."""
    controller = {"dt": dt} if dt is not None else {}
    if method is not None:
        controller[campaign_methods.METHOD_PARAMETER] = method
    parameters = {cases.CONTROLLER: controller} if controller else None
    t0 = time.perf_counter()
    result = cases.run_case(case, fmu_dir, bypass=bypass, duration=duration, parameters=parameters)
    wall = time.perf_counter() - t0
    robot = load_robot(fmu_dir / f"SafetyController_{case.robot}.fmu")
    method_type = result.enumeration("SafetyController", campaign_methods.METHOD_PARAMETER)
    chosen = method_type(int(result.parameter("SafetyController", "method"))).name
    row = {
        "case": case.key,
        "mode": "without (bypass)" if bypass else "with safety controller",
        "method": "-" if bypass else chosen,
        "dt_ms": 1e3 * float(result.parameter("SafetyController", "dt")),
        **cases.metrics(result),
        **safety_metrics.run_safety_metrics(result, robot),
        **campaign_runs.method_metrics(result),
    }
    label = "bypass" if bypass else f"safe, {chosen}"
    print(
        f"  {label:16s} at {row['dt_ms']:g} ms: {len(result.time)} steps in {wall:.1f} s wall",
        flush=True,
    )
    return result, row


METHOD_COLUMNS = [
    *cases.columns("", case="case", method="method"),
    *cases.columns("{:.3f}", min_d="min d (m)"),
    *cases.columns("{:.2f}", dmin="dmin (m)"),
    *cases.columns(
        "{}",
        steps_below_dmin="steps d < dmin",
        steps_robot_caused="robot-caused steps",
        joint_limit_excursions="joint-limit excursions",
    ),
    *cases.columns("{:.1%}", share_active="share active", share_stopped="share stopped"),
    *cases.columns("{:.2f}", stop_resume_s="stop to resume, longest (s)"),
    *cases.columns("{}", goals_reached="goals reached"),
    *cases.columns(
        "{:.4f}",
        rms_tracking_far="RMS tracking error, human far (m)",
        rms_tracking="RMS tracking error, whole run (m)",
    ),
    *cases.columns("{:.1f}", safety_us_mean="safety step mean (µs)"),
]


def method_rows(case, fmu_dir, duration, names, default: tuple) -> tuple[dict, list[dict]]:
    """The case with each named method at the FMU's own sample time: the runs and the rows by
    name. `default` (run, row) is the run with the FMU's own method, used again for it."""
    codes = campaign_methods.method_codes(names, [case.key], fmu_dir)
    default_code = int(default[0].parameter("SafetyController", "method"))
    runs, rows = {}, []
    for name, code in codes.items():
        if code == default_code:
            runs[name], row = default
        else:
            runs[name], row = run_row(case, fmu_dir, False, duration, method=code)
        rows.append(row)
    return runs, rows


def every_method(fmu_dir: Path, case_keys: list[str]) -> list[str]:
    """The items of the controller's `Method`, in code order."""
    fmu = fmu_dir / f"SafetyController_{cases.CASES[case_keys[0]].robot}.fmu"
    return [m.name for m in enumerations.of_variable(fmu, campaign_methods.METHOD_PARAMETER)]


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
    parser.add_argument(
        "--methods",
        metavar="NAME,NAME,...",
        help="safety methods to compare (default: every item of the controller's Method)",
    )
    parser.add_argument(
        "--fmu3-dir",
        type=Path,
        default=None,
        help="also run each case's safe runs from the FMI 3.0 FMUs in this directory and "
        "report their largest difference from the FMI 2.0 runs",
    )
    parser.add_argument("--no-methods", action="store_true", help="no comparison of methods")
    parser.add_argument("--no-plots", action="store_true", help="skip the figures")
    args = parser.parse_args(argv)
    names = []
    if not args.no_methods:
        try:
            names = (
                campaign_methods.parse_methods(args.methods)
                if args.methods is not None
                else every_method(args.fmu_dir, args.cases)
            )
            campaign_methods.method_codes(names, args.cases, args.fmu_dir)
        except (campaign_methods.MethodsError, enumerations.EnumerationError) as e:
            parser.error(str(e))

    args.out.mkdir(parents=True, exist_ok=True)
    rows, by_method, fmi3 = [], [], []
    for key in args.cases:
        case = cases.CASES[key]
        print(f"{case.title}: {case.ssd.name}, FMUs from {args.fmu_dir}", flush=True)
        runs, own = {}, {}
        for mode, bypass in (("safe", False), ("bypass", True)):
            runs[mode], own[mode] = run_row(case, args.fmu_dir, bypass, args.duration)
            rows.append(own[mode])
        if names:
            method_runs, ours = method_rows(
                case, args.fmu_dir, args.duration, names, (runs["safe"], own["safe"])
            )
            by_method += ours
        own_dt = float(runs["safe"].parameter("SafetyController", "dt"))
        safe_runs = {own_dt: runs["safe"]}
        for dt in sorted(args.dt, reverse=True):
            if abs(dt - own_dt) > 1e-12:
                safe_runs[dt], row = run_row(case, args.fmu_dir, False, args.duration, dt)
                rows.append(row)
        if args.fmu3_dir is not None:
            fmi3 += [
                fmi3_row(case, args.fmu3_dir, args.duration, dt, result)
                for dt, result in safe_runs.items()
            ]
        stem = f"case_{key.lower()}"
        runs["safe"].write_csv(args.out / f"{stem}.csv")
        runs["bypass"].write_csv(args.out / f"{stem}_bypass.csv")
        if names and not args.no_plots:
            plots.methods_figure(
                f"{case.title}: every safety method on the same run",
                method_runs,
                runs["bypass"],
                args.out / f"{stem}_methods.png",
            )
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
    methods_part = ""
    if by_method:
        methods_table = cases.format_table(by_method, METHOD_COLUMNS)
        methods_part = (
            "\n## Methods compared\n\nEach case at the FMU's own sample time with every "
            "safety method of the controller (`method`); the rows of the FMU's own method are "
            "the runs above. Share stopped: steps with status no_feasible or invalid_input (the "
            "controller brakes); stop to resume: the longest time from a stop's first step to "
            "the status back at pass-through or modified (a stop the run ends in counts to the "
            "end). The RMS tracking error over the whole run is the task's loss while the "
            "method holds the robot back; the figures case_*_methods.png overlay the distance "
            "of every method's run.\n\n" + methods_table + "\n"
        )
    fmi3_part = ""
    if fmi3:
        fmi3_part = (
            "\n## FMI 3.0\n\nThe safe runs again from the FMI 3.0 FMUs (arrays, `humans` = 1), "
            "through the same master and system description: the largest difference of any "
            "recorded signal from the FMI 2.0 run.\n\n"
            + cases.format_table(fmi3, FMI3_COLUMNS)
            + "\n"
        )
    (args.out / "summary.md").write_text(
        "# Case studies\n\n" + table + notes + methods_part + fmi3_part
    )
    print()
    print(table)
    if by_method:
        print()
        print(methods_table)
    print(f"\nwrote {args.out}/summary.md, CSVs and figures")
    return 0


if __name__ == "__main__":
    sys.exit(main())
