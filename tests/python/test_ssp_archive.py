"""The SSP archives target/ssp/*.ssp: schema-valid, reproducible, loaded as they are by OSP
libcosim's SSP loader (its step size from the OSP annotation) and by the project's master,
and both runs agree step for step once libcosim's Jacobi stepping is taken into account: the
project's master in Jacobi mode (`CoSimulation.run_jacobi`) is the reference."""

from __future__ import annotations

import os
import zipfile

import fmpy
import numpy as np
import pytest
from libcosimpy.CosimExecution import CosimExecution
from libcosimpy.CosimObserver import CosimObserver
from lxml import etree

from conftest import REPO_ROOT
from corobot import cases, ssp_archive
from corobot.cosim import CoSimulation

SSP_DIR = REPO_ROOT / "target" / "ssp"
#: Simulated time per case (s), with the safety controller acting. Case B is cut at 3 s: from
#: about 3.5 s the two runs, equal to ~1e-12 until then, take different branches (a relaxation
#: or critical-pair tie decided by the last bits of the time points) and part by millimetres.
DURATION = {"A": 20.0, "B": 3.0}


def archive(key: str):
    path = SSP_DIR / ssp_archive.archive_name(cases.CASES[key])
    if not path.is_file():
        pytest.fail(f"{path} is missing: scripts/build_binaries.sh builds it", pytrace=False)
    return path


@pytest.mark.parametrize("key", ssp_archive.SHIPPED_CASES)
def test_archive_holds_a_valid_ssd_with_the_step_and_every_fmu(tmp_path, key):
    case = cases.CASES[key]
    with zipfile.ZipFile(archive(key)) as zf:
        names = zf.namelist()
        zf.extractall(tmp_path)
    assert names[0] == "SystemStructure.ssd"
    system = cases.case_system(case)
    assert sorted(names[1:]) == sorted(f"resources/{c.source}" for c in system.components)
    xsd = os.path.join(
        os.path.dirname(fmpy.__file__), "ssp", "schema", "SystemStructureDescription.xsd"
    )
    schema = etree.XMLSchema(file=xsd)
    doc = etree.parse(str(tmp_path / "SystemStructure.ssd"))
    assert schema.validate(doc), schema.error_log
    controller = fmpy.read_model_description(
        str(tmp_path / "resources" / f"SafetyController_{case.robot}.fmu")
    )
    assert ssp_archive.step_size(tmp_path / "SystemStructure.ssd") == float(
        controller.defaultExperiment.stepSize
    )
    parsed, root = ssp_archive.open_archive(archive(key))
    assert {
        (c.start_element, c.start_connector, c.end_element, c.end_connector)
        for c in parsed.connections
    } == {
        (c.start_element, c.start_connector, c.end_element, c.end_connector)
        for c in system.connections
    }
    assert all((root / c.source).is_file() for c in parsed.components)


def test_archives_are_reproducible(tmp_path):
    for key in ssp_archive.SHIPPED_CASES:
        case = cases.CASES[key]
        again = ssp_archive.build_archive(case, REPO_ROOT / "target" / "fmu", tmp_path)
        assert again.read_bytes() == archive(key).read_bytes(), key


def libcosim_run(key: str, n_steps: int, names: dict[str, list[str]]) -> dict[str, np.ndarray]:
    """Load the archive with libcosim's SSP loader, no step size given, step `n_steps` times;
    per 'component.variable' the Real value after each step."""
    execution = CosimExecution.from_ssp_file(str(archive(key)))
    observer = CosimObserver.create_last_value()
    assert execution.add_observer(observer)
    refs = {}
    for info in execution.slave_infos():
        index, component = info.index, info.name.decode()
        variables = {v.name.decode(): v.reference for v in execution.slave_variables(index)}
        refs[component] = (index, [variables[n] for n in names.get(component, [])])
    rows = {f"{c}.{n}": [] for c, ns in names.items() for n in ns}
    for _ in range(n_steps):
        assert execution.step(1)
        for component, (index, vrs) in refs.items():
            for name, value in zip(
                names.get(component, []), observer.last_real_values(index, vrs), strict=False
            ):
                rows[f"{component}.{name}"].append(value)
    status = execution.status()
    assert status.error_code == 0
    return {k: np.array(v) for k, v in rows.items()}


@pytest.mark.parametrize("key", ssp_archive.SHIPPED_CASES)
def test_libcosim_runs_the_archive_as_the_project_master_does(key):
    case = cases.CASES[key]
    joints = [f"[{j}]" for j in range(1, case.joints + 1)]
    names = {
        cases.PLANT: [s + j for s in ("q", "dq") for j in joints],
        cases.CONTROLLER: ["u" + j for j in joints] + ["d", "phi"],
        cases.BASELINE: ["u_ref" + j for j in joints],
    }
    system, root = ssp_archive.open_archive(archive(key))
    sim = CoSimulation(system, root)
    try:
        ours = sim.run_jacobi(DURATION[key])
    finally:
        sim.free()
    n_steps = len(ours.time) - 1
    theirs = libcosim_run(key, n_steps, names)
    status = ours.role("SafetyController", "status")
    assert (status[1:] != 0).any(), "the safety controller acts in this stretch"
    for signal, values in theirs.items():
        # libcosim keeps time in integer nanoseconds, the master in floats: the communication
        # points differ in the last bits, which the closed loop mostly carries to ~1e-12; where
        # the controller's active set changes on a near tie a step can differ by ~5e-9.
        np.testing.assert_allclose(
            values, ours.signals[signal][1:], rtol=1e-6, atol=1e-6, err_msg=signal
        )
