"""Misuse of the FMI 3.0 C API of SafetyController_m16ib: calls the co-simulation state machine
forbids, NULL pointers with counts, wrong nValues, unknown value references, invalid inputs, a
wrong instantiation token and the other interface types. Each answers fmi3Error (3) with a
logged reason and, by the layer's policy (src/fmi3/mod.rs), changes nothing: the instance goes
on from where it was. The cases run in a child interpreter, so a crash is reported, not fatal
to pytest."""

from __future__ import annotations

import functools
import json
import subprocess
import sys
from pathlib import Path

import pytest

from conftest import REPO_ROOT, fmu3_path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
from misuse3_child import CALLS, CASES, STATES  # noqa: E402

FMI3_ERROR = 3

#: The FMI 3.0 co-simulation state machine (standard, section 4.3 and its state table),
#: written out: per call, the states it is allowed in. This FMU has no tunable structural
#: parameters, so fmi3EnterConfigurationMode from Step or Event Mode (Reconfiguration Mode)
#: is not allowed; `humans` may also be set right after instantiation (docs/fmi3.md). Reading
#: an output in Configuration Mode is left out: the standard allows only structural
#: parameters there, and whether a layer refuses the others is not what is tested.
ALLOWED = {
    "EnterConfigurationMode": {"Instantiated"},
    "ExitConfigurationMode": {"ConfigurationMode"},
    "EnterInitializationMode": {"Instantiated"},
    "ExitInitializationMode": {"InitializationMode"},
    "EnterEventMode": {"StepMode"},
    "EnterStepMode": {"EventMode"},
    "UpdateDiscreteStates": {"EventMode"},
    "SetClock": {"EventMode"},
    "DoStep": {"StepMode"},
    "Terminate": {"EventMode", "StepMode"},
    "GetFloat64 output": {"InitializationMode", "EventMode", "StepMode", "Terminated"},
    "SetFloat64 input": {"Instantiated", "InitializationMode", "EventMode", "StepMode"},
    "SetUInt64 humans": {"Instantiated", "ConfigurationMode"},
    "GetUInt64 humans": {"ConfigurationMode", "InitializationMode", "EventMode", "StepMode",
                         "Terminated"},
}  # fmt: skip
#: Configuration Mode admits setting structural parameters only (the standard's state table);
#: the layer accepts inputs there, which test_an_input_is_not_settable_in_configuration_mode
#: holds as a known deviation.
DEVIATIONS = {("SetFloat64 input", "ConfigurationMode")}
UNCHECKED = {("GetFloat64 output", "ConfigurationMode"), *DEVIATIONS}


@functools.cache
def reports() -> dict:
    """Every case's report, from one child for all; after a crash, the case it crashed in is
    reported as such and a new child carries on with the rest."""
    fmu3_path("SafetyController_m16ib")
    out, remaining = {}, sorted(CASES)
    while remaining:
        proc = subprocess.run(
            [sys.executable, str(HERE / "misuse3_child.py"), *remaining],
            capture_output=True,
            text=True,
            timeout=300,
        )
        for line in proc.stdout.splitlines():
            report = json.loads(line)
            out[report["case"]] = report
            remaining.remove(report["case"])
        if proc.returncode != 0 and remaining:
            out[remaining.pop(0)] = {
                "crash": f"child crashed or failed (exit {proc.returncode}):\n{proc.stderr}"
            }
    return out


def run_case(case):
    report = reports()[case]
    assert "crash" not in report, report["crash"]
    return report


def error_logs(report) -> list[str]:
    return [r["message"] for r in report["log"] if r["status"] >= FMI3_ERROR]


def assert_refused_and_logged(report, reason=None):
    assert report["statuses"], "the case made no call"
    assert all(s == FMI3_ERROR for s in report["statuses"]), report
    if report["extra"].get("no_log"):  # a NULL instance has no logger to call
        return
    errors = error_logs(report)
    assert len(errors) >= len(report["statuses"]), f"each refusal must log a reason: {report}"
    if reason is not None:
        for message in errors:
            assert reason in message, (reason, message)


def test_the_table_covers_every_call_of_the_child():
    assert set(ALLOWED) == set(CALLS)


