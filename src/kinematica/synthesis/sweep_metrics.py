"""Design metrics of whole populations of four-bars and slider-cranks, vectorised over designs and crank angles.

Every function here takes the design parameters as arrays of shape ``(n,)`` (one entry per
design, SI units) and returns summary numbers of shape ``(n,)``.  Two kinds of metric:

* **exact** ones from the lengths alone — Grashof class, which pivots turn fully, the rocker's
  swing, the time ratio, the stroke of a slider-crank — by the formulas of
  :mod:`kinematica.kinematics.grashof` and :mod:`kinematica.kinematics.limits`, written for
  arrays;
* **cycle** ones sampled over a full crank turn of ``m`` crank angles
  ``theta2_k = ground_angle + 2 pi k / m`` — transmission-angle extremes, coupler-point travel
  and path length, peak output rates and, for designs with masses, peak input torque, joint
  forces, shaking force and moment (closed-form kinematics of :mod:`~kinematica.kinematics.closed_form`
  plus a closed-form Newton–Euler inverse dynamics, :func:`four_bar_inverse_dynamics`).

Cycle metrics have two engines that agree to round-off: ``"numpy"`` evaluates arrays of
shape ``(n, m)`` with :func:`kinematica.kinematics.closed_form.four_bar` (the reference) and
``"compiled"`` fuses the same closed form and the reductions over the crank angles in one
numba loop that never stores the ``(n, m)`` arrays (about 20x faster; the default).
With ``m`` even the samples include ``phi = 0`` and ``pi``, where a four-bar's transmission
angle takes its extremes, so those two metrics are exact for cranks that turn fully.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..kinematics import closed_form as cf
from ..kinematics.grashof import classify_four_bars

try:  # numba is a required dependency of kinematica; the NumPy engine is the reference
    import numba as _nb
except ImportError:  # pragma: no cover
    _nb = None

__all__ = [
    "Metric",
    "METRICS",
    "FOUR_BAR_COLUMNS",
    "four_bar_exact",
    "four_bar_cycle",
    "four_bar_inverse_dynamics",
    "slider_crank_exact",
    "slider_crank_cycle",
    "pareto_mask",
    "COMPILED",
]

COMPILED = _nb is not None
TWO_PI = 2.0 * math.pi


@dataclass(frozen=True)
class Metric:
    """A summary number a sweep can compute for each design.

    Attributes
    ----------
    name : str
    kind : str
        Unit kind of :data:`kinematica.units.SI_UNITS` (``"angle"``, ``"length"``, ``"torque"``,
        ``"force"``, ``"dimensionless"``, ...), or ``"bool"`` / ``"category"``.
    mechanisms : tuple of str
        The templates that provide it (``"four_bar"``, ``"slider_crank"``).
    description : str
    dynamic : bool
        Needs masses (a ``*_mass`` or ``linear_density`` in the template).
    coupler : bool
        Needs a coupler point (``coupler_distance``).
    """

    name: str
    kind: str
    mechanisms: tuple
    description: str
    dynamic: bool = False
    coupler: bool = False

    @property
    def unit(self) -> str:
        """SI unit of the stored values ("" for numbers without one)."""
        from ..units import SI_UNITS

        return SI_UNITS.get(self.kind, "")


_FB, _SC, _BOTH = ("four_bar",), ("slider_crank",), ("four_bar", "slider_crank")

#: every metric, by name
METRICS: dict[str, Metric] = {
    m.name: m
    for m in [
        Metric(
            "grashof",
            "category",
            _FB,
            "Barker's class code (GCRR, RRR1, SCCC, S2X, ...); 'invalid' when the loop cannot close",
        ),
        Metric(
            "linkage_kind",
            "category",
            _FB,
            "crank-rocker, double-crank, triple-rocker (longest: ground), ... as grashof.classify_four_bar",
        ),
        Metric("crank_turns_fully", "bool", _BOTH, "the crank can turn fully relative to the ground (exact)"),
        Metric("rocker_turns_fully", "bool", _FB, "the rocker can turn fully relative to the ground (exact)"),
        Metric(
            "rocker_swing", "angle", _FB, "rocker swing between its dead centres (exact; NaN unless a crank-rocker)"
        ),
        Metric(
            "time_ratio",
            "dimensionless",
            _BOTH,
            "quick-return time ratio >= 1 at constant crank speed (exact; NaN "
            "unless a crank-rocker / the crank turns fully)",
        ),
        Metric("imbalance_angle", "angle", _BOTH, "|crank travel between the dead centres - pi| (exact)"),
        Metric("stroke", "length", _SC, "slider stroke between the dead centres (exact)"),
        Metric("assembled_fraction", "dimensionless", _BOTH, "fraction of the sampled crank angles that assemble"),
        Metric("transmission_min", "angle", _BOTH, "smallest transmission angle over the sampled cycle"),
        Metric("transmission_max", "angle", _BOTH, "largest transmission angle over the sampled cycle"),
        Metric("coupler_travel_x", "length", _FB, "x range of the coupler point over the sampled cycle", coupler=True),
        Metric("coupler_travel_y", "length", _FB, "y range of the coupler point over the sampled cycle", coupler=True),
        Metric(
            "coupler_path_length",
            "length",
            _FB,
            "length of the sampled coupler curve (polygon through the samples)",
            coupler=True,
        ),
        Metric("peak_rocker_velocity", "angular_velocity", _FB, "max |omega4| over the sampled cycle"),
        Metric("peak_rocker_acceleration", "angular_acceleration", _FB, "max |alpha4| over the sampled cycle"),
        Metric("peak_slider_velocity", "velocity", _SC, "max |xdot| over the sampled cycle"),
        Metric("peak_slider_acceleration", "acceleration", _SC, "max |xddot| over the sampled cycle"),
        Metric("peak_input_torque", "torque", _FB, "max |driving torque on the crank| over the cycle", dynamic=True),
        Metric("peak_joint_force", "force", _FB, "max joint force over O2, A, B, O4 and the cycle", dynamic=True),
        Metric("peak_force_O2", "force", _FB, "max |force in the crank pivot O2|", dynamic=True),
        Metric("peak_force_A", "force", _FB, "max |force in the crank pin A|", dynamic=True),
        Metric("peak_force_B", "force", _FB, "max |force in the coupler-rocker pin B|", dynamic=True),
        Metric("peak_force_O4", "force", _FB, "max |force in the rocker pivot O4|", dynamic=True),
        Metric("peak_shaking_force", "force", _FB, "max |net force of the linkage on the frame|", dynamic=True),
        Metric(
            "peak_shaking_moment",
            "torque",
            _FB,
            "max |moment on the frame about O2| (driver reaction included)",
            dynamic=True,
        ),
    ]
}

#: the columns the cycle evaluator of the four-bar fills (in this order)
FOUR_BAR_COLUMNS = (
    "assembled_fraction",
    "transmission_min",
    "transmission_max",
    "coupler_travel_x",
    "coupler_travel_y",
    "coupler_path_length",
    "peak_rocker_velocity",
    "peak_rocker_acceleration",
    "peak_input_torque",
    "peak_force_O2",
    "peak_force_A",
    "peak_force_B",
    "peak_force_O4",
    "peak_shaking_force",
    "peak_shaking_moment",
)

#: the per-design input columns of the four-bar evaluators, SI
FOUR_BAR_INPUTS = (
    "ground",
    "crank",
    "coupler",
    "rocker",
    "ground_angle",
    "coupler_distance",
    "coupler_angle",
    "speed",
    "crank_mass",
    "coupler_mass",
    "rocker_mass",
    "crank_inertia",
    "coupler_inertia",
    "rocker_inertia",
    "gravity",
)


# ============================================================================ exact metrics


def four_bar_exact(ground, crank, coupler, rocker, *, branch="open", rtol=1e-12):
    """Grashof class, full-turn pivots, rocker swing and time ratio of many four-bars, exactly.

    The array form of :func:`kinematica.kinematics.grashof.classify_four_bar` and
    :func:`kinematica.kinematics.limits.four_bar_limit_positions` (same tolerances, same names).

    Parameters
    ----------
    ground, crank, coupler, rocker : array_like, shape (n,)
        Link lengths |O2O4|, |O2A|, |AB|, |O4B|, m.
    branch : {"open", "crossed"}
    rtol : float
        Relative tolerance of the change point, as in ``classify_four_bar``.

    Returns
    -------
    dict of ndarray, shape (n,)
        ``valid`` (bool: the loop can close), ``grashof`` and ``linkage_kind`` (str, object arrays),
        ``crank_turns_fully``, ``rocker_turns_fully`` (bool), ``rocker_swing`` (rad),
        ``time_ratio`` (1), ``imbalance_angle`` (rad); NaN where not a crank-rocker.
    """
    g, a, b, c = (np.asarray(v, dtype=float) for v in np.broadcast_arrays(ground, crank, coupler, rocker))
    cls = classify_four_bars(g, a, b, c, rtol=rtol)  # the one Grashof classification (kinematics.grashof)
    valid, code, kind = cls["valid"], cls["barker"], cls["kind"]
    in_full, out_full = cls["crank_turns_fully"], cls["rocker_turns_fully"]
    cr = in_full & ~out_full
    sgn = 1.0 if branch == "open" else -1.0
    with np.errstate(invalid="ignore", divide="ignore"):
        betas, rockers = [], []
        for r in (a + b, b - a):
            cosv = (g * g + r * r - c * c) / (2 * g * r)
            beta = sgn * np.arccos(np.clip(cosv, -1.0, 1.0))  # angle of O2 -> B from O2 -> O4
            rockers.append(np.arctan2(r * np.sin(beta), r * np.cos(beta) - g))
            betas.append(beta)
        swing = np.abs(cf._wrap_any(rockers[0] - rockers[1]))
        travel = np.mod(betas[1] + math.pi - betas[0], TWO_PI)
        slow, fast = np.maximum(travel, TWO_PI - travel), np.minimum(travel, TWO_PI - travel)
        ratio = slow / fast
        imb = np.abs(travel - math.pi)
    nan = np.nan
    return {
        "valid": valid,
        "grashof": code,
        "linkage_kind": kind,
        "crank_turns_fully": in_full,
        "rocker_turns_fully": out_full,
        "rocker_swing": np.where(cr, swing, nan),
        "time_ratio": np.where(cr, ratio, nan),
        "imbalance_angle": np.where(cr, imb, nan),
    }


def slider_crank_exact(crank, rod, offset, *, branch="right"):
    """Full-turn condition, stroke, time ratio of many offset slider-cranks, exactly.

    The array form of :func:`kinematica.kinematics.limits.slider_crank_limit_positions`.

    Parameters
    ----------
    crank, rod, offset : array_like, shape (n,)
        |O2A|, |AB| and the height of the slider line above O2, m.
    branch : {"right", "left"}

    Returns
    -------
    dict of ndarray, shape (n,)
        ``valid``, ``crank_turns_fully`` (bool), ``stroke`` (m), ``time_ratio`` (1),
        ``imbalance_angle`` (rad); NaN where the crank cannot turn fully.
    """
    a, b, e = (np.asarray(v, dtype=float) for v in np.broadcast_arrays(crank, rod, offset))
    valid = (a > 0) & (b > 0) & np.isfinite(a + b + e)
    full = valid & (b >= a + np.abs(e))
    with np.errstate(invalid="ignore", divide="ignore"):
        angs, xs = [], []
        for r in (b + a, b - a):
            ang = np.arcsin(e / r)
            x = np.sqrt(r * r - e * e)
            if branch == "left":
                ang, x = math.pi - ang, -x
            angs.append(ang)
            xs.append(x)
        cr0 = np.mod(angs[0], TWO_PI)
        cr1 = np.mod(angs[1] + math.pi, TWO_PI)
        travel = np.mod(cr1 - cr0, TWO_PI)
        ratio = np.maximum(travel, TWO_PI - travel) / np.minimum(travel, TWO_PI - travel)
        stroke = np.abs(xs[0] - xs[1])
    nan = np.nan
    return {
        "valid": valid,
        "crank_turns_fully": full,
        "stroke": np.where(full, stroke, nan),
        "time_ratio": np.where(full, ratio, nan),
        "imbalance_angle": np.where(full, np.abs(travel - math.pi), nan),
    }


# ============================================================================ inverse dynamics


def four_bar_inverse_dynamics(sol, ground, crank, coupler, rocker, ground_angle, omega2, masses, inertias, gravity=0.0):
    """Joint forces, driving torque and shaking force of four-bars at constant crank speed.

    Newton–Euler for the three moving links, solved in closed form (no matrix): the coupler's
    moment about A and the rocker's about O4 give the pin force at B (a 2x2 system whose
    determinant ``b c sin(theta4 - theta3)`` vanishes at a toggle), then the force balances give
    A, O4 and O2, and the crank's moment about O2 the torque.  Each link's centre of mass is the
    midpoint of its two pins; gravity acts along -y.  The crank's angular acceleration is zero.

    Parameters
    ----------
    sol : FourBarSolution
        From :func:`kinematica.kinematics.closed_form.four_bar` with ``alpha2 = 0``; its arrays
        have the broadcast shape ``(...)`` of the inputs.
    ground, crank, coupler, rocker, ground_angle : array_like, broadcastable to (...)
        d, a, b, c (m) and the angle of O2->O4 (rad).
    omega2 : array_like
        Crank speed, rad/s.
    masses, inertias : tuple of 3 array_like
        Masses (kg) of crank, coupler, rocker and their moments of inertia about their centres
        of mass (kg m²).
    gravity : float
        Gravitational acceleration along -y, m/s².

    Returns
    -------
    dict of ndarray, shape (...) or (..., 2)
        ``torque`` (N m, on the crank from the drive), ``F_O2``, ``F_A``, ``F_B``, ``F_O4`` (N, shape
        (..., 2): ground on crank, crank on coupler, rocker on coupler, ground on rocker),
        ``shaking_force`` (N, (..., 2): on the frame), ``shaking_moment`` (N m, on the frame about O2).
    """
    d, a, b, c, gam, w2 = (np.asarray(v, dtype=float) for v in (ground, crank, coupler, rocker, ground_angle, omega2))
    m2, m3, m4 = (np.asarray(v, dtype=float) for v in masses)
    I3, I4 = (np.asarray(v, dtype=float) for v in inertias[1:])
    gx, gy = 0.0, -float(gravity)
    A, B = sol.A, sol.B
    Ax, Ay, Bx, By = A[..., 0], A[..., 1], B[..., 0], B[..., 1]
    c3, s3 = np.cos(sol.theta3), np.sin(sol.theta3)
    c4, s4 = np.cos(sol.theta4), np.sin(sol.theta4)
    w3, w4, al3, al4 = sol.omega3, sol.omega4, sol.alpha3, sol.alpha4
    aAx, aAy = -w2 * w2 * Ax, -w2 * w2 * Ay
    aBx, aBy = c * (-al4 * s4 - w4 * w4 * c4), c * (al4 * c4 - w4 * w4 * s4)
    g3x, g3y = 0.5 * (aAx + aBx) - gx, 0.5 * (aAy + aBy) - gy
    M3 = I3 * al3 + 0.5 * b * m3 * (c3 * g3y - s3 * g3x)
    M4 = 0.5 * c * m4 * (c4 * gy - s4 * gx) - (I4 + 0.25 * m4 * c * c) * al4
    ux, uy, wx, wy = b * c3, b * s3, c * c4, c * s4
    with np.errstate(invalid="ignore", divide="ignore"):
        D = ux * wy - uy * wx
        FBx, FBy = (M3 * wx - ux * M4) / D, (wy * M3 - uy * M4) / D
    FAx, FAy = m3 * g3x - FBx, m3 * g3y - FBy
    F4x, F4y = m4 * (0.5 * aBx - gx) + FBx, m4 * (0.5 * aBy - gy) + FBy
    F2x, F2y = m2 * (0.5 * aAx - gx) + FAx, m2 * (0.5 * aAy - gy) + FAy
    T = (Ax * FAy - Ay * FAx) - 0.5 * m2 * (Ax * gy - Ay * gx)
    O4x, O4y = d * np.cos(gam), d * np.sin(gam)
    Sx, Sy = -(F2x + F4x), -(F2y + F4y)
    Ms = -T - (O4x * F4y - O4y * F4x)
    v = cf._vec
    return {
        "torque": T,
        "F_O2": v(F2x, F2y),
        "F_A": v(FAx, FAy),
        "F_B": v(FBx, FBy),
        "F_O4": v(F4x, F4y),
        "shaking_force": v(Sx, Sy),
        "shaking_moment": Ms,
    }


# ============================================================================ cycle metrics


def _crank_phases(m):
    k = np.arange(m)
    phi = TWO_PI * k / m
    return phi, np.cos(phi), np.sin(phi)


def _four_bar_inputs(p):
    """The evaluator's input columns (n, 15) from a dict of arrays / scalars (SI)."""
    n = max(np.size(v) for v in p.values())
    cols = [np.broadcast_to(np.asarray(p[k], dtype=float), (n,)) for k in FOUR_BAR_INPUTS]
    return np.ascontiguousarray(np.stack(cols, axis=1))


