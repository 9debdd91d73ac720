"""The validation campaign: a tiny campaign on the embedded cluster, the sweep grid (rows and
their parameters), sweep errors, the progress line, and a real Dask cluster on localhost whose
workers have no copy of the project and one of which is killed mid-run."""

import csv
import json
import os
import signal
import subprocess
import sys
import threading
import time
import zipfile
from datetime import datetime
from pathlib import Path

import numpy as np
import pytest

from conftest import FMU_DIR, fmu_path
from corobot import campaign, campaign_report, campaign_runs, cluster, sweep
from corobot.progress import Progress, progress_line
from helpers import instance

#: CSV columns that are measured wall times, not results of the simulation.
TIMING = ("safety_us_mean", "safety_us_median", "safety_us_p99", "safety_us_max")


def require_fmus(*cases_):
    for key in cases_:
        for path in campaign.case_fmus([key], FMU_DIR):
            fmu_path(path.stem)


def read_rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def without_timing(rows):
    return [{k: v for k, v in r.items() if k not in TIMING} for r in rows]


def test_tiny_campaign_produces_the_table(tmp_path):
    require_fmus("A", "B")
    # 20 s: the walkers enter from the edge of their goal region and need time to reach the arm.
    results, summary = campaign.run_campaign(
        ["A", "B"], n=4, seed=0, duration=20.0, fmu_dir=FMU_DIR, jobs=2, progress=False
    )
    assert len(results) == summary["runs"] == 2 * 2 * 4
    assert summary["workers"] == 2 and summary["workers_lost"] == 0
    code = campaign.random_goals_code(["A", "B"], FMU_DIR)
    md, csv_path = campaign_report.write_reports(results, tmp_path, n=4, seed=0, scenario_code=code)
    text = md.read_text()
    assert "with safety controller" in text and "without (bypass)" in text
    rows = campaign_report.aggregate(results)
    assert {(r["case"], r["runs"]) for r in rows} == {("A", 4), ("B", 4)}
    # Random goals may walk the human through the robot's fixed base, which no control can
    # avoid; what must hold is that the controller cuts the time spent below dmin.
    for key in ("A", "B"):
        by_mode = {r["mode"]: r for r in rows if r["case"] == key}
        assert (
            by_mode["with safety controller"]["steps_below"]
            < by_mode["without (bypass)"]["steps_below"]
        ), by_mode
    assert len(read_rows(csv_path)) == 16
    assert "robot closing in" in text
    assert "steps beyond a joint limit" in text and "time to resume" in text
    for r in results:
        # The safety metrics recompute the distance from the recorded signals: it must be the
        # controller's, which sees the same state (critical pair = closest with one dmin).
        assert abs(r["min_d_independent"] - r["min_d"]) < 1e-9, r
        assert r["steps_robot_caused"] <= r["steps_below_dmin_independent"]
    # Different seeds are different scenarios.
    min_ds = {r["min_d"] for r in results if r["case"] == "B" and r["mode"] == "bypass"}
    assert len(min_ds) > 1
    # The embedded cluster returns, in task order, what the runs give in this process.
    tasks = campaign.make_tasks(["A", "B"], 4, 0, 20.0, sweep.grid([]), FMU_DIR)
    for task, result in zip(tasks, results, strict=True):
        assert (result["case"], result["seed"], result["mode"]) == (task.case, task.seed, task.mode)
    for i in (0, 5, 11):
        here = campaign_runs.run_task(tasks[i], FMU_DIR)
        assert here["min_d"] == results[i]["min_d"]
        assert here["steps_robot_closing"] == results[i]["steps_robot_closing"]


