"""Issue 8: safety must not depend on the sample time. Both case studies with the controller's
`dt` (and with it the communication step) at 1, 2, 5, 10, 20 and 50 ms, case A also with the
reactive criterion at 50 ms (it came to -0.072 m before issue 8, the disk walking into the arm
while the paper's `phi' <= -eta` let phi stay positive), and case B with a 200 ms
communication step against the default `dt` of 50 ms; all judged from the recorded plant and
human signals by the numpy geometry, not by the controller's own `d`."""

import pytest

from corobot import cases, cosim, enumerations, safety_metrics
from corobot.geometry import load_robot

SAMPLE_TIMES = (0.001, 0.002, 0.005, 0.01, 0.02, 0.05)
#: Runs beyond the plain sample times: (case, label) -> (controller parameters, communication
#: step in s or None for `dt`). The reactive criterion failed case A at 50 ms before issue 8
#: (-0.072 m); a communication step other than `dt` was accepted silently and case B went
#: below dmin.
VARIANTS = {
    ("A", "reactive 50 ms"): ({"dt": 0.05, "criterion": "reactive"}, None),
    ("B", "step 200 ms, dt 50 ms"): ({"dt": 0.05}, 0.2),
}


class _FixedStep(cosim.CoSimulation):
    """The case's co-simulation with a communication step of its own, not the controller's dt."""

    def __init__(self, *args, step: float, **kwargs):
        super().__init__(*args, **kwargs)
        self._step = step

    def step_size(self) -> float:
        return self._step


def _run(case, fmu_dir, parameters, step):
    """One run of `case`; at the controller's `dt`, or at the communication step `step` (s)."""
    if step is None:
        return cases.run_case(case, fmu_dir, parameters={cases.CONTROLLER: parameters})
    from corobot import ssp

    system = ssp.parse_ssd(case.ssd)
    sim = _FixedStep(system, fmu_dir, parameters={cases.CONTROLLER: parameters}, step=step)
    try:
        return sim.run(system.stop_time)
    finally:
        sim.free()


def _judge(result, robot):
    m = safety_metrics.run_safety_metrics(result, robot)
    m["dmin"] = float(result.parameter("SafetyController", "dmin"))
    m["steps"] = len(result.time)
    return m


@pytest.fixture(scope="module")
def judged():
    from conftest import FMU_DIR, case_studies

    out = {}
    studies = dict(case_studies())
    for key, case in studies.items():
        robot = load_robot(FMU_DIR / f"SafetyController_{case.robot}.fmu")
        for dt in SAMPLE_TIMES:
            result = _run(case, FMU_DIR, {"dt": dt}, None)
            assert result.time[1] - result.time[0] == pytest.approx(dt), "the step follows dt"
            out[key, dt] = _judge(result, robot)
    for (key, label), (parameters, step) in VARIANTS.items():
        case = studies[key]
        fmu = FMU_DIR / f"SafetyController_{case.robot}.fmu"
        result = _run(case, FMU_DIR, parameters, step)
        assert result.time[1] - result.time[0] == pytest.approx(step or parameters["dt"])
        if "criterion" in parameters:
            codes = enumerations.of_variable(fmu, "criterion")
            used = result.parameter("SafetyController", "criterion")
            assert int(used) == codes[parameters["criterion"]], used
        out[key, label] = _judge(result, load_robot(fmu))
    return out


RUNS = [(key, dt) for key in ("A", "B") for dt in SAMPLE_TIMES] + list(VARIANTS)
DISTANCE_RUNS = RUNS


@pytest.mark.parametrize(("key", "run"), DISTANCE_RUNS)
def test_the_distance_stays_above_dmin_at_every_sample_time(judged, key, run):
    m = judged[key, run]
    assert m["min_d_independent"] >= m["dmin"], m
    assert m["steps_below_dmin_independent"] == 0, m


@pytest.mark.parametrize(("key", "run"), RUNS)
def test_the_robot_never_closes_in_below_dmin_at_any_sample_time(judged, key, run):
    assert judged[key, run]["steps_robot_caused"] == 0, judged[key, run]


@pytest.mark.parametrize(("key", "run"), RUNS)
def test_joint_limits_hold_at_every_sample_time(judged, key, run):
    assert judged[key, run]["joint_limit_excursions"] == 0, judged[key, run]
