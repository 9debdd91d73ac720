"""A small reader and writer for SSP 1.0 system structure descriptions (`.ssd`).

Supported subset (everything the case studies need, checked against the SSP 1.0 schema in
the tests):
- one `<ssd:System>` with `<ssd:Elements>` of `<ssd:Component name=... source="X.fmu">`
  (FMU components; `source` is relative to an FMU directory chosen at load time);
- optional `<ssd:Connectors>` per component (`<ssd:Connector name= kind=>` with a type element);
- `<ssd:Connections>` of `<ssd:Connection startElement= startConnector= endElement=
  endConnector=/>` between components (connections to system connectors are refused);
- parameters per component through `<ssd:ParameterBindings>`: a `<ssd:ParameterBinding>`
  either with inline `<ssd:ParameterValues><ssv:ParameterSet>` or with `source="file.ssv"`
  (relative to the .ssd), holding `<ssv:Parameter name=...>` with one `<ssv:Real value=>`,
  `<ssv:Integer>`, `<ssv:Boolean>`, `<ssv:String>` or `<ssv:Enumeration>` (an item name, mapped
  to its code by the FMU's declared type when the parameter is set); `prefix` and parameter
  mappings are not supported and are refused;
- `<ssd:DefaultExperiment startTime= stopTime=>`.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path

NS = {
    "ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
    "ssc": "http://ssp-standard.org/SSP1/SystemStructureCommon",
    "ssv": "http://ssp-standard.org/SSP1/SystemStructureParameterValues",
}


class EnumerationItem(str):
    """An enumeration parameter value: the item name, whose code the FMU's declared type gives."""

    def __repr__(self) -> str:
        return f"EnumerationItem({str(self)!r})"


_VALUE_TYPES = {
    "Real": float,
    "Integer": int,
    "Boolean": None,
    "String": str,
    "Enumeration": EnumerationItem,
}


class SspError(ValueError):
    """The system description is malformed or uses an unsupported SSP feature."""


@dataclass
class Connector:
    """A component connector: variable name, kind (input/output/parameter) and SSP type."""

    name: str
    kind: str
    type: str = "Real"


@dataclass
class Component:
    """An FMU component of the system."""

    name: str
    source: str
    connectors: list[Connector] = field(default_factory=list)
    parameters: dict[str, float | int | bool | str | EnumerationItem] = field(default_factory=dict)


@dataclass(frozen=True)
class Connection:
    """A signal from an output connector of one component to an input of another."""

    start_element: str
    start_connector: str
    end_element: str
    end_connector: str


@dataclass
class System:
    """A parsed system: components, connections, default experiment."""

    name: str
    components: list[Component]
    connections: list[Connection]
    start_time: float = 0.0
    stop_time: float | None = None

    def component(self, name: str) -> Component:
        """The component called `name`."""
        for c in self.components:
            if c.name == name:
                return c
        raise KeyError(f"system '{self.name}' has no component '{name}'")


def _q(prefix: str, tag: str) -> str:
    return f"{{{NS[prefix]}}}{tag}"


def parse_ssd(path: str | Path) -> System:
    """Read an `.ssd` file into a `System`."""
    path = Path(path)
    root = ET.parse(path).getroot()
    if root.tag != _q("ssd", "SystemStructureDescription"):
        raise SspError(f"{path}: root element is {root.tag}, not ssd:SystemStructureDescription")
    system_el = root.find("ssd:System", NS)
    if system_el is None:
        raise SspError(f"{path}: no ssd:System")
    components = []
    elements = system_el.find("ssd:Elements", NS)
    for el in [] if elements is None else list(elements):
        if el.tag != _q("ssd", "Component"):
            raise SspError(f"{path}: unsupported element {el.tag} (only ssd:Component)")
        components.append(_parse_component(el, path))
    names = [c.name for c in components]
    if len(set(names)) != len(names):
        raise SspError(f"{path}: duplicate component names {names}")
    connections = []
    conns = system_el.find("ssd:Connections", NS)
    for el in [] if conns is None else conns.findall("ssd:Connection", NS):
        start, end = el.get("startElement"), el.get("endElement")
        if start is None or end is None:
            raise SspError(f"{path}: connections to system connectors are not supported")
        for comp in (start, end):
            if comp not in names:
                raise SspError(f"{path}: connection refers to unknown component '{comp}'")
        connections.append(Connection(start, el.get("startConnector"), end, el.get("endConnector")))
    start_time, stop_time = 0.0, None
    exp = root.find("ssd:DefaultExperiment", NS)
    if exp is not None:
        start_time = float(exp.get("startTime", "0"))
        stop_time = float(exp.get("stopTime")) if exp.get("stopTime") else None
    return System(
        root.get("name", system_el.get("name", path.stem)),
        components,
        connections,
        start_time,
        stop_time,
    )


