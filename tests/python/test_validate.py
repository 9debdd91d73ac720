"""Every packaged FMU passes fmpy's validation and the FMU Manipulation Toolbox's -check."""

import subprocess
import sys
from pathlib import Path

import pytest
from fmpy import read_model_description
from fmpy.validation import validate_fmu

from conftest import ALL_FMUS, fmu_path


@pytest.mark.parametrize("name", ALL_FMUS)
def test_fmpy_validate_fmu_finds_no_problem(name):
    assert validate_fmu(str(fmu_path(name))) == []


@pytest.mark.parametrize("name", ALL_FMUS)
def test_fmutool_check_passes(name):
    fmutool = Path(sys.executable).with_name("fmutool")
    proc = subprocess.run(
        [str(fmutool), "-input", str(fmu_path(name)), "-check"],
        capture_output=True,
        text=True,
        timeout=120,
    )
    output = proc.stdout + proc.stderr
    assert proc.returncode == 0, output
    assert "ERROR" not in output, output


@pytest.mark.parametrize("name", ALL_FMUS)
def test_model_identifier_is_the_file_name_and_names_are_structured(name):
    md = read_model_description(str(fmu_path(name)))
    assert md.coSimulation is not None and md.coSimulation.modelIdentifier == name
    assert md.variableNamingConvention == "structured"
    for v in md.modelVariables:
        assert v.description, f"{v.name} has no description"
        if v.type == "Real" and v.causality in ("input", "output", "parameter"):
            assert v.unit is not None or v.declaredType is not None, f"{v.name} has no unit"
