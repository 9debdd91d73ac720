"""Regression tests from the falsifier: every robot-caused violation it found during the work
(`scripts/falsify.py`, seed and budget in each sidecar) is kept in tests/data/falsified/ as
the Human FMU's replay file (gzipped) with its JSON sidecar, and replayed here through the
robot's case study at the sidecar's sample time. Each must now keep `no_approach` (no
robot-caused approach, with the hindsight allowance of corobot.hindsight) and the joint
limits, computed from the recorded signals with the project's own geometry."""

from __future__ import annotations

import gzip
import json
from pathlib import Path

import pytest

from conftest import FMU_DIR, REPO_ROOT, fmu_path
from corobot import falsify_runs, stl
from corobot.campaign_runs import controller_robot

FALSIFIED = REPO_ROOT / "tests" / "data" / "falsified"
SCENARIOS = sorted(p.name.removesuffix(".json") for p in FALSIFIED.glob("*.json"))


def test_the_falsified_scenarios_are_kept():
    assert len(SCENARIOS) >= 10
    for name in SCENARIOS:
        assert (FALSIFIED / f"{name}.csv.gz").exists(), name


@pytest.mark.parametrize("name", SCENARIOS)
def test_a_falsified_scenario_keeps_no_approach_and_the_joint_limits(name, tmp_path: Path):
    side = json.loads((FALSIFIED / f"{name}.json").read_text())
    robot = side["robot"]
    for role in ("SafetyController", "ArmPlant", "Baseline"):
        fmu_path(f"{role}_{robot}")
    replay = tmp_path / "replay.csv"
    replay.write_bytes(gzip.decompress((FALSIFIED / f"{name}.csv.gz").read_bytes()))
    duration = float(replay.read_text().strip().splitlines()[-1].split(",")[0])
    result = falsify_runs.simulate(robot, side["dt"], replay, duration, FMU_DIR)
    signals = stl.signals(result, controller_robot(str(FMU_DIR), robot))
    rho = stl.robustness(signals, stl.A_BRAKE_M_S2[robot])
    # It did violate it when it was found.
    assert side["robustness"]["no_approach"] < 0
    assert rho["no_approach"] >= 0, (name, stl.worst_no_approach(signals))
    assert rho["joint_limits"] >= -stl.JOINT_LIMIT_ROUNDING, name
