"""Capsule geometry and robot kinematics in numpy, written independently of the Rust crate.

Used as the oracle in the FMU tests and to draw robot and human capsules in the plots.
Units: metres, radians; world frame z up.
"""

from __future__ import annotations

import json
import math
import zipfile
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np


def closest_points_segments(p1, q1, p2, q2):
    """Closest points of segments [p1, q1] and [p2, q2]: returns (c1, c2, s, t).

    Ericson, Real-Time Collision Detection, 5.1.9, with explicit branches for points and
    parallel segments. s and t are the segment parameters in [0, 1].
    """
    p1, q1, p2, q2 = (np.asarray(v, dtype=float) for v in (p1, q1, p2, q2))
    d1 = q1 - p1
    d2 = q2 - p2
    r = p1 - p2
    a = float(d1 @ d1)
    e = float(d2 @ d2)
    f = float(d2 @ r)
    eps = 1e-300
    if a <= eps and e <= eps:
        return p1, p2, 0.0, 0.0
    if a <= eps:
        s = 0.0
        t = _clamp01(f / e)
    else:
        c = float(d1 @ r)
        if e <= eps:
            t = 0.0
            s = _clamp01(-c / a)
        else:
            b = float(d1 @ d2)
            denom = a * e - b * b
            # Parallel (denom ~ 0): any s works; pick 0 and let the clamps find t.
            s = _clamp01((b * f - c * e) / denom) if denom > 1e-14 * a * e else 0.0
            t = (b * s + f) / e
            if t < 0.0:
                t = 0.0
                s = _clamp01(-c / a)
            elif t > 1.0:
                t = 1.0
                s = _clamp01((b - c) / a)
    return p1 + d1 * s, p2 + d2 * t, s, t


def _clamp01(x: float) -> float:
    return min(1.0, max(0.0, x))


def segment_distance(p1, q1, p2, q2) -> float:
    """Distance between segments [p1, q1] and [p2, q2] (m)."""
    c1, c2, _, _ = closest_points_segments(p1, q1, p2, q2)
    return float(np.linalg.norm(c1 - c2))


def segment_distances(p1, q1, p2, q2) -> np.ndarray:
    """Distances (m) between segments [p1, q1] and [p2, q2], vectorised: the arguments are
    arrays of points (shape (..., 3), broadcast against each other)."""
    p1, q1, p2, q2 = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in (p1, q1, p2, q2)))
    s, t = segment_closest_parameters(p1, q1, p2, q2)
    gap = p1 + (q1 - p1) * s[..., None] - (p2 + (q2 - p2) * t[..., None])
    return np.sqrt(np.einsum("...k,...k", gap, gap))


def segment_closest_parameters(p1, q1, p2, q2) -> tuple[np.ndarray, np.ndarray]:
    """The parameters s, t in [0, 1] of the closest points of segments [p1, q1] and [p2, q2],
    vectorised (points of shape (..., 3), broadcast): the same clamped closed form as
    `closest_points_segments`, branch by branch with `np.where`."""
    p1, q1, p2, q2 = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in (p1, q1, p2, q2)))
    d1, d2, r = q1 - p1, q2 - p2, p1 - p2
    a = np.einsum("...k,...k", d1, d1)
    e = np.einsum("...k,...k", d2, d2)
    f = np.einsum("...k,...k", d2, r)
    c = np.einsum("...k,...k", d1, r)
    b = np.einsum("...k,...k", d1, d2)
    eps = 1e-300
    point1, point2 = a <= eps, e <= eps
    with np.errstate(divide="ignore", invalid="ignore"):
        denom = a * e - b * b
        general = ~point1 & ~point2
        s = np.where(
            general & (denom > 1e-14 * a * e), np.clip((b * f - c * e) / denom, 0.0, 1.0), 0.0
        )
        t = np.where(general, (b * s + f) / e, 0.0)
        low, high = general & (t < 0.0), general & (t > 1.0)
        s = np.where(low, np.clip(-c / a, 0.0, 1.0), s)
        s = np.where(high, np.clip((b - c) / a, 0.0, 1.0), s)
        t = np.clip(t, 0.0, 1.0)
        # One segment a point: project the point onto the other.
        s = np.where(point1, 0.0, np.where(~point1 & point2, np.clip(-c / a, 0.0, 1.0), s))
        t = np.where(point1 & ~point2, np.clip(f / e, 0.0, 1.0), np.where(point2, 0.0, t))
    return s, t


def segment_distance_brute(p1, q1, p2, q2, samples: int = 2001) -> float:
    """Distance by dense sampling of one segment and exact point-segment projection: a slow,
    simple second oracle for testing `segment_distance` (upper bound, tight to ~1/samples^2)."""
    p1, q1, p2, q2 = (np.asarray(v, dtype=float) for v in (p1, q1, p2, q2))
    s = np.linspace(0.0, 1.0, samples)[:, None]
    pts = p1 + s * (q1 - p1)
    d2 = q2 - p2
    e = float(d2 @ d2)
    t = np.zeros(len(pts)) if e == 0.0 else np.clip((pts - p2) @ d2 / e, 0.0, 1.0)
    return float(np.min(np.linalg.norm(pts - (p2 + t[:, None] * d2), axis=1)))


