"""Child process of test_misuse3.py: misuses of the FMI 3.0 SafetyController_m16ib made with
raw ctypes calls (fmpy's wrappers raise on an error status; these return it).

    python misuse3_child.py CASE...

Prints one JSON line per case, before the next case starts, so a crash loses only the case it
happened in: the statuses returned, the log records and extra facts.
"""

from __future__ import annotations

import ctypes
import json
import math
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from fmpy.fmi3 import (  # noqa: E402
    FMU3Slave,
    fmi3Boolean,
    fmi3Clock,
    fmi3Float64,
    fmi3FMUState,
    fmi3Int64,
    fmi3IntermediateUpdateCallback,
    fmi3LogMessageCallback,
    fmi3String,
    fmi3UInt64,
)

from conftest import fmu3_path  # noqa: E402
from corobot.cosim import extracted  # noqa: E402
from corobot.fmi3_instance import shape_of  # noqa: E402

NAME = "SafetyController_m16ib"
H = 0.05
UNKNOWN_VR = 999_999
#: The states of the FMI 3.0 co-simulation state machine a test can reach, in call order.
STATES = [
    "Instantiated",
    "ConfigurationMode",
    "InitializationMode",
    "EventMode",
    "StepMode",
    "Terminated",
]


class Raw3:
    """An FMI 3.0 instance driven through raw ctypes calls that return the status codes."""

    def __init__(self, event_mode=True, token=None, name=NAME):
        self.unzip, self.md = extracted(fmu3_path(name))
        self.fmu = FMU3Slave(
            guid=self.md.guid,
            unzipDirectory=str(self.unzip),
            modelIdentifier=self.md.coSimulation.modelIdentifier,
            instanceName="misuse3",
        )
        self.dll = self.fmu.dll
        self.vars = {v.name: v for v in self.md.modelVariables}
        self.log = []
        self._log_cb = fmi3LogMessageCallback(self._record)
        self._update_cb = fmi3IntermediateUpdateCallback()
        self.resources = (str(Path(self.unzip) / "resources") + "/").encode()
        self.humans = 1
        self.event_mode = event_mode
        self.c = self.dll.fmi3InstantiateCoSimulation(
            b"misuse3",
            (token or self.md.guid).encode(),
            self.resources,
            False,
            True,
            event_mode,
            False,
            None,
            0,
            None,
            self._log_cb,
            self._update_cb,
        )

    def _record(self, _env, status, category, message):
        decode = lambda b: (b or b"").decode("utf-8", "replace")  # noqa: E731
        self.log.append(
            {"status": int(status), "category": decode(category), "message": decode(message)}
        )

    def vr(self, name):
        return self.vars[name].valueReference

    def count(self, name):
        shape = shape_of(self.vars[name], self.humans)
        return math.prod(shape) if shape else 1

    def vrs(self, names):
        return (ctypes.c_uint * len(names))(*[self.vr(n) for n in names])

    def get(self, kind, ctype, names, n=None):
        total = sum(self.count(x) for x in names)
        buf = (ctype * max(total, n or 0, 1))()
        fn = getattr(self.dll, f"fmi3Get{kind}")
        status = fn(self.c, self.vrs(names), len(names), buf, total if n is None else n)
        return status, list(buf)[:total]

    def set(self, kind, ctype, names, values, n=None):
        buf = (ctype * max(len(values), 1))(*values)
        fn = getattr(self.dll, f"fmi3Set{kind}")
        return fn(self.c, self.vrs(names), len(names), buf, len(values) if n is None else n)

    def get_reals(self, names, n=None):
        return self.get("Float64", fmi3Float64, names, n)

    def set_reals(self, names, values, n=None):
        return self.set("Float64", fmi3Float64, names, values, n)

    def outputs(self, kind="Float64"):
        return [
            v.name for v in self.md.modelVariables if v.causality == "output" and v.type == kind
        ]

    def do_step(self, t=0.0, h=H):
        flags = [fmi3Boolean() for _ in range(3)]
        last = fmi3Float64()
        return self.dll.fmi3DoStep(
            self.c, t, h, True, *map(ctypes.byref, flags), ctypes.byref(last)
        )

    def update_discrete_states(self):
        flags = [fmi3Boolean() for _ in range(5)]
        time = fmi3Float64()
        return self.dll.fmi3UpdateDiscreteStates(
            self.c, *map(ctypes.byref, flags), ctypes.byref(time)
        )

    def set_clock(self, tick=True):
        return self.dll.fmi3SetClock(self.c, self.vrs(["sample"]), 1, (fmi3Clock * 1)(tick))

    def enter_initialization(self):
        return self.dll.fmi3EnterInitializationMode(self.c, False, 0.0, 0.0, False, 0.0)

    def to_state(self, state):
        """From Instantiated to `state`, each call asserted OK."""
        steps = {
            "ConfigurationMode": [self.dll.fmi3EnterConfigurationMode],
            "InitializationMode": [self.enter_initialization],
            "EventMode": [self.enter_initialization, self.dll.fmi3ExitInitializationMode],
            "StepMode": [
                self.enter_initialization,
                self.dll.fmi3ExitInitializationMode,
                self.dll.fmi3EnterStepMode,
            ],
            "Terminated": [
                self.enter_initialization,
                self.dll.fmi3ExitInitializationMode,
                self.dll.fmi3EnterStepMode,
                self.dll.fmi3Terminate,
            ],
        }.get(state, [])
        if not self.event_mode:  # initialization ends in Step Mode
            steps = [s for s in steps if s is not self.dll.fmi3EnterStepMode]
        for call in steps:
            status = call() if call.__name__ in ("enter_initialization",) else call(self.c)
            assert status == 0, (state, call, status, self.log)

    def configure(self, humans):
        """`humans` in Configuration Mode, each call asserted OK."""
        assert self.dll.fmi3EnterConfigurationMode(self.c) == 0, self.log
        assert self.set("UInt64", fmi3UInt64, ["humans"], [humans]) == 0, self.log
        assert self.dll.fmi3ExitConfigurationMode(self.c) == 0, self.log
        self.humans = humans

    def read_humans(self):
        """`humans` as the instance has it now (after a state restore, say)."""
        status, (humans,) = self.get("UInt64", fmi3UInt64, ["humans"])
        assert status == 0, self.log
        self.humans = int(humans)

    def free(self):
        if self.c:
            self.dll.fmi3FreeInstance(self.c)
            self.c = None


