"""SafetyController_m16ib alone under fmpy.simulate_fmu: the robot held still at home, the
reference 10-capsule human walking straight at it, checked against an independent numpy
computation of distance, its rate, the safety index and the effect of the modified control."""

import math

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu

from conftest import fmu_path
from corobot import enumerations
from corobot.geometry import Capsule, body10_capsules, closest_points_segments, load_robot
from helpers import walking_human

HOME = [0.0, math.pi / 2, 0.0, 0.0, -math.pi / 2, math.pi]
SPEED = 1.0  # m/s along -x
START_X = 3.0  # m
STOP_TIME = 1.6  # s: the human is still clear of the robot (contact would be at x ~ 1.35 m)


@pytest.fixture(scope="module")
def run():
    path = fmu_path("SafetyController_m16ib")
    md = read_model_description(str(path))
    start = {v.name: v.start for v in md.modelVariables}
    robot = load_robot(path)
    assert np.allclose(robot.home, HOME)
    h = float(start["dt"])
    tool = robot.capsules_world(HOME)[-1].a
    # Baseline pushing the tool toward the human (+x): u_ref = 3 J^T e_x / |J^T e_x|.
    push = robot.point_jacobian(HOME, robot.n, tool).T @ np.array([1.0, 0.0, 0.0])
    u_ref = 3.0 * push / np.linalg.norm(push)
    times = np.arange(0.0, STOP_TIME + h / 2, h)
    inputs = [v.name for v in md.modelVariables if v.causality == "input"]
    rows = []
    for t in times:
        values = {f"q[{j + 1}]": HOME[j] for j in range(6)}
        values.update({f"dq[{j + 1}]": 0.0 for j in range(6)})
        values.update({f"u_ref[{j + 1}]": u_ref[j] for j in range(6)})
        values.update(walking_human(START_X - SPEED * t, SPEED))
        rows.append(tuple([t] + [values[n] for n in inputs]))
    signals = np.array(rows, dtype=[("time", np.float64)] + [(n, np.float64) for n in inputs])
    outputs = [v.name for v in md.modelVariables if v.causality == "output"]
    # Record the inputs too: every row then holds exactly the inputs its outputs answer.
    result = simulate_fmu(
        str(path),
        start_time=0.0,
        stop_time=times[-1],
        step_size=h,
        output_interval=h,
        input=signals,
        output=outputs + inputs,
        start_values={
            "velocity_source": int(enumerations.of_variable(md, "velocity_source").measured)
        },
    )
    return result, robot, start, u_ref


def human_caps(row, radii):
    return [
        Capsule(
            np.array([row[f"human[{i}].a[{k}]"] for k in (1, 2, 3)]),
            np.array([row[f"human[{i}].b[{k}]"] for k in (1, 2, 3)]),
            radii[i - 1],
        )
        for i in range(1, 11)
    ]


def oracle(row, robot, radii):
    """(d, d_dot, critical robot, critical human, gap to the second-best pair, n, robot point)."""
    q = [row[f"q[{j}]"] for j in range(1, 7)]
    pairs = []
    for ri, rc in enumerate(robot.capsules_world(q), start=1):
        for hi, hc in enumerate(human_caps(row, radii), start=1):
            cr, ch, _, _ = closest_points_segments(rc.a, rc.b, hc.a, hc.b)
            dist = float(np.linalg.norm(ch - cr))
            pairs.append((dist - rc.radius - hc.radius, ri, hi, cr, ch, dist))
    pairs.sort(key=lambda p: p[0])
    d, ri, hi, cr, ch, dist = pairs[0]
    n = (ch - cr) / dist
    v_human = np.array([row[f"human[{hi}].va[{k}]"] for k in (1, 2, 3)])  # a rigid translation
    return d, float(n @ v_human), ri, hi, pairs[1][0] - d, n, cr


def test_human_radii_parameters_are_the_reference_ones(run):
    _, _, start, _ = run
    reference = [c.radius for c in body10_capsules()]
    assert [float(start[f"human[{i}].radius"]) for i in range(1, 11)] == reference


