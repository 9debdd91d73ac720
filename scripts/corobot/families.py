"""Parameterised human motion families for the falsifier: each maps a point of [0, 1]^k to a
planar motion (a `human_motion.Timeline`) around one robot, to be replayed by the Human FMU.

Every motion starts clear of the robot (its body axis `Arena.clear` from the base axis: the
arm's horizontal reach, plus the human's extent, plus dmin, plus 0.1 m), comes in, and leaves
back to that distance; the body axis never comes closer to the base axis than `Arena.keep`
(closer, the human would stand in the robot's base, which no control of the arm can avoid).
Every family begins with a `delay` (s) standing at the start, which sets the phase of the
robot's own periodic motion at which the human arrives. Speeds and accelerations keep the
limits of `human_motion`.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from . import geometry, human_motion
from .human_motion import REACH_SPEED_M_S, WALK_SPEED_M_S, Timeline

#: Longest run (s): the simulation stops here even if the human has not left yet.
MAX_DURATION_S = 15.0
#: Simulated time after the human is clear again (s).
TAIL_S = 0.5
#: Closest approach of the body axis to the base axis (m): m16ib's base capsule reaches
#: 0.33 m from its axis, plus the trunk (0.22 m) and dmin (0.2 m); planar2's pivot capsule
#: (0.04 m) plus the disk (0.05 m) and its dmin (0.05 m).
KEEP_OUT_M = {"m16ib": 0.75, "planar2": 0.15}
#: Human model of each robot's case study.
HUMAN_OF = {"m16ib": "body10", "planar2": "disk"}
#: How far the disk (a hand) lunges towards the base at full arm reach (m).
DISK_LUNGE_M = 0.2
#: Waypoints of a polyline walk.
WAYPOINTS = (1, 2)


@dataclass(frozen=True)
class Arena:
    """Where a family's motions happen: the robot's base, reach and the human's margins (m)."""

    robot: str
    human: str
    base: tuple[float, float]
    reach: float
    extent: float
    dmin: float
    keep: float

    @property
    def clear(self) -> float:
        """Start and end distance of the body axis from the base axis (m)."""
        return self.reach + self.extent + self.dmin + 0.1

    def polar(self, angle: float, radius: float) -> tuple[float, float]:
        """The point at `radius` (m) from the base in direction `angle` (rad)."""
        return self.base[0] + radius * math.cos(angle), self.base[1] + radius * math.sin(angle)


def horizontal_reach(robot: geometry.Robot, samples: int = 4000) -> float:
    """Largest horizontal distance (m) of a robot capsule surface from the base axis, over
    postures drawn uniformly within the joint limits (seeded)."""
    rng = np.random.default_rng(0)
    lo = np.array([j["q_min"] for j in robot.joints])
    hi = np.array([j["q_max"] for j in robot.joints])
    a, b, r = robot.capsules_world_batch(rng.uniform(lo, hi, (samples, robot.n)))
    pts = np.concatenate([a, b], axis=1) - robot.base
    radii = np.concatenate([r, r])
    return float((np.hypot(pts[..., 0], pts[..., 1]) + radii).max())


@functools.cache
def arena(robot_name: str, fmu_dir: str) -> Arena:
    """The arena of a robot from its SafetyController FMU (robot description, dmin)."""
    from fmpy import read_model_description

    path = Path(fmu_dir) / f"SafetyController_{robot_name}.fmu"
    robot = geometry.load_robot(path)
    starts = {v.name: v.start for v in read_model_description(str(path)).modelVariables}
    dmin = max(float(starts["dmin"]), float(starts["human[1].dmin"]))
    human = HUMAN_OF[robot_name]
    extent = human_motion.body10_extent() if human == "body10" else 0.05
    base = (float(robot.base[0]), float(robot.base[1]))
    reach = horizontal_reach(robot)
    return Arena(robot_name, human, base, reach, extent, dmin, KEEP_OUT_M[robot_name])


# ---------------------------------------------------------------- parameter spaces


