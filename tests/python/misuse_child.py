"""Child process of test_misuse.py: one misuse of SafetyController_m16ib's C API, made with raw
ctypes calls. Prints one JSON line: the status codes returned, the log records, extra facts.

    python misuse_child.py CASE             # the instance keeps the default method
    python misuse_child.py CASE METHOD...   # once per method, set before initialization

With methods, each line also names its method, and is printed before the next method's case
starts: a crash loses only the method it happened in.
"""

import ctypes
import json
import math
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from fmpy.fmi2 import FMU2Slave, fmi2FMUstate  # noqa: E402

from conftest import fmu_path  # noqa: E402
from corobot import enumerations  # noqa: E402
from corobot.cosim import extracted, make_callbacks  # noqa: E402

NAME = "SafetyController_m16ib"
H = 0.05
#: Codes of the Method items, in order.
METHOD_CODES = [item.value for item in enumerations.enumeration(fmu_path(NAME), "Method")]
#: Codes outside the Method items (just outside, and the extremes of an fmi2Integer).
OUT_OF_RANGE_METHODS = [min(METHOD_CODES) - 1, max(METHOD_CODES) + 1, -1, 2**31 - 1, -(2**31)]
#: A bad value of each method parameter (cbf, ssm, pfm), one per way of being bad: zero where
#: the parameter must be > 0, negative, NaN and infinite.
BAD_METHOD_PARAMETERS = [
    ("cbf_a1", 0.0),
    ("cbf_a2", -1.0),
    ("v_h", math.nan),
    ("v_h", 0.0),
    ("T_r", -0.1),
    ("T_s", -1.0),
    ("C", -0.5),
    ("Z_d", math.inf),
    ("Z_r", -0.01),
    ("k_rep", -1.0),
    ("d0", -1.0),
    ("d0", 0.0),
]


class Raw:
    """An FMU instance driven through raw ctypes calls that return the status codes."""

    def __init__(self, guid=None, initialize=True, method=None):
        self.method = method
        self.unzip, self.md = extracted(fmu_path(NAME))
        self.log = []
        self.callbacks = make_callbacks(self.log)
        self.fmu = FMU2Slave(
            guid=self.md.guid,
            unzipDirectory=str(self.unzip),
            modelIdentifier=NAME,
            instanceName="misuse",
        )
        self.dll = self.fmu.dll
        self.vars = {v.name: v for v in self.md.modelVariables}
        resource = (Path(self.unzip) / "resources").as_uri().encode()
        self.c = self.dll.fmi2Instantiate(
            b"misuse",
            1,
            (guid or self.md.guid).encode(),
            resource,
            ctypes.byref(self.callbacks),
            0,
            1,
        )
        if self.c and method is not None:
            code = enumerations.item_value(enumerations.of_variable(self.md, "method"), method)
            assert self.set_integer("method", code) == 0
        if self.c and initialize:
            assert self.dll.fmi2SetupExperiment(self.c, 0, 0.0, 0.0, 0, 0.0) == 0
            assert self.dll.fmi2EnterInitializationMode(self.c) == 0
            assert self.dll.fmi2ExitInitializationMode(self.c) == 0

    def vr(self, name):
        return self.vars[name].valueReference

    def set_real(self, names, values):
        vr = (ctypes.c_uint * len(names))(*[self.vr(n) for n in names])
        val = (ctypes.c_double * len(names))(*values)
        return self.dll.fmi2SetReal(self.c, vr, len(names), val)

    def get_real(self, names):
        vr = (ctypes.c_uint * len(names))(*[self.vr(n) for n in names])
        val = (ctypes.c_double * len(names))()
        status = self.dll.fmi2GetReal(self.c, vr, len(names), val)
        return status, list(val)

    def set_integer(self, name, value):
        vr = (ctypes.c_uint * 1)(self.vr(name))
        val = (ctypes.c_int * 1)(value)
        return self.dll.fmi2SetInteger(self.c, vr, 1, val)

    def get_integer(self, name):
        vr = (ctypes.c_uint * 1)(self.vr(name))
        val = (ctypes.c_int * 1)()
        status = self.dll.fmi2GetInteger(self.c, vr, 1, val)
        return status, val[0]

    def free(self):
        if self.c:
            self.dll.fmi2FreeInstance(self.c)
            self.c = None


def fixed_parameter(raw):
    return next(
        v.name
        for v in raw.md.modelVariables
        if v.causality == "parameter" and v.variability == "fixed" and v.type == "Real"
    )


def case_do_step_before_init(raw):
    return [raw.dll.fmi2DoStep(raw.c, 0.0, H, 1)], {}


def case_exit_init_without_enter(raw):
    return [raw.dll.fmi2ExitInitializationMode(raw.c)], {}