@pytest.mark.parametrize("state", STATES)
def test_every_call_answers_as_the_state_machine_says(state):
    results = [r for r in run_case("state_machine")["extra"]["results"] if r["state"] == state]
    assert {r["call"] for r in results} == set(CALLS)
    wrong = []
    for r in results:
        if (r["call"], state) in UNCHECKED:
            continue
        allowed = state in ALLOWED[r["call"]]
        if allowed != (r["status"] in (0, 1)) or (not allowed and r["status"] != FMI3_ERROR):
            wrong.append((r["call"], r["status"], r["log"]))
            continue
        if not allowed:
            # Refused with a reason naming the call, and nothing changed: the state's own
            # next call still answers OK.
            errors = [x["message"] for x in r["log"] if x["status"] >= FMI3_ERROR]
            if not errors or not all(m.startswith("fmi3") for m in errors) or r["probe"] != 0:
                wrong.append((r["call"], "log or probe", errors, r["probe"]))
    assert not wrong, wrong


def test_an_input_is_not_settable_in_configuration_mode():
    results = run_case("state_machine")["extra"]["results"]
    (r,) = [
        r for r in results if r["state"] == "ConfigurationMode" and r["call"] == "SetFloat64 input"
    ]
    assert r["status"] == FMI3_ERROR, r


def test_enter_event_mode_without_event_mode_used_is_refused():
    report = run_case("event_mode_not_used")
    assert_refused_and_logged(report)
    assert any("eventModeUsed" in m for m in error_logs(report)), report
    assert report["extra"]["step_after"] == 0


def test_humans_cannot_change_after_initialization():
    report = run_case("humans_after_initialization")
    assert_refused_and_logged(report)
    extra = report["extra"]
    assert extra["humans"] == 1 and extra["human_a_count"] == extra["expected_count"], extra
    assert extra["step_after"] == 0


def test_configuration_mode_is_not_entered_from_step_mode():
    report = run_case("configuration_from_step_mode")
    assert_refused_and_logged(report, "Reconfiguration Mode is not available")
    assert report["extra"]["step_after"] == 0


def test_null_pointers_with_counts_are_refused():
    report = run_case("null_arrays")
    assert_refused_and_logged(report, "NULL")
    assert report["extra"]["step_after"] == 0


def test_wrong_n_values_is_refused_and_changes_nothing():
    report = run_case("wrong_n_values")
    assert_refused_and_logged(report, "nValues")
    assert report["extra"]["held"] == report["extra"]["good"]
    assert report["extra"]["step_after"] == 0


def test_unknown_value_references_are_refused():
    report = run_case("unknown_value_reference")
    assert_refused_and_logged(report)
    errors = error_logs(report)
    assert sum("999999" in m for m in errors) >= 4, errors
    assert report["extra"]["step_mode_after"] == 0


def test_bad_communication_steps_are_refused():
    report = run_case("bad_step")
    assert_refused_and_logged(report)
    assert report["extra"]["step_after"] == 0


def test_a_truncated_or_freed_state_is_refused():
    report = run_case("truncated_serialized_state")
    assert_refused_and_logged(report)
    assert report["extra"]["nulled"] and report["extra"]["step_after"] == 0


def test_null_instance_is_refused():
    assert_refused_and_logged(run_case("null_instance"))


def test_a_wrong_instantiation_token_is_refused():
    report = run_case("wrong_token")
    assert_refused_and_logged(report, "instantiation token")


def test_model_exchange_is_refused():
    report = run_case("other_interfaces")
    assert_refused_and_logged(report, "co-simulation only")


@pytest.mark.parametrize("case", ["nan_input", "infinite_input", "nan_input_at_a_tick"])
def test_invalid_input_gives_a_logged_safe_stop(case):
    from corobot import enumerations

    report = run_case(case)
    extra = report["extra"]
    codes = enumerations.of_variable(
        REPO_ROOT / "modelDescription" / "SafetyController_m16ib.xml", "status"
    )
    assert extra["controller_status"] == codes.invalid_input, report
    assert extra["finite"], "a non-finite input reached the outputs"
    assert extra["get_status"] in (0, 1) and extra["step_status"] in (0, 1), report
    assert report["log"], "the safe stop must say why through the logger"
