"""The FMI 3.0 FMUs in closed loop: both case studies from target/fmu3 against the same runs
from the FMI 2.0 FMUs (every output, at 50 and 1 ms), and two Human FMUs into one FMI 3.0
controller sized by `humans` = 2 against the FMI 2.0 `_h2` controller."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from conftest import FMU3_DIR, FMU_DIR, fmu3_path, fmu_path
from corobot import cases
from corobot.cosim import CoSimulation

#: Simulated time per case (s), at either sample time.
DURATION = {"A": 40.0, "B": 20.0}


def run(case, fmu_dir, dt):
    """One run of `case` from the FMUs in `fmu_dir`, the controller at `dt` (s)."""
    parameters = {cases.CONTROLLER: {"dt": dt}}
    sim = CoSimulation(cases.case_system(case), fmu_dir, parameters=parameters)
    try:
        return sim.run(DURATION[case.key])
    finally:
        sim.free()


def assert_same_outputs(fmi2, fmi3, tolerance=1e-12):
    """Every recorded signal of both runs, by name, within `tolerance`."""
    assert set(fmi2.signals) == set(fmi3.signals), set(fmi2.signals) ^ set(fmi3.signals)
    worst = max(
        (
            float(np.max(np.abs(fmi2.signals[n].astype(float) - fmi3.signals[n].astype(float))))
            for n in fmi2.signals
        ),
        default=0.0,
    )
    assert worst <= tolerance, worst


@pytest.mark.parametrize("dt", [0.05, 0.001])
@pytest.mark.parametrize("key", ["A", "B"])
def test_case_study_from_fmi3_fmus_equals_the_fmi2_run(key, dt):
    case = cases.CASES[key]
    for name in ("SafetyController", "ArmPlant", "Baseline"):
        fmu_path(f"{name}_{case.robot}")
        fmu3_path(f"{name}_{case.robot}")
    fmi2 = run(case, FMU_DIR, dt)
    fmi3 = run(case, FMU3_DIR, dt)
    assert_same_outputs(fmi2, fmi3)
    # The run is not trivial: the controller acted, and the case keeps its distance.
    assert (fmi3.role("SafetyController", "active") != 0).any()
    assert cases.metrics(fmi3)["steps_below_dmin"] == 0


def test_two_human_fmus_into_one_fmi3_controller_with_humans_2_equal_the_h2_controller():
    from test_two_humans import DURATION_S, two_human_system

    fmu_path("SafetyController_m16ib_h2")
    fmu3_path("SafetyController_m16ib")
    system = two_human_system()
    controller = system.component("controller")
    fmi2 = _run_system(system, FMU_DIR, {})
    as_fmi3 = dataclasses.replace(
        system,
        components=[
            dataclasses.replace(c, source="SafetyController_m16ib.fmu") if c is controller else c
            for c in system.components
        ],
    )
    fmi3 = _run_system(as_fmi3, FMU3_DIR, {"controller": {"humans": 2}})
    assert len(fmi3.time) == round(DURATION_S / 0.05) + 1
    assert_same_outputs(fmi2, fmi3)
    human = fmi3.signals["controller.critical_human"]
    assert (human <= 10).any() and (human > 10).any(), np.unique(human)


def _run_system(system, fmu_dir, parameters):
    from test_two_humans import DURATION_S

    sim = CoSimulation(system, fmu_dir, parameters=parameters)
    try:
        return sim.run(DURATION_S)
    finally:
        sim.free()
