"""Child process of test_fuzz.py: random FMI 2.0 call sequences against one packaged FMU, made
with raw ctypes calls into its shared library, each sequence checked against an oracle.

    python fuzz_child.py run   FMU_NAME FIRST_SEED COUNT [METHOD]  # sequences FIRST_SEED ..
    python fuzz_child.py trace FMU_NAME SEED [METHOD]   # one sequence, every call printed first

METHOD (a controller's safety method) pins it: each instance gets it set right after
instantiation and after each fmi2Reset, the sequence never sets `method` to another value but
through its rare pick of any variable, and then sets it back while it still may.

`run` prints `ready`, then per sequence `start SEED` and `done SEED` or `fail SEED <json>` (the
violations and the call trace). `trace` prints each call before it is made, so the last line
before a crash or hang is the call that caused it. A sequence depends only on FMU_NAME, SEED
and METHOD.

Sequences are mostly legal (instantiate, set parameters, initialize, set inputs, read outputs,
step, save and restore FMU states, terminate, reset, free) with hostile values mixed in: invalid
value references, NaN, infinities, huge finite values, bad step sizes and times, truncated,
bit-flipped and forged serialized FMU states (re-checksummed, so only the model can refuse
them), stale and made-up FMU state handles; and now and then any fmi2 function at all.

The oracle (checked after every call):
- the returned status is an fmi2Status; never fmi2Fatal (a caught panic) or fmi2Pending (no
  asynchronous steps); fmi2CancelStep and the three unsupported derivative functions are refused;
- a call the FMI 2.0 co-simulation state machine forbids in the instance's state is refused with
  fmi2Error and leaves the state unchanged; every fmi2Error is logged with a reason (while
  logStatusError is on);
- no value the FMU computes (outputs, locals, calculated parameters, fmi2LastSuccessfulTime) is
  NaN or infinite when the call answered fmi2OK or fmi2Warning; the controller's `status` is 0..4;
- a wrong GUID or fmuType gives no instance; an unknown FMU state handle is refused;
- fmi2DoStep refuses a step that is not positive and finite, or whose end time is not finite.
"""

from __future__ import annotations

import ctypes as C
import json
import math
import random
import struct
import sys
import tempfile
import time
import zipfile
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

from fmpy import read_model_description  # noqa: E402

from conftest import fmu_path  # noqa: E402
from corobot import enumerations  # noqa: E402
from corobot.cosim import make_callbacks  # noqa: E402

OK, WARNING, DISCARD, ERROR, FATAL, PENDING = range(6)

# Call states of the FMI 2.0 co-simulation state machine (standard section 4.2.4) that this FMU
# can reach: stepInProgress, stepFailed and stepCanceled need fmi2DoStep to answer fmi2Pending
# or fmi2Discard, which it never does (canRunAsynchronuously="false").
INSTANTIATED, INIT, STEP_COMPLETE, TERMINATED, ERROR_STATE = (
    "instantiated",
    "initializationMode",
    "stepComplete",
    "terminated",
    "error",
)
ALIVE = frozenset({INSTANTIATED, INIT, STEP_COMPLETE, TERMINATED, ERROR_STATE})
_GET = frozenset({INIT, STEP_COMPLETE, TERMINATED, ERROR_STATE})
_SET = frozenset({INSTANTIATED, INIT, STEP_COMPLETE})

#: The standard's table of the states in which each function may be called (reachable states
#: only; fmi2CancelStep needs stepInProgress, so it is never allowed here).
ALLOWED = {
    "fmi2SetDebugLogging": ALIVE,
    "fmi2SetupExperiment": frozenset({INSTANTIATED}),
    "fmi2EnterInitializationMode": frozenset({INSTANTIATED}),
    "fmi2ExitInitializationMode": frozenset({INIT}),
    "fmi2Terminate": frozenset({STEP_COMPLETE}),
    "fmi2Reset": ALIVE,
    "fmi2GetReal": _GET,
    "fmi2GetInteger": _GET,
    "fmi2GetBoolean": _GET,
    "fmi2GetString": _GET,
    "fmi2SetReal": _SET,
    "fmi2SetInteger": _SET,
    "fmi2SetBoolean": _SET,
    "fmi2SetString": _SET,
    "fmi2GetFMUstate": ALIVE,
    "fmi2SetFMUstate": ALIVE,
    "fmi2FreeFMUstate": ALIVE,
    "fmi2SerializedFMUstateSize": ALIVE,
    "fmi2SerializeFMUstate": ALIVE,
    "fmi2DeSerializeFMUstate": ALIVE,
    "fmi2GetDirectionalDerivative": _GET,
    "fmi2SetRealInputDerivatives": _SET,
    "fmi2GetRealOutputDerivatives": frozenset({STEP_COMPLETE, TERMINATED, ERROR_STATE}),
    "fmi2DoStep": frozenset({STEP_COMPLETE}),
    "fmi2CancelStep": frozenset(),
    "fmi2GetStatus": frozenset({STEP_COMPLETE, TERMINATED}),
    "fmi2GetRealStatus": frozenset({STEP_COMPLETE, TERMINATED}),
    "fmi2GetIntegerStatus": frozenset({STEP_COMPLETE, TERMINATED}),
    "fmi2GetBooleanStatus": frozenset({STEP_COMPLETE, TERMINATED}),
    "fmi2GetStringStatus": frozenset({STEP_COMPLETE, TERMINATED}),
}
#: Where an fmi2Error may also move the instance to state error (a model failure); every other
#: refused call changes nothing (src/fmi2/mod.rs, "Policy").
MAY_FAIL_INTO_ERROR = {"fmi2ExitInitializationMode", "fmi2DoStep"}
#: Always refused: declared unsupported in the modelDescription.
UNSUPPORTED = {
    "fmi2CancelStep",
    "fmi2GetDirectionalDerivative",
    "fmi2SetRealInputDerivatives",
    "fmi2GetRealOutputDerivatives",
}
#: Call-state codes of the serialized FMU state (src/fmi2/call_state.rs, declaration order).
STATE_CODES = [INSTANTIATED, INIT, STEP_COMPLETE, TERMINATED, ERROR_STATE]

