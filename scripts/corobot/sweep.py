"""Parameter sweeps of the campaign: `--sweep NAME=V1,V2,...` (repeatable), expanded to the
full grid of configurations.

A name is a parameter of the case's SafetyController FMU (`dmin`, `gamma`, `k_d`, `eta`,
`criterion`, `dt`, ...) or, failing that, of its Human FMU. Values are checked against the
variable's type, bounds and enumeration items before any run starts; an unknown name or a bad
value is an error that says what is allowed.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

from . import cases, enumerations

#: Human parameters every campaign run sets itself.
CAMPAIGN_SET = ("scenario", "seed")


class SweepError(ValueError):
    """A sweep is malformed, names no parameter, or gives a value its parameter cannot take."""


@dataclass(frozen=True)
class SweepAxis:
    """One `--sweep NAME=V1,V2,...`: a parameter name and the values (as given) it takes."""

    name: str
    values: tuple[str, ...]


@dataclass(frozen=True)
class Configuration:
    """One point of the grid: a value (as given) per swept name, in sweep order."""

    values: tuple[tuple[str, str], ...] = ()

    @property
    def label(self) -> str:
        """ "gamma=0.1, dmin=0.2", or "default" for the campaign without sweeps."""
        return ", ".join(f"{n}={v}" for n, v in self.values) or "default"


def parse_axis(text: str) -> SweepAxis:
    """`NAME=V1,V2,...` as a SweepAxis (usable as an argparse type)."""
    name, sep, values = text.partition("=")
    name = name.strip()
    items = tuple(v.strip() for v in values.split(","))
    if not sep or not name or not values.strip() or "" in items:
        raise SweepError(f"--sweep {text!r}: expected NAME=V1,V2,... with non-empty values")
    if len(set(items)) != len(items):
        raise SweepError(f"--sweep {text!r}: a value is given twice")
    return SweepAxis(name, items)


def grid(axes: list[SweepAxis]) -> list[Configuration]:
    """Every combination of the axes' values (the first axis varies slowest)."""
    names = [a.name for a in axes]
    if len(set(names)) != len(names):
        raise SweepError(f"a parameter is swept twice: {names}")
    combos = itertools.product(*(a.values for a in axes))
    return [Configuration(tuple(zip(names, combo, strict=True))) for combo in combos]


def resolve(configuration: Configuration, controller_fmu, human_fmu) -> dict[str, dict]:
    """The configuration's parameter values by component (cases.CONTROLLER, cases.HUMAN), typed
    and checked against the two FMUs' model descriptions."""
    components = {
        cases.CONTROLLER: enumerations.model_description(controller_fmu),
        cases.HUMAN: enumerations.model_description(human_fmu),
    }
    out: dict[str, dict] = {name: {} for name in components}
    for name, text in configuration.values:
        component, variable = _find_parameter(components, name)
        if component == cases.HUMAN and name in CAMPAIGN_SET:
            raise SweepError(f"--sweep {name}: the campaign sets the Human's {name} itself")
        out[component][name] = parse_value(components[component], variable, text)
    return {component: values for component, values in out.items() if values}


def _find_parameter(components: dict, name: str):
    for component, md in components.items():
        for variable in md.modelVariables:
            if variable.name == name and variable.causality == "parameter":
                return component, variable
    listing = "; ".join(
        f"{md.modelName}: " + ", ".join(_sweepable(md)) for md in components.values()
    )
    raise SweepError(f"--sweep {name}: no such parameter (parameters: {listing})")


def _sweepable(md) -> list[str]:
    return [
        v.name
        for v in md.modelVariables
        if v.causality == "parameter" and "[" not in v.name and v.name not in CAMPAIGN_SET
    ]


def parse_value(md, variable, text: str):
    """`text` as a value of `variable`: Real, Integer, Boolean or an enumeration item (name or
    code), within the variable's min and max."""
    where = f"--sweep {variable.name}={text}"
    declared = variable.declaredType
    if variable.type == "Enumeration" or (declared is not None and declared.type == "Enumeration"):
        return _checked(enumerations.of_variable(md, variable.name), text, where)
    if variable.type == "Boolean":
        if text.lower() not in ("true", "false", "1", "0"):
            raise SweepError(f"{where}: a Boolean is true, false, 1 or 0")
        return text.lower() in ("true", "1")
    if variable.type == "Integer" and not text.lstrip("-").isdigit():
        # An item name for an Integer without a declared type: the error names the missing type.
        return _checked(enumerations.of_variable(md, variable.name), text, where)
    try:
        value = int(text) if variable.type == "Integer" else float(text)
    except ValueError:
        raise SweepError(f"{where}: not a {variable.type}") from None
    if not math.isfinite(value):
        raise SweepError(f"{where}: not finite")
    low, high = variable.min, variable.max
    if (low is not None and value < float(low)) or (high is not None and value > float(high)):
        raise SweepError(f"{where}: outside [{low}, {high}]")
    return value


def _checked(enum, text: str, where: str) -> int:
    try:
        return enumerations.item_value(enum, text)
    except enumerations.EnumerationError as e:
        raise SweepError(f"{where}: {e}") from None
