"""Physical quantities: parsing "3 in", "10.3 deg", "1500 rpm" into SI floats.

Everything inside kinematica is SI (m, kg, s, N, rad).  Files and the command
line may write any unit pint knows; a bare number is read in the file's
default unit for that kind of quantity (SI unless the file's ``units:``
section says otherwise).
"""

from __future__ import annotations

import functools
import math

import pint

ureg = pint.UnitRegistry()
ureg.define("rpm_ = revolution / minute")  # keeps "rpm" working on old pint too

#: SI unit of each kind of quantity the model uses.
SI_UNITS = {
    "length": "m",
    "angle": "rad",
    "time": "s",
    "mass": "kg",
    "inertia": "kg*m**2",
    "force": "N",
    "torque": "N*m",
    "velocity": "m/s",
    "acceleration": "m/s**2",
    "angular_velocity": "rad/s",
    "angular_acceleration": "rad/s**2",
    "stiffness": "N/m",
    "damping": "N*s/m",
    "rotational_damping": "N*m*s",
    "dimensionless": "",
}


class UnitError(ValueError):
    """A quantity has the wrong form or dimension."""


@functools.lru_cache(maxsize=256)
def _unit(unit: str) -> pint.Unit:
    return ureg.Unit(unit) if unit else ureg.dimensionless


def _dimension_of(kind: str):
    return _unit(SI_UNITS[kind]).dimensionality


def check_unit(unit: str, kind: str) -> None:
    """Raise :class:`UnitError` unless *unit* is a unit of *kind*."""
    try:
        u = _unit(unit)
    except (pint.errors.UndefinedUnitError, pint.errors.DefinitionSyntaxError, AttributeError, TypeError) as exc:
        raise UnitError(f"unknown unit {unit!r}") from exc
    if u.dimensionality != _dimension_of(kind):
        raise UnitError(f"{unit!r} is not a unit of {kind.replace('_', ' ')} (SI: {SI_UNITS[kind] or '1'})")


@functools.lru_cache(maxsize=4096)
def _parse_string(text: str, kind: str, default_unit: str) -> float:
    try:
        q = ureg.Quantity(text)
    except Exception as exc:  # pint raises many kinds of errors on bad text
        raise UnitError(f"cannot read {text!r} as a {kind.replace('_', ' ')}") from exc
    if not isinstance(q, pint.Quantity):
        q = ureg.Quantity(float(q), "")
    if q.dimensionless and kind != "dimensionless" and str(q.units) in ("dimensionless", ""):
        # a bare number written as a string: use the default unit
        return to_si(float(q.magnitude), kind, default_unit)
    if q.dimensionality != _dimension_of(kind):
        raise UnitError(
            f"expected a {kind.replace('_', ' ')} (e.g. in {SI_UNITS[kind] or '1'}), "
            f"got {text!r} which is in {q.units:~}"
        )
    return float(q.to(SI_UNITS[kind]).magnitude)


def to_si(value: float, kind: str, unit: str | None = None) -> float:
    """Convert *value* given in *unit* (default: SI) to SI."""
    if not unit or unit == SI_UNITS[kind]:
        return float(value)
    return float(ureg.Quantity(float(value), _unit(unit)).to(SI_UNITS[kind]).magnitude)


def from_si(value: float, kind: str, unit: str | None = None) -> float:
    """Convert the SI *value* to *unit*."""
    if not unit or unit == SI_UNITS[kind]:
        return float(value)
    return float(ureg.Quantity(float(value), SI_UNITS[kind]).to(_unit(unit)).magnitude)


def parse_quantity(value, kind: str, default_unit: str | None = None) -> float:
    """Read a number or a string with units as an SI float.

    Parameters
    ----------
    value : float, int or str
        ``3``, ``"3 in"``, ``"10.3 deg"``, ``"1500 rpm"``.
    kind : str
        A key of :data:`SI_UNITS`, e.g. ``"length"``.
    default_unit : str, optional
        Unit of a bare number (SI when not given).

    Returns
    -------
    float
        The value in SI units.

    Raises
    ------
    UnitError
        When the text is not a quantity, or has the wrong dimension.
    """
    if isinstance(value, bool):
        raise UnitError(f"expected a {kind.replace('_', ' ')}, got {value!r}")
    if isinstance(value, (int, float)):
        out = to_si(value, kind, default_unit)
    elif isinstance(value, str):
        out = _parse_string(value.strip(), kind, default_unit or "")
    else:
        raise UnitError(f"expected a {kind.replace('_', ' ')} (a number or a string like '3 in'), got {value!r}")
    if not math.isfinite(out):
        raise UnitError(f"expected a finite {kind.replace('_', ' ')}, got {value!r}")
    return out


#: rate kinds for each base kind: value, first and second time derivative.
RATE_KINDS = {
    "angle": ("angle", "angular_velocity", "angular_acceleration"),
    "length": ("length", "velocity", "acceleration"),
}
