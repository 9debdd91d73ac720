"""The safety methods are different controllers: on the same inputs, where the default `ssa`
modifies the control (a human close to the arm and walking in), the five methods give pairwise
different controls (`u` or `status`); each method's own parameters act when tuned while
running; and huge parameter values are refused or keep the outputs finite."""

import itertools
import sys

import numpy as np
import pytest

from conftest import fmu_path
from corobot import enumerations
from corobot.geometry import load_robot
from helpers import (
    METHODS,
    approaching_disk,
    controller_inputs,
    get_outputs,
    instance,
    names_of,
    set_reals,
)

#: Two controls differ when a joint's input differs by more than this (rad/s^2 or N.m).
DIFFERENT = 1e-3


def m16ib_scene(robot) -> dict[str, float]:
    """The swaying arm of helpers.controller_inputs at step 26 of 50 ms: the body10 human
    walks in at 1 m/s and is 0.39 m from the arm."""
    return controller_inputs(robot, 26, 0.05)


def planar2_scene(robot) -> dict[str, float]:
    """The arm at rest at home with a baseline of 1 N.m on both joints; the disk human 0.5 m
    beyond the tip walks in towards it at 0.3 m/s."""
    values = {}
    for j in range(robot.n):
        values[f"q[{j + 1}]"] = robot.home[j]
        values[f"dq[{j + 1}]"] = 0.0
        values[f"u_ref[{j + 1}]"] = 1.0
    values.update(approaching_disk(robot, 0.5, 0.3))
    return values


SCENES = {"SafetyController_m16ib": m16ib_scene, "SafetyController_planar2": planar2_scene}


@pytest.mark.parametrize("name", sorted(SCENES))
def test_methods_give_pairwise_different_controls_where_ssa_acts(name):
    robot = load_robot(fmu_path(name))
    scene = SCENES[name](robot)
    controls = {}
    for method in METHODS:
        inst = instance(name, {"method": method})
        try:
            set_reals(inst, scene)
            u = np.array([inst.get(f"u[{j + 1}]") for j in range(robot.n)])
            controls[method] = (int(inst.get("status")), u)
        finally:
            inst.free()
    status = enumerations.of_variable(fmu_path(name), "status")
    table = "\n".join(
        f"  {m:>9}: {status(s).name:>13} u = {np.round(u, 4).tolist()}"
        for m, (s, u) in controls.items()
    )
    assert controls["ssa"][0] != status.pass_through, f"ssa should act here:\n{table}"
    same = [
        (a, b)
        for a, b in itertools.combinations(METHODS, 2)
        if controls[a][0] == controls[b][0]
        and np.max(np.abs(controls[a][1] - controls[b][1])) <= DIFFERENT
    ]
    assert not same, f"methods with the same control: {same}\n{table}"


#: Each method's own tunable parameters with a second valid value (defaults: the model
#: description's start values; T_s = 0 and C = 0 stand for "from the robot" and "none").
OWN_PARAMETERS = {
    "cbf": {"cbf_a1": 6.0, "cbf_a2": 1.0},
    "ssm": {"v_h": 2.5, "T_r": 0.3, "T_s": 0.5, "C": 0.2, "Z_d": 0.2, "Z_r": 0.1},
    "pfm": {"k_rep": 0.4, "d0": 1.0},
}


@pytest.mark.parametrize(
    "method, parameter",
    [(m, p) for m, values in OWN_PARAMETERS.items() for p in values],
)
def test_a_method_parameter_tuned_while_running_acts_as_if_set_at_start(method, parameter):
    """On the m16ib scene, the new value changes the outputs, to those of an instance that had
    it from the start."""
    name = "SafetyController_m16ib"
    scene = m16ib_scene(load_robot(fmu_path(name)))
    value = OWN_PARAMETERS[method][parameter]
    tuned = instance(name, {"method": method})
    fresh = instance(name, {"method": method, parameter: value})
    try:
        set_reals(tuned, scene)
        before = get_outputs(tuned)
        set_reals(tuned, {parameter: value})
        after = get_outputs(tuned)
        set_reals(fresh, scene)
        from_start = get_outputs(fresh)
    finally:
        fresh.free()
        tuned.free()
    assert not np.array_equal(before, after), f"{parameter} = {value} changed nothing"
    assert np.array_equal(after, from_start)


HUGE = sys.float_info.max


@pytest.mark.parametrize(
    "method, parameters",
    [
        ("ssm", {"T_r": HUGE}),
        ("ssm", {"v_h": 1e200, "T_r": 1e200}),
        ("ssm", {"C": HUGE, "Z_d": HUGE}),
        ("cbf", {"cbf_a1": HUGE, "cbf_a2": HUGE}),
    ],
    ids=["ssm-T_r", "ssm-v_h-T_r", "ssm-C-Z_d", "cbf-a1-a2"],
)
def test_huge_method_parameters_are_refused_or_keep_the_outputs_finite(method, parameters):
    """Each value is finite and of the right sign: the instance must refuse them at
    initialization naming one, or run with every output finite (the fuzzer's rule)."""
    name = "SafetyController_m16ib"
    inst = instance(name, initialize=False)
    try:
        inst.fmu.setupExperiment(startTime=0.0)
        for parameter, value in {"method": method, **parameters}.items():
            inst.set_parameter(parameter, value)
        inst.fmu.enterInitializationMode()
        try:
            inst.fmu.exitInitializationMode()
        except Exception:
            errors = [r.message for r in inst.log if r.status >= 3]
            assert any(p in m for m in errors for p in parameters), errors
            return
        # The start of the walk of m16ib_scene: the human 3 m away.
        set_reals(inst, controller_inputs(load_robot(fmu_path(name)), 0, 0.05))
        outputs = get_outputs(inst)
    finally:
        inst.free()
    bad = {
        n: x for n, x in zip(names_of(inst, "output"), outputs, strict=False) if not np.isfinite(x)
    }
    assert np.all(np.isfinite(outputs)), f"not finite: {bad}"
