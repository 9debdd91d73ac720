"""Every packaged FMI 3.0 FMU passes fmpy's validation, declares the contract's arrays and
their shapes, and ships a terminalsAndIcons.xml that is valid and names its own variables."""

import zipfile
from pathlib import Path

import fmpy
import pytest
from fmpy import read_model_description
from fmpy.validation import validate_fmu
from lxml import etree

from conftest import ALL_FMUS, REPO_ROOT, fmu3_path

TERMINALS = "terminalsAndIcons/terminalsAndIcons.xml"
SCHEMA = Path(fmpy.__file__).parent / "schema" / "fmi3" / "fmi3TerminalsAndIcons.xsd"


@pytest.mark.parametrize("name", ALL_FMUS)
def test_fmpy_validate_fmu_finds_no_problem(name):
    assert validate_fmu(str(fmu3_path(name))) == []


@pytest.mark.parametrize("name", ALL_FMUS)
def test_shipped_description_is_the_committed_one_plus_the_generation_time(name):
    with zipfile.ZipFile(fmu3_path(name)) as zf:
        shipped = zf.read("modelDescription.xml").decode()
    committed = (REPO_ROOT / "modelDescription" / "fmi3" / f"{name}.xml").read_text()
    lines = [line for line in shipped.splitlines() if "generationDateAndTime=" not in line]
    assert lines == committed.splitlines()


@pytest.mark.parametrize("name", ALL_FMUS)
def test_header_and_co_simulation_interface(name):
    md = read_model_description(str(fmu3_path(name)))
    assert md.fmiVersion == "3.0"
    assert md.coSimulation is not None and md.coSimulation.modelIdentifier == name
    assert md.instantiationToken and md.generationDateAndTime
    # fmpy keeps the FMI 2.0 spelling of these attributes for FMI 3.0 too.
    assert md.coSimulation.canGetAndSetFMUstate and md.coSimulation.canSerializeFMUstate
    assert md.coSimulation.hasEventMode == name.startswith("SafetyController")
    assert md.defaultExperiment is not None and md.defaultExperiment.stepSize
    (time,) = [v for v in md.modelVariables if v.causality == "independent"]
    assert (time.name, time.valueReference, time.type) == ("time", 0, "Float64")
    for v in md.modelVariables:
        assert v.description, f"{v.name} has no description"


def _variables(name: str) -> dict:
    md = read_model_description(str(fmu3_path(name)))
    return {v.name: v for v in md.modelVariables}


def test_m16ib_controller_shapes_humans_and_sample():
    v = _variables("SafetyController_m16ib")
    for joint_array in ("q", "dq", "u_ref", "u"):
        assert v[joint_array].shape == (6,), joint_array
    for capsule_array in ("human_a", "human_b", "human_va", "human_vb"):
        assert v[capsule_array].shape == (1, 10, 3), capsule_array
        assert v[capsule_array].dimensions[0].valueReference == v["humans"].valueReference
    assert v["human_radius"].shape == (1, 10)
    humans = v["humans"]
    assert (humans.type, humans.causality, humans.variability) == (
        "UInt64",
        "structuralParameter",
        "fixed",
    )
    # fmpy reads no bounds of UInt64 variables: they come from the XML itself.
    with zipfile.ZipFile(fmu3_path("SafetyController_m16ib")) as zf:
        root = etree.fromstring(zf.read("modelDescription.xml"))
    (element,) = root.iter("UInt64")
    bounds = (element.get("start"), element.get("min"), element.get("max"))
    assert int(humans.start) == 1 and bounds == ("1", "1", "16")
    sample = v["sample"]
    assert (sample.type, sample.causality, sample.intervalVariability) == (
        "Clock",
        "input",
        "fixed",
    )
    assert [c.name for c in v["u"].clocks] == ["sample"]
    assert v["status"].type == "Enumeration" and v["status"].declaredType.name == "Status"


def test_planar2_controller_and_human_shapes():
    v = _variables("SafetyController_planar2")
    assert v["q"].shape == (2,) and v["human_a"].shape == (1, 1, 3)
    assert _variables("Human_body10")["human_a"].shape == (10, 3)
    assert _variables("Human_disk")["human_a"].shape == (1, 3)


@pytest.mark.parametrize("name", ALL_FMUS)
def test_terminals_are_valid_and_name_existing_variables(name):
    with zipfile.ZipFile(fmu3_path(name)) as zf:
        tree = etree.fromstring(zf.read(TERMINALS))
    schema = etree.XMLSchema(etree.parse(str(SCHEMA)))
    assert schema.validate(tree), schema.error_log
    variables = _variables(name)
    terminals = {t.get("name"): t for t in tree.iter("Terminal")}
    for terminal in terminals.values():
        members = [m.get("variableName") for m in terminal.iter("TerminalMemberVariable")]
        assert members and all(m in variables for m in members), (terminal.get("name"), members)
    kind = name.split("_")[0]
    expected = {
        "SafetyController": {"human1", "robot_state"},
        "Human": {"human"},
    }.get(kind, {"robot_state"})
    assert set(terminals) == expected
    if kind == "SafetyController":
        human = terminals["human1"]
        members = {m.get("memberName"): m.get("variableName") for m in human}
        assert members == {
            "a": "human_a",
            "b": "human_b",
            "va": "human_va",
            "vb": "human_vb",
            "radius": "human_radius",
            "dmin": "human_dmin",
        }
        assert "[1, :, :]" in human.get("description")
