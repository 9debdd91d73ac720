"""The committed SSP system descriptions: schema-valid, equal to what the generator writes,
and read the same by our parser and by fmpy's independent SSP reader."""

import os

import fmpy
import pytest
from lxml import etree

from corobot import cases, ssp


@pytest.fixture(scope="module")
def schema():
    xsd = os.path.join(
        os.path.dirname(fmpy.__file__), "ssp", "schema", "SystemStructureDescription.xsd"
    )
    return etree.XMLSchema(file=xsd)


@pytest.mark.parametrize("key", sorted(cases.CASES))
def test_committed_ssd_is_valid_ssp_1_0(schema, key):
    doc = etree.parse(str(cases.CASES[key].ssd))
    assert schema.validate(doc), schema.error_log


@pytest.mark.parametrize("key", sorted(cases.CASES))
def test_committed_ssd_equals_generated(tmp_path, key):
    case = cases.CASES[key]
    fresh = tmp_path / case.ssd.name
    ssp.write_ssd(cases.case_system(case), fresh, comment=None)
    assert ssp.parse_ssd(fresh) == ssp.parse_ssd(case.ssd), "run corobot.cases.write_case_ssds()"


@pytest.mark.parametrize("key", sorted(cases.CASES))
def test_fmpy_reads_the_same_connections(tmp_path, key):
    import zipfile

    from fmpy.ssp.ssd import read_ssd

    case = cases.CASES[key]
    ours = ssp.parse_ssd(case.ssd)
    archive = tmp_path / f"{case.ssd.stem}.ssp"  # fmpy reads .ssp archives only
    with zipfile.ZipFile(archive, "w") as zf:
        zf.write(case.ssd, "SystemStructure.ssd")
    theirs = read_ssd(str(archive))
    theirs_conns = {
        (c.startElement, c.startConnector, c.endElement, c.endConnector)
        for c in theirs.system.connections
    }
    ours_conns = {
        (c.start_element, c.start_connector, c.end_element, c.end_connector)
        for c in ours.connections
    }
    assert ours_conns == theirs_conns
    assert {c.name: c.source for c in ours.components} == {
        e.name: e.source for e in theirs.system.elements
    }
    n, h = case.joints, case.capsules
    assert (
        len(ours.connections) == 6 * n + 12 * h
    )  # per joint q, dq to two; u_ref; u. 12 per capsule


def test_parameter_set_types_round_trip(tmp_path, schema):
    values = {"r": 0.25, "i": 3, "b": True, "s": "a.csv", "e": ssp.EnumerationItem("random_goals")}
    system = ssp.System("s", [ssp.Component("c", "X.fmu", [], values)], [])
    path = tmp_path / "s.ssd"
    ssp.write_ssd(system, path)
    assert schema.validate(etree.parse(str(path))), schema.error_log
    back = ssp.parse_ssd(path)
    assert back.components[0].parameters == values
    assert {k: type(v) for k, v in back.components[0].parameters.items()} == {
        k: type(v) for k, v in values.items()
    }


def test_external_parameter_file_and_unsupported_features(tmp_path):
    ssv = tmp_path / "p.ssv"
    ssv.write_text(
        f'<ssv:ParameterSet xmlns:ssv="{ssp.NS["ssv"]}" version="1.0" name="p">'
        '<ssv:Parameters><ssv:Parameter name="dmin"><ssv:Real value="0.35"/></ssv:Parameter>'
        "</ssv:Parameters></ssv:ParameterSet>"
    )
    ssd_text = (
        f'<ssd:SystemStructureDescription xmlns:ssd="{ssp.NS["ssd"]}" version="1.0" name="x">'
        '<ssd:System name="x"><ssd:Elements><ssd:Component name="c" source="C.fmu">'
        '<ssd:ParameterBindings><ssd:ParameterBinding source="p.ssv"{extra}/>'
        "</ssd:ParameterBindings>"
        "</ssd:Component></ssd:Elements></ssd:System></ssd:SystemStructureDescription>"
    )
    path = tmp_path / "x.ssd"
    path.write_text(ssd_text.format(extra=""))
    assert ssp.parse_ssd(path).components[0].parameters == {"dmin": 0.35}
    path.write_text(ssd_text.format(extra=' prefix="sub."'))
    with pytest.raises(ssp.SspError, match="prefix"):
        ssp.parse_ssd(path)
