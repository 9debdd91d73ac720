"""The paper's two case studies as SSP systems, their runs and their summary metrics.

Case A: planar 2-link arm (torque input) + a disk human (the paper's Fig. 10 setting).
Case B: Fanuc M16iB (acceleration input) + the 10-capsule human walking the authors' ellipse
(Fig. 13 setting).
Case P: the Franka Panda (7 DoF) packaged from its URDF (`package_fmus --urdf`, acceleration
input) + the 10-capsule human walking up to it and reaching in; its FMUs are not among the
built-in ones, so the FMU directory must hold them (see the README).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from . import ssp
from .cosim import CoSimResult, CoSimulation

REPO_ROOT = Path(__file__).resolve().parents[2]
SSP_DIR = REPO_ROOT / "ssp"
DEFAULT_FMU_DIR = REPO_ROOT / "target" / "fmu"


@dataclass(frozen=True)
class Case:
    """One case study: robot, human, system file, default duration."""

    key: str
    robot: str
    human: str
    joints: int
    capsules: int
    duration: float
    #: Item of the Human FMU's `Scenario` enumeration the case runs.
    human_scenario: str
    title: str
    #: Controller parameters the case sets (beyond the FMU's defaults).
    controller_parameters: tuple = ()
    #: Baseline and human parameters the case sets.
    baseline_parameters: tuple = ()
    human_parameters: tuple = ()

    @property
    def ssd(self) -> Path:
        """The committed system description of this case."""
        return SSP_DIR / f"case_{self.key.lower()}_{self.robot}.ssd"


CASES = {
    "A": Case(
        "A", "planar2", "disk", 2, 1, 60.0, "ellipse", "Case A: planar 2-link arm, disk human"
    ),
    # One lap of the ellipse at 0.4 rad/s takes 15.7 s: 30 s is about two laps.
    "B": Case(
        "B",
        "m16ib",
        "body10",
        6,
        10,
        30.0,
        "ellipse",
        "Case B: Fanuc M16iB, 10-capsule human, ellipse walk",
    ),
    # The Panda reaches 0.86 m: its tool circle sits in front of it at table height, and the
    # human walks in from 3 m on +x, stops 0.9 m from the base and reaches into the circle.
    "P": Case(
        "P",
        "panda",
        "body10",
        7,
        10,
        12.0,
        "approach",
        "Case P: Franka Panda from URDF, 10-capsule human walking in",
        baseline_parameters=(
            ("path_center[1]", 0.45),
            ("path_center[2]", 0.0),
            ("path_center[3]", 0.45),
            ("path_radius", 0.15),
            ("path_period", 6.0),
        ),
        human_parameters=(("center_x", 0.0), ("center_y", 0.0)),
    ),
}

#: Component names used in the case systems.
PLANT, HUMAN, BASELINE, CONTROLLER = "plant", "human", "baseline", "controller"


def case_system(case: Case) -> ssp.System:
    """The SSP system of a case: four FMUs wired by the variable contract of DESIGN.md."""
    n, h = case.joints, case.capsules
    joints = [f"[{j}]" for j in range(1, n + 1)]
    human_vars = [
        f"human[{i}].{f}[{k}]"
        for i in range(1, h + 1)
        for f in ("a", "b", "va", "vb")
        for k in (1, 2, 3)
    ]
    conns = []
    for j in joints:
        for sig in ("q", "dq"):
            conns.append(ssp.Connection(PLANT, sig + j, BASELINE, sig + j))
            conns.append(ssp.Connection(PLANT, sig + j, CONTROLLER, sig + j))
        conns.append(ssp.Connection(BASELINE, "u_ref" + j, CONTROLLER, "u_ref" + j))
        conns.append(ssp.Connection(CONTROLLER, "u" + j, PLANT, "u" + j))
    conns += [ssp.Connection(HUMAN, v, CONTROLLER, v) for v in human_vars]

    def real(names, kind):
        return [ssp.Connector(x, kind, "Real") for x in names]

    components = [
        ssp.Component(
            PLANT,
            f"ArmPlant_{case.robot}.fmu",
            real(["u" + j for j in joints], "input")
            + real([s + j for s in ("q", "dq") for j in joints], "output"),
        ),
        ssp.Component(
            HUMAN,
            f"Human_{case.human}.fmu",
            real(human_vars, "output"),
            {"scenario": ssp.EnumerationItem(case.human_scenario), **dict(case.human_parameters)},
        ),
        ssp.Component(
            BASELINE,
            f"Baseline_{case.robot}.fmu",
            real([s + j for s in ("q", "dq") for j in joints], "input")
            + real(["u_ref" + j for j in joints], "output"),
            dict(case.baseline_parameters),
        ),
        ssp.Component(
            CONTROLLER,
            f"SafetyController_{case.robot}.fmu",
            real([s + j for s in ("q", "dq", "u_ref") for j in joints] + human_vars, "input")
            + real(["u" + j for j in joints], "output"),
            dict(case.controller_parameters),
        ),
    ]
    return ssp.System(
        f"case_{case.key.lower()}_{case.robot}", components, conns, 0.0, case.duration
    )


def write_case_ssds() -> list[Path]:
    """Regenerate the committed `ssp/*.ssd` files from `case_system`."""
    paths = []
    for case in CASES.values():
        ssp.write_ssd(
            case_system(case),
            case.ssd,
            comment=(
                f"{case.title}. Generated by corobot.cases.write_case_ssds(); component "
                "sources are FMU file names relative to the FMU directory given to the master "
                "(option fmu-dir, default target/fmu)."
            ),
        )
        paths.append(case.ssd)
    return paths


def run_case(
    case: Case,
    fmu_dir=DEFAULT_FMU_DIR,
    bypass=False,
    duration=None,
    parameters=None,
    system: ssp.System | None = None,
) -> CoSimResult:
    """Run one case (with the safety controller, or bypassed) from its committed .ssd, or
    from `system` when given (e.g. `case_system(case)` where the .ssd files are not at hand)."""
    system = system if system is not None else ssp.parse_ssd(case.ssd)
    sim = CoSimulation(system, fmu_dir, bypass=bypass, parameters=parameters)
    try:
        return sim.run(duration if duration is not None else system.stop_time)
    finally:
        sim.free()


# ---------------------------------------------------------------- metrics

#: Human "far" for the tracking-error metric: distance above this for the whole settle window.
FAR_DISTANCE_M = 0.5
FAR_SETTLE_S = 1.0


def goals_reached(result: CoSimResult) -> int | None:
    """Number of goal switches of the baseline (its `goal_index` increments); None without one."""
    if not result.has("Baseline", "goal_index"):
        return None
    gi = result.role("Baseline", "goal_index")
    return int(np.count_nonzero(np.diff(gi) > 0))


def far_mask(result: CoSimResult, far=FAR_DISTANCE_M, settle=FAR_SETTLE_S) -> np.ndarray:
    """Steps where d has stayed above `far` (m) for the last `settle` (s), and the safety
    controller has been passive over that window."""
    d = result.role("SafetyController", "d")
    status = result.role("SafetyController", "status")
    passive = result.enumeration("SafetyController", "status").pass_through
    h = float(result.time[1] - result.time[0]) if len(result.time) > 1 else 1.0
    window = max(1, int(round(settle / h)))
    ok = (d > far) & (status == passive)
    run = np.zeros(len(d), dtype=int)
    for k in range(len(d)):
        run[k] = run[k - 1] + 1 if ok[k] and k > 0 else int(ok[k])
    return run >= window


def rms_tracking_error_far(result: CoSimResult) -> float | None:
    """RMS of the baseline's tracking_error (m) over the far steps; None without the signal."""
    if not result.has("Baseline", "tracking_error"):
        return None
    mask = far_mask(result)
    if not mask.any():
        return float("nan")
    e = result.role("Baseline", "tracking_error")[mask]
    return float(np.sqrt(np.mean(e**2)))


