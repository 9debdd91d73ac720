"""Two Human FMUs feed one `SafetyController_m16ib_h2` (`package_fmus --humans 2`) in closed
loop with the m16ib plant and baseline: human 1 drives `human[1..10]`, human 2
`human[11..20]`, on different scenarios. The controller's `d` is checked against an
independent numpy computation of every capsule pair on every step, and the run with the
controller against the bypassed one."""

from __future__ import annotations

import numpy as np
import pytest

from conftest import FMU_DIR, fmu_path
from corobot import geometry, ssp
from corobot.cosim import CoSimulation
from corobot.safety_metrics import pair_distances, robot_caused_steps

JOINTS = 6
CAPSULES = 10
#: Sim time (s): both humans come near the arm in that time.
DURATION_S = 6.0
#: Human 1 walks the paper's ellipse (case B); human 2 walks in from 3 m and reaches towards
#: the arm (case P's scenario): bypassed, the arm runs into human 2.
HUMANS = (
    ("human1", {"scenario": ssp.EnumerationItem("ellipse")}),
    ("human2", {"scenario": ssp.EnumerationItem("approach")}),
)


def two_human_system() -> ssp.System:
    """Plant, baseline, two body10 humans and the `_h2` controller, wired by the contract."""
    joints = [f"[{j}]" for j in range(1, JOINTS + 1)]
    fields = [(f, k) for f in ("a", "b", "va", "vb") for k in (1, 2, 3)]

    def human_vars(first: int) -> list[str]:
        return [f"human[{i}].{f}[{k}]" for i in range(first, first + CAPSULES) for f, k in fields]

    conns = []
    for j in joints:
        for sig in ("q", "dq"):
            conns.append(ssp.Connection("plant", sig + j, "baseline", sig + j))
            conns.append(ssp.Connection("plant", sig + j, "controller", sig + j))
        conns.append(ssp.Connection("baseline", "u_ref" + j, "controller", "u_ref" + j))
        conns.append(ssp.Connection("controller", "u" + j, "plant", "u" + j))
    for h, (name, _) in enumerate(HUMANS):
        for own, wired in zip(human_vars(1), human_vars(1 + CAPSULES * h), strict=True):
            conns.append(ssp.Connection(name, own, "controller", wired))

    def real(names, kind):
        return [ssp.Connector(x, kind, "Real") for x in names]

    state = [s + j for s in ("q", "dq") for j in joints]
    components = [
        ssp.Component(
            "plant",
            "ArmPlant_m16ib.fmu",
            real(["u" + j for j in joints], "input") + real(state, "output"),
        ),
        *[
            ssp.Component(name, "Human_body10.fmu", real(human_vars(1), "output"), params)
            for name, params in HUMANS
        ],
        ssp.Component(
            "baseline",
            "Baseline_m16ib.fmu",
            real(state, "input") + real(["u_ref" + j for j in joints], "output"),
        ),
        ssp.Component(
            "controller",
            "SafetyController_m16ib_h2.fmu",
            real(state + ["u_ref" + j for j in joints] + human_vars(1) + human_vars(11), "input")
            + real(["u" + j for j in joints], "output"),
        ),
    ]
    return ssp.System("two_humans_m16ib", components, conns, 0.0, DURATION_S)


def run(bypass: bool):
    """One run of the two-human system (with the controller, or bypassed)."""
    for name in ("ArmPlant_m16ib", "Baseline_m16ib", "Human_body10", "SafetyController_m16ib_h2"):
        fmu_path(name)
    sim = CoSimulation(two_human_system(), FMU_DIR, bypass=bypass)
    try:
        return sim.run(DURATION_S)
    finally:
        sim.free()


def independent_distances(result):
    """Every pair's signed distance (steps, 6 robot capsules, 20 human capsules) from the
    recorded plant joints and both humans' capsules, and each pair's dmin (pairs,)."""
    robot = geometry.load_robot(fmu_path("SafetyController_m16ib_h2"))
    q = np.column_stack([result.signals[f"plant.q[{j}]"] for j in range(1, JOINTS + 1)])
    ra, rb, rr = robot.capsules_world_batch(q)

    def endpoints(end: str) -> np.ndarray:
        per_human = [
            np.stack(
                [
                    np.column_stack(
                        [result.signals[f"{name}.human[{i}].{end}[{k}]"] for k in (1, 2, 3)]
                    )
                    for i in range(1, CAPSULES + 1)
                ],
                axis=1,
            )
            for name, _ in HUMANS
        ]
        return np.concatenate(per_human, axis=1)

    controller = result.parameter_values["controller"]
    radius = np.array([float(controller[f"human[{i}].radius"]) for i in range(1, 21)])
    own = np.array([float(controller[f"human[{i}].dmin"]) for i in range(1, 21)])
    dmin = np.tile(np.maximum(float(controller["dmin"]), own), ra.shape[1])
    return ra, rb, rr, endpoints("a"), endpoints("b"), radius, dmin


@pytest.fixture(scope="module")
def runs():
    """The run with the controller and the bypassed one."""
    return run(bypass=False), run(bypass=True)


def test_controller_distance_is_the_exact_distance_of_the_critical_pair(runs):
    result, _ = runs
    ra, rb, rr, ha, hb, hr, dmin = independent_distances(result)
    flat = pair_distances(ra, rb, rr, ha, hb, hr).reshape(len(result.time), -1)
    critical = np.argmin(flat / dmin, axis=1)
    exact = flat[np.arange(len(critical)), critical]
    d = result.signals["controller.d"]
    np.testing.assert_allclose(d, exact, rtol=0, atol=1e-12)
    # Both humans are seen: the critical capsule is of human 1 at some steps, human 2 at others.
    human = result.signals["controller.critical_human"]
    assert (human <= CAPSULES).any() and (human > CAPSULES).any(), np.unique(human)


def test_controller_keeps_both_humans_clear_and_the_bypass_does_not(runs):
    safe, bypassed = runs
    step = float(safe.time[1] - safe.time[0])
    summary = []
    for result in runs:
        ra, rb, rr, ha, hb, hr, dmin = independent_distances(result)
        now = pair_distances(ra, rb, rr, ha, hb, hr)
        moved = pair_distances(ra[1:], rb[1:], rr, ha[:-1], hb[:-1], hr)
        steps = now.shape[0]
        flat = now.reshape(steps, -1)
        caused = robot_caused_steps(flat, moved.reshape(steps - 1, -1), dmin, step)
        below = int(np.count_nonzero((flat < dmin).any(axis=1)))
        summary.append((float(flat.min()), below, caused))
    (safe_min, safe_below, safe_caused), (bypass_min, bypass_below, bypass_caused) = summary
    print(f"with the controller: {summary[0]}; bypassed: {summary[1]}")
    assert safe_below == 0 or safe_caused == 0, summary
    # The bypass gets closer, inside dmin, and by the robot's own motion: the check can fail.
    assert bypass_min < safe_min, summary
    assert bypass_below > 0 and bypass_caused > 0, summary
    assert (safe.signals["controller.status"] > 0).any()
