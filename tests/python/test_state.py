"""FMU state: get/set and serialize/deserialize round trips give bit-identical continuations,
in the same process and across processes."""

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from conftest import ALL_FMUS
from helpers import instance
from state_run import PARAMETERS, step_outputs

FIRST, THEN = 30, 25
HERE = Path(__file__).resolve().parent
FMI2_ERROR = 3  # fmi2Status of a refused call (FMI 2.0 standard)


@pytest.mark.parametrize("name", ALL_FMUS)
def test_get_set_and_serialized_state_replay_identically(name):
    inst = instance(name, PARAMETERS.get(name))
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


@pytest.mark.parametrize("name", ["SafetyController_m16ib", "Human_body10", "ArmPlant_planar2"])
def test_state_serialized_in_one_process_continues_in_another(tmp_path, name):
    state_file, out = tmp_path / "state.bin", tmp_path / "outputs.npy"
    child = [sys.executable, str(HERE / "state_child.py")]
    subprocess.run(child + ["save", name, str(FIRST), str(state_file)], check=True, timeout=120)
    subprocess.run(
        child + ["restore", name, str(FIRST), str(THEN), str(state_file), str(out)],
        check=True,
        timeout=120,
    )
    inst = instance(name, PARAMETERS.get(name))
    try:
        uninterrupted = step_outputs(inst, name, 0, FIRST + THEN)[FIRST:]
    finally:
        inst.free()
    assert np.array_equal(np.load(out), uninterrupted)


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
