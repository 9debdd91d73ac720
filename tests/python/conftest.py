"""Shared fixtures of the Python FMU tests: where the packaged FMUs are, and helpers."""

from __future__ import annotations

import os
import sys
from pathlib import Path

import pytest

REPO_ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO_ROOT / "scripts"))

#: Packaged FMUs; COROBOT_FMU_DIR overrides (e.g. FMUs packaged elsewhere).
FMU_DIR = Path(os.environ.get("COROBOT_FMU_DIR", REPO_ROOT / "target" / "fmu"))
#: Packaged FMI 3.0 FMUs (the same models); COROBOT_FMU3_DIR overrides.
FMU3_DIR = Path(os.environ.get("COROBOT_FMU3_DIR", REPO_ROOT / "target" / "fmu3"))
PACKAGE_HINT = (
    "build and package the FMUs first: bash scripts/build_binaries.sh (scripts/test.sh runs it)"
)
ALL_FMUS = [
    "SafetyController_m16ib",
    "SafetyController_planar2",
    "ArmPlant_m16ib",
    "ArmPlant_planar2",
    "Baseline_m16ib",
    "Baseline_planar2",
    "Human_body10",
    "Human_disk",
]


def fmu_path(name: str) -> Path:
    """Path of a packaged FMU; fails the test (not skips) when it is missing."""
    path = FMU_DIR / f"{name}.fmu"
    if not path.is_file():
        pytest.fail(f"{path} is missing: {PACKAGE_HINT}", pytrace=False)
    return path


def fmu3_path(name: str) -> Path:
    """Path of a packaged FMI 3.0 FMU; fails the test (not skips) when it is missing."""
    path = FMU3_DIR / f"{name}.fmu"
    if not path.is_file():
        pytest.fail(f"{path} is missing: {PACKAGE_HINT}", pytrace=False)
    return path


def require_case_fmus() -> None:
    """Fail (not skip) unless both robots' controller, plant and baseline FMUs are packaged."""
    for name in ("SafetyController", "ArmPlant", "Baseline"):
        for robot in ("planar2", "m16ib"):
            fmu_path(f"{name}_{robot}")


def case_studies() -> list:
    """Both case studies as (key, case), after failing unless their FMUs are packaged."""
    from corobot import cases

    require_case_fmus()
    return [(key, cases.CASES[key]) for key in ("A", "B")]


@pytest.fixture
def fmu_dir() -> Path:
    """The directory of the packaged FMUs (all of them must be there)."""
    for name in ALL_FMUS:
        fmu_path(name)
    return FMU_DIR


@pytest.fixture(scope="session")
def urdf_fmu_dir(tmp_path_factory) -> Path:
    """FMUs packaged from the URDFs of example-robot-data (see urdf_truth.package_urdf_fmus)."""
    from urdf_truth import package_urdf_fmus

    out = tmp_path_factory.mktemp("urdf_fmu")
    package_urdf_fmus(out)
    return out


@pytest.fixture(scope="session")
def panda_torque_fmus(tmp_path_factory) -> tuple[Path, str]:
    """The torque-input Panda's FMUs (`panda_torque`) and what package_fmus printed."""
    from urdf_truth import PANDA_TORQUE, package_urdf_fmus

    out = tmp_path_factory.mktemp("panda_torque_fmu")
    return out, package_urdf_fmus(out, [PANDA_TORQUE])
