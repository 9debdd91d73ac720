"""Gauss-Seidel co-simulation master over fmpy `FMU2Slave`, driven by an SSP system description.

Stepping (one communication step of size h at time t, h = the safety controller's `dt`):

1. every component, in role order ArmPlant -> Human -> Baseline -> SafetyController, gets its
   inputs that come from components earlier in that order (already evaluated at t) and then
   returns its outputs at t: plant state q, dq; human capsules; baseline u_ref(q, dq); safe
   control u(q, dq, u_ref, human). Outputs are direct feedthrough, so no step of delay;
2. inputs fed by components later in the order (the plant's u, from the safety controller)
   are set next, after which every output is recorded;
3. every component does `fmi2DoStep(t, h)`.

The role of a component is the prefix of its FMU's modelIdentifier (`ArmPlant_m16ib` ->
ArmPlant). With `bypass=True`, the plant inputs that the SafetyController's `u[j]` feed are fed
by the Baseline's `u_ref[j]` instead: the safety controller is still evaluated every step (so
the run records phi, d, ...), but it is out of the loop.

Connections are by variable name and must join an output to an input of the same type; a
missing name or an unconnected input is an error that names it.
"""

from __future__ import annotations

import atexit
import ctypes
import itertools
import shutil
import tempfile
import time
import weakref
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi1 import calloc, free
from fmpy.fmi2 import (
    FMU2Slave,
    fmi2CallbackAllocateMemoryTYPE,
    fmi2CallbackFreeMemoryTYPE,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
)

from . import enumerations, ssp

#: Evaluation order of the roles within one communication step.
ROLE_ORDER = ("ArmPlant", "Human", "Baseline", "SafetyController")
#: Roles of which a system may hold several components (e.g. two Human FMUs feeding one
#: `SafetyController_<robot>_h2`); `CoSimResult.role` then names the first of them.
REPEATABLE_ROLES = ("Human",)

_C_TYPES = {"Real": ctypes.c_double, "Integer": ctypes.c_int, "Boolean": ctypes.c_int}
_NP_TYPES = {"Real": np.float64, "Integer": np.int32, "Boolean": np.int32}


class WiringError(ValueError):
    """The system cannot be wired: missing variable names, type or causality mismatches."""


def access_type(variable) -> str:
    """The FMI type a variable is read and written with: an Enumeration goes through fmi2Integer."""
    return "Integer" if variable.type == "Enumeration" else variable.type


# ---------------------------------------------------------------- extraction cache

_EXTRACTED: dict[Path, tuple[Path, object]] = {}


def extracted(fmu_path: str | Path):
    """Extract an FMU once per process; returns (unzip directory, model description)."""
    fmu_path = Path(fmu_path).resolve()
    if fmu_path not in _EXTRACTED:
        if not fmu_path.is_file():
            raise FileNotFoundError(
                f"{fmu_path} not found: build and package the FMUs first "
                "(cargo build --release && cargo run --release --bin package_fmus)"
            )
        target = Path(tempfile.mkdtemp(prefix=f"corobot_{fmu_path.stem}_"))
        atexit.register(shutil.rmtree, target, True)
        extract(str(fmu_path), str(target))
        _EXTRACTED[fmu_path] = (target, read_model_description(str(fmu_path)))
    return _EXTRACTED[fmu_path]


# ---------------------------------------------------------------- one instance


@dataclass
class LogRecord:
    """One message an FMU sent through the FMI logger."""

    instance: str
    status: int
    category: str
    message: str


#: The log of each live set of callbacks, by the componentEnvironment the FMU passes back.
_SINKS: dict[int, list[LogRecord]] = {}
_NEXT_SINK = itertools.count(1)


def _log(env, instance, status, category, message):
    sink = _SINKS.get(env or 0)
    if sink is not None:
        sink.append(
            LogRecord(
                (instance or b"").decode("utf-8", "replace"),
                int(status),
                (category or b"").decode("utf-8", "replace"),
                (message or b"").decode("utf-8", "replace"),
            )
        )


#: One logger for the whole process. fmpy's native proxy, which formats the FMU's printf
#: message, keeps a single logger for every instance (the last one it was given): a logger per
#: instance sent every instance's records to the newest instance's log, and to a freed function
#: once that instance's callbacks were collected. This one finds the log by componentEnvironment.
_LOGGER = fmi2CallbackLoggerTYPE(_log)


