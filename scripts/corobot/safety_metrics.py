"""Safety metrics of a recorded run, computed from the recorded plant and human signals with the
numpy geometry of `geometry.py`, never from the controller's own `d` output.

- robot-caused steps: steps below dmin in which the robot's own motion over the sample (the
  human held where it stood) closes some pair faster than `CLOSING_SPEED_M_S`, the first step
  of each entry into dmin excepted (the one-sample braking transient). A speed, not a
  distance per step, so the count means the same at every sample time.
- joint-limit excursions: steps with some joint position beyond its limit.
- time to resume: after the human has left (the distance rises past `RESUME_FAR_M`), the time
  until the controller's status has been 0 (pass-through) for `RESUME_HOLD_S`.
- time to resume from a stop: from the first step of a stop (status `no_feasible` or
  `invalid_input`: the controller brakes) to the first step with the status back to
  pass-through or modified.
"""

from __future__ import annotations

import math

import numpy as np

from . import geometry

#: Closing speed (m/s) of the robot's closest point above which a step inside dmin counts.
CLOSING_SPEED_M_S = 0.05
#: Distance (m) beyond which the human counts as having left the robot.
RESUME_FAR_M = 0.5
#: How long (s) the status must stay 0 for the task to count as resumed.
RESUME_HOLD_S = 1.0
#: A departure with less than this (s) of the run left after it and no resume yet is censored
#: (left out), not counted as "not resumed": the run ended too soon to tell.
RESUME_OBSERVED_S = 5.0
#: Joint-limit tolerance (rad): rounding, not physics.
LIMIT_TOLERANCE_RAD = 1e-9


def pair_distances(robot_a, robot_b, robot_r, human_a, human_b, human_r) -> np.ndarray:
    """Signed surface distances (m) of every robot-human capsule pair at every step: endpoints
    of shape (steps, capsules, 3), radii (capsules,); result (steps, robot capsules, human
    capsules), negative where they overlap."""
    axis = geometry.segment_distances(
        robot_a[:, :, None], robot_b[:, :, None], human_a[:, None], human_b[:, None]
    )
    return axis - robot_r[None, :, None] - human_r[None, None, :]


def pair_contacts(robot_a, robot_b, robot_r, human_a, human_b, human_r):
    """`pair_distances` with where each pair touches: the distances (steps, R, H), the robot
    capsules' closest-point parameters s (steps, R, H) in [0, 1] along a -> b, and the unit
    normals (steps, R, H, 3) from the robot's closest axis point to the human's (zero where
    the axes meet: no direction)."""
    ra, rb = robot_a[:, :, None], robot_b[:, :, None]
    ha, hb = human_a[:, None], human_b[:, None]
    s, t = geometry.segment_closest_parameters(ra, rb, ha, hb)
    gap = ha + (hb - ha) * t[..., None] - (ra + (rb - ra) * s[..., None])
    axis = np.sqrt(np.einsum("...k,...k", gap, gap))
    with np.errstate(divide="ignore", invalid="ignore"):
        normal = np.where(axis[..., None] > 0, gap / axis[..., None], 0.0)
    return axis - robot_r[None, :, None] - human_r[None, None, :], s, normal


def normal_displacement(robot_a, robot_b, robot_a_next, robot_b_next, s, normal):
    """How far (m) each pair's robot closest point (the material point at parameter s, shape
    (steps, R, H)) moves towards the human along the pair's normal (steps, R, H, 3) when the
    robot capsules go from (robot_a, robot_b) to (robot_a_next, robot_b_next), (steps, R, 3)."""

    def point(a, b):
        return a[:, :, None] + (b - a)[:, :, None] * s[..., None]

    moved = point(robot_a_next, robot_b_next) - point(robot_a, robot_b)
    return np.einsum("...k,...k", normal, moved)


def robot_caused_steps(d_now, d_moved, dmin, step, speed=CLOSING_SPEED_M_S) -> int:
    """Steps below dmin with the robot closing a pair faster than `speed` (m/s).

    `d_now` (steps, pairs): distances at step k; `d_moved` (steps - 1, pairs): the robot at
    k + 1 against the human at k; `dmin` (pairs,) the pair's minimum distance (m); `step` the
    sample time (s). The first step of each entry of a pair into dmin is not counted."""
    d_now, d_moved = np.asarray(d_now, float), np.asarray(d_moved, float)
    below = d_now < np.asarray(dmin, float)
    inside_before = np.zeros_like(below)
    inside_before[1:] = below[:-1]
    closing = (d_now[:-1] - d_moved) / step > speed
    counted = below[:-1] & inside_before[:-1] & closing
    return int(np.count_nonzero(counted.any(axis=1)))


