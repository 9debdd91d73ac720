"""Two instances with different parameters stepped concurrently in two threads (ctypes
releases the GIL during the calls) give exactly what each gives when stepped alone."""

import threading

import numpy as np

from helpers import controller_inputs, get_outputs, instance, m16ib_robot, set_reals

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


def test_concurrent_instances_match_sequential_runs():
    robot = m16ib_robot()
    params = [
        {"dmin": 0.2, "velocity_source": "estimated"},
        {"dmin": 0.35, "velocity_source": "estimated"},
    ]
    alone = []
    for p in params:
        inst = instance("SafetyController_m16ib", p)
        try:
            alone.append(run(inst, robot))
        finally:
            inst.free()
    assert not np.array_equal(alone[0], alone[1]), "different dmin must change the outputs"
    insts = [
        instance("SafetyController_m16ib", p, instance_name=f"thread{i}")
        for i, p in enumerate(params)
    ]
    results = [None, None]
    errors = []
    barrier = threading.Barrier(2)

    def worker(i):
        try:
            results[i] = run(insts[i], robot, barrier)
        except BaseException as e:  # reported below; a thread exception would be lost
            errors.append(e)
            barrier.abort()

    threads = [threading.Thread(target=worker, args=(i,)) for i in range(2)]
    try:
        for t in threads:
            t.start()
        for t in threads:
            t.join(timeout=120)
    finally:
        for inst in insts:
            inst.free()
    assert not errors, errors
    for i in range(2):
        assert np.array_equal(results[i], alone[i])