@dataclass(frozen=True)
class Capsule:
    """A segment [a, b] swept by a sphere of radius `radius` (world frame, m)."""

    a: np.ndarray
    b: np.ndarray
    radius: float


def capsule_distance(c1: Capsule, c2: Capsule) -> float:
    """Surface distance between two capsules (m); negative when they overlap."""
    return segment_distance(c1.a, c1.b, c2.a, c2.b) - c1.radius - c2.radius


def min_capsule_distance(robot: list[Capsule], human: list[Capsule]):
    """Minimum distance over all pairs: returns (d, robot_index, human_index), 1-based indices."""
    best = (math.inf, 0, 0)
    for i, rc in enumerate(robot):
        for j, hc in enumerate(human):
            d = capsule_distance(rc, hc)
            if d < best[0]:
                best = (d, i + 1, j + 1)
    return best


# ---------------------------------------------------------------- robot kinematics


def rot_z(angle: float) -> np.ndarray:
    """Rotation about z by `angle` (rad)."""
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def rot_x(angle: float) -> np.ndarray:
    """Rotation about x by `angle` (rad)."""
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def rot_rpy(rpy) -> np.ndarray:
    """URDF roll-pitch-yaw rotation Rz(yaw) Ry(pitch) Rx(roll)."""
    roll, pitch, yaw = rpy
    cp, sp = math.cos(pitch), math.sin(pitch)
    rot_y = np.array([[cp, 0.0, sp], [0.0, 1.0, 0.0], [-sp, 0.0, cp]])
    return rot_z(yaw) @ rot_y @ rot_x(roll)


def rot_axis(axis: np.ndarray, angle: float) -> np.ndarray:
    """Rotation by `angle` (rad) about the unit `axis` (Rodrigues)."""
    k = np.array([[0.0, -axis[2], axis[1]], [axis[2], 0.0, -axis[0]], [-axis[1], axis[0], 0.0]])
    return np.eye(3) + math.sin(angle) * k + (1.0 - math.cos(angle)) * (k @ k)


