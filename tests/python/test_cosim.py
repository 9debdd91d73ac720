"""The master refuses a system it cannot wire, naming what is wrong."""

import pytest

from corobot import cases, ssp
from corobot.cosim import CoSimulation, WiringError


def test_missing_connector_names_are_reported(fmu_dir):
    system = cases.case_system(cases.CASES["A"])
    system.connections[0] = ssp.Connection("plant", "q[9]", "baseline", "q[1]")
    system.connections.append(ssp.Connection("baseline", "u_ref[1]", "controller", "no_such_input"))
    with pytest.raises(WiringError) as err:
        CoSimulation(system, fmu_dir)
    text = str(err.value)
    assert "has no variable 'q[9]'" in text and "'no_such_input'" in text


def test_unconnected_input_is_reported(fmu_dir):
    system = cases.case_system(cases.CASES["A"])
    system.connections = [c for c in system.connections if c.end_connector != "u_ref[2]"]
    with pytest.raises(WiringError, match=r"controller.u_ref\[2\] is an input but not connected"):
        CoSimulation(system, fmu_dir)


def test_unknown_parameter_is_reported(fmu_dir):
    sim = CoSimulation(
        cases.case_system(cases.CASES["A"]), fmu_dir, parameters={"human": {"no_such_parameter": 1}}
    )
    try:
        with pytest.raises(WiringError, match="no variable 'no_such_parameter'"):
            sim.run(0.1)
    finally:
        sim.free()
