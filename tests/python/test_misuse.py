"""Misuse of the C API: every call the standard forbids, broken arguments and invalid values.
Each case runs in a fresh interpreter so a crash is caught and reported, not fatal to pytest:
the child must exit 0, each call must answer fmi2Error (3) and say why through the logger."""

import json
import subprocess
import sys
from pathlib import Path

import pytest

from conftest import fmu_path
from corobot import enumerations

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
from misuse_child import CASES  # noqa: E402

FMI2_ERROR = 3  # fmi2Status of a refused call (FMI 2.0 standard)


def run_case(case):
    fmu_path("SafetyController_m16ib")
    proc = subprocess.run(
        [sys.executable, str(HERE / "misuse_child.py"), case],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert proc.returncode == 0, (
        f"child crashed or failed (exit {proc.returncode}):\n{proc.stdout}\n{proc.stderr}"
    )
    return json.loads(proc.stdout.strip().splitlines()[-1])


ERROR_CASES = sorted(set(CASES) - {"nan_input", "infinite_input", "free_after_terminate"})


@pytest.mark.parametrize("case", ERROR_CASES)
def test_forbidden_call_answers_error_and_logs(case):
    report = run_case(case)
    assert report["statuses"], "the case made no call"
    assert all(s == FMI2_ERROR for s in report["statuses"]), report
    if not report["extra"].get("no_log"):  # a NULL instance has no logger to call
        errors = [r for r in report["log"] if r["status"] >= FMI2_ERROR]
        assert len(errors) >= len(report["statuses"]), (
            f"each refused call must log a reason: {report}"
        )
        assert all(r["message"] for r in errors)


@pytest.mark.parametrize("case", ["nan_input", "infinite_input"])
def test_invalid_input_gives_a_logged_safe_stop(case):
    report = run_case(case)
    extra = report["extra"]
    codes = enumerations.of_variable(fmu_path("SafetyController_m16ib"), "status")
    assert extra["controller_status"] == codes.invalid_input, report
    assert extra["finite"], "a non-finite input reached the outputs"
    assert extra["get_status"] in (0, 1) and extra["step_status"] in (0, 1), report
    assert report["log"], "the safe stop must say why through the logger"


def test_free_after_terminate_does_not_crash():
    report = run_case("free_after_terminate")
    assert report["case"] == "free_after_terminate"


def test_double_free_leaves_the_handle_null():
    report = run_case("double_free_of_state")
    assert report["extra"] == {"first": 0, "nulled": True}
