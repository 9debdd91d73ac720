"""The campaign's reports: `campaign.md` (a table per case and configuration, and a comparison
of the configurations) and `campaign.csv` (one row per run, with every parameter of the run)."""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np

from . import cases
from .campaign_runs import CLOSING_TOLERANCE_M

MODES = {"safe": "with safety controller", "bypass": "without (bypass)"}


def share_on_task(run: dict) -> float:
    """Share of the run's steps in which the robot did its task unmodified (status pass-through)."""
    return 1.0 - run["share_modified"]


def aggregate(results: list[dict]) -> list[dict]:
    """One row per (case, configuration, mode): distances over runs, violations, activity,
    efficiency, timing. Configurations keep the order of the runs."""
    rows = []
    configurations = list(dict.fromkeys(r["configuration"] for r in results))
    for key in sorted({r["case"] for r in results}):
        for configuration in configurations:
            for mode, label in MODES.items():
                rs = [
                    r
                    for r in results
                    if r["case"] == key
                    and r["configuration"] == configuration
                    and r["mode"] == mode
                ]
                if rs:
                    rows.append(
                        {"case": key, "configuration": configuration, **_summary(rs, label)}
                    )
    return rows


def _summary(rs: list[dict], mode_label: str) -> dict:
    min_d = np.array([r["min_d"] for r in rs])
    below = np.array([r["steps_below_dmin"] for r in rs])
    us = np.concatenate([r["safety_us"] for r in rs])
    goals = [r["goals_reached"] for r in rs if r["goals_reached"] is not None]
    track = [
        r["rms_tracking_far"]
        for r in rs
        if r["rms_tracking_far"] is not None and np.isfinite(r["rms_tracking_far"])
    ]
    return {
        "mode": mode_label,
        "runs": len(rs),
        "min_d_min": float(min_d.min()),
        "min_d_median": float(np.median(min_d)),
        "runs_below": int(np.count_nonzero(below)),
        "steps_below": int(below.sum()),
        "steps_closing": int(sum(r["steps_robot_closing"] for r in rs)),
        **_safety_summary(rs),
        "steps": int(sum(r["steps"] for r in rs)),
        "share_active": float(np.mean([r["share_active"] for r in rs])),
        "share_on_task": float(np.mean([share_on_task(r) for r in rs])),
        "goals_median": float(np.median(goals)) if goals else None,
        "track_median": float(np.median(track)) if track else None,
        "us_median": float(np.median(us)),
        "us_p99": float(np.percentile(us, 99)),
    }


def _safety_summary(rs: list[dict]) -> dict:
    """Sums and worst cases of the `safety_metrics` columns over runs."""
    resume = [r["time_to_resume_s"] for r in rs if r["time_to_resume_s"] is not None]
    finite = [t for t in resume if np.isfinite(t)]
    return {
        "steps_robot_caused": int(sum(r["steps_robot_caused"] for r in rs)),
        "joint_excursions": int(sum(r["joint_limit_excursions"] for r in rs)),
        "resume_worst": max(finite) if finite else None,
        "runs_not_resumed": len(resume) - len(finite),
    }


COLUMNS = [
    *cases.columns("", mode="mode"),
    *cases.columns("{}", runs="runs"),
    *cases.columns(
        "{:.3f}", min_d_min="min d, worst run (m)", min_d_median="min d, median run (m)"
    ),
    *cases.columns(
        "{}",
        runs_below="runs with d < dmin",
        steps_below="steps with d < dmin",
        steps_closing="of those, robot closing in",
        steps_robot_caused="robot-caused (closing > 0.05 m/s)",
        joint_excursions="steps beyond a joint limit",
    ),
    *cases.columns("{:.2f}", resume_worst="time to resume, worst run (s)"),
    *cases.columns("{}", runs_not_resumed="runs not resumed", steps="steps"),
    *cases.columns("{:.1%}", share_active="share of steps active"),
    *cases.columns("{:.1f}", goals_median="goals reached (median)"),
    *cases.columns("{:.4f}", track_median="RMS tracking error, human far (median, m)"),
    *cases.columns("{:.1f}", us_median="safety step median (µs)", us_p99="safety step p99 (µs)"),
]

