"""The campaign's comparison of safety methods (`--methods ssa,ssa_paper,cbf,ssm,pfm`): every
listed method runs on the same seeds and configurations, the bypass once per seed for
reference. Writes `campaign_methods.md` (per case a table with a row per method and
configuration), `campaign.csv` (one row per run, with its `method`) and `campaign_methods.png`
(safety against productivity, one marker per method and configuration).

The method names are the items of the controller's `Method` enumeration, read from the cases'
SafetyController FMUs; a name that is not one is refused before any run, with the list.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from . import campaign_report, cases, enumerations  # noqa: E402
from .campaign_runs import CLOSING_TOLERANCE_M  # noqa: E402
from .safety_metrics import CLOSING_SPEED_M_S, RESUME_FAR_M, RESUME_HOLD_S  # noqa: E402

#: The controller's parameter that chooses the method.
METHOD_PARAMETER = "method"
#: How the bypass runs (no method in the loop) are named in the tables and figures.
BYPASS = "none (bypass)"


class MethodsError(ValueError):
    """`--methods` is malformed or names a method the controller does not have."""


def parse_methods(text: str) -> list[str]:
    """`ssa,cbf,...` as a list of names (usable as an argparse type): non-empty, none twice."""
    names = [name.strip() for name in text.split(",")]
    if not text.strip() or "" in names:
        raise MethodsError(f"--methods {text!r}: expected NAME,NAME,... with non-empty names")
    if len(set(names)) != len(names):
        raise MethodsError(f"--methods {text!r}: a method is given twice")
    return names


def method_codes(names: list[str], case_keys: list[str], fmu_dir: Path) -> dict[str, int]:
    """The code of every named method in the cases' SafetyController FMUs (which must agree); a
    name that is not an item of their `Method` enumeration is an error listing the items."""
    controllers = sorted(
        {Path(fmu_dir) / f"SafetyController_{cases.CASES[k].robot}.fmu" for k in case_keys}
    )
    codes: dict[str, int] = {}
    for controller in controllers:
        enum = enumerations.of_variable(controller, METHOD_PARAMETER)
        valid = ", ".join(item.name for item in enum)
        for name in names:
            if name not in enum.__members__:
                raise MethodsError(f"--methods: {name!r} is not a method (methods: {valid})")
            code = int(enum[name])
            if codes.setdefault(name, code) != code:
                raise MethodsError(f"--methods: the controllers disagree on the code of {name}")
    return codes


# ---------------------------------------------------------------- the table


def _label(run: dict) -> str:
    return run["method"] if run["mode"] == "safe" else BYPASS


def _groups(results: list[dict]):
    """(case, configuration, method label, runs) in case, configuration and method order, the
    bypass last in each configuration."""
    configurations = list(dict.fromkeys(r["configuration"] for r in results))
    labels = list(dict.fromkeys(_label(r) for r in results if r["mode"] == "safe"))
    labels += [BYPASS] if any(r["mode"] == "bypass" for r in results) else []
    for key in sorted({r["case"] for r in results}):
        for configuration in configurations:
            for label in labels:
                rs = [
                    r
                    for r in results
                    if r["case"] == key
                    and r["configuration"] == configuration
                    and _label(r) == label
                ]
                if rs:
                    yield key, configuration, label, rs


def _mean(values) -> float | None:
    values = [v for v in values if v is not None and np.isfinite(v)]
    return float(np.mean(values)) if values else None


def _worst(values) -> float | None:
    values = [v for v in values if v is not None]
    return max(values) if values else None


def summarize(rs: list[dict]) -> dict:
    """One method's numbers over its runs: safety (runs and steps below dmin, robot-caused steps,
    worst min d, joint-limit steps), productivity (stops and resuming, goals or tracking, share
    active) and the mean safety step time."""
    steps = int(sum(r["steps"] for r in rs))
    below = int(sum(r["steps_below_dmin"] for r in rs))
    return {
        "runs": len(rs),
        "runs_below": sum(1 for r in rs if r["steps_below_dmin"] > 0),
        "steps_below": below,
        "below_per_1000": 1000.0 * below / steps,
        "steps_closing": int(sum(r["steps_robot_closing"] for r in rs)),
        "steps_robot_caused": int(sum(r["steps_robot_caused"] for r in rs)),
        "min_d_min": float(min(r["min_d"] for r in rs)),
        "joint_excursions": int(sum(r["joint_limit_excursions"] for r in rs)),
        "share_stopped": float(np.mean([r["share_stopped"] for r in rs])),
        "stop_resume_worst": _worst(r["stop_resume_s"] for r in rs),
        "resume_worst": _worst(r["time_to_resume_s"] for r in rs),
        "goals_mean": _mean(r["goals_reached"] for r in rs),
        "track_mean": _mean(r["rms_tracking"] for r in rs),
        "share_active": float(np.mean([r["share_active"] for r in rs])),
        "us_mean": float(np.mean(np.concatenate([r["safety_us"] for r in rs]))),
        "steps": steps,
    }


#: What the bypass rows leave blank: the controller's stops, which the bypass never applies.
NOT_APPLIED = ("share_stopped", "stop_resume_worst")


def aggregate(results: list[dict]) -> list[dict]:
    """One row per case, configuration and method (the bypass last), as `summarize`."""
    rows = []
    for key, configuration, label, rs in _groups(results):
        row = {"case": key, "configuration": configuration, "method": label, **summarize(rs)}
        if label == BYPASS:
            row.update(dict.fromkeys(NOT_APPLIED))
        rows.append(row)
    return rows


COLUMNS = [
    *cases.columns("", configuration="configuration", method="method"),
    *cases.columns(
        "{}",
        runs="runs",
        runs_below="runs with d < dmin",
        steps_below="steps with d < dmin",
        steps_closing="of those, robot closing in",
        steps_robot_caused="robot-caused steps",
    ),
    *cases.columns("{:.3f}", min_d_min="min d, worst run (m)"),
    *cases.columns("{}", joint_excursions="joint-limit steps"),
    *cases.columns("{:.1%}", share_stopped="share of steps stopped"),
    *cases.columns(
        "{:.2f}",
        stop_resume_worst="stop to resume, worst (s)",
        resume_worst="resume after the human left, worst (s)",
        goals_mean="goals reached (mean per run)",
    ),
    *cases.columns("{:.4f}", track_mean="RMS tracking error (mean per run, m)"),
    *cases.columns("{:.1%}", share_active="share of steps active"),
    *cases.columns("{:.1f}", us_mean="safety step mean (µs)"),
]


def _columns_for(rows: list[dict], several_configurations: bool):
    """COLUMNS without the configuration (one configuration) and without a productivity
    measure no row has (goals in case A, tracking in case B)."""
    out = []
    for column in COLUMNS:
        key = column[0]
        if key == "configuration" and not several_configurations:
            continue
        if key in ("goals_mean", "track_mean") and all(r[key] is None for r in rows):
            continue
        out.append(column)
    return out


def markdown(results: list[dict], n: int, seed: int, scenario_code: int) -> str:
    """campaign_methods.md: the methods side by side, a table per case."""
    rows = aggregate(results)
    configurations = list(dict.fromkeys(r["configuration"] for r in rows))
    methods = list(dict.fromkeys(r["method"] for r in rows if r["method"] != BYPASS))
    parts = [
        "# Safety methods compared",
        "",
        f"Methods {', '.join(f'`{m}`' for m in methods)} on the same {n} random-goal human "
        f"scenarios per case and configuration (Human scenario {scenario_code}, seeds "
        f"{seed}..{seed + n - 1}); `{BYPASS}` runs the baseline alone on the same seeds.",
        "",
        "Robot closing in: steps below dmin in which the robot's own motion over the sample "
        "(the human held where it stood) shrank the distance by more than "
        f"{CLOSING_TOLERANCE_M * 1e3:g} mm; robot-caused: closing a pair faster than "
        f"{CLOSING_SPEED_M_S} m/s, the first step of each entry excepted. Joint-limit steps: "
        "steps with a joint beyond its position limit. Stopped: status no_feasible or "
        "invalid_input (the controller brakes); stop to resume: from the first step of a stop "
        "to the status back at pass-through or modified (a stop the run ends in counts to the "
        f"end). Resume after the human left: from d rising past {RESUME_FAR_M} m to "
        f"{RESUME_HOLD_S:g} s of pass-through (inf: a run never resumed). Goals reached: goal "
        "switches of the baseline; RMS tracking error: the baseline's, over every step of the "
        "run. Active: the control differs from the baseline's (for the bypass: where the "
        "controller, its own method, would have changed it). The safety step time is the wall "
        "time of the controller's FMI calls per step, measured on a shared machine.",
        "",
    ]
    if len(configurations) > 1:
        parts += [
            f"{len(configurations)} configurations: "
            + "; ".join(f"`{c}`" for c in configurations)
            + ".",
            "",
        ]
    for key in sorted({r["case"] for r in rows}):
        case = cases.CASES[key]
        ours = [r for r in rows if r["case"] == key]
        dmins = sorted({r["dmin"] for r in results if r["case"] == key})
        parts += [
            f"## Case {key}: {case.robot} with the {case.human} human on random goals "
            f"(dmin {', '.join(f'{d:g}' for d in dmins)} m)",
            "",
            cases.format_table(ours, _columns_for(ours, len(configurations) > 1)),
            "",
        ]
    return "\n".join(parts)


#: CSV columns before the parameter columns: the campaign's, with the method after the
#: configuration and the methods' own metrics after the campaign's.
CSV_FIELDS = [
    *campaign_report.CSV_FIELDS[:2],
    "method",
    *campaign_report.CSV_FIELDS[2:],
    "share_stopped",
    "stop_resume_s",
    "rms_tracking",
]


def write_reports(
    results: list[dict], out_dir: Path, n: int, seed: int, scenario_code: int
) -> tuple[Path, Path]:
    """campaign_methods.md and campaign.csv in `out_dir`."""
    out_dir.mkdir(parents=True, exist_ok=True)
    md = out_dir / "campaign_methods.md"
    md.write_text(markdown(results, n, seed, scenario_code))
    path = out_dir / "campaign.csv"
    campaign_report.write_csv(results, path, CSV_FIELDS)
    return md, path


# ---------------------------------------------------------------- the figure

#: Marker and colour of each method; another method gets the next of FALLBACK.
STYLE = {
    "ssa": ("o", "tab:blue"),
    "ssa_paper": ("v", "tab:orange"),
    "cbf": ("s", "tab:green"),
    "ssm": ("D", "tab:red"),
    "pfm": ("^", "tab:purple"),
    BYPASS: ("x", "0.45"),
}
FALLBACK = [("P", "tab:brown"), ("*", "tab:pink"), ("h", "tab:olive"), ("<", "tab:cyan")]


def _style(label: str, extra: dict) -> tuple[str, str]:
    if label in STYLE:
        return STYLE[label]
    return extra.setdefault(label, FALLBACK[len(extra) % len(FALLBACK)])


def _productivity(rows: list[dict]) -> tuple[str, str, bool]:
    """The productivity measure of a case's rows: key, axis label, whether lower is better."""
    if any(r["goals_mean"] is not None for r in rows):
        return "goals_mean", "goals reached per run, mean (higher is better)", False
    if any(r["track_mean"] is not None for r in rows):
        return "track_mean", "RMS tracking error per run, mean (m; lower is better)", True
    return "share_active", "share of steps active (lower is better)", True


