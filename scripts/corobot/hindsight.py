"""In hindsight, whether a robot's approach inside dmin was its own to avoid.

At a sample k at which some pair is below dmin, the arm's state (q, dq) is what earlier
samples made it; the only choice left is the input u held over the sample. With the human
held where it was at k, every pair's closing speed over the sample (along its normal at k,
as `stl.py` measures it) is affine in u to first order,

    v_p(u) = v_p(u_k) - (h / 2) g_p . A (u - u_k),

with `g_p` the gradient over q, at the recorded next posture, of how far the pair's robot
closest point has moved from where it was at k, against the normal (central differences of
the project's numpy kinematics), `A` the control map (q'' = A u + b: the identity for an
acceleration robot, M(q)^-1 for a torque robot) and `u_k` the input the controller gave.
A linear programme finds the least, over inputs within the robot's bounds, speed limits and
(acceleration input) joint viability, of the largest closing speed over the pairs below dmin.
When even that is above the closing speed the specification allows, no controller could have
kept it: the arm was already braking at its limits (the human walked into it, or crossed its
axis inside dmin). `stl.py` grants such a sample that least closing speed (plus
`HINDSIGHT_SLACK_M_S`) instead of `V_TOL`; everything above it is the controller's doing.

The programme mirrors the Rust referee's (`tests/common/avoidable.rs`, solved there with
Clarabel); here it is scipy's HiGHS, on the recorded signals of any run.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import linprog

#: Closing speed (m/s) granted beyond the hindsight optimum: the first-order model of the
#: distances over one sample (at 2 m/s and 50 ms, the posture moves 0.1 m) and, for a torque
#: robot, its dynamics taken at the sample's start while the plant integrates them through it.
HINDSIGHT_SLACK_M_S = 0.01
#: Share by which a torque robot's next speed may exceed its limit in the programme: the plant
#: integrates the coupled dynamics through the sample, the control map is the start's (the
#: Rust referee's `TORQUE_SPEED_TOLERANCE`).
TORQUE_SPEED_TOLERANCE = 0.02
#: Joint step (rad) of the central differences of the distances.
GRADIENT_STEP_RAD = 1e-6


@dataclass(frozen=True)
class ArmModel:
    """What the programme knows of an arm: its input, bounds and (torque input) dynamics."""

    input_kind: str
    u_max: np.ndarray
    dq_max: np.ndarray
    q_min: np.ndarray
    q_max: np.ndarray
    #: The planar two-link parameters of REFERENCE.md (`robots/planar2.json`), torque input.
    dynamics: dict | None = None

    @classmethod
    def from_description(cls, data: dict) -> ArmModel:
        """From a robot description's JSON object (as shipped in the controller FMU)."""
        joints = data["joints"]
        kind = data.get("input", "acceleration")
        dynamics = data.get("dynamics")
        if kind == "torque" and (dynamics is None or len(joints) != 2):
            raise ValueError(
                f"robot {data.get('name', '?')!r}: the hindsight programme knows the dynamics "
                "of the planar two-link torque arm only (a 'dynamics' entry with link_lengths, "
                "link_masses, link_inertias, motor_masses)"
            )

        def column(key):
            return np.array([float(j[key]) for j in joints])

        return cls(
            kind, column("u_max"), column("dq_max"), column("q_min"), column("q_max"), dynamics
        )

    def control_map(self, q: np.ndarray, dq: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(A, b) with q'' = A u + b at the state (q, dq)."""
        n = len(q)
        if self.input_kind == "acceleration":
            return np.eye(n), np.zeros(n)
        mass, bias = planar2_dynamics(self.dynamics, q, dq)
        inverse = np.linalg.inv(mass)
        return inverse, -inverse @ bias


def planar2_dynamics(p: dict, q, dq) -> tuple[np.ndarray, np.ndarray]:
    """M(q) and N(q, dq) of the horizontal two-link arm (REFERENCE.md, case A)."""
    l1, l2 = p["link_lengths"]
    m1, m2 = p["link_masses"]
    i1, i2 = p["link_inertias"]
    mm1, mm2 = p["motor_masses"]
    p1 = i1 + i2 + (m1 / 4 + m2) * l1**2 + m2 * l2**2 / 4 + mm1 * l1**2 + mm2 * (l1**2 + l2**2)
    p2 = i2 + m2 * l2**2 / 4 + mm2 * l2**2
    p3 = m2 * l1 * l2 / 2 + mm2 * l1 * l2
    c2, s2 = math.cos(q[1]), math.sin(q[1])
    mass = np.array([[p1 + 2 * p3 * c2, p2 + p3 * c2], [p2 + p3 * c2, p2]])
    bias = p3 * s2 * np.array([-(2 * dq[0] + dq[1]) * dq[1], dq[0] ** 2])
    return mass, bias


@dataclass(frozen=True)
class Sample:
    """One recorded sample: the state at its start, the input held over it, the state at its
    end, and its length h (s)."""

    q: np.ndarray
    dq: np.ndarray
    u: np.ndarray
    q_next: np.ndarray
    dq_next: np.ndarray
    h: float


def least_worst_closing(
    arm: ArmModel, sample: Sample, gradients: np.ndarray, closing: np.ndarray
) -> tuple[float, np.ndarray] | None:
    """The least, over admissible inputs, of the largest closing speed (m/s) to first order
    of the pairs whose distance gradients at the recorded next posture are the rows of
    `gradients` and whose recorded closing speeds are `closing`, and the input that gives it;
    None when the programme has no solution."""
    n, h = len(sample.q), sample.h
    a, _ = arm.control_map(sample.q, sample.dq)
    rows, bounds = [], []
    # v_p(u) <= s:  -c_p . u - s <= -(v_p + c_p . u_k),  c_p = (h / 2) A^T g_p.
    for g, v in zip(gradients, closing, strict=True):
        c = 0.5 * h * (a.T @ g)
        rows.append(np.append(-c, -1.0))
        bounds.append(-(v + c @ sample.u))
    speed_limit = arm.dq_max * (1.0 + TORQUE_SPEED_TOLERANCE * (arm.input_kind == "torque"))
    free = sample.dq_next - h * (a @ sample.u)
    for sign in (1.0, -1.0):
        for j in range(n):
            # sign (free_j + h A_j u) <= dq_max_j
            rows.append(np.append(sign * h * a[j], 0.0))
            bounds.append(speed_limit[j] - sign * free[j])
    if arm.input_kind == "acceleration":
        for row, bound in viable_speed_rows(arm, sample):
            rows.append(row)
            bounds.append(bound)
    limits = [(-m, m) for m in arm.u_max] + [(None, None)]
    cost = np.append(np.zeros(n), 1.0)
    answer = linprog(cost, A_ub=np.array(rows), b_ub=np.array(bounds), bounds=limits)
    return (float(answer.x[-1]), answer.x[:n]) if answer.status == 0 else None


def next_posture(arm: ArmModel, sample: Sample, u: np.ndarray) -> np.ndarray:
    """The posture at the sample's end under input `u`, to first order about the recorded one
    (exact for an acceleration robot)."""
    a, _ = arm.control_map(sample.q, sample.dq)
    return sample.q_next + 0.5 * sample.h**2 * (a @ (u - sample.u))


def viable_speed_rows(arm: ArmModel, sample: Sample):
    """Rows (over [u, s]) keeping each joint's next speed one from which it can still stop
    before its position limits braking at its full input bound D = u_max (Del Prete 2018, in
    discrete time): v' <= 2 D c / (D h + sqrt(D^2 h^2 + 2 D c)), c = q_max - q - v h / 2,
    mirrored for q_min; none where the joint is already past that (c < 0)."""
    n, h = len(sample.q), sample.h
    for j in range(n):
        decel, v = arm.u_max[j], sample.dq[j]
        for sign, room in ((1.0, arm.q_max[j] - sample.q[j]), (-1.0, sample.q[j] - arm.q_min[j])):
            c = room - 0.5 * sign * v * h
            if c < 0:
                continue
            dh = decel * h
            highest = 2 * decel * c / (dh + math.sqrt(dh * dh + 2 * decel * c))
            row = np.zeros(n + 1)
            row[j] = sign * h
            yield row, highest - sign * v


def central_gradients(distance_of_postures, q_next: np.ndarray) -> np.ndarray:
    """(P, n) central-difference gradients over q of what `distance_of_postures` ((m, n)
    postures -> (m, P)) gives for each pair, at `q_next`."""
    n = len(q_next)
    step = GRADIENT_STEP_RAD * np.eye(n)
    postures = np.concatenate([q_next + step, q_next - step])
    d = distance_of_postures(postures)
    return ((d[:n] - d[n:]) / (2 * GRADIENT_STEP_RAD)).T


def allowed_closing(robot, motion, contacts, signals, v_tol: float):
    """Per sample k = 0 .. K-2: the closing speed (m/s) the specification allows inside dmin,
    `v_tol` unless the robot closed some pair below dmin faster and no admissible input would
    have closed them slower than it did (then the least worst closing plus
    `HINDSIGHT_SLACK_M_S`); and that least worst closing at each such sample: the largest
    closing speed of those pairs under the programme's input (NaN elsewhere, and where the
    programme had no solution: those samples keep `v_tol`, so they count).

    `robot` a `geometry.Robot`; `motion` its (K, n) `q`, `dq` and the input `u` held over
    each sample; `contacts` the (K, P) closest-point parameters along each robot capsule and
    the (K, P, 3) pair normals, robot-major; `signals` the `stl.Signals` of the run (its
    distances, dmin and closing speeds along the normals)."""
    q, dq, u = motion
    s_robot, normal = contacts
    arm = ArmModel.from_description(robot.description)
    h, closing = signals.step, signals.closing_speed
    allowed = np.full(len(closing), float(v_tol))
    least = np.full(len(closing), np.nan)
    below = signals.d_now[:-1] < signals.dmin
    humans = signals.human_capsules
    for k in np.flatnonzero((below & (closing > v_tol)).any(axis=1)):
        pairs = np.flatnonzero(below[k])
        separation = pair_separation(
            robot, q[k], pairs // humans, s_robot[k, pairs], normal[k, pairs]
        )
        sample = Sample(q[k], dq[k], u[k], q[k + 1], dq[k + 1], h)
        gradients = central_gradients(separation, q[k + 1])
        answer = least_worst_closing(arm, sample, gradients, closing[k, pairs])
        if answer is None:
            continue
        # The programme's input, measured on the exact kinematics: a witness of what the
        # robot could have done.
        moved = separation(next_posture(arm, sample, answer[1])[None, :])[0]
        witness = float(np.max(-moved / h))
        least[k] = witness
        allowed[k] = max(v_tol, witness + HINDSIGHT_SLACK_M_S)
    return allowed, least


def pair_separation(robot, q_start, capsule, s, normal):
    """For pairs of robot capsules `capsule` touching at parameters `s` with unit normals
    `normal` (pairs, 3) at posture `q_start`: the function (m, n) postures -> (m, pairs) of how
    far each pair's robot point (carried with its capsule) is from where it was at `q_start`,
    against the normal (the closing over a sample is minus that over its length)."""

    def points(postures):
        ra, rb, _ = robot.capsules_world_batch(postures)
        a, b = ra[:, capsule], rb[:, capsule]
        return a + (b - a) * s[None, :, None]

    start = points(np.asarray(q_start, dtype=float)[None])[0]

    def separation(postures):
        return -np.einsum("pk,mpk->mp", normal, points(postures) - start)

    return separation
