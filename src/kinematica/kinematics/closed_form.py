"""Closed forms of the classic mechanisms: four-bar, slider-crank, inverted slider-crank, crank-shaper.

Textbook (Norton, Williams) vector-loop solutions, vectorised over NumPy arrays: every
argument may be an array, and arguments broadcast against each other.  SI units
throughout (m, rad, s); angles are absolute (measured from the +x axis, counter-clockwise),
reported in (-pi, pi] and computed with ``atan2`` (never ``acos``/``asin``), so both
assembly branches come out of the same expression with a sign.  A pose that cannot be
assembled is NaN in every output of that sample (no exception).

* :func:`four_bar` — the tangent half-angle (Freudenstein) solution of the four-bar,
  ``branch="open" | "crossed" | "both"``, written once as the scalar numba function
  :func:`four_bar_nb` (which other kernels call too); a chunked kernel evaluates every output of
  both branches in one pass for scalar geometry, a per-sample loop over the same function serves
  broadcasting geometry (a batch of designs).
* :func:`slider_crank` (crank driving) and :func:`slider_crank_inverse` (slider driving:
  an engine).
* :func:`inverted_slider_crank` — with the sliding velocity and the Coriolis term.
* :func:`crank_shaper` — the slotted-lever quick-return of the catalogue, composed of the two above.

The layouts are those of :mod:`kinematica.model.catalogue`; :mod:`.classic` maps a compiled
:class:`~kinematica.model.Mechanism` onto them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from . import geometry as G

try:  # numba is a required dependency; the NumPy path stays the reference and fallback
    import numba as _nb
except ImportError:  # pragma: no cover
    _nb = None

__all__ = [
    "FourBarSolution",
    "SliderCrankSolution",
    "SliderCrankInverseSolution",
    "InvertedSliderCrankSolution",
    "CrankShaperSolution",
    "four_bar",
    "slider_crank",
    "slider_crank_inverse",
    "inverted_slider_crank",
    "crank_shaper",
    "wrap",
    "COMPILED",
]

#: True when the compiled four-bar kernel is available
COMPILED = _nb is not None


def wrap(a):
    """Angles wrapped to (-pi, pi], rad (any shape)."""
    a = np.asarray(a, dtype=float)
    return np.where(a > np.pi, a - 2 * np.pi, np.where(a <= -np.pi, a + 2 * np.pi, a))


def _wrap_any(a):
    """Any angle to (-pi, pi] (not only those within one turn of it)."""
    return np.pi - np.mod(np.pi - np.asarray(a, dtype=float), 2 * np.pi)


def _vec(x, y):
    """Stack x, y of shape (...) into points of shape (..., 2)."""
    x, y = np.broadcast_arrays(np.asarray(x, float), np.asarray(y, float))
    return np.stack((x, y), axis=-1)


def _check_branch(branch, allowed):
    if branch not in allowed:
        raise ValueError(f"branch must be one of {', '.join(map(repr, allowed))}; got {branch!r}")


# ============================================================================ four-bar


@dataclass(frozen=True)
class FourBarSolution:
    """Positions, velocities and accelerations of a four-bar O2-A-B-O4 on one branch.

    All arrays have the broadcast shape ``(...)`` of the inputs (points: ``(..., 2)``).

    Attributes
    ----------
    branch : {"open", "crossed"}
    theta3, theta4 : ndarray, shape (...)
        Coupler (A->B) and rocker (O4->B) angles, rad, in (-pi, pi].
    omega3, omega4 : ndarray, shape (...)
        Angular velocities, rad/s.
    alpha3, alpha4 : ndarray, shape (...)
        Angular accelerations, rad/s².
    A, B : ndarray, shape (..., 2)
        Crank pin and coupler-rocker pin, m (O2 at the origin).
    transmission : ndarray, shape (...)
        Transmission angle, the angle at B between B->A and B->O4, rad in [0, pi].
    C, vC, aC : ndarray, shape (..., 2), or None
        The coupler point (m, m/s, m/s²) when ``coupler_point`` was given.
    """

    branch: str
    theta3: np.ndarray
    theta4: np.ndarray
    omega3: np.ndarray
    omega4: np.ndarray
    alpha3: np.ndarray
    alpha4: np.ndarray
    A: np.ndarray
    B: np.ndarray
    transmission: np.ndarray
    C: np.ndarray | None = None
    vC: np.ndarray | None = None
    aC: np.ndarray | None = None


#: sign of the square root of the Freudenstein quadratic that gives each branch
_FB_SIGN = {"open": -1.0, "crossed": 1.0}


def _fourbar_general(a, b, c, d, gamma, th2, w2, a2, sigma, cpd, cpa):
    """One branch (sigma = -1 open, +1 crossed) for broadcasting arrays (lengths, angles, coupler
    point per sample: a batch of designs): the inputs flattened to one common shape and every
    sample evaluated by :func:`four_bar_nb`, the one four-bar closed form."""
    has_cp = cpd is not None
    ins = [a, b, c, d, gamma, th2, w2, a2] + ([cpd, cpa] if has_cp else [])
    ins = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in ins))
    shape = ins[0].shape
    flat = [np.ascontiguousarray(v).reshape(-1) for v in ins]
    if not has_cp:
        z = np.zeros_like(flat[0])
        flat += [z, z]
    rows = np.empty((18, flat[0].size))
    _fourbar_general_kernel(sigma, *flat, has_cp, rows)
    rows = rows.reshape((18,) + shape)
    out = dict(
        theta3=rows[0],
        theta4=rows[1],
        omega3=rows[2],
        omega4=rows[3],
        alpha3=rows[4],
        alpha4=rows[5],
        A=np.stack((rows[9], rows[10]), axis=-1),
        B=np.stack((rows[7], rows[8]), axis=-1),
        transmission=rows[6],
    )
    if has_cp:
        out["C"] = np.stack((rows[12], rows[13]), axis=-1)
        out["vC"] = np.stack((rows[14], rows[15]), axis=-1)
        out["aC"] = np.stack((rows[16], rows[17]), axis=-1)
    return out


# --------------------------------------------------------------- compiled kernel

# Cephes' atan on [0, 0.66]: x + x z P(z)/Q(z), z = x², relative error ~1e-16.  Written
# branch-free so that LLVM vectorises the kernel's loop (libm's atan2 would not).
_P = (
    -8.750608600031904122785e-1,
    -1.615753718733365076637e1,
    -7.500855792314704667340e1,
    -1.228866684490136173410e2,
    -6.485021904942025371773e1,
)
_Q = (
    2.485846490142306297962e1,
    1.650270098316988542046e2,
    4.328810604912902668951e2,
    4.853903996359136964868e2,
    1.945506571482613964425e2,
)
_MOREBITS = 6.123233995736765886130e-17

if COMPILED:
    _jit = _nb.njit(cache=True, error_model="numpy", nogil=True)
    P0, P1, P2, P3, P4 = _P
    Q0, Q1, Q2, Q3, Q4 = _Q

    @_nb.njit(cache=True, error_model="numpy", inline="always")
    def _atan2(y, x):  # pragma: no cover - compiled
        """atan2(y, x) in (-pi, pi], within 1 ulp-ish of libm's (|error| < 5e-16 rad), branch-free."""
        ax, ay = abs(x), abs(y)
        sw = ay > ax
        lo = ax if sw else ay
        hi = ay if sw else ax
        z = lo / hi if hi > 0.0 else 0.0
        big = z > 0.66
        w = (z - 1.0) / (z + 1.0) if big else z
        zz = w * w
        p = (((P0 * zz + P1) * zz + P2) * zz + P3) * zz + P4
        q = ((((zz + Q0) * zz + Q1) * zz + Q2) * zz + Q3) * zz + Q4
        r = w + w * zz * p / q
        r = (0.7853981633974483 + (r + 0.5 * _MOREBITS)) if big else r
        r = (1.5707963267948966 - r) if sw else r
        r = (math.pi - r) if x < 0.0 else r
        r = r if (x == x and y == y) else x + y  # NaN in, NaN out
        return -r if y < 0.0 else r

    from numba.core import types as _nbt
    from numba.extending import overload as _overload

    def _get(v, i):  # pragma: no cover - compiled only
        """v[i] for an array, v for a scalar (specialised at compile time)."""

    @_overload(_get, inline="always")
    def _ov_get(v, i):  # pragma: no cover - compiled
        if isinstance(v, _nbt.Array):
            return lambda v, i: v[i]
        return lambda v, i: v

    @_nb.njit(cache=True, error_model="numpy", inline="always")
    def _fb_branch(sigma, Aq, Bq, Cq, root, cg, sg, c, d, ib, ic, b, Ax, Ay, vAx, vAy, aAx, aAy):  # pragma: no cover
        # arithmetic selects only (no per-sample branch): LLVM turns these into vector blends
        direct = sigma * Bq <= 0.0
        y = (-Bq + sigma * root) if direct else 2.0 * Cq
        x = 2.0 * Aq if direct else (-Bq - sigma * root)
        r = 1.0 / (x * x + y * y)
        c4p, s4p = (x * x - y * y) * r, 2.0 * x * y * r
        c4, s4 = G.rotate_nb(cg, sg, c4p, s4p)  # the rocker direction from the ground frame
        Bx, By = d * cg + c * c4, d * sg + c * s4
        c3, s3 = (Bx - Ax) * ib, (By - Ay) * ib
        X = c3 * s4 - s3 * c4
        iX = 1.0 / X
        w3 = -(vAx * c4 + vAy * s4) * ib * iX
        w4 = -(vAx * c3 + vAy * s3) * ic * iX
        Rx = aAx - b * w3 * w3 * c3 + c * w4 * w4 * c4
        Ry = aAy - b * w3 * w3 * s3 + c * w4 * w4 * s4
        al3 = -(Rx * c4 + Ry * s4) * ib * iX
        al4 = -(Rx * c3 + Ry * s3) * ic * iX
        return (
            _atan2(s3, c3),
            _atan2(s4, c4),
            w3,
            w4,
            al3,
            al4,
            _atan2(abs(X), c3 * c4 + s3 * s4),
            Bx,
            By,
            c3,
            s3,
            c4,
            s4,
        )

    @_nb.njit(cache=True, error_model="numpy", inline="always")
    def _fb_quadratic(c2, s2, cg, sg, K1, K2, K3):  # pragma: no cover
        """Freudenstein's quadratic A t² + B t + C = 0 in t = tan(theta4'/2) and the root of its discriminant."""
        cp_, sp = c2 * cg + s2 * sg, s2 * cg - c2 * sg  # crank angle from the ground line
        Aq = cp_ - K1 - K2 * cp_ + K3
        Bq = -2.0 * sp
        Cq = K1 - (K2 + 1.0) * cp_ + K3
        return Aq, Bq, Cq, math.sqrt(Bq * Bq - 4.0 * Aq * Cq)  # the intrinsic (np.sqrt: a libm call)

    @_nb.njit(cache=True, error_model="numpy", inline="always")
    def _crank_pin(a, c2, s2, w2, al2):  # pragma: no cover
        """The crank pin A = a (cos, sin) theta2 and its velocity and acceleration: 6 scalars."""
        return (
            a * c2,
            a * s2,
            -a * w2 * s2,
            a * w2 * c2,
            -a * (al2 * s2 + w2 * w2 * c2),
            a * (al2 * c2 - w2 * w2 * s2),
        )

    @_nb.njit(cache=True, error_model="numpy", inline="always")
    def four_bar_nb(sigma, a, b, c, d, cg, sg, c2, s2, w2, al2):  # pragma: no cover
        """The four-bar closed form for one sample, for numba kernels (scalars; O2 at the origin).

        sigma : -1 open, +1 crossed (as :data:`_FB_SIGN`); a, b, c, d the crank, coupler, rocker and
        ground (m); cg, sg : cos and sin of the ground angle; c2, s2 : cos and sin of the crank angle;
        w2, al2 : crank rate (rad/s) and acceleration (rad/s²).  Returns (theta3, theta4, omega3,
        omega4, alpha3, alpha4, transmission, Bx, By, cos theta3, sin theta3, cos theta4, sin theta4,
        Ax, Ay, vAx, vAy, aAx, aAy); NaN where it does not assemble.
        """
        K1, K2, K3 = d / a, d / c, (a * a - b * b + c * c + d * d) / (2.0 * a * c)
        Aq, Bq, Cq, root = _fb_quadratic(c2, s2, cg, sg, K1, K2, K3)
        Ax, Ay, vAx, vAy, aAx, aAy = _crank_pin(a, c2, s2, w2, al2)
        v = _fb_branch(sigma, Aq, Bq, Cq, root, cg, sg, c, d, 1.0 / b, 1.0 / c, b, Ax, Ay, vAx, vAy, aAx, aAy)
        return v + (Ax, Ay, vAx, vAy, aAx, aAy)

    #: samples per chunk of the kernel: its scratch block (rows x _CH) stays in L1
    _CH = 128

    @_nb.njit(cache=True, error_model="numpy", inline="always")
    def _fb_put(buf, j, k, v):  # pragma: no cover
        """Sample j of the 9 rows of one branch from row k of the scratch block buf (rows, _CH): theta3, theta4, omega3, omega4, alpha3, alpha4,
        transmission, Bx, By."""
        buf[k, j] = v[0]
        buf[k + 1, j] = v[1]
        buf[k + 2, j] = v[2]
        buf[k + 3, j] = v[3]
        buf[k + 4, j] = v[4]
        buf[k + 5, j] = v[5]
        buf[k + 6, j] = v[6]
        buf[k + 7, j] = v[7]
        buf[k + 8, j] = v[8]

    @_nb.njit(cache=True, error_model="numpy", inline="always")
    def _fb_put_cp(buf, j, k, v, pc, ps, Ax, Ay, vAx, vAy, aAx, aAy):  # pragma: no cover
        """The 6 coupler-point rows from row k: Cx, Cy, vCx, vCy, aCx, aCy."""
        w3, al3, c3, s3 = v[2], v[4], v[9], v[10]
        ux, uy = G.rotate_nb(c3, s3, pc, ps)  # A->C
        buf[k, j] = Ax + ux
        buf[k + 1, j] = Ay + uy
        buf[k + 2, j] = vAx - w3 * uy
        buf[k + 3, j] = vAy + w3 * ux
        buf[k + 4, j] = aAx - al3 * uy - w3 * w3 * ux
        buf[k + 5, j] = aAy + al3 * ux - w3 * w3 * uy

    @_jit
    def _fourbar_general_kernel(sigma, a, b, c, d, g, th2, w2, al2, cpd, cpa, has_cp, rows):  # pragma: no cover
        """Per-sample geometry (flat arrays (n,)) into rows (18, n): the 9 rows of :func:`_fb_put`,
        Ax, Ay, an unused row, then Cx, Cy, vCx, vCy, aCx, aCy; a sample that is not finite in
        theta4, omega3 and alpha3 is NaN throughout (assembled whole or not at all)."""
        for i in range(th2.shape[0]):
            c2, s2 = math.cos(th2[i]), math.sin(th2[i])
            v = four_bar_nb(sigma, a[i], b[i], c[i], d[i], math.cos(g[i]), math.sin(g[i]), c2, s2, w2[i], al2[i])
            _fb_put(rows, i, 0, v)
            rows[9, i], rows[10, i], rows[11, i] = v[13], v[14], 0.0
            if has_cp:
                pc, ps = cpd[i] * math.cos(cpa[i]), cpd[i] * math.sin(cpa[i])
                _fb_put_cp(rows, i, 12, v, pc, ps, v[13], v[14], v[15], v[16], v[17], v[18])
            if not math.isfinite(v[1] + v[2] + v[4]):
                for k in range(rows.shape[0]):
                    rows[k, i] = np.nan

    @_nb.njit(cache=True, error_model="numpy", inline="always")
    def _fb_chunk(
        w2a, a2a, i0, m, a, b, c, d, cg, sg, K1, K2, K3, ib, ic, sig0, sig1, cpc, pc, ps, per, out, buf
    ):  # pragma: no cover
        """Samples i0 .. i0+m-1 into buf (rows, _CH): the row offsets are constants, so
        LLVM needs no alias check between the rows and the loop vectorises."""
        for j in range(m):
            i = i0 + j
            c2, s2 = out[0, i], out[1, i]
            w2, al2 = _get(w2a, i), _get(a2a, i)
            Aq, Bq, Cq, root = _fb_quadratic(c2, s2, cg, sg, K1, K2, K3)
            Ax, Ay, vAx, vAy, aAx, aAy = _crank_pin(a, c2, s2, w2, al2)
            ok = root == root  # a sample is assembled whole or not at all
            buf[0, j] = Ax if ok else np.nan
            buf[1, j] = Ay if ok else np.nan
            v = _fb_branch(sig0, Aq, Bq, Cq, root, cg, sg, c, d, ib, ic, b, Ax, Ay, vAx, vAy, aAx, aAy)
            _fb_put(buf, j, 2, v)
            if cpc is not None:
                _fb_put_cp(buf, j, 11, v, pc, ps, Ax, Ay, vAx, vAy, aAx, aAy)
            if sig1 is not None:
                v = _fb_branch(sig1, Aq, Bq, Cq, root, cg, sg, c, d, ib, ic, b, Ax, Ay, vAx, vAy, aAx, aAy)
                _fb_put(buf, j, 2 + per, v)
                if cpc is not None:
                    _fb_put_cp(buf, j, 11 + per, v, pc, ps, Ax, Ay, vAx, vAy, aAx, aAy)

    @_jit
    def _fourbar_kernel(w2a, a2a, geo, sig0, sig1, cpc, outs):  # pragma: no cover
        """Every output of one branch (sig0; sig1 None) or of both (sig0, then sig1) into the
        C-contiguous blocks ``outs`` (each (rows, n), rows 1 or 2), whose rows in order are: Ax, Ay
        (which hold cos and sin of the crank angle on entry: NumPy's SIMD loops fill them), then per
        branch the 9 rows of :func:`_fb_put` and, with a coupler point (``cpc = (cpd cos cpa,
        cpd sin cpa)``; None without), its 6 rows.

        Chunks of _CH samples are computed into a scratch block whose row offsets are constants (so
        LLVM needs no alias check between the rows and the loop vectorises), then copied out row by
        row.  w2a, a2a : (n,) arrays or scalars; each combination is its own specialisation, as are
        one/both branches (sig1 None or not) and with/without C (cpc None or not), so that the loop
        has no per-sample branch.  geo = (a, b, c, d, cos gamma, sin gamma).
        """
        a, b, c, d, cg, sg = geo[0], geo[1], geo[2], geo[3], geo[4], geo[5]
        K1, K2, K3 = d / a, d / c, (a * a - b * b + c * c + d * d) / (2.0 * a * c)
        ib, ic = 1.0 / b, 1.0 / c
        pc = ps = 0.0
        per = 9
        if cpc is not None:
            pc, ps = cpc[0], cpc[1]
            per = 15
        rows = 2 + per
        if sig1 is not None:
            rows = 2 + 2 * per
        A = outs[0]
        n = A.shape[1]
        buf = np.empty((rows, _CH))
        for ch in range((n + _CH - 1) // _CH):  # i0 visibly >= 0: no index wraparound, no scatter
            i0 = ch * _CH
            m = min(_CH, n - i0)
            _fb_chunk(w2a, a2a, i0, m, a, b, c, d, cg, sg, K1, K2, K3, ib, ic, sig0, sig1, cpc, pc, ps, per, A, buf)
            k = 0
            for o in outs:
                for r in range(o.shape[0]):
                    for j in range(m):
                        o[r, i0 + j] = buf[k, j]
                    k += 1


#: the blocks of the kernel's output, each (rows, n): A, then per branch these (and the coupler point's)
_FB_BLOCKS = (("theta", 2), ("omega", 2), ("alpha", 2), ("transmission", 1), ("B", 2))
_FB_CP_BLOCKS = (("C", 2), ("vC", 2), ("aC", 2))


def _fourbar_blocks(a, b, c, d, gamma, th2, w2, a2, branches, cpd, cpa, c2=None, s2=None):
    """The kernel's outputs for th2 (n,), w2 and a2 (n,) or scalars (c2, s2: cos and sin of th2 when
    the caller has them): the block A (2, n) and per branch a dict of blocks (rows, n).  Blocks of
    at most 2 rows, not one big one: a big one is a fresh mapping (page faults) at every call."""
    th2 = np.asarray(th2, dtype=float)
    n = th2.shape[0]

    def rate(v):
        v = np.asarray(v, dtype=float)
        return float(v.reshape(-1)[0]) if v.size == 1 else np.ascontiguousarray(v)

    has_cp = cpd is not None
    cpc = (cpd * math.cos(cpa), cpd * math.sin(cpa)) if has_cp else None
    geo = np.array([a, b, c, d, math.cos(gamma), math.sin(gamma)])
    layout = _FB_BLOCKS + (_FB_CP_BLOCKS if has_cp else ())
    A = np.empty((2, n))
    if c2 is None:
        np.cos(th2, out=A[0])
        np.sin(th2, out=A[1])
    else:
        A[0], A[1] = c2, s2
    per = [{k: np.empty((r, n)) for k, r in layout} for _ in branches]
    outs = (A,) + tuple(v for p in per for v in p.values())
    sig1 = _FB_SIGN[branches[1]] if len(branches) == 2 else None
    _fourbar_kernel(rate(w2), rate(a2), geo, _FB_SIGN[branches[0]], sig1, cpc, outs)
    return A, per


def _fourbar_compiled(a, b, c, d, gamma, th2, w2, a2, branches, cpd, cpa):
    """Both or one branch by the kernel; the solutions' arrays are rows (or transposed blocks) of the
    kernel's blocks."""
    A, per = _fourbar_blocks(a, b, c, d, gamma, th2, w2, a2, branches, cpd, cpa)
    sols = []
    for br, o in zip(branches, per):
        kw = dict(C=o["C"].T, vC=o["vC"].T, aC=o["aC"].T) if cpd is not None else {}
        sols.append(
            FourBarSolution(
                br,
                o["theta"][0],
                o["theta"][1],
                o["omega"][0],
                o["omega"][1],
                o["alpha"][0],
                o["alpha"][1],
                A.T,
                o["B"].T,
                o["transmission"][0],
                **kw,
            )
        )
    return sols


def four_bar(
    ground,
    crank,
    coupler,
    rocker,
    theta2,
    omega2=0.0,
    alpha2=0.0,
    *,
    branch="open",
    ground_angle=0.0,
    coupler_point=None,
    engine="auto",
):
    """Four-bar O2-A-B-O4 by the tangent half-angle (Freudenstein) solution.

    O2 is at the origin and O4 at ``ground * (cos ground_angle, sin ground_angle)``; the crank
    O2A is the input.  With ``phi = theta2 - ground_angle`` and ``K1 = d/a``, ``K2 = d/c``,
    ``K3 = (a² - b² + c² + d²)/(2ac)``, ``t = tan(theta4'/2)`` solves ``A t² + B t + C = 0``,
    ``A = cos phi - K1 - K2 cos phi + K3``, ``B = -2 sin phi``, ``C = K1 - (K2 + 1) cos phi + K3``
    (the root is taken in the form without cancellation); ``theta3`` follows from the loop
    closure ``A + b e3 = O4 + c e4``, the rates from its derivatives.

    Parameters
    ----------
    ground, crank, coupler, rocker : float or array_like
        Link lengths d = |O2O4|, a = |O2A|, b = |AB|, c = |O4B|, m.
    theta2 : array_like, shape (...)
        Absolute crank angle (of O2->A), rad.
    omega2, alpha2 : array_like, broadcastable to theta2
        Crank angular velocity (rad/s) and acceleration (rad/s²).
    branch : {"open", "crossed", "both"}
        "open": B to the left of the directed line A->O4 (as :func:`kinematica.model.catalogue.four_bar`
        lays out its open branch); "both": a tuple ``(open, crossed)`` from one evaluation.
    ground_angle : float or array_like
        Angle of O2->O4, rad.
    coupler_point : (distance, angle), optional
        A coupler point C at ``distance`` (m) from A and ``angle`` (rad) from the line AB.
    engine : {"auto", "numpy", "compiled"}
        "compiled": the chunked kernel (lengths, ground angle and coupler point scalars, 1-D theta2);
        "numpy": any broadcasting (a batch of designs), each sample by the same closed form
        (:func:`four_bar_nb`) in a compiled loop; "auto": "compiled" where it applies.

    Returns
    -------
    FourBarSolution, or a tuple of two for ``branch="both"``
        NaN where the linkage cannot be assembled.
    """
    _check_branch(branch, ("open", "crossed", "both"))
    branches = ("open", "crossed") if branch == "both" else (branch,)
    if engine not in ("auto", "numpy", "compiled"):
        raise ValueError(f"engine must be 'auto', 'numpy' or 'compiled', got {engine!r}")
    geom = [ground, crank, coupler, rocker, ground_angle]
    cpd = cpa = None
    if coupler_point is not None:
        cpd, cpa = coupler_point
        geom += [cpd, cpa]
    th2 = np.asarray(theta2, dtype=float)
    scalar_geom = all(np.ndim(v) == 0 for v in geom)
    shape = np.broadcast_shapes(th2.shape, np.shape(omega2), np.shape(alpha2))
    use = COMPILED and scalar_geom and shape == th2.shape and th2.ndim == 1 and engine != "numpy"
    if engine == "compiled" and not use:
        raise ValueError(
            "the compiled engine needs numba, scalar lengths/angles and a 1-D theta2 "
            "that omega2 and alpha2 broadcast to"
        )
    if use:
        sols = _fourbar_compiled(
            float(crank),
            float(coupler),
            float(rocker),
            float(ground),
            float(ground_angle),
            th2,
            omega2,
            alpha2,
            branches,
            None if cpd is None else float(cpd),
            None if cpa is None else float(cpa),
        )
    else:
        sols = []
        for br in branches:
            o = _fourbar_general(
                crank, coupler, rocker, ground, ground_angle, th2, omega2, alpha2, _FB_SIGN[br], cpd, cpa
            )
            sols.append(FourBarSolution(br, **o))
    return tuple(sols) if branch == "both" else sols[0]


# ============================================================================ slider-crank


@dataclass(frozen=True)
class SliderCrankSolution:
    """Offset slider-crank O2-A-B, the slider pin B on the line y = offset (O2 at the origin).

    Attributes
    ----------
    branch : {"right", "left"}
        The slider to the right (+x) or left of the crank pin.
    theta3, omega3, alpha3 : ndarray, shape (...)
        Connecting-rod angle (A->B, rad in (-pi, pi]), rad/s, rad/s².
    x, xdot, xddot : ndarray, shape (...)
        Slider position on its line (m), velocity (m/s), acceleration (m/s²).
    A, B : ndarray, shape (..., 2)
        Crank pin and slider pin, m.
    """

    branch: str
    theta3: np.ndarray
    omega3: np.ndarray
    alpha3: np.ndarray
    x: np.ndarray
    xdot: np.ndarray
    xddot: np.ndarray
    A: np.ndarray
    B: np.ndarray


def slider_crank(crank, rod, offset, theta2, omega2=0.0, alpha2=0.0, *, branch="right"):
    """Offset slider-crank driven by the crank (as :func:`kinematica.model.catalogue.slider_crank`).

    B is where the circle about A (radius b) meets the slider line
    (:func:`kinematica.kinematics.geometry.circle_line`): ``sin theta3 = (offset - a sin theta2)/b``,
    ``x = a cos theta2 + b cos theta3``, ``cos theta3 = ±sqrt(1 - sin² theta3)``; the rates from the
    derivatives of the loop.

    Parameters
    ----------
    crank, rod, offset : float or array_like
        a = |O2A|, b = |AB| and the height e of the slider line above O2, m.
    theta2, omega2, alpha2 : array_like, broadcasting
        Crank angle (rad), angular velocity (rad/s), angular acceleration (rad/s²).
    branch : {"right", "left"}

    Returns
    -------
    SliderCrankSolution
        NaN where the rod cannot reach the slider line.
    """
    _check_branch(branch, ("right", "left"))
    a, b, e, th2, w2, a2 = (np.asarray(v, dtype=float) for v in (crank, rod, offset, theta2, omega2, alpha2))
    sgn = 1.0 if branch == "right" else -1.0
    c2, s2 = np.cos(th2), np.sin(th2)
    with np.errstate(invalid="ignore", divide="ignore"):
        # B: where the circle about A (radius b) meets the slider line (0, e) + s (1, 0)
        x, _, _, _ = G.circle_line_xy(a * c2, a * s2, b, 0.0, e, 1.0, 0.0, sgn)
        c3, s3 = (x - a * c2) / b, (e - a * s2) / b
        w3 = -a * w2 * c2 / (b * c3)
        xd = -a * w2 * s2 - b * w3 * s3
        al3 = (a * w2 * w2 * s2 - a * a2 * c2 + b * w3 * w3 * s3) / (b * c3)
        xdd = -a * (a2 * s2 + w2 * w2 * c2) - b * (al3 * s3 + w3 * w3 * c3)
        th3 = np.arctan2(s3, c3)
    A = _vec(a * c2, a * s2)
    B = _vec(x, e + 0 * x)
    bad = ~np.isfinite(th3 + w3 + al3)
    out = [th3, w3, al3, x, xd, xdd, A, B]
    if np.any(bad):
        out = [np.where(bad[..., None] if v.ndim > bad.ndim else bad, np.nan, v) for v in out]
    return SliderCrankSolution(branch, *out)


@dataclass(frozen=True)
class SliderCrankInverseSolution:
    """A slider-crank driven by its slider (an engine): the crank's motion.

    Attributes
    ----------
    branch : {"above", "below"}
        The crank pin A to the left ("above") or right ("below") of the directed line O2->B.
    theta2, omega2, alpha2 : ndarray, shape (...)
        Crank angle (rad in (-pi, pi]), rad/s, rad/s².
    theta3, omega3, alpha3 : ndarray, shape (...)
        Connecting-rod angle (A->B), rad/s, rad/s².
    A, B : ndarray, shape (..., 2)
        Crank pin and slider pin, m.
    """

    branch: str
    theta2: np.ndarray
    omega2: np.ndarray
    alpha2: np.ndarray
    theta3: np.ndarray
    omega3: np.ndarray
    alpha3: np.ndarray
    A: np.ndarray
    B: np.ndarray


def slider_crank_inverse(crank, rod, offset, x, xdot=0.0, xddot=0.0, *, branch="above"):
    """The slider-crank with the slider driving the crank: crank angle and rates from x, ẋ, ẍ.

    The crank pin is where the circles about O2 (radius a) and about B = (x, offset) (radius
    b) meet (:func:`kinematica.kinematics.geometry.circle_circle`).
    The rates solve the derivatives of ``a e2 + b e3 = (x, offset)``; they are singular at the
    dead centres (crank and rod in line).

    Parameters
    ----------
    crank, rod, offset : float or array_like
        a, b, e, m (as :func:`slider_crank`).
    x, xdot, xddot : array_like, broadcasting
        Slider position (m), velocity (m/s), acceleration (m/s²).
    branch : {"above", "below"}
        A to the left (above) or right (below) of the directed line O2->B.

    Returns
    -------
    SliderCrankInverseSolution
        NaN where the slider is out of the crank's reach.
    """
    _check_branch(branch, ("above", "below"))
    a, b, e, x, xd, xdd = (np.asarray(v, dtype=float) for v in (crank, rod, offset, x, xdot, xddot))
    sgn = 1.0 if branch == "above" else -1.0
    with np.errstate(invalid="ignore", divide="ignore"):
        # A: where the circle about O2 (radius a) meets the circle about B (radius b), left of O2->B "above"
        Ax, Ay, _ = G.circle_circle_xy(0.0, 0.0, a, x, e, b, sgn)
        c2, s2 = Ax / a, Ay / a
        c3, s3 = (x - Ax) / b, (e - Ay) / b
        S = c2 * s3 - s2 * c3  # sin(theta3 - theta2)
        w2 = xd * c3 / (a * S)
        w3 = -xd * c2 / (b * S)
        Wx = xdd + a * w2 * w2 * c2 + b * w3 * w3 * c3
        Wy = a * w2 * w2 * s2 + b * w3 * w3 * s3
        al2 = (Wx * c3 + Wy * s3) / (a * S)
        al3 = -(Wx * c2 + Wy * s2) / (b * S)
        th2, th3 = np.arctan2(s2, c2), np.arctan2(s3, c3)
    out = [th2, w2, al2, th3, w3, al3, _vec(Ax, Ay), _vec(x, e + 0 * x)]
    bad = ~np.isfinite(th2 + w2 + al2)
    if np.any(bad):
        out = [np.where(bad[..., None] if v.ndim > bad.ndim else bad, np.nan, v) for v in out]
    return SliderCrankInverseSolution(branch, *out)


# ============================================================================ inverted slider-crank


@dataclass(frozen=True)
class InvertedSliderCrankSolution:
    """Inverted slider-crank: a block pinned at the crank pin A slides on a rocker pivoted at O4.

    Attributes
    ----------
    theta4, omega4, alpha4 : ndarray, shape (...)
        Angle of the rocker's slide line O4->A (rad in (-pi, pi]), rad/s, rad/s².
    s, sdot, sddot : ndarray, shape (...)
        Sliding distance |O4A| (m), the block's sliding velocity (m/s) and acceleration (m/s²)
        along the rocker.
    coriolis : ndarray, shape (..., 2)
        The Coriolis acceleration ``2 omega4 x v_slide`` of the block relative to the rocker,
        ``2 omega4 sdot`` along the rocker's normal (m/s²).
    A : ndarray, shape (..., 2)
        The crank pin (block), m (O2 at the origin).
    """

    theta4: np.ndarray
    omega4: np.ndarray
    alpha4: np.ndarray
    s: np.ndarray
    sdot: np.ndarray
    sddot: np.ndarray
    coriolis: np.ndarray
    A: np.ndarray


def inverted_slider_crank(ground, crank, theta2, omega2=0.0, alpha2=0.0, *, ground_angle=0.0):
    """Inverted slider-crank as :func:`kinematica.model.catalogue.inverted_slider_crank` lays it out.

    O2 at the origin, O4 at ``ground * (cos ground_angle, sin ground_angle)`` (``(ground, 0)`` by
    default); the slide line passes through O4.  With ``r = A - O4 = s e4``:
    ``s = |r|``, ``theta4 = atan2(r)``; ``v_A = sdot e4 + s omega4 n4`` and
    ``a_A = (sddot - s omega4²) e4 + (s alpha4 + 2 sdot omega4) n4`` (``n4 = i e4``).

    Parameters
    ----------
    ground, crank : float or array_like
        |O2O4| and |O2A|, m.
    theta2, omega2, alpha2 : array_like, broadcasting
        Crank angle (rad), rad/s, rad/s².
    ground_angle : float or array_like
        Angle of O2->O4, rad.

    Returns
    -------
    InvertedSliderCrankSolution
        NaN where A is at O4 (the rocker's angle is undefined).
    """
    g, a, th2, w2, a2, ga = (np.asarray(v, dtype=float) for v in (ground, crank, theta2, omega2, alpha2, ground_angle))
    c2, s2 = np.cos(th2), np.sin(th2)
    Ax, Ay = a * c2, a * s2
    rx, ry = Ax - g * np.cos(ga), Ay - g * np.sin(ga)
    with np.errstate(invalid="ignore", divide="ignore"):
        s = np.hypot(rx, ry)
        c4, s4 = rx / s, ry / s
        vx, vy = -a * w2 * s2, a * w2 * c2
        ax, ay = -a * (a2 * s2 + w2 * w2 * c2), a * (a2 * c2 - w2 * w2 * s2)
        sd = vx * c4 + vy * s4
        w4 = (vy * c4 - vx * s4) / s
        sdd = ax * c4 + ay * s4 + s * w4 * w4
        al4 = (ay * c4 - ax * s4 - 2 * sd * w4) / s
        th4 = np.arctan2(s4, c4)
        cor = 2 * w4 * sd
    out = [th4, w4, al4, s, sd, sdd, _vec(-cor * s4, cor * c4), _vec(Ax, Ay)]
    bad = ~(np.isfinite(th4 + w4 + al4) & (s > 0))
    if np.any(bad):
        out = [np.where(bad[..., None] if v.ndim > bad.ndim else bad, np.nan, v) for v in out]
    return InvertedSliderCrankSolution(*out)


# ============================================================================ crank-shaper


@dataclass(frozen=True)
class CrankShaperSolution:
    """The crank-shaper quick-return of :func:`kinematica.model.catalogue.crank_shaper`.

    Coordinates have the lever pivot O4 at the origin (the crank pivot O2 at (0, pivot_distance)).

    Attributes
    ----------
    lever : InvertedSliderCrankSolution
        The crank, block and slotted lever: the lever angle ``lever.theta4`` (of O4->A, which is
        O4->B), its rates, the block's sliding distance and velocity in the slot, the Coriolis term.
        Its ``A`` is relative to O4.
    ram : SliderCrankSolution
        The lever O4B as the crank of a slider-crank with the link BC and the ram C on
        ``y = ram_height``: the link angle ``ram.theta3`` and its rates, the ram position
        ``ram.x`` and its rates; ``ram.A`` is B, ``ram.B`` is C.
    """

    lever: InvertedSliderCrankSolution
    ram: SliderCrankSolution

    @property
    def theta_lever(self):
        """Lever angle, rad, shape (...)."""
        return self.lever.theta4

    @property
    def omega_lever(self):
        """rad/s, shape (...)."""
        return self.lever.omega4

    @property
    def alpha_lever(self):
        """rad/s², shape (...)."""
        return self.lever.alpha4

    @property
    def x(self):
        """Ram position, m, shape (...)."""
        return self.ram.x

    @property
    def xdot(self):
        """Ram velocity, m/s, shape (...)."""
        return self.ram.xdot

    @property
    def xddot(self):
        """Ram acceleration, m/s², shape (...)."""
        return self.ram.xddot


def crank_shaper(
    crank, pivot_distance, lever, link, ram_height, theta2, omega2=0.0, alpha2=0.0, *, branch="right", lever_offset=0.0
):
    """Crank-shaper (Whitworth slotted-lever) quick-return, composed of the closed forms above.

    The crank O2A (O2 at (0, pivot_distance) above the lever pivot O4 = origin) is an inverted
    slider-crank with the slotted lever; the lever O4B (``B`` at ``lever`` from O4, at
    ``lever_offset`` rad from the slot line) is then the crank of an offset slider-crank with the
    link BC and the ram C on the line ``y = ram_height``.

    Parameters
    ----------
    crank, pivot_distance, lever, link, ram_height : float or array_like
        |O2A|, |O2O4|, |O4B|, |BC| and the ram line's height above O4, m.
    theta2, omega2, alpha2 : array_like, broadcasting
        Crank angle (rad), rad/s, rad/s².
    branch : {"right", "left"}
        The ram to the right or left of B.
    lever_offset : float
        Angle of O4->B from the slot line, rad (0 in the catalogue).

    Returns
    -------
    CrankShaperSolution
    """
    lv = inverted_slider_crank(pivot_distance, crank, theta2, omega2, alpha2, ground_angle=-np.pi / 2)
    lv = InvertedSliderCrankSolution(
        lv.theta4,
        lv.omega4,
        lv.alpha4,
        lv.s,
        lv.sdot,
        lv.sddot,
        lv.coriolis,
        lv.A + np.array([0.0, 1.0]) * np.asarray(pivot_distance, float)[..., None],
    )
    ram = slider_crank(lever, link, ram_height, lv.theta4 + lever_offset, lv.omega4, lv.alpha4, branch=branch)
    return CrankShaperSolution(lv, ram)
