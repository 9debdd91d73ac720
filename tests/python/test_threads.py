"""Instances with different parameters (two dmin; each safety method) stepped concurrently, one
thread each (ctypes releases the GIL during the calls), give exactly what each gives when
stepped alone."""

import itertools
import threading

import numpy as np
import pytest

from helpers import METHODS, controller_inputs, get_outputs, instance, m16ib_robot, set_reals

STEPS = 60
H = 0.05


def run(inst, robot, barrier=None):
    rows = []
    for k in range(STEPS):
        if barrier is not None:
            barrier.wait()
        set_reals(inst, controller_inputs(robot, k, H))
        rows.append(get_outputs(inst))
        inst.fmu.doStep(k * H, H)
    return np.array(rows)


#: Parameters of the instances stepped together: two dmin, and one instance per method.
PARAMETER_SETS = {
    "dmin": [
        {"dmin": 0.2, "velocity_source": "estimated"},
        {"dmin": 0.35, "velocity_source": "estimated"},
    ],
    "methods": [{"method": m, "velocity_source": "estimated"} for m in METHODS],
}


@pytest.mark.parametrize("which", sorted(PARAMETER_SETS))
def test_concurrent_instances_match_sequential_runs(which):
    robot = m16ib_robot()
    params = PARAMETER_SETS[which]
    count = len(params)
    alone = []
    for p in params:
        inst = instance("SafetyController_m16ib", p)
        try:
            alone.append(run(inst, robot))
        finally:
            inst.free()
    for a, b in itertools.combinations(range(count), 2):
        assert not np.array_equal(alone[a], alone[b]), (
            f"{params[a]} and {params[b]} must give different outputs"
        )
    insts = [
        instance("SafetyController_m16ib", p, instance_name=f"thread{i}")
        for i, p in enumerate(params)
    ]
    results = [None] * count
    errors = []
    barrier = threading.Barrier(count)

    def worker(i):
        try:
            results[i] = run(insts[i], robot, barrier)
        except BaseException as e:  # reported below; a thread exception would be lost
            errors.append(e)
            barrier.abort()

    threads = [threading.Thread(target=worker, args=(i,)) for i in range(count)]
    try:
        for t in threads:
            t.start()
        for t in threads:
            t.join(timeout=120)
    finally:
        for inst in insts:
            inst.free()
    assert not errors, errors
    for i in range(count):
        assert np.array_equal(results[i], alone[i]), params[i]