def _reversed(label: str, lower_better: bool) -> str:
    return label.replace("is better)", "is better, axis reversed)") if lower_better else label


#: The safety measures of the figure's rows: key, axis label, whether lower is better.
SAFETY_AXES = (
    ("caused_per_1000", "robot-caused steps per 1000\n(lower is better)", True),
    ("below_per_1000", "steps d < dmin per 1000\n(lower is better)", True),
    ("min_d_min", "min d, worst run\n(m; higher is better)", False),
)


def _panel(ax, rows: list[dict], x, y, several: bool, extra: dict) -> None:
    """One panel: a point per method and configuration, the measures `x` and `y` as (key,
    label, lower is better), turned so that right and up are better."""
    (x_key, x_label, x_lower), (y_key, y_label, y_lower) = x, y
    for label in dict.fromkeys(r["method"] for r in rows):
        marker, colour = _style(label, extra)
        points = [r for r in rows if r["method"] == label and r[x_key] is not None]
        xs, ys = [r[x_key] for r in points], [r[y_key] for r in points]
        ax.scatter(xs, ys, marker=marker, color=colour, s=55, label=label, zorder=3)
        for i, r in enumerate(points if several else []):
            ax.annotate(
                r["configuration"],
                (r[x_key], r[y_key]),
                textcoords="offset points",
                xytext=(5, 3 + 8 * (i % 3)),
                fontsize=6,
            )
    if y_lower:
        ax.invert_yaxis()
    if x_lower:
        ax.invert_xaxis()
    ax.set_xlabel(_reversed(x_label, x_lower))
    ax.set_ylabel(_reversed(y_label, y_lower))
    ax.grid(alpha=0.3)


