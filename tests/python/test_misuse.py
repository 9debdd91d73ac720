"""Misuse of the C API: every call the standard forbids, broken arguments and invalid values,
each under every safety method. Each case runs in a fresh interpreter (once for all methods)
so a crash is caught and reported, not fatal to pytest: the child must exit 0, each call must
answer fmi2Error (3) and say why through the logger."""

import functools
import json
import math
import subprocess
import sys
from pathlib import Path

import pytest

from conftest import fmu_path
from corobot import enumerations
from helpers import METHODS

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
from misuse_child import BAD_METHOD_PARAMETERS, CASES  # noqa: E402

FMI2_ERROR = 3  # fmi2Status of a refused call (FMI 2.0 standard)


@functools.cache
def reports(case) -> dict:
    """The report of `case` under each method, from one child for all methods; after a crash,
    the method it crashed in is reported as such and a new child carries on with the rest."""
    fmu_path("SafetyController_m16ib")
    out, remaining = {}, list(METHODS)
    while remaining:
        proc = subprocess.run(
            [sys.executable, str(HERE / "misuse_child.py"), case, *remaining],
            capture_output=True,
            text=True,
            timeout=60 + 10 * len(remaining),
        )
        for line in proc.stdout.splitlines():
            report = json.loads(line)
            out[report["method"]] = report
            remaining.remove(report["method"])
        if proc.returncode != 0 and remaining:
            out[remaining.pop(0)] = {
                "crash": f"child crashed or failed (exit {proc.returncode}):\n{proc.stderr}"
            }
    return out


def run_case(case, method):
    report = reports(case)[method]
    assert "crash" not in report, report["crash"]
    return report


def error_logs(report) -> list[str]:
    return [r["message"] for r in report["log"] if r["status"] >= FMI2_ERROR]


ERROR_CASES = sorted(
    set(CASES) - {"nan_input", "infinite_input", "free_after_terminate", "bad_method_parameter"}
)


@pytest.mark.parametrize("method", METHODS)
@pytest.mark.parametrize("case", ERROR_CASES)
def test_forbidden_call_answers_error_and_logs(case, method):
    report = run_case(case, method)
    assert report["statuses"], "the case made no call"
    assert all(s == FMI2_ERROR for s in report["statuses"]), report
    if not report["extra"].get("no_log"):  # a NULL instance has no logger to call
        errors = [r for r in report["log"] if r["status"] >= FMI2_ERROR]
        assert len(errors) >= len(report["statuses"]), (
            f"each refused call must log a reason: {report}"
        )
        assert all(r["message"] for r in errors)


@pytest.mark.parametrize("method", METHODS)
@pytest.mark.parametrize("case", ["nan_input", "infinite_input"])
def test_invalid_input_gives_a_logged_safe_stop(case, method):
    report = run_case(case, method)
    extra = report["extra"]
    codes = enumerations.of_variable(fmu_path("SafetyController_m16ib"), "status")
    assert extra["controller_status"] == codes.invalid_input, report
    assert extra["finite"], "a non-finite input reached the outputs"
    assert extra["get_status"] in (0, 1) and extra["step_status"] in (0, 1), report
    assert report["log"], "the safe stop must say why through the logger"


@pytest.mark.parametrize("method", METHODS)
def test_free_after_terminate_does_not_crash(method):
    report = run_case("free_after_terminate", method)
    assert report["case"] == "free_after_terminate"


@pytest.mark.parametrize("method", METHODS)
def test_double_free_leaves_the_handle_null(method):
    report = run_case("double_free_of_state", method)
    assert report["extra"] == {"first": 0, "nulled": True}


@pytest.mark.parametrize("method", METHODS)
def test_method_cannot_change_after_initialization(method):
    report = run_case("set_method_after_init", method)
    code = enumerations.item_value(
        enumerations.of_variable(fmu_path("SafetyController_m16ib"), "method"), method
    )
    assert report["extra"] == {"before": code, "after": code, "step_status": 0}, report
    errors = error_logs(report)
    assert len(errors) == len(report["statuses"]), report
    for message in errors:
        assert "'method'" in message and "fixed parameter" in message, message


@pytest.mark.parametrize("method", METHODS)
def test_an_unknown_method_code_is_refused_and_the_method_kept(method):
    report = run_case("method_out_of_range", method)
    code = enumerations.item_value(
        enumerations.of_variable(fmu_path("SafetyController_m16ib"), "method"), method
    )
    assert report["extra"]["exit_status"] == 0 and report["extra"]["method"] == code, report
    errors = error_logs(report)
    assert len(errors) == len(report["statuses"]), report
    for message, bad in zip(errors, report["extra"]["codes"] * 2, strict=True):
        assert "'method'" in message and str(bad) in message, message


def test_an_unknown_method_code_is_refused_naming_the_items():
    report = run_case("method_out_of_range", "ssa")
    items = [m.name for m in enumerations.enumeration(fmu_path("SafetyController_m16ib"), "Method")]
    for message in error_logs(report):
        assert all(item in message for item in items), message


@pytest.mark.parametrize("method", METHODS)
def test_a_bad_method_parameter_is_refused_naming_it(method):
    """Refused when set or at the latest when initialization ends; while running, refused
    when set, the old value kept and the instance still steps."""
    results = run_case("bad_method_parameter", method)["extra"]["results"]
    assert len(results) == 2 * len(BAD_METHOD_PARAMETERS)
    for r in results:
        statuses, errors = r["statuses"], error_logs(r)
        where = f"{r['parameter']} = {r['value']} {'running' if r['running'] else 'before init'}"
        if r["running"]:
            assert statuses == {"set": FMI2_ERROR, "step": 0}, (where, r)
            assert r["held"] == r["old"] and math.isfinite(r["old"]), (where, r)
        else:
            assert FMI2_ERROR in statuses.values(), (where, r)
        assert errors and all(
            f"{r['parameter']} " in m or f"'{r['parameter']}'" in m for m in errors
        ), (
            where,
            errors,
        )
