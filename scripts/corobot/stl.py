"""The falsifier's specifications as discrete-time STL robustness over a recorded run, with the
project's independent geometry (`geometry.py` robot capsules from the plant's `q`, the Human
FMU's capsule outputs; never the controller's own `d`). Negative robustness is a violation and
its size says by how much.

Signals at sample k (k = 0 .. K-1, `h` the communication step), for every robot-human capsule
pair ij: `d_ij[k]` the surface distance, `dmin_ij` the pair's minimum distance as the
controller's parameters give it (`safety_metrics.pair_dmin`), and the robot's closing speed
along the pair normal over the sample it commands at k, the human held where it was at k:

    v_ij[k] = n_ij[k] . (p_ij(q[k+1]) - p_ij(q[k])) / h,   k = 0 .. K-2

with `p_ij` the robot capsule's closest axis point at k (the material point, carried with
the capsule) and `n_ij[k]` the unit normal from it to the human capsule's closest axis point.
Along the normal, not as the change of the distance: where the human capsule's axis lies
within one sample's motion of the robot's (deep overlap), the distance has a kink, and a link
swept through the human would count as moving away.

- `no_approach` (no robot-caused approach, the guarantee): always (d < dmin implies
  v <= v_allowed): rho = min_k min_ij max(d_ij - dmin_ij, v_allowed[k] - v_ij), with
  v_allowed[k] = V_TOL unless the robot was braking at its limits at k: when no input within
  its bounds, speed limits and joint viability would have closed the pairs below dmin slower
  than it did (`hindsight.py`, a linear programme in hindsight), v_allowed[k] is that least
  worst closing speed plus `hindsight.HINDSIGHT_SLACK_M_S`. Such samples are outside the
  guarantee: the human walked into an arm that could not do better.
- `no_approach_strict`: the same with v_allowed = V_TOL at every sample: every sample inside
  dmin counts, those the human caused too. Reported, not required.
- `arriving_slowly` (speed and separation monitoring): above dmin the closing speed is at most
  what the robot can still brake away before dmin with the deceleration `A_BRAKE_M_S2`:
  rho = min over (k, ij) with d_ij > dmin_ij of sqrt(2 a (d_ij - dmin_ij)) - v_ij. Reported,
  not required.
- `joint_limits`: always q in [q_min, q_max] and |dq| <= dq_max: rho = min over k and joints
  of the margins (q - q_min) / (q_max - q_min), (q_max - q) / (q_max - q_min) and
  (dq_max - |dq|) / dq_max, so -0.01 means 1 % of the joint's range (or speed limit) beyond.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import hindsight, safety_metrics

#: Closing speed (m/s) the robot may have inside dmin (the campaign's robot-caused threshold).
V_TOL_M_S = 0.05

#: Braking deceleration of the robot's closest point (m/s^2), a conservative number per robot:
#: - m16ib: every joint brakes at its 10 rad/s^2 input bound from at most 1 rad/s, so the
#:   proportional brake (every joint slowed by one factor, every point on its path) stops any
#:   point within T = 0.1 s, at a deceleration v / T of its speed v: 2.5 m/s^2 at 0.25 m/s,
#:   five times V_TOL (slower approaches are checked by `no_approach` alone inside dmin);
#: - planar2: joint 1 brakes with its 5 N.m against an inertia of up to 1.80 kg m^2
#:   (REFERENCE.md, q2 = 0), 2.8 rad/s^2, halved for the coupling of joint 2 and the velocity
#:   forces; at 0.32 m from the base (the elbow) about 0.45 m/s^2: 0.5 m/s^2.
A_BRAKE_M_S2 = {"m16ib": 2.5, "planar2": 0.5}

SPECS = ("no_approach", "no_approach_strict", "arriving_slowly", "joint_limits")
#: Joint-limit robustness (normalised) that still counts as kept: rounding, not physics (m16ib's
#: home posture puts joint 6 exactly at its limit).
JOINT_LIMIT_ROUNDING = 1e-9


@dataclass
class Signals:
    """What the specifications read from one run (see the module docstring)."""

    time: np.ndarray
    step: float
    #: (K, P) distances and (K - 1, P) the distances less how far the robot's motion over the
    #: sample brings each pair closer along its normal (`closing_speed` = their difference
    #: over `step`).
    d_now: np.ndarray
    d_moved: np.ndarray
    #: (P,) minimum distance of every pair; pairs are robot-major (pair = r * H + h).
    dmin: np.ndarray
    human_capsules: int
    q: np.ndarray
    dq: np.ndarray
    q_min: np.ndarray
    q_max: np.ndarray
    dq_max: np.ndarray
    status: np.ndarray
    #: (K - 1,) closing speed allowed inside dmin at each sample (`hindsight.allowed_closing`);
    #: None: V_TOL_M_S everywhere.
    allowed: np.ndarray | None = None
    #: (K - 1,) the hindsight programme's least worst closing speed where it was asked.
    least_closing: np.ndarray | None = None

    @property
    def closing_speed(self) -> np.ndarray:
        """(K - 1, P) the robot's closing speed v_ij[k] (m/s)."""
        return -(self.d_moved - self.d_now[:-1]) / self.step


