"""The falsifier (scripts/falsify.py, corobot.stl, families, search, falsify_*): robustness
against rtamt (an independent discrete-time STL monitor) on random signals and on recorded runs,
its sign against a brute-force count from scalar capsule distances, the human motion families
against their documented limits (finite differences of the replay and of the Human FMU's
capsule outputs), seeded determinism, and the command line end to end."""

from __future__ import annotations

import csv
import json
import subprocess
import sys

import numpy as np
import pytest
import rtamt

from conftest import FMU_DIR, REPO_ROOT, fmu_path
from corobot import falsify_runs, families, geometry, human_motion, search, stl
from corobot.cosim import Instance

ROBOTS = ("planar2", "m16ib")


def require_fmus():
    for robot in ROBOTS:
        for name in ("SafetyController", "ArmPlant", "Baseline"):
            fmu_path(f"{name}_{robot}")
    fmu_path("Human_disk")
    fmu_path("Human_body10")


# ---------------------------------------------------------------- rtamt, the second monitor


def rtamt_robustness(s: stl.Signals, a_brake: float) -> dict[str, float]:
    """The specifications written in rtamt's STL over per-pair and per-joint signals; the
    closing speed, the square root and the gate are evaluated by rtamt from the raw distances,
    the closing speed allowed inside dmin (`stl.Signals.allowed`) is a signal of its own."""
    k, pairs = s.d_moved.shape
    allowed = np.full(k, stl.V_TOL_M_S) if s.allowed is None else s.allowed
    data = {"time": list(range(k)), "allowed": list(allowed)}
    na, strict, slow = [], [], []
    for p in range(pairs):
        data[f"d{p}"] = list(s.d_now[:-1, p])
        data[f"e{p}"] = list(s.d_moved[:, p])
        data[f"m{p}"] = [float(s.dmin[p])] * k
        # The gate of arriving_slowly: the samples above dmin are the ones it ranges over.
        data[f"g{p}"] = list(np.where(s.d_now[:-1, p] > s.dmin[p], -1e9, 1e9))
        v = f"((d{p} - e{p}) / {s.step!r})"
        na.append(f"((d{p} < m{p}) implies ({v} <= allowed))")
        strict.append(f"((d{p} < m{p}) implies ({v} <= {stl.V_TOL_M_S!r}))")
        gap = f"(d{p} - m{p})"
        slow.append(f"((g{p} >= 0) or (sqrt({a_brake!r} * (abs({gap}) + {gap})) - {v} >= 0))")
    joints = []
    for j in range(s.q.shape[1]):
        data[f"q{j}"], data[f"w{j}"] = list(s.q[:-1, j]), list(s.dq[:-1, j])
        lo, hi, vmax = float(s.q_min[j]), float(s.q_max[j]), float(s.dq_max[j])
        span = hi - lo
        joints.append(
            f"((q{j} - {lo!r}) / {span!r} >= 0) and (({hi!r} - q{j}) / {span!r} >= 0) and "
            f"(({vmax!r} - abs(w{j})) / {vmax!r} >= 0)"
        )
    out = {}
    specs = {"no_approach": na, "no_approach_strict": strict, "arriving_slowly": slow}
    for name, terms in (*specs.items(), ("joint_limits", joints)):
        spec = rtamt.StlDiscreteTimeOfflineSpecification()
        for var in data:
            if var != "time":
                spec.declare_var(var, "float")
        spec.declare_var("out", "float")
        spec.spec = "out = always(" + " and ".join(terms) + ")"
        spec.parse()
        out[name] = float(spec.evaluate(data)[0][1])
    return out


def ours_on_rtamt_samples(s: stl.Signals, a_brake: float) -> dict[str, float]:
    """stl.robustness; joint_limits over the samples rtamt sees (all but the last)."""
    rho = stl.robustness(s, a_brake)
    rho["joint_limits"] = float(stl.joint_limit_margins(s)[:-1].min())
    return rho


def random_signals(rng, steps=25, pairs=3, joints=2) -> stl.Signals:
    """Distances around dmin that move by a few cm per sample; joints near their limits."""
    dmin = rng.uniform(0.05, 0.2, pairs)
    # Some seeds keep every pair above dmin, most do not.
    d_now = dmin + rng.uniform(0.0, 0.15) + rng.normal(0.0, 0.04, (steps, pairs))
    d_moved = d_now[:-1] + rng.normal(0.0, 0.005, (steps - 1, pairs))
    q_min, q_max = -rng.uniform(1, 3, joints), rng.uniform(1, 3, joints)
    return stl.Signals(
        time=np.arange(steps) * 0.05,
        step=0.05,
        d_now=d_now,
        d_moved=d_moved,
        dmin=dmin,
        human_capsules=1,
        q=rng.uniform(q_min - 0.05, q_max + 0.05, (steps, joints)),
        dq=rng.uniform(-1.1, 1.1, (steps, joints)),
        q_min=q_min,
        q_max=q_max,
        dq_max=np.ones(joints),
        status=np.zeros(steps, int),
        # A hindsight allowance above V_TOL at about a third of the samples.
        allowed=stl.V_TOL_M_S
        + rng.uniform(0, 0.3, steps - 1) * (rng.uniform(size=steps - 1) < 0.3),
    )


