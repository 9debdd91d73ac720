"""An FMI 3.0 co-simulation FMU seen by the master (`cosim.Instance`) as its FMI 2.0 twin.

The FMI 3.0 FMUs hold arrays (`q`, `human_a` of shape [humans, capsules, 3], ...) where the
FMI 2.0 ones hold scalars (`q[1]`, `human[3].a[2]`). This instance names every array element
by its FMI 2.0 scalar name, so an SSP system and every recorded signal read the same for both
standards, and moves whole arrays through fmi3Get/Set: an input element is written into a
shadow copy of its array, and the arrays a connection touches are set together.

The structural parameter `humans` is set in configuration mode before anything else, because
it sizes the arrays the names are made from.
"""

from __future__ import annotations

import ctypes
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from fmpy.fmi3 import FMU3Slave, fmi3Boolean, fmi3Float64, fmi3Int32, fmi3Int64, fmi3String

#: Members of a human capsule that are points or velocities in the world frame (x, y, z last).
XYZ_MEMBERS = ("a", "b", "va", "vb")

#: FMI 3.0 type -> (type the master reads and writes it as, ctypes element type).
_ACCESS = {
    "Float64": ("Real", fmi3Float64),
    "Int32": ("Integer", fmi3Int32),
    "Enumeration": ("Integer", fmi3Int64),
    "Boolean": ("Boolean", fmi3Boolean),
    "String": ("String", fmi3String),
}
_GETTER = {
    "Float64": "fmi3GetFloat64",
    "Int32": "fmi3GetInt32",
    "Enumeration": "fmi3GetInt64",
    "Boolean": "fmi3GetBoolean",
}
_SETTER = {
    "Float64": "fmi3SetFloat64",
    "Int32": "fmi3SetInt32",
    "Enumeration": "fmi3SetInt64",
    "Boolean": "fmi3SetBoolean",
}


@dataclass
class ElementVariable:
    """One element of an FMI 3.0 array under its FMI 2.0 name (the master's variable)."""

    name: str
    causality: str
    type: str
    variability: str
    declaredType: object
    start: object
    #: Index among the elements of its access type, in array order (the master's "vr").
    valueReference: int
    array: object
    #: Row-major index within its array.
    index: int


def shape_of(variable, humans: int) -> tuple[int, ...]:
    """The array's extents, a dimension given by a structural parameter being `humans`."""
    return tuple(
        int(d.start) if d.start is not None else humans for d in getattr(variable, "dimensions", [])
    )


def element_names(name: str, shape: tuple[int, ...]) -> list[str]:
    """FMI 2.0 names of an array's elements: `q` (6,) -> q[1]..q[6]; `human_a` (2, 10, 3)
    -> human[1].a[1] .. human[20].a[3]; a scalar keeps its name."""
    count = int(np.prod(shape)) if shape else 1
    if not shape:
        return [name]
    if name.startswith("human_"):
        member = name[len("human_") :]
        if member in XYZ_MEMBERS:
            return [f"human[{i // 3 + 1}].{member}[{i % 3 + 1}]" for i in range(count)]
        return [f"human[{i + 1}].{member}" for i in range(count)]
    if len(shape) == 1:
        return [f"{name}[{j + 1}]" for j in range(count)]
    raise ValueError(f"array {name} of shape {shape} has no FMI 2.0 names")