def four_bar_cycle(params, n_angles=72, *, branch="open", dynamics=True, engine="auto"):
    """Cycle metrics of many four-bars over a full turn of the crank.

    Parameters
    ----------
    params : dict
        Arrays of shape (n,) (or scalars) for every name of :data:`FOUR_BAR_INPUTS`, SI: lengths
        (m), angles (rad), ``speed`` (rad/s), masses (kg), inertias about the centres of mass
        (kg m²), ``gravity`` (m/s², along -y).  ``coupler_distance`` 0 puts the coupler point at A.
    n_angles : int
        Crank angles per cycle, ``theta2_k = ground_angle + 2 pi k / n_angles``.
    branch : {"open", "crossed"}
    dynamics : bool
        Compute the force metrics (NaN otherwise).
    engine : {"auto", "compiled", "numpy", "dyads"}
        "numpy": arrays of shape (n, n_angles) through :func:`~kinematica.kinematics.closed_form.four_bar`
        (the reference); "compiled": the fused numba loop; "dyads": the one kinematic engine -- the
        catalogue four-bar batched over the designs (:mod:`kinematica.kinematics.designs`), solved by
        the compiled dyad kernel, then a compiled pass for the forces and reductions (same numbers,
        about 5x slower than "compiled" for now); "auto": compiled when numba is there.

    Returns
    -------
    dict of ndarray, shape (n,)
        The metrics of :data:`FOUR_BAR_COLUMNS` (SI); NaN where no sampled angle assembles.
    """
    if engine not in ("auto", "compiled", "numpy", "dyads"):
        raise ValueError(f"engine must be 'auto', 'compiled', 'numpy' or 'dyads', got {engine!r}")
    P = _four_bar_inputs(params)
    sigma = cf._FB_SIGN[branch]
    _, cph, sph = _crank_phases(int(n_angles))
    if engine == "dyads":
        R = np.empty((P.shape[0], 19))
        for s in range(0, P.shape[0], _DYAD_CHUNK):  # (designs, angles) poses of a bounded size
            R[s : s + _DYAD_CHUNK] = _fb_cycle_engine(P[s : s + _DYAD_CHUNK], int(n_angles), branch, dynamics)
    elif engine != "numpy" and COMPILED:
        R = np.empty((P.shape[0], 19))
        _fb_cycle_kernel(P, cph, sph, sigma, bool(dynamics), R)
    else:
        R = _fb_cycle_numpy(P, int(n_angles), branch, dynamics)
    return _fb_reduce(R, int(n_angles))


