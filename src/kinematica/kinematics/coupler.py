"""Coupler curves: the path of any point of a mechanism over a sweep, its extreme points
and its range of travel."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from ..model.mechanism import Mechanism
from .results import NOT_ASSEMBLED, KinematicResult
from .sweep import solve_sweep


@dataclass(frozen=True)
class Extreme:
    """An extreme point of a path: time (s), input values, position (m)."""

    t: float
    inputs: tuple
    x: float
    y: float


@dataclass(frozen=True)
class CouplerCurve:
    """The path of one point over a sweep.

    Attributes
    ----------
    point : str
    t : ndarray, shape (n,)
        Times, s.
    xy : ndarray, shape (n, 2)
        Positions, m (NaN where the mechanism does not assemble).
    extremes : dict
        ``"x_min"``, ``"x_max"``, ``"y_min"``, ``"y_max"`` -> :class:`Extreme`, located exactly
        (where the point's velocity component vanishes) when they lie inside the sweep.
    width, height : float
        Range of travel in x and y, m.
    length : float
        Length of the sampled path, m.
    closed : bool
        The path returns to its start (the sweep covers a full cycle).
    result : KinematicResult
        The sweep it came from.
    """

    point: str
    t: np.ndarray
    xy: np.ndarray
    extremes: dict
    width: float
    height: float
    length: float
    closed: bool
    result: KinematicResult


def coupler_curve(
    mech: Mechanism,
    point: str,
    t=None,
    *,
    steps: int | None = None,
    assembly=None,
    method: str = "auto",
    refine: bool = True,
    result: KinematicResult | None = None,
) -> CouplerCurve:
    """Trace a named point over a sweep (default: one input revolution).

    Parameters
    ----------
    mech : Mechanism
    point : str
        A named point or joint.
    t : array_like, shape (n,), optional
        Times, s.
    refine : bool
        Locate each extreme exactly by root-finding on the velocity component.
    result : KinematicResult, optional
        A sweep already solved (then *t*, *steps* and *assembly* come from it).
    """
    if result is not None:
        res, assembly = result, dict(result.assembly)
    else:
        res = solve_sweep(mech, t, steps=steps, assembly=assembly, method=method)
    pos, vel, _ = res.point_state(point)
    ok = res.status < NOT_ASSEMBLED
    if not ok.any():
        raise ValueError(f"{mech.name!r} assembles at no sample of the sweep; no path to trace")
    extremes = {}
    for axis, name in ((0, "x"), (1, "y")):
        for kind, pick in (("min", np.nanargmin), ("max", np.nanargmax)):
            k = int(pick(np.where(ok, pos[:, axis], np.nan)))
            ext = _extreme_at(res, pos, k)
            if refine and 0 < k < len(res.t) - 1 and ok[k - 1] and ok[k + 1]:
                ext = _refine(mech, res, point, axis, k, assembly, method) or ext
            extremes[f"{name}_{kind}"] = ext
    good = pos[ok]
    seg = np.diff(good, axis=0)
    length = float(np.sum(np.hypot(seg[:, 0], seg[:, 1])))
    scale = max(float(np.ptp(good[:, 0])), float(np.ptp(good[:, 1])), 1e-300)
    closed = bool(ok[0] and ok[-1] and np.hypot(*(pos[-1] - pos[0])) < 1e-9 * scale)
    return CouplerCurve(
        point,
        res.t,
        pos,
        extremes,
        extremes["x_max"].x - extremes["x_min"].x,
        extremes["y_max"].y - extremes["y_min"].y,
        length,
        closed,
        res,
    )


def _extreme_at(res, pos, k):
    return Extreme(float(res.t[k]), tuple(float(v) for v in res.inputs[k]), float(pos[k, 0]), float(pos[k, 1]))


def _refine(mech, res, point, axis, k, assembly, method):
    def vcomp(tt):
        r = solve_sweep(mech, np.array([tt]), assembly=assembly, method=method)
        return r.point_state(point)[1][0, axis]

    a, b = res.t[k - 1], res.t[k + 1]
    try:
        fa, fb = vcomp(a), vcomp(b)
        if not (np.isfinite(fa) and np.isfinite(fb)) or fa * fb > 0:
            return None
        tt = brentq(vcomp, a, b, xtol=1e-14, rtol=4 * np.finfo(float).eps, maxiter=100)
    except (ValueError, RuntimeError):
        return None
    r = solve_sweep(mech, np.array([tt]), assembly=assembly, method=method)
    p, _, _ = r.point_state(point)
    return Extreme(float(tt), tuple(float(v) for v in r.inputs[0]), float(p[0, 0]), float(p[0, 1]))