def case_enter_init_twice(raw):
    assert raw.dll.fmi2SetupExperiment(raw.c, 0, 0.0, 0.0, 0, 0.0) == 0
    assert raw.dll.fmi2EnterInitializationMode(raw.c) == 0
    return [raw.dll.fmi2EnterInitializationMode(raw.c)], {}


def case_get_before_init(raw):
    return [raw.get_real(["u[1]"])[0]], {}


def case_set_fixed_parameter_after_init(raw):
    name = fixed_parameter(raw)
    return [raw.set_real([name], [0.123])], {"parameter": name}


def case_set_method_after_init(raw):
    """Every code, the instance's own included: `method` is fixed once initialized."""
    _, before = raw.get_integer("method")
    statuses = [raw.set_integer("method", code) for code in METHOD_CODES]
    _, after = raw.get_integer("method")
    return statuses, {
        "before": before,
        "after": after,
        "step_status": raw.dll.fmi2DoStep(raw.c, 0.0, H, 1),
    }


def case_method_out_of_range(raw):
    """Codes outside the items, set before and during initialization; then initialization
    goes on with the method the instance had."""
    statuses = [raw.set_integer("method", code) for code in OUT_OF_RANGE_METHODS]
    assert raw.dll.fmi2SetupExperiment(raw.c, 0, 0.0, 0.0, 0, 0.0) == 0
    assert raw.dll.fmi2EnterInitializationMode(raw.c) == 0
    statuses += [raw.set_integer("method", code) for code in OUT_OF_RANGE_METHODS]
    exit_ = raw.dll.fmi2ExitInitializationMode(raw.c)
    _, method = raw.get_integer("method")
    return statuses, {"exit_status": exit_, "method": method, "codes": OUT_OF_RANGE_METHODS}


def _bad_parameter(method, name, value, running):
    """Set `name` = `value` on a fresh instance with `method`, before initialization (then
    initialize) or while running (then step); the statuses, what the instance holds after and
    its log."""
    raw = Raw(initialize=running, method=method)
    try:
        _, (old,) = raw.get_real([name]) if running else (0, [None])
        statuses = {"set": raw.set_real([name], [value])}
        if running:
            statuses["step"] = raw.dll.fmi2DoStep(raw.c, 0.0, H, 1)
        else:
            assert raw.dll.fmi2SetupExperiment(raw.c, 0, 0.0, 0.0, 0, 0.0) == 0
            statuses["enter"] = raw.dll.fmi2EnterInitializationMode(raw.c)
            statuses["exit"] = raw.dll.fmi2ExitInitializationMode(raw.c)
        held = raw.get_real([name])[1][0] if running else None
        return {
            "parameter": name,
            "value": repr(value),
            "running": running,
            "statuses": statuses,
            "old": old,
            "held": held,
            "log": [r.__dict__ for r in raw.log],
        }
    finally:
        raw.free()


def case_bad_method_parameter(raw):
    """Each bad method parameter on its own fresh instance, before initialization and while
    running."""
    results = [
        _bad_parameter(raw.method, name, value, running)
        for name, value in BAD_METHOD_PARAMETERS
        for running in (False, True)
    ]
    return [], {"results": results}


def case_set_output(raw):
    return [raw.set_real(["u[1]"], [1.0])], {}


def case_do_step_after_terminate(raw):
    assert raw.dll.fmi2Terminate(raw.c) == 0
    return [raw.dll.fmi2DoStep(raw.c, 0.0, H, 1)], {}


def case_set_input_after_terminate(raw):
    assert raw.dll.fmi2Terminate(raw.c) == 0
    return [raw.set_real(["q[1]"], [0.1])], {}


def case_terminate_twice(raw):
    assert raw.dll.fmi2Terminate(raw.c) == 0
    return [raw.dll.fmi2Terminate(raw.c)], {}


def case_null_instance(raw):
    vr = (ctypes.c_uint * 1)(0)
    val = (ctypes.c_double * 1)()
    return [
        raw.dll.fmi2DoStep(None, 0.0, H, 1),
        raw.dll.fmi2GetReal(None, vr, 1, val),
        raw.dll.fmi2SetReal(None, vr, 1, val),
        raw.dll.fmi2Terminate(None),
        raw.dll.fmi2EnterInitializationMode(None),
    ], {"no_log": True}


def case_null_arrays(raw):
    return [
        raw.dll.fmi2GetReal(raw.c, None, 3, None),
        raw.dll.fmi2SetReal(raw.c, None, 2, None),
        raw.dll.fmi2GetInteger(raw.c, None, 1, None),
        raw.dll.fmi2GetBoolean(raw.c, None, 1, None),
    ], {}


