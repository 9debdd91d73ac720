"""Closed loop of a 7-DoF arm packaged from its URDF (the Franka Panda of example-robot-data):
plant, baseline (a tool circle in front of the arm), safety controller and the 10-capsule human
walking up and reaching in (case P). With the controller the robot itself never closes in on
the human inside dmin and every joint stays within its URDF limits; without it, it does."""

from __future__ import annotations

import numpy as np
import pytest

from corobot import campaign_runs, cases
from urdf_truth import PANDA, Pinocchio, urdf_dump


@pytest.fixture(scope="module")
def runs(urdf_fmu_dir):
    """Case P with and without the safety controller."""
    case = cases.CASES["P"]
    return {
        bypass: cases.run_case(case, fmu_dir=urdf_fmu_dir, bypass=bypass)
        for bypass in (False, True)
    }


def robot_closing(result, urdf_fmu_dir) -> int:
    robot = campaign_runs.controller_robot(str(urdf_fmu_dir), "panda")
    return campaign_runs.robot_closing_steps(result, robot, cases.metrics(result)["dmin"])


def test_no_robot_caused_approach_inside_dmin(runs, urdf_fmu_dir):
    safe, bypass = cases.metrics(runs[False]), cases.metrics(runs[True])
    closing = {b: robot_closing(runs[b], urdf_fmu_dir) for b in (False, True)}
    print(
        f"with controller: min d {safe['min_d']:.3f} m, {safe['steps_below_dmin']} steps "
        f"below dmin, {closing[False]} robot-caused; without: min d {bypass['min_d']:.3f} m, "
        f"{bypass['steps_below_dmin']} steps below, {closing[True]} robot-caused"
    )
    assert closing[False] == 0
    # The scenario is a real test: without the controller the arm hits the human.
    assert bypass["steps_below_dmin"] > 0 and closing[True] > 0
    assert safe["share_active"] > 0.0


def test_joint_limits_of_the_urdf_are_kept(runs):
    truth = Pinocchio(PANDA, urdf_dump(PANDA, [], [])["joints"])
    result = runs[False]
    q = np.array([result.role("ArmPlant", f"q[{j}]") for j in range(1, 8)])
    dq = np.array([result.role("ArmPlant", f"dq[{j}]") for j in range(1, 8)])
    lo, hi = truth.model.lowerPositionLimit, truth.model.upperPositionLimit
    print(
        "closest approach to a position limit (rad):",
        np.minimum(q.min(axis=1) - lo, hi - q.max(axis=1)).round(4),
    )
    assert np.all(q.min(axis=1) >= lo - 1e-9) and np.all(q.max(axis=1) <= hi + 1e-9)
    assert np.all(np.abs(dq).max(axis=1) <= truth.model.velocityLimit + 1e-9)


def test_the_arm_does_its_work_when_the_human_is_away(runs):
    # Tracking error of the tool circle while the human is far (before it walks in).
    assert cases.rms_tracking_error_far(runs[False]) < 0.01