def _fb_reduce(R, m):
    """Final per-design numbers from the kernel's raw reductions R (n, 19)."""
    cnt = R[:, 0]
    none = cnt == 0
    with np.errstate(invalid="ignore"):
        out = {
            "assembled_fraction": cnt / m,
            "transmission_min": np.arctan2(R[:, 2], R[:, 1]),  # at the largest cos: |X|, dot
            "transmission_max": np.arctan2(R[:, 4], R[:, 3]),
            "coupler_travel_x": R[:, 6] - R[:, 5],
            "coupler_travel_y": R[:, 8] - R[:, 7],
            "coupler_path_length": R[:, 9],
            "peak_rocker_velocity": R[:, 10],
            "peak_rocker_acceleration": R[:, 11],
            "peak_input_torque": R[:, 12],
            "peak_force_O2": R[:, 13],
            "peak_force_A": R[:, 14],
            "peak_force_B": R[:, 15],
            "peak_force_O4": R[:, 16],
            "peak_shaking_force": R[:, 17],
            "peak_shaking_moment": R[:, 18],
        }
    for k, v in out.items():
        if k != "assembled_fraction":
            v[none] = np.nan
    return out


#: designs per call of the dyad engine in four_bar_cycle(engine="dyads")
_DYAD_CHUNK = 4096
_NOMINAL: dict = {}