def joint_limit_excursions(q, q_min, q_max, tolerance=LIMIT_TOLERANCE_RAD) -> int:
    """Steps (rows of `q`, rad) with some joint beyond [q_min, q_max] by more than `tolerance`."""
    q = np.asarray(q, float)
    outside = (q < np.asarray(q_min) - tolerance) | (q > np.asarray(q_max) + tolerance)
    return int(np.count_nonzero(outside.any(axis=1)))


def resume_times(
    d, status, step, far=RESUME_FAR_M, hold=RESUME_HOLD_S, observed=RESUME_OBSERVED_S
) -> list[float]:
    """For every time the human leaves (d rises past `far`, m), the time (s) until the status
    has been 0 for `hold` s with the human still away; `inf` when the run ends first, at least
    `observed` s after the departure (earlier: left out, too short to tell). A departure after
    which the human comes back within `far` before the task resumed is left out: the human did
    not leave."""
    d, status = np.asarray(d, float), np.asarray(status)
    window = max(1, int(round(hold / step)))
    times = []
    for k in np.flatnonzero((d[:-1] <= far) & (d[1:] > far)) + 1:
        quiet = 0
        resumed = math.inf
        for j in range(k, len(d)):
            if d[j] <= far:
                resumed = None
                break
            quiet = quiet + 1 if status[j] == 0 else 0
            if quiet >= window:
                resumed = (j - window + 1 - k) * step
                break
        censored = resumed == math.inf and (len(d) - k) * step < observed
        if resumed is not None and not censored:
            times.append(resumed)
    return times


def stop_resume_times(status, step, stopped, going) -> list[float]:
    """For every stop in `status` (a run of steps whose code is in `stopped`), the time (s) from
    its first step to the first step whose code is in `going` (a stop left through another
    code, e.g. relaxed, lasts until then too); a stop the run ends in counts up to the run's
    end, a lower bound. `step` is the sample time (s)."""
    status = np.asarray(status)
    is_stop, is_go = np.isin(status, list(stopped)), np.isin(status, list(going))
    times = []
    k = 0
    while k < len(status):
        if not is_stop[k]:
            k += 1
            continue
        j = k + 1
        while j < len(status) and not is_go[j]:
            j += 1
        times.append((j - k) * step)
        k = j
    return times


def human_series(result) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Recorded human capsules: endpoints (steps, capsules, 3) and the controller's radii."""
    count = 0
    while result.has("Human", f"human[{count + 1}].a[1]"):
        count += 1
    a = np.stack(
        [
            np.column_stack([result.role("Human", f"human[{i}].a[{k}]") for k in (1, 2, 3)])
            for i in range(1, count + 1)
        ],
        axis=1,
    )
    b = np.stack(
        [
            np.column_stack([result.role("Human", f"human[{i}].b[{k}]") for k in (1, 2, 3)])
            for i in range(1, count + 1)
        ],
        axis=1,
    )
    radius = np.array(
        [
            float(result.parameter("SafetyController", f"human[{i}].radius"))
            for i in range(1, count + 1)
        ]
    )
    return a, b, radius


def pair_dmin(result, robot_capsules: int, human_capsules: int) -> np.ndarray:
    """Minimum distance (m) of every pair, flattened like `pair_distances`: the larger of the
    uniform `dmin` and the human capsule's own."""
    uniform = float(result.parameter("SafetyController", "dmin"))
    own = np.array(
        [
            float(result.parameter("SafetyController", f"human[{i}].dmin"))
            for i in range(1, human_capsules + 1)
        ]
    )
    return np.tile(np.maximum(uniform, own), robot_capsules)


def run_safety_metrics(result, robot: geometry.Robot) -> dict:
    """The safety metrics of one recorded run (see the module docstring)."""
    q = np.column_stack([result.role("ArmPlant", f"q[{j}]") for j in range(1, robot.n + 1)])
    step = float(result.time[1] - result.time[0])
    ra, rb, rr = robot.capsules_world_batch(q)
    ha, hb, hr = human_series(result)
    now = pair_distances(ra, rb, rr, ha, hb, hr)
    moved = pair_distances(ra[1:], rb[1:], rr, ha[:-1], hb[:-1], hr)
    steps, pairs = now.shape[0], now.shape[1] * now.shape[2]
    dmin = pair_dmin(result, now.shape[1], now.shape[2])
    flat = now.reshape(steps, pairs)
    d = flat.min(axis=1)
    resume = resume_times(d, result.role("SafetyController", "status"), step)
    q_min = [j["q_min"] for j in robot.joints]
    q_max = [j["q_max"] for j in robot.joints]
    return {
        "min_d_independent": float(d.min()),
        "steps_below_dmin_independent": int(np.count_nonzero((flat < dmin).any(axis=1))),
        "steps_robot_caused": robot_caused_steps(flat, moved.reshape(steps - 1, pairs), dmin, step),
        "joint_limit_excursions": joint_limit_excursions(q, q_min, q_max),
        "time_to_resume_s": max(resume) if resume else None,
    }