#: The calls of the state-machine matrix, each made on an instance in a given state.
CALLS = {
    "EnterConfigurationMode": lambda r: r.dll.fmi3EnterConfigurationMode(r.c),
    "ExitConfigurationMode": lambda r: r.dll.fmi3ExitConfigurationMode(r.c),
    "EnterInitializationMode": lambda r: r.enter_initialization(),
    "ExitInitializationMode": lambda r: r.dll.fmi3ExitInitializationMode(r.c),
    "EnterEventMode": lambda r: r.dll.fmi3EnterEventMode(r.c),
    "EnterStepMode": lambda r: r.dll.fmi3EnterStepMode(r.c),
    "UpdateDiscreteStates": lambda r: r.update_discrete_states(),
    "SetClock": lambda r: r.set_clock(True),
    "DoStep": lambda r: r.do_step(),
    "Terminate": lambda r: r.dll.fmi3Terminate(r.c),
    "GetFloat64 output": lambda r: r.get_reals(["u"])[0],
    "SetFloat64 input": lambda r: r.set_reals(["q"], [0.1] * r.count("q")),
    "SetUInt64 humans": lambda r: r.set("UInt64", fmi3UInt64, ["humans"], [1]),
    "GetUInt64 humans": lambda r: r.get("UInt64", fmi3UInt64, ["humans"])[0],
}
#: Per state, a call the standard allows there that leaves it: answered OK after a refused
#: call, it shows the refusal left the state as it was.
PROBES = {
    "Instantiated": lambda r: r.enter_initialization(),
    "ConfigurationMode": lambda r: r.dll.fmi3ExitConfigurationMode(r.c),
    "InitializationMode": lambda r: r.dll.fmi3ExitInitializationMode(r.c),
    "EventMode": lambda r: r.dll.fmi3EnterStepMode(r.c),
    "StepMode": lambda r: r.do_step(),
    "Terminated": lambda r: r.get_reals(["u"])[0],
}


def case_state_machine(_raw):
    """Every call of CALLS in every state of STATES, each on a fresh instance (eventModeUsed),
    then that state's probe."""
    results = []
    for state in STATES:
        for call, fn in CALLS.items():
            raw = Raw3()
            try:
                raw.to_state(state)
                raw.log.clear()
                status = fn(raw)
                log = list(raw.log)
                probe = PROBES[state](raw) if status == 3 else None
                results.append(
                    {"state": state, "call": call, "status": status, "probe": probe, "log": log}
                )
            finally:
                raw.free()
    return [], {"results": results}


