"""The falsifier's outputs: the table per robot, family and sample time (`falsify.md`,
`falsify.csv`), every simulation (`runs.csv`), every violating scenario as a replay CSV with a
JSON sidecar (`violations/`), the best-so-far robustness over the budget
(`falsify_best_so_far.png`) and the worst scenario of each robot over time
(`falsify_worst_<robot>.png`)."""

from __future__ import annotations

import csv
import json
from pathlib import Path

import numpy as np

from . import cases, falsify_runs, families, search, stl

#: Status names of the SafetyController's `status` enumeration (DESIGN.md).
STATUS = {0: "pass_through", 1: "modified", 2: "relaxed", 3: "no_feasible", 4: "invalid_input"}

TABLE_COLUMNS = [
    *cases.columns("", robot="robot"),
    *cases.columns("{:g}", dt_ms="dt (ms)"),
    *cases.columns("", family="family"),
    *cases.columns("{}", dim="k"),
    *cases.columns("{:.4f}", cma_best="CMA-ES best", random_best="random best"),
    *cases.columns(
        "{}",
        cma_violations="CMA-ES violating",
        random_violations="random violating",
        strict="violating strictly",
        joint_violations="joint-limit violating",
        cma_sims="CMA-ES sims",
        random_sims="random sims",
        cma_restarts="CMA-ES restarts",
        cma_beat_random="CMA-ES beat random",
    ),
    *cases.columns(
        "{:.4f}", arriving_slowly="arriving_slowly min", joint_limits="joint_limits min"
    ),
]


def violations(results: list[dict]) -> list[dict]:
    """The simulations whose `no_approach` robustness is negative."""
    return [r for r in results if r["no_approach"] < 0]


def group(results: list[dict]) -> dict:
    """Results by (robot, family, dt), each split by method, in evaluation order."""
    out: dict = {}
    for r in results:
        by_method = out.setdefault((r["robot"], r["family"], r["dt"]), {})
        by_method.setdefault(r["method"], []).append(r)
    for by_method in out.values():
        for rows in by_method.values():
            rows.sort(key=lambda r: r["index"])
    return out


def summary_rows(results: list[dict], searches: dict) -> list[dict]:
    """One row per robot, family and sample time (see `TABLE_COLUMNS`)."""
    rows = []
    for (robot, family, dt), by_method in sorted(group(results).items()):
        cma, rnd = by_method.get("cma", []), by_method.get("random", [])
        both = cma + rnd
        best = {
            m: min((r["no_approach"] for r in rs), default=None)
            for m, rs in (("cma", cma), ("random", rnd))
        }
        worst = min(both, key=lambda r: r["no_approach"])
        cma_search = searches.get(("cma", robot, family, dt))
        rows.append(
            {
                "robot": robot,
                "dt_ms": dt * 1e3,
                "family": family,
                "dim": len(worst["u"]),
                "cma_best": best["cma"],
                "random_best": best["random"],
                "cma_violations": len(violations(cma)),
                "random_violations": len(violations(rnd)),
                "strict": sum(r["no_approach_strict"] < 0 for r in both),
                "joint_violations": sum(
                    r["joint_limits"] < -stl.JOINT_LIMIT_ROUNDING for r in both
                ),
                "cma_sims": len(cma),
                "random_sims": len(rnd),
                "cma_restarts": cma_search.restarts if cma_search is not None else None,
                "cma_beat_random": _beat(best["cma"], best["random"]),
                "arriving_slowly": min(r["arriving_slowly"] for r in both),
                "joint_limits": min(r["joint_limits"] for r in both),
                "worst": worst,
            }
        )
    return rows


def _beat(cma_best, random_best) -> str | None:
    if cma_best is None or random_best is None:
        return None
    return "yes" if cma_best < random_best else ("tie" if cma_best == random_best else "no")


def worst_line(w: dict) -> str:
    """One line on the worst sample of a scenario: pair, distance, closing speed, status."""
    return (
        f"t = {w['time']:.2f} s, robot capsule {w['robot_capsule']} / human capsule "
        f"{w['human_capsule']}: d = {w['d']:.3f} m (dmin {w['dmin']:.2f}), robot closing at "
        f"{w['closing_speed']:.3f} m/s, status {w['status']} ({STATUS.get(w['status'], '?')}), "
        f"allowed {w['allowed']:.3f} m/s, sample {w['samples_inside']} inside dmin; "
        f"{w['robot_caused_steps']} robot-caused samples, {w['violating_steps']} violating "
        f"strictly ({w['violating_after_entry']} after the first of an entry)"
    )