@dataclass(frozen=True)
class Param:
    """One parameter: [0, 1] maps linearly onto [low, high] (in `unit`)."""

    name: str
    low: float
    high: float
    unit: str


def scaled(params: list[Param], u) -> dict[str, float]:
    """The physical parameters of a point `u` of [0, 1]^k (clipped into the box)."""
    u = np.clip(np.asarray(u, float), 0.0, 1.0)
    return {p.name: p.low + float(x) * (p.high - p.low) for p, x in zip(params, u, strict=True)}


def _space(arena_: Arena) -> dict[str, tuple[float, float]]:
    """Ranges shared by the families: where in the workspace a human goes (m)."""
    inner = arena_.keep
    outer = arena_.reach + arena_.extent
    return {"near": (inner, outer), "walk": (inner / math.cos(math.pi / 4), outer)}


def _common(arena_: Arena) -> list[Param]:
    return [
        Param("delay", 0.0, 3.0, "s"),
        Param("angle", -math.pi, math.pi, "rad"),
        Param("speed", 0.3, WALK_SPEED_M_S, "m/s"),
    ]


def walk_params(arena_: Arena) -> list[Param]:
    """Polyline walk: two waypoints (angle step about the base, radius, dwell, speed on), an
    exit."""
    lo, hi = _space(arena_)["walk"]
    out = _common(arena_)
    for i in WAYPOINTS:
        out += [
            Param(f"turn{i}", -math.pi / 2, math.pi / 2, "rad"),
            Param(f"radius{i}", lo, hi, "m"),
            Param(f"dwell{i}", 0.0, 1.5, "s"),
            Param(f"speed{i}", 0.3, WALK_SPEED_M_S, "m/s"),
        ]
    return out + [Param("exit_turn", -math.pi / 2, math.pi / 2, "rad")]


def orbit_params(arena_: Arena) -> list[Param]:
    """Orbit about the base: radius, angular span and direction, speed."""
    lo, hi = _space(arena_)["near"]
    return _common(arena_) + [
        Param("radius", lo, hi, "m"),
        Param("span", math.pi / 3, 1.5 * math.pi, "rad"),
        Param("direction", -1.0, 1.0, "sign"),
    ]


def crossing_params(arena_: Arena) -> list[Param]:
    """Straight crossing: heading, signed offset from the base, a hesitation on the way."""
    lo, hi = _space(arena_)["near"]
    return _common(arena_) + [
        Param("offset", -hi, hi, "m"),
        Param("pause_at", 0.0, 1.0, "fraction"),
        Param("pause", 0.0, 2.0, "s"),
    ]


def approach_params(arena_: Arena) -> list[Param]:
    """Approach and reach: stop distance, facing, arm reach timing, rate, level and hold."""
    lo, hi = _space(arena_)["near"]
    return _common(arena_) + [
        Param("stop_distance", lo, hi, "m"),
        Param("facing", -math.pi / 2, math.pi / 2, "rad"),
        Param("reach_start", -1.0, 1.5, "s"),
        Param("reach_time", 0.8, 2.0, "s"),
        Param("reach_level", 0.3, 1.0, "1"),
        Param("hold", 0.5, 3.0, "s"),
    ]


def steps_params(arena_: Arena) -> list[Param]:
    """Standing with sudden steps: stand point, facing (off the base), two steps (wait,
    direction, length)."""
    lo, hi = _space(arena_)["near"]
    out = _common(arena_) + [
        Param("radius", lo, hi, "m"),
        Param("facing", -math.pi, math.pi, "rad"),
    ]
    for i in (1, 2):
        out += [
            Param(f"wait{i}", 0.3, 2.0, "s"),
            Param(f"step{i}_angle", -math.pi, math.pi, "rad"),
            Param(f"step{i}_length", 0.1, 0.6, "m"),
        ]
    return out + [Param("stand_end", 0.3, 1.5, "s")]


# ---------------------------------------------------------------- motions