def case_event_mode_not_used(_raw):
    raw = Raw3(event_mode=False)
    try:
        raw.to_state("EventMode")  # without eventModeUsed, initialization ends in Step Mode
        statuses = [raw.dll.fmi3EnterEventMode(raw.c), raw.dll.fmi3EnterStepMode(raw.c)]
        return statuses, {"step_after": raw.do_step(), "log": raw.log}
    finally:
        raw.free()


def case_humans_after_initialization(raw):
    raw.to_state("StepMode")
    n_q = raw.count("q")
    status = raw.set("UInt64", fmi3UInt64, ["humans"], [2])
    _, humans = raw.get("UInt64", fmi3UInt64, ["humans"])
    _, a = raw.get_reals(["human_a"])
    return [status], {
        "humans": humans[0],
        "human_a_count": len(a),
        "expected_count": raw.count("human_a"),
        "q_count": n_q,
        "step_after": raw.do_step(),
    }


def case_configuration_from_step_mode(raw):
    raw.to_state("StepMode")
    return [raw.dll.fmi3EnterConfigurationMode(raw.c)], {"step_after": raw.do_step()}


def case_null_arrays(raw):
    raw.to_state("EventMode")
    n = raw.count("u")
    vr = raw.vrs(["u"])
    in_event = [
        raw.dll.fmi3GetFloat64(raw.c, None, 1, (fmi3Float64 * n)(), n),
        raw.dll.fmi3GetFloat64(raw.c, vr, 1, None, n),
        raw.dll.fmi3SetFloat64(raw.c, raw.vrs(["q"]), 1, None, raw.count("q")),
        raw.dll.fmi3SetClock(raw.c, raw.vrs(["sample"]), 1, None),
        raw.dll.fmi3SetClock(raw.c, None, 1, (fmi3Clock * 1)(True)),
        raw.dll.fmi3UpdateDiscreteStates(raw.c, None, None, None, None, None, None),
        raw.dll.fmi3GetInt64(raw.c, raw.vrs(["status"]), 1, None, 1),
        raw.dll.fmi3GetString(raw.c, None, 2, (fmi3String * 2)(), 2),
        raw.dll.fmi3GetFMUState(raw.c, None),
    ]
    assert raw.dll.fmi3EnterStepMode(raw.c) == 0
    flag, last = fmi3Boolean(), fmi3Float64()
    in_step = [
        raw.dll.fmi3DoStep(
            raw.c, 0.0, H, True, None, ctypes.byref(flag), ctypes.byref(flag), ctypes.byref(last)
        ),
        raw.dll.fmi3DoStep(
            raw.c, 0.0, H, True, ctypes.byref(flag), ctypes.byref(flag), ctypes.byref(flag), None
        ),
    ]
    return in_event + in_step, {"step_after": raw.do_step()}


def case_wrong_n_values(raw):
    raw.to_state("StepMode")
    n = raw.count("q")
    good = [0.01 * (k + 1) for k in range(n)]
    assert raw.set_reals(["q"], good) == 0
    statuses = [
        raw.set_reals(["q"], [9.0] * (n + 1), n - 1),
        raw.set_reals(["q"], [9.0] * (n + 1), n + 1),
        raw.set_reals(["q", "dq"], [9.0] * (2 * n), 2 * n - 1),
        raw.get_reals(["human_a"], raw.count("human_a") - 1)[0],
        raw.get_reals(["human_a"], raw.count("human_a") + 3)[0],
        raw.get("Int64", fmi3Int64, ["status"], 2)[0],
    ]
    _, held = raw.get_reals(["q"])
    return statuses, {"held": held, "good": good, "step_after": raw.do_step()}


def case_unknown_value_reference(raw):
    raw.to_state("EventMode")
    vr = (ctypes.c_uint * 1)(UNKNOWN_VR)
    val = (fmi3Float64 * 1)(0.0)
    statuses = [
        raw.dll.fmi3GetFloat64(raw.c, vr, 1, val, 1),
        raw.dll.fmi3SetFloat64(raw.c, vr, 1, val, 1),
        raw.dll.fmi3GetInt64(raw.c, vr, 1, (fmi3Int64 * 1)(), 1),
        raw.dll.fmi3SetClock(raw.c, vr, 1, (fmi3Clock * 1)(True)),
        # A clock's value reference through a typed accessor is just as unknown to it.
        raw.dll.fmi3SetFloat64(raw.c, raw.vrs(["sample"]), 1, val, 1),
    ]
    return statuses, {"step_mode_after": raw.dll.fmi3EnterStepMode(raw.c)}


