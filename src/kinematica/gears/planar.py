"""Geared mechanisms for the planar solver: a planetary train and a geared five-bar.

Builders in the manner of :mod:`kinematica.model.catalogue`: dimensions in,
a compiled :class:`~kinematica.model.Mechanism` out, with gear joints
(``type: gear``) that the general solver (``method="newton"``) solves as
rolling pitch circles on fixed or moving centres.  The same mechanisms are
in ``examples/gears/*.yaml``.
"""

from __future__ import annotations

import math

import numpy as np

from ..kinematics.geometry import circle_circle
from ..model.mechanism import Mechanism, compile_mechanism
from ..model.spec import MechanismSpec
from ..units import from_si, parse_quantity
from .errors import GearGeometryError, TrainError
from .trains import PlanetaryTrain


def _speed(x) -> float:
    return parse_quantity(x, "angular_velocity")


def _len(x) -> float:
    return parse_quantity(x, "length")


def _ang(x) -> float:
    """A bare number is radians (as everywhere in the Python API); degrees as ``"60 deg"``."""
    return parse_quantity(x, "angle")


def planetary_data(
    sun=32, planet=20, ring=72, *, module="2 mm", arm_speed="18 rpm", fixed="ring", n_planets=1, name="planetary train"
) -> dict:
    """The mechanism-file data (a dict, lengths in mm) of :func:`planetary_train`."""
    PlanetaryTrain(sun, planet, ring, n_planets=n_planets, module=_len(module)).check()
    m = _len(module) * 1e3  # mm
    rs, rp, rr = sun * m / 2, planet * m / 2, ring * m / 2
    a = rs + rp
    if fixed not in ("ring", "sun"):
        raise TrainError(name, f"fixed must be 'ring' or 'sun', got {fixed!r}")
    bodies = {"arm": None, "sun": None} if fixed == "ring" else {"arm": None, "ring": None}
    moving = "sun" if fixed == "ring" else "ring"
    joints = {
        "O_arm": {"type": "revolute", "links": ["ground", "arm"], "at": [0.0, 0.0]},
        f"O_{moving}": {"type": "revolute", "links": ["ground", moving], "at": [0.0, 0.0]},
    }
    sun_link = "sun" if fixed == "ring" else "ground"
    ring_link = "ground" if fixed == "ring" else "ring"
    for k in range(n_planets):
        ang = 2 * math.pi * k / n_planets
        c = [round(a * math.cos(ang), 12), round(a * math.sin(ang), 12)]
        pl = f"planet{k + 1}" if n_planets > 1 else "planet"
        bodies[pl] = {"line": [f"P{k + 1}" if n_planets > 1 else "P", f"mark_{pl}"]}
        joints[f"P{k + 1}" if n_planets > 1 else "P"] = {"type": "revolute", "links": ["arm", pl], "at": list(c)}
        joints[f"sun_{pl}"] = {
            "type": "gear",
            "links": [sun_link, pl],
            "centres": [[0.0, 0.0], list(c)],
            "radii": [rs, rp],
            "mesh": "external",
        }
        joints[f"{pl}_ring"] = {
            "type": "gear",
            "links": [pl, ring_link],
            "centres": [list(c), [0.0, 0.0]],
            "radii": [rp, rr],
            "mesh": "internal",
        }
    points = {
        f"mark_{pl}": {"body": pl, "at": [c[0] + rp * math.cos(ang), c[1] + rp * math.sin(ang)]}
        for pl, c, ang in [
            (
                f"planet{k + 1}" if n_planets > 1 else "planet",
                [a * math.cos(2 * math.pi * k / n_planets), a * math.sin(2 * math.pi * k / n_planets)],
                2 * math.pi * k / n_planets,
            )
            for k in range(n_planets)
        ]
    }
    points[f"mark_{moving}"] = {"body": moving, "at": [rs if moving == "sun" else rr, 0.0]}
    bodies[moving] = {"line": [f"O_{moving}", f"mark_{moving}"]}
    bodies["arm"] = {"line": ["O_arm", "P1" if n_planets > 1 else "P"]}
    w = _speed(arm_speed)
    return {
        "name": name,
        "description": f"planetary train: sun {sun}, planets {planet} (x{n_planets}), ring {ring}, "
        f"module {m:g} mm, {fixed} fixed, arm driven",
        "units": {"length": "mm", "angle": "deg"},
        "bodies": bodies,
        "joints": joints,
        "points": points,
        "drivers": {
            "arm": {
                "type": "angle",
                "joint": "O_arm",
                "motion": {
                    "type": "constant_speed",
                    "speed": arm_speed if isinstance(arm_speed, str) else f"{w!r} rad/s",
                },
            }
        },
        "analysis": {"method": "newton", "steps": 181},
    }


