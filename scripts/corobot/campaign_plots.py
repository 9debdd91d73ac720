"""Figures of a campaign for choosing a configuration (matplotlib, Agg backend, PNG).

- `min_distance_figure`: per case, the distribution over runs of each run's smallest distance
  d, a box per configuration with and without the safety controller, each configuration's dmin
  marked;
- `tradeoff_figure`: per case, safety against productivity: steps below dmin (all, and those
  in which the robot closed in) per 1000 steps against the share of steps on task, one point
  per configuration with the safety controller, the bypass runs for reference.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.ticker import PercentFormatter  # noqa: E402

from .campaign_report import share_on_task  # noqa: E402


def _by(results: list[dict], case: str, configuration: str, mode: str) -> list[dict]:
    return [
        r
        for r in results
        if r["case"] == case and r["configuration"] == configuration and r["mode"] == mode
    ]


def _layout(results: list[dict]):
    case_keys = sorted({r["case"] for r in results})
    configurations = list(dict.fromkeys(r["configuration"] for r in results))
    return case_keys, configurations


def min_distance_figure(results: list[dict], path: Path) -> Path:
    """Box plots of min d per run, per case and configuration (safe and bypass)."""
    case_keys, configurations = _layout(results)
    width = max(6.0, 1.1 * len(configurations) + 2.0)
    fig, axes = plt.subplots(
        len(case_keys), 1, figsize=(width, 3.6 * len(case_keys)), squeeze=False
    )
    x = np.arange(len(configurations))
    for ax, key in zip(axes[:, 0], case_keys, strict=True):
        for offset, mode, colour in ((-0.18, "safe", "tab:blue"), (0.18, "bypass", "0.6")):
            data = [[r["min_d"] for r in _by(results, key, c, mode)] for c in configurations]
            ax.boxplot(
                data,
                positions=x + offset,
                widths=0.3,
                patch_artist=True,
                boxprops={"facecolor": colour, "alpha": 0.6},
                medianprops={"color": "black"},
                flierprops={"markersize": 3},
            )
        for i, c in enumerate(configurations):
            dmin = _by(results, key, c, "safe")[0]["dmin"]
            ax.hlines(dmin, i - 0.4, i + 0.4, colors="tab:red", linestyles="--", lw=1.2)
        ax.axhline(0.0, color="black", lw=0.6)
        ax.set_xticks(x, configurations, rotation=20 if len(configurations) > 3 else 0, ha="right")
        ax.set_ylabel("min d over a run (m)")
        ax.set_title(f"Case {key}: blue with the safety controller, grey without; red dashed: dmin")
        ax.grid(axis="y", alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path


def _rates(rs: list[dict]) -> tuple[float, float, float]:
    steps = sum(r["steps"] for r in rs)
    below = 1000.0 * sum(r["steps_below_dmin"] for r in rs) / steps
    closing = 1000.0 * sum(r["steps_robot_closing"] for r in rs) / steps
    return float(np.mean([share_on_task(r) for r in rs])), below, closing


def tradeoff_figure(results: list[dict], path: Path) -> Path:
    """Steps below dmin and robot-caused steps per 1000 steps against the share on task; the
    bypass runs (the robot always on task) stand at 100% for reference."""
    case_keys, configurations = _layout(results)
    fig, axes = plt.subplots(1, len(case_keys), figsize=(6.0 * len(case_keys), 4.6), squeeze=False)
    for ax, key in zip(axes[0], case_keys, strict=True):
        for i, c in enumerate(configurations):
            on_task, below, closing = _rates(_by(results, key, c, "safe"))
            _, bypass_below, bypass_closing = _rates(_by(results, key, c, "bypass"))
            ax.plot([on_task, on_task], [closing, below], color="0.7", lw=1, zorder=1)
            points = (
                (on_task, below, "tab:blue", "o", "steps d < dmin"),
                (on_task, closing, "tab:orange", "x", "of those, robot closing in"),
                (1.0, bypass_below, "0.5", "s", "without controller"),
                (1.0, bypass_closing, "0.5", "x", "without: robot closing in"),
            )
            for x, y, colour, marker, legend in points:
                ax.scatter(x, y, color=colour, marker=marker, label=legend if i == 0 else None)
            # Staggered labels: configurations with equal numbers stand on one point.
            ax.annotate(
                c,
                (on_task, below),
                textcoords="offset points",
                xytext=(5, 4 + 10 * (i % 4)),
                fontsize=7,
            )
        ax.set_xlabel("share of steps on task (controller passes the baseline through)")
        ax.set_ylabel("steps per 1000 (linear below 1)")
        ax.set_yscale("symlog", linthresh=1.0)
        ax.set_title(f"Case {key}: safety against productivity")
        ax.xaxis.set_major_formatter(PercentFormatter(1.0))
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, loc="best")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path


def write_figures(results: list[dict], out_dir: Path) -> list[Path]:
    """campaign_min_d.png and campaign_tradeoff.png in `out_dir`."""
    return [
        min_distance_figure(results, out_dir / "campaign_min_d.png"),
        tradeoff_figure(results, out_dir / "campaign_tradeoff.png"),
    ]
