"""Issue 4 acceptance: the two case studies through the Python master, with and without the
safety controller."""

import numpy as np
import pytest

from corobot import campaign_runs, cases, scene
from corobot.geometry import Capsule, load_robot, min_capsule_distance

DURATION = {"A": 40.0, "B": 20.0}


@pytest.fixture(scope="module")
def runs():
    from conftest import FMU_DIR, case_studies

    out = {}
    for key, case in case_studies():
        out[key] = {
            mode: cases.run_case(case, FMU_DIR, bypass=(mode == "bypass"), duration=DURATION[key])
            for mode in ("safe", "bypass")
        }
    return out


@pytest.mark.parametrize("key", ["A", "B"])
def test_with_the_controller_the_distance_stays_above_dmin(runs, key):
    m = cases.metrics(runs[key]["safe"])
    assert m["steps_below_dmin"] == 0, m
    assert m["min_d"] >= m["dmin"], m


@pytest.mark.parametrize("key", ["A", "B"])
def test_without_the_controller_the_human_gets_too_close(runs, key):
    m = cases.metrics(runs[key]["bypass"])
    assert m["min_d"] < m["dmin"], m


@pytest.mark.parametrize("key", ["A", "B"])
def test_controller_acts_only_part_of_the_time(runs, key):
    m = cases.metrics(runs[key]["safe"])
    # Case A: 64% since the pair cull became conservative (rows it used to drop); the bound
    # says the controller is not on all the time.
    assert 0.0 < m["share_active"] < 0.8, m


def test_case_a_reaches_goals(runs):
    assert cases.goals_reached(runs["A"]["safe"]) >= 2


def test_case_b_tracks_the_path_when_the_human_is_far(runs):
    safe = runs["B"]["safe"]
    assert cases.far_mask(safe).sum() > 20, "the human should be far for a while"
    assert cases.rms_tracking_error_far(safe) < 0.02


@pytest.mark.parametrize("key", ["A", "B"])
def test_recorded_distance_matches_numpy_geometry(runs, key):
    """The master wires the controller by name: its d must be the distance of the recorded
    plant posture to the recorded human capsules (Gauss-Seidel: no step of delay)."""
    from conftest import FMU_DIR

    result = runs[key]["safe"]
    robot = load_robot(FMU_DIR / f"SafetyController_{cases.CASES[key].robot}.fmu")
    d = result.role("SafetyController", "d")
    for step in np.linspace(0, len(d) - 1, 25).astype(int):
        rc = scene.robot_capsules(result, robot, step)
        hc = [Capsule(c.a, c.b, c.radius) for c in scene.human_capsules(result, step)]
        assert abs(min_capsule_distance(rc, hc)[0] - d[step]) < 1e-9


def test_bypass_feeds_the_baseline_to_the_plant(runs):
    """In bypass the plant follows u_ref: its trajectory differs from the safe run once the
    controller has acted, and the safe run's u differs from u_ref exactly where active."""
    safe, bypass = runs["A"]["safe"], runs["A"]["bypass"]
    active = safe.role("SafetyController", "active") != 0
    u, u_ref = safe.role("SafetyController", "u[1]"), safe.role("Baseline", "u_ref[1]")
    assert np.all(u[~active] == u_ref[~active])
    first = int(np.argmax(active))
    q_safe, q_bypass = safe.role("ArmPlant", "q[1]"), bypass.role("ArmPlant", "q[1]")
    assert np.array_equal(q_safe[: first + 1], q_bypass[: first + 1])
    assert not np.array_equal(q_safe, q_bypass)


def test_robot_closing_counts_the_robots_own_motion_only(runs):
    """The bypassed baseline tracks its path into the walker: the robot closes in below dmin.
    The same record with the arm frozen in place has the human alone moving: no step counts."""
    import dataclasses

    from conftest import FMU_DIR

    result = runs["B"]["bypass"]
    robot = load_robot(FMU_DIR / "SafetyController_m16ib.fmu")
    dmin = float(result.parameter("SafetyController", "dmin"))
    below = cases.metrics(result)["steps_below_dmin"]
    closing = campaign_runs.robot_closing_steps(result, robot, dmin)
    assert 0 < closing <= below, (closing, below)
    frozen = dict(result.signals)
    for j in range(1, robot.n + 1):
        key = f"{result.roles['ArmPlant']}.q[{j}]"
        frozen[key] = np.full_like(frozen[key], frozen[key][0])
    still = dataclasses.replace(result, signals=frozen)
    assert campaign_runs.robot_closing_steps(still, robot, dmin) == 0