def _start(arena_: Arena, p: dict) -> Timeline:
    x, y = arena_.polar(p["angle"], arena_.clear)
    line = Timeline(x, y, yaw=p["angle"] + math.pi, turns=arena_.human == "body10")
    return line.hold(p["delay"])


def _leave(arena_: Arena, line: Timeline, speed: float) -> Timeline:
    angle = math.atan2(line.y - arena_.base[1], line.x - arena_.base[0])
    return line.move_to(*arena_.polar(angle, arena_.clear), speed)


def _walk_to(arena_: Arena, line: Timeline, x: float, y: float, speed: float, face=True):
    """Straight legs to (x, y) that keep `Arena.keep` from the base: a leg that would pass
    closer is split at a vertex pushed out radially (rest at every vertex)."""
    for vx, vy in _detour(arena_, (line.x, line.y), (x, y)):
        line.move_to(vx, vy, speed, face=face)
    return line


def _detour(arena_: Arena, p0, p1, depth: int = 0) -> list[tuple[float, float]]:
    base = np.array(arena_.base)
    a, b = np.array(p0) - base, np.array(p1) - base
    d = b - a
    s = float(np.clip(-(a @ d) / max(d @ d, 1e-12), 0.0, 1.0))
    closest = a + s * d
    if np.linalg.norm(closest) >= arena_.keep or depth > 6:
        return [tuple(p1)]
    normal = closest if np.linalg.norm(closest) > 1e-9 else np.array([-d[1], d[0]])
    via = base + normal / np.linalg.norm(normal) * arena_.keep * 1.05
    return _detour(arena_, p0, via, depth + 1) + _detour(arena_, via, p1, depth + 1)


def walk_motion(arena_: Arena, p: dict) -> Timeline:
    """Polyline walk through the waypoints with dwells, then out."""
    line, angle = _start(arena_, p), p["angle"]
    speed = p["speed"]
    for i in WAYPOINTS:
        angle += p[f"turn{i}"]
        _walk_to(arena_, line, *arena_.polar(angle, p[f"radius{i}"]), speed)
        line.hold(p[f"dwell{i}"])
        speed = p[f"speed{i}"]
    angle += p["exit_turn"]
    return _walk_to(arena_, line, *arena_.polar(angle, arena_.clear), speed)


def orbit_motion(arena_: Arena, p: dict) -> Timeline:
    """In radially to the orbit, round the base, out radially."""
    line = _start(arena_, p)
    line.move_to(*arena_.polar(p["angle"], p["radius"]), p["speed"])
    span = p["span"] * (1.0 if p["direction"] >= 0 else -1.0)
    line.orbit(*arena_.base, span, p["speed"])
    return _leave(arena_, line, p["speed"])


def crossing_motion(arena_: Arena, p: dict) -> Timeline:
    """Along a straight line at heading `angle` and signed `offset` from the base, from the
    clear circle to the clear circle, stopping for `pause` at `pause_at` of the way."""
    heading, offset = p["angle"], p["offset"]
    if abs(offset) < arena_.keep:
        offset = math.copysign(arena_.keep, offset if offset != 0 else 1.0)
    half = math.sqrt(arena_.clear**2 - offset**2)
    ux, uy, nx, ny = math.cos(heading), math.sin(heading), -math.sin(heading), math.cos(heading)
    bx, by = arena_.base[0] + offset * nx, arena_.base[1] + offset * ny

    def at(s):
        return bx + s * ux, by + s * uy

    x0, y0 = at(-half)
    line = Timeline(x0, y0, yaw=heading, turns=arena_.human == "body10").hold(p["delay"])
    line.move_to(*at(-half + 2 * half * p["pause_at"]), p["speed"]).hold(p["pause"])
    return line.move_to(*at(half), p["speed"])


