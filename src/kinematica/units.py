"""Physical quantities: parsing "3 in", "10.3 deg", "1500 rpm" into SI floats.

Everything inside kinematica is SI (m, kg, s, N, rad).  Files and the command
line may write any unit pint knows; a bare number is read in the file's
default unit for that kind of quantity (SI unless the file's ``units:``
section says otherwise).
"""

from __future__ import annotations

import functools
import math
import re

import pint

from .errors import KinematicaError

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


#: largest sane magnitude of each kind of quantity, SI (a file or option beyond it is a mistake;
#: 1e308 m would overflow the solvers and be misreported downstream)
MAX_MAGNITUDE = {
    "length": 1e9,
    "angle": 1e9,
    "time": 1e9,
    "mass": 1e12,
    "inertia": 1e18,
    "force": 1e12,
    "torque": 1e15,
    "velocity": 1e9,
    "acceleration": 1e12,
    "angular_velocity": 1e9,
    "angular_acceleration": 1e12,
    "stiffness": 1e15,
    "damping": 1e15,
    "rotational_damping": 1e15,
    "dimensionless": 1e12,
}

#: longest accepted quantity or unit text
MAX_TEXT = 200


class UnitError(KinematicaError, ValueError):
    """A quantity has the wrong form or dimension (bad input; also a ``ValueError``)."""


# pint evaluates the arithmetic in a quantity string itself ("9**9**9 m" would run for ever):
# a power's exponent must be a short literal number and powers must not be chained.
_POWER = re.compile(r"(\*\*|\^)\s*")
_SMALL_EXPONENT = re.compile(r"\(?\s*[+-]?\d{1,2}(\.\d{1,3})?(?![\d.])\s*\)?")
_ODD = re.compile(r"[^\w\s.+\-*/^()°µμΩ·']")


def _guard(text: str, what: str) -> None:
    if len(text) > MAX_TEXT:
        raise UnitError(f"{what} {text[:40]!r}... is too long ({len(text)} characters; at most {MAX_TEXT})")
    if "\x00" in text:
        raise UnitError(f"{what} {text!r} contains a NUL character")
    odd = _ODD.search(text)
    if odd:
        raise UnitError(f"{what} {text!r} contains {odd.group()!r}, which no quantity or unit has")
    for m in _POWER.finditer(text):
        rest = text[m.end() :]
        e = _SMALL_EXPONENT.match(rest)
        if e is None:
            raise UnitError(f"{what} {text!r}: a power needs a small literal exponent (like m**2 or s^-1)")
        if _POWER.match(rest[e.end() :].lstrip()):
            raise UnitError(f"{what} {text!r}: powers must not be chained")


def check_quantity_text(text: str, what: str = "the quantity") -> None:
    """Raise :class:`UnitError` unless *text* is safe to hand to pint (length, characters, powers)."""
    _guard(text, what)


def _unit_uncached(unit: str) -> pint.Unit:
    if not isinstance(unit, str):
        raise UnitError(f"a unit must be text, got {unit!r}")
    _guard(unit, "the unit")
    if not unit:
        return ureg.dimensionless
    try:
        return ureg.Unit(unit)
    except Exception as exc:  # noqa: BLE001 - pint raises many kinds (undefined, syntax, token, type)
        raise UnitError(f"unknown unit {unit!r}" + _why(exc)) from None


def _why(exc) -> str:
    if isinstance(exc, pint.errors.UndefinedUnitError):
        return ""
    text = str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__
    return f" ({text[:80]})"


@functools.lru_cache(maxsize=256)
def _unit(unit: str) -> pint.Unit:
    return _unit_uncached(unit)


def _dimension_of(kind: str):
    return _unit(SI_UNITS[kind]).dimensionality


def check_unit(unit: str, kind: str) -> None:
    """Raise :class:`UnitError` unless *unit* is a unit of *kind*."""
    u = _unit(unit)
    if u.dimensionality != _dimension_of(kind):
        raise UnitError(f"{unit!r} is not a unit of {kind.replace('_', ' ')} (SI: {SI_UNITS[kind] or '1'})")


