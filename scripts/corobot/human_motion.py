"""Planar human motions for the Human FMU's `replay` scenario: smooth, acceleration-limited
timelines of (x, y, yaw, arm_reach), sampled densely, and the body10 capsules they pose.

Limits every motion keeps (the tests check them by finite differences of the samples and of
the capsule endpoints the Human FMU outputs):

- body axis (the disk's centre, the body10 axis): at most `WALK_SPEED_M_S` = 1.6 m/s, the
  walking speed of ISO 13855, and `BODY_ACCEL_M_S2` = 2.5 m/s^2: a brisk start from rest (the
  Human FMU's own approach scenario ramps to 1.6 m/s in 1 s at that peak; gait initiation
  reaches about 2 to 3 m/s^2 at the body's centre of mass);
- turns: at most `TURN_RATE` = 3 rad/s and `TURN_ACCEL` = 6 rad/s^2 (a hanging hand 0.37 m
  off the axis then moves at 1.1 m/s and 3.3 m/s^2);
- every capsule endpoint (a reaching hand, a swinging limb, the disk's lunge): at most
  `REACH_SPEED_M_S` = 2.0 m/s, ISO 13855's approach speed of a hand within reach, and
  `POINT_ACCEL_M_S2` = 5.0 m/s^2 (unhurried reaching movements of the hand peak at a few m/s^2).

Speeds change along cosine ramps (peak acceleration pi/2 dv/T), turns and arm moves along
cosine smoothsteps, so the piecewise-linear replay of samples `SAMPLE_S` apart keeps them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

WALK_SPEED_M_S = 1.6
REACH_SPEED_M_S = 2.0
BODY_ACCEL_M_S2 = 2.5
POINT_ACCEL_M_S2 = 5.0
#: Peak turning rate (rad/s) and turning acceleration (rad/s^2) of the body.
TURN_RATE = 3.0
TURN_ACCEL = 6.0
#: Replay sample spacing (s).
SAMPLE_S = 0.01


def smooth(u):
    """Cosine smoothstep (1 - cos(pi u)) / 2 on [0, 1], clamped outside."""
    return (1.0 - np.cos(np.pi * np.clip(u, 0.0, 1.0))) / 2.0


def smoothstep_time(delta: float, rate: float, accel: float) -> float:
    """Shortest duration (s) of a cosine smoothstep over `delta` within a peak rate and a peak
    acceleration: peak rate pi delta / (2 T), peak acceleration pi^2 delta / (2 T^2)."""
    delta = abs(delta)
    return max(math.pi * delta / (2 * rate), math.sqrt(math.pi**2 * delta / (2 * accel)), 1e-3)


@dataclass(frozen=True)
class Move:
    """Rest-to-rest travel over `distance` (m): cosine ramp to the peak speed, cruise, cosine
    ramp down; the peak is `speed` or lower when the distance is too short."""

    distance: float
    speed: float
    accel: float

    @property
    def peak(self) -> float:
        """Peak speed (m/s): each ramp takes pi v / (2 a) and covers pi v^2 / (4 a)."""
        return min(self.speed, math.sqrt(2 * self.accel * self.distance / math.pi))

    @property
    def ramp(self) -> float:
        """Duration of one ramp (s)."""
        return max(math.pi * self.peak / (2 * self.accel), 1e-9)

    @property
    def duration(self) -> float:
        """Total duration (s)."""
        if self.distance <= 0:
            return 0.0
        cruise = (self.distance - self.peak * self.ramp) / self.peak
        return 2 * self.ramp + max(cruise, 0.0)

    def position(self, tau):
        """Distance covered (m) at local times `tau` (s)."""
        tau = np.clip(tau, 0.0, self.duration)
        v, ramp, total = self.peak, self.ramp, self.duration
        if self.distance <= 0:
            return np.zeros_like(tau)
        up = v / 2 * (tau - ramp / math.pi * np.sin(math.pi * tau / ramp))
        left = total - tau
        down = self.distance - v / 2 * (left - ramp / math.pi * np.sin(math.pi * left / ramp))
        cruise = v * ramp / 2 + v * (tau - ramp)
        return np.where(tau < ramp, up, np.where(left < ramp, down, cruise))


@dataclass
class Timeline:
    """A planar motion built phase by phase from a start pose; `reach` events overlay the arm.

    `turns` False (the disk) skips the turns to face the walking direction."""

    x: float
    y: float
    yaw: float = 0.0
    turns: bool = True
    t: float = 0.0
    #: Factor on the duration of turns (> 1 turns slower).
    turn_slow: float = 1.0
    phases: list = field(default_factory=list)
    reaches: list = field(default_factory=list)

    def _add(self, duration: float, fn) -> None:
        self.phases.append((self.t, duration, fn))
        self.t += duration

    def hold(self, duration: float) -> Timeline:
        """Stand still for `duration` (s)."""
        x, y, yaw = self.x, self.y, self.yaw
        self._add(max(duration, 0.0), lambda tau: _const(tau, x, y, yaw))
        return self

    def turn_to(self, yaw: float) -> Timeline:
        """Turn on the spot the short way round to heading `yaw` (rad)."""
        if not self.turns:
            return self
        delta = math.remainder(yaw - self.yaw, 2 * math.pi)
        if abs(delta) < 1e-9:
            return self
        x, y, yaw0 = self.x, self.y, self.yaw
        span = smoothstep_time(delta, TURN_RATE, TURN_ACCEL) * self.turn_slow
        self._add(span, lambda tau: _const(tau, x, y, yaw0 + delta * smooth(tau / span)))
        self.yaw = yaw0 + delta
        return self

    def move_to(self, x: float, y: float, speed: float, accel=BODY_ACCEL_M_S2, face=True):
        """Walk straight to (x, y) at up to `speed` (m/s), turning first to face the way."""
        dx, dy = x - self.x, y - self.y
        dist = math.hypot(dx, dy)
        if dist < 1e-9:
            return self
        if face:
            self.turn_to(math.atan2(dy, dx))
        move, x0, y0, yaw = Move(dist, speed, accel), self.x, self.y, self.yaw
        ux, uy = dx / dist, dy / dist

        def fn(tau):
            s = move.position(tau)
            return x0 + ux * s, y0 + uy * s, np.full_like(s, yaw)

        self._add(move.duration, fn)
        self.x, self.y = x, y
        return self

    def orbit(self, cx: float, cy: float, span: float, speed: float) -> Timeline:
        """Walk `span` (rad, sign = direction) round the circle through the current position
        about (cx, cy), facing along it; tangential ramps at 2.0 m/s^2 and the speed held to
        1.5 m/s^2 of centripetal acceleration keep the body within 2.5 m/s^2."""
        radius = math.hypot(self.x - cx, self.y - cy)
        theta0 = math.atan2(self.y - cy, self.x - cx)
        sign = 1.0 if span >= 0 else -1.0
        self.turn_to(theta0 + sign * math.pi / 2)
        move = Move(radius * abs(span), min(speed, math.sqrt(1.5 * radius)), 2.0)

        def fn(tau):
            theta = theta0 + sign * move.position(tau) / radius
            return (
                cx + radius * np.cos(theta),
                cy + radius * np.sin(theta),
                theta + sign * np.pi / 2,
            )

        self._add(move.duration, fn)
        theta = theta0 + span
        self.x, self.y = cx + radius * math.cos(theta), cy + radius * math.sin(theta)
        self.yaw = theta + sign * math.pi / 2 if self.turns else self.yaw
        return self

    def reach(self, start: float, duration: float, level: float, hold: float) -> Timeline:
        """Raise the arm to `level` over `duration` (s) from time `start`, hold it `hold` (s),
        lower it over `duration`."""
        self.reaches.append((start, duration, level, hold))
        return self

    def sample(self, step: float = SAMPLE_S, end: float | None = None):
        """(t, x, y, yaw, arm_reach) on a grid `step` apart from 0 to the end (or `end`)."""
        end = self.t if end is None else end
        t = np.arange(0.0, end + 0.5 * step, step)
        x, y, yaw = np.full_like(t, self.x), np.full_like(t, self.y), np.full_like(t, self.yaw)
        for t0, span, fn in self.phases:
            mask = (t >= t0) & (t < t0 + span)
            if mask.any():
                x[mask], y[mask], yaw[mask] = fn(t[mask] - t0)
        reach = np.zeros_like(t)
        for t0, span, level, hold in self.reaches:
            up = level * smooth((t - t0) / span)
            down = level * smooth((t - t0 - span - hold) / span)
            reach += up - down
        return t, x, y, yaw, np.clip(reach, 0.0, 1.0)


def _const(tau, x, y, yaw):
    ones = np.ones_like(tau)
    return x * ones, y * ones, yaw * ones


# ---------------------------------------------------------------- body10 kinematics

#: Right upper arm and forearm of body10 (src/human/body10.rs): start, tilt about x, length.
_UPPER = ((0.0, -0.2, 1.2), math.pi - 0.3, 0.25)
_FORE = ((0.0, -0.3, 0.88), math.pi - 0.3, 0.23)


def _direction(tilt: float) -> np.ndarray:
    return np.array([0.0, -math.sin(tilt), math.cos(tilt)])


def _rotate(axis, v, angle):
    """Rodrigues rotation of vectors `v` (N, 3) about the unit `axis` by `angle` (N,)."""
    c, s = np.cos(angle)[:, None], np.sin(angle)[:, None]
    return v * c + np.cross(axis, v) * s + axis * (v @ axis)[:, None] * (1 - c)


def right_arm(reach) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Body-frame shoulder, elbow, forearm start and hand (each (N, 3)) at `reach` (N,): the
    arm turns about the shoulder by reach pi/2 towards +x; the forearm start slides to the
    elbow with weight sin(reach pi/2) (as the Human FMU's body10)."""
    reach = np.clip(np.asarray(reach, float), 0.0, 1.0)
    shoulder = np.array(_UPPER[0])
    d0 = _direction(_UPPER[1])
    axis = np.cross(d0, [1.0, 0.0, 0.0])
    axis = axis / np.linalg.norm(axis)
    angle = reach * math.pi / 2
    direction = _rotate(axis, np.broadcast_to(d0, (len(reach), 3)), angle)
    elbow = shoulder + direction * _UPPER[2]
    weight = np.sin(angle)[:, None]
    offset = (np.array(_FORE[0]) - shoulder) * (1 - weight) + d0 * _UPPER[2] * weight
    fore_start = shoulder + _rotate(axis, offset, angle)
    hand = fore_start + direction * _FORE[2]
    return np.broadcast_to(shoulder, elbow.shape), elbow, fore_start, hand


