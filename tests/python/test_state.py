"""FMU state: get/set and serialize/deserialize round trips give bit-identical continuations,
in the same process and across processes, for every FMU and every safety method of the
controllers."""

import functools
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np
import pytest

from conftest import ALL_FMUS, fmu_path
from corobot import enumerations
from helpers import CONTROLLERS, METHODS, instance
from state_run import parameters, step_outputs

FIRST, THEN = 30, 25
HERE = Path(__file__).resolve().parent
FMI2_ERROR = 3  # fmi2Status of a refused call (FMI 2.0 standard)
#: Every FMU (the controllers under each method) as (name, method).
EVERY_FMU = [(n, None) for n in ALL_FMUS if n not in CONTROLLERS] + [
    (n, m) for n in CONTROLLERS for m in METHODS
]


@pytest.mark.parametrize("name, method", EVERY_FMU)
def test_get_set_and_serialized_state_replay_identically(name, method):
    inst = instance(name, parameters(name, method))
    try:
        step_outputs(inst, name, 0, FIRST)
        state = inst.fmu.getFMUstate()
        blob = inst.fmu.serializeFMUstate(state)
        reference = step_outputs(inst, name, FIRST, THEN)
        inst.fmu.setFMUstate(state)
        again = step_outputs(inst, name, FIRST, THEN)
        restored = inst.fmu.deSerializeFMUstate(blob)
        inst.fmu.setFMUstate(restored)
        from_blob = step_outputs(inst, name, FIRST, THEN)
        inst.fmu.freeFMUstate(state)
        inst.fmu.freeFMUstate(restored)
    finally:
        inst.free()
    assert np.all(np.isfinite(reference))
    assert np.array_equal(again, reference), "setFMUstate must restore everything"
    assert np.array_equal(from_blob, reference), "a deserialized state must restore everything"
    assert not np.array_equal(reference[0], reference[-1]), (
        "the run should move, else this proves little"
    )


@functools.cache
def continued_in_another_process(name: str) -> dict:
    """Outputs of steps FIRST.. FIRST + THEN - 1 after a state saved in one child process (at
    FIRST) was restored in another, by method (None for an FMU without methods); one pair of
    children for all methods."""
    methods = METHODS if name in CONTROLLERS else []
    child = [sys.executable, str(HERE / "state_child.py")]
    with tempfile.TemporaryDirectory() as folder:
        timeout = 60 + 30 * len(methods)
        subprocess.run(
            child + ["save", name, str(FIRST), folder, *methods], check=True, timeout=timeout
        )
        subprocess.run(
            child + ["restore", name, str(FIRST), str(THEN), folder, *methods],
            check=True,
            timeout=timeout,
        )
        return {m: np.load(Path(folder) / f"{m or 'default'}.npy") for m in methods or [None]}


@pytest.mark.parametrize(
    "name, method",
    [("Human_body10", None), ("ArmPlant_planar2", None)]
    + [(n, m) for n in CONTROLLERS for m in METHODS],
)
def test_state_serialized_in_one_process_continues_in_another(name, method):
    restored = continued_in_another_process(name)[method]
    inst = instance(name, parameters(name, method))
    try:
        uninterrupted = step_outputs(inst, name, 0, FIRST + THEN)[FIRST:]
    finally:
        inst.free()
    assert np.array_equal(restored, uninterrupted)


@pytest.mark.parametrize("method", METHODS)
def test_a_state_brings_its_method_into_an_instance_of_another(method):
    """A state saved under `method`, set into an instance made with the next method, continues
    as `method` does: the method is part of the state."""
    name = "SafetyController_m16ib"
    other = METHODS[(METHODS.index(method) + 1) % len(METHODS)]
    inst = instance(name, parameters(name, method))
    try:
        step_outputs(inst, name, 0, FIRST)
        blob = inst.fmu.serializeFMUstate(inst.fmu.getFMUstate())
        reference = step_outputs(inst, name, FIRST, THEN)
    finally:
        inst.free()
    inst = instance(name, parameters(name, other))
    try:
        state = inst.fmu.deSerializeFMUstate(blob)
        inst.fmu.setFMUstate(state)
        inst.fmu.freeFMUstate(state)
        held = inst.get("method")
        restored = step_outputs(inst, name, FIRST, THEN)
    finally:
        inst.free()
    codes = enumerations.of_variable(fmu_path(name), "method")
    assert held == codes[method]
    assert np.array_equal(restored, reference)


def test_state_of_another_fmu_is_refused():
    from fmpy.fmi1 import FMICallException

    a = instance("SafetyController_m16ib")
    b = instance("SafetyController_planar2")
    try:
        blob = a.fmu.serializeFMUstate(a.fmu.getFMUstate())
        with pytest.raises(FMICallException):
            b.fmu.deSerializeFMUstate(blob)
        assert any(r.status >= FMI2_ERROR for r in b.log), "the refusal must be logged"
    finally:
        a.free()
        b.free()