def pareto_figure(results: list[dict], path: Path) -> Path:
    """Per case (columns) and safety measure (rows), one point per method and configuration:
    safety against productivity, axes turned so that up and right are better; dmin marked."""
    rows = aggregate(results)
    for r in rows:
        r["caused_per_1000"] = 1000.0 * r["steps_robot_caused"] / r["steps"]
    case_keys = sorted({r["case"] for r in rows})
    several = len({r["configuration"] for r in rows}) > 1
    fig, axes = plt.subplots(
        len(SAFETY_AXES), len(case_keys), figsize=(6.2 * len(case_keys), 11.5), squeeze=False
    )
    extra: dict = {}
    for column, key in enumerate(case_keys):
        ours = [r for r in rows if r["case"] == key]
        for row, y in enumerate(SAFETY_AXES):
            ax = axes[row, column]
            _panel(ax, ours, _productivity(ours), y, several, extra)
            if y[0] == "min_d_min":
                for dmin in sorted({r["dmin"] for r in results if r["case"] == key}):
                    ax.axhline(dmin, color="tab:red", ls="--", lw=1, label=f"dmin {dmin:g} m")
                ax.axhline(0.0, color="black", lw=0.6)
                ax.legend(fontsize=7, loc="best")
            if row == 0:
                ax.set_title(f"Case {key} ({cases.CASES[key].robot}): better is up and right")
                ax.legend(fontsize=7, loc="best")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path


def write_figures(results: list[dict], out_dir: Path) -> list[Path]:
    """campaign_methods.png in `out_dir`."""
    return [pareto_figure(results, out_dir / "campaign_methods.png")]
