"""Every packaged FMU passes fmpy's validation and the FMU Manipulation Toolbox's -check, and
every controller (one and two humans) simulates in fmpy under each safety method."""

import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu
from fmpy.validation import validate_fmu

from conftest import ALL_FMUS, fmu_path
from corobot import enumerations
from corobot.geometry import load_robot
from helpers import CONTROLLERS, METHODS, approaching_disk, walking_human

#: Controllers with one human and with two (`package_fmus --humans 2`).
SIMULATED = CONTROLLERS + [f"{name}_h2" for name in CONTROLLERS]
STOP, H = 3.0, 0.05  # s


@pytest.mark.parametrize("name", ALL_FMUS)
def test_fmpy_validate_fmu_finds_no_problem(name):
    assert validate_fmu(str(fmu_path(name))) == []


@pytest.mark.parametrize("name", ALL_FMUS)
def test_fmutool_check_passes(name):
    fmutool = Path(sys.executable).with_name("fmutool")
    proc = subprocess.run(
        [str(fmutool), "-input", str(fmu_path(name)), "-check"],
        capture_output=True,
        text=True,
        timeout=120,
    )
    output = proc.stdout + proc.stderr
    assert proc.returncode == 0, output
    assert "ERROR" not in output, output


@pytest.mark.parametrize("name", ALL_FMUS)
def test_model_identifier_is_the_file_name_and_names_are_structured(name):
    md = read_model_description(str(fmu_path(name)))
    assert md.coSimulation is not None and md.coSimulation.modelIdentifier == name
    assert md.variableNamingConvention == "structured"
    for v in md.modelVariables:
        assert v.description, f"{v.name} has no description"
        if v.type == "Real" and v.causality in ("input", "output", "parameter"):
            assert v.unit is not None or v.declaredType is not None, f"{v.name} has no unit"


def approach_signal(name: str) -> np.ndarray:
    """fmpy input of a controller for 0..STOP: the arm sways about home with a baseline at a
    third of its input bound; each human walks in towards the arm (m16ib: the body10 human
    from 3 m at 1 m/s, the second one 0.7 m to the side; planar2: a disk from 1.2 m beyond the
    tip at 0.35 m/s, the second 0.3 m further out), ending close to or inside it."""
    path = fmu_path(name)
    robot = load_robot(path)
    humans = 2 if name.endswith("_h2") else 1
    times = np.arange(0.0, STOP + H / 2, H)
    rows = []
    for t in times:
        values = {}
        for j, joint in enumerate(robot.joints):
            values[f"q[{j + 1}]"] = robot.home[j] + 0.1 * math.sin(0.7 * t + j)
            values[f"dq[{j + 1}]"] = 0.07 * math.cos(0.7 * t + j)
            values[f"u_ref[{j + 1}]"] = joint["u_max"] / 3 * math.sin(t + j)
        for h in range(humans):
            if "m16ib" in name:
                one = walking_human(3.0 - t, speed=1.0, y=0.7 * h)
                shift = 10 * h
            else:
                one = approaching_disk(robot, 1.2 + 0.3 * h - 0.35 * t, 0.35)
                shift = h
            for key, value in one.items():
                capsule, rest = key[len("human[") :].split("]", 1)
                values[f"human[{int(capsule) + shift}]{rest}"] = value
        rows.append(values)
    names = list(rows[0])
    signal = np.zeros(len(times), dtype=[("time", float)] + [(n, float) for n in names])
    signal["time"] = times
    for n in names:
        signal[n] = [r[n] for r in rows]
    return signal


@pytest.mark.parametrize("method", METHODS)
@pytest.mark.parametrize("name", SIMULATED)
def test_fmpy_validates_and_simulates_each_method(name, method):
    """simulate_fmu validates the FMU, sets `method` as a start value and runs the approach:
    it completes, every output finite, the method held and the controller acting near the end."""
    path = fmu_path(name)
    md = read_model_description(str(path))
    code = enumerations.item_value(enumerations.of_variable(md, "method"), method)
    outputs = [v.name for v in md.modelVariables if v.causality == "output"]
    result = simulate_fmu(
        str(path),
        validate=True,
        stop_time=STOP,
        step_size=H,
        output_interval=H,
        start_values={"method": code},
        input=approach_signal(name),
        output=outputs + ["method"],
    )
    assert result["time"][-1] == pytest.approx(STOP)
    for field in outputs:
        assert np.all(np.isfinite(result[field])), f"{field} is not finite: {result[field]}"
    assert np.all(result["method"] == code)
    status = enumerations.of_variable(md, "status")
    assert set(result["status"]) <= {s.value for s in status}
    assert np.any(result["status"] != status.pass_through), "the approach should make it act"