def metrics(result: CoSimResult) -> dict:
    """Summary numbers of one run."""
    d = result.role("SafetyController", "d")
    status = result.role("SafetyController", "status")
    passive = result.enumeration("SafetyController", "status").pass_through
    dmin = float(result.parameter("SafetyController", "dmin"))
    us = result.safety_step_ns / 1e3
    return {
        "dmin": dmin,
        "min_d": float(np.min(d)),
        "steps": int(len(d)),
        "steps_below_dmin": int(np.count_nonzero(d < dmin)),
        "share_active": float(np.mean(result.role("SafetyController", "active") != 0)),
        "share_modified": float(np.mean(status != passive)),
        "goals_reached": goals_reached(result),
        "rms_tracking_far": rms_tracking_error_far(result),
        "safety_us_mean": float(np.mean(us)),
        "safety_us_max": float(np.max(us)),
        "safety_us_median": float(np.median(us)),
        "safety_us_p99": float(np.percentile(us, 99)),
    }


def format_table(rows: list[dict], columns: list[tuple[str, str, str]]) -> str:
    """A Markdown table: columns are (key, header, format)."""
    head = "| " + " | ".join(h for _, h, _ in columns) + " |"
    rule = "|" + "|".join("---" for _ in columns) + "|"
    body = []
    for r in rows:
        cells = []
        for key, _, fmt in columns:
            v = r.get(key)
            cells.append("-" if v is None else (fmt.format(v) if fmt else str(v)))
        body.append("| " + " | ".join(cells) + " |")
    return "\n".join([head, rule, *body])


def columns(fmt: str, **headers: str) -> list[tuple[str, str, str]]:
    """Table columns that share the format `fmt`, as `key="header"`, in that order."""
    return [(key, header, fmt) for key, header in headers.items()]


SUMMARY_COLUMNS = [
    *columns("", case="case", mode="mode"),
    *columns("{:g}", dt_ms="dt (ms)"),
    *columns("{:.3f}", min_d="min d (m)", min_d_independent="min d, independent (m)"),
    *columns("{:.2f}", dmin="dmin (m)"),
    *columns(
        "{}",
        steps_below_dmin="steps d < dmin",
        steps_robot_caused="robot-caused steps",
        joint_limit_excursions="joint-limit excursions",
        steps="steps",
    ),
    *columns("{:.1%}", share_active="share active"),
    *columns("{}", goals_reached="goals reached"),
    *columns("{:.4f}", rms_tracking_far="RMS tracking error, human far (m)"),
    *columns(
        "{:.1f}", safety_us_mean="safety step mean (µs)", safety_us_max="safety step max (µs)"
    ),
]
