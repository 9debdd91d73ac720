"""The named codes: enumeration types read from model descriptions written here (random item
sets, as modelDescription.xml and inside an .fmu), errors that name what is missing, and the
packaged FMUs' codes read as their committed model descriptions declare them."""

import random
import xml.etree.ElementTree as ET
import zipfile

import pytest

from conftest import REPO_ROOT, fmu_path
from corobot import enumerations

HEADER = (
    '<?xml version="1.0" encoding="UTF-8"?>\n'
    '<fmiModelDescription fmiVersion="2.0" modelName="{model}" '
    'guid="{{00000000-0000-0000-0000-000000000000}}" variableNamingConvention="structured">\n'
    '  <CoSimulation modelIdentifier="{model}"/>\n'
)


def model_description_xml(
    model: str, types: dict[str, list[tuple[str, int]]], variables: dict
) -> str:
    """An FMI 2.0 model description with `types` (name -> items) and Integer parameters
    `variables` (name -> declared type name or None)."""
    parts = [HEADER.format(model=model)]
    if types:
        parts.append("  <TypeDefinitions>\n")
        for name, items in types.items():
            rows = "".join(f'        <Item name="{i}" value="{v}"/>\n' for i, v in items)
            parts.append(f'    <SimpleType name="{name}">\n      <Enumeration>\n{rows}')
            parts.append("      </Enumeration>\n    </SimpleType>\n")
        parts.append("  </TypeDefinitions>\n")
    parts.append("  <ModelVariables>\n")
    for vr, (name, declared) in enumerate(variables.items(), start=1):
        kind = f'Enumeration declaredType="{declared}"' if declared else "Integer"
        element = f'<{kind} start="1"/>'
        parts.append(
            f'    <ScalarVariable name="{name}" valueReference="{vr}" causality="parameter" '
            f'variability="tunable">{element}</ScalarVariable>\n'
        )
    parts.append("  </ModelVariables>\n  <ModelStructure/>\n</fmiModelDescription>\n")
    return "".join(parts)


def random_types(rng: random.Random) -> dict[str, list[tuple[str, int]]]:
    """2..4 types of 1..6 items with distinct names and distinct, arbitrary codes."""
    types = {}
    for t in range(rng.randint(2, 4)):
        count = rng.randint(1, 6)
        codes = rng.sample(range(-5, 40), count)
        types[f"Type{t}"] = [(f"item_{t}_{k}", code) for k, code in enumerate(codes)]
    return types


def write(tmp_path, text: str, as_fmu: bool):
    xml = tmp_path / "modelDescription.xml"
    xml.write_text(text)
    if not as_fmu:
        return xml
    fmu = tmp_path / "Model.fmu"
    with zipfile.ZipFile(fmu, "w") as zf:
        zf.write(xml, "modelDescription.xml")
    return fmu


@pytest.mark.parametrize("as_fmu", [False, True], ids=["xml", "fmu"])
@pytest.mark.parametrize("seed", range(4))
def test_items_are_read_as_written(tmp_path, seed, as_fmu):
    rng = random.Random(seed)
    types = random_types(rng)
    variables = {f"v{k}": name for k, name in enumerate(types)}
    path = write(tmp_path, model_description_xml(f"m{seed}", types, variables), as_fmu)
    for (name, items), variable in zip(types.items(), variables, strict=True):
        enum = enumerations.enumeration(path, name)
        assert [(m.name, m.value) for m in enum] == items
        assert enumerations.of_variable(path, variable) is enum
        for item, code in items:
            assert enumerations.item_value(enum, item) == code
            assert enumerations.item_value(enum, code) == code
            assert enumerations.item_value(enum, str(code)) == code
            assert enum(code).name == item


def test_a_missing_type_is_an_error_naming_it(tmp_path):
    types = {"Status": [("pass_through", 0), ("modified", 1)]}
    path = write(tmp_path, model_description_xml("m", types, {"status": "Status", "x": None}), True)
    with pytest.raises(enumerations.EnumerationError, match="'Criterion'.*'Status'"):
        enumerations.enumeration(path, "Criterion")
    with pytest.raises(enumerations.EnumerationError, match="variable 'x' has no Enumeration"):
        enumerations.of_variable(path, "x")
    with pytest.raises(enumerations.EnumerationError, match="no variable 'y'"):
        enumerations.of_variable(path, "y")


def test_a_model_without_types_says_so(tmp_path):
    path = write(tmp_path, model_description_xml("m", {}, {"status": None}), False)
    with pytest.raises(enumerations.EnumerationError, match="Status.*none.*repackaging"):
        enumerations.enumeration(path, "Status")


@pytest.mark.parametrize("bad", ["unknown", 7, "7", -1])
def test_a_value_outside_the_items_lists_them(tmp_path, bad):
    types = {"Criterion": [("reactive", 1), ("forward_looking", 2), ("both", 3)]}
    path = write(tmp_path, model_description_xml("m", types, {"criterion": "Criterion"}), False)
    enum = enumerations.of_variable(path, "criterion")
    with pytest.raises(
        enumerations.EnumerationError, match="reactive=1, forward_looking=2, both=3"
    ):
        enumerations.item_value(enum, bad)


def declared_in_xml(path):
    """(variable, type, items) of every Enumeration variable, parsed with ElementTree: a second
    reading of the model description, independent of fmpy and of the module under test."""
    root = ET.parse(path).getroot()
    types = {
        t.get("name"): [(i.get("name"), int(i.get("value"))) for i in t.find("Enumeration")]
        for t in root.iter("SimpleType")
        if t.find("Enumeration") is not None
    }
    out = []
    for v in root.iter("ScalarVariable"):
        element = v.find("Enumeration")
        if element is not None:
            declared = element.get("declaredType")
            out.append((v.get("name"), declared, types[declared]))
    return out


@pytest.mark.parametrize(
    "name", ["SafetyController_m16ib", "SafetyController_planar2", "Human_body10", "Human_disk"]
)
def test_packaged_fmus_codes_read_as_their_committed_model_descriptions(name):
    """The packaged FMU's codes, through this module, are the committed modelDescription's
    (whose items the Rust tests hold to the contract)."""
    declared = declared_in_xml(REPO_ROOT / "modelDescription" / f"{name}.xml")
    names = {v for v, _, _ in declared}
    assert {"status", "criterion"} <= names or names == {"scenario"}, names
    path = fmu_path(name)
    for variable, type_name, items in declared:
        enum = enumerations.of_variable(path, variable)
        assert enum.__name__ == type_name
        assert [(m.name, m.value) for m in enum] == items