def _four_bar_dyads(col, th2, branch):
    """Four-bars (n designs) at crank angles th2 (n, m) through the one kinematic engine: the catalogue
    four-bar batched over the designs (:func:`kinematica.kinematics.designs.with_designs`), each sketched
    at its sampled angle farthest from a limit, solved by :func:`kinematica.kinematics.sweep.solve_positions`.

    Returns (batch, result, assembles somewhere (n,), O4 (n, 2))."""
    from ..kinematics.designs import with_designs
    from ..kinematics.sweep import solve_positions
    from ..model import catalogue

    if branch not in _NOMINAL:
        _NOMINAL[branch] = catalogue.four_bar(3.0, 1.0, 3.5, 2.5, coupler_point=(1.0, 0.3), branch=branch)
    mech = _NOMINAL[branch]
    n = th2.shape[0]
    d, a, b, c = (np.broadcast_to(col[k], (n, 1))[:, 0] for k in ("ground", "crank", "coupler", "rocker"))
    gam, cpd, cpa, w2 = (
        np.broadcast_to(col[k], (n, 1))[:, 0] for k in ("ground_angle", "coupler_distance", "coupler_angle", "speed")
    )
    O4 = np.stack([d * np.cos(gam), d * np.sin(gam)], axis=-1)
    # each design sketched at the sampled crank angle farthest from its limits
    Ak = a[:, None, None] * np.stack([np.cos(th2), np.sin(th2)], axis=-1)
    dist = np.hypot(*np.moveaxis(O4[:, None, :] - Ak, -1, 0))
    margin = np.minimum(dist - np.abs(b - c)[:, None], (b + c)[:, None] - dist)
    ks = np.argmax(margin, axis=1)
    rows = np.arange(n)
    can = margin[rows, ks] > 0
    A = Ak[rows, ks]
    u = O4 - A
    L = np.hypot(u[:, 0], u[:, 1])
    with np.errstate(invalid="ignore", divide="ignore"):
        u = u / L[:, None]
        x = (b * b - c * c + L * L) / (2 * L)
        h = np.sqrt(np.maximum(b * b - x * x, 0.0)) * (1.0 if branch == "open" else -1.0)  # open: left of A->O4
    B = A + x[:, None] * u + h[:, None] * np.stack([-u[:, 1], u[:, 0]], axis=-1)
    th3 = np.arctan2(B[:, 1] - A[:, 1], B[:, 0] - A[:, 0])
    C = A + cpd[:, None] * np.stack([np.cos(th3 + cpa), np.sin(th3 + cpa)], axis=-1)
    # designs that assemble nowhere: any valid geometry in their place, their samples NaN afterwards
    ref = {
        k: np.asarray(mech.point(k).at if k != "O4" else next(j.at for j in mech.joints if j.name == "O4"))
        for k in ("A", "B", "C", "O4")
    }
    geo = {"A": A, "B": B, "C": C, "O4": O4}
    for k, v in geo.items():
        v[~can] = ref[k]
    batch = with_designs(mech, **geo)
    res = solve_positions(batch, th2, rates=w2[:, None], rates2=0.0)
    return batch, res, can, O4


