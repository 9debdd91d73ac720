"""The FMUs' named codes, read from their model descriptions instead of copied as numbers.

The Rust code declares each code once (controller `status`, `criterion`, `velocity_source`,
`index_form`, the Human `scenario`) and writes it into `modelDescription.xml` as an FMI 2.0
`<SimpleType><Enumeration>` with named items. `enumeration(fmu, "Status")` turns such a type
into a Python `IntEnum` (`Status.no_feasible`, `Status(3).name`); `of_variable(fmu, "status")`
finds the type through the variable's `declaredType`. A missing type is an error that names
it, never a silent default.
"""

from __future__ import annotations

import functools
from enum import IntEnum
from pathlib import Path

from fmpy import read_model_description


class EnumerationError(LookupError):
    """The model description lacks the enumeration type, or the variable has none."""


def model_description(source):
    """The fmpy model description of `source`: a path of an FMU, of a modelDescription.xml, or
    an already read model description (returned as it is)."""
    if isinstance(source, (str, Path)):
        return _read_cached(str(Path(source).resolve()))
    return source


@functools.lru_cache(maxsize=64)
def _read_cached(path: str):
    return read_model_description(path)


_REPACKAGE = "an FMU packaged before the named codes were declared needs repackaging"


def _origin(md) -> str:
    return f"model {md.modelName!r}"


def enumeration(source, type_name: str) -> type[IntEnum]:
    """The `<Enumeration>` simple type `type_name` of `source` as an IntEnum of its items."""
    md = model_description(source)
    return _enumeration_of(md, type_name)


@functools.lru_cache(maxsize=256)
def _enumeration_of(md, type_name: str) -> type[IntEnum]:
    for simple_type in md.typeDefinitions:
        if simple_type.name == type_name:
            if simple_type.type != "Enumeration" or not simple_type.items:
                raise EnumerationError(
                    f"{_origin(md)}: type {type_name!r} is a {simple_type.type}, "
                    "not an Enumeration with items"
                )
            return IntEnum(type_name, [(item.name, int(item.value)) for item in simple_type.items])
    known = sorted(t.name for t in md.typeDefinitions if t.type == "Enumeration")
    raise EnumerationError(
        f"{_origin(md)} declares no Enumeration type {type_name!r} "
        f"(its Enumeration types: {known or 'none'}); {_REPACKAGE}"
    )


def of_variable(source, variable_name: str) -> type[IntEnum]:
    """The enumeration type the variable `variable_name` of `source` is declared with."""
    md = model_description(source)
    for variable in md.modelVariables:
        if variable.name == variable_name:
            declared = variable.declaredType
            if declared is None or declared.type != "Enumeration":
                raise EnumerationError(
                    f"{_origin(md)}: variable {variable_name!r} has no Enumeration declaredType, "
                    f"so its codes have no names; {_REPACKAGE}"
                )
            return _enumeration_of(md, declared.name)
    raise EnumerationError(f"{_origin(md)} has no variable {variable_name!r}")


def item_value(enum: type[IntEnum], value) -> int:
    """The code of `value` in `enum`: an item name or one of its values; anything else is an
    error listing the items."""
    if isinstance(value, str) and not value.lstrip("-").isdigit():
        try:
            return int(enum[value])
        except KeyError:
            pass
    else:
        try:
            return int(enum(int(value)))
        except ValueError:
            pass
    items = ", ".join(f"{m.name}={m.value}" for m in enum)
    raise EnumerationError(f"{value!r} is not an item of {enum.__name__} ({items})")