def test_robustness_equals_rtamt_on_random_signals():
    signs = set()
    for seed in range(40):
        s = random_signals(np.random.default_rng(seed))
        ours, theirs = ours_on_rtamt_samples(s, 0.7), rtamt_robustness(s, 0.7)
        for name in stl.SPECS:
            assert ours[name] == pytest.approx(theirs[name], abs=1e-12), (seed, name)
        signs.add((ours["no_approach"] < 0, ours["no_approach_strict"] < 0))
    # Both outcomes occur among the seeds, and samples that only the strict form counts too.
    assert {(True, True), (False, False), (False, True)} <= signs


def recorded(robot, family, u, dt=0.05):
    task = falsify_runs.Task(robot, family, dt, tuple(u))
    return falsify_runs.run_task(task, FMU_DIR, keep_signals=True)


def test_robustness_equals_rtamt_on_recorded_runs():
    require_fmus()
    for robot, family in (("planar2", "walk"), ("m16ib", "approach")):
        arena = families.arena(robot, str(FMU_DIR))
        u = np.random.default_rng(1).uniform(size=len(families.FAMILIES[family].params(arena)))
        r = recorded(robot, family, u)
        a = stl.A_BRAKE_M_S2[robot]
        ours, theirs = ours_on_rtamt_samples(r["signals"], a), rtamt_robustness(r["signals"], a)
        for name in stl.SPECS:
            assert ours[name] == pytest.approx(theirs[name], abs=1e-9), (robot, name)


# ---------------------------------------------------------------- sign against a brute force


def brute_force_violations(robot_name: str, s: stl.Signals, result_u) -> tuple[int, int]:
    """Samples with some pair below dmin and the robot closing faster than V_TOL along the
    pair's normal, from scalar capsule distances of the recorded postures and the Human FMU's
    capsules (one at a time): all of them, and those where that pair was below dmin at the
    sample before too."""
    robot = geometry.load_robot(fmu_path(f"SafetyController_{robot_name}"))
    humans, radii = result_u
    count, after_entry, was_below = 0, 0, set()
    for k in range(len(s.q) - 1):
        now, moved = robot.capsules_world(s.q[k]), robot.capsules_world(s.q[k + 1])
        bad, bad_after, below = False, False, set()
        for i, (rc, rm) in enumerate(zip(now, moved, strict=True)):
            for j, (a, b) in enumerate(humans[k]):
                human = geometry.Capsule(a, b, radii[j])
                d = geometry.capsule_distance(rc, human)
                # Closing along the normal of the closest axis points, the robot's point
                # carried with its capsule.
                c1, c2, t, _ = geometry.closest_points_segments(rc.a, rc.b, a, b)
                normal = (c2 - c1) / np.linalg.norm(c2 - c1)
                v = normal @ (rm.a + t * (rm.b - rm.a) - c1) / s.step
                if d < s.dmin[i * len(radii) + j]:
                    below.add((i, j))
                    bad |= v > stl.V_TOL_M_S
                    bad_after |= v > stl.V_TOL_M_S and (i, j) in was_below
        count, after_entry, was_below = count + bad, after_entry + bad_after, below
    return count, after_entry


def test_robustness_sign_matches_a_brute_force_count():
    require_fmus()
    seen = set()
    # Without the controller in the loop the arm runs into a human who stands in its way.
    cases_ = [("planar2", "steps", 2, True), ("m16ib", "steps", 1, True)]
    cases_ += [("planar2", "walk", 7, False), ("m16ib", "crossing", 3, False)]
    for robot, family, seed, bypass in cases_:
        arena = families.arena(robot, str(FMU_DIR))
        u = np.random.default_rng(seed).uniform(size=len(families.FAMILIES[family].params(arena)))
        task = falsify_runs.Task(robot, family, 0.05, tuple(u))
        run = falsify_runs.run_task(task, FMU_DIR, keep_signals=True, bypass=bypass)
        s = run["signals"]
        # The motion starts clear of the robot: no pair within its dmin at the first sample.
        assert np.all(s.d_now[0] > s.dmin)
        humans, radii = human_capsules_of(task)
        count, after_entry = brute_force_violations(robot, s, (humans, radii))
        assert (run["no_approach_strict"] < 0) == (count > 0), (robot, family, count)
        assert run["worst"]["violating_steps"] == count
        assert run["worst"]["violating_after_entry"] == after_entry
        seen.add(bool(count > 0))
    assert seen == {True, False}, "the cases must include a violating and a clean run"


