"""The master refuses a system it cannot wire, naming what is wrong; each instance keeps its own
log."""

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


def test_each_live_instance_logs_to_its_own_list():
    """With two instances alive, a refusal of the older one is logged in its own list (fmpy's
    native logger proxy keeps one logger for all; the master must still tell them apart)."""
    from helpers import instance

    older = instance("SafetyController_m16ib", instance_name="older")
    newer = instance("SafetyController_m16ib", instance_name="newer")
    try:
        d0 = older.variable("d0").valueReference
        with pytest.raises(Exception, match="status 3"):
            older.fmu.setReal([d0], [-1.0])
        with pytest.raises(Exception, match="status 3"):
            newer.fmu.setReal([d0], [float("nan")])
    finally:
        newer.free()
        older.free()
    assert [(r.instance, "d0" in r.message) for r in older.log] == [("older", True)]
    assert [(r.instance, "NaN" in r.message) for r in newer.log] == [("newer", True)]