def body10_endpoints(x, y, yaw, reach) -> np.ndarray:
    """World capsule endpoints of body10 at every pose: shape (N, 10, 2, 3)."""
    from .geometry import body10_capsules

    x, y, yaw = (np.asarray(v, float) for v in (x, y, yaw))
    rest = body10_capsules()
    body = np.broadcast_to(np.array([[c.a, c.b] for c in rest]), (len(x), 10, 2, 3)).copy()
    shoulder, elbow, fore_start, hand = right_arm(reach)
    body[:, 2, 0], body[:, 2, 1], body[:, 3, 0], body[:, 3, 1] = shoulder, elbow, fore_start, hand
    c, s = np.cos(yaw)[:, None, None], np.sin(yaw)[:, None, None]
    world = body.copy()
    world[..., 0] = c * body[..., 0] - s * body[..., 1] + x[:, None, None]
    world[..., 1] = s * body[..., 0] + c * body[..., 1] + y[:, None, None]
    return world


def body10_extent() -> float:
    """Largest horizontal distance (m) of a body10 capsule surface from the body axis, over
    every arm reach."""
    reach = np.linspace(0.0, 1.0, 101)
    pts = body10_endpoints(np.zeros(101), np.zeros(101), np.zeros(101), reach)
    from .geometry import body10_capsules

    radii = np.array([c.radius for c in body10_capsules()])
    horizontal = np.hypot(pts[..., 0], pts[..., 1]) + radii[None, :, None]
    return float(horizontal.max())


def rates(t, values):
    """Finite-difference speed and acceleration of sampled points: `values` (N, ..., 3 or 2),
    returns the norms of the segment slopes (N - 1, ...) and of their changes (N - 2, ...)."""
    dt = np.diff(t).reshape((-1,) + (1,) * (values.ndim - 1))
    velocity = np.diff(values, axis=0) / dt
    mid = (dt[1:] + dt[:-1]) / 2
    accel = np.diff(velocity, axis=0) / mid
    return np.linalg.norm(velocity, axis=-1), np.linalg.norm(accel, axis=-1)