def human_capsules_of(task):
    """The Human FMU's capsule axes at every step of a task's run, and the radii."""
    arena = families.arena(task.robot, str(FMU_DIR))
    _, samples = families.trajectory(task.family, arena, task.u)
    out = human_outputs(arena.human, samples, task.dt)
    radii = [c.radius for c in geometry.body10_capsules()] if arena.human == "body10" else [0.05]
    return [list(zip(a, b, strict=True)) for a, b in zip(out[0], out[1], strict=True)], radii


# ---------------------------------------------------------------- the families' limits


def human_outputs(human: str, samples, dt: float, tmp=None):
    """Capsule endpoints a, b (steps, capsules, 3) the Human FMU outputs replaying `samples`."""
    import tempfile
    from pathlib import Path

    count = 10 if human == "body10" else 1
    with tempfile.TemporaryDirectory() as folder:
        path = families.write_replay(Path(folder) / "r.csv", samples)
        inst = Instance("human", fmu_path(f"Human_{human}"))
        inst.initialize(0.0, {"scenario": "replay", "replay_file": str(path)})
    names = [f"human[{i}].{e}[{k}]" for i in range(1, count + 1) for e in "ab" for k in (1, 2, 3)]
    vrs = [inst.variable(n).valueReference for n in names]
    steps = int(round(samples[0][-1] / dt))
    rows = []
    for n in range(steps + 1):
        rows.append(inst.fmu.getReal(vrs))
        if n < steps:
            inst.fmu.doStep(n * dt, dt)
    inst.free()
    values = np.array(rows).reshape(steps + 1, count, 2, 3)
    return values[:, :, 0], values[:, :, 1]


def family_cases(count):
    for robot in ROBOTS:
        arena = families.arena(robot, str(FMU_DIR))
        for name, family in families.FAMILIES.items():
            rng = np.random.default_rng(search.stable_seed(0, robot, name))
            for _ in range(count):
                yield arena, name, rng.uniform(size=len(family.params(arena)))


def test_every_family_keeps_the_documented_limits():
    require_fmus()
    eps = 1e-9
    for arena, name, u in family_cases(60):
        t, x, y, yaw, reach = families.trajectory(name, arena, u)[1]
        axis = np.column_stack([x, y])
        speed, accel = human_motion.rates(t, axis)
        lunge = arena.human == "disk" and name == "approach"
        v_max = human_motion.REACH_SPEED_M_S if lunge else human_motion.WALK_SPEED_M_S
        a_max = human_motion.POINT_ACCEL_M_S2 if lunge else human_motion.BODY_ACCEL_M_S2
        assert speed.max() <= v_max + eps and accel.max() <= a_max + eps, (arena.robot, name, u)
        assert np.all(np.diff(t) > 0) and t[-1] <= families.MAX_DURATION_S + 1e-9
        distance = np.hypot(x - arena.base[0], y - arena.base[1])
        assert distance[0] == pytest.approx(arena.clear), (arena.robot, name)
        assert distance.min() >= arena.keep - 1e-9, (arena.robot, name, distance.min())
        assert np.all((reach >= 0) & (reach <= 1))
        if arena.human == "body10":
            points = human_motion.body10_endpoints(x, y, yaw, reach)
            speed, accel = human_motion.rates(t, points)
            assert speed.max() <= human_motion.REACH_SPEED_M_S + eps, (name, u)
            assert accel.max() <= human_motion.POINT_ACCEL_M_S2 + eps, (name, u)


def test_the_human_fmu_replays_the_families_within_the_limits():
    require_fmus()
    for arena, name, u in family_cases(2):
        samples = families.trajectory(name, arena, u)[1]
        a, b = human_outputs(arena.human, samples, human_motion.SAMPLE_S)
        points = np.concatenate([a, b], axis=1)
        t = np.arange(len(points)) * human_motion.SAMPLE_S
        speed, accel = human_motion.rates(t, points)
        assert speed.max() <= human_motion.REACH_SPEED_M_S + 1e-6, (arena.robot, name)
        assert accel.max() <= human_motion.POINT_ACCEL_M_S2 + 1e-3, (arena.robot, name)
        if arena.human == "body10":
            # The Python body10 the limits are checked with is the FMU's.
            mine = human_motion.body10_endpoints(*samples[1:])
            assert np.abs(mine[:, :, 0] - a[: len(mine)]).max() < 1e-9
            assert np.abs(mine[:, :, 1] - b[: len(mine)]).max() < 1e-9
        else:
            assert np.abs(a[: len(samples[0]), 0, :2] - np.column_stack(samples[1:3])).max() < 1e-12