def _fb_cycle_engine(P, m, branch, dynamics):
    """R (n, 19) from the one kinematic engine (the four-bar batched over the designs, solved by the
    compiled dyad kernel) and a compiled pass over its poses: the coupler's pins and point, the
    Newton-Euler forces and the reductions over the crank angles (no (n, m) temporaries)."""
    col = {k: P[:, i][:, None] for i, k in enumerate(FOUR_BAR_INPUTS)}
    phi, _, _ = _crank_phases(m)
    th2 = col["ground_angle"] + phi[None, :]
    batch, res, can, O4 = _four_bar_dyads(col, th2, branch)
    o = batch.origins[batch.mechanism.body_index("coupler")]
    loc = np.empty((P.shape[0], 3, 2))  # A, B, C in the coupler's body coordinates, per design
    for j, k in enumerate(("A", "B", "C")):
        loc[:, j, 0] = batch.locations[k][:, 0] - o.real
        loc[:, j, 1] = batch.locations[k][:, 1] - o.imag
    n = P.shape[0]
    R = np.empty((n, 19))
    q, qd, qdd = (np.ascontiguousarray(a.reshape(n * m, -1)) for a in (res.q, res.qd, res.qdd))
    _fb_engine_reduce(q, qd, qdd, loc, np.ascontiguousarray(O4), P, can, m, bool(dynamics), R)
    return R


def _fb_cycle_numpy(P, m, branch, dynamics):
    """The reference: closed_form.four_bar on (n, m) arrays, then reductions over axis 1 -> R (n, 19)."""
    col = {k: P[:, i][:, None] for i, k in enumerate(FOUR_BAR_INPUTS)}
    phi, _, _ = _crank_phases(m)
    th2 = col["ground_angle"] + phi[None, :]
    sol = cf.four_bar(
        col["ground"],
        col["crank"],
        col["coupler"],
        col["rocker"],
        th2,
        col["speed"],
        0.0,
        branch=branch,
        ground_angle=col["ground_angle"],
        coupler_point=(col["coupler_distance"], col["coupler_angle"]),
        engine="numpy",
    )
    ok = np.isfinite(sol.theta4)
    n = P.shape[0]
    R = np.full((n, 19), np.nan)
    R[:, 0] = ok.sum(axis=1)
    dot = np.cos(sol.theta4 - sol.theta3)
    ax = np.abs(np.sin(sol.theta4 - sol.theta3))
    with np.errstate(invalid="ignore"):
        any_ok = ok.any(axis=1)
        rows = np.arange(n)
        kmax = np.argmax(np.where(ok, dot, -np.inf), axis=1)
        kmin = np.argmin(np.where(ok, dot, np.inf), axis=1)
        R[:, 1], R[:, 2] = dot[rows, kmax], ax[rows, kmax]
        R[:, 3], R[:, 4] = dot[rows, kmin], ax[rows, kmin]
        C = sol.C
        for j, f in ((5, np.nanmin), (6, np.nanmax)):
            R[any_ok, j] = f(C[any_ok, :, 0], axis=1)
            R[any_ok, j + 2] = f(C[any_ok, :, 1], axis=1)
        seg = np.hypot(*(np.roll(C, -1, axis=1) - C).transpose(2, 0, 1))
        R[:, 9] = np.nansum(seg, axis=1)
        R[any_ok, 10] = np.nanmax(np.abs(sol.omega4[any_ok]), axis=1)
        R[any_ok, 11] = np.nanmax(np.abs(sol.alpha4[any_ok]), axis=1)
        if dynamics:
            f = four_bar_inverse_dynamics(
                sol,
                col["ground"],
                col["crank"],
                col["coupler"],
                col["rocker"],
                col["ground_angle"],
                col["speed"],
                (col["crank_mass"], col["coupler_mass"], col["rocker_mass"]),
                (col["crank_inertia"], col["coupler_inertia"], col["rocker_inertia"]),
                P[0, FOUR_BAR_INPUTS.index("gravity")] if n else 0.0,
            )
            mags = [np.abs(f["torque"])] + [
                np.hypot(*np.moveaxis(f[k], -1, 0)) for k in ("F_O2", "F_A", "F_B", "F_O4", "shaking_force")
            ]
            mags.append(np.abs(f["shaking_moment"]))
            for j, v in zip(range(12, 19), mags):
                R[any_ok, j] = np.nanmax(v[any_ok], axis=1)
    R[:, 1:][R[:, 0] == 0] = np.nan
    return R


