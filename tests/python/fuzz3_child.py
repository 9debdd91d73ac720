"""Child process of test_fuzz3.py: random FMI 3.0 call sequences against one packaged FMU, made
with raw ctypes calls into its shared library (loaded as misuse3_child.Raw3 loads it), each call
checked against an oracle.

    python fuzz3_child.py run   FMU_NAME FIRST_SEED COUNT  # sequences FIRST_SEED .. + COUNT - 1
    python fuzz3_child.py trace FMU_NAME SEED         # one sequence, every call printed first

The output protocol is fuzz_child.py's: `run` prints `ready`, then per sequence `start SEED` and
`done SEED` or `fail SEED <json>` (the violation and the call trace); `trace` prints each call
before it is made, so the last line before a crash or hang is the call that caused it. A
sequence depends only on FMU_NAME and SEED.

A sequence instantiates (eventModeUsed true or false, now and then with a hostile name, token
or resource path) and walks the co-simulation state machine: configuration mode and the
structural parameter `humans` (1..16, and 0, 17, huge), initialization, event mode with ticks
of the clock `sample` and discrete-state updates, step mode with good and bad steps, terminate,
reset, free and instantiate again. In between: getters and setters of every type on random
value references (unknown ones and ones of another type among them) with right and wrong
nValues, NULL arrays with non-zero counts, NaN/Inf/huge values; FMU states got, set, freed,
serialized and deserialized, damaged bytes (truncated, bit-flipped, forged and re-checksummed)
and stale or made-up handles among them; and now and then any call in any state.

The oracle holds the standard's co-simulation state machine as a table (ALLOWED) and the state
the instance must be in, its time and `humans`; after every call:
- the status is an fmi3Status and never Discard or Fatal; the call returned
  OK or Warning when the table allows it in the state and its arguments are valid, and Error
  when the state or the arguments are wrong;
- every Error was logged with a line starting with the function's name (while the category
  logStatusError is on), and left the state as it was (only a model failure in
  fmi3ExitInitializationMode, fmi3DoStep or fmi3UpdateDiscreteStates moves it to Error); the
  following calls, checked against the unchanged state, show it;
- no Float64 output of a controller is NaN or infinite and its `status` is 0..4; `humans`
  reads as the oracle has it;
- after an FMU state (a handle or its serialized bytes) is restored, every output reads
  bit for bit as it did when the state was saved.
"""

from __future__ import annotations

import ctypes as C
import json
import math
import random
import struct
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

from fmpy.fmi3 import (  # noqa: E402
    fmi3Boolean,
    fmi3Clock,
    fmi3Float64,
    fmi3FMUState,
    fmi3Int32,
    fmi3Int64,
    fmi3IntervalQualifier,
    fmi3String,
    fmi3UInt64,
)

from fuzz_child import (  # noqa: E402
    HOSTILE_INTS,
    HOSTILE_REALS,
    STEP_SIZES,
    UINT_MAX,
    Violation,
    _fnv1a64,
    decode_state,
    encode_state,
)
from misuse3_child import Raw3, shape_of  # noqa: E402

OK, WARNING, DISCARD, ERROR, FATAL = range(5)