def _parse_component(el: ET.Element, ssd_path: Path) -> Component:
    name, source = el.get("name"), el.get("source")
    if not name or not source:
        raise SspError(f"{ssd_path}: component without name or source")
    connectors = []
    cons = el.find("ssd:Connectors", NS)
    for c in [] if cons is None else cons.findall("ssd:Connector", NS):
        type_el = next(iter(c), None)
        ctype = "Real" if type_el is None else type_el.tag.split("}")[-1]
        connectors.append(Connector(c.get("name"), c.get("kind"), ctype))
    parameters: dict = {}
    bindings = el.find("ssd:ParameterBindings", NS)
    for binding in [] if bindings is None else bindings.findall("ssd:ParameterBinding", NS):
        if binding.get("prefix") or binding.find("ssd:ParameterMapping", NS) is not None:
            raise SspError(
                f"{ssd_path}: component '{name}': prefix and parameter mappings are not supported"
            )
        if binding.get("source"):
            set_el = ET.parse(ssd_path.parent / binding.get("source")).getroot()
        else:
            set_el = binding.find("ssd:ParameterValues/ssv:ParameterSet", NS)
        if set_el is None or set_el.tag != _q("ssv", "ParameterSet"):
            raise SspError(f"{ssd_path}: component '{name}': binding without an ssv:ParameterSet")
        for p in set_el.findall("ssv:Parameters/ssv:Parameter", NS):
            parameters[p.get("name")] = _parameter_value(p, ssd_path, name)
    return Component(name, source, connectors, parameters)


def _parameter_value(p: ET.Element, ssd_path: Path, comp: str):
    for tname in _VALUE_TYPES:
        v = p.find(f"ssv:{tname}", NS)
        if v is None:
            continue
        text = v.get("value")
        if text is None:
            raise SspError(f"{ssd_path}: {comp}.{p.get('name')}: no value attribute")
        if tname == "Boolean":
            if text not in ("true", "false", "1", "0"):
                raise SspError(f"{ssd_path}: {comp}.{p.get('name')}: bad Boolean '{text}'")
            return text in ("true", "1")
        return _VALUE_TYPES[tname](text)
    raise SspError(
        f"{ssd_path}: {comp}.{p.get('name')}: no Real/Integer/Boolean/String/Enumeration value"
    )


def write_ssd(system: System, path: str | Path, comment: str | None = None) -> None:
    """Write `system` as an SSP 1.0 `.ssd` (inline parameter sets, connectors declared)."""
    for prefix, uri in NS.items():
        ET.register_namespace(prefix, uri)
    root = ET.Element(
        _q("ssd", "SystemStructureDescription"), {"version": "1.0", "name": system.name}
    )
    if comment:
        if "--" in comment:
            raise SspError("an XML comment cannot contain '--'")
        root.append(ET.Comment(f" {comment} "))
    sys_el = ET.SubElement(root, _q("ssd", "System"), {"name": system.name})
    elements = ET.SubElement(sys_el, _q("ssd", "Elements"))
    for comp in system.components:
        c_el = ET.SubElement(
            elements,
            _q("ssd", "Component"),
            {"name": comp.name, "source": comp.source, "type": "application/x-fmu-sharedlibrary"},
        )
        if comp.connectors:
            cons = ET.SubElement(c_el, _q("ssd", "Connectors"))
            for con in comp.connectors:
                con_el = ET.SubElement(
                    cons, _q("ssd", "Connector"), {"name": con.name, "kind": con.kind}
                )
                ET.SubElement(con_el, _q("ssc", con.type))
        if comp.parameters:
            bindings = ET.SubElement(c_el, _q("ssd", "ParameterBindings"))
            values = ET.SubElement(
                ET.SubElement(bindings, _q("ssd", "ParameterBinding")), _q("ssd", "ParameterValues")
            )
            pset = ET.SubElement(
                values,
                _q("ssv", "ParameterSet"),
                {"version": "1.0", "name": f"{comp.name}_parameters"},
            )
            params = ET.SubElement(pset, _q("ssv", "Parameters"))
            for pname, value in comp.parameters.items():
                p_el = ET.SubElement(params, _q("ssv", "Parameter"), {"name": pname})
                ET.SubElement(p_el, _q("ssv", _ssv_type(value)), {"value": _ssv_text(value)})
    # SSP 1.0 allows no empty <Connections>: a system without connections has none.
    conns = ET.SubElement(sys_el, _q("ssd", "Connections")) if system.connections else None
    for c in system.connections:
        ET.SubElement(
            conns,
            _q("ssd", "Connection"),
            {
                "startElement": c.start_element,
                "startConnector": c.start_connector,
                "endElement": c.end_element,
                "endConnector": c.end_connector,
            },
        )
    exp_attrs = {"startTime": repr(system.start_time)}
    if system.stop_time is not None:
        exp_attrs["stopTime"] = repr(system.stop_time)
    ET.SubElement(root, _q("ssd", "DefaultExperiment"), exp_attrs)
    ET.indent(root)
    Path(path).write_text(ET.tostring(root, encoding="unicode", xml_declaration=True) + "\n")


def _ssv_type(value) -> str:
    if isinstance(value, bool):
        return "Boolean"
    if isinstance(value, int):
        return "Integer"
    if isinstance(value, float):
        return "Real"
    if isinstance(value, EnumerationItem):
        return "Enumeration"
    return "String"


def _ssv_text(value) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    return repr(value) if isinstance(value, float) else str(value)
