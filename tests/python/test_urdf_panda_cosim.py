"""Closed loops of a 7-DoF arm packaged from its URDF (the Franka Panda of example-robot-data):
plant, baseline, safety controller and a human. Acceleration input (case P): a tool circle in
front of the arm and the 10-capsule human walking up and reaching in. Torque input (as
packaging gives a torque robot): joint goals and the disk human walking up. With the
controller the robot itself never closes in on the human inside dmin and every joint stays
within its URDF limits (and the torque arm within the speed limits its controller enforces);
without it, it does close in."""

from __future__ import annotations

import numpy as np
import pytest

from corobot import campaign_runs, cases
from urdf_truth import PANDA, PANDA_TORQUE, Pinocchio, braking_limits, urdf_dump

#: The torque Panda's loop: goal seed 8 sends the bypassed arm down onto the disk human, who
#: walks from 3 m up to 0.9 m from the base; dmin 0.3 m (the disk's default is 0.05 m).
TORQUE_CASE = cases.Case(
    "T",
    "panda_torque",
    "disk",
    7,
    1,
    5.0,
    "approach",
    "Torque Panda from URDF, disk human walking in",
    controller_parameters=(("dmin", 0.3),),
    baseline_parameters=(("goal_seed", 8),),
    human_parameters=(("center_x", 0.0), ("center_y", 0.0)),
)


@pytest.fixture(scope="module")
def runs(urdf_fmu_dir):
    """Case P with and without the safety controller."""
    case = cases.CASES["P"]
    return {
        bypass: cases.run_case(case, fmu_dir=urdf_fmu_dir, bypass=bypass)
        for bypass in (False, True)
    }


@pytest.fixture(scope="module")
def torque_runs(panda_torque_fmus):
    """The torque Panda's loop with and without the safety controller (no committed .ssd: the
    system from its generator)."""
    fmu_dir, _ = panda_torque_fmus
    system = cases.case_system(TORQUE_CASE)
    return {
        bypass: cases.run_case(TORQUE_CASE, fmu_dir=fmu_dir, bypass=bypass, system=system)
        for bypass in (False, True)
    }


def robot_closing(result, urdf_fmu_dir, robot: str = "panda") -> int:
    robot = campaign_runs.controller_robot(str(urdf_fmu_dir), robot)
    return campaign_runs.robot_closing_steps(result, robot, cases.metrics(result)["dmin"])


def joint_extremes(result) -> tuple[np.ndarray, np.ndarray]:
    """Asserts every joint of the run stayed within the Panda's URDF position limits; returns
    the URDF speed limits and every joint's highest speed of the run (rad/s)."""
    truth = Pinocchio(PANDA, urdf_dump(PANDA, [], [])["joints"])
    q = np.array([result.role("ArmPlant", f"q[{j}]") for j in range(1, 8)])
    dq = np.array([result.role("ArmPlant", f"dq[{j}]") for j in range(1, 8)])
    lo, hi = truth.model.lowerPositionLimit, truth.model.upperPositionLimit
    print(
        "closest approach to a position limit (rad):",
        np.minimum(q.min(axis=1) - lo, hi - q.max(axis=1)).round(4),
    )
    assert np.all(q.min(axis=1) >= lo - 1e-9) and np.all(q.max(axis=1) <= hi + 1e-9)
    return truth.model.velocityLimit, np.abs(dq).max(axis=1)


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
    speed_limit, fastest = joint_extremes(runs[False])
    assert np.all(fastest <= speed_limit + 1e-9)


def test_the_arm_does_its_work_when_the_human_is_away(runs):
    # Tracking error of the tool circle while the human is far (before it walks in).
    assert cases.rms_tracking_error_far(runs[False]) < 0.01


def test_the_torque_panda_never_closes_in_on_the_disk_human_inside_dmin(
    torque_runs, panda_torque_fmus
):
    fmu_dir, _ = panda_torque_fmus
    safe, bypass = cases.metrics(torque_runs[False]), cases.metrics(torque_runs[True])
    closing = {b: robot_closing(torque_runs[b], fmu_dir, "panda_torque") for b in (False, True)}
    print(
        f"torque Panda with controller: min d {safe['min_d']:.3f} m, {closing[False]} "
        f"robot-caused steps below dmin; without: min d {bypass['min_d']:.3f} m, "
        f"{closing[True]} robot-caused"
    )
    assert closing[False] == 0
    # The scenario is a real test: without the controller the arm comes down on the human.
    assert closing[True] > 0 and bypass["min_d"] < safe["min_d"]
    assert safe["share_active"] > 0.0


def test_the_torque_panda_keeps_its_joint_limits_and_enforced_speed_limits(torque_runs):
    speed_limit, fastest = joint_extremes(torque_runs[False])
    enforced = np.array(braking_limits(PANDA_TORQUE)["dq_max"])
    print("highest speed over the enforced speed limit:", (fastest / enforced).round(3))
    assert np.all(fastest <= speed_limit + 1e-9)
    # Up to the acceleration's drift within a 10 ms sample (held torque), which the braking
    # bound's torque reserve covers (test_urdf_pinocchio checks braking up to 1.05 times).
    assert np.all(fastest <= 1.05 * enforced)
    # The limit binds: without the controller the baseline drives faster.
    bypassed = torque_runs[True]
    dq = np.array([bypassed.role("ArmPlant", f"dq[{j}]") for j in range(1, 8)])
    assert np.any(np.abs(dq).max(axis=1) > 1.05 * enforced)