def approach_motion(arena_: Arena, p: dict, slow: float = 1.0) -> Timeline:
    """Walk in, turn to `facing` off the base, reach (body10: the right arm; the disk: a
    lunge towards the base), hold, lower, and walk away."""
    line = _start(arena_, p)
    line.move_to(*arena_.polar(p["angle"], p["stop_distance"]), p["speed"])
    arrival = line.t
    line.turn_slow = slow
    line.turn_to(p["angle"] + math.pi + p["facing"])
    span, level, hold = p["reach_time"] * slow, p["reach_level"], p["hold"]
    if arena_.human == "body10":
        start = max(arrival + p["reach_start"], 0.0)
        line.reach(start, span, level, hold)
        line.hold(max(start + 2 * span + hold - line.t, 0.0))
    else:
        line.hold(max(p["reach_start"], 0.0))
        x, y = line.x, line.y
        lunge = min(DISK_LUNGE_M * level, p["stop_distance"] - arena_.keep)
        accel = human_motion.POINT_ACCEL_M_S2
        line.move_to(*arena_.polar(p["angle"], p["stop_distance"] - lunge), REACH_SPEED_M_S, accel)
        line.hold(hold).move_to(x, y, REACH_SPEED_M_S, accel, face=False)
    return _leave(arena_, line, p["speed"])


def steps_motion(arena_: Arena, p: dict) -> Timeline:
    """Walk in to a stand point, face `facing`, then two sudden side steps (no turn, full
    acceleration), stand, walk away."""
    line = _start(arena_, p)
    line.move_to(*arena_.polar(p["angle"], p["radius"]), p["speed"])
    line.turn_to(p["angle"] + math.pi + p["facing"])
    for i in (1, 2):
        line.hold(p[f"wait{i}"])
        a = p[f"step{i}_angle"]
        x = line.x + p[f"step{i}_length"] * math.cos(a)
        y = line.y + p[f"step{i}_length"] * math.sin(a)
        r = math.hypot(x - arena_.base[0], y - arena_.base[1])
        if r < arena_.keep:
            x, y = arena_.polar(math.atan2(y - arena_.base[1], x - arena_.base[0]), arena_.keep)
        _walk_to(arena_, line, x, y, WALK_SPEED_M_S, face=False)
    line.hold(p["stand_end"])
    return _leave(arena_, line, p["speed"])


@dataclass(frozen=True)
class Family:
    """A motion family: its parameters and the motion of a parameter dict."""

    name: str
    params: Callable[[Arena], list[Param]]
    motion: Callable[..., Timeline]


FAMILIES = {
    f.name: f
    for f in (
        Family("walk", walk_params, walk_motion),
        Family("orbit", orbit_params, orbit_motion),
        Family("crossing", crossing_params, crossing_motion),
        Family("approach", approach_params, approach_motion),
        Family("steps", steps_params, steps_motion),
    )
}


def trajectory(family: str, arena_: Arena, u) -> tuple[dict, tuple]:
    """The physical parameters and the sampled replay (t, x, y, yaw, arm_reach) of point `u`;
    an approach whose arm would move a capsule point beyond the limits has its reach and its
    turn to `facing` slowed until not."""
    fam = FAMILIES[family]
    p = scaled(fam.params(arena_), u)
    slow = 1.0
    while True:
        line = fam.motion(arena_, p, slow) if family == "approach" else fam.motion(arena_, p)
        samples = line.sample(end=min(line.t + TAIL_S, MAX_DURATION_S))
        if arena_.human != "body10" or family != "approach" or within_point_limits(samples):
            return p, samples
        slow *= 1.15


def within_point_limits(samples) -> bool:
    """Whether every body10 capsule endpoint keeps REACH_SPEED_M_S and POINT_ACCEL_M_S2."""
    t, x, y, yaw, reach = samples
    speed, accel = human_motion.rates(t, human_motion.body10_endpoints(x, y, yaw, reach))
    return bool(speed.max() <= REACH_SPEED_M_S and accel.max() <= human_motion.POINT_ACCEL_M_S2)


def write_replay(path: str | Path, samples) -> Path:
    """The replay CSV of the Human FMU (header time,x,y,yaw,arm_reach), full precision."""
    path = Path(path)
    data = np.column_stack(samples)
    np.savetxt(path, data, delimiter=",", header="time,x,y,yaw,arm_reach", comments="", fmt="%.17g")
    return path