def make_callbacks(sink: list[LogRecord]):
    """fmi2CallbackFunctions whose logger appends formatted messages to `sink`.

    Keep the returned object alive as long as the instance lives. (fmpy's simulate_fmu with a
    logger takes the native proxy over until the next call of this function.)"""
    key = next(_NEXT_SINK)
    _SINKS[key] = sink
    callbacks = fmi2CallbackFunctions()
    callbacks.logger = _LOGGER
    callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
    callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
    callbacks.componentEnvironment = key
    weakref.finalize(callbacks, _SINKS.pop, key, None)
    from fmpy.logging import addLoggerProxy

    addLoggerProxy(ctypes.byref(callbacks))
    return callbacks


class Instance:
    """An instantiated FMU with name-based access and preallocated typed value buffers."""

    def __init__(self, name: str, fmu_path: str | Path, logging_on: bool = False):
        self.name = name
        self.fmu_path = Path(fmu_path)
        self.unzip_dir, self.md = extracted(fmu_path)
        self.model_identifier = self.md.coSimulation.modelIdentifier
        self.role = self.model_identifier.split("_", 1)[0]
        self.variables = {v.name: v for v in self.md.modelVariables}
        self.log: list[LogRecord] = []
        self._callbacks = make_callbacks(self.log)
        self.fmu = FMU2Slave(
            guid=self.md.guid,
            unzipDirectory=str(self.unzip_dir),
            modelIdentifier=self.model_identifier,
            instanceName=name,
        )
        self._instantiated = False
        self.fmu.instantiate(callbacks=self._callbacks, loggingOn=logging_on)
        self._instantiated = True
        self.outputs = {
            t: [
                v for v in self.md.modelVariables if v.causality == "output" and access_type(v) == t
            ]
            for t in _C_TYPES
        }
        self._out_vr = {t: _vr_array(vs) for t, vs in self.outputs.items()}
        self._out_buf = {t: (_C_TYPES[t] * len(vs))() for t, vs in self.outputs.items()}
        self.output_values = {
            t: np.frombuffer(self._out_buf[t], dtype=_NP_TYPES[t])
            if vs
            else np.zeros(0, _NP_TYPES[t])
            for t, vs in self.outputs.items()
        }

    def variable(self, name: str):
        """The model variable called `name`, or a WiringError naming the FMU."""
        try:
            return self.variables[name]
        except KeyError:
            raise WiringError(
                f"{self.name} ({self.fmu_path.name}) has no variable '{name}'"
            ) from None

    def set_parameter(self, name: str, value) -> None:
        """Set a parameter (before initialization) by name, typed by the modelDescription.

        An enumeration parameter takes an item name or a code; a name needs the variable's
        declared type."""
        v = self.variable(name)
        if v.causality != "parameter":
            raise WiringError(f"{self.name}.{name} is a {v.causality}, not a parameter")
        kind = access_type(v)
        declared = v.declaredType
        if (declared is not None and declared.type == "Enumeration") or (
            isinstance(value, str) and kind == "Integer"
        ):
            value = enumerations.item_value(enumerations.of_variable(self.md, name), value)
        setter = {
            "Real": self.fmu.setReal,
            "Integer": self.fmu.setInteger,
            "Boolean": self.fmu.setBoolean,
            "String": self.fmu.setString,
        }[kind]
        cast = {"Real": float, "Integer": int, "Boolean": bool, "String": str}[kind]
        setter([v.valueReference], [cast(value)])

    def send(self, kind: str, vrs, n: int, buf) -> None:
        """fmi2Set<kind> of `n` values."""
        getattr(self.fmu, f"fmi2Set{kind}")(self.fmu.component, vrs, n, buf)

    def begin_initialization(self, start_time: float) -> None:
        """fmi2SetupExperiment: before the parameters."""
        self.fmu.setupExperiment(startTime=start_time)

    def enter_initialization(self) -> None:
        """fmi2EnterInitializationMode."""
        self.fmu.enterInitializationMode()

    def initialize(self, start_time: float, parameters: dict) -> None:
        """setupExperiment, parameters, enter and exit initialization mode."""
        self.fmu.setupExperiment(startTime=start_time)
        for name, value in parameters.items():
            self.set_parameter(name, value)
        self.fmu.enterInitializationMode()
        self.fmu.exitInitializationMode()

    def read_outputs(self) -> None:
        """Fetch every output into `output_values` (views of the ctypes buffers)."""
        for t, vs in self.outputs.items():
            if vs:
                getter = getattr(self.fmu, f"fmi2Get{t}")
                getter(self.fmu.component, self._out_vr[t], len(vs), self._out_buf[t])

    def get(self, name: str):
        """One variable's current value by name (slow path, for parameters and tests)."""
        v = self.variable(name)
        getter = {
            "Real": self.fmu.getReal,
            "Integer": self.fmu.getInteger,
            "Boolean": self.fmu.getBoolean,
            "String": self.fmu.getString,
        }[access_type(v)]
        return getter([v.valueReference])[0]

    def parameter_values(self) -> dict:
        """Every Real, Integer and Boolean parameter by name, read from the instance."""
        out = {}
        for t in ("Real", "Integer", "Boolean"):
            vs = [
                v
                for v in self.md.modelVariables
                if v.causality == "parameter" and access_type(v) == t
            ]
            if vs:
                getter = {
                    "Real": self.fmu.getReal,
                    "Integer": self.fmu.getInteger,
                    "Boolean": self.fmu.getBoolean,
                }[t]
                values = getter([v.valueReference for v in vs])
                out.update(zip([v.name for v in vs], values, strict=True))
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