if COMPILED:

    @_nb.njit(cache=True, error_model="numpy", nogil=True, fastmath=False)
    def _fb_cycle_kernel(P, cph, sph, sigma, dyn, R):  # pragma: no cover - compiled
        """Closed form + inverse dynamics + reductions over the crank angles, one design at a time.

        P : (n, 15) inputs (FOUR_BAR_INPUTS); cph, sph : (m,) cos/sin of the crank phase from the
        ground line; R : (n, 19) out — count, (dot, |X|) at the largest and smallest cos mu, C x/y
        min/max, path length, peak |omega4|, |alpha4|, |T|, |F_O2|, |F_A|, |F_B|, |F_O4|, |S|, |M_s|.
        """
        n, m = P.shape[0], cph.shape[0]
        nan = np.nan
        for i in range(n):
            d, a, b, c, gam = P[i, 0], P[i, 1], P[i, 2], P[i, 3], P[i, 4]
            cpd, cpa, w2 = P[i, 5], P[i, 6], P[i, 7]
            m2, m3, m4, I3, I4, grav = P[i, 8], P[i, 9], P[i, 10], P[i, 12], P[i, 13], P[i, 14]
            gx, gy = 0.0, -grav
            cg, sg = math.cos(gam), math.sin(gam)
            pc, ps = cpd * math.cos(cpa), cpd * math.sin(cpa)
            K1, K2, K3 = d / a, d / c, (a * a - b * b + c * c + d * d) / (2.0 * a * c)
            ib, ic = 1.0 / b, 1.0 / c
            O4x, O4y = d * cg, d * sg
            IO4 = I4 + 0.25 * m4 * c * c
            cnt = 0
            dmax, xmax_, dmin, xmin_ = -2.0, nan, 2.0, nan
            cxl, cxh, cyl, cyh = np.inf, -np.inf, np.inf, -np.inf
            path = 0.0
            pw4 = pa4 = pT = p2 = pA = pB = p4 = pS = pM = 0.0
            fx = fy = px = py = 0.0
            first_ok = prev_ok = False
            for k in range(m):
                cp_, sp = cph[k], sph[k]
                c2, s2 = cp_ * cg - sp * sg, sp * cg + cp_ * sg
                Aq = cp_ - K1 - K2 * cp_ + K3
                Bq = -2.0 * sp
                Cq = K1 - (K2 + 1.0) * cp_ + K3
                disc = Bq * Bq - 4.0 * Aq * Cq
                ok = disc >= 0.0
                if ok:
                    root = math.sqrt(disc)
                    if sigma * Bq <= 0.0:
                        y, x = -Bq + sigma * root, 2.0 * Aq
                    else:
                        y, x = 2.0 * Cq, -Bq - sigma * root
                    r = 1.0 / (x * x + y * y)
                    c4p, s4p = (x * x - y * y) * r, 2.0 * x * y * r
                    c4, s4 = c4p * cg - s4p * sg, c4p * sg + s4p * cg
                    Ax, Ay = a * c2, a * s2
                    Bx, By = O4x + c * c4, O4y + c * s4
                    c3, s3 = (Bx - Ax) * ib, (By - Ay) * ib
                    X = c3 * s4 - s3 * c4
                    vAx, vAy = -a * w2 * s2, a * w2 * c2
                    iX = 1.0 / X
                    ibX, icX = ib * iX, ic * iX
                    w3 = -(vAx * c4 + vAy * s4) * ibX
                    w4 = -(vAx * c3 + vAy * s3) * icX
                    aAx, aAy = -a * w2 * w2 * c2, -a * w2 * w2 * s2
                    Rx = aAx - b * w3 * w3 * c3 + c * w4 * w4 * c4
                    Ry = aAy - b * w3 * w3 * s3 + c * w4 * w4 * s4
                    al3 = -(Rx * c4 + Ry * s4) * ibX
                    al4 = -(Rx * c3 + Ry * s3) * icX
                    ok = math.isfinite(w3 + w4 + al3 + al4 + c4 + s4)
                if not ok:
                    prev_ok = False
                    continue
                cnt += 1
                dot = c3 * c4 + s3 * s4
                if dot > dmax:
                    dmax, xmax_ = dot, abs(X)
                if dot < dmin:
                    dmin, xmin_ = dot, abs(X)
                Cx = Ax + c3 * pc - s3 * ps
                Cy = Ay + s3 * pc + c3 * ps
                cxl, cxh = min(cxl, Cx), max(cxh, Cx)
                cyl, cyh = min(cyl, Cy), max(cyh, Cy)
                if prev_ok:
                    path += math.sqrt((Cx - px) * (Cx - px) + (Cy - py) * (Cy - py))
                if k == 0:
                    first_ok = True
                    fx, fy = Cx, Cy
                px, py, prev_ok = Cx, Cy, True
                pw4 = max(pw4, abs(w4))
                pa4 = max(pa4, abs(al4))
                if dyn:
                    aBx, aBy = c * (-al4 * s4 - w4 * w4 * c4), c * (al4 * c4 - w4 * w4 * s4)
                    g3x, g3y = 0.5 * (aAx + aBx) - gx, 0.5 * (aAy + aBy) - gy
                    M3 = I3 * al3 + 0.5 * b * m3 * (c3 * g3y - s3 * g3x)
                    M4 = 0.5 * c * m4 * (c4 * gy - s4 * gx) - IO4 * al4
                    ux, uy, wx, wy = b * c3, b * s3, c * c4, c * s4
                    iD = iX * ib * ic  # 1 / (u x w), u x w = b c X
                    FBx, FBy = (M3 * wx - ux * M4) * iD, (wy * M3 - uy * M4) * iD
                    FAx, FAy = m3 * g3x - FBx, m3 * g3y - FBy
                    F4x, F4y = m4 * (0.5 * aBx - gx) + FBx, m4 * (0.5 * aBy - gy) + FBy
                    F2x, F2y = m2 * (0.5 * aAx - gx) + FAx, m2 * (0.5 * aAy - gy) + FAy
                    T = (Ax * FAy - Ay * FAx) - 0.5 * m2 * (Ax * gy - Ay * gx)
                    Sx, Sy = -(F2x + F4x), -(F2y + F4y)
                    Ms = -T - (O4x * F4y - O4y * F4x)
                    pT = max(pT, abs(T))  # the forces' squares; roots at the end
                    p2 = max(p2, F2x * F2x + F2y * F2y)
                    pA = max(pA, FAx * FAx + FAy * FAy)
                    pB = max(pB, FBx * FBx + FBy * FBy)
                    p4 = max(p4, F4x * F4x + F4y * F4y)
                    pS = max(pS, Sx * Sx + Sy * Sy)
                    pM = max(pM, abs(Ms))
            if prev_ok and first_ok and m > 1:  # close the curve: last sample back to the first
                path += math.sqrt((fx - px) * (fx - px) + (fy - py) * (fy - py))
            R[i, 0] = cnt
            if cnt == 0:
                for j in range(1, 19):
                    R[i, j] = nan
                continue
            R[i, 1], R[i, 2], R[i, 3], R[i, 4] = dmax, xmax_, dmin, xmin_
            R[i, 5], R[i, 6], R[i, 7], R[i, 8] = cxl, cxh, cyl, cyh
            R[i, 9], R[i, 10], R[i, 11] = path, pw4, pa4
            if dyn:
                R[i, 12], R[i, 13], R[i, 14], R[i, 15] = pT, math.sqrt(p2), math.sqrt(pA), math.sqrt(pB)
                R[i, 16], R[i, 17], R[i, 18] = math.sqrt(p4), math.sqrt(pS), pM
            else:
                for j in range(12, 19):
                    R[i, j] = nan


