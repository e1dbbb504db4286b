"""Cam files: read with line numbers, validated, compiled to a :class:`CamDesign` (SI)."""

from __future__ import annotations

import math
import os
from dataclasses import dataclass
from pathlib import Path

import pint

from ..errors import Problem
from ..model.files import read_file_data, validate_and_compile
from ..units import MAX_MAGNITUDE, UnitError, check_quantity_text, check_unit, parse_quantity, ureg
from .errors import CamError, CamFileError
from .profile import Follower
from .program import MotionProgram, SegmentDef, motion_program
from .spec import CamFileSpec


@dataclass(frozen=True)
class CamDesign:
    """A compiled cam description (SI).

    Attributes
    ----------
    name : str
    program : MotionProgram
    follower : Follower
    speed : float
        Cam speed, rad/s.
    steps, positions : int
    export_points : int or None
    export_tolerance : float or None
        m.
    formats : tuple of str
    units : dict
        Units of the file, for reports.
    spec : CamFileSpec
    """

    name: str
    program: MotionProgram
    follower: Follower
    speed: float
    steps: int
    positions: int
    export_points: int | None
    export_tolerance: float | None
    formats: tuple
    units: dict
    spec: CamFileSpec


def _rate(value, kind_unit: str, order: int, default_unit: str, loc, problems):
    """A derivative per cam angle: (length or angle) / angle**order, to SI per rad."""
    si = "m" if kind_unit == "length" else "rad"
    try:
        if isinstance(value, str):
            check_quantity_text(value)
            q = ureg.Quantity(value)
            if not isinstance(q, pint.Quantity) or (q.dimensionless and str(q.units) in ("dimensionless", "")):
                q = ureg.Quantity(float(q.magnitude if isinstance(q, pint.Quantity) else q), default_unit)
        else:
            q = ureg.Quantity(float(value), default_unit)
        out = float(q.to(si).magnitude)
        if not math.isfinite(out) or abs(out) > MAX_MAGNITUDE["length"]:
            raise UnitError("not finite or not sane")
        return out
    except Exception:  # noqa: BLE001 - pint raises many kinds
        problems.append(
            Problem(loc, f"cannot read {value!r} as a {kind_unit} per cam angle{'' if order == 1 else f'**{order}'}")
        )
        return 0.0


def design_from_spec(spec: CamFileSpec, source: str | None = None) -> CamDesign:
    """Compile a validated cam spec; every problem at once in a :class:`CamError` (locations are field paths)."""
    problems: list[Problem] = []
    u = spec.units
    for kind in ("length", "angle", "time", "mass", "force"):  # the units section first, each at its field
        try:
            check_unit(getattr(u, kind), kind)
        except UnitError as exc:
            problems.append(Problem(("units", kind), str(exc)))
    if problems:
        raise CamError(problems, source)

    def q(value, kind, loc, unit, default=0.0):
        if value is None:
            return default
        try:
            return parse_quantity(value, kind, unit)
        except UnitError as exc:
            problems.append(Problem(loc, str(exc)))
            return default

    fs = spec.follower
    osc = fs.type.startswith("oscillating")
    skind, sunit = ("angle", u.angle) if osc else ("length", u.length)
    follower = Follower(
        type=fs.type,
        base_radius=q(fs.base_radius, "length", ("follower", "base_radius"), u.length),
        roller_radius=q(fs.roller_radius, "length", ("follower", "roller_radius"), u.length),
        offset=q(fs.offset, "length", ("follower", "offset"), u.length),
        pivot_distance=q(fs.pivot_distance, "length", ("follower", "pivot_distance"), u.length),
        arm_length=q(fs.arm_length, "length", ("follower", "arm_length"), u.length),
        face_offset=q(fs.face_offset, "length", ("follower", "face_offset"), u.length),
        rotation=fs.rotation,
    )
    problems += follower.validate()
    defs = []
    for k, s in enumerate(spec.segments):
        loc = ("segments", k)
        nm = s.name or f"segment {k + 1}"
        dur = q(s.duration, "angle", (*loc, "duration"), u.angle)
        if s.rise is not None and s.fall is not None:
            problems.append(Problem((*loc, "fall"), f"{nm!r}: give 'rise' or 'fall', not both"))
        rise = (
            q(s.rise, skind, (*loc, "rise"), sunit) if s.rise is not None else -q(s.fall, skind, (*loc, "fall"), sunit)
        )
        conds = []
        for key in ("start", "end"):
            c = getattr(s, key)
            if c is None:
                conds.append(None)
                continue
            if s.law != "polynomial":
                problems.append(
                    Problem((*loc, key), f"{nm!r}: boundary conditions apply to 'polynomial' segments only")
                )
            d = {}
            for order, name in enumerate(("s", "v", "a", "j")):
                val = getattr(c, name)
                if val is None:
                    continue
                if order == 0:
                    d[name] = q(val, skind, (*loc, key, name), sunit)
                else:
                    d[name] = _rate(val, skind, order, f"({sunit})/({u.angle})**{order}", (*loc, key, name), problems)
            conds.append(d)
        defs.append(SegmentDef(s.law, dur, rise, s.name or f"segment {k + 1}", conds[0], conds[1]))
    speed = q(spec.speed, "angular_velocity", ("speed",), f"({u.angle})/({u.time})", 1.0)
    if not speed > 0:
        problems.append(Problem(("speed",), f"the cam speed must be positive, got {speed:g} rad/s"))
    tol = q(spec.export.tolerance, "length", ("export", "tolerance"), u.length, None)
    if tol is not None and not tol > 0:
        problems.append(Problem(("export", "tolerance"), f"must be positive, got {tol:g} m"))
    program = None
    if not problems:
        try:
            program = motion_program(defs, kind=skind, name=spec.name)
        except CamError as exc:
            problems += exc.problems
    if problems:
        raise CamError(problems, source)
    return CamDesign(
        spec.name,
        program,
        follower,
        speed,
        spec.steps,
        spec.positions,
        spec.export.points,
        tol,
        tuple(spec.export.formats),
        u.model_dump(),
        spec,
    )


def design_from_data(data, source: str | None = None, lines=None) -> CamDesign:
    """Validate and compile plain data (a parsed cam file, or an inline cam of a mechanism file).

    Raises
    ------
    CamFileError
        Every problem, each with its field path and (with *lines*) its line.
    """
    return validate_and_compile(
        data,
        CamFileSpec,
        lambda spec: design_from_spec(spec, source),
        CamFileError,
        source,
        lines,
        compile_errors=(CamError,),
        what="a cam description",
    )


def load_cam(path: str | os.PathLike) -> CamDesign:
    """Read, validate and compile a cam file (YAML or JSON).

    Raises
    ------
    CamFileError
        Naming the file, line, field (and segment) of every problem.
    """
    data, lines = read_file_data(path, CamFileError)
    return design_from_data(data, str(path), lines)


def resolve_profile(profile, source: str | None = None) -> CamDesign:
    """A cam joint's ``profile``: a cam file path (relative to the mechanism file *source*) or inline data."""
    if isinstance(profile, dict):
        return design_from_data(profile, source)
    p = Path(profile)
    if not p.is_absolute() and source:
        p = Path(source).parent / p
    return load_cam(p)


def degrees(x: float) -> float:
    return math.degrees(x)