def planetary_train(sun=32, planet=20, ring=72, **kw) -> Mechanism:
    """A planetary train as a planar mechanism: the arm driven, ring (or sun) fixed.

    Parameters
    ----------
    sun, planet, ring : int
        Teeth.
    module : float or str
        m (or ``"2 mm"``).
    arm_speed : float or str
        rad/s (or ``"18 rpm"``).
    fixed : {"ring", "sun"}
    n_planets : int
        More than one planet makes the gear constraints redundant (the solver
        handles them by least squares).

    Returns
    -------
    Mechanism
        Bodies ``arm``, ``sun`` (or ``ring``), ``planet`` (``planet1``, ...);
        body angles are measured from the sketch.
    """
    return compile_mechanism(MechanismSpec.model_validate(planetary_data(sun, planet, ring, **kw)))


def geared_five_bar_data(
    *,
    ground="60 mm",
    r2="24 mm",
    link3="70 mm",
    link4="60 mm",
    crank2="20 mm",
    crank5="20 mm",
    theta2="60 deg",
    theta5="120 deg",
    speed="60 rpm",
    name="geared five-bar",
) -> dict:
    """Mechanism-file data of :func:`geared_five_bar` (written in mm and deg).

    Lengths are m (or strings such as ``"60 mm"``), angles rad (or ``"60 deg"``), the speed rad/s
    (or ``"60 rpm"``).
    """
    g, r2_, l3, l4, c2, c5 = map(_len, (ground, r2, link3, link4, crank2, crank5))
    if not 0 < r2_ < g:
        raise GearGeometryError(
            name, f"the pitch radius r2 must be between 0 and the ground length ({g:.6g} m), got {r2_:.6g} m"
        )
    mm = [from_si(v, "length", "mm") for v in (g, r2_, l3, l4, c2, c5)]
    ground, r2, link3, link4, crank2, crank5 = (float(f"{v:.15g}") for v in mm)
    r5 = ground - r2
    O2, O5 = (0.0, 0.0), (ground, 0.0)
    t2, t5 = _ang(theta2), _ang(theta5)
    A = (O2[0] + crank2 * math.cos(t2), O2[1] + crank2 * math.sin(t2))
    B = (O5[0] + crank5 * math.cos(t5), O5[1] + crank5 * math.sin(t5))
    P, _ = circle_circle(A, link3, B, link4, 1.0)  # C left of A -> B, as sketched
    if not np.all(np.isfinite(P)):
        raise GearGeometryError(
            name, "the five-bar cannot be assembled in the sketch position: links 3 and 4 do not reach"
        )
    C = (float(P[0]), float(P[1]))
    return {
        "name": name,
        "description": "five-bar linkage whose two cranks are geared together (one degree of freedom)",
        "units": {"length": "mm", "angle": "deg"},
        "bodies": {"crank2": None, "link3": None, "link4": None, "crank5": None},
        "joints": {
            "O2": {"type": "revolute", "links": ["ground", "crank2"], "at": list(O2)},
            "O5": {"type": "revolute", "links": ["ground", "crank5"], "at": list(O5)},
            "A": {"type": "revolute", "links": ["crank2", "link3"], "at": list(A)},
            "B": {"type": "revolute", "links": ["crank5", "link4"], "at": list(B)},
            "C": {"type": "revolute", "links": ["link3", "link4"], "at": list(C)},
            "G": {
                "type": "gear",
                "links": ["crank2", "crank5"],
                "centres": [[*O2], [*O5]],
                "radii": [r2, r5],
                "mesh": "external",
            },
        },
        "drivers": {
            "crank2": {
                "type": "angle",
                "joint": "O2",
                "motion": {
                    "type": "constant_speed",
                    "speed": speed if isinstance(speed, str) else f"{_speed(speed)!r} rad/s",
                },
            }
        },
        "analysis": {"method": "newton", "steps": 181},
    }


def geared_five_bar(**kw) -> Mechanism:
    """A geared five-bar: cranks O2A and O5B geared (pitch radii ``r2`` and ``ground − r2``), links AC, BC.

    Gruebler: 3·4 − 2·5 − 1 = 1 degree of freedom; ``ω5 = −(r2 / r5) ω2``.
    Keyword arguments as :func:`geared_five_bar_data` (m, rad, rad/s, or strings with units).
    """
    return compile_mechanism(MechanismSpec.model_validate(geared_five_bar_data(**kw)))