_COLUMN = {column[0]: column for column in COLUMNS}

#: The configurations side by side (with the safety controller): safety against productivity.
COMPARISON_COLUMNS = [
    ("configuration", "configuration", ""),
    *(_COLUMN[k] for k in ("min_d_min", "min_d_median", "runs_below", "steps_below")),
    _COLUMN["steps_closing"],
    ("share_on_task", "share of steps on task", "{:.1%}"),
    _COLUMN["goals_median"],
    _COLUMN["track_median"],
]

#: CSV columns before the parameter columns; the rest of a run's keys follow in run order.
CSV_FIELDS = [
    "case",
    "configuration",
    "mode",
    "seed",
    "dmin",
    "min_d",
    "steps",
    "steps_below_dmin",
    "steps_robot_closing",
    "steps_robot_caused",
    "joint_limit_excursions",
    "time_to_resume_s",
    "min_d_independent",
    "share_active",
    "share_modified",
    "goals_reached",
    "rms_tracking_far",
    "safety_us_mean",
    "safety_us_median",
    "safety_us_p99",
    "safety_us_max",
]


def markdown(results: list[dict], n: int, seed: int, scenario_code: int) -> str:
    """campaign.md: per case a table per configuration, and with several configurations a
    comparison of them."""
    rows = aggregate(results)
    configurations = list(dict.fromkeys(r["configuration"] for r in rows))
    parts = [
        "# Validation campaign",
        "",
        f"{n} random-goal human scenarios per case (Human scenario {scenario_code}, "
        f"seeds {seed}..{seed + n - 1}), each run with and without the safety controller. "
        '"Robot closing in": steps below dmin in which the robot\'s own motion over the sample '
        "(the human held where it stood) shrank the distance by more than "
        f"{CLOSING_TOLERANCE_M * 1e3:g} mm; in the other steps below dmin the human walked into "
        "the arm.",
        "",
    ]
    if len(configurations) > 1:
        parts += [
            f"{len(configurations)} configurations: "
            + "; ".join(f"`{c}`" for c in configurations)
            + '. "Share of steps on task": steps in which the controller passed the baseline '
            "through unmodified.",
            "",
        ]
    for key in sorted({r["case"] for r in rows}):
        case = cases.CASES[key]
        parts += [f"## Case {key}: {case.robot} with the {case.human} human on random goals", ""]
        ours = [r for r in rows if r["case"] == key]
        if len(configurations) > 1:
            safe = [r for r in ours if r["mode"] == MODES["safe"]]
            parts += [
                "With the safety controller:",
                "",
                cases.format_table(safe, COMPARISON_COLUMNS),
                "",
            ]
        for configuration in configurations:
            if len(configurations) > 1:
                parts += [f"### {configuration}", ""]
            table = [r for r in ours if r["configuration"] == configuration]
            parts += [cases.format_table(table, COLUMNS), ""]
    return "\n".join(parts)


def write_csv(results: list[dict], path: Path, first: list[str] = CSV_FIELDS) -> None:
    """One row per run: identification and metrics (`first`), then every parameter the run
    read back."""
    fields = list(first)
    for r in results:
        fields += [k for k in r if k not in fields and k != "safety_us"]
    with path.open("w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=fields, extrasaction="ignore")
        w.writeheader()
        w.writerows(results)


def write_reports(
    results: list[dict], out_dir: Path, n: int, seed: int, scenario_code: int
) -> tuple[Path, Path]:
    """campaign.md and campaign.csv in `out_dir`."""
    out_dir.mkdir(parents=True, exist_ok=True)
    md = out_dir / "campaign.md"
    md.write_text(markdown(results, n, seed, scenario_code))
    path = out_dir / "campaign.csv"
    write_csv(results, path)
    return md, path
