"""The falsifier's hindsight programme (corobot.hindsight): its least worst closing speed
against a closed form (an acceleration robot and one pair: every constraint is a per-joint
interval, so the optimum is a corner), against a grid over the torque box of planar2 (two
pairs), its control map against numerical integration of the REFERENCE.md dynamics, and the
classification it feeds: an arm at its best braking input is outside the guarantee, the same
arm coasting is not."""

from __future__ import annotations

import math

import numpy as np
import pytest

from conftest import fmu_path
from corobot import geometry, hindsight, safety_metrics, stl

V_TOL = stl.V_TOL_M_S


def shipped_robot(name):
    return geometry.load_robot(fmu_path(f"SafetyController_{name}"))


def joint_intervals(arm, sample):
    """Per joint of an acceleration robot, the admissible inputs: box, speed limit and
    viability, each an interval (the closed form's own reading of the constraints)."""
    lo, hi = -arm.u_max.copy(), arm.u_max.copy()
    h = sample.h
    for j in range(len(lo)):
        v = sample.dq[j]
        lo[j] = max(lo[j], (-arm.dq_max[j] - v) / h)
        hi[j] = min(hi[j], (arm.dq_max[j] - v) / h)
        d = arm.u_max[j]
        for sign, room in ((1, arm.q_max[j] - sample.q[j]), (-1, sample.q[j] - arm.q_min[j])):
            c = room - 0.5 * sign * v * h
            if c < 0:
                continue
            top = 2 * d * c / (d * h + math.sqrt((d * h) ** 2 + 2 * d * c))
            if sign > 0:
                hi[j] = min(hi[j], (top - v) / h)
            else:
                lo[j] = max(lo[j], (-top - v) / h)
    return lo, hi


def test_one_pair_of_an_acceleration_robot_meets_the_closed_form():
    robot = shipped_robot("m16ib")
    arm = hindsight.ArmModel.from_description(robot.description)
    rng = np.random.default_rng(3)
    checked = 0
    for _ in range(60):
        h = rng.choice([0.001, 0.01, 0.05])
        q = rng.uniform(arm.q_min * 0.9, arm.q_max * 0.9)
        dq = rng.uniform(-arm.dq_max, arm.dq_max) * 0.9
        u = rng.uniform(-arm.u_max, arm.u_max)
        q_next = q + h * dq + 0.5 * h * h * u
        sample = hindsight.Sample(q, dq, u, q_next, dq + h * u, h)
        g = rng.normal(size=(1, len(q)))
        v = np.array([rng.uniform(0.0, 1.0)])
        lo, hi = joint_intervals(arm, sample)
        if np.any(lo > hi):
            continue
        answer = hindsight.least_worst_closing(arm, sample, g, v)
        assert answer is not None
        # v(u) = v + c.u_k - c.u with c = h/2 g: least at u_j = hi_j where c_j > 0.
        c = 0.5 * h * g[0]
        best = np.where(c > 0, hi, lo)
        closed_form = v[0] + c @ u - c @ best
        assert answer[0] == pytest.approx(closed_form, abs=1e-7 * (1 + abs(closed_form)))
        checked += 1
    assert checked > 40


def planar2_sample(rng, h, arm):
    q = rng.uniform(-2.5, 2.5, 2)
    dq = rng.uniform(-0.9, 0.9, 2)
    u = rng.uniform(-arm.u_max, arm.u_max)
    a, b = arm.control_map(q, dq)
    acc = a @ u + b
    return hindsight.Sample(q, dq, u, q + h * dq + 0.5 * h * h * acc, dq + h * acc, h)


def test_two_pairs_of_planar2_meet_a_grid_over_the_torque_box():
    robot = shipped_robot("planar2")
    arm = hindsight.ArmModel.from_description(robot.description)
    rng = np.random.default_rng(5)
    grid = np.stack(np.meshgrid(np.linspace(-1, 1, 161), np.linspace(-1, 1, 161)), -1)
    grid = grid.reshape(-1, 2) * arm.u_max
    for _ in range(12):
        h = float(rng.choice([0.01, 0.05]))
        sample = planar2_sample(rng, h, arm)
        g = rng.normal(size=(2, 2)) * 0.3
        v = rng.uniform(0.0, 0.5, 2)
        answer = hindsight.least_worst_closing(arm, sample, g, v)
        a, _ = arm.control_map(sample.q, sample.dq)
        next_speed = sample.dq_next[None] + h * (grid - sample.u) @ a.T
        limit = arm.dq_max * (1 + hindsight.TORQUE_SPEED_TOLERANCE)
        admissible = np.all(np.abs(next_speed) <= limit, axis=1)
        if not admissible.any():
            assert answer is None
            continue
        c = 0.5 * h * g @ a  # (pairs, n): v_p(u) = v_p - c_p . (u - u_k)
        worst = np.max(v[None] - (grid - sample.u) @ c.T, axis=1)
        grid_best = worst[admissible].min()
        assert answer is not None
        # The programme's optimum is at or below the grid's, by at most the grid's resolution.
        spacing = np.abs(c).sum() * arm.u_max.max() * 2 / 160
        assert grid_best - spacing - 1e-9 <= answer[0] <= grid_best + 1e-9