HUGE = [1e20, 1e200, 4e246, 1.7e308, sys.float_info.max]
HOSTILE_REALS = [
    math.nan,
    math.inf,
    -math.inf,
    *HUGE,
    *(-x for x in HUGE),
    5e-324,
    -5e-324,
    1e-300,
    -0.0,
]
HOSTILE_INTS = [-(2**31), 2**31 - 1, -1, 0, 5, 99, 123456789]
STEP_SIZES = [
    0.0,
    -0.05,
    -1e-300,
    math.nan,
    math.inf,
    -math.inf,
    5e-324,
    1e-300,
    1e-9,
    1e20,
    1e308,
    sys.float_info.max,
]
TYPICAL_SCALE = {
    "rad": 3.5,
    "rad/s": 2.0,
    "rad/s2": 10.0,
    "N.m": 10.0,
    "m": 2.0,
    "m/s": 2.0,
    "s": 5.0,
}
UINT_MAX = 2**32 - 1

_TYPE_OF = {"Real": C.c_double, "Integer": C.c_int, "Boolean": C.c_int}


class Library:
    """The FMU's shared library, extracted once, with the ctypes signature of every function."""

    def __init__(self, name: str, workdir: Path):
        self.path = fmu_path(name)
        self.md = read_model_description(str(self.path))
        self.unzip = workdir / "fmu"
        with zipfile.ZipFile(self.path) as z:
            z.extractall(self.unzip)
        identifier = self.md.coSimulation.modelIdentifier
        self.dll = C.CDLL(str(self.unzip / "binaries" / "linux64" / f"{identifier}.so"))
        self.resources = (self.unzip / "resources").as_uri().encode()
        p, vp, i, d, sz, u = (
            C.c_void_p,
            C.POINTER(C.c_void_p),
            C.c_int,
            C.c_double,
            C.c_size_t,
            C.POINTER(C.c_uint),
        )
        sigs = {
            "fmi2GetTypesPlatform": (C.c_char_p, []),
            "fmi2GetVersion": (C.c_char_p, []),
            "fmi2SetDebugLogging": (i, [p, i, sz, C.POINTER(C.c_char_p)]),
            "fmi2Instantiate": (p, [C.c_char_p, i, C.c_char_p, C.c_char_p, p, i, i]),
            "fmi2FreeInstance": (None, [p]),
            "fmi2SetupExperiment": (i, [p, i, d, d, i, d]),
            "fmi2EnterInitializationMode": (i, [p]),
            "fmi2ExitInitializationMode": (i, [p]),
            "fmi2Terminate": (i, [p]),
            "fmi2Reset": (i, [p]),
            "fmi2GetReal": (i, [p, u, sz, C.POINTER(d)]),
            "fmi2GetInteger": (i, [p, u, sz, C.POINTER(i)]),
            "fmi2GetBoolean": (i, [p, u, sz, C.POINTER(i)]),
            "fmi2GetString": (i, [p, u, sz, vp]),
            "fmi2SetReal": (i, [p, u, sz, C.POINTER(d)]),
            "fmi2SetInteger": (i, [p, u, sz, C.POINTER(i)]),
            "fmi2SetBoolean": (i, [p, u, sz, C.POINTER(i)]),
            "fmi2SetString": (i, [p, u, sz, C.POINTER(C.c_char_p)]),
            "fmi2GetFMUstate": (i, [p, vp]),
            "fmi2SetFMUstate": (i, [p, p]),
            "fmi2FreeFMUstate": (i, [p, vp]),
            "fmi2SerializedFMUstateSize": (i, [p, p, C.POINTER(sz)]),
            "fmi2SerializeFMUstate": (i, [p, p, p, sz]),
            "fmi2DeSerializeFMUstate": (i, [p, p, sz, vp]),
            "fmi2GetDirectionalDerivative": (i, [p, u, sz, u, sz, C.POINTER(d), C.POINTER(d)]),
            "fmi2SetRealInputDerivatives": (i, [p, u, sz, C.POINTER(i), C.POINTER(d)]),
            "fmi2GetRealOutputDerivatives": (i, [p, u, sz, C.POINTER(i), C.POINTER(d)]),
            "fmi2DoStep": (i, [p, d, d, i]),
            "fmi2CancelStep": (i, [p]),
            "fmi2GetStatus": (i, [p, i, C.POINTER(i)]),
            "fmi2GetRealStatus": (i, [p, i, C.POINTER(d)]),
            "fmi2GetIntegerStatus": (i, [p, i, C.POINTER(i)]),
            "fmi2GetBooleanStatus": (i, [p, i, C.POINTER(i)]),
            "fmi2GetStringStatus": (i, [p, i, vp]),
        }
        self.functions = {}
        for fname, (restype, argtypes) in sigs.items():
            f = getattr(self.dll, fname)
            f.restype, f.argtypes = restype, argtypes
            self.functions[fname] = f
        self.variables = {
            t: [v for v in self.md.modelVariables if _scalar(v) == t]
            for t in ("Real", "Integer", "Boolean", "String")
        }
        self.max_vr = {
            t: max((v.valueReference for v in vs), default=-1) for t, vs in self.variables.items()
        }
        self.is_controller = identifier.startswith("SafetyController")