def test_distance_rate_and_critical_pair_match_numpy(run):
    result, robot, start, _ = run
    radii = [float(start[f"human[{i}].radius"]) for i in range(1, 11)]
    for row in result:
        d, d_dot, ri, hi, gap, _, _ = oracle(row, robot, radii)
        assert abs(row["d"] - d) < 1e-9, (row["time"], row["d"], d)
        assert abs(row["d_dot"] - d_dot) < 1e-9, (row["time"], row["d_dot"], d_dot)
        if gap > 1e-9:
            assert (row["critical_robot"], row["critical_human"]) == (ri, hi)


def test_phi_is_the_papers_index(run):
    result, _, start, _ = run
    gamma, k_d = float(start["gamma"]), float(start["k_d"])
    for row in result:
        hi = int(row["critical_human"])
        dmin = float(start.get(f"human[{hi}].dmin", start["dmin"]))
        # The signed square d |d| is the paper's d^2 for d >= 0 and keeps growing with overlap.
        phi = dmin**2 * (1 + gamma) - row["d"] * abs(row["d"]) - k_d * row["d_dot"]
        assert abs(row["phi"] - phi) < 1e-9, (row["time"], row["phi"], phi)


def test_controller_switches_on_and_pushes_the_robot_away(run):
    result, robot, start, u_ref = run
    radii = [float(start[f"human[{i}].radius"]) for i in range(1, 11)]
    k_d, dt, eta = float(start["k_d"]), float(start["dt"]), float(start["eta"])
    # The forward look-ahead: `horizon`, 0 meaning the slowest joint's stopping time from its
    # speed limit at its input bound; never shorter than dt.
    stopping = max(float(start[f"dq_max[{j}]"]) / float(start[f"u_max[{j}]"]) for j in range(1, 7))
    h = max(float(start["horizon"]) or stopping, dt)
    active = result["active"].astype(bool)
    status = result["status"]
    codes = enumerations.of_variable(fmu_path("SafetyController_m16ib"), "status")
    assert not active[0], "the human starts 1.6 m away: nothing to do"
    assert active.any(), "the human walks at the robot at 1 m/s: the controller must act"
    assert np.all(active == (status != codes.pass_through))
    modified = np.flatnonzero(status == codes.modified)
    assert len(modified) > 0
    for k in modified:
        row = result[k]
        d, d_dot, ri, _, _, n, cr = oracle(row, robot, radii)
        jac = robot.point_jacobian(HOME, robot.capsules[ri - 1]["link"], cr)
        u = np.array([row[f"u[{j}]"] for j in range(1, 7)])
        toward_with_u, toward_with_ref = n @ (jac @ u), n @ (jac @ u_ref)
        # The modified control accelerates the critical robot point less toward the human.
        assert toward_with_u < toward_with_ref, (row["time"], toward_with_u, toward_with_ref)
        # Forward-looking criterion, to first order: phi(t + h) = phi + h phi' <= -eta h with u
        # (eq. 9's margin over the look-ahead), while u_ref would have made it non-negative.
        centre = d + radii[int(row["critical_human"]) - 1] + robot.capsules[ri - 1]["radius"]
        tangential = max(SPEED**2 - d_dot**2, 0.0) / centre

        def next_phi(control):
            d_ddot = -(n @ (jac @ control)) + tangential
            return row["phi"] + h * (-2.0 * abs(d) * d_dot - k_d * d_ddot)

        assert next_phi(u) <= -eta * h + 1e-9, (row["time"], next_phi(u))
        assert next_phi(u_ref) > 0.0, (row["time"], next_phi(u_ref))
        # Inside the unsafe set with little sliding of the closest points, that requires
        # pushing the robot point away from the human.
        if row["phi"] >= 0.0 and tangential < 2.0 * d * abs(d_dot) / k_d:
            assert toward_with_u < 0.0, (
                f"t={row['time']}: the critical robot point still accelerates toward the human"
            )
        for j in range(6):
            assert abs(u[j]) <= float(start[f"u_max[{j + 1}]"]) + 1e-9
    for row in result[~active]:
        u = np.array([row[f"u[{j}]"] for j in range(1, 7)])
        assert np.array_equal(u, u_ref), "pass-through must be exact"