def rk4_next(arm, q, dq, tau, h, steps=50):
    """The state after h under the held torque, by RK4 on the REFERENCE.md dynamics."""

    def f(x):
        mass, bias = hindsight.planar2_dynamics(arm.dynamics, x[:2], x[2:])
        return np.concatenate([x[2:], np.linalg.solve(mass, tau - bias)])

    x, dt = np.concatenate([q, dq]), h / steps
    for _ in range(steps):
        k1 = f(x)
        k2 = f(x + 0.5 * dt * k1)
        k3 = f(x + 0.5 * dt * k2)
        k4 = f(x + dt * k3)
        x = x + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    return x[:2], x[2:]


def test_the_first_order_posture_of_planar2_follows_its_dynamics():
    robot = shipped_robot("planar2")
    arm = hindsight.ArmModel.from_description(robot.description)
    rng = np.random.default_rng(11)
    for _ in range(10):
        h = 0.05
        q, dq = rng.uniform(-2.5, 2.5, 2), rng.uniform(-1, 1, 2)
        u = rng.uniform(-arm.u_max, arm.u_max)
        q_next, dq_next = rk4_next(arm, q, dq, u, h)
        sample = hindsight.Sample(q, dq, u, q_next, dq_next, h)
        other = rng.uniform(-arm.u_max, arm.u_max)
        truth, _ = rk4_next(arm, q, dq, other, h)
        moved = hindsight.next_posture(arm, sample, other)
        # The map is taken at the sample's start: its error, at the arm's reach of 0.535 m
        # over the sample, is within half the slack the programme's answer is granted.
        bound = 0.5 * hindsight.HINDSIGHT_SLACK_M_S * h / 0.535
        assert np.abs(moved - truth).max() < bound, (moved, truth)
        assert np.abs(moved - q_next).max() > 10 * np.abs(moved - truth).max()


def test_an_arm_at_its_best_brake_is_outside_the_guarantee_and_a_coasting_one_is_not():
    robot = shipped_robot("planar2")
    arm = hindsight.ArmModel.from_description(robot.description)
    h = 0.05
    q0, dq0 = np.array([0.5, 0.8]), np.array([0.9, 0.9])
    # A disk centred on the elbow link's tip where it will be a sample on: inside dmin, in
    # the way of the arm's motion.
    _, rb, _ = robot.capsules_world_batch(np.array([q0 + h * dq0]))
    human_a = human_b = rb[0, 1][None]
    human_r = np.array([0.05])

    def run(u):
        """Closing speed of the worst pair below dmin, the allowance, the programme's least
        worst closing and its input, for input u held over the sample on the dynamics."""
        q1, dq1 = rk4_next(arm, q0, dq0, u, h)
        s = synthetic_signals(robot, np.array([q0, q1]), (human_a, human_b, human_r), h)
        s.allowed, s.least_closing = hindsight.allowed_closing(
            robot, (s.q, np.array([dq0, dq1]), np.array([u, u])), s.contacts, s, V_TOL
        )
        below = s.d_now[0] < s.dmin
        assert below.any()
        return float(s.closing_speed[0][below].max()), float(s.allowed[0]), s

    coast_closing, coast_allowed, s = run(np.zeros(2))
    assert coast_closing > coast_allowed > V_TOL  # robot-caused: it could have braked
    # The programme's own input, played on the dynamics: what the witness measured.
    coast = np.zeros(2)
    best = best_input(robot, arm, s, (q0, dq0, coast), rk4_next(arm, q0, dq0, coast, h))
    brake_closing, brake_allowed, _ = run(best)
    assert brake_closing > V_TOL  # it still closes: the human stands in its way
    assert brake_closing <= brake_allowed  # and that is outside the guarantee
    assert s.least_closing[0] < coast_closing - 0.05


def synthetic_signals(robot, q, human, h):
    """`stl.Signals` of a robot at postures q (K, n) against fixed human capsules, as
    `stl.signals` builds them from a run, with the contacts kept under `contacts`."""
    ha, hb = (np.repeat(x[None], len(q), 0) for x in human[:2])
    hr = human[2]
    ra, rb, rr = robot.capsules_world_batch(q)
    now, s_robot, normal = safety_metrics.pair_contacts(ra, rb, rr, ha, hb, hr)
    closer = safety_metrics.normal_displacement(
        ra[:-1], rb[:-1], ra[1:], rb[1:], s_robot[:-1], normal[:-1]
    )
    steps, pairs = now.shape[0], now.shape[1] * now.shape[2]
    s = stl.Signals(
        time=np.arange(steps) * h,
        step=h,
        d_now=now.reshape(steps, pairs),
        d_moved=(now[:-1] - closer).reshape(steps - 1, pairs),
        dmin=np.full(pairs, 0.05),
        human_capsules=now.shape[2],
        q=q,
        dq=np.zeros_like(q),
        q_min=np.full(q.shape[1], -np.pi),
        q_max=np.full(q.shape[1], np.pi),
        dq_max=np.ones(q.shape[1]),
        status=np.zeros(steps, int),
    )
    s.contacts = (s_robot.reshape(steps, pairs), normal.reshape(steps, pairs, 3))
    return s


def best_input(robot, arm, s, start_state, next_state):
    """The hindsight programme's input at the signals' first sample, from the state and
    input (q, dq, u) there to the state after it."""
    sample = hindsight.Sample(*start_state, *next_state, s.step)
    pairs = np.flatnonzero(s.d_now[0] < s.dmin)
    separation = hindsight.pair_separation(
        robot, s.q[0], pairs // s.human_capsules, s.contacts[0][0, pairs], s.contacts[1][0, pairs]
    )
    g = hindsight.central_gradients(separation, next_state[0])
    return hindsight.least_worst_closing(arm, sample, g, s.closing_speed[0, pairs])[1]
