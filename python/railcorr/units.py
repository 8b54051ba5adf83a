"""Scenario values written with their unit — ``speed = "80 km/h"``, ``radius = "300 m"``,
``stiffness_vertical = "78 MN/m"`` — converted to the SI unit of their key (the schema's
``unit``) by pint, the maintained units library; a value of the wrong dimension is refused in
one line naming the key, the value, what it is and the unit the key needs. Plain numbers are
SI already and pass unchanged (bitwise: no conversion is applied to them)."""

from __future__ import annotations

import functools
from typing import Any

from railcorr.errors import ScenarioError

# the schema's words for units pint spells otherwise
_SPELLING = {"-": "dimensionless", "1": "dimensionless"}
# level units: a number of decibels (and dB per decade) is taken as it is written
_LEVELS = {"dB", "dB/decade"}


@functools.cache
def _registry():
    import pint

    return pint.UnitRegistry()


@functools.cache
def _numeric_fields() -> dict[tuple[str, str], str]:
    """(section, key) -> SI unit of every real-valued field of the schema (counts stay plain
    integers)."""
    from railcorr.scenario import schema

    return {
        (sec["key"], f["name"]): f["unit"]
        for sec in schema()
        for f in sec["fields"]
        if f["kind"] == "number"
    }


def to_si_value(section: str, key: str, value: str, unit: str) -> float:
    """The value of `section.key` written as `value` (a number with a unit, e.g. "80 km/h") in
    the key's SI `unit`."""
    where = f'{section}.{key} = "{value}"'
    if unit in _LEVELS:
        text = value.strip()
        if text.endswith(unit):
            text = text[: -len(unit)].strip()
        try:
            return float(text)
        except ValueError:
            raise ScenarioError(f"{where}: must be a number of {unit}") from None
    import pint

    ureg = _registry()
    try:
        q = ureg.Quantity(value)
    except pint.errors.UndefinedUnitError as e:
        names = ", ".join(f'"{n}"' for n in e.unit_names) or "it"
        raise ScenarioError(
            f'{where}: not a number with a unit ({names}: no such unit); e.g. "1.5 {unit}" or '
            f"a plain number in {unit}"
        ) from None
    except (pint.errors.DefinitionSyntaxError, ValueError, AttributeError, TypeError):
        raise ScenarioError(
            f'{where}: not a number with a unit; e.g. "1.5 {unit}" or a plain number in {unit}'
        ) from None
    target = ureg.Unit(_SPELLING.get(unit, unit).replace("^", "**"))
    try:
        return float(q.to(target).magnitude)
    except pint.errors.DimensionalityError:
        got = "a pure number" if q.dimensionless else f"of dimension {q.dimensionality}"
        need = "a pure number" if target.dimensionless else f"{ureg.get_dimensionality(target)}"
        raise ScenarioError(f"{where}: {got}, the key needs {need} (SI unit {unit})") from None


def to_si(data: dict[str, Any]) -> dict[str, Any]:
    """`data` (sections of key = value) with every numeric value written as a string with a
    unit converted to its key's SI unit; everything else as it was."""
    fields = _numeric_fields()
    out = {}
    for section, values in data.items():
        if not isinstance(values, dict):
            out[section] = values
            continue
        conv = {}
        for key, v in values.items():
            unit = fields.get((section, key))
            conv[key] = to_si_value(section, key, v, unit) if unit and isinstance(v, str) else v
        out[section] = conv
    return out
