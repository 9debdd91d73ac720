"""FMI 3.0 FMU states across processes: a state got and serialized in one process, deserialized
and set in another, continues bit for bit as the uninterrupted run does; for every FMI 3.0
FMU, for the controller with `humans` = 2 restored into an instance made with 1 (the count
comes with the state), and with event mode, the clock `sample` ticking every other step and
the state saved between two ticks (the held outputs come with it)."""

from __future__ import annotations

import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np
import pytest

from conftest import ALL_FMUS, fmu3_path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
from state3_child import restore, run, serialize, start  # noqa: E402

#: Steps before the save (odd: with event mode, between two ticks) and after it.
FIRST, THEN = 31, 24
CONTROLLER = "SafetyController_m16ib"
RUNS = [(name, 1, False) for name in ALL_FMUS] + [
    (CONTROLLER, 2, False),
    (CONTROLLER, 1, True),
    (CONTROLLER, 2, True),
    ("SafetyController_planar2", 2, True),
]


def uninterrupted(name, humans, event):
    raw = start(name, event, humans if humans > 1 else None)
    try:
        return run(raw, 0, FIRST + THEN)[FIRST:]
    finally:
        raw.free()


def across_processes(name, humans, event):
    child = [sys.executable, str(HERE / "state3_child.py")]
    flag = "1" if event else "0"
    with tempfile.TemporaryDirectory() as folder:
        blob, out = Path(folder) / "state.bin", Path(folder) / "out.npy"
        subprocess.run(
            child + ["save", name, str(humans), flag, str(FIRST), str(blob)],
            check=True,
            timeout=120,
        )
        subprocess.run(
            child + ["restore", name, flag, str(FIRST), str(THEN), str(blob), str(out)],
            check=True,
            timeout=120,
        )
        return np.load(out)


@pytest.mark.parametrize("name, humans, event", RUNS)
def test_state_serialized_in_one_process_continues_in_another(name, humans, event):
    fmu3_path(name)
    reference = uninterrupted(name, humans, event)
    restored = across_processes(name, humans, event)
    assert np.all(np.isfinite(reference))
    if not name.startswith("Baseline"):  # a baseline holds its output for these inputs
        assert not np.array_equal(reference[0], reference[-1]), "the run should move"
    assert restored.shape == reference.shape, "the state must bring its human count"
    assert np.array_equal(restored.view(np.uint64), reference.view(np.uint64))


def test_a_restored_state_in_the_same_process_replays_identically():
    """Get, continue, set, continue again, and a deserialized copy: three identical runs."""
    raw = start(CONTROLLER, True, 2)
    try:
        run(raw, 0, FIRST)
        blob = serialize(raw)
        reference = run(raw, FIRST, THEN)
        restore(raw, blob)
        again = run(raw, FIRST, THEN)
    finally:
        raw.free()
    assert np.array_equal(again.view(np.uint64), reference.view(np.uint64))


def test_a_two_human_state_differs_from_a_one_human_one():
    """Restoring with the wrong count would go unseen if the second human changed nothing:
    runs with 1 and 2 humans must differ."""
    one = uninterrupted(CONTROLLER, 1, False)
    two = uninterrupted(CONTROLLER, 2, False)
    assert not np.array_equal(one, two)
