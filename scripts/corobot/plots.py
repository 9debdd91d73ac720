"""Figures in the style of the paper's Figs. 10 and 13 (matplotlib, Agg backend, PNG).

- `case_figure`: over time, the critical capsule pair, the distance d (danger zone d < dmin
  shaded, bypass run overlaid), distance to goal (case A) or tracking error (case B), and the
  safety-active strip coloured by status.
- `methods_figure`: the distance d over time of one case run with each safety method (the
  bypass and dmin drawn), and its task measure (distance to goal or tracking error).
- `snapshot_figure`: robot and human capsules at chosen steps, top view (x-y) and side view
  (x-z); each capsule drawn as its exact orthographic outline (a stadium of its radius).
"""

from __future__ import annotations

import math
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.patches import Patch, Polygon  # noqa: E402

from .campaign_methods import STYLE  # noqa: E402
from .cosim import CoSimResult  # noqa: E402
from .geometry import Capsule, Robot  # noqa: E402
from .scene import human_capsules, robot_capsules  # noqa: E402

#: Colour and legend of each item of the controller's `Status` enumeration (by item name).
STATUS_COLOURS = {
    "modified": "tab:orange",
    "relaxed": "tab:purple",
    "no_feasible": "tab:red",
    "invalid_input": "black",
}
STATUS_LABELS = {
    "modified": "modified",
    "relaxed": "relaxed margin",
    "no_feasible": "safe stop (infeasible)",
    "invalid_input": "safe stop (invalid input)",
}


def status_runs(
    time: np.ndarray, status: np.ndarray, passive: int
) -> dict[int, list[tuple[float, float]]]:
    """Contiguous runs of each status other than `passive` as (start, width) in s; a sample
    covers [t, t+h)."""
    h = float(time[1] - time[0]) if len(time) > 1 else 1.0
    runs: dict[int, list[tuple[float, float]]] = {}
    k = 0
    while k < len(status):
        s = int(status[k])
        j = k
        while j + 1 < len(status) and status[j + 1] == s:
            j += 1
        if s != passive:
            runs.setdefault(s, []).append((float(time[k]), float(time[j] - time[k] + h)))
        k = j + 1
    return runs


def _save(fig, title: str, path: str | Path, dpi: int) -> Path:
    """Title, lay out, write as PNG at `dpi` and close `fig`; returns the path."""
    fig.suptitle(title)
    fig.tight_layout()
    path = Path(path)
    fig.savefig(path, dpi=dpi)
    plt.close(fig)
    return path


def _plot_without(ax, bypass: CoSimResult | None, values, label: str = "without", **style) -> None:
    """`values(bypass)` against time, grey dashed, when there is a run without the controller."""
    if bypass is not None:
        ax.plot(bypass.time, values(bypass), color="0.45", ls="--", label=label, **style)


