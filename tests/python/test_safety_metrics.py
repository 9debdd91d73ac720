"""The safety metrics of `corobot.safety_metrics` and the vectorised geometry they use, against
the scalar geometry, brute force and hand-built motions whose answer is known."""

import json
import math
from pathlib import Path

import numpy as np
import pytest

from corobot import geometry, safety_metrics

ROBOTS = Path(__file__).resolve().parents[2] / "robots"


def _random_segments(rng, count):
    """Segment pairs of every kind: general, parallel, collinear, crossing, point-like."""
    p1, q1, p2, q2 = (rng.normal(size=(count, 3)) for _ in range(4))
    kind = rng.integers(0, 5, size=count)
    q2[kind == 1] = p2[kind == 1] + (q1 - p1)[kind == 1] * rng.uniform(
        -2, 2, size=(np.sum(kind == 1), 1)
    )
    p2[kind == 2] = p1[kind == 2] + (q1 - p1)[kind == 2] * 0.5
    q2[kind == 2] = p1[kind == 2] + (q1 - p1)[kind == 2] * 1.5
    q1[kind == 3] = p1[kind == 3]
    q1[kind == 4], q2[kind == 4] = p1[kind == 4], p2[kind == 4]
    return p1, q1, p2, q2


def test_vectorised_segment_distance_equals_the_scalar_one_and_brute_force():
    rng = np.random.default_rng(11)
    p1, q1, p2, q2 = _random_segments(rng, 2000)
    fast = geometry.segment_distances(p1, q1, p2, q2)
    for k in range(len(fast)):
        assert fast[k] == pytest.approx(
            geometry.segment_distance(p1[k], q1[k], p2[k], q2[k]), abs=1e-12
        )
    for k in range(0, len(fast), 50):
        brute = geometry.segment_distance_brute(p1[k], q1[k], p2[k], q2[k])
        assert fast[k] <= brute + 1e-12 and brute - fast[k] < 1e-5


@pytest.mark.parametrize("name", ["m16ib", "planar2"])
def test_batched_capsules_equal_the_per_posture_ones(name):
    robot = geometry.Robot.from_dict(json.loads((ROBOTS / f"{name}.json").read_text()))
    rng = np.random.default_rng(5)
    q = rng.uniform(-math.pi, math.pi, size=(40, robot.n))
    a, b, r = robot.capsules_world_batch(q)
    for k in range(len(q)):
        for i, c in enumerate(robot.capsules_world(q[k])):
            assert np.allclose(a[k, i], c.a, atol=1e-14) and np.allclose(b[k, i], c.b, atol=1e-14)
            assert r[i] == c.radius


def _sphere_motion(step, duration, robot_x, human_x, radius=0.1):
    """A robot sphere and a human sphere on the x axis at positions robot_x(t), human_x(t):
    distances now and with the robot moved one sample on."""
    t = np.arange(0.0, duration + step / 2, step)
    r, h = robot_x(t), human_x(t)
    now = np.abs(h - r) - 2 * radius
    moved = np.abs(h[:-1] - r[1:]) - 2 * radius
    return now[:, None], moved[:, None]


@pytest.mark.parametrize("step", [0.001, 0.01, 0.05])
def test_robot_caused_steps_count_the_robots_approach_at_every_sample_time(step):
    dmin = np.array([0.3])
    # The robot drives at 0.2 m/s into a human standing at 1 m: inside dmin (centre gap 0.5 m)
    # from t = 2.5 s to the end at 4 s (gap 0.2 m).
    now, moved = _sphere_motion(step, 4.0, lambda t: 0.2 * t, lambda t: np.ones_like(t))
    counted = safety_metrics.robot_caused_steps(now, moved, dmin, step)
    expected = 1.5 / step
    assert abs(counted - expected) <= 2, (counted, expected)
    # The same approach at 0.02 m/s is below the closing-speed threshold.
    slow_now, slow_moved = _sphere_motion(
        step, 40.0, lambda t: 0.45 + 0.02 * (t - 30.0).clip(0), lambda t: np.ones_like(t)
    )
    assert safety_metrics.robot_caused_steps(slow_now, slow_moved, dmin, step) == 0
    # A human walking into a robot at rest is never the robot's doing.
    walk_now, walk_moved = _sphere_motion(
        step, 4.0, lambda t: np.zeros_like(t), lambda t: 1.0 - 0.2 * t
    )
    assert np.count_nonzero(walk_now < dmin) > 0
    assert safety_metrics.robot_caused_steps(walk_now, walk_moved, dmin, step) == 0


def test_the_first_step_of_an_entry_is_the_braking_transient():
    dmin = np.array([0.3])
    step = 0.05
    # Robot approaching at 0.5 m/s and entering dmin at step 10, then standing still.
    d = np.concatenate([0.3 + 0.025 * np.arange(10, 0, -1), np.full(10, 0.3 - 0.01)])
    moved = d[1:].copy()
    assert safety_metrics.robot_caused_steps(d[:, None], moved[:, None], dmin, step) == 0
    # Approaching over the sample after the entry: the braking transient, not counted.
    d[11:] = d[10] - 0.025
    assert safety_metrics.robot_caused_steps(d[:, None], d[1:, None], dmin, step) == 0
    # Still approaching over the sample after that: counted.
    d[12:] = d[11] - 0.025
    assert safety_metrics.robot_caused_steps(d[:, None], d[1:, None], dmin, step) == 1


def test_joint_limit_excursions_count_steps_with_any_joint_outside():
    rng = np.random.default_rng(2)
    q_min, q_max = np.array([-1.0, 0.0, -2.0]), np.array([1.0, 3.0, 2.0])
    q = rng.uniform(q_min, q_max, size=(500, 3))
    outside = rng.random(500) < 0.1
    joint = rng.integers(0, 3, size=500)
    for k in np.flatnonzero(outside):
        j = joint[k]
        q[k, j] = q_max[j] + 1e-6 if rng.random() < 0.5 else q_min[j] - 1e-6
    assert safety_metrics.joint_limit_excursions(q, q_min, q_max) == int(outside.sum())
    assert safety_metrics.joint_limit_excursions(np.clip(q, q_min, q_max), q_min, q_max) == 0


def test_resume_time_from_the_human_leaving_to_a_held_pass_through():
    step = 0.01
    t = np.arange(0.0, 10.0, step)
    # The human is near until t = 2 s, then away; the controller modifies until 3.5 s.
    d = np.where(t < 2.0, 0.3, 1.0)
    status = np.where(t < 3.5, 1, 0)
    assert safety_metrics.resume_times(d, status, step) == [pytest.approx(1.5, abs=step)]
    # Modified to the end of the run: not resumed.
    assert safety_metrics.resume_times(d, np.ones_like(status), step) == [math.inf]
    # Back near at 3 s, before the task resumed, and gone again at 5 s: only the second
    # departure counts, and the task has long been quiet by then only if status says so.
    back = np.where((t >= 3.0) & (t < 5.0), 0.3, d)
    assert safety_metrics.resume_times(back, status, step) == [pytest.approx(0.0, abs=step)]
    # Quiet for less than the hold time at the end of the run: not resumed.
    short = np.where(t < 9.5, 1, 0)
    assert safety_metrics.resume_times(d, short, step) == [math.inf]
    # A departure 2 s before the end with no resume yet: too short to tell, left out.
    late = np.where(t < 8.0, 0.3, 1.0)
    assert safety_metrics.resume_times(late, np.ones_like(status), step) == []
    assert safety_metrics.resume_times(late, status * 0, step) == [pytest.approx(0.0)]
