"""SafetyController_m16ib in OSP libcosim (libcosimpy), in closed loop with ArmPlant_m16ib:
plant q, dq -> controller; controller u -> plant. The human stands still 3 m away (initial
values), a manipulator overrides u_ref; a last-value observer reads the results."""

import math

import numpy as np
from fmpy import read_model_description
from libcosimpy.CosimExecution import CosimExecution
from libcosimpy.CosimManipulator import CosimManipulator
from libcosimpy.CosimObserver import CosimObserver
from libcosimpy.CosimSlave import CosimLocalSlave

from conftest import fmu_path
from helpers import walking_human

STEP_NS = 50_000_000  # 0.05 s
STEPS = 100


def variables(execution, index):
    return {v.name.decode(): v.reference for v in execution.slave_variables(index)}


def test_controller_runs_in_libcosim_with_the_plant():
    execution = CosimExecution.from_step_size(STEP_NS)
    ctrl = execution.add_local_slave(
        CosimLocalSlave(
            fmu_path=str(fmu_path("SafetyController_m16ib")), instance_name="controller"
        )
    )
    plant = execution.add_local_slave(
        CosimLocalSlave(fmu_path=str(fmu_path("ArmPlant_m16ib")), instance_name="plant")
    )
    cv, pv = variables(execution, ctrl), variables(execution, plant)
    for j in range(1, 7):
        for sig in ("q", "dq"):
            assert (
                execution.connect_real_variables(plant, pv[f"{sig}[{j}]"], ctrl, cv[f"{sig}[{j}]"])
                == 0
            )
        assert (
            execution.connect_real_variables(ctrl, cv[f"u[{j}]"], plant, pv[f"u[{j}]"]) == 0
        )  # libcosim success
    for name, value in walking_human(3.0, speed=0.0).items():
        execution.real_initial_value(ctrl, cv[name], value)
    manipulator = CosimManipulator.create_override()
    observer = CosimObserver.create_last_value()
    assert execution.add_manipulator(manipulator)
    assert execution.add_observer(observer)
    u_ref = [cv[f"u_ref[{j}]"] for j in range(1, 7)]
    assert manipulator.slave_real_values(ctrl, u_ref, [0.5, -0.3, 0.2, 0.0, 0.1, 0.0])

    assert execution.step(1)
    q_start = np.array(observer.last_real_values(plant, [pv[f"q[{j}]"] for j in range(1, 7)]))
    assert execution.step(STEPS - 1)
    q_end = np.array(observer.last_real_values(plant, [pv[f"q[{j}]"] for j in range(1, 7)]))
    outs = observer.last_real_values(
        ctrl, [cv[n] for n in ("d", "phi", "d_dot")] + [cv[f"u[{j}]"] for j in range(1, 7)]
    )
    status = execution.status()

    assert all(math.isfinite(v) for v in [*q_end, *outs])
    assert status.current_time == STEPS * STEP_NS
    assert np.linalg.norm(q_end - q_start) > 0.1, "the plant should follow u_ref"
    assert outs[0] > 0.5, "the human is far: d is large and positive"
    # Whether the controller stopped safely shows in `status`, which libcosim cannot read: see
    # the test below (fmpy runs check the status codes).


def test_libcosim_sees_every_variable_but_the_enumerations():
    """libcosim 0.0.6 ignores FMI 2.0 Enumeration variables (status, criterion, ...): in OSP
    their codes cannot be read or set; everything else is there with its value reference."""
    path = fmu_path("SafetyController_m16ib")
    execution = CosimExecution.from_step_size(STEP_NS)
    ctrl = execution.add_local_slave(CosimLocalSlave(fmu_path=str(path), instance_name="c"))
    md = read_model_description(str(path))
    expected = {v.name: v.valueReference for v in md.modelVariables if v.type != "Enumeration"}
    assert variables(execution, ctrl) == expected
    assert {"status", "criterion"} <= {v.name for v in md.modelVariables if v.type == "Enumeration"}