if COMPILED:

    @_nb.njit(cache=True, error_model="numpy", nogil=True, fastmath=False)
    def _fb_engine_reduce(q, qd, qdd, loc, O4, P, can, m, dyn, R):  # pragma: no cover - compiled
        """The cycle metrics of n designs from the engine's poses q, qd, qdd (n * m, 9) of the
        catalogue four-bar (bodies crank, coupler, rocker); loc (n, 3, 2): A, B, C on the coupler
        (body coordinates per design); O4 (n, 2); R (n, 19) out, as _fb_cycle_kernel's."""
        n = P.shape[0]
        nan = np.nan
        for i in range(n):
            b, c = P[i, 2], P[i, 3]
            m2, m3, m4, I3, I4, grav = P[i, 8], P[i, 9], P[i, 10], P[i, 12], P[i, 13], P[i, 14]
            gx, gy = 0.0, -grav
            ib, ic = 1.0 / b, 1.0 / c
            O4x, O4y = O4[i, 0], O4[i, 1]
            IO4 = I4 + 0.25 * m4 * c * c
            sAx, sAy, sBx, sBy, sCx, sCy = (
                loc[i, 0, 0],
                loc[i, 0, 1],
                loc[i, 1, 0],
                loc[i, 1, 1],
                loc[i, 2, 0],
                loc[i, 2, 1],
            )
            cnt = 0
            dmax, xmax_, dmin, xmin_ = -2.0, nan, 2.0, nan
            cxl, cxh, cyl, cyh = np.inf, -np.inf, np.inf, -np.inf
            path = 0.0
            pw4 = pa4 = pT = p2 = pA = pB = p4 = pS = pM = 0.0
            fx = fy = px = py = 0.0
            first_ok = prev_ok = False
            for k in range(m):
                r = i * m + k
                x1, y1, f1 = q[r, 3], q[r, 4], q[r, 5]
                w3, w4, al3, al4 = qd[r, 5], qd[r, 8], qdd[r, 5], qdd[r, 8]
                ok = can[i] and math.isfinite(x1 + y1 + f1 + q[r, 8] + w3 + w4 + al3 + al4)
                if not ok:
                    prev_ok = False
                    continue
                cf1, sf1 = math.cos(f1), math.sin(f1)
                # the coupler's pins and point from its pose (rigid-body kinematics)
                uAx, uAy = cf1 * sAx - sf1 * sAy, sf1 * sAx + cf1 * sAy
                uBx, uBy = cf1 * sBx - sf1 * sBy, sf1 * sBx + cf1 * sBy
                Ax, Ay = x1 + uAx, y1 + uAy
                Bx, By = x1 + uBx, y1 + uBy
                Cx = x1 + cf1 * sCx - sf1 * sCy
                Cy = y1 + sf1 * sCx + cf1 * sCy
                c3, s3 = (Bx - Ax) * ib, (By - Ay) * ib
                c4, s4 = (Bx - O4x) * ic, (By - O4y) * ic
                X = c3 * s4 - s3 * c4
                cnt += 1
                dot = c3 * c4 + s3 * s4
                if dot > dmax:
                    dmax, xmax_ = dot, abs(X)
                if dot < dmin:
                    dmin, xmin_ = dot, abs(X)
                cxl, cxh = min(cxl, Cx), max(cxh, Cx)
                cyl, cyh = min(cyl, Cy), max(cyh, Cy)
                if prev_ok:
                    path += math.sqrt((Cx - px) * (Cx - px) + (Cy - py) * (Cy - py))
                if k == 0:
                    first_ok = True
                    fx, fy = Cx, Cy
                px, py, prev_ok = Cx, Cy, True
                pw4 = max(pw4, abs(w4))
                pa4 = max(pa4, abs(al4))
                if dyn:
                    ax1, ay1 = qdd[r, 3], qdd[r, 4]
                    aAx = ax1 - al3 * uAy - w3 * w3 * uAx
                    aAy = ay1 + al3 * uAx - w3 * w3 * uAy
                    aBx = ax1 - al3 * uBy - w3 * w3 * uBx
                    aBy = ay1 + al3 * uBx - w3 * w3 * uBy
                    g3x, g3y = 0.5 * (aAx + aBx) - gx, 0.5 * (aAy + aBy) - gy
                    M3 = I3 * al3 + 0.5 * b * m3 * (c3 * g3y - s3 * g3x)
                    M4 = 0.5 * c * m4 * (c4 * gy - s4 * gx) - IO4 * al4
                    ux, uy, wx, wy = b * c3, b * s3, c * c4, c * s4
                    iD = 1.0 / (X * b * c)  # 1 / (u x w), u x w = b c X
                    FBx, FBy = (M3 * wx - ux * M4) * iD, (wy * M3 - uy * M4) * iD
                    FAx, FAy = m3 * g3x - FBx, m3 * g3y - FBy
                    F4x, F4y = m4 * (0.5 * aBx - gx) + FBx, m4 * (0.5 * aBy - gy) + FBy
                    F2x, F2y = m2 * (0.5 * aAx - gx) + FAx, m2 * (0.5 * aAy - gy) + FAy
                    T = (Ax * FAy - Ay * FAx) - 0.5 * m2 * (Ax * gy - Ay * gx)
                    Sx, Sy = -(F2x + F4x), -(F2y + F4y)
                    Ms = -T - (O4x * F4y - O4y * F4x)
                    pT = max(pT, abs(T))
                    p2 = max(p2, F2x * F2x + F2y * F2y)
                    pA = max(pA, FAx * FAx + FAy * FAy)
                    pB = max(pB, FBx * FBx + FBy * FBy)
                    p4 = max(p4, F4x * F4x + F4y * F4y)
                    pS = max(pS, Sx * Sx + Sy * Sy)
                    pM = max(pM, abs(Ms))
            if prev_ok and first_ok and m > 1:
                path += math.sqrt((fx - px) * (fx - px) + (fy - py) * (fy - py))
            R[i, 0] = cnt
            if cnt == 0:
                for j in range(1, 19):
                    R[i, j] = nan
                continue
            R[i, 1], R[i, 2], R[i, 3], R[i, 4] = dmax, xmax_, dmin, xmin_
            R[i, 5], R[i, 6], R[i, 7], R[i, 8] = cxl, cxh, cyl, cyh
            R[i, 9], R[i, 10], R[i, 11] = path, pw4, pa4
            if dyn:
                R[i, 12], R[i, 13], R[i, 14], R[i, 15] = pT, math.sqrt(p2), math.sqrt(pA), math.sqrt(pB)
                R[i, 16], R[i, 17], R[i, 18] = math.sqrt(p4), math.sqrt(pS), pM
            else:
                for j in range(12, 19):
                    R[i, j] = nan


