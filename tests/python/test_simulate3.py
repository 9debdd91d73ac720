"""fmpy's `simulate_fmu` runs every FMI 3.0 FMU, and each output array equals, element by
element, the outputs of the FMI 2.0 twin simulated the same way (its scalars, named as the
master names the array elements)."""

from __future__ import annotations

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu

from conftest import ALL_FMUS, fmu3_path, fmu_path
from corobot.fmi3_instance import element_names

STOP, H = 2.0, 0.05  # s


def outputs(path) -> list:
    """The output variables of an FMU, as fmpy reads them."""
    return [v for v in read_model_description(str(path)).modelVariables if v.causality == "output"]


@pytest.mark.parametrize("name", ALL_FMUS)
def test_simulate_fmu_runs_the_fmi3_fmu_as_its_fmi2_twin(name):
    path3, path2 = fmu3_path(name), fmu_path(name)
    arrays = outputs(path3)
    assert arrays, name
    run = {"stop_time": STOP, "step_size": H, "output_interval": H, "validate": True}
    fmi3 = simulate_fmu(str(path3), output=[v.name for v in arrays], **run)
    fmi2 = simulate_fmu(str(path2), output=[v.name for v in outputs(path2)], **run)
    assert fmi3["time"][-1] == pytest.approx(STOP)
    np.testing.assert_array_equal(fmi3["time"], fmi2["time"])
    for array in arrays:
        values = np.asarray(fmi3[array.name])
        steps = values.shape[0]
        flat = values.reshape(steps, -1).astype(float)
        shape = tuple(values.shape[1:])
        for k, scalar in enumerate(element_names(array.name, shape)):
            expected = np.asarray(fmi2[scalar], dtype=float)
            np.testing.assert_array_equal(flat[:, k], expected, err_msg=f"{name}: {scalar}")
        assert np.all(np.isfinite(flat)), f"{name}: {array.name} is not finite"
