"""The numpy capsule geometry used as the tests' oracle, checked against brute force and
closed-form cases (it must be right before it can judge the FMUs)."""

import math

import numpy as np

from corobot.geometry import (
    Capsule,
    Robot,
    body10_capsules,
    capsule_distance,
    segment_distance,
    segment_distance_brute,
)


def test_segment_distance_matches_dense_sampling():
    rng = np.random.default_rng(7)
    for _ in range(300):
        p = rng.normal(size=(4, 3))
        if rng.random() < 0.2:  # parallel and degenerate configurations
            p[3] = p[2] + (p[1] - p[0]) * rng.normal()
        if rng.random() < 0.1:
            p[1] = p[0]
        exact = segment_distance(*p)
        brute = segment_distance_brute(*p, samples=4001)
        assert exact <= brute + 1e-12
        assert brute - exact < 1e-5


def test_closed_form_cases():
    # Crossing perpendicular segments one unit apart in z.
    assert math.isclose(segment_distance([-1, 0, 0], [1, 0, 0], [0, -1, 1], [0, 1, 1]), 1.0)
    # Collinear disjoint segments: the gap.
    assert math.isclose(segment_distance([0, 0, 0], [1, 0, 0], [3, 0, 0], [5, 0, 0]), 2.0)
    # Parallel overlapping segments at distance 0.5.
    assert math.isclose(segment_distance([0, 0, 0], [2, 0, 0], [1, 0.5, 0], [3, 0.5, 0]), 0.5)
    # Spheres: centre distance minus radii, negative when overlapping.
    a = Capsule(np.zeros(3), np.zeros(3), 0.3)
    b = Capsule(np.array([0.5, 0, 0]), np.array([0.5, 0, 0]), 0.3)
    assert math.isclose(capsule_distance(a, b), -0.1)


def test_forward_kinematics_of_a_planar_arm():
    robot = Robot.from_dict(
        {
            "base": [-0.3, -0.3, 0.0],
            "joints": [{"a": 0.32, "d": 0.0, "alpha": 0.0}, {"a": 0.215, "d": 0.0, "alpha": 0.0}],
            "capsules": [{"link": 2, "p1": [0, 0, 0], "p2": [0, 0, 0], "radius": 0.0}],
        }
    )
    q = [0.4, -1.1]
    tip = robot.frames(q)[2][1]
    expected = np.array(
        [
            -0.3 + 0.32 * math.cos(0.4) + 0.215 * math.cos(-0.7),
            -0.3 + 0.32 * math.sin(0.4) + 0.215 * math.sin(-0.7),
            0.0,
        ]
    )
    assert np.allclose(tip, expected, atol=1e-15)


def test_point_jacobian_matches_finite_differences():
    import json

    from conftest import REPO_ROOT

    robot = Robot.from_dict(json.loads((REPO_ROOT / "robots" / "m16ib.json").read_text()))
    rng = np.random.default_rng(3)
    q = robot.home + 0.3 * rng.normal(size=robot.n)
    local = np.array([0.1, -0.05, 0.2])
    for link in range(1, robot.n + 1):

        def point(qq, link=link):
            rot, origin = robot.frames(qq)[link]
            return origin + rot @ local

        jac = robot.point_jacobian(q, link, point(q))
        eps = 1e-6
        fd = np.column_stack(
            [(point(q + eps * e) - point(q - eps * e)) / (2 * eps) for e in np.eye(robot.n)]
        )
        assert np.allclose(jac, fd, atol=1e-8)


def test_body10_matches_the_reference_table():
    caps = body10_capsules()
    assert [c.radius for c in caps] == [0.30, 0.22, 0.07, 0.07, 0.07, 0.07, 0.10, 0.08, 0.10, 0.08]
    # Limbs hang: the end point is below the start, lengths as in the table.
    lengths = [np.linalg.norm(c.b - c.a) for c in caps[2:]]
    assert np.allclose(lengths, [0.25, 0.23, 0.25, 0.23, 0.30, 0.27, 0.30, 0.27])
    assert all(c.b[2] < c.a[2] for c in caps[2:])
    # Left and right limbs mirror each other about y = 0.
    for right, left in ((2, 4), (3, 5), (6, 8), (7, 9)):
        assert np.allclose(caps[right].b * [1, -1, 1], caps[left].b)