def signals(result, robot) -> Signals:
    """The signals of a recorded run (a `cosim.CoSimResult`) for the robot description."""
    n = robot.n
    q = np.column_stack([result.role("ArmPlant", f"q[{j}]") for j in range(1, n + 1)])
    dq = np.column_stack([result.role("ArmPlant", f"dq[{j}]") for j in range(1, n + 1)])
    ra, rb, rr = robot.capsules_world_batch(q)
    ha, hb, hr = safety_metrics.human_series(result)
    now, s_robot, normal = safety_metrics.pair_contacts(ra, rb, rr, ha, hb, hr)
    closer = safety_metrics.normal_displacement(
        ra[:-1], rb[:-1], ra[1:], rb[1:], s_robot[:-1], normal[:-1]
    )
    moved = now[:-1] - closer
    steps, pairs = now.shape[0], now.shape[1] * now.shape[2]

    def limits(name):
        return np.array(
            [result.parameter("SafetyController", f"{name}[{j}]") for j in range(1, n + 1)]
        )

    signals_ = Signals(
        time=result.time,
        step=float(result.time[1] - result.time[0]),
        d_now=now.reshape(steps, pairs),
        d_moved=moved.reshape(steps - 1, pairs),
        dmin=safety_metrics.pair_dmin(result, now.shape[1], now.shape[2]),
        human_capsules=now.shape[2],
        q=q,
        dq=dq,
        q_min=limits("q_min"),
        q_max=limits("q_max"),
        dq_max=limits("dq_max"),
        status=np.asarray(result.role("SafetyController", "status")),
    )
    u = np.column_stack([result.role("SafetyController", f"u[{j}]") for j in range(1, n + 1)])
    contacts = (s_robot.reshape(steps, pairs), normal.reshape(steps, pairs, 3))
    signals_.allowed, signals_.least_closing = hindsight.allowed_closing(
        robot, (q, dq, u), contacts, signals_, V_TOL_M_S
    )
    return signals_


def no_approach_margins(s: Signals, strict: bool = False) -> np.ndarray:
    """(K - 1, P) max(d - dmin, v_allowed - v) of every pair and sample (`strict`:
    v_allowed = V_TOL_M_S everywhere)."""
    allowed = V_TOL_M_S if strict or s.allowed is None else s.allowed[:, None]
    return np.maximum(s.d_now[:-1] - s.dmin, allowed - s.closing_speed)