@functools.lru_cache(maxsize=4096)
def _parse_string(text: str, kind: str, default_unit: str) -> float:
    label = kind.replace("_", " ")
    if not text:
        raise UnitError(f"expected a {label}, got an empty string")
    _guard(text, f"the {label}")
    try:
        q = ureg.Quantity(text)
    except Exception:  # noqa: BLE001 - pint raises many kinds of errors on bad text
        raise UnitError(
            f"cannot read {text!r} as a {label} (a number and a unit, like '3 {_EXAMPLE.get(kind, SI_UNITS[kind])}')"
        ) from None
    if not isinstance(q, pint.Quantity):
        try:
            q = ureg.Quantity(float(q), "")
        except (TypeError, ValueError, OverflowError):
            raise UnitError(f"cannot read {text!r} as a {label}") from None
    if not isinstance(q.magnitude, (int, float)) or isinstance(q.magnitude, bool):
        raise UnitError(f"cannot read {text!r} as a {label}: not a real number")
    if q.dimensionless and kind != "dimensionless" and str(q.units) in ("dimensionless", ""):
        # a bare number written as a string: use the default unit
        return to_si(float(q.magnitude), kind, default_unit)
    if q.dimensionality != _dimension_of(kind):
        raise UnitError(
            f"expected a {kind.replace('_', ' ')} (e.g. in {SI_UNITS[kind] or '1'}), "
            f"got {text!r} which is in {q.units:~}"
        )
    try:
        return float(q.to(SI_UNITS[kind]).magnitude)
    except Exception:  # noqa: BLE001 - complex or non-numeric magnitudes, offset units
        raise UnitError(f"cannot read {text!r} as a {label}") from None


_EXAMPLE = {"length": "in", "angle": "deg", "angular_velocity": "rpm", "time": "s", "mass": "kg"}


def _convert(value: float, src, dst, kind: str) -> float:
    try:
        out = float(ureg.Quantity(float(value), src).to(dst).magnitude)
    except pint.errors.DimensionalityError:
        raise UnitError(f"{src!s} is not a unit of {kind.replace('_', ' ')} (SI: {SI_UNITS[kind] or '1'})") from None
    except (OverflowError, ValueError, TypeError, ArithmeticError) as exc:
        raise UnitError(f"cannot convert {value!r} {src} to {dst}: {exc}") from None
    if not math.isfinite(out):
        raise UnitError(f"{value!r} {src} overflows when converted to {dst or 'SI'}")
    return out


def to_si(value: float, kind: str, unit: str | None = None) -> float:
    """Convert *value* given in *unit* (default: SI) to SI.

    Raises
    ------
    UnitError
        When *unit* is not a unit, or not a unit of *kind*.
    """
    if not unit or unit == SI_UNITS[kind]:
        return float(value)
    return _convert(value, _unit(unit), SI_UNITS[kind], kind)


def from_si(value: float, kind: str, unit: str | None = None) -> float:
    """Convert the SI *value* to *unit*."""
    if not unit or unit == SI_UNITS[kind]:
        return float(value)
    return _convert(value, SI_UNITS[kind], _unit(unit), kind)


def parse_quantity(value, kind: str, default_unit: str | None = None, *, bounded: bool = True) -> float:
    """Read a number or a string with units as an SI float.

    Parameters
    ----------
    value : float, int or str
        ``3``, ``"3 in"``, ``"10.3 deg"``, ``"1500 rpm"``.
    kind : str
        A key of :data:`SI_UNITS`, e.g. ``"length"``.
    default_unit : str, optional
        Unit of a bare number (SI when not given).
    bounded : bool
        Refuse values beyond :data:`MAX_MAGNITUDE` of *kind* (default; they are mistakes).

    Returns
    -------
    float
        The value in SI units.

    Raises
    ------
    UnitError
        When the text is not a quantity, has the wrong dimension, is not finite or (with
        *bounded*) is beyond the sane magnitude of its kind.
    """
    if kind not in SI_UNITS:
        raise KeyError(f"unknown kind of quantity {kind!r}; one of {', '.join(SI_UNITS)}")
    label = kind.replace("_", " ")
    if isinstance(value, bool):
        raise UnitError(f"expected a {label}, got {value!r}")
    if isinstance(value, int) and not isinstance(value, float) and abs(value) > 10**300:
        raise UnitError(f"expected a finite {label}, got a number of {len(str(abs(value)))} digits")
    if isinstance(value, (int, float)):
        if not math.isfinite(value):
            raise UnitError(f"expected a finite {label}, got {value!r}")
        out = to_si(value, kind, default_unit)
    elif isinstance(value, str):
        out = _parse_string(value.strip(), kind, default_unit or "")
    else:
        shown = repr(value)
        raise UnitError(
            f"expected a {label} (a number or a string like '3 in'), got "
            f"{shown if len(shown) < 60 else shown[:57] + '...'}"
        )
    if not math.isfinite(out):
        raise UnitError(f"expected a finite {label}, got {value!r}")
    if bounded and abs(out) > MAX_MAGNITUDE[kind]:
        raise UnitError(
            f"{value!r} is beyond the sane magnitude of a {label} (at most "
            f"{MAX_MAGNITUDE[kind]:g} {SI_UNITS[kind] or ''}".rstrip()
            + " in magnitude)"
        )
    return out


#: rate kinds for each base kind: value, first and second time derivative.
RATE_KINDS = {
    "angle": ("angle", "angular_velocity", "angular_acceleration"),
    "length": ("length", "velocity", "acceleration"),
}
