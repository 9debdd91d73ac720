"""Validation campaign: N seeded random human scenarios per case, with and without the safety
controller, for every configuration of a parameter grid, on a Dask cluster.

Each run uses the Human FMU's random-goal scenario with `seed` = base seed + run index. By
default the runs go to an embedded cluster of `--jobs` worker processes; `--scheduler ADDRESS`
sends them to an existing cluster (`dask scheduler`, `dask worker ADDRESS`), which needs no
copy of the project: the client ships the package and the FMUs. `--sweep NAME=V1,V2,...`
(repeatable) runs the full grid of the named SafetyController or Human parameters. Writes
`campaign.md` (a table per case and configuration), `campaign.csv` (one row per run, with every
parameter of the run) and the figures `campaign_min_d.png`, `campaign_tradeoff.png`.

`--methods ssa,ssa_paper,cbf,ssm,pfm` compares safety methods instead: every listed method on
the same seeds (and sweep), the bypass once per seed, into `campaign_methods.md` (a table per
case, a row per method), `campaign.csv` (with a `method` column) and `campaign_methods.png`
(safety against productivity); see `campaign_methods`.

    python -m corobot.campaign --cases A B --n 200 --seed 0 --duration 20
    python -m corobot.campaign --cases A B --n 10 --methods ssa,ssa_paper,cbf,ssm,pfm \\
        --out out/methods
    python -m corobot.campaign --cases A --n 20 --sweep gamma=0.1,1 --sweep eta=0.05,0.2 \\
        --scheduler tcp://scheduler-host:8786 --out out/sweep
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

from . import (
    campaign_methods,
    campaign_plots,
    campaign_report,
    cases,
    cluster,
    enumerations,
    sweep,
)
from .campaign_runs import RANDOM_GOALS, Task
from .progress import Progress

#: FMU files of a case (robot and human named by the case).
CASE_FMUS = ("SafetyController_{robot}", "ArmPlant_{robot}", "Baseline_{robot}", "Human_{human}")


def case_fmus(case_keys: list[str], fmu_dir: Path) -> list[Path]:
    """The FMU files the cases run; a missing one is an error saying how to make it."""
    paths = []
    for key in case_keys:
        case = cases.CASES[key]
        for pattern in CASE_FMUS:
            path = Path(fmu_dir) / (pattern.format(robot=case.robot, human=case.human) + ".fmu")
            if not path.is_file():
                raise FileNotFoundError(
                    f"{path} not found: build and package the FMUs first "
                    "(cargo build --release && cargo run --release --bin package_fmus)"
                )
            paths.append(path)
    return sorted(set(paths))


def make_tasks(
    case_keys: list[str],
    n: int,
    seed: int,
    duration: float | None,
    configurations: list[sweep.Configuration],
    fmu_dir: Path,
    methods: dict[str, int] | None = None,
) -> list[Task]:
    """Every run: configurations x cases x seeds x (with, without the safety controller); with
    `methods` (name: code of the controller's `method`), with each method, then without."""
    tasks = []
    for configuration in configurations:
        for key in case_keys:
            case = cases.CASES[key]
            parameters = sweep.resolve(
                configuration,
                Path(fmu_dir) / f"SafetyController_{case.robot}.fmu",
                Path(fmu_dir) / f"Human_{case.human}.fmu",
            )
            run_time = duration if duration is not None else case.duration
            label = configuration.label
            if methods is None:
                tasks += [
                    Task(key, seed + i, bypass, run_time, parameters, label)
                    for i in range(n)
                    for bypass in (False, True)
                ]
                continue
            for i in range(n):
                tasks += [
                    Task(key, seed + i, False, run_time, with_method(parameters, code), label, name)
                    for name, code in methods.items()
                ]
                tasks.append(Task(key, seed + i, True, run_time, parameters, label, ""))
    return tasks


def with_method(parameters: dict[str, dict], code: int) -> dict[str, dict]:
    """`parameters` (by component) with the controller's `method` set to `code`."""
    controller = {**parameters.get(cases.CONTROLLER, {}), campaign_methods.METHOD_PARAMETER: code}
    return {**parameters, cases.CONTROLLER: controller}


def random_goals_code(case_keys: list[str], fmu_dir: Path) -> int:
    """The code of the random-goal scenario, from the cases' Human FMUs (which must agree)."""
    humans = {Path(fmu_dir) / f"Human_{cases.CASES[k].human}.fmu" for k in case_keys}
    codes = {enumerations.of_variable(h, "scenario")[RANDOM_GOALS].value for h in humans}
    if len(codes) != 1:
        raise enumerations.EnumerationError(f"the Human FMUs disagree on {RANDOM_GOALS}: {codes}")
    return codes.pop()


def run_campaign(
    case_keys: list[str],
    n: int,
    seed: int,
    duration: float | None,
    fmu_dir: Path,
    jobs: int = 2,
    scheduler: str | None = None,
    axes: list[sweep.SweepAxis] | None = None,
    progress: bool = True,
    methods: list[str] | None = None,
) -> tuple[list[dict], dict]:
    """All runs of the campaign in task order, and a summary (runs, wall time, workers);
    `methods` (names of the controller's `Method` items) compares them on the same runs."""
    codes = None
    if methods is not None:
        if any(axis.name == campaign_methods.METHOD_PARAMETER for axis in axes or []):
            raise campaign_methods.MethodsError(
                "--methods and --sweep method both choose the method: give one of them"
            )
        codes = campaign_methods.method_codes(methods, case_keys, fmu_dir)
    tasks = make_tasks(case_keys, n, seed, duration, sweep.grid(axes or []), fmu_dir, codes)
    report = Progress(len(tasks)) if progress else None
    start = time.monotonic()
    with cluster.connect(scheduler, jobs) as client:
        worker_count = len(cluster.workers(client))
        results, lost = cluster.run_tasks(client, tasks, case_fmus(case_keys, fmu_dir), report)
    wall_s = time.monotonic() - start
    summary = {
        "runs": len(results),
        "wall_s": wall_s,
        "workers": worker_count,
        "workers_lost": lost,
    }
    return results, summary


def summary_line(summary: dict, where: str) -> str:
    """ "campaign: 80 runs in 27.5 s (2.9 runs/s) on 2 workers (embedded cluster)"."""
    line = (
        f"campaign: {summary['runs']} runs in {summary['wall_s']:.1f} s "
        f"({summary['runs'] / max(summary['wall_s'], 1e-9):.1f} runs/s) "
        f"on {summary['workers']} workers ({where})"
    )
    if summary["workers_lost"]:
        line += f"; {summary['workers_lost']} worker(s) lost, their runs were run again"
    return line


def parser() -> argparse.ArgumentParser:
    """The command line of the campaign."""
    p = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    p.add_argument("--cases", nargs="+", default=["A", "B"], choices=sorted(cases.CASES))
    p.add_argument("--n", type=int, default=200, help="scenarios per case and configuration")
    p.add_argument("--jobs", type=int, default=2, help="worker processes of the embedded cluster")
    p.add_argument("--scheduler", help="address of an existing Dask scheduler (tcp://host:port)")
    p.add_argument("--seed", type=int, default=0, help="seed of the first scenario")
    p.add_argument("--duration", type=float, default=None, help="simulated time per run, s")
    p.add_argument("--fmu-dir", type=Path, default=cases.DEFAULT_FMU_DIR)
    p.add_argument("--out", type=Path, default=cases.REPO_ROOT / "out")
    p.add_argument(
        "--sweep",
        action="append",
        default=[],
        metavar="NAME=V1,V2,...",
        help="sweep a SafetyController or Human parameter (repeatable: the full grid runs)",
    )
    p.add_argument(
        "--methods",
        metavar="NAME,NAME,...",
        help="compare these safety methods (items of the controller's Method, e.g. "
        "ssa,ssa_paper,cbf,ssm,pfm) on the same seeds: campaign_methods.md, .png",
    )
    p.add_argument("--no-progress", action="store_true")
    p.add_argument("--no-plots", action="store_true", help="skip the figures")
    return p


def main(argv=None) -> int:
    """Run the campaign of the command line; print the Markdown report and the summary."""
    p = parser()
    args = p.parse_args(argv)
    try:
        axes = [sweep.parse_axis(text) for text in args.sweep]
        methods = None if args.methods is None else campaign_methods.parse_methods(args.methods)
        code = random_goals_code(args.cases, args.fmu_dir)
        results, summary = run_campaign(
            args.cases,
            args.n,
            args.seed,
            args.duration,
            args.fmu_dir,
            args.jobs,
            args.scheduler,
            axes,
            not args.no_progress,
            methods,
        )
    except (
        sweep.SweepError,
        campaign_methods.MethodsError,
        enumerations.EnumerationError,
        FileNotFoundError,
    ) as e:
        p.error(str(e))
    report = campaign_report if args.methods is None else campaign_methods
    plots = campaign_plots if args.methods is None else campaign_methods
    md, path = report.write_reports(results, args.out, args.n, args.seed, code)
    written = [md, path]
    if not args.no_plots:
        written += plots.write_figures(results, args.out)
    print(md.read_text())
    where = f"scheduler {args.scheduler}" if args.scheduler else "embedded cluster"
    print(summary_line(summary, where))
    print("wrote " + ", ".join(str(w) for w in written))
    return 0


if __name__ == "__main__":
    sys.exit(main())