def _invalid_input(name, index, value, event_mode):
    """Set element `index` of `name` to `value` in Step Mode; without event mode the outputs
    follow at once, with it they follow at the next tick of `sample`."""
    raw = Raw3(event_mode=event_mode)
    try:
        raw.to_state("StepMode")
        _, values = raw.get_reals([name])
        values[index] = value
        set_status = raw.set_reals([name], values)
        if event_mode:
            for call in (
                lambda: raw.dll.fmi3EnterEventMode(raw.c),
                lambda: raw.set_clock(True),
                raw.update_discrete_states,
                lambda: raw.dll.fmi3EnterStepMode(raw.c),
            ):
                assert call() in (0, 1), raw.log
        get_status, outs = raw.get_reals(raw.outputs("Float64"))
        _, (controller_status,) = raw.get("Int64", fmi3Int64, ["status"])
        step = raw.do_step()
        _, after = raw.get_reals(raw.outputs("Float64"))
        return [], {
            "set_status": set_status,
            "get_status": get_status,
            "finite": all(math.isfinite(v) for v in outs + after),
            "controller_status": controller_status,
            "step_status": step,
            "log": raw.log,
        }
    finally:
        raw.free()


def case_nan_input(_raw):
    return _invalid_input("q", 1, float("nan"), event_mode=False)


def case_infinite_input(_raw):
    return _invalid_input("human_a", 0, float("inf"), event_mode=False)


def case_nan_input_at_a_tick(_raw):
    return _invalid_input("dq", 0, float("nan"), event_mode=True)


def case_wrong_token(_raw):
    raw = Raw3(token="{00000000-0000-0000-0000-000000000000}")
    refused = raw.c is None
    raw.free()
    return [3 if refused else 0], {"log": raw.log}


def case_other_interfaces(raw):
    me = raw.dll.fmi3InstantiateModelExchange(
        b"me", raw.md.guid.encode(), raw.resources, False, True, None, raw._log_cb
    )
    return [3 if me is None else 0], {}


def case_null_instance(raw):
    flag, last = fmi3Boolean(), fmi3Float64()
    refs = [ctypes.byref(flag)] * 3
    return [
        raw.dll.fmi3DoStep(None, 0.0, H, True, *refs, ctypes.byref(last)),
        raw.dll.fmi3EnterInitializationMode(None, False, 0.0, 0.0, False, 0.0),
        raw.dll.fmi3GetFloat64(None, raw.vrs(["u"]), 1, (fmi3Float64 * 8)(), 6),
        raw.dll.fmi3Terminate(None),
        raw.dll.fmi3GetFMUState(None, ctypes.byref(fmi3FMUState())),
    ], {"no_log": True}


def case_bad_step(raw):
    raw.to_state("StepMode")
    return [
        raw.do_step(0.0, 0.0),
        raw.do_step(0.0, -H),
        raw.do_step(0.0, float("nan")),
        raw.do_step(1.0, H),  # not the instance's time
    ], {"step_after": raw.do_step()}


def case_truncated_serialized_state(raw):
    raw.to_state("StepMode")
    state = fmi3FMUState()
    assert raw.dll.fmi3GetFMUState(raw.c, ctypes.byref(state)) == 0
    size = ctypes.c_size_t()
    assert raw.dll.fmi3SerializedFMUStateSize(raw.c, state, ctypes.byref(size)) == 0
    buf = (ctypes.c_uint8 * size.value)()
    assert raw.dll.fmi3SerializeFMUState(raw.c, state, buf, size.value) == 0
    out = fmi3FMUState()
    stale = fmi3FMUState(state.value)
    assert raw.dll.fmi3FreeFMUState(raw.c, ctypes.byref(state)) == 0
    return [
        raw.dll.fmi3DeserializeFMUState(raw.c, buf, size.value // 2, ctypes.byref(out)),
        raw.dll.fmi3SetFMUState(raw.c, stale),
        raw.dll.fmi3SetFMUState(raw.c, None),
    ], {"nulled": state.value is None, "step_after": raw.do_step()}


CASES = {name[5:]: f for name, f in globals().items() if name.startswith("case_")}


def report(case):
    """Run `case` on a fresh instance (eventModeUsed, Instantiated)."""
    raw = Raw3()
    try:
        statuses, extra = CASES[case](raw)
    finally:
        raw.free()
    log = extra.pop("log", None) or raw.log
    return {"case": case, "statuses": statuses, "extra": extra, "log": log}


def main(cases):
    for case in cases:
        print(json.dumps(report(case)), flush=True)


if __name__ == "__main__":
    main(sys.argv[1:])