def _scalar(v) -> str:
    return "Integer" if v.type == "Enumeration" else v.type


def computed(v) -> bool:
    """Whether the FMU computes this variable's value (it is not an echo of what was set)."""
    return v.causality in ("output", "local", "calculatedParameter")


class Violation(Exception):
    """An oracle check failed."""


def _fnv1a64(data: bytes) -> int:
    h = 0xCBF29CE484222325
    for b in data:
        h = ((h ^ b) * 0x100000001B3) & 0xFFFFFFFFFFFFFFFF
    return h


def encode_state(guid: bytes, code: int, t: float, start: float, model: bytes) -> bytes:
    """A serialized FMU state in the library's format (src/fmi2/fmu_state.rs), checksummed."""
    body = (
        b"CRBTSAFE"
        + struct.pack("<II", 1, len(guid))
        + guid
        + bytes([code])
        + struct.pack("<ddQ", t, start, len(model))
        + model
    )
    return body + struct.pack("<Q", _fnv1a64(body))


def decode_state(blob: bytes):
    """(guid, call-state code, time, start time, model bytes) of a serialized state."""
    (glen,) = struct.unpack_from("<I", blob, 12)
    guid = blob[16 : 16 + glen]
    pos = 16 + glen
    code = blob[pos]
    t, start, mlen = struct.unpack_from("<ddQ", blob, pos + 1)
    model = blob[pos + 25 : pos + 25 + mlen]
    return guid, code, t, start, model