#: FMI 3.0 structural parameters: set when the instance is made, not with the parameters.
STRUCTURAL_PARAMETERS = ("humans",)


def open_instance(name: str, fmu_path: str | Path, logging_on: bool, parameters: dict):
    """An FMI 2.0 `Instance` or, for an FMI 3.0 FMU, an `Instance3` with the same interface,
    its structural parameters (from `parameters`) set first."""
    unzip_dir, md = extracted(fmu_path)
    if not md.fmiVersion.startswith("3."):
        return Instance(name, fmu_path, logging_on)
    from .fmi3_instance import Instance3

    structural = {k: v for k, v in parameters.items() if k in STRUCTURAL_PARAMETERS}
    return Instance3(name, fmu_path, unzip_dir, md, logging_on, structural)


def _c_type(variable) -> str:
    """The FMI C type a variable is read and written with: an Enumeration is an Integer."""
    return "Integer" if variable.type == "Enumeration" else variable.type


def _vr_array(variables):
    return (ctypes.c_uint * len(variables))(*[v.valueReference for v in variables])


# ---------------------------------------------------------------- wiring


@dataclass
class _InputPlan:
    """The inputs of one component of one type, gathered from source output buffers."""

    type: str
    vr: object
    buf: object
    values: np.ndarray
    groups: list[tuple[np.ndarray, np.ndarray, np.ndarray]]

    def gather(self) -> None:
        """Copy the current source outputs into the input buffer."""
        for dst, src, idx in self.groups:
            self.values[dst] = src[idx]

    def send(self, inst: Instance) -> None:
        """Set the gathered values on the instance."""
        inst.send(self.type, self.vr, len(self.values), self.buf)


@dataclass
class CoSimResult:
    """Recorded run: `time` (s), `signals` keyed 'component.variable', safety-step time (ns)."""

    time: np.ndarray
    signals: dict[str, np.ndarray]
    safety_step_ns: np.ndarray
    roles: dict[str, str]
    parameters: dict[str, dict]
    parameter_values: dict[str, dict] = field(default_factory=dict)
    logs: list[LogRecord] = field(default_factory=list)
    #: fmpy model description of each component, by component name.
    model_descriptions: dict[str, object] = field(default_factory=dict)

    def enumeration(self, role: str, variable: str):
        """The IntEnum of the codes of `variable` of the component with `role` (declared type)."""
        return enumerations.of_variable(self.model_descriptions[self.roles[role]], variable)

    def parameter(self, role: str, name: str):
        """Value of parameter `name` of the component with `role`, as read after initialization."""
        return self.parameter_values[self.roles[role]][name]

    def role(self, role: str, variable: str) -> np.ndarray:
        """Signal `variable` of the component with role `role` (e.g. 'SafetyController', 'd')."""
        return self.signals[f"{self.roles[role]}.{variable}"]

    def has(self, role: str, variable: str) -> bool:
        """Whether the component with `role` recorded `variable`."""
        return role in self.roles and f"{self.roles[role]}.{variable}" in self.signals

    def write_csv(self, path: str | Path) -> None:
        """CSV: time, every recorded signal, safety_step_us; full double precision."""
        names = list(self.signals)
        cols = (
            [self.time]
            + [self.signals[n].astype(float) for n in names]
            + [self.safety_step_ns / 1e3]
        )
        data = np.column_stack(cols)
        header = ",".join(["time", *names, "safety_step_us"])
        np.savetxt(path, data, delimiter=",", header=header, comments="", fmt="%.17g")