SLIDER_CRANK_COLUMNS = (
    "assembled_fraction",
    "transmission_min",
    "transmission_max",
    "peak_slider_velocity",
    "peak_slider_acceleration",
)
SLIDER_CRANK_INPUTS = ("crank", "rod", "offset", "speed")


def slider_crank_cycle(params, n_angles=72, *, branch="right"):
    """Cycle metrics of many offset slider-cranks (kinematic only), arrays of shape (n, n_angles).

    Crank angles ``theta2_k = 2 pi k / n_angles``.  The transmission angle is the one of
    :func:`kinematica.kinematics.limits.transmission_angles` for an RRP dyad: the angle between
    the rod A->B and the normal of the slide, ``atan2(|cos theta3|, sin theta3)``.

    Parameters
    ----------
    params : dict
        ``crank``, ``rod``, ``offset`` (m), ``speed`` (rad/s): arrays of shape (n,) or scalars.
    n_angles : int
    branch : {"right", "left"}

    Returns
    -------
    dict of ndarray, shape (n,)
        :data:`SLIDER_CRANK_COLUMNS`, SI.
    """
    n = max(np.size(v) for v in params.values())
    a, b, e, w = (np.broadcast_to(np.asarray(params[k], dtype=float), (n,))[:, None] for k in SLIDER_CRANK_INPUTS)
    phi, _, _ = _crank_phases(int(n_angles))
    s = cf.slider_crank(a, b, e, phi[None, :], w, 0.0, branch=branch)
    ok = np.isfinite(s.theta3)
    any_ok = ok.any(axis=1)
    mu = np.arctan2(np.abs(np.cos(s.theta3)), np.sin(s.theta3))
    out = {"assembled_fraction": ok.sum(axis=1) / int(n_angles)}
    with np.errstate(invalid="ignore"):
        for k, v in (("transmission_min", np.nanmin), ("transmission_max", np.nanmax)):
            out[k] = np.full(n, np.nan)
            out[k][any_ok] = v(mu[any_ok], axis=1)
        for k, arr in (("peak_slider_velocity", s.xdot), ("peak_slider_acceleration", s.xddot)):
            out[k] = np.full(n, np.nan)
            out[k][any_ok] = np.nanmax(np.abs(arr[any_ok]), axis=1)
    return out


# ============================================================================ Pareto front


def pareto_mask(values):
    """Which rows are not dominated (all objectives minimised).

    Parameters
    ----------
    values : array_like, shape (n, k)
        Objective values; rows with a NaN are never on the front.

    Returns
    -------
    ndarray of bool, shape (n,)
        True for the rows no other row dominates (no worse in every objective and better in
        one).  Duplicated rows are all kept.
    """
    V = np.asarray(values, dtype=float)
    n = V.shape[0]
    out = np.zeros(n, dtype=bool)
    fin = np.all(np.isfinite(V), axis=1)
    idx = np.nonzero(fin)[0]
    if idx.size == 0:
        return out
    W = V[idx]
    order = np.lexsort(W.T[::-1])  # lexicographic: no row dominates one before it
    W = np.ascontiguousarray(W[order])
    keep = _skyline(W) if COMPILED else _skyline_py(W)
    out[idx[order[keep]]] = True
    return out


def _skyline_py(W):
    front = []
    for i in range(W.shape[0]):
        w = W[i]
        if front:
            F = W[front]
            if np.any(np.all(F <= w, axis=1) & np.any(F < w, axis=1)):
                continue
        front.append(i)
    return np.array(front, dtype=np.int64)


if COMPILED:

    @_nb.njit(cache=True, nogil=True)
    def _skyline(W):  # pragma: no cover - compiled
        n, k = W.shape
        front = np.empty(n, dtype=np.int64)
        nf = 0
        for i in range(n):
            dominated = False
            for f in range(nf):
                j = front[f]
                le, lt = True, False
                for q in range(k):
                    if W[j, q] > W[i, q]:
                        le = False
                        break
                    if W[j, q] < W[i, q]:
                        lt = True
                if le and lt:
                    dominated = True
                    break
            if not dominated:
                front[nf] = i
                nf += 1
        return front[:nf]
