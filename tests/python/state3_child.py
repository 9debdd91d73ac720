"""FMI 3.0 FMU states across processes (test_state3.py): run an FMU, save its serialized state
in one process, restore it in another and continue; the stepping both share.

    python state3_child.py save    NAME HUMANS EVENT FIRST FILE
    python state3_child.py restore NAME EVENT FIRST STEPS FILE OUT.npy

HUMANS is set in Configuration Mode before the run; the restoring instance keeps the default
(1), so the count must come with the state. EVENT (0 or 1) is eventModeUsed: with it the
clock `sample` ticks every other step of half its interval, so a state saved between ticks
must carry the held outputs.
"""

from __future__ import annotations

import ctypes
import math
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

from fmpy.fmi3 import fmi3Boolean, fmi3FMUState, fmi3Int32, fmi3Int64  # noqa: E402

from misuse3_child import Raw3  # noqa: E402

#: Communication step (s): the controllers' sample time, half of it with event mode.
H = {False: 0.05, True: 0.025}
_TYPES = (
    ("Float64", None),
    ("Int32", fmi3Int32),
    ("Enumeration", fmi3Int64),
    ("Boolean", fmi3Boolean),
)


def start(name: str, event: bool, humans: int | None = None) -> Raw3:
    """An instance of `name` in Step Mode at t = 0, with `humans` set first when given."""
    raw = Raw3(event_mode=event, name=name)
    assert raw.c, raw.log
    if humans is not None:
        raw.configure(humans)
    raw.to_state("StepMode")
    return raw


def inputs(raw: Raw3, step: int) -> list[tuple[str, list[float]]]:
    """Deterministic Float64 inputs of `step`: every element a different slow sine."""
    names = [
        v.name for v in raw.md.modelVariables if v.causality == "input" and v.type == "Float64"
    ]
    out, k = [], 0
    for name in names:
        n = raw.count(name)
        out.append((name, [0.3 * math.sin(0.05 * step + 0.7 * (k + i)) for i in range(n)]))
        k += n
    return out


def outputs(raw: Raw3) -> np.ndarray:
    """Every output, all types, as one float array (modelDescription order per type)."""
    parts = []
    for kind, ctype in _TYPES:
        names = [
            v.name for v in raw.md.modelVariables if v.causality == "output" and v.type == kind
        ]
        if not names:
            continue
        if kind == "Float64":
            status, values = raw.get_reals(names)
        else:
            getter = "Int64" if kind == "Enumeration" else kind
            status, values = raw.get(getter, ctype, names)
        assert status in (0, 1), raw.log
        parts.append(np.asarray(values, dtype=float))
    return np.concatenate(parts)


def tick(raw: Raw3) -> None:
    for call in (
        lambda: raw.dll.fmi3EnterEventMode(raw.c),
        lambda: raw.set_clock(True),
        raw.update_discrete_states,
        lambda: raw.dll.fmi3EnterStepMode(raw.c),
    ):
        assert call() in (0, 1), raw.log


def run(raw: Raw3, first: int, steps: int) -> np.ndarray:
    """Steps `first`..`first + steps - 1`: tick (event mode, even steps), set inputs, record
    the outputs, fmi3DoStep."""
    h = H[raw.event_mode]
    rows = []
    for k in range(first, first + steps):
        if raw.event_mode and k % 2 == 0:
            tick(raw)
        for name, values in inputs(raw, k):
            assert raw.set_reals([name], values) in (0, 1), raw.log
        rows.append(outputs(raw))
        assert raw.do_step(k * h, h) in (0, 1), raw.log
    return np.array(rows)


def serialize(raw: Raw3) -> bytes:
    state = fmi3FMUState()
    assert raw.dll.fmi3GetFMUState(raw.c, ctypes.byref(state)) == 0, raw.log
    size = ctypes.c_size_t()
    assert raw.dll.fmi3SerializedFMUStateSize(raw.c, state, ctypes.byref(size)) == 0
    buf = (ctypes.c_uint8 * size.value)()
    assert raw.dll.fmi3SerializeFMUState(raw.c, state, buf, size.value) == 0, raw.log
    assert raw.dll.fmi3FreeFMUState(raw.c, ctypes.byref(state)) == 0
    return bytes(buf)


def restore(raw: Raw3, blob: bytes) -> None:
    state = fmi3FMUState()
    buf = (ctypes.c_uint8 * len(blob)).from_buffer_copy(blob)
    assert raw.dll.fmi3DeserializeFMUState(raw.c, buf, len(blob), ctypes.byref(state)) == 0, raw.log
    assert raw.dll.fmi3SetFMUState(raw.c, state) == 0, raw.log
    assert raw.dll.fmi3FreeFMUState(raw.c, ctypes.byref(state)) == 0
    if "humans" in raw.vars:
        raw.read_humans()


def main(argv):
    mode, name = argv[0], argv[1]
    if mode == "save":
        humans, event, first, path = int(argv[2]), argv[3] == "1", int(argv[4]), Path(argv[5])
        raw = start(name, event, humans if humans > 1 else None)
        try:
            run(raw, 0, first)
            path.write_bytes(serialize(raw))
        finally:
            raw.free()
    else:
        event, first, steps = argv[2] == "1", int(argv[3]), int(argv[4])
        path, out = Path(argv[5]), Path(argv[6])
        raw = start(name, event)
        try:
            restore(raw, path.read_bytes())
            np.save(out, run(raw, first, steps))
        finally:
            raw.free()


if __name__ == "__main__":
    main(sys.argv[1:])