@pytest.mark.parametrize(
    "axes",
    [
        ["gamma=0.1,0.5", "eta=0.01,0.05,0.2"],
        ["dmin=0.05,0.1", "speed=0.3,0.6"],  # speed is the Human's
    ],
    ids=["controller-2x3", "controller-and-human-2x2"],
)
def test_sweep_runs_the_full_grid_with_its_parameters_in_every_row(tmp_path, axes):
    require_fmus("A")
    n = 2
    argv = ["--cases", "A", "--n", str(n), "--seed", "7", "--duration", "2", "--jobs", "2"]
    argv += ["--fmu-dir", str(FMU_DIR), "--out", str(tmp_path), "--no-progress"]
    for axis in axes:
        argv += ["--sweep", axis]
    assert campaign.main(argv) == 0
    parsed = [sweep.parse_axis(a) for a in axes]
    grid = sweep.grid(parsed)
    assert len(grid) == int(np.prod([len(a.values) for a in parsed]))
    rows = read_rows(tmp_path / "campaign.csv")
    assert len(rows) == len(grid) * n * 2
    seen = set()
    for row in rows:
        labels = dict(item.split("=") for item in row["configuration"].split(", "))
        for name, value in labels.items():
            column = f"human.{name}" if f"human.{name}" in row else f"controller.{name}"
            assert float(row[column]) == pytest.approx(float(value)), (name, row)
        assert row["human.seed"] == row["seed"] and row["seed"] in ("7", "8")
        seen.add((row["configuration"], row["seed"], row["mode"]))
    assert seen == {(c.label, s, m) for c in grid for s in ("7", "8") for m in ("safe", "bypass")}
    text = (tmp_path / "campaign.md").read_text()
    if len(grid) > 1:
        assert all(f"### {c.label}" in text for c in grid)
    for figure in ("campaign_min_d.png", "campaign_tradeoff.png"):
        assert (tmp_path / figure).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


@pytest.mark.parametrize(
    ("human", "speed"), [("disk", 0.3), ("disk", 0.7), ("body10", 1.0), ("body10", 2.4)]
)
def test_speed_is_the_random_goal_walkers_peak_speed(human, speed):
    """The Human's `speed` bounds the walker's planar speed, and a few legs reach it."""
    peak, h, steps = 0.0, 0.05, 400
    for seed in range(3):
        parameters = {"scenario": campaign_runs.RANDOM_GOALS, "seed": seed, "speed": speed}
        inst = instance(f"Human_{human}", parameters)
        try:
            for k in range(steps):
                va = [inst.get(f"human[1].va[{i}]") for i in (1, 2)]
                planar = float(np.hypot(*va))
                assert planar <= speed * (1 + 1e-9), (seed, k, planar)
                peak = max(peak, planar)
                inst.fmu.doStep(k * h, h)
        finally:
            inst.free()
    assert peak > 0.9 * speed, peak


def test_sweep_parse_errors():
    assert sweep.parse_axis("gamma=0.1, 0.5") == sweep.SweepAxis("gamma", ("0.1", "0.5"))
    for bad in ("gamma", "=1,2", "gamma=", "gamma=1,,2", "gamma=1,1"):
        with pytest.raises(sweep.SweepError):
            sweep.parse_axis(bad)
    with pytest.raises(sweep.SweepError, match="swept twice"):
        sweep.grid([sweep.parse_axis("eta=1"), sweep.parse_axis("eta=2")])


@pytest.mark.parametrize(
    ("axis", "message"),
    [
        ("speedy=1", "no such parameter.*dmin.*speed"),
        ("speed=-1,0.5", r"outside \[0.0, 15.0\]"),
        ("gamma=fast", "not a Real"),
        ("gamma=nan", "not finite"),
        ("seed=1,2", "campaign sets"),
        ("criterion=sideways", "not an item of Criterion"),
        ("criterion=9", "not an item of Criterion"),
    ],
)
def test_sweep_values_are_checked_against_the_fmus(axis, message):
    require_fmus("A")
    configuration = sweep.grid([sweep.parse_axis(axis)])[0]
    with pytest.raises(sweep.SweepError, match=message):
        sweep.resolve(
            configuration,
            FMU_DIR / "SafetyController_planar2.fmu",
            FMU_DIR / "Human_disk.fmu",
        )


def test_sweep_takes_enumeration_items_by_name_and_code():
    require_fmus("A")
    controller, human = FMU_DIR / "SafetyController_planar2.fmu", FMU_DIR / "Human_disk.fmu"
    by_name = sweep.grid([sweep.parse_axis("criterion=reactive,both")])
    by_code = sweep.grid([sweep.parse_axis("criterion=1,3")])
    values = [sweep.resolve(c, controller, human) for c in by_name + by_code]
    assert values[0] == values[2] and values[1] == values[3]
    assert values[0]["controller"]["criterion"] != values[1]["controller"]["criterion"]