class CoSimulation:
    """A system of FMU instances loaded from an SSP description, ready to run once."""

    def __init__(
        self,
        system: ssp.System,
        fmu_dir: str | Path,
        bypass: bool = False,
        parameters: dict[str, dict] | None = None,
        logging_on: bool = False,
    ):
        self.system = system
        self.bypass = bypass
        self.instances: dict[str, Instance] = {}
        self.parameters = {c.name: dict(c.parameters) for c in system.components}
        for comp, values in (parameters or {}).items():
            if comp not in self.parameters:
                raise WiringError(f"parameter override for unknown component '{comp}'")
            self.parameters[comp].update(values)
        try:
            for comp in system.components:
                self.instances[comp.name] = open_instance(
                    comp.name, Path(fmu_dir) / comp.source, logging_on, self.parameters[comp.name]
                )
            self.order = self._evaluation_order()
            self.roles = {}
            for inst in self.order:
                self.roles.setdefault(inst.role, inst.name)
            self._plans = self._wire()
        except BaseException:
            self.free()
            raise

    def _evaluation_order(self) -> list[Instance]:
        for inst in self.instances.values():
            if inst.role not in ROLE_ORDER:
                raise WiringError(
                    f"{inst.name}: unknown role '{inst.role}' (model {inst.model_identifier}); "
                    f"known: {ROLE_ORDER}"
                )
        roles = [i.role for i in self.instances.values() if i.role not in REPEATABLE_ROLES]
        if len(set(roles)) != len(roles):
            raise WiringError(
                f"one component per role expected (except {REPEATABLE_ROLES}), got {roles}"
            )
        return sorted(self.instances.values(), key=lambda i: ROLE_ORDER.index(i.role))

    def _connections(self) -> list[ssp.Connection]:
        conns = list(self.system.connections)
        if not self.bypass:
            return conns
        roles = {i.role: i.name for i in self.instances.values()}
        ctrl, base = roles.get("SafetyController"), roles.get("Baseline")
        if ctrl is None or base is None:
            raise WiringError("bypass needs a SafetyController and a Baseline component")
        out = []
        for c in conns:
            if (
                c.start_element == ctrl
                and c.start_connector.startswith("u[")
                and self.instances[c.end_element].role == "ArmPlant"
            ):
                c = ssp.Connection(
                    base, "u_ref" + c.start_connector[1:], c.end_element, c.end_connector
                )
            out.append(c)
        return out

    def _wire(self) -> dict[str, tuple[list[_InputPlan], list[_InputPlan]]]:
        """Per component: (plans fed by earlier components, plans fed by later ones)."""
        position = {inst.name: k for k, inst in enumerate(self.order)}
        feeds: dict[str, dict[str, tuple[Instance, object]]] = {name: {} for name in self.instances}
        problems = []
        for c in self._connections():
            src, dst = self.instances[c.start_element], self.instances[c.end_element]
            sv, dv = src.variables.get(c.start_connector), dst.variables.get(c.end_connector)
            if sv is None or dv is None:
                if sv is None:
                    problems.append(
                        f"{src.name} ({src.model_identifier}) has no variable '{c.start_connector}'"
                    )
                if dv is None:
                    problems.append(
                        f"{dst.name} ({dst.model_identifier}) has no variable '{c.end_connector}'"
                    )
                continue
            if sv.causality != "output" or dv.causality != "input":
                problems.append(
                    f"{src.name}.{sv.name} ({sv.causality}) -> {dst.name}.{dv.name} "
                    f"({dv.causality}): must be output -> input"
                )
            elif access_type(sv) != access_type(dv):
                problems.append(
                    f"{src.name}.{sv.name} ({sv.type}) -> {dst.name}.{dv.name} ({dv.type}): "
                    "types differ"
                )
            elif dv.name in feeds[dst.name]:
                problems.append(f"{dst.name}.{dv.name} is connected twice")
            else:
                feeds[dst.name][dv.name] = (src, sv)
        for inst in self.instances.values():
            for v in inst.variables.values():
                if v.causality == "input" and v.name not in feeds[inst.name]:
                    problems.append(f"{inst.name}.{v.name} is an input but not connected")
        if problems:
            raise WiringError("cannot wire the system:\n  " + "\n  ".join(problems))
        plans = {}
        for inst in self.instances.values():
            early, late = {}, {}
            for dname, (src, sv) in feeds[inst.name].items():
                bucket = early if position[src.name] < position[inst.name] else late
                kind = access_type(sv)
                src_index = [v.name for v in src.outputs[kind]].index(sv.name)
                bucket.setdefault(kind, []).append(
                    (inst.variables[dname], src.output_values[kind], src_index)
                )
            plans[inst.name] = (_make_plans(early), _make_plans(late))
        return plans

    def initialize(self, start_time: float = 0.0) -> None:
        """Set parameters and initialize every instance."""
        for inst in self.order:
            inst.initialize(start_time, self.parameters.get(inst.name, {}))

    def step_size(self) -> float:
        """Communication step: the safety controller's `dt`, else its default experiment step."""
        ctrl = self.roles.get("SafetyController")
        if ctrl is not None and "dt" in self.instances[ctrl].variables:
            return float(self.instances[ctrl].get("dt"))
        exp = self.order[0].md.defaultExperiment
        if exp is not None and exp.stepSize:
            return float(exp.stepSize)
        raise WiringError("no step size: no SafetyController dt and no default experiment step")

    def _recording(self, start_time: float, stop_time: float):
        """After initialization: keep the parameter values and allocate the output tables.

        Returns the step size, the number of steps, the zeroed tables by (instance, type) and
        the communication points."""
        self._parameter_values = {inst.name: inst.parameter_values() for inst in self.order}
        h = self.step_size()
        n_steps = int(round((stop_time - start_time) / h))
        tables = {
            (inst.name, t): np.zeros((n_steps + 1, len(vs)), _NP_TYPES[t])
            for inst in self.order
            for t, vs in inst.outputs.items()
            if vs
        }
        times = start_time + h * np.arange(n_steps + 1)
        return h, n_steps, tables, times

    def run(self, stop_time: float, start_time: float = 0.0, progress=None) -> CoSimResult:
        """Initialize, run to `stop_time` recording every output at every communication point."""
        self.initialize(start_time)
        h, n_steps, tables, times = self._recording(start_time, stop_time)
        safety_ns = np.zeros(n_steps + 1, dtype=np.int64)
        ctrl = self.roles.get("SafetyController")
        for step in range(n_steps + 1):
            t = float(times[step])
            for inst in self.order:
                early, _ = self._plans[inst.name]
                for plan in early:
                    plan.gather()
                t0 = time.perf_counter_ns()
                for plan in early:
                    plan.send(inst)
                inst.read_outputs()
                if inst.name == ctrl:
                    safety_ns[step] = time.perf_counter_ns() - t0
            for inst in self.order:
                for plan in self._plans[inst.name][1]:
                    plan.gather()
                    plan.send(inst)
            for (name, t_type), table in tables.items():
                table[step] = self.instances[name].output_values[t_type]
            if step < n_steps:
                for inst in self.order:
                    inst.fmu.doStep(t, h)
            if progress is not None:
                progress(step, n_steps)
        record = {}
        for inst in self.order:
            for t_type, vs in inst.outputs.items():
                for k, v in enumerate(vs):
                    record[f"{inst.name}.{v.name}"] = tables[(inst.name, t_type)][:, k]
        logs = [r for inst in self.order for r in inst.log]
        descriptions = {inst.name: inst.md for inst in self.order}
        return CoSimResult(
            times,
            record,
            safety_ns,
            dict(self.roles),
            self.parameters,
            self._parameter_values,
            logs,
            descriptions,
        )

    def run_jacobi(self, stop_time: float, start_time: float = 0.0) -> CoSimResult:
        """Like `run`, stepped as a Jacobi master, OSP libcosim's fixed-step algorithm, steps:
        in initialization mode, one round of input setting and output reading per component
        (enough to carry values along every feedthrough chain); then every step sets each input
        from the outputs read after the previous step, steps every component and reads every
        output. A feedthrough link thus takes one step. Outputs are recorded after
        initialization and after each step; the step time is not measured."""
        plans = [
            (inst, plan)
            for inst in self.order
            for plan in self._plans[inst.name][0] + self._plans[inst.name][1]
        ]

        def exchange(send: bool) -> None:
            if send:
                for inst, plan in plans:
                    plan.send(inst)
            for inst in self.order:
                inst.read_outputs()
            for _, plan in plans:
                plan.gather()

        for inst in self.order:
            inst.begin_initialization(start_time)
            for name, value in self.parameters.get(inst.name, {}).items():
                if name not in STRUCTURAL_PARAMETERS:
                    inst.set_parameter(name, value)
            inst.enter_initialization()
        for round_ in range(len(self.order)):
            exchange(send=round_ > 0)
        for inst, plan in plans:
            plan.send(inst)
        for inst in self.order:
            inst.fmu.exitInitializationMode()
        exchange(send=False)
        h, n_steps, tables, times = self._recording(start_time, stop_time)
        for step in range(n_steps + 1):
            if step > 0:
                for inst, plan in plans:
                    plan.send(inst)
                for inst in self.order:
                    inst.fmu.doStep(float(times[step - 1]), h)
                exchange(send=False)
            for (name, t_type), table in tables.items():
                table[step] = self.instances[name].output_values[t_type]
        record = {
            f"{inst.name}.{v.name}": tables[(inst.name, t)][:, k]
            for inst in self.order
            for t, vs in inst.outputs.items()
            for k, v in enumerate(vs)
        }
        logs = [r for inst in self.order for r in inst.log]
        return CoSimResult(
            times,
            record,
            np.zeros(n_steps + 1, np.int64),
            dict(self.roles),
            self.parameters,
            self._parameter_values,
            logs,
        )

    def free(self) -> None:
        """Free every instance (idempotent)."""
        for inst in self.instances.values():
            inst.free()


