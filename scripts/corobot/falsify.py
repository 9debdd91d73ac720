"""Falsifier of the safety controller: minimise the `no_approach` robustness (stl.py) over the
parameters of human motion families (families.py) with CMA-ES, against uniform random search
at the same budget, per robot, family and sample time; on a Dask cluster like the campaign.

Every search runs side by side with the others: CMA-ES asks one generation at a time, random
search a batch at a time, and their simulations share the workers. A search's points depend
only on its seed (derived from `--seed` and its names), and a simulation only on its point,
so the same seed gives the same table whatever the workers and the order of the results.

    python falsify.py --budget 500 --robots m16ib planar2 --dt 0.05 0.01
    python falsify.py --budget 8 --robots planar2 --families walk --dt 0.05 --out /tmp/f
"""

from __future__ import annotations

import argparse
import sys
import time
import uuid
from pathlib import Path

from . import cases, cluster, falsify_report, families, search
from .campaign import case_fmus
from .falsify_runs import CASE_OF, Task, run_shipped
from .progress import Progress

DEFAULT_OUT = cases.REPO_ROOT / "out" / "falsify"


def make_searches(robots, families_, dts, budget: int, seed: int, fmu_dir) -> dict:
    """Every search by (method, robot, family, dt)."""
    out = {}
    for robot in robots:
        arena = families.arena(robot, str(fmu_dir))
        for family in families_:
            dim = len(families.FAMILIES[family].params(arena))
            for dt in dts:
                for method, kind in search.SEARCHES.items():
                    key = (method, robot, family, dt)
                    out[key] = kind(dim, budget, search.stable_seed(seed, *key[1:], method))
    return out


def ship(client, fmu_dir: Path, robots) -> str:
    """Upload the package and the robots' FMUs to the cluster; the FMU archive's name."""
    paths = case_fmus([CASE_OF[r] for r in robots], fmu_dir)
    return cluster.ship(client, paths).name


class Driver:
    """Keeps every search's current batch on the cluster and tells it when it is complete."""

    def __init__(self, client, searches: dict, archive: str, report=None):
        self.client, self.searches, self.archive = client, searches, archive
        self.report = report
        self.token = uuid.uuid4().hex[:8]
        self.results: list[dict] = []
        self.batches: dict = {}

    def submit(self, key) -> list:
        """Submit the next batch of search `key`; its futures (none when it is done)."""
        s = self.searches[key]
        if s.done:
            return []
        method, robot, family, dt = key
        points = s.ask()
        first = s.asked - len(points)
        tasks = [
            Task(robot, family, dt, tuple(float(x) for x in p), method, first + i)
            for i, p in enumerate(points)
        ]
        keys = [f"falsify-{self.token}-{method}-{robot}-{family}-{dt}-{t.index}" for t in tasks]
        futures = self.client.map(
            run_shipped, tasks, archive_name=self.archive, key=keys, pure=False
        )
        self.batches[key] = (points, futures, [None] * len(futures))
        return futures

    def run(self) -> list[dict]:
        """Run every search to its budget; every simulation's result."""
        from distributed import as_completed

        owner = {}
        pending = as_completed()
        for key in self.searches:
            for i, f in enumerate(self.submit(key)):
                owner[f.key] = (key, i)
                pending.add(f)
        for future in pending:
            key, i = owner.pop(future.key)
            points, futures, values = self.batches[key]
            values[i] = future.result()
            future.release()
            self.results.append(values[i])
            if self.report is not None:
                self.report(len(self.results))
            if all(v is not None for v in values):
                self.searches[key].tell(points, [v["no_approach"] for v in values])
                for j, f in enumerate(self.submit(key)):
                    owner[f.key] = (key, j)
                    pending.add(f)
        return self.results


def run_falsifier(args) -> tuple[list[dict], dict, dict]:
    """Every simulation, the searches and a summary (wall time, workers)."""
    searches = make_searches(
        args.robots, args.families, args.dt, args.budget, args.seed, args.fmu_dir
    )
    total = sum(s.budget for s in searches.values())
    report = None if args.no_progress else Progress(total, label="falsify")
    start = time.monotonic()
    with cluster.connect(args.scheduler, args.jobs) as client:
        workers = len(cluster.workers(client))
        archive = ship(client, args.fmu_dir, args.robots)
        results = Driver(client, searches, archive, report).run()
    summary = {"runs": len(results), "wall_s": time.monotonic() - start, "workers": workers}
    return results, searches, summary


def parser() -> argparse.ArgumentParser:
    """The command line of the falsifier."""
    p = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    p.add_argument(
        "--budget", type=int, default=500, help="simulations per method, family, robot, dt"
    )
    p.add_argument("--robots", nargs="+", default=["m16ib", "planar2"], choices=sorted(CASE_OF))
    p.add_argument("--dt", nargs="+", type=float, default=[0.05, 0.01], help="controller dt, s")
    p.add_argument(
        "--families", nargs="+", default=list(families.FAMILIES), choices=list(families.FAMILIES)
    )
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--jobs", type=int, default=2, help="worker processes of the embedded cluster")
    p.add_argument("--scheduler", help="address of an existing Dask scheduler (tcp://host:port)")
    p.add_argument("--fmu-dir", type=Path, default=cases.DEFAULT_FMU_DIR)
    p.add_argument("--out", type=Path, default=DEFAULT_OUT)
    p.add_argument("--no-progress", action="store_true")
    return p


def main(argv=None) -> int:
    """Run the falsifier of the command line; print the table and what it wrote."""
    p = parser()
    args = p.parse_args(argv)
    if args.budget < 1:
        p.error("--budget must be at least 1")
    try:
        results, searches, summary = run_falsifier(args)
    except FileNotFoundError as e:
        p.error(str(e))
    written = falsify_report.write_all(results, searches, args)
    print((args.out / "falsify.md").read_text())
    print(
        f"falsify: {summary['runs']} simulations in {summary['wall_s']:.1f} s on "
        f"{summary['workers']} workers"
    )
    print("wrote " + ", ".join(str(w) for w in written))
    return 0


if __name__ == "__main__":
    sys.exit(main())