def test_fmu_archive_is_named_after_its_contents(tmp_path):
    fmus = []
    for name, data in (("A.fmu", b"one"), ("B.fmu", b"two")):
        fmus.append(tmp_path / name)
        fmus[-1].write_bytes(data)
    (tmp_path / "x").mkdir()
    (tmp_path / "y").mkdir()
    first = cluster.fmu_archive(fmus, tmp_path / "x")
    assert cluster.fmu_archive(list(reversed(fmus)), tmp_path / "y").name == first.name
    fmus[1].write_bytes(b"changed")
    assert cluster.fmu_archive(fmus, tmp_path / "y").name != first.name
    with zipfile.ZipFile(first) as zf:
        assert sorted(zf.namelist()) == ["A.fmu", "B.fmu"] and zf.read("A.fmu") == b"one"
    with zipfile.ZipFile(cluster.package_archive(tmp_path)) as zf:
        names = set(zf.namelist())
    assert {"corobot/__init__.py", "corobot/campaign.py", "corobot/cluster.py"} <= names


def test_progress_line_counts_rate_and_expected_end():
    now = datetime(2026, 1, 1, 12, 0, 0)
    assert progress_line(30, 90, 10.0, now) == (
        "campaign: 30/90 runs, 3.0 runs/s, expected end 12:00:20 (in 20 s)"
    )
    assert progress_line(0, 10, 0.0, now) == "campaign: 0/10 runs, 0.0 runs/s, expected end unknown"
    assert progress_line(10, 10, 4.0, now) == "campaign: 10/10 runs, 2.5 runs/s, done in 4 s"


def test_progress_prints_at_most_every_interval_and_always_the_end():
    class Stream(list):
        def write(self, text):
            self.append(text)

        def flush(self):
            pass

    clock = iter([0.0, 0.5, 0.9, 1.6, 1.7, 5.0]).__next__
    stream = Stream()
    report = Progress(5, stream=stream, interval_s=1.0, clock=clock)
    for done in range(1, 6):  # at t = 0.5, 0.9, 1.6, 1.7, 5.0
        report(done)
    assert [line.split(",")[0] for line in stream] == [
        "campaign: 3/5 runs",
        "campaign: 5/5 runs",
    ]
    assert all(line.endswith("\n") for line in stream)


# ---------------------------------------------------------------- a real cluster


def dask_command(*args):
    return [sys.executable, "-m", "dask", *args]


def clean_env():
    """The environment without a path to the project's code."""
    return {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}


class Cluster:
    """`dask scheduler` and named `dask worker` processes on 127.0.0.1, each in its own
    process group, in folder `home` (no project code there)."""

    def __init__(self, home, worker_names):
        self.home = home
        self.file = home / "scheduler.json"
        self.procs = {}
        self._start("scheduler", dask_command(
            "scheduler", "--host", "127.0.0.1", "--port", "0", "--no-dashboard",
            "--scheduler-file", str(self.file),
        ))  # fmt: skip
        deadline = time.monotonic() + 60
        while not self.file.exists() and time.monotonic() < deadline:
            time.sleep(0.1)
        self.address = json.loads(self.file.read_text())["address"]
        assert self.address.startswith("tcp://127.0.0.1:"), self.address
        for name in worker_names:
            self._start(name, dask_command(
                "worker", self.address, "--host", "127.0.0.1", "--nthreads", "1",
                "--nworkers", "1", "--name", name, "--no-dashboard",
                "--local-directory", str(home / name),
            ))  # fmt: skip

    def _start(self, name, command):
        log = open(self.home / f"{name}.log", "w")
        self.procs[name] = subprocess.Popen(
            command, cwd=self.home, env=clean_env(), stdout=log, stderr=subprocess.STDOUT,
            start_new_session=True,
        )  # fmt: skip

    def kill(self, name):
        """SIGKILL to the worker's process group: its nanny and its worker process die at once."""
        os.killpg(self.procs[name].pid, signal.SIGKILL)
        self.procs[name].wait(timeout=30)

    def close(self):
        for proc in self.procs.values():
            if proc.poll() is None:
                os.killpg(proc.pid, signal.SIGTERM)
        for proc in self.procs.values():
            try:
                proc.wait(timeout=20)
            except subprocess.TimeoutExpired:
                os.killpg(proc.pid, signal.SIGKILL)
                proc.wait(timeout=20)