def _make_plans(by_type: dict) -> list[_InputPlan]:
    plans = []
    for t, items in by_type.items():
        buf = (_C_TYPES[t] * len(items))()
        groups: dict[int, tuple[np.ndarray, list, list]] = {}
        for i, (_, arr, k) in enumerate(items):
            groups.setdefault(id(arr), (arr, [], []))
            groups[id(arr)][1].append(i)
            groups[id(arr)][2].append(k)
        plans.append(
            _InputPlan(
                t,
                _vr_array([v for v, _, _ in items]),
                buf,
                np.frombuffer(buf, dtype=_NP_TYPES[t]),
                [(np.array(dst), arr, np.array(idx)) for arr, dst, idx in groups.values()],
            )
        )
    return plans


def simulate(
    ssd: str | Path,
    fmu_dir: str | Path,
    stop_time: float | None = None,
    bypass: bool = False,
    parameters: dict[str, dict] | None = None,
) -> CoSimResult:
    """Load the system of `ssd`, run it (default experiment stop time unless given), free it.
    An `.ssp` archive brings its own FMUs (`fmu_dir` is then ignored)."""
    if Path(ssd).suffix == ".ssp":
        from .ssp_archive import open_archive

        system, fmu_dir = open_archive(ssd)
    else:
        system = ssp.parse_ssd(ssd)
    stop = stop_time if stop_time is not None else system.stop_time
    if stop is None:
        raise ValueError(f"{ssd}: no stop time given and none in its DefaultExperiment")
    sim = CoSimulation(system, fmu_dir, bypass=bypass, parameters=parameters)
    try:
        return sim.run(stop, start_time=system.start_time)
    finally:
        sim.free()