# ---------------------------------------------------------------- determinism and the CLI


def test_searches_are_seeded_and_independent_of_the_global_random_state():
    def run(seed, disturb):
        s = search.CmaSearch(5, 120, seed)
        while not s.done:
            points = s.ask()
            if disturb:
                np.random.seed(None)
                np.random.rand(3)
            s.tell(points, [float(np.sum((p - 0.7) ** 2)) for p in points])
        return s

    a, b, c = run(3, False), run(3, True), run(4, False)
    assert a.values == b.values and a.values != c.values
    assert len(a.values) == 120
    # On a smooth bowl CMA-ES must beat uniform random search of the same budget.
    r = search.RandomSearch(5, 120, 3)
    while not r.done:
        points = r.ask()
        r.tell(points, [float(np.sum((p - 0.7) ** 2)) for p in points])
    assert min(a.values) < min(r.values)


def falsify_cli(out, seed=0):
    cmd = [sys.executable, str(REPO_ROOT / "scripts" / "falsify.py"), "--budget", "8"]
    cmd += ["--robots", "planar2", "--families", "walk", "steps", "--dt", "0.05"]
    cmd += ["--seed", str(seed), "--fmu-dir", str(FMU_DIR), "--out", str(out), "--no-progress"]
    subprocess.run(cmd, check=True, capture_output=True, text=True, timeout=300)
    with open(out / "runs.csv", newline="") as f:
        runs = [{k: v for k, v in r.items() if k != "wall_s"} for r in csv.DictReader(f)]
    return (out / "falsify.csv").read_text(), runs


def test_falsify_end_to_end_and_reproducible(tmp_path):
    require_fmus()
    table, runs = falsify_cli(tmp_path / "a")
    again, runs_again = falsify_cli(tmp_path / "b")
    assert table == again and runs == runs_again
    other = falsify_cli(tmp_path / "c", seed=1)[1]
    assert [r["u"] for r in other] != [r["u"] for r in runs]
    out = tmp_path / "a"
    rows = list(csv.DictReader(table.splitlines()))
    assert {(r["family"], r["cma_sims"], r["random_sims"]) for r in rows} == {
        ("walk", "8", "8"),
        ("steps", "8", "8"),
    }
    for r in rows:
        best = {
            m: min(
                float(x["no_approach"])
                for x in runs
                if x["family"] == r["family"] and x["method"] == m
            )
            for m in ("cma", "random")
        }
        assert float(r["cma_best"]) == best["cma"] and float(r["random_best"]) == best["random"]
    text = (out / "falsify.md").read_text()
    assert "| planar2 | 50 | walk |" in text
    # The table stands apart from the paragraph before it, or Markdown runs them together.
    assert "\n\n| robot | dt (ms) |" in text
    for name in ("falsify_best_so_far.png", "falsify_worst_planar2.png"):
        assert (out / name).stat().st_size > 10_000
    violating = [r for r in runs if float(r["no_approach"]) < 0]
    files = sorted((out / "violations").glob("*.json"))
    assert len(files) == len(violating)
    with open(out / "violations" / "index.csv", newline="") as f:
        index = list(csv.DictReader(f))
    assert sorted(r["file"] for r in index) == sorted(p.with_suffix(".csv").name for p in files)
    for side_path in files[:2]:
        side = json.loads(side_path.read_text())
        replay = side_path.with_suffix(".csv")
        # The replay file alone reproduces the violation.
        result = falsify_runs.simulate(
            side["robot"], side["dt"], replay, side_path_duration(replay), FMU_DIR
        )
        robot = geometry.load_robot(fmu_path(f"SafetyController_{side['robot']}"))
        rho = stl.robustness(stl.signals(result, robot), stl.A_BRAKE_M_S2[side["robot"]])
        assert rho["no_approach"] == pytest.approx(side["robustness"]["no_approach"], abs=1e-12)
        assert rho["no_approach"] < 0


def side_path_duration(replay) -> float:
    last = replay.read_text().strip().splitlines()[-1]
    return float(last.split(",")[0])