def test_cluster_campaign_survives_a_killed_worker(tmp_path):
    from distributed import Client

    require_fmus("A")
    home = tmp_path / "cluster"
    home.mkdir()
    out = tmp_path / "out"
    n, duration = 4, 8.0
    local_cluster = Cluster(home, ["wA", "wB"])
    try:
        with Client(local_cluster.address, timeout="60s") as monitor:
            monitor.wait_for_workers(2, timeout=60)
            names = {
                info["name"]: addr for addr, info in monitor.scheduler_info()["workers"].items()
            }
            cmd = [sys.executable, "-m", "corobot.campaign", "--cases", "A", "--n", str(n)]
            cmd += ["--seed", "3", "--duration", str(duration), "--fmu-dir", str(FMU_DIR)]
            cmd += ["--out", str(out), "--scheduler", local_cluster.address, "--no-plots"]
            scripts = str(campaign.cases.REPO_ROOT / "scripts")
            stdout_file = open(tmp_path / "stdout.txt", "w+")
            client = subprocess.Popen(
                cmd, cwd=scripts, stdout=stdout_file, stderr=subprocess.PIPE, text=True
            )
            progress_lines = []
            reader = threading.Thread(
                target=lambda: progress_lines.extend(client.stderr), daemon=True
            )
            reader.start()
            # Kill wA while it runs a task, once a first result is back (the client releases
            # each result it has: the scheduler then forgets that task).
            deadline = time.monotonic() + 120
            killed, submitted = False, 0
            while not killed and client.poll() is None and time.monotonic() < deadline:
                # A lambda goes to the scheduler by value (this test module is not there).
                pending = monitor.run_on_scheduler(
                    lambda dask_scheduler: sum(
                        str(key).startswith("corobot-run-") for key in dask_scheduler.tasks
                    )
                )
                submitted = max(submitted, pending)
                busy = monitor.processing().get(names["wA"], [])
                running = any(str(k).startswith("corobot-run-") for k in busy)
                if submitted == 2 * n and pending < submitted and running:
                    local_cluster.kill("wA")
                    killed = True
                time.sleep(0.02)
            client.wait(timeout=180)
            reader.join(timeout=10)
            stdout_file.seek(0)
            stdout = stdout_file.read()
            stdout_file.close()
        assert killed, "the campaign ended before wA could be killed mid-run"
        assert client.returncode == 0, stdout + "".join(progress_lines)
        # wB ran most of the tasks and unpacked the shipped FMUs once.
        unpacked = [p for p in (home / "wB").rglob("corobot_fmus_*") if p.is_dir()]
        assert len(unpacked) == 1, unpacked
        assert {p.name for p in unpacked[0].iterdir()} == {
            p.name for p in campaign.case_fmus(["A"], FMU_DIR)
        }
    finally:
        local_cluster.close()
    assert "1 worker(s) lost" in stdout, stdout
    assert any(line.startswith(f"campaign: {2 * n}/{2 * n} runs") for line in progress_lines)
    # Every run is back, in task order, with the numbers the runs give in this process.
    tasks = campaign.make_tasks(["A"], n, 3, duration, sweep.grid([]), FMU_DIR)
    local = [campaign_runs.run_task(t, FMU_DIR) for t in tasks]
    campaign_report.write_csv(local, tmp_path / "local.csv")
    remote_rows = read_rows(out / "campaign.csv")
    assert without_timing(remote_rows) == without_timing(read_rows(tmp_path / "local.csv"))


def test_a_submodule_first_imported_after_a_campaign_is_found(tmp_path):
    """An embedded cluster's scheduler runs in the client's process and puts the package zip
    it is sent first on sys.path: that zip was deleted when the campaign ended, so a `corobot`
    submodule first imported afterwards was not found (ModuleNotFoundError)."""
    scripts = Path(__file__).resolve().parents[2] / "scripts"
    code = (
        "import sys\n"
        f"sys.path.insert(0, {str(scripts)!r})\n"
        "from corobot import campaign\n"
        "rc = campaign.main(['--cases', 'A', '--n', '1', '--duration', '0.5', '--jobs', '1',\n"
        f"    '--fmu-dir', {str(FMU_DIR)!r}, '--out', {str(tmp_path)!r},\n"
        "    '--no-progress', '--no-plots'])\n"
        "assert 'corobot.stl' not in sys.modules\n"
        "import corobot.stl\n"
        "print('imported after campaign', rc)\n"
    )
    done = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, timeout=300, check=False
    )
    assert "imported after campaign 0" in done.stdout, done.stderr[-2000:]