def case_figure(
    title: str, safe: CoSimResult, bypass: CoSimResult | None, path: str | Path
) -> Path:
    """Multi-panel time plot of one case (safe run, optional bypass overlay) written as PNG."""
    t = safe.time
    has_goal = safe.has("Baseline", "goal[1]")
    has_track = safe.has("Baseline", "tracking_error")
    panels = 3 + int(has_goal or has_track)
    fig, axes = plt.subplots(
        panels,
        1,
        figsize=(10, 2.1 * panels + 0.6),
        sharex=True,
        gridspec_kw={"height_ratios": [1.2, 2, *([1.4] if panels == 4 else []), 0.5]},
    )
    ax = axes[0]
    ax.step(
        t,
        safe.role("SafetyController", "critical_robot"),
        where="post",
        label="robot capsule",
        color="tab:blue",
    )
    ax.step(
        t,
        safe.role("SafetyController", "critical_human"),
        where="post",
        label="human capsule",
        color="tab:orange",
        alpha=0.8,
    )
    ax.set_ylabel("critical\ncapsule")
    ax.yaxis.get_major_locator().set_params(integer=True)
    ax.legend(loc="upper right", fontsize=8, ncol=2)

    ax = axes[1]
    dmin = float(safe.parameter("SafetyController", "dmin"))
    d = safe.role("SafetyController", "d")
    lo = min(
        0.0,
        float(np.min(d)),
        float(np.min(bypass.role("SafetyController", "d"))) if bypass else 0.0,
    )
    ax.axhspan(
        lo - 0.05, dmin, color="tab:red", alpha=0.12, label=f"danger zone d < dmin = {dmin:.2f} m"
    )
    _plot_without(
        ax, bypass, lambda r: r.role("SafetyController", "d"), "without safety controller", lw=1.2
    )
    ax.plot(t, d, color="tab:blue", lw=1.5, label="with safety controller")
    ax.set_ylabel("distance d (m)")
    ax.set_ylim(lo - 0.05, None)
    ax.legend(loc="upper right", fontsize=8)

    if panels == 4:
        ax = axes[2]
        if has_goal:
            ax.plot(t, distance_to_goal(safe), color="tab:blue", label="with safety controller")
            _plot_without(ax, bypass, distance_to_goal)
            ax.set_ylabel("distance to\ngoal (rad)")
        else:
            ax.plot(
                t,
                safe.role("Baseline", "tracking_error"),
                color="tab:blue",
                label="with safety controller",
            )
            _plot_without(ax, bypass, lambda r: r.role("Baseline", "tracking_error"))
            ax.set_ylabel("tracking\nerror (m)")
        ax.legend(loc="upper right", fontsize=8)

    ax = axes[-1]
    status_type = safe.enumeration("SafetyController", "status")
    runs = {
        status_type(s).name: spans
        for s, spans in sorted(
            status_runs(
                t, safe.role("SafetyController", "status"), status_type.pass_through
            ).items()
        )
    }
    for name, spans in runs.items():
        ax.broken_barh(spans, (0, 1), color=STATUS_COLOURS.get(name, "gray"))
    ax.set_yticks([])
    ax.set_ylabel("safety\nactive", rotation=0, ha="right", va="center")
    ax.set_xlabel("time (s)")
    ax.set_xlim(t[0], t[-1])
    handles = [
        Patch(color=STATUS_COLOURS.get(name, "gray"), label=STATUS_LABELS.get(name, name))
        for name in runs
    ]
    if handles:
        ax.legend(
            handles=handles,
            loc="upper right",
            fontsize=7,
            ncol=len(handles),
            bbox_to_anchor=(1.0, 1.9),
        )
    return _save(fig, title, path, dpi=110)


def methods_figure(
    title: str, runs: dict[str, CoSimResult], bypass: CoSimResult | None, path: str | Path
) -> Path:
    """d over time of the runs of one case by method (`runs`: name to run), the bypass grey
    dashed and dmin red dashed; below, the task measure of each run."""
    first = next(iter(runs.values()))
    has_goal = first.has("Baseline", "goal[1]")
    fig, axes = plt.subplots(2, 1, figsize=(10, 6.4), sharex=True, height_ratios=[2, 1.2])
    dmin = float(first.parameter("SafetyController", "dmin"))
    ax = axes[0]
    ax.axhspan(-1.0, dmin, color="tab:red", alpha=0.08)
    ax.axhline(dmin, color="tab:red", ls="--", lw=1.2, label=f"dmin = {dmin:.2f} m")
    _plot_without(ax, bypass, lambda r: r.role("SafetyController", "d"), lw=1.0)
    low = 0.0
    for name, run in runs.items():
        d = run.role("SafetyController", "d")
        low = min(low, float(np.min(d)))
        colour = STYLE.get(name, (None, None))[1]
        ax.plot(run.time, d, lw=1.3, color=colour, label=f"{name} (min {np.min(d):.3f} m)")
    if bypass is not None:
        low = min(low, float(np.min(bypass.role("SafetyController", "d"))))
    ax.set_ylim(low - 0.05, None)
    ax.set_ylabel("minimum distance d (m)")
    ax.legend(loc="upper right", fontsize=8, ncol=2)
    ax.grid(alpha=0.3)
    ax = axes[1]
    for name, run in runs.items():
        values = distance_to_goal(run) if has_goal else run.role("Baseline", "tracking_error")
        ax.plot(run.time, values, lw=1.0, color=STYLE.get(name, (None, None))[1], label=name)
    ax.set_ylabel("distance to goal (rad)" if has_goal else "tracking error (m)")
    ax.set_xlabel("time (s)")
    ax.set_xlim(first.time[0], first.time[-1])
    ax.grid(alpha=0.3)
    return _save(fig, title, path, dpi=110)