@dataclass
class Robot:
    """Robot description as shipped in an FMU (`robot.json`): DH joints, capsules, limits."""

    name: str
    base: np.ndarray
    joints: list[dict]
    capsules: list[dict]
    home: np.ndarray
    #: The whole JSON object it was built from (input kind, dynamics, limits).
    description: dict = field(default_factory=dict, repr=False)

    @property
    def n(self) -> int:
        """Number of joints."""
        return len(self.joints)

    @classmethod
    def from_dict(cls, data: dict) -> Robot:
        """Build from the JSON object of a robot description."""
        return cls(
            name=data.get("name", "robot"),
            base=np.asarray(data.get("base", [0.0, 0.0, 0.0]), dtype=float),
            joints=list(data["joints"]),
            capsules=list(data["capsules"]),
            home=np.asarray(data.get("home", [0.0] * len(data["joints"])), dtype=float),
            description=dict(data),
        )

    def frames(self, q) -> list[tuple[np.ndarray, np.ndarray]]:
        """Frames 0..n as (R, o).

        DH joint: frame i = frame i-1 * [Rz(q_i) Rx(alpha_i), (a cos q, a sin q, d)];
        URDF-origin joint: frame i = frame i-1 * [R(rpy), xyz] * Rot(axis, q_i)."""
        return [(rot, origin) for rot, origin, _, _ in self._chain(q)]

    def _chain(self, q):
        """Per frame 0..n: (R, o, world axis, world point) of the joint moving it (base: None)."""
        rot = np.eye(3)
        origin = self.base.copy()
        out = [(rot, origin, None, None)]
        for qi, joint in zip(q, self.joints, strict=True):
            if "xyz" in joint:
                origin = origin + rot @ np.asarray(joint["xyz"], float)
                rot = rot @ rot_rpy(joint["rpy"])
                axis = np.asarray(joint["axis"], float) / np.linalg.norm(joint["axis"])
                joint_axis, joint_point = rot @ axis, origin
                rot = rot @ rot_axis(axis, qi)
            else:
                a, d, alpha = joint["a"], joint["d"], joint["alpha"]
                joint_axis, joint_point = rot[:, 2], origin
                local_t = np.array([a * math.cos(qi), a * math.sin(qi), d])
                origin = origin + rot @ local_t
                rot = rot @ rot_z(qi) @ rot_x(alpha)
            out.append((rot, origin, joint_axis, joint_point))
        return out

    def capsules_world(self, q) -> list[Capsule]:
        """Robot capsules in the world frame at joint angles q."""
        frames = self.frames(q)
        caps = []
        for c in self.capsules:
            rot, origin = frames[c["link"]]
            caps.append(
                Capsule(
                    origin + rot @ np.asarray(c["p1"], float),
                    origin + rot @ np.asarray(c["p2"], float),
                    float(c["radius"]),
                )
            )
        return caps

    def capsules_world_batch(self, q) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Robot capsules at every row of `q` (shape (steps, n)): endpoints `a`, `b` of shape
        (steps, capsules, 3) and radii (capsules,); `capsules_world` for many postures at once."""
        q = np.atleast_2d(np.asarray(q, dtype=float))
        steps = q.shape[0]
        rot = np.broadcast_to(np.eye(3), (steps, 3, 3)).copy()
        origin = np.broadcast_to(self.base, (steps, 3)).copy()
        frames = [(rot, origin)]
        for j, joint in enumerate(self.joints):
            cq, sq = np.cos(q[:, j]), np.sin(q[:, j])
            local_t = np.column_stack(
                [joint["a"] * cq, joint["a"] * sq, np.full(steps, float(joint["d"]))]
            )
            origin = origin + np.einsum("sij,sj->si", rot, local_t)
            rz = np.zeros((steps, 3, 3))
            rz[:, 0, 0], rz[:, 0, 1], rz[:, 1, 0], rz[:, 1, 1], rz[:, 2, 2] = cq, -sq, sq, cq, 1.0
            rot = rot @ rz @ rot_x(joint["alpha"])
            frames.append((rot, origin))
        a = np.empty((steps, len(self.capsules), 3))
        b = np.empty_like(a)
        for i, c in enumerate(self.capsules):
            rot, origin = frames[c["link"]]
            a[:, i] = origin + rot @ np.asarray(c["p1"], float)
            b[:, i] = origin + rot @ np.asarray(c["p2"], float)
        return a, b, np.array([float(c["radius"]) for c in self.capsules])

    def point_jacobian(self, q, link: int, point_world) -> np.ndarray:
        """3 x n Jacobian of a world point fixed to frame `link` (1-based): column j is
        a_j x (p - o_j) for j <= link (a_j, o_j the world axis and a point of revolute joint j)."""
        chain = self._chain(q)
        p = np.asarray(point_world, float)
        jac = np.zeros((3, self.n))
        for j in range(link):
            _, _, axis, point = chain[j + 1]
            jac[:, j] = np.cross(axis, p - point)
        return jac


def load_robot(fmu: str | Path) -> Robot:
    """Robot description of an FMU (archive or extracted folder): `resources/robot.json`, or
    the `robot` entry of `resources/config.json`."""
    fmu = Path(fmu)
    for name in ("resources/robot.json", "resources/config.json"):
        text = _read_member(fmu, name)
        if text is None:
            continue
        data = json.loads(text)
        if name.endswith("config.json"):
            if "robot" not in data or data["robot"] is None:
                continue
            data = data["robot"]
        return Robot.from_dict(data)
    raise FileNotFoundError(
        f"{fmu}: no resources/robot.json (nor a robot in resources/config.json)"
    )


def _read_member(fmu: Path, member: str) -> str | None:
    if fmu.is_dir():
        path = fmu / member
        return path.read_text() if path.exists() else None
    with zipfile.ZipFile(fmu) as zf:
        if member not in zf.namelist():
            return None
        return zf.read(member).decode("utf-8")


# ---------------------------------------------------------------- human capsules

#: Standing 10-capsule human (VRsim HumanCap.m), feet at z = 0, centred at x = y = 0:
#: (start point, direction tilt about x (rad) or None for a fixed segment, length (m), radius (m)).
_BODY10 = [
    ((0.0, 0.0, 1.5), None, (0.0, 0.0, 1.5), 0.30),  # 1 head (a sphere)
    ((0.0, 0.0, 0.80), None, (0.0, 0.0, 1.15), 0.22),  # 2 trunk
    ((0.0, -0.2, 1.2), math.pi - 0.3, 0.25, 0.07),  # 3 upper arm
    ((0.0, -0.3, 0.88), math.pi - 0.3, 0.23, 0.07),  # 4 forearm
    ((0.0, 0.2, 1.2), math.pi + 0.3, 0.25, 0.07),  # 5 upper arm
    ((0.0, 0.3, 0.88), math.pi + 0.3, 0.23, 0.07),  # 6 forearm
    ((0.0, -0.08, 0.65), math.pi - 0.2, 0.30, 0.10),  # 7 thigh
    ((0.0, -0.16, 0.30), math.pi - 0.2, 0.27, 0.08),  # 8 calf
    ((0.0, 0.08, 0.65), math.pi + 0.2, 0.30, 0.10),  # 9 thigh
    ((0.0, 0.16, 0.30), math.pi + 0.2, 0.27, 0.08),  # 10 calf
]


def body10_capsules(offset=(0.0, 0.0)) -> list[Capsule]:
    """The standing 10-capsule human of REFERENCE.md, translated in the plane by `offset` (m).

    A limb runs from its start point along Rx(tilt) (0, 0, length)."""
    shift = np.array([offset[0], offset[1], 0.0])
    caps = []
    for start, tilt, end_or_length, radius in _BODY10:
        a = np.asarray(start, float)
        if tilt is None:
            b = np.asarray(end_or_length, float)
        else:
            b = a + rot_x(tilt) @ np.array([0.0, 0.0, end_or_length])
        caps.append(Capsule(a + shift, b + shift, radius))
    return caps
