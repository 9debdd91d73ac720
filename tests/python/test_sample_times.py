"""Issue 8: safety must not depend on the sample time. Both case studies with the controller's
`dt` (and with it the communication step) at 1, 10 and 50 ms, judged from the recorded plant
and human signals by the numpy geometry, not by the controller's own `d`."""

import pytest

from corobot import cases, safety_metrics
from corobot.geometry import load_robot

SAMPLE_TIMES = (0.001, 0.01, 0.05)


@pytest.fixture(scope="module")
def judged():
    from conftest import FMU_DIR, case_studies

    out = {}
    for key, case in case_studies():
        robot = load_robot(FMU_DIR / f"SafetyController_{case.robot}.fmu")
        for dt in SAMPLE_TIMES:
            result = cases.run_case(case, FMU_DIR, parameters={cases.CONTROLLER: {"dt": dt}})
            assert result.time[1] - result.time[0] == pytest.approx(dt), "the step follows dt"
            m = safety_metrics.run_safety_metrics(result, robot)
            m["dmin"] = float(result.parameter("SafetyController", "dmin"))
            m["steps"] = len(result.time)
            out[key, dt] = m
    return out


@pytest.mark.parametrize("dt", SAMPLE_TIMES)
@pytest.mark.parametrize("key", ["A", "B"])
def test_the_distance_stays_above_dmin_at_every_sample_time(judged, key, dt):
    m = judged[key, dt]
    assert m["min_d_independent"] >= m["dmin"], m
    assert m["steps_below_dmin_independent"] == 0, m


@pytest.mark.parametrize("dt", SAMPLE_TIMES)
@pytest.mark.parametrize("key", ["A", "B"])
def test_the_robot_never_closes_in_below_dmin_at_any_sample_time(judged, key, dt):
    assert judged[key, dt]["steps_robot_caused"] == 0, judged[key, dt]


@pytest.mark.parametrize("dt", SAMPLE_TIMES)
@pytest.mark.parametrize("key", ["A", "B"])
def test_joint_limits_hold_at_every_sample_time(judged, key, dt):
    assert judged[key, dt]["joint_limit_excursions"] == 0, judged[key, dt]