def arriving_slowly_margins(s: Signals, a_brake: float) -> np.ndarray:
    """(K - 1, P) sqrt(2 a (d - dmin)) - v where d > dmin, +inf elsewhere."""
    gap = s.d_now[:-1] - s.dmin
    margin = np.sqrt(2 * a_brake * np.maximum(gap, 0.0)) - s.closing_speed
    return np.where(gap > 0, margin, np.inf)


def joint_limit_margins(s: Signals) -> np.ndarray:
    """(K, 3 n) the normalised position (low, high) and speed margins of every joint."""
    span = s.q_max - s.q_min
    return np.concatenate(
        [(s.q - s.q_min) / span, (s.q_max - s.q) / span, (s.dq_max - np.abs(s.dq)) / s.dq_max],
        axis=1,
    )


def robustness(s: Signals, a_brake: float) -> dict[str, float]:
    """The robustness of every specification (`SPECS`) over the run."""
    return {
        "no_approach": float(no_approach_margins(s).min()),
        "no_approach_strict": float(no_approach_margins(s, strict=True).min()),
        "arriving_slowly": float(arriving_slowly_margins(s, a_brake).min()),
        "joint_limits": float(joint_limit_margins(s).min()),
    }


def violating_steps(s: Signals, strict: bool = True) -> int:
    """Samples k at which some pair is below dmin with the robot closing faster than V_TOL_M_S
    (`strict`), or than the sample's hindsight allowance (the robot-caused ones)."""
    return int(np.count_nonzero((no_approach_margins(s, strict) < 0).any(axis=1)))


def samples_inside(s: Signals, k: int, pair: int) -> int:
    """How many samples up to k the pair has been below its dmin without a break (1: k is the
    first sample of an entry; 0: not below dmin at k)."""
    below = s.d_now[: k + 1, pair] < s.dmin[pair]
    outside = np.flatnonzero(~below)
    return int(k + 1 - (outside[-1] + 1 if len(outside) else 0))


def worst_no_approach(s: Signals) -> dict:
    """Where `no_approach` is least robust: sample, time, pair (1-based robot and human
    capsules), its distance, dmin, closing speed, the controller's status, how long the pair
    has been inside dmin there, the closing speed allowed there, and how many samples violate
    it: robot-caused (beyond the hindsight allowance), strictly (every sample inside dmin
    closing faster than V_TOL_M_S), and those of the strict ones that are not the first
    sample of an entry into dmin."""
    margins = no_approach_margins(s)
    k, pair = np.unravel_index(int(np.argmin(margins)), margins.shape)
    after_entry = safety_metrics.robot_caused_steps(
        s.d_now, s.d_moved, s.dmin, s.step, speed=V_TOL_M_S
    )
    return {
        "step": int(k),
        "time": float(s.time[k]),
        "robot_capsule": int(pair // s.human_capsules) + 1,
        "human_capsule": int(pair % s.human_capsules) + 1,
        "d": float(s.d_now[k, pair]),
        "dmin": float(s.dmin[pair]),
        "closing_speed": float(s.closing_speed[k, pair]),
        "status": int(s.status[k]),
        "samples_inside": samples_inside(s, int(k), int(pair)),
        "allowed": float(V_TOL_M_S if s.allowed is None else s.allowed[k]),
        "violating_steps": violating_steps(s),
        "robot_caused_steps": violating_steps(s, strict=False),
        "violating_after_entry": after_entry,
    }


def traces(s: Signals) -> dict[str, np.ndarray]:
    """Per sample (K - 1): the smallest distance margin d - dmin over pairs, the closing speed
    of the pair with it, and the controller's status; for the figures."""
    margin = s.d_now[:-1] - s.dmin
    pair = np.argmin(margin, axis=1)
    rows = np.arange(len(pair))
    return {
        "time": s.time[:-1],
        "margin": margin[rows, pair],
        "closing_speed": s.closing_speed[rows, pair],
        "no_approach": no_approach_margins(s).min(axis=1),
        "status": s.status[:-1],
    }