def write_tables(rows: list[dict], out: Path, args, viol: list[dict]) -> list[Path]:
    """falsify.md and falsify.csv."""
    md = out / "falsify.md"
    text = [
        "# Falsification of no_approach",
        "",
        f"Seed {args.seed}, budget {args.budget} simulations per method, robot, family and "
        f"sample time; robustness in m (or m/s); negative = violated (stl.py). 'violating': "
        "scenarios with a robot-caused approach inside dmin (closing faster than 0.05 m/s where "
        "an admissible input, in hindsight, would have closed slower; hindsight.py). "
        "'violating strictly': scenarios (of both methods) with any sample inside dmin closing "
        "faster than 0.05 m/s, those the human caused too. 'joint-limit violating': scenarios "
        "(of both methods) with a joint beyond a position or speed limit.",
        "",
        cases.format_table(rows, TABLE_COLUMNS),
        "",
        "## Least robust scenario of each row",
        "",
    ]
    for r in rows:
        w = r["worst"]
        text.append(
            f"- {r['robot']}, {r['dt_ms']:g} ms, {r['family']} ({w['method']} #{w['index']}, "
            f"no_approach {w['no_approach']:.4f}): {worst_line(w['worst'])}"
        )
    text += ["", f"{len(viol)} violating scenarios, replay files in `violations/`.", ""]
    md.write_text("\n".join(text))
    path = out / "falsify.csv"
    keys = [k for k, _, _ in TABLE_COLUMNS]
    with open(path, "w", newline="") as f:
        writer = csv.DictWriter(f, keys + ["worst_method", "worst_index"])
        writer.writeheader()
        for r in rows:
            row = {k: r[k] for k in keys}
            writer.writerow(
                row | {"worst_method": r["worst"]["method"], "worst_index": r["worst"]["index"]}
            )
    return [md, path]