INSTANTIATED, CONFIGURATION, INITIALIZATION, EVENT, STEP, TERMINATED, ERROR_STATE = (
    "Instantiated",
    "ConfigurationMode",
    "InitializationMode",
    "EventMode",
    "StepMode",
    "Terminated",
    "Error",
)
ALIVE = frozenset(
    {INSTANTIATED, CONFIGURATION, INITIALIZATION, EVENT, STEP, TERMINATED, ERROR_STATE}
)
_GET = frozenset({CONFIGURATION, INITIALIZATION, EVENT, STEP, TERMINATED, ERROR_STATE})
_SET = frozenset({INSTANTIATED, CONFIGURATION, INITIALIZATION, EVENT, STEP})
#: The types of the typed accessors, with their C value types.
TYPES = {
    "Float64": fmi3Float64,
    "Int32": fmi3Int32,
    "Int64": fmi3Int64,
    "UInt64": fmi3UInt64,
    "Boolean": fmi3Boolean,
    "String": fmi3String,
}
#: The FMI 3.0 co-simulation state machine (standard section 4.3, its table of the functions
#: callable per state), the states this FMU can reach: Reconfiguration Mode needs tunable
#: structural parameters (there are none), Intermediate Update Mode an FMU that calls back,
#: Step Discarded a step answering Discard. Error is the state a failed call leaves, in which
#: only getters, the FMU-state functions, fmi3Reset and fmi3FreeInstance remain.
ALLOWED = {
    "fmi3SetDebugLogging": ALIVE,
    "fmi3EnterConfigurationMode": frozenset({INSTANTIATED}),
    "fmi3ExitConfigurationMode": frozenset({CONFIGURATION}),
    "fmi3EnterInitializationMode": frozenset({INSTANTIATED}),
    "fmi3ExitInitializationMode": frozenset({INITIALIZATION}),
    "fmi3EnterEventMode": frozenset({STEP}),
    "fmi3EnterStepMode": frozenset({EVENT}),
    "fmi3UpdateDiscreteStates": frozenset({EVENT}),
    "fmi3GetClock": frozenset({EVENT}),
    "fmi3SetClock": frozenset({EVENT}),
    "fmi3DoStep": frozenset({STEP}),
    "fmi3Terminate": frozenset({EVENT, STEP}),
    "fmi3Reset": ALIVE,
    **{f"fmi3Get{t}": _GET for t in TYPES},
    **{f"fmi3Set{t}": _SET for t in TYPES},
    "fmi3GetFMUState": ALIVE,
    "fmi3SetFMUState": ALIVE,
    "fmi3FreeFMUState": ALIVE,
    "fmi3SerializedFMUStateSize": ALIVE,
    "fmi3SerializeFMUState": ALIVE,
    "fmi3DeserializeFMUState": ALIVE,
}
#: Where a call allowed with valid arguments may still fail, for the model's reasons, and
#: then leaves the instance in state Error.
MAY_FAIL_INTO_ERROR = {
    "fmi3ExitInitializationMode",
    "fmi3DoStep",
    "fmi3UpdateDiscreteStates",
}
#: Call-state codes of a serialized FMU state (src/fmi3/call_state.rs, declaration order);
#: None: Reconfiguration Mode, which the oracle does not model (never forged), and Fatal.
STATE_CODES = [
    INSTANTIATED,
    CONFIGURATION,
    INITIALIZATION,
    EVENT,
    STEP,
    None,
    TERMINATED,
    ERROR_STATE,
]
MAGIC3 = b"CRBTSAF3"
#: The verdict on a state whose model part is damaged: a restore of it must be refused.
UNLOADABLE = "unloadable"
HUMANS_BAD = [0, 17, 2**32, 2**63, 2**64 - 1]
LOG_CATEGORIES = [b"logStatusWarning", b"logStatusError", b"logAll", b"logSafetyIntervention"]


def encode_state3(token: bytes, code: int, t: float, start: float, model: bytes) -> bytes:
    """A serialized FMU state of the fmi3 layer: the fmi2 layout under the fmi3 magic."""
    body = MAGIC3 + encode_state(token, code, t, start, model)[8:-8]
    return body + struct.pack("<Q", _fnv1a64(body))


def bits(values) -> bytes:
    """Values as bytes, so that equal means bit for bit (NaN included)."""
    return json.dumps(
        [v.hex() if isinstance(v, float) else v for v in values], separators=(",", ":")
    ).encode()