class Sequence:
    """One seeded random call sequence against a fresh instance, checked call by call."""

    def __init__(self, lib: Library, seed: int, workdir: Path, echo=None, method=None):
        self.lib, self.f, self.seed, self.workdir, self.echo = (
            lib,
            lib.functions,
            seed,
            workdir,
            echo,
        )
        identifier = lib.md.coSimulation.modelIdentifier
        self.rng = random.Random(
            f"{identifier}:{seed}" if method is None else f"{identifier}:{method}:{seed}"
        )
        #: The pinned method: its variable and code, or None.
        self.method = None
        if method is not None:
            variable = next(v for v in lib.md.modelVariables if v.name == "method")
            code = enumerations.item_value(enumerations.of_variable(lib.md, "method"), method)
            self.method = (variable, code)
        self.trace: list[str] = []
        self.log: list = []
        self.callbacks = make_callbacks(self.log)
        self.c = None
        self.states = frozenset()  # the call states the instance may be in
        self.has_logger = True  # the instance was given a logger callback
        self.error_category_on = True  # logStatusError, on from instantiation
        self.time = 0.0  # the communication point the oracle expects
        self.handles: dict[
            int, tuple[frozenset, float]
        ] = {}  # live FMU state -> (call states, time)
        self.dead_handles: list[int] = []
        self.blobs: list[
            tuple[bytes, frozenset | None, float]
        ] = []  # serialized, call states, time
        self.keep = []  # ctypes buffers that must outlive the call

    # ------------------------------------------------------------------ the checked call

    def call(self, fname: str, *args, note: str = "", computed_values=None):
        """Make one call and check what the oracle can: status range, state machine, logging."""
        entry = f"{fname}({note})"
        if self.echo:
            self.echo(entry)
        before = len(self.log)
        forbidden = fname in ALLOWED and self.c is not None and not (self.states & ALLOWED[fname])
        status = self.f[fname](*args)
        self.trace.append(f"{entry} -> {status}")
        if fname in ALLOWED and self.c is not None:
            self.check_status(fname, status, forbidden, before)
            if computed_values is not None and status in (OK, WARNING):
                computed_values()
        return status

    def check_status(self, fname, status, forbidden, log_before):
        if status not in range(6):
            raise Violation(f"{fname} returned {status}, not an fmi2Status")
        if status == FATAL:
            raise Violation(
                f"{fname} returned fmi2Fatal"
                f" (an internal error, e.g. a caught panic): {self.new_log(log_before)}"
            )
        if status == PENDING:
            raise Violation(f"{fname} returned fmi2Pending, but the FMU cannot run asynchronously")
        if forbidden and status != ERROR:
            raise Violation(
                f"{fname} answered {status} in state {sorted(self.states)}"
                f", where the standard forbids it"
            )
        if fname in UNSUPPORTED and status != ERROR:
            raise Violation(f"{fname} is declared unsupported but answered {status}")
        if status == ERROR and self.has_logger and self.error_category_on:
            reasons = [r for r in self.log[log_before:] if r.status >= ERROR and r.message]
            if not reasons:
                raise Violation(f"{fname} answered fmi2Error without logging a reason")
        if status in (OK, WARNING):
            self.states = self.states & ALLOWED[fname]
            self.transition(fname)
        elif status == ERROR and fname in MAY_FAIL_INTO_ERROR and not forbidden:
            self.states = self.states | {ERROR_STATE}

    def new_log(self, before):
        return [r.message for r in self.log[before:]]

    def transition(self, fname):
        to = {
            "fmi2EnterInitializationMode": INIT,
            "fmi2ExitInitializationMode": STEP_COMPLETE,
            "fmi2Terminate": TERMINATED,
            "fmi2Reset": INSTANTIATED,
            "fmi2DoStep": STEP_COMPLETE,
        }.get(fname)
        if to:
            self.states = frozenset({to})
        if fname == "fmi2Reset":
            self.time = 0.0

    # ------------------------------------------------------------------ values

    def typical_real(self, v) -> float:
        start = float(v.start) if v.start not in (None, "") else 0.0
        scale = TYPICAL_SCALE.get(v.unit or "", 1.0)
        if v.causality == "parameter":
            factor = self.rng.choice(
                [1.0, 1.0, 1.0, 0.5, 2.0, self.rng.uniform(0.5, 1.5), -1.0, 0.0]
            )
            return start * factor if start else self.rng.uniform(-scale, scale)
        if self.rng.random() < 0.5:
            return start + self.rng.gauss(0.0, 0.1 * scale)
        return self.rng.uniform(-scale, scale) * self.rng.choice([1.0, 1.0, 1.0, 3.0, 20.0])

    def real_value(self, v, hostile: bool) -> float:
        return (
            self.rng.choice(HOSTILE_REALS)
            if hostile and self.rng.random() < 0.3
            else self.typical_real(v)
        )

    def int_value(self, v, hostile: bool) -> int:
        if hostile and self.rng.random() < 0.3:
            return self.rng.choice(HOSTILE_INTS)
        start = int(v.start) if v.start not in (None, "") else 0
        return self.rng.choice([start, start, start + 1, start - 1, self.rng.randint(0, 4)])

    def settable(self, type_):
        """Variables this state may set (inputs; parameters before running, tunable ones after;
        not a pinned method)."""
        running = STEP_COMPLETE in self.states
        pinned = self.method[0] if self.method else None
        return [
            v
            for v in self.lib.variables[type_]
            if v.causality == "input"
            or (
                v.causality == "parameter"
                and (not running or v.variability == "tunable")
                and v is not pinned
            )
        ]

    def pin_method(self):
        """Set the pinned method, where the standard allows it (before running)."""
        if self.method is None or not self.c or not self.states <= {INSTANTIATED, INIT}:
            return
        variable, code = self.method
        status = self.call(
            "fmi2SetInteger",
            self.c,
            (C.c_uint * 1)(variable.valueReference),
            1,
            (C.c_int * 1)(code),
            note=f"method={code} (pinned)",
        )
        if status != OK:
            raise Violation(f"setting the pinned method {code} answered {status}")

    def pick_vrs(self, type_, pool):
        """Value references: mostly from `pool`, sometimes any variable or an invalid one."""
        every = self.lib.variables[type_]
        n = self.rng.choice([1, 1, 2, 3, 5, max(1, len(pool))])
        chosen = []
        for _ in range(n):
            r = self.rng.random()
            if r < 0.85 and pool:
                chosen.append(self.rng.choice(pool))
            elif r < 0.95 and every:
                chosen.append(self.rng.choice(every))
            else:
                chosen.append(None)  # invalid
        invalid = [
            self.lib.max_vr[type_] + 1,
            UINT_MAX,
            self.rng.randint(self.lib.max_vr[type_] + 1, UINT_MAX),
        ]
        vrs = [v.valueReference if v is not None else self.rng.choice(invalid) for v in chosen]
        return chosen, vrs

    # ------------------------------------------------------------------ actions

    def instantiate(self):
        md, rng = self.lib.md, self.rng
        guid, kind, resources, name = md.guid.encode(), 1, self.lib.resources, b"fuzz"
        hostile = rng.random() < 0.15
        expect_null = False
        if hostile:
            what = rng.choice(["guid", "type", "resources", "name", "callbacks", "pct"])
            if what == "guid":
                guid, expect_null = (
                    rng.choice([b"{00000000-0000-0000-0000-000000000000}", b"", None]),
                    True,
                )
            elif what == "type":
                kind, expect_null = rng.choice([0, 2, -1]), True
            elif what == "resources":
                resources = rng.choice(
                    [None, b"", b"file:///nonexistent/dir", b"http://example.com/x", b"file://%zz"]
                )
            elif what == "name":
                name, expect_null = None, True
            elif what == "pct":
                name = b"%s%n%d\xff"
        callbacks = None if hostile and rng.random() < 0.2 else C.addressof(self.callbacks)
        self.has_logger = callbacks is not None
        shown = "NULL" if callbacks is None else "ok"
        note = f"name={name!r}, type={kind}, guid={guid!r}, resources={resources!r}, "
        note += f"callbacks={shown}"
        if self.echo:
            self.echo(f"fmi2Instantiate({note})")
        c = self.f["fmi2Instantiate"](name, kind, guid, resources, callbacks, 0, rng.random() < 0.5)
        self.trace.append(f"fmi2Instantiate({note}) -> {'NULL' if not c else 'instance'}")
        if c and expect_null:
            self.f["fmi2FreeInstance"](c)
            raise Violation(f"fmi2Instantiate accepted {note}")
        return c

    def setup(self):
        rng = self.rng
        start = rng.choice(
            [0.0, 0.0, 0.0, rng.uniform(-10, 10), 1e300, 1.7e308, -1.7e308, math.nan, math.inf]
        )
        stop_defined = rng.random() < 0.3
        stop = rng.choice([start + 10.0, start - 1.0, math.nan, math.inf])
        status = self.call(
            "fmi2SetupExperiment",
            self.c,
            rng.random() < 0.5,
            1e-6,
            start,
            stop_defined,
            stop,
            note=f"start={start!r}, stop={repr(stop) if stop_defined else 'undefined'}",
        )
        if status in (OK, WARNING):
            self.time = start

    def set_values(self, type_):
        pool = self.settable(type_)
        if type_ == "String":
            return self.set_strings(pool)
        chosen, vrs = self.pick_vrs(type_, pool)
        hostile = self.rng.random() < 0.25
        if type_ == "Real":
            values = [self.real_value(v, hostile) if v is not None else 0.0 for v in chosen]
            ctype = C.c_double
        elif type_ == "Integer":
            values = [self.int_value(v, hostile) if v is not None else 0 for v in chosen]
            ctype = C.c_int
        else:
            values = [self.rng.choice([0, 1, 1, 2, -1]) for _ in chosen]
            ctype = C.c_int
        vr_arr, val_arr = self.arrays(vrs, values, ctype)
        status = self.call(
            f"fmi2Set{type_}", self.c, vr_arr, len(vrs), val_arr, note=f"vr={vrs}, values={values}"
        )
        self.check_refused_arguments(f"fmi2Set{type_}", status, chosen, vr_arr)
        if self.method and type_ == "Integer" and self.method[0] in chosen:
            self.pin_method()  # the random pick of any variable set it: pin it again

    @staticmethod
    def check_refused_arguments(fname, status, chosen, vr_arr):
        """An invalid value reference, or NULL arrays with a non-zero count, must be refused."""
        if status in (OK, WARNING) and (None in chosen or (vr_arr is None and chosen)):
            raise Violation(f"{fname} accepted an invalid value reference or a NULL array")

    def arrays(self, vrs, values, ctype):
        """ctypes arrays, or now and then NULL with a non-zero count or NULL with zero."""
        r = self.rng.random()
        if r < 0.03:
            return None, None
        vr_arr = (C.c_uint * len(vrs))(*vrs)
        val_arr = (ctype * len(values))(*values)
        return vr_arr, val_arr

    def set_strings(self, pool):
        chosen, vrs = self.pick_vrs("String", pool)
        texts = [self.replay_file() for _ in chosen]
        arr = (C.c_char_p * len(texts))(*texts)
        self.call(
            "fmi2SetString",
            self.c,
            (C.c_uint * len(vrs))(*vrs),
            len(vrs),
            arr,
            note=f"vr={vrs}, values={texts}",
        )

    def replay_file(self):
        """A path to a replay CSV, good or hostile, or a hostile string."""
        rng = self.rng
        kind = rng.choice(
            [
                "good",
                "good",
                "nan",
                "huge",
                "garbage",
                "backwards",
                "header",
                "missing",
                "dir",
                "raw",
                "null",
            ]
        )
        if kind == "missing":
            return b"/nonexistent/replay.csv"
        if kind == "dir":
            return str(self.workdir).encode()
        if kind == "raw":
            return rng.choice([b"", b"\xff\xfe", b"%s%s%s", b"x" * 5000])
        if kind == "null":
            return None
        rows = ["time,x,y,yaw,arm_reach"]
        for k in range(rng.randint(2, 6)):
            x, y = rng.uniform(-2, 2), rng.uniform(-2, 2)
            t = k * 0.5 if kind != "backwards" else -k * 0.5
            row = [t, x, y, rng.uniform(-3, 3), rng.uniform(0, 0.5)]
            if kind in ("nan", "huge") and k == 1:
                row[rng.randrange(5)] = math.nan if kind == "nan" else rng.choice(HUGE)
            rows.append(",".join(repr(v) for v in row))
        if kind == "garbage":
            rows.append("1.0,abc,,\x01")
        if kind == "header":
            rows = rows[:1]
        path = self.workdir / f"replay_{self.seed}_{len(self.trace)}.csv"
        path.write_text("\n".join(rows) + "\n")
        return str(path).encode()

    def get_values(self, type_, outputs_mostly=True):
        every = self.lib.variables[type_]
        pool = [v for v in every if computed(v)] if outputs_mostly else every
        if self.rng.random() < 0.3:
            pool = every
        chosen, vrs = self.pick_vrs(type_, pool)
        ctype = {"Real": C.c_double, "Integer": C.c_int, "Boolean": C.c_int, "String": C.c_void_p}[
            type_
        ]
        vr_arr, out = self.arrays(vrs, [0] * len(vrs), ctype)

        def check():
            self.check_refused_arguments(f"fmi2Get{type_}", OK, chosen, vr_arr)
            for v, x in zip(chosen, list(out), strict=False):
                self.check_value(v, x)

        self.call(
            f"fmi2Get{type_}",
            self.c,
            vr_arr,
            len(vrs),
            out,
            note=f"vr={vrs}",
            computed_values=check,
        )

    def check_value(self, v, x):
        if v.type == "Real" and computed(v) and not math.isfinite(x):
            raise Violation(f"{v.name} = {x} returned with fmi2OK")
        if v.name == "status" and self.lib.is_controller and x not in range(5):
            raise Violation(f"status = {x} is not 0..4")
        if v.type == "String" and not x:
            raise Violation(f"fmi2GetString gave NULL for {v.name}")

    def read_all_outputs(self):
        """Every computed Real, Integer and Boolean at once, as a master records a step."""
        for type_ in ("Real", "Integer", "Boolean"):
            vs = [v for v in self.lib.variables[type_] if computed(v)]
            if not vs:
                continue
            vrs = (C.c_uint * len(vs))(*[v.valueReference for v in vs])
            out = (_TYPE_OF[type_] * len(vs))()
            self.call(
                f"fmi2Get{type_}",
                self.c,
                vrs,
                len(vs),
                out,
                note="all outputs",
                computed_values=lambda vs=vs, out=out: [
                    self.check_value(v, x) for v, x in zip(vs, out, strict=False)
                ],
            )

    def do_step(self):
        rng = self.rng
        t = self.time
        r = rng.random()
        if r < 0.08:
            t = rng.choice([t + 1.0, t - 1e-3, math.nan, math.inf, -1e300])
        if r > 0.85:
            h = rng.choice(STEP_SIZES + [rng.uniform(1.0, 30.0)])
        else:
            h = rng.choice([0.05, 0.05, 0.01, 0.1, 0.002, rng.uniform(1e-4, 0.5)])
        status = self.call("fmi2DoStep", self.c, t, h, rng.random() < 0.5, note=f"t={t!r}, h={h!r}")
        valid = math.isfinite(t) and h > 0 and math.isfinite(h)
        if status in (OK, WARNING):
            if not valid or not math.isfinite(t + h):
                raise Violation(
                    f"fmi2DoStep(t={t!r}, h={h!r})"
                    f" accepted a step that is not positive and finite or ends at a non-finite time"
                )
            self.time = t + h

    def status_query(self):
        rng = self.rng
        kind = rng.choice([0, 1, 2, 3, 2, 3, -1, 4, 77])
        which = rng.choice(
            [
                "fmi2GetStatus",
                "fmi2GetRealStatus",
                "fmi2GetIntegerStatus",
                "fmi2GetBooleanStatus",
                "fmi2GetStringStatus",
            ]
        )
        ctype = {
            "fmi2GetStatus": C.c_int,
            "fmi2GetRealStatus": C.c_double,
            "fmi2GetIntegerStatus": C.c_int,
            "fmi2GetBooleanStatus": C.c_int,
            "fmi2GetStringStatus": C.c_void_p,
        }[which]
        value = ctype()
        ptr = None if rng.random() < 0.05 else C.byref(value)

        def check():
            if which == "fmi2GetRealStatus" and not math.isfinite(value.value):
                raise Violation(f"fmi2LastSuccessfulTime = {value.value}")

        self.call(
            which,
            self.c,
            kind,
            ptr,
            note=f"kind={kind}, value={'NULL' if ptr is None else 'ptr'}",
            computed_values=check,
        )

    def debug_logging(self):
        rng = self.rng
        names = [
            b"logStatusError",
            b"logStatusWarning",
            b"logAll",
            b"logSafetyIntervention",
            b"nonsense",
            None,
        ]
        cats = rng.sample(names, rng.randint(0, 3))
        on = rng.random() < 0.7
        arr = (C.c_char_p * len(cats))(*cats) if cats else None
        status = self.call(
            "fmi2SetDebugLogging", self.c, on, len(cats), arr, note=f"on={on}, categories={cats}"
        )
        if status == OK and (not cats or b"logStatusError" in cats):
            self.error_category_on = on

    def unsupported(self):
        rng = self.rng
        which = rng.choice(sorted(UNSUPPORTED))
        vr = (C.c_uint * 1)(0)
        d = (C.c_double * 1)(1.0)
        order = (C.c_int * 1)(1)
        if which == "fmi2CancelStep":
            self.call(which, self.c)
        elif which == "fmi2GetDirectionalDerivative":
            self.call(which, self.c, vr, 1, vr, 1, d, (C.c_double * 1)())
        else:
            self.call(which, self.c, vr, 1, order, d)

    # ------------------------------------------------------------------ FMU states

    def live_or_forged_handle(self):
        rng = self.rng
        r = rng.random()
        if r < 0.8 and self.handles:
            return rng.choice(sorted(self.handles)), True
        # The allocator may hand a freed address out again as a new state: then it is live.
        dead = [h for h in self.dead_handles if h not in self.handles]
        if r < 0.9 and dead:
            return rng.choice(dead), False
        return rng.choice(
            [0x1000, 0xDEADBEEF0, (max(self.handles) + 16) if self.handles else 0x2000]
        ), False

    def get_state(self):
        existing = None
        if self.handles and self.rng.random() < 0.3:
            existing, _ = self.live_or_forged_handle()
        slot = C.c_void_p(existing)
        status = self.call(
            "fmi2GetFMUstate", self.c, C.byref(slot), note=f"into={existing and hex(existing)}"
        )
        if status in (OK, WARNING):
            if existing is not None and existing not in self.handles:
                raise Violation(f"fmi2GetFMUstate accepted an unknown FMU state {existing:#x}")
            self.handles[slot.value] = (self.states, self.time)
        elif existing is None and status != ERROR:
            raise Violation(f"fmi2GetFMUstate answered {status}")

    def set_state(self):
        handle, live = self.live_or_forged_handle()
        if self.rng.random() < 0.03:
            handle, live = None, False
        status = self.call("fmi2SetFMUstate", self.c, handle, note=f"{handle and hex(handle)}")
        if status in (OK, WARNING):
            if not live:
                raise Violation("fmi2SetFMUstate accepted an unknown or freed FMU state")
            self.states, self.time = self.handles[handle]

    def free_state(self):
        handle, live = self.live_or_forged_handle()
        slot = C.c_void_p(handle)
        status = self.call("fmi2FreeFMUstate", self.c, C.byref(slot), note=f"{hex(handle)}")
        if status in (OK, WARNING):
            if not live:
                raise Violation("fmi2FreeFMUstate accepted an unknown or freed FMU state")
            del self.handles[handle]
            self.dead_handles.append(handle)
            if slot.value is not None:
                raise Violation("fmi2FreeFMUstate did not set the handle to NULL")

    def serialize(self):
        handle, live = self.live_or_forged_handle()
        size = C.c_size_t()
        status = self.call(
            "fmi2SerializedFMUstateSize", self.c, handle, C.byref(size), note=f"{hex(handle)}"
        )
        if status not in (OK, WARNING):
            return
        if not live:
            raise Violation("fmi2SerializedFMUstateSize accepted an unknown FMU state")
        n = size.value
        short = self.rng.random() < 0.1
        buf_len = n - self.rng.randint(1, n) if short else n + self.rng.choice([0, 0, 7])
        buf = C.create_string_buffer(max(buf_len, 1))
        status = self.call(
            "fmi2SerializeFMUstate",
            self.c,
            handle,
            buf,
            buf_len,
            note=f"{hex(handle)}, size={buf_len} of {n}",
        )
        if status in (OK, WARNING):
            if short:
                raise Violation(f"fmi2SerializeFMUstate wrote {n} bytes into a buffer of {buf_len}")
            states, t = self.handles[handle]
            self.blobs.append((buf.raw[:n], states, t))

    def hostile_blob(self, blob: bytes, states, t):
        """A damaged or forged copy of a serialized state; (bytes, call states if it must be
        accepted as it is else None, time)."""
        rng = self.rng
        kind = rng.choice(
            [
                "truncate",
                "flip",
                "forge_model",
                "forge_model",
                "forge_header",
                "foreign",
                "empty",
                "junk",
            ]
        )
        if kind == "truncate":
            return blob[: rng.randrange(len(blob))], None, t
        if kind == "flip":
            b = bytearray(blob)
            b[rng.randrange(len(b))] ^= 1 << rng.randrange(8)
            return bytes(b), None, t
        if kind == "empty":
            return b"", None, t
        if kind == "junk":
            return bytes(rng.randrange(256) for _ in range(rng.randint(1, 300))), None, t
        guid, code, bt, start, model = decode_state(blob)
        if kind == "foreign":
            return (
                encode_state(b"{11111111-2222-3333-4444-555555555555}", code, bt, start, model),
                None,
                t,
            )
        if kind == "forge_header":
            field = rng.choice(["code", "time", "start", "length"])
            if field == "code":
                code = rng.choice([0, 1, 2, 3, 4, 5, 200])
            elif field == "time":
                bt = rng.choice([math.nan, math.inf, 1.7e308, -5.0, bt + 1.0])
            elif field == "start":
                start = rng.choice([math.nan, 1e300, -1e300])
            forged = encode_state(guid, code, bt, start, model)
            if field == "length":
                forged = (
                    forged[: -8 - len(model) - 8]
                    + struct.pack("<Q", 2**63)
                    + forged[-8 - len(model) :]
                )
            ok_states = frozenset({STATE_CODES[code]}) if code < len(STATE_CODES) else None
            return forged, ok_states, bt
        return encode_state(guid, code, bt, start, self.forge_model(model)), None, t

    def forge_model(self, model: bytes) -> bytes:
        """The model's JSON state with one number, list or field replaced by a hostile one."""
        rng = self.rng
        try:
            doc = json.loads(model)
        except ValueError:
            return model[::-1]
        leaves = []

        def walk(node, path):
            if isinstance(node, dict):
                for k, v in node.items():
                    walk(v, path + [k])
            elif isinstance(node, list):
                for i, v in enumerate(node):
                    walk(v, path + [i])
                leaves.append(path)
            else:
                leaves.append(path)

        walk(doc, [])
        if not leaves or rng.random() < 0.1:
            return model[: len(model) // 2]
        path = rng.choice(leaves)
        parent = doc
        for key in path[:-1]:
            parent = parent[key]
        key = path[-1] if path else None
        if key is None:
            return b"[]"
        old = parent[key]
        if isinstance(old, list):
            parent[key] = old[:-1] if old and rng.random() < 0.5 else old + old[:1]
        elif isinstance(old, bool):
            parent[key] = not old
        elif (
            isinstance(old, int)
            and old >= 0
            and ("reals" in path or "time" in path or rng.random() < 0.5)
        ):
            # Reals are stored as IEEE bit patterns (src/models/state.rs).
            parent[key] = struct.unpack("<Q", struct.pack("<d", rng.choice(HOSTILE_REALS)))[0]
        elif isinstance(old, int):
            parent[key] = rng.choice(HOSTILE_INTS)
        elif isinstance(old, str):
            parent[key] = rng.choice(["", "/nonexistent", "\u00e9" * 3])
        else:
            parent[key] = None
        return json.dumps(doc).encode()

    def deserialize(self):
        rng = self.rng
        if not self.blobs:
            return
        blob, states, t = rng.choice(self.blobs)
        must_match = states
        if rng.random() < 0.6:
            blob, must_match, t = self.hostile_blob(blob, states, t)
        existing = None
        if self.handles and rng.random() < 0.2:
            existing, _ = self.live_or_forged_handle()
        slot = C.c_void_p(existing)
        buf = C.create_string_buffer(blob, max(len(blob), 1))
        status = self.call(
            "fmi2DeSerializeFMUstate",
            self.c,
            buf if blob else None,
            len(blob),
            C.byref(slot),
            note=f"{len(blob)} bytes{' (hostile)' if must_match is not states else ''}, "
            f"into={existing and hex(existing)}",
        )
        if status in (OK, WARNING):
            if existing is not None and existing not in self.handles:
                raise Violation(
                    "fmi2DeSerializeFMUstate accepted an unknown FMU state to overwrite"
                )
            # A forged state the FMU accepts may claim any call state: unknown to the oracle
            # unless only the header was forged, so allow every state until a call tells.
            self.handles[slot.value] = (must_match or ALIVE, t)

    # ------------------------------------------------------------------ the sequence

    def run(self):
        try:
            self.c = self.instantiate() or self.instantiate_plain()
            self.states = frozenset({INSTANTIATED})
            self.pin_method()
            for _ in range(self.rng.randint(10, 60)):
                self.one_action()
            if self.states & _GET:
                self.read_all_outputs()
        finally:
            if self.c:
                if self.echo:
                    self.echo("fmi2FreeInstance()")
                self.f["fmi2FreeInstance"](self.c)
                self.trace.append("fmi2FreeInstance()")
                self.c = None

    def instantiate_plain(self):
        c = self.f["fmi2Instantiate"](
            b"fuzz",
            1,
            self.lib.md.guid.encode(),
            self.lib.resources,
            C.addressof(self.callbacks),
            0,
            1,
        )
        self.trace.append(f"fmi2Instantiate(plain) -> {'NULL' if not c else 'instance'}")
        if not c:
            raise Violation("fmi2Instantiate with valid arguments gave no instance")
        self.has_logger = True
        return c

    def one_action(self):
        rng = self.rng
        if rng.random() < 0.1:
            return rng.choice(self.any_actions())()
        s = self.states
        if s == {INSTANTIATED}:
            choices = [
                self.setup,
                lambda: self.set_values("Real"),
                lambda: self.set_values("Integer"),
                self.enter_init,
                self.enter_init,
                self.get_state,
            ]
        elif s == {INIT}:
            choices = [
                lambda: self.set_values("Real"),
                lambda: self.set_values("Integer"),
                lambda: self.set_values("String"),
                lambda: self.get_values("Real"),
                self.exit_init,
                self.exit_init,
                self.exit_init,
            ]
        elif s == {STEP_COMPLETE}:
            choices = (
                [lambda: self.set_values("Real")] * 4
                + [self.read_all_outputs] * 2
                + [self.do_step] * 4
                + [
                    lambda: self.get_values("Real"),
                    lambda: self.get_values("Integer"),
                    lambda: self.set_values("Integer"),
                    self.get_state,
                    self.set_state,
                    self.serialize,
                    self.deserialize,
                    self.status_query,
                    self.terminate_rarely,
                ]
            )
        else:
            choices = [
                self.read_all_outputs,
                self.set_state,
                self.deserialize,
                self.reset,
                self.status_query,
            ]
        return rng.choice(choices)()

    def any_actions(self):
        return [
            self.setup,
            self.enter_init,
            self.exit_init,
            self.terminate,
            self.reset,
            self.do_step,
            lambda: self.set_values("Real"),
            lambda: self.set_values("Integer"),
            lambda: self.set_values("Boolean"),
            lambda: self.set_values("String"),
            lambda: self.get_values("Real", False),
            lambda: self.get_values("Integer", False),
            lambda: self.get_values("Boolean", False),
            lambda: self.get_values("String", False),
            self.get_state,
            self.set_state,
            self.free_state,
            self.serialize,
            self.deserialize,
            self.status_query,
            self.debug_logging,
            self.unsupported,
            self.platform,
        ]

    def enter_init(self):
        self.call("fmi2EnterInitializationMode", self.c)

    def exit_init(self):
        self.call("fmi2ExitInitializationMode", self.c)

    def terminate(self):
        self.call("fmi2Terminate", self.c)

    def terminate_rarely(self):
        if self.rng.random() < 0.3:
            self.terminate()
        else:
            if self.rng.random() < 0.2:
                self.reset()
            elif self.handles:
                self.free_state()
            else:
                self.get_state()

    def reset(self):
        if self.call("fmi2Reset", self.c) in (OK, WARNING):
            self.pin_method()

    def platform(self):
        for fname, expected in (("fmi2GetTypesPlatform", b"default"), ("fmi2GetVersion", b"2.0")):
            got = self.f[fname]()
            self.trace.append(f"{fname}() -> {got!r}")
            if got != expected:
                raise Violation(f"{fname} returned {got!r}")


def run_sequence(lib, seed, workdir, echo=None, method=None):
    """Run one sequence; the violation (with the trace) or None."""
    seq = Sequence(lib, seed, workdir, echo, method)
    try:
        seq.run()
    except Violation as v:
        return {"violation": str(v), "trace": seq.trace}
    return None


def main(argv):
    mode, name = argv[0], argv[1]
    with tempfile.TemporaryDirectory(prefix="fuzz_") as tmp:
        workdir = Path(tmp)
        lib = Library(name, workdir)
        if mode == "trace":
            seed, method = int(argv[2]), (argv[3] if len(argv) > 3 else None)
            result = run_sequence(
                lib, seed, workdir, echo=lambda line: print(line, flush=True), method=method
            )
            print(json.dumps(result), flush=True)
            return
        first, count = int(argv[2]), int(argv[3])
        method = argv[4] if len(argv) > 4 else None
        print("ready", flush=True)
        for seed in range(first, first + count):
            print(f"start {seed}", flush=True)
            t0 = time.perf_counter()
            result = run_sequence(lib, seed, workdir, method=method)
            if result:
                print(f"fail {seed} {json.dumps(result)}", flush=True)
            else:
                print(f"done {seed} {time.perf_counter() - t0:.4f}", flush=True)


if __name__ == "__main__":
    main(sys.argv[1:])
