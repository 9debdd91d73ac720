"""One FMI 3.0 controller FMU for 1, 2, 5 and 10 humans (`humans`, set in configuration mode):
its distance and critical capsule against the numpy geometry of every capsule pair, through
fmpy, for random arm postures and random humans."""

from __future__ import annotations

import numpy as np
import pytest
from fmpy import extract, read_model_description
from fmpy.fmi3 import FMU3Slave

from conftest import fmu3_path
from corobot.geometry import body10_capsules, load_robot
from corobot.safety_metrics import pair_distances

POSTURES = 15


def start(path, humans: int):
    """An initialized instance of the FMU at `path` sized for `humans`, and its variables."""
    md = read_model_description(str(path))
    variables = {v.name: v for v in md.modelVariables}
    fmu = FMU3Slave(
        guid=md.guid,
        unzipDirectory=extract(str(path)),
        modelIdentifier=md.coSimulation.modelIdentifier,
        instanceName=f"humans{humans}",
    )
    fmu.instantiate()
    fmu.enterConfigurationMode()
    fmu.setUInt64([variables["humans"].valueReference], [humans])
    fmu.exitConfigurationMode()
    fmu.enterInitializationMode(startTime=0.0)
    fmu.exitInitializationMode()
    return fmu, variables


@pytest.mark.parametrize("humans", [1, 2, 5, 10])
def test_one_fmu_sized_by_humans_gives_the_exact_distance_of_every_capsule_pair(humans):
    path = fmu3_path("SafetyController_m16ib")
    robot = load_robot(path)
    fmu, var = start(path, humans)
    vr = {name: var[name].valueReference for name in var}
    rng = np.random.default_rng(100 + humans)
    radius = np.array(fmu.getFloat64([vr["human_radius"]], nValues=10 * humans))
    own = np.array(fmu.getFloat64([vr["human_dmin"]], nValues=10 * humans))
    # A pair's minimum distance: the larger of the global dmin and its human capsule's.
    dmin = np.maximum(fmu.getFloat64([vr["dmin"]])[0], own)
    try:
        for _ in range(POSTURES):
            q = rng.uniform([j["q_min"] for j in robot.joints], [j["q_max"] for j in robot.joints])
            a, b = [], []
            for _ in range(humans):
                for capsule in body10_capsules(tuple(rng.uniform(-2.0, 2.0, 2))):
                    a.append(capsule.a)
                    b.append(capsule.b)
            a, b = np.array(a), np.array(b)
            fmu.setFloat64([vr["q"]], list(q))
            fmu.setFloat64([vr["human_a"]], list(a.ravel()))
            fmu.setFloat64([vr["human_b"]], list(b.ravel()))
            d = fmu.getFloat64([vr["d"]])[0]
            critical = fmu.getInt32([vr["critical_human"]])[0]
            ra, rb, rr = robot.capsules_world_batch(q[None, :])
            pairs = pair_distances(ra, rb, rr, a[None], b[None], radius)[0]
            # The critical pair is the one deepest into its own dmin.
            r, h = np.unravel_index(np.argmin(pairs / dmin[None, :]), pairs.shape)
            assert d == pytest.approx(pairs[r, h], abs=1e-12), (humans, d, pairs[r, h])
            assert critical == h + 1, (humans, critical, h + 1)
    finally:
        fmu.terminate()
        fmu.freeInstance()