class Sequence:
    """One seeded random call sequence, checked call by call."""

    def __init__(self, raw: Raw3, seed: int, echo=None):
        self.raw, self.dll, self.md, self.echo = raw, raw.dll, raw.md, echo
        identifier = self.md.coSimulation.modelIdentifier
        self.rng = random.Random(f"fmi3:{identifier}:{seed}")
        self.is_controller = identifier.startswith("SafetyController")
        self.vars = list(self.md.modelVariables)
        self.by_type = {t: [] for t in (*TYPES, "Clock")}
        for v in self.vars:
            self.by_type["Int64" if v.type == "Enumeration" else v.type].append(v)
        self.max_vr = max(v.valueReference for v in self.vars)
        self.outputs = {
            t: [v for v in self.by_type[t] if v.causality == "output"]
            for t in ("Float64", "Int32", "Int64", "Boolean")
        }
        self.trace: list[str] = []
        self.c = None
        self.state = None
        self.event_mode = False
        self.time = 0.0
        self.humans = 1
        self.error_log_on = True
        #: A parameter (or an input of a model other than a controller, which need not compute
        #: with any input) was given a value other than its start: the model may then refuse
        #: later settings, its initialization, steps, restores and reads for the combination,
        #: so they are not required to pass. A controller must take any input.
        self.params_dirty = False
        #: live handle -> (state, time, humans, outputs) at the save; None where unknown.
        self.handles: dict[int, tuple | None] = {}
        self.dead_handles: list[int] = []
        #: serialized states: (bytes, state, time, humans, outputs).
        self.blobs: list[tuple] = []

    # ------------------------------------------------------------------ the checked call

    def call(self, fname, *args, note="", expect="ok", on_ok=None, failing=False):
        """Make one call and check it. `expect`: "ok" (valid arguments), "error" (invalid ones)
        or "any" (valid in form, values the model may refuse); the state table overrides it.
        `on_ok(status)` moves the oracle on after OK/Warning; `failing`: an Error with valid
        arguments may be a model failure, which leaves the instance in state Error."""
        entry = f"{fname}({note})"
        if self.echo:
            self.echo(f"[{self.state}] {entry}")
        before = len(self.raw.log)
        # A function the table leaves out is checked for its arguments only.
        allowed = self.state in ALLOWED.get(fname, ALIVE)
        if not allowed:
            expect = "error"
        status = getattr(self.dll, fname)(self.c, *args)
        self.trace.append(f"[{self.state}] {entry} -> {status}")
        if status not in (OK, WARNING, ERROR):
            names = {DISCARD: "Discard", FATAL: "Fatal"}
            raise Violation(f"{fname} returned {names.get(status, status)}: {self.new_log(before)}")
        if expect == "ok" and status == ERROR and not failing:
            why = "allowed in this state" if allowed else ""
            raise Violation(
                f"{fname} answered Error in {self.state} with valid arguments ({why}): "
                f"{self.new_log(before)}"
            )
        if expect == "error" and status != ERROR:
            where = "arguments" if allowed else f"state {self.state}"
            raise Violation(f"{fname} answered {status}, but its {where} must be refused")
        if status == ERROR:
            if self.error_log_on:
                lines = [r["message"] for r in self.raw.log[before:] if r["status"] >= ERROR]
                if not any(m.startswith(fname) for m in lines):
                    raise Violation(f"{fname} answered Error without a log line naming it: {lines}")
            if failing and expect != "error":
                self.state = ERROR_STATE
            return status
        if on_ok:
            on_ok(status)
        return status

    def new_log(self, before):
        return [r["message"] for r in self.raw.log[before:]]

    def to(self, state):
        return lambda _status: setattr(self, "state", state)

    # ------------------------------------------------------------------ variables

    def count(self, v) -> int:
        shape = shape_of(v, self.humans)
        return math.prod(shape) if shape else 1

    def settable(self, v) -> bool:
        """Whether the standard lets `v` be set in the current state."""
        if v.causality == "structuralParameter":
            return self.state in (INSTANTIATED, CONFIGURATION)
        if self.state == CONFIGURATION or self.state not in _SET:
            return False
        if v.causality == "input":
            return True
        if v.causality == "parameter":
            return v.variability == "tunable" or self.state in (INSTANTIATED, INITIALIZATION)
        return False

    def start_values(self, v) -> list:
        """The start value of every element of `v` (a capsule array's start is one human's)."""
        words = str(v.start).split() if v.start is not None else ["0"]
        parse = {
            "Float64": float,
            "Boolean": lambda w: w in ("true", "1"),
            "String": lambda w: w,
        }.get("Int64" if v.type == "Enumeration" else v.type, int)
        if v.type == "String":
            values = [str(v.start or "")]
        else:
            values = [parse(w) for w in words]
        n = self.count(v)
        return (values * n)[:n] if len(values) < n else values[:n]

    def pick(self, kind, pool):
        """Variables: mostly from `pool`, sometimes any of the type, another type or none."""
        every = self.by_type[kind]
        chosen = []
        for _ in range(self.rng.choice([1, 1, 1, 2, 3, max(1, len(pool))])):
            r = self.rng.random()
            if r < 0.85 and pool:
                chosen.append(self.rng.choice(pool))
            elif r < 0.93 and every:
                chosen.append(self.rng.choice(every))
            elif r < 0.97:
                chosen.append(self.rng.choice(self.vars))  # maybe of another type
            else:
                chosen.append(None)  # unknown
        return chosen

    def vr_of(self, v) -> int:
        if v is not None:
            return v.valueReference
        return self.rng.choice(
            [self.max_vr + 1, UINT_MAX, self.rng.randint(self.max_vr + 1, 10**6)]
        )

    def same_type(self, v, kind) -> bool:
        return v is not None and ("Int64" if v.type == "Enumeration" else v.type) == kind

    def arrays(self, chosen, kind, values):
        """(vr array, nvr, value array, nValues, what is wrong or None)."""
        vrs = [self.vr_of(v) for v in chosen]
        n_values = len(values)
        wrong = None
        r = self.rng.random()
        if r < 0.08:
            n_values = max(0, n_values + self.rng.choice([-1, 1, 2, -n_values]))
            wrong = "nValues" if n_values != len(values) else None
        ctype = TYPES[kind]
        size = max(len(values), n_values, 1)
        if kind == "String":
            texts = [str(x).encode() for x in values] + [b""] * (size - len(values))
            buf = (ctype * size)(*texts)
        else:
            buf = (ctype * size)(*values)
        vr_arr = (C.c_uint * max(1, len(vrs)))(*vrs)
        if r > 0.97:
            if self.rng.random() < 0.5:
                vr_arr, wrong = None, "NULL valueReferences"
            else:
                buf, wrong = None, "NULL values"
        return vr_arr, len(vrs), buf, n_values, wrong

    # ------------------------------------------------------------------ values

    def value_for(self, v, kind, k):
        """One element's value: (value, benign)."""
        rng = self.rng
        start = self.start_values(v)[k] if v is not None and self.same_type(v, kind) else 0
        if kind == "UInt64":
            if rng.random() < 0.75:
                return rng.randint(1, 16), True
            return rng.choice(HUMANS_BAD), False
        r = rng.random()
        if r < 0.5:
            return start, True
        if kind == "Float64":
            if r < 0.8:
                return float(start) + rng.gauss(0.0, 0.3), False
            return rng.choice(HOSTILE_REALS), False
        if kind == "Boolean":
            return rng.random() < 0.5, False
        if kind == "String":
            return rng.choice(["", "walk", "\u00e9\u00e9", "x" * 300]), False
        if kind == "Int64" and r > 0.9:
            return rng.choice([2**40, -(2**63), 2**63 - 1]), False
        return rng.choice([*HOSTILE_INTS, start + 1, start - 1]), False

    # ------------------------------------------------------------------ getters and setters

    def set_values(self, kind):
        pool = [v for v in self.by_type[kind] if self.settable(v)]
        chosen = self.pick(kind, pool)
        values, benign = [], True
        for v in chosen:
            n = self.count(v) if self.same_type(v, kind) else 1
            for k in range(n):
                x, ok = self.value_for(v, kind, k)
                values.append(x)
                benign &= ok
        vr_arr, nvr, buf, n_values, wrong = self.arrays(chosen, kind, values)
        valid = all(self.same_type(v, kind) and self.settable(v) for v in chosen)
        parameters = any(v.causality == "parameter" for v in chosen if v is not None)
        expect = "error" if (wrong or not valid) else "ok"
        if expect == "ok" and kind == "UInt64" and not benign:
            expect = "error"  # humans outside 1..16
        elif expect == "ok" and (not benign or (parameters and self.params_dirty)):
            expect = "any"

        if (parameters or not self.is_controller) and not benign:
            # Set even when refused: a setter writes the values before the refused one (as the
            # FMI 2.0 layer does).
            self.params_dirty = True

        def accepted(_status):
            if kind == "UInt64":
                self.humans = values[-1]

        shown = values if len(values) <= 12 else f"{values[:12]}... ({len(values)})"
        self.call(
            f"fmi3Set{kind}",
            vr_arr,
            nvr,
            buf,
            n_values,
            note=f"{[v.name if v else None for v in chosen]}, {shown}, n={n_values}"
            + (f", {wrong}" if wrong else ""),
            expect=expect,
            on_ok=accepted,
        )

    def get_values(self, kind, chosen=None):
        if chosen is None:
            chosen = self.pick(kind, self.by_type[kind])
        total = sum(self.count(v) if self.same_type(v, kind) else 1 for v in chosen)
        vr_arr, nvr, buf, n_values, wrong = self.arrays(chosen, kind, [0] * total)
        if kind == "String":
            buf = (fmi3String * max(total, n_values, 1))() if buf is not None else None
        valid = all(self.same_type(v, kind) for v in chosen)
        # Parameters the model took may still keep it from computing its outputs.
        expect = "error" if (wrong or not valid) else ("any" if self.params_dirty else "ok")
        if self.state == CONFIGURATION and any(
            v.causality != "structuralParameter" for v in chosen if v
        ):
            # The standard reads only structural parameters here; what the layer does with
            # other variables is its choice.
            expect = "error" if expect == "error" else "any"
        status = self.call(
            f"fmi3Get{kind}",
            vr_arr,
            nvr,
            buf,
            n_values,
            note=f"{[v.name if v else None for v in chosen]}, n={n_values}"
            + (f", {wrong}" if wrong else ""),
            expect=expect,
        )
        if status in (OK, WARNING):
            self.check_values(kind, chosen, list(buf)[:total])
            return list(buf)[:total]
        return None

    def check_values(self, kind, chosen, values):
        at = 0
        for v in chosen:
            n = self.count(v)
            part = values[at : at + n]
            at += n
            if kind == "UInt64" and v.name == "humans" and part != [self.humans]:
                raise Violation(f"humans reads {part}, but {self.humans} was set")
            if not self.is_controller or v.causality != "output":
                continue
            if kind == "Float64" and not all(math.isfinite(x) for x in part):
                raise Violation(f"controller output {v.name} is not finite: {part}")
            if v.name == "status" and not all(0 <= x <= 4 for x in part):
                raise Violation(f"controller status {part} is not 0..4")

    def read_outputs(self):
        """Every output of every type, as bytes (None unless all reads were OK)."""
        if self.state not in _GET or self.state == CONFIGURATION:
            return None
        parts = []
        for kind, outs in self.outputs.items():
            if outs:
                values = self.get_exact(kind, outs)
                if values is None:
                    return None
                parts.append(values)
        return bits([x for p in parts for x in p])

    def get_exact(self, kind, chosen):
        """A getter with valid arguments, checked OK."""
        total = sum(self.count(v) for v in chosen)
        buf = (TYPES[kind] * max(1, total))()
        vrs = (C.c_uint * len(chosen))(*[v.valueReference for v in chosen])
        status = self.call(
            f"fmi3Get{kind}",
            vrs,
            len(chosen),
            buf,
            total,
            note=f"all {kind} outputs",
            expect="any" if self.params_dirty else "ok",
        )
        if status not in (OK, WARNING):
            return None
        values = list(buf)[:total]
        self.check_values(kind, chosen, values)
        return values

    # ------------------------------------------------------------------ life cycle

    def instantiate(self):
        rng, raw = self.rng, self.raw
        self.event_mode = rng.random() < 0.5
        name, token, resources = b"fuzz3", self.md.guid.encode(), raw.resources
        logging_on = rng.random() < 0.7
        refused = False
        if rng.random() < 0.1:
            what = rng.choice(["name", "token", "token", "resources"])
            if what == "name":
                name, refused = None, True
            elif what == "token":
                token, refused = rng.choice([None, b"", b"{00000000-0000-0000-0000-0}"]), True
            else:
                resources = rng.choice([None, b"", b"/nonexistent/", b"file:///x/resources/"])
        note = f"name={name!r}, token={'ok' if not refused else token!r}, resources="
        note += f"{'ok' if resources is raw.resources else resources!r}, "
        note += f"loggingOn={logging_on}, eventModeUsed={self.event_mode}"
        if self.echo:
            self.echo(f"fmi3InstantiateCoSimulation({note})")
        c = self.dll.fmi3InstantiateCoSimulation(
            name, token, resources, False, logging_on, self.event_mode, False, None, 0, None,
            raw._log_cb, raw._update_cb,
        )  # fmt: skip
        self.trace.append(f"fmi3InstantiateCoSimulation({note}) -> {'instance' if c else 'NULL'}")
        if c and refused:
            self.dll.fmi3FreeInstance(c)
            raise Violation(f"fmi3InstantiateCoSimulation accepted {note}")
        if not c and not refused:
            raise Violation(f"fmi3InstantiateCoSimulation refused {note}: {raw.log[-3:]}")
        if not c:
            return self.instantiate()
        self.c = c
        self.state, self.time, self.humans = INSTANTIATED, 0.0, 1
        self.error_log_on, self.params_dirty = True, False
        self.handles, self.dead_handles = {}, []

    def free(self):
        if self.c:
            if self.echo:
                self.echo(f"[{self.state}] fmi3FreeInstance()")
            self.dll.fmi3FreeInstance(self.c)
            self.trace.append(f"[{self.state}] fmi3FreeInstance()")
            self.c = None

    def reinstantiate(self):
        self.free()
        self.instantiate()

    def reset(self):
        def done(_status):
            self.state, self.time, self.humans, self.params_dirty = INSTANTIATED, 0.0, 1, False

        self.call("fmi3Reset", on_ok=done)

    def enter_configuration(self):
        self.call("fmi3EnterConfigurationMode", on_ok=self.to(CONFIGURATION))

    def exit_configuration(self):
        self.call("fmi3ExitConfigurationMode", on_ok=self.to(INSTANTIATED))

    def set_humans(self):
        if any(v.name == "humans" for v in self.vars):
            self.set_values("UInt64")

    def enter_initialization(self):
        rng = self.rng
        start = rng.choice(
            [0.0, 0.0, 0.0, rng.uniform(-10, 10), 1e6, math.nan, math.inf, -math.inf]
        )
        stop_defined = rng.random() < 0.3
        stop = rng.choice([start + 10.0, math.inf, start - 1.0, math.nan])
        tol_defined = rng.random() < 0.3
        valid = math.isfinite(start) and (not stop_defined or (stop == stop and stop >= start))

        def done(_status):
            self.state, self.time = INITIALIZATION, start

        self.call(
            "fmi3EnterInitializationMode",
            tol_defined,
            rng.choice([1e-6, -1.0, math.nan]),
            start,
            stop_defined,
            stop,
            note=f"start={start!r}, stop={repr(stop) if stop_defined else 'undefined'}",
            expect="ok" if valid else "error",
            on_ok=done,
        )

    def exit_initialization(self):
        self.call(
            "fmi3ExitInitializationMode",
            expect="any" if self.params_dirty else "ok",
            failing=True,
            on_ok=self.to(EVENT if self.event_mode else STEP),
        )

    def enter_event_mode(self):
        self.call(
            "fmi3EnterEventMode",
            note=f"eventModeUsed={self.event_mode}",
            expect="ok" if self.event_mode else "error",
            on_ok=self.to(EVENT),
        )

    def enter_step_mode(self):
        self.call("fmi3EnterStepMode", on_ok=self.to(STEP))

    def terminate(self):
        self.call("fmi3Terminate", on_ok=self.to(TERMINATED))

    def out_flags(self, n, null_ok=True):
        """n out-pointers to fmi3Boolean (the last a Float64 one), one NULL now and then."""
        flags = [C.byref(fmi3Boolean()) for _ in range(n - 1)] + [C.byref(fmi3Float64())]
        wrong = None
        if null_ok and self.rng.random() < 0.05:
            k = self.rng.randrange(n)
            flags[k], wrong = None, f"NULL out-pointer {k}"
        return flags, wrong

    def update_discrete_states(self):
        flags, wrong = self.out_flags(6)
        self.call(
            "fmi3UpdateDiscreteStates",
            *flags,
            note=wrong or "",
            expect="error" if wrong else ("any" if self.params_dirty else "ok"),
            failing=True,
        )

    def set_clock(self):
        clocks = self.by_type["Clock"]
        r = self.rng.random()
        if clocks and r < 0.85:
            vrs, wrong = [clocks[0].valueReference], None
        else:
            candidates = [v for v in self.vars if v.type != "Clock"]
            vrs, wrong = [self.vr_of(self.rng.choice([None, *candidates]))], "not a clock"
        values = (fmi3Clock * 1)(self.rng.random() < 0.85)
        if self.rng.random() < 0.04:
            values, wrong = None, "NULL values"
        self.call(
            "fmi3SetClock",
            (C.c_uint * 1)(*vrs),
            1,
            values,
            note=f"vr={vrs}, tick={values[0] if values else None}"
            + (f", {wrong}" if wrong else ""),
            expect="error" if wrong else "ok",
        )

    def get_clock(self):
        clocks = self.by_type["Clock"]
        vrs = [clocks[0].valueReference] if clocks else [self.max_vr + 1]
        self.call(
            "fmi3GetClock",
            (C.c_uint * 1)(*vrs),
            1,
            (fmi3Clock * 1)(),
            note=f"vr={vrs}",
            expect="ok" if clocks else "error",
        )

    def interval(self):
        """The clock's interval: not in the oracle's table (the layer decides where), but a
        refusal must be logged and an answer must be a positive finite interval."""
        clocks = self.by_type["Clock"]
        vrs = [clocks[0].valueReference] if clocks else [self.max_vr + 1]
        intervals, qualifiers = (fmi3Float64 * 1)(), (fmi3IntervalQualifier * 1)()
        status = self.call(
            "fmi3GetIntervalDecimal",
            (C.c_uint * 1)(*vrs),
            1,
            intervals,
            qualifiers,
            note=f"vr={vrs}",
            expect="any" if clocks else "error",
        )
        if status in (OK, WARNING) and not (intervals[0] > 0 and math.isfinite(intervals[0])):
            if not self.params_dirty:
                raise Violation(f"the interval of sample is {intervals[0]}")

    def do_step(self):
        rng = self.rng
        t, h, wrong = self.time, rng.choice([0.05, 0.025, 0.01, rng.uniform(1e-4, 0.2)]), None
        r = rng.random()
        if r < 0.12:
            h = rng.choice(STEP_SIZES)
            if not (h > 0 and math.isfinite(h) and math.isfinite(t + h)):
                wrong = "step size"
        elif r < 0.2:
            t = rng.choice([t + max(1.0, abs(t)), t - max(0.5, abs(t) / 2), math.nan, math.inf])
            wrong = "communication point"
        flags, null = self.out_flags(4)
        wrong = wrong or null
        note = f"t={t!r}, h={h!r}" + (f", {wrong}" if wrong else "")

        def done(_status):
            self.state, self.time = STEP, t + h

        self.call(
            "fmi3DoStep",
            t,
            h,
            rng.random() < 0.5,
            *flags,
            note=note,
            expect="error" if wrong else "any",
            failing=True,
            on_ok=done,
        )

    def debug_logging(self):
        rng = self.rng
        on = rng.random() < 0.6
        cats = rng.sample(LOG_CATEGORIES, rng.randint(0, 2))
        wrong = None
        if rng.random() < 0.1:
            cats.append(rng.choice([b"logNope", None]))
            wrong = "category"
        arr = (C.c_char_p * max(1, len(cats)))(*cats)

        def done(_status):
            if not cats or b"logStatusError" in cats:
                self.error_log_on = on

        self.call(
            "fmi3SetDebugLogging",
            on,
            len(cats),
            arr,
            note=f"on={on}, {cats}",
            expect="error" if wrong else "ok",
            on_ok=done,
        )

    # ------------------------------------------------------------------ FMU states

    def handle(self):
        """(handle, live): mostly a live one, else a freed or made-up address."""
        r = self.rng.random()
        # In the order they were made, not by address: a sequence must not depend on where
        # the allocator puts its states.
        if r < 0.8 and self.handles:
            return self.rng.choice(list(self.handles)), True
        dead = [h for h in self.dead_handles if h not in self.handles]
        if r < 0.9 and dead:
            return self.rng.choice(dead), False
        return self.rng.choice([0x1000, 0xDEADBEEF0]), False

    def snapshot(self):
        """What a restore of a state saved now must bring back."""
        return (self.state, self.time, self.humans, self.read_outputs(), self.params_dirty)

    def get_state(self):
        existing, live = (None, True)
        if self.handles and self.rng.random() < 0.2:
            existing, live = self.handle()
        saved = self.snapshot()
        slot = fmi3FMUState(existing)

        def done(_status):
            self.handles[slot.value] = saved

        self.call(
            "fmi3GetFMUState",
            C.byref(slot),
            note=f"into={existing and hex(existing)}",
            expect="ok" if live else "error",
            on_ok=done,
        )

    def restored(self, saved, what):
        """The oracle after a restore of `saved` (None: a forged state, known only in part)."""
        state, t, humans, outputs, dirty = saved
        self.state, self.time, self.humans, self.params_dirty = state, t, humans, dirty
        now = self.read_outputs() if outputs is not None else None
        if now != outputs:
            diff = [
                (k, a, b)
                for k, (a, b) in enumerate(
                    zip(json.loads(outputs), json.loads(now or b"[]"), strict=False)
                )
                if a != b
            ]
            raise Violation(
                f"the outputs after restoring {what} differ from those at its save "
                f"(element, saved, restored): {diff[:6]}"
            )

    def set_state(self):
        handle, live = self.handle()
        if self.rng.random() < 0.03:
            handle, live = None, False
        saved = self.handles.get(handle) if live else None
        expect = "ok" if live else "error"
        if saved == UNLOADABLE or (saved is not None and saved[0] == EVENT and not self.event_mode):
            expect = "error"  # a damaged model state, or no Event Mode in this instance
        elif saved is not None and saved[4]:
            expect = "any"  # the model may refuse the parameters it took when they are restored
        self.call(
            "fmi3SetFMUState",
            handle,
            note=f"{handle and hex(handle)}",
            expect=expect,
            on_ok=lambda _s: self.restored(saved, "an FMU state"),
        )

    def free_state(self):
        handle, live = self.handle()
        slot = fmi3FMUState(handle)

        def done(_status):
            del self.handles[handle]
            self.dead_handles.append(handle)
            if slot.value is not None:
                raise Violation("fmi3FreeFMUState did not set the handle to NULL")

        self.call(
            "fmi3FreeFMUState",
            C.byref(slot),
            note=hex(handle),
            expect="ok" if live else "error",
            on_ok=done,
        )

    def serialize(self):
        handle, live = self.handle()
        size = C.c_size_t()
        status = self.call(
            "fmi3SerializedFMUStateSize",
            handle,
            C.byref(size),
            note=hex(handle),
            expect="ok" if live else "error",
        )
        if status not in (OK, WARNING):
            return
        n = size.value
        short = self.rng.random() < 0.1
        length = self.rng.randrange(n) if short else n + self.rng.choice([0, 0, 5])
        buf = (C.c_uint8 * max(1, length))()
        status = self.call(
            "fmi3SerializeFMUState",
            handle,
            buf,
            length,
            note=f"{hex(handle)}, {length} of {n} bytes",
            expect="error" if short else "ok",
        )
        if status in (OK, WARNING):
            self.blobs.append((bytes(buf)[:n], *self.handles[handle]))

    def damaged(self, blob, saved):
        """A damaged copy of a serialized state: (bytes, what a restore of it must bring back
        or "refused", the damage)."""
        rng = self.rng
        kind = rng.choice(["truncate", "flip", "junk", "token", "code", "time", "humans", "model"])
        forged, verdict = self.damage(kind, blob, saved)
        return forged, verdict, kind

    def damage(self, kind, blob, saved):
        rng = self.rng
        if kind == "truncate":
            return blob[: rng.randrange(len(blob))], "refused"
        if kind == "flip":
            b = bytearray(blob)
            b[rng.randrange(len(b))] ^= 1 << rng.randrange(8)
            return bytes(b), "refused"
        if kind == "junk":
            return bytes(rng.randrange(256) for _ in range(rng.randint(0, 200))), "refused"
        token, code, t, start, model = decode_state(blob)
        if kind == "token":
            return encode_state3(b"{11111111-2222}", code, t, start, model), "refused"
        if kind == "code":
            code = rng.choice([0, 1, 2, 3, 4, 6, 7, 8, 200])
            if code >= len(STATE_CODES):
                return encode_state3(token, code, t, start, model), "refused"
            # Only the call state is forged: the outputs may then be computed anew.
            verdict = (STATE_CODES[code], t, saved[2], None, saved[4])
            return encode_state3(token, code, t, start, model), verdict
        if kind == "time":
            t2 = rng.choice([math.nan, math.inf, -1.0, t + 1.0])
            verdict = (saved[0], t2, *saved[2:]) if math.isfinite(t2) else "refused"
            return encode_state3(token, code, t2, start, model), verdict
        # The model's part is checked when it is restored: fmi3DeserializeFMUState may take it,
        # fmi3SetFMUState must refuse it.
        if kind == "humans":
            humans = rng.choice([h for h in [0, 1, 2, 16, 17, 2**64 - 1] if h != saved[2]])
            model = struct.pack("<Q", humans) + model[8:]  # the rest is sized for the saved count
            return encode_state3(token, code, t, start, model), UNLOADABLE
        cut = rng.randrange(8, len(model))
        return encode_state3(token, code, t, start, model[:cut]), UNLOADABLE

    def deserialize(self):
        if not self.blobs:
            return
        blob, *saved = self.rng.choice(self.blobs)
        verdict, damage = tuple(saved), "as saved"
        if self.rng.random() < 0.5:
            blob, verdict, damage = self.damaged(blob, saved)
        existing, live = None, True
        if self.handles and self.rng.random() < 0.2:
            existing, live = self.handle()
        slot = fmi3FMUState(existing)
        buf = (C.c_uint8 * max(1, len(blob))).from_buffer_copy(blob.ljust(1, b"\0"))
        refused = verdict == "refused" or not live
        expect = "error" if refused else ("any" if verdict == UNLOADABLE else "ok")

        def done(_status):
            self.handles[slot.value] = verdict

        status = self.call(
            "fmi3DeserializeFMUState",
            buf,
            len(blob),
            C.byref(slot),
            note=f"{len(blob)} bytes, {damage}, into={existing and hex(existing)}",
            expect=expect,
            on_ok=done,
        )
        if status in (OK, WARNING) and self.rng.random() < 0.7:
            self.set_restored(slot.value)

    def set_restored(self, handle):
        saved = self.handles[handle]
        unloadable = saved == UNLOADABLE or (saved[0] == EVENT and not self.event_mode)
        expect = "error" if unloadable else ("any" if saved[4] else "ok")
        self.call(
            "fmi3SetFMUState",
            handle,
            note=f"{hex(handle)} (deserialized)",
            expect=expect,
            on_ok=lambda _s: self.restored(saved, "a deserialized state"),
        )

    # ------------------------------------------------------------------ the sequence

    def run(self):
        try:
            self.instantiate()
            for _ in range(self.rng.randint(15, 60)):
                self.one_action()
            if self.state in _GET and self.state != CONFIGURATION:
                self.read_outputs()
        finally:
            self.free()

    def typed(self, verb):
        kinds = [k for k in TYPES if self.by_type[k]] or ["Float64"]
        kind = self.rng.choice(kinds + ["Float64"] * 2)
        return lambda: (self.set_values if verb == "set" else self.get_values)(kind)

    def one_action(self):
        rng = self.rng
        if rng.random() < 0.12:
            return rng.choice(self.any_actions())()
        s = self.state
        if s == INSTANTIATED:
            choices = [
                self.enter_configuration,
                self.set_humans,
                self.typed("set"),
                self.enter_initialization,
                self.enter_initialization,
                self.get_state,
            ]
        elif s == CONFIGURATION:
            choices = [self.set_humans, self.set_humans, self.exit_configuration, self.typed("get")]
        elif s == INITIALIZATION:
            choices = [
                self.typed("set"),
                self.typed("get"),
                self.interval,
                self.exit_initialization,
                self.exit_initialization,
            ]
        elif s == EVENT:
            choices = [
                self.set_clock,
                self.set_clock,
                self.update_discrete_states,
                self.typed("set"),
                self.typed("get"),
                self.get_clock,
                self.enter_step_mode,
                self.enter_step_mode,
                self.get_state,
                self.set_state,
            ]
        elif s == STEP:
            choices = (
                [self.typed("set")] * 3
                + [self.do_step] * 4
                + [
                    self.read_outputs,
                    self.typed("get"),
                    self.enter_event_mode,
                    self.get_state,
                    self.set_state,
                    self.serialize,
                    self.deserialize,
                    self.interval,
                ]
            )
            if rng.random() < 0.1:
                choices.append(self.terminate)
        else:
            choices = [
                self.read_outputs,
                self.set_state,
                self.deserialize,
                self.reset,
                self.reset,
                self.reinstantiate,
            ]
        return rng.choice(choices)()

    def any_actions(self):
        return [
            self.enter_configuration,
            self.exit_configuration,
            self.set_humans,
            self.enter_initialization,
            self.exit_initialization,
            self.enter_event_mode,
            self.enter_step_mode,
            self.update_discrete_states,
            self.set_clock,
            self.get_clock,
            self.do_step,
            self.terminate,
            self.reset,
            self.typed("set"),
            self.typed("get"),
            self.get_state,
            self.set_state,
            self.free_state,
            self.serialize,
            self.deserialize,
            self.debug_logging,
            self.interval,
            self.reinstantiate,
        ]


def run_sequence(raw, seed, echo=None):
    """Run one sequence; the violation (with the trace) or None."""
    raw.log.clear()
    seq = Sequence(raw, seed, echo)
    try:
        seq.run()
    except Violation as v:
        return {"violation": str(v), "trace": seq.trace}
    return None


def main(argv):
    mode, name = argv[0], argv[1]
    raw = Raw3(name=name)
    raw.free()  # the library stays loaded; each sequence makes its own instances
    if mode == "trace":
        print(json.dumps(run_sequence(raw, int(argv[2]), lambda s: print(s, flush=True))))
        return
    first, count = int(argv[2]), int(argv[3])
    print("ready", flush=True)
    for seed in range(first, first + count):
        print(f"start {seed}", flush=True)
        t0 = time.perf_counter()
        result = run_sequence(raw, seed)
        if result:
            print(f"fail {seed} {json.dumps(result)}", flush=True)
        else:
            print(f"done {seed} {time.perf_counter() - t0:.4f}", flush=True)


if __name__ == "__main__":
    main(sys.argv[1:])