def case_unknown_value_reference(raw):
    vr = (ctypes.c_uint * 1)(999_999)
    val = (ctypes.c_double * 1)(0.0)
    ival = (ctypes.c_int * 1)(0)
    return [
        raw.dll.fmi2GetReal(raw.c, vr, 1, val),
        raw.dll.fmi2SetReal(raw.c, vr, 1, val),
        raw.dll.fmi2GetInteger(raw.c, vr, 1, ival),
    ], {}


def case_wrong_guid(_raw):
    raw = Raw(guid="{00000000-0000-0000-0000-000000000000}", initialize=False)
    ok = raw.c is None
    raw.free()
    return [3 if ok else 0], {"log": [r.__dict__ for r in raw.log]}


def _invalid_input(raw, name, value):
    status = raw.set_real([name], [value])
    outs = [v.name for v in raw.md.modelVariables if v.causality == "output" and v.type == "Real"]
    get_status, values = raw.get_real(outs)
    _, controller_status = raw.get_integer("status")
    step = raw.dll.fmi2DoStep(raw.c, 0.0, H, 1)
    return [], {
        "set_status": status,
        "get_status": get_status,
        "finite": all(math.isfinite(v) for v in values),
        "controller_status": controller_status,
        "step_status": step,
    }


def case_nan_input(raw):
    return _invalid_input(raw, "q[2]", float("nan"))


def case_infinite_input(raw):
    return _invalid_input(raw, "human[1].a[1]", float("inf"))


def case_zero_step(raw):
    return [raw.dll.fmi2DoStep(raw.c, 0.0, 0.0, 1)], {}


def case_negative_step(raw):
    return [raw.dll.fmi2DoStep(raw.c, 0.0, -H, 1)], {}


def case_nan_parameter(raw):
    first = raw.set_real(["dmin"], [float("nan")])
    assert raw.dll.fmi2SetupExperiment(raw.c, 0, 0.0, 0.0, 0, 0.0) == 0
    enter = raw.dll.fmi2EnterInitializationMode(raw.c)
    exit_ = raw.dll.fmi2ExitInitializationMode(raw.c) if enter == 0 else 3
    # Refused when set, or at the latest when initialization ends.
    return [3 if 3 in (first, enter, exit_) else 0], {"statuses": [first, enter, exit_]}


def case_free_after_terminate(raw):
    assert raw.dll.fmi2Terminate(raw.c) == 0
    raw.free()
    return [], {}


def case_double_free_of_state(raw):
    state = fmi2FMUstate()
    assert raw.dll.fmi2GetFMUstate(raw.c, ctypes.byref(state)) == 0
    stale = fmi2FMUstate(state.value)
    first = raw.dll.fmi2FreeFMUstate(raw.c, ctypes.byref(state))
    return [raw.dll.fmi2FreeFMUstate(raw.c, ctypes.byref(stale))], {
        "first": first,
        "nulled": state.value is None,
    }


def case_set_freed_state(raw):
    state = fmi2FMUstate()
    assert raw.dll.fmi2GetFMUstate(raw.c, ctypes.byref(state)) == 0
    stale = fmi2FMUstate(state.value)
    assert raw.dll.fmi2FreeFMUstate(raw.c, ctypes.byref(state)) == 0
    return [raw.dll.fmi2SetFMUstate(raw.c, stale)], {}


def case_truncated_serialized_state(raw):
    state = fmi2FMUstate()
    assert raw.dll.fmi2GetFMUstate(raw.c, ctypes.byref(state)) == 0
    size = ctypes.c_size_t()
    assert raw.dll.fmi2SerializedFMUstateSize(raw.c, state, ctypes.byref(size)) == 0
    buf = ctypes.create_string_buffer(size.value)
    assert raw.dll.fmi2SerializeFMUstate(raw.c, state, buf, size) == 0
    out = fmi2FMUstate()
    return [raw.dll.fmi2DeSerializeFMUstate(raw.c, buf, size.value // 2, ctypes.byref(out))], {}


UNINITIALIZED = {
    "do_step_before_init",
    "exit_init_without_enter",
    "enter_init_twice",
    "get_before_init",
    "nan_parameter",
    "method_out_of_range",
}
CASES = {name[5:]: f for name, f in globals().items() if name.startswith("case_")}


def report(case, method=None):
    """Run `case` on a fresh instance (with `method` set before initialization unless None)."""
    raw = Raw(initialize=case not in UNINITIALIZED, method=method)
    try:
        statuses, extra = CASES[case](raw)
    finally:
        raw.free()
    log = extra.pop("log", None) or [r.__dict__ for r in raw.log]
    return {"case": case, "method": method, "statuses": statuses, "extra": extra, "log": log}


def main(case, methods):
    for method in methods or [None]:
        print(json.dumps(report(case, method)), flush=True)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2:])