def write_runs(results: list[dict], out: Path) -> Path:
    """runs.csv: every simulation with its point in [0, 1]^k and its robustness values."""
    path = out / "runs.csv"
    keys = ["robot", "family", "dt", "method", "index", *stl.SPECS, "duration", "wall_s"]
    with open(path, "w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(keys + ["u"])
        for r in sorted(
            results, key=lambda r: (r["robot"], r["family"], r["dt"], r["method"], r["index"])
        ):
            writer.writerow([r[k] for k in keys] + [" ".join(f"{x:.17g}" for x in r["u"])])
    return path


def scenario_name(r: dict) -> str:
    """File stem of a scenario: robot, dt, family, method and index."""
    return f"{r['robot']}_{r['dt'] * 1e3:g}ms_{r['family']}_{r['method']}{r['index']:04d}"


#: Columns of violations/index.csv: the scenario and its least robust sample.
INDEX_COLUMNS = ["file", "robot", "dt", "family", "method", "index", "no_approach"]
WORST_COLUMNS = ["time", "robot_capsule", "human_capsule", "d", "dmin", "closing_speed"]
WORST_COLUMNS += ["status", "samples_inside", "allowed", "robot_caused_steps", "violating_steps"]


def write_violations(viol: list[dict], out: Path, seed: int, fmu_dir) -> list[Path]:
    """Every violating scenario's replay CSV and its JSON sidecar, and `index.csv` listing
    them, least robust first, with their worst sample."""
    folder = out / "violations"
    folder.mkdir(parents=True, exist_ok=True)
    with open(folder / "index.csv", "w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(INDEX_COLUMNS + WORST_COLUMNS)
        for r in sorted(viol, key=lambda r: r["no_approach"]):
            head = [f"{scenario_name(r)}.csv"] + [r[k] for k in INDEX_COLUMNS[1:]]
            writer.writerow(head + [r["worst"][k] for k in WORST_COLUMNS])
    paths = []
    for r in viol:
        arena = families.arena(r["robot"], str(fmu_dir))
        _, samples = families.trajectory(r["family"], arena, r["u"])
        stem = scenario_name(r)
        paths.append(families.write_replay(folder / f"{stem}.csv", samples))
        side = {k: r[k] for k in ("robot", "dt", "family", "method", "index", "u", "params")}
        side |= {"seed": seed, "robustness": {k: r[k] for k in stl.SPECS}, "worst": r["worst"]}
        (folder / f"{stem}.json").write_text(json.dumps(side, indent=1))
    return paths


def plot_best_so_far(results: list[dict], out: Path) -> Path:
    """One panel per robot (rows) and dt (columns), a line per family: CMA-ES solid, random
    dashed; the axis shows the values near zero, where falsification happens."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    groups = group(results)
    robots = sorted({robot for robot, _, _ in groups})
    dts = sorted({dt for _, _, dt in groups})
    fig, axes = plt.subplots(
        len(robots), len(dts), figsize=(6 * len(dts), 4 * len(robots)), squeeze=False
    )
    for (row, robot), (col, dt) in ((r, c) for r in enumerate(robots) for c in enumerate(dts)):
        ax, lowest = axes[row][col], 0.0
        for n, family in enumerate(sorted({f for r, f, d in groups if (r, d) == (robot, dt)})):
            for method, style in (("cma", "-"), ("random", "--")):
                values = [r["no_approach"] for r in groups[(robot, family, dt)].get(method, [])]
                best = search.best_so_far(values)
                lowest = min(lowest, float(best.min()) if len(best) else 0.0)
                name = "CMA-ES" if method == "cma" else "random"
                x = np.arange(1, len(values) + 1)
                ax.plot(x, best, style, color=f"C{n}", label=f"{family} ({name})")
        ax.axhline(0.0, color="k", lw=0.8)
        ax.set_ylim(lowest - 0.1 * (0.1 - lowest), 0.1)
        ax.set(
            title=f"{robot}, dt = {dt * 1e3:g} ms",
            xlabel="simulations",
            ylabel="best no_approach robustness",
        )
        ax.legend(fontsize=7, ncol=2)
    fig.tight_layout()
    path = out / "falsify_best_so_far.png"
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def plot_worst(r: dict, fmu_dir, out: Path) -> Path:
    """The worst scenario of a robot, simulated again: distance margin of the closest pair,
    the robot's closing speed along it and the controller's status over time (a dotted line
    at the least robust sample)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    task = falsify_runs.Task(
        r["robot"], r["family"], r["dt"], tuple(r["u"]), r["method"], r["index"]
    )
    trace = stl.traces(falsify_runs.run_task(task, fmu_dir, keep_signals=True)["signals"])
    fig, axes = plt.subplots(3, 1, figsize=(8, 7), sharex=True)
    axes[0].plot(trace["time"], trace["margin"], label="d - dmin (closest pair)")
    axes[0].plot(trace["time"], trace["no_approach"], label="no_approach margin")
    axes[1].plot(trace["time"], trace["closing_speed"], label="robot closing speed")
    axes[1].axhline(stl.V_TOL_M_S, color="r", lw=0.8, ls="--", label="v_tol")
    axes[2].step(trace["time"], trace["status"], where="post")
    axes[2].set_yticks(list(STATUS), list(STATUS.values()))
    for ax, unit in zip(axes, ("m", "m/s", "status"), strict=True):
        ax.axhline(0.0, color="k", lw=0.5)
        ax.axvline(r["worst"]["time"], color="r", lw=0.5, ls=":")
        ax.set_ylabel(unit)
    # Near zero is what matters: the margins far from the robot are cut off.
    axes[0].set_ylim(min(-0.05, 1.2 * float(trace["no_approach"].min())), 0.5)
    axes[0].legend(fontsize=8)
    axes[1].legend(fontsize=8)
    axes[0].set_title(f"{scenario_name(r)}: no_approach {r['no_approach']:.4f}")
    axes[2].set_xlabel("time (s)")
    fig.tight_layout()
    path = out / f"falsify_worst_{r['robot']}.png"
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def write_all(results: list[dict], searches: dict, args) -> list[Path]:
    """Every output in `args.out`; the paths written (violation files counted, not listed)."""
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    rows = summary_rows(results, searches)
    viol = violations(results)
    written = write_tables(rows, out, args, viol) + [write_runs(results, out)]
    write_violations(viol, out, args.seed, args.fmu_dir)
    written.append(plot_best_so_far(results, out))
    for robot in sorted({r["robot"] for r in results}):
        worst = min((r for r in results if r["robot"] == robot), key=lambda r: r["no_approach"])
        written.append(plot_worst(worst, args.fmu_dir, out))
    return written