class Instance3:
    """An instantiated FMI 3.0 FMU with the interface of `cosim.Instance`."""

    def __init__(self, name, fmu_path, unzip_dir, md, logging_on=False, structural=None):
        self.name = name
        self.fmu_path = Path(fmu_path)
        self.unzip_dir, self.md = unzip_dir, md
        self.model_identifier = md.coSimulation.modelIdentifier
        self.role = self.model_identifier.split("_", 1)[0]
        self.log = []
        self._log_callback = self._record_log
        self.fmu = FMU3Slave(
            guid=md.guid,
            unzipDirectory=str(unzip_dir),
            modelIdentifier=self.model_identifier,
            instanceName=name,
        )
        self._instantiated = False
        self.fmu.instantiate(loggingOn=logging_on, logMessage=self._log_callback)
        self._instantiated = True
        self.humans = 1
        #: Per connection's index array (kept alive with it): the arrays it sets.
        self._send_plans = {}
        self._configure(structural or {})
        self._name_elements()

    def _record_log(self, env, status, category, message):
        from .cosim import LogRecord

        decode = lambda b: (b or b"").decode("utf-8", "replace")  # noqa: E731
        self.log.append(LogRecord(self.name, int(status), decode(category), decode(message)))

    def _configure(self, structural: dict) -> None:
        """Structural parameters (`humans`) in configuration mode."""
        unknown = set(structural) - {"humans"}
        if unknown:
            raise ValueError(f"{self.name}: unknown structural parameters {sorted(unknown)}")
        if "humans" in structural:
            humans = int(structural["humans"])
            vr = next(v.valueReference for v in self.md.modelVariables if v.name == "humans")
            self.fmu.enterConfigurationMode()
            self.fmu.setUInt64([vr], [humans])
            self.fmu.exitConfigurationMode()
            self.humans = humans

    def _name_elements(self) -> None:
        """Every element of every model array under its FMI 2.0 name."""
        self.arrays = [
            v
            for v in self.md.modelVariables
            if v.type in _ACCESS and v.causality not in ("independent", "structuralParameter")
        ]
        self.variables = {}
        count = {}
        for array in self.arrays:
            kind = _ACCESS[array.type][0]
            for k, element in enumerate(element_names(array.name, shape_of(array, self.humans))):
                self.variables[element] = ElementVariable(
                    element,
                    array.causality,
                    kind if array.type != "Enumeration" else "Enumeration",
                    array.variability,
                    array.declaredType,
                    array.start,
                    count.setdefault(kind, 0),
                    array,
                    k,
                )
                count[kind] += 1
        self._plan_outputs()

    def _plan_outputs(self) -> None:
        """Output arrays by FMI 3.0 type and the master's per-type output vectors."""
        from .cosim import _NP_TYPES, access_type

        self.outputs = {t: [] for t in _NP_TYPES}
        for v in self.variables.values():
            if v.causality == "output":
                self.outputs[access_type(v)].append(v)
        self.output_values = {t: np.zeros(len(vs), _NP_TYPES[t]) for t, vs in self.outputs.items()}
        self._reads = []
        for kind, vs in self.outputs.items():
            by_type = {}
            for position, v in enumerate(vs):
                by_type.setdefault(v.array.type, []).append((position, v))
            for fmi3_type, items in by_type.items():
                arrays = list(dict.fromkeys(id(v.array) for _, v in items))
                vr = [
                    next(v.array.valueReference for _, v in items if id(v.array) == a)
                    for a in arrays
                ]
                buf = (_ACCESS[fmi3_type][1] * len(items))()
                self._reads.append(
                    (kind, fmi3_type, (ctypes.c_uint * len(vr))(*vr), buf, [p for p, _ in items])
                )

    def read_outputs(self) -> None:
        """Fetch every output array into `output_values`."""
        for kind, fmi3_type, vrs, buf, positions in self._reads:
            getattr(self.fmu, _GETTER[fmi3_type])(self.fmu.component, vrs, len(vrs), buf, len(buf))
            self.output_values[kind][positions] = (
                np.ctypeslib.as_array(buf) if kind == "Real" else list(buf)
            )

    def send(self, kind: str, vrs, n: int, buf) -> None:
        """Set the elements whose master indices are `vrs` to `buf`: their whole arrays."""
        plan = self._send_plans.get(id(vrs))
        if plan is None:
            plan = self._send_plans[id(vrs)] = (vrs, self._send_plan(kind, list(vrs)))
        for fmi3_type, array_vrs, shadow, slots, sources in plan[1]:
            for slot, source in zip(slots, sources, strict=True):
                shadow[slot] = buf[source]
            getattr(self.fmu, _SETTER[fmi3_type])(
                self.fmu.component, array_vrs, len(array_vrs), shadow, len(shadow)
            )

    def _send_plan(self, kind: str, element_vrs: list[int]):
        by_index = {v.valueReference: v for v in self.variables.values() if _kind(v) == kind}
        elements = [by_index[vr] for vr in element_vrs]
        plan = []
        for fmi3_type in dict.fromkeys(e.array.type for e in elements):
            arrays = list(dict.fromkeys(id(e.array) for e in elements if e.array.type == fmi3_type))
            members = [e.array for e in elements if e.array.type == fmi3_type]
            ordered = [next(a for a in members if id(a) == key) for key in arrays]
            offsets, total = {}, 0
            for a in ordered:
                offsets[id(a)] = total
                total += int(np.prod(shape_of(a, self.humans))) if a.dimensions else 1
            shadow = (_ACCESS[fmi3_type][1] * total)()
            getattr(self.fmu, _GETTER[fmi3_type])(
                self.fmu.component,
                (ctypes.c_uint * len(ordered))(*[a.valueReference for a in ordered]),
                len(ordered),
                shadow,
                total,
            )
            pairs = [
                (offsets[id(e.array)] + e.index, source)
                for source, e in enumerate(elements)
                if e.array.type == fmi3_type
            ]
            vrs = (ctypes.c_uint * len(ordered))(*[a.valueReference for a in ordered])
            plan.append((fmi3_type, vrs, shadow, [s for s, _ in pairs], [i for _, i in pairs]))
        return plan

    def variable(self, name: str):
        """The element variable called `name`, or a WiringError naming the FMU."""
        from .cosim import WiringError

        try:
            return self.variables[name]
        except KeyError:
            raise WiringError(
                f"{self.name} ({self.fmu_path.name}) has no variable '{name}'"
            ) from None

    def _array_values(self, array):
        fmi3_type = array.type
        n = int(np.prod(shape_of(array, self.humans))) if array.dimensions else 1
        if fmi3_type == "String":
            return list(self.fmu.getString([array.valueReference]))
        buf = (_ACCESS[fmi3_type][1] * n)()
        getattr(self.fmu, _GETTER[fmi3_type])(
            self.fmu.component, (ctypes.c_uint * 1)(array.valueReference), 1, buf, n
        )
        return buf

    def set_parameter(self, name: str, value) -> None:
        """Set a parameter element by its FMI 2.0 name (an enumeration by item name or code)."""
        from . import enumerations
        from .cosim import WiringError

        v = self.variable(name)
        if v.causality not in ("parameter", "structuralParameter"):
            raise WiringError(f"{self.name}.{name} is a {v.causality}, not a parameter")
        if v.type == "Enumeration" and isinstance(value, str):
            value = enumerations.item_value(enumerations.of_variable(self.md, name), value)
        if v.array.type == "String":
            self.fmu.setString([v.array.valueReference], [str(value)])
            return
        values = self._array_values(v.array)
        values[v.index] = {"Float64": float, "Boolean": bool}.get(v.array.type, int)(value)
        getattr(self.fmu, _SETTER[v.array.type])(
            self.fmu.component,
            (ctypes.c_uint * 1)(v.array.valueReference),
            1,
            values,
            len(values),
        )

    def begin_initialization(self, start_time: float) -> None:
        """fmi3EnterInitializationMode: parameters follow, read-modify-write of their arrays
        needs the getters that Instantiated does not allow."""
        self.fmu.enterInitializationMode(startTime=start_time)

    def enter_initialization(self) -> None:
        """Nothing: initialization mode began with `begin_initialization`."""

    def initialize(self, start_time: float, parameters: dict) -> None:
        """Enter initialization mode, set the parameters, exit it."""
        self.begin_initialization(start_time)
        for name, value in parameters.items():
            if name != "humans":
                self.set_parameter(name, value)
        self.fmu.exitInitializationMode()

    def get(self, name: str):
        """One element's current value by name."""
        v = self.variable(name)
        value = self._array_values(v.array)[v.index]
        return value.decode() if isinstance(value, bytes) else value

    def parameter_values(self) -> dict:
        """Every Real, Integer and Boolean parameter element by FMI 2.0 name."""
        out = {}
        for array in self.arrays:
            if array.causality != "parameter" or array.type == "String":
                continue
            values = list(self._array_values(array))
            names = element_names(array.name, shape_of(array, self.humans))
            out.update(zip(names, values, strict=True))
        return out

    def free(self) -> None:
        """Terminate (when possible) and free the instance; safe to call twice."""
        if not self._instantiated:
            return
        self._instantiated = False
        try:
            self.fmu.terminate()
        except Exception:  # an instance that failed initialization may refuse terminate
            pass
        self.fmu.freeInstance()


def _kind(v: ElementVariable) -> str:
    return "Integer" if v.type == "Enumeration" else v.type