def distance_to_goal(result: CoSimResult) -> np.ndarray:
    """Joint-space distance |q - goal| (rad) of the plant to the baseline's current goal."""
    n = sum(1 for k in result.signals if k.startswith(result.roles["Baseline"] + ".goal["))
    q = np.column_stack([result.role("ArmPlant", f"q[{j}]") for j in range(1, n + 1)])
    g = np.column_stack([result.role("Baseline", f"goal[{j}]") for j in range(1, n + 1)])
    return np.linalg.norm(q - g, axis=1)


def stadium(a2: np.ndarray, b2: np.ndarray, radius: float, points: int = 24) -> np.ndarray:
    """Outline of the 2D capsule (segment a2-b2 swept by a disk), as a closed polygon."""
    axis = b2 - a2
    length = float(np.linalg.norm(axis))
    base = math.atan2(axis[1], axis[0]) if length > 1e-12 else 0.0
    arc = np.linspace(-math.pi / 2, math.pi / 2, points)
    end_b = b2 + radius * np.column_stack([np.cos(base + arc), np.sin(base + arc)])
    end_a = a2 + radius * np.column_stack(
        [np.cos(base + math.pi + arc), np.sin(base + math.pi + arc)]
    )
    return np.vstack([end_b, end_a])


def _draw(
    ax, caps: list[Capsule], dims: tuple[int, int], colour: str, highlight: int | None
) -> None:
    for idx, c in enumerate(caps, start=1):
        poly = stadium(c.a[list(dims)], c.b[list(dims)], c.radius)
        hot = idx == highlight
        ax.add_patch(
            Polygon(
                poly,
                closed=True,
                facecolor=colour,
                alpha=0.35 if not hot else 0.6,
                edgecolor="tab:red" if hot else colour,
                lw=2.0 if hot else 0.8,
            )
        )


def snapshot_figure(
    title: str, result: CoSimResult, robot: Robot, steps: list[int], path: str | Path
) -> Path:
    """Robot (blue) and human (orange) capsules at `steps`: top and side views (top only when
    everything lies in one horizontal plane); the critical pair is outlined in red, d and the
    status are given per snapshot. All snapshots share the axis ranges."""
    scenes = [
        (step, robot_capsules(result, robot, step), human_capsules(result, step)) for step in steps
    ]
    every = [c for _, rc, hc in scenes for c in rc + hc]
    z = np.array([p[2] for c in every for p in (c.a, c.b)])
    views = [((0, 1), "top view", "x (m)", "y (m)")]
    if np.ptp(z) > 1e-9:
        views.append(((0, 2), "side view", "x (m)", "z (m)"))
    fig, axes = plt.subplots(
        len(steps), len(views), figsize=(4.6 * len(views), 3.8 * len(steps)), squeeze=False
    )
    ctrl_d = result.role("SafetyController", "d")
    cr = result.role("SafetyController", "critical_robot")
    ch = result.role("SafetyController", "critical_human")
    status = result.role("SafetyController", "status")
    status_type = result.enumeration("SafetyController", "status")
    rad = max(c.radius for c in every)
    for row, (step, rcaps, hcaps) in enumerate(scenes):
        for col, (dims, name, xl, yl) in enumerate(views):
            ax = axes[row][col]
            _draw(ax, rcaps, dims, "tab:blue", int(cr[step]))
            _draw(ax, hcaps, dims, "tab:orange", int(ch[step]))
            pts = np.array([p[list(dims)] for c in every for p in (c.a, c.b)])
            lo, hi = pts.min(axis=0) - rad - 0.05, pts.max(axis=0) + rad + 0.05
            ax.set_xlim(lo[0], hi[0])
            ax.set_ylim(lo[1], hi[1])
            ax.set_aspect("equal")
            ax.grid(alpha=0.3)
            ax.set_xlabel(xl)
            ax.set_ylabel(yl)
            ax.set_title(
                f"t = {result.time[step]:.2f} s, {name}: d = {ctrl_d[step]:.3f} m, "
                f"{status_type(int(status[step])).name}",
                fontsize=9,
            )
    return _save(fig, title, path, dpi=100)


def snapshot_steps(result: CoSimResult, count: int = 3) -> list[int]:
    """Steps worth a snapshot: first intervention, closest approach, and halfway between."""
    d = result.role("SafetyController", "d")
    status = result.role("SafetyController", "status")
    closest = int(np.argmin(d))
    active = np.flatnonzero(status != result.enumeration("SafetyController", "status").pass_through)
    first = int(active[0]) if len(active) else max(0, closest - 20)
    steps = sorted({first, (first + closest) // 2, closest})
    return steps[:count]
