"""Recognising the classic mechanisms in a compiled model, and sweeping them by their closed forms.

:func:`recognize` says whether a :class:`~kinematica.model.Mechanism` is, topologically and
geometrically, a four-bar, an offset slider-crank (crank- or slider-driven), an inverted
slider-crank or the crank-shaper quick-return, whatever its bodies and joints are called;
:func:`closed_form_values` solves them at driver values from the closed forms of :mod:`.closed_form`;
:func:`~.sweep.solve_sweep` (``method="closed_form"``, or :func:`~.sweep.closed_form_sweep`) fills the
same :class:`~.results.KinematicResult` from it as every method.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..errors import KinematicaError
from ..model.mechanism import GROUND, AngleDriver, Mechanism, Prismatic, Revolute, TravelDriver
from . import closed_form as CF
from ._cache import cached
from .branches import SINGULAR_TOL
from .results import NEAR_SINGULAR, NOT_ASSEMBLED, OK

KINDS = ("four_bar", "slider_crank", "inverted_slider_crank", "crank_shaper")


@dataclass(frozen=True)
class ClassicMechanism:
    """What :func:`recognize` found.

    Attributes
    ----------
    kind : {"four_bar", "slider_crank", "inverted_slider_crank", "crank_shaper"}
    lengths : dict of str to float
        m.  four_bar: ground, crank, coupler, rocker (and coupler_point_distance when the coupler
        carries named points, the first of them); slider_crank: crank, rod, offset;
        inverted_slider_crank: ground, crank; crank_shaper: crank, pivot_distance, lever, link,
        ram_height.
    ground_angle : float
        Angle of the ground line, rad: O2->O4 (four-bar, inverted slider-crank, crank-shaper),
        the slider axis (slider-crank).
    branch : str
        The sketch's branch: four_bar "open"/"crossed"; slider_crank "right"/"left" (and for a
        slider-driven one the crank's "above"/"below" in ``branches``); inverted_slider_crank
        "positive" (the block on the rocker's side of O4 toward which the rocker's slide axis points) or
        "negative"; crank_shaper: the ram's "right"/"left".
    bodies : dict of str to str
        Role -> body name (crank, coupler, rocker; crank, rod, slider; crank, block, rocker;
        crank, block, lever, link, ram).
    joints : dict of str to str
        Role -> joint name (O2, A, B, O4, slide, ...).
    driver : str
        "crank" (an angle driver at the crank's ground pivot) or "slider" (a travel driver).
    assembly_keys : dict of str to str
        Dyad middle joint (the key of ``assembly={JOINT: "mirrored"}``) -> the branch it switches.
    geometry : dict
        Everything else the closed forms need (origins, sketch angles, axes), SI.
    """

    kind: str
    lengths: dict
    ground_angle: float
    branch: str
    bodies: dict
    joints: dict
    driver: str
    assembly_keys: dict = field(default_factory=dict)
    branches: dict = field(default_factory=dict)
    geometry: dict = field(default_factory=dict, repr=False)


def _cross(u, v):
    return u[0] * v[1] - u[1] * v[0]


def _sub(p, q):
    return (p[0] - q[0], p[1] - q[1])


def _ang(v):
    return math.atan2(v[1], v[0])


class _Topology:
    def __init__(self, mech):
        self.mech = mech
        self.rev = [e for e in mech.joints if isinstance(e, Revolute)]
        self.pri = [e for e in mech.joints if isinstance(e, Prismatic)]
        self.ok = len(self.rev) + len(self.pri) == len(mech.joints) and len(mech.drivers) == 1
        names = [e.name for e in mech.joints]
        self.ok = self.ok and len(set(names)) == len(names)  # no compound pins
        self.tol = 1e-9 * mech.characteristic_length

    def rev_between(self, i, j):
        found = [e for e in self.rev if {e.i, e.j} == {i, j}]
        return found[0] if len(found) == 1 else None

    def pri_between(self, i, j):
        found = [e for e in self.pri if {e.i, e.j} == {i, j}]
        return found[0] if len(found) == 1 else None

    def ground_pins(self):
        return [e for e in self.rev if GROUND in (e.i, e.j)]

    @staticmethod
    def other(e, b):
        return e.j if e.i == b else e.i


def _crank_driver(top, pins):
    """The angle driver at one of the ground pins: (driver, pin, crank body, sign)."""
    d = top.mech.drivers[0]
    if not isinstance(d, AngleDriver):
        return None
    for p in pins:
        if d.joint == p.name and {d.i, d.j} == {p.i, p.j}:
            crank = top.other(p, GROUND)
            return d, p, crank, (1.0 if d.j == crank else -1.0)
    return None


def _other_joint_at(top, body, exclude):
    """Sketch location of the crank's other pin (its line's far end)."""
    return [e for e in top.mech.joints if body in (e.i, e.j) and e.name not in exclude]


def _four_bar(top):
    m = top.mech
    if m.n_bodies != 3 or len(top.rev) != 4 or top.pri:
        return None
    gp = top.ground_pins()
    if len(gp) != 2:
        return None
    cd = _crank_driver(top, gp)
    if cd is None:
        return None
    d, p2, crank, sgn = cd
    p4 = gp[1] if gp[0] is p2 else gp[0]
    rocker = top.other(p4, GROUND)
    coupler = {b.index for b in m.bodies} - {crank, rocker}
    if len(coupler) != 1 or crank == rocker:
        return None
    coupler = coupler.pop()
    jA, jB = top.rev_between(crank, coupler), top.rev_between(coupler, rocker)
    if jA is None or jB is None:
        return None
    O2, O4, A, B = p2.at, p4.at, jA.at, jB.at
    a, b, c, g = (math.dist(*x) for x in ((O2, A), (A, B), (O4, B), (O2, O4)))
    if min(a, b, c, g) <= top.tol:
        return None
    open_ = _cross(_sub(O4, A), _sub(B, A)) > 0
    branch = "open" if open_ else "crossed"
    lengths = {"ground": g, "crank": a, "coupler": b, "rocker": c}
    return ClassicMechanism(
        "four_bar",
        lengths,
        _ang(_sub(O4, O2)),
        branch,
        {"crank": m.body_name(crank), "coupler": m.body_name(coupler), "rocker": m.body_name(rocker)},
        {"O2": p2.name, "A": jA.name, "B": jB.name, "O4": p4.name},
        "crank",
        {jB.name: "crossed" if open_ else "open"},
        {},
        {
            "O2": O2,
            "idx": (crank, coupler, rocker),
            "driver": (d, sgn),
            "pins": (p2, jA, jB, p4),
            "theta2_sketch": _ang(_sub(A, O2)),
        },
    )


def _slider_stage(top, pivot_body, pivot_pin, crank_body, exclude_bodies):
    """A crank (pivoted on pivot_body's pin) + rod + slider on a ground guide: the slider-crank part."""
    m = top.mech
    rods = [
        e
        for e in top.rev
        if crank_body in (e.i, e.j)
        and e is not pivot_pin
        and top.other(e, crank_body) not in exclude_bodies
        and top.other(e, crank_body) != GROUND
    ]
    if len(rods) != 1:
        return None
    jA = rods[0]
    rod = top.other(jA, crank_body)
    jBs = [e for e in top.rev if rod in (e.i, e.j) and e is not jA]
    if len(jBs) != 1:
        return None
    jB = jBs[0]
    slider = top.other(jB, rod)
    if slider == GROUND or slider in exclude_bodies or slider == crank_body:
        return None
    guide = top.pri_between(GROUND, slider)
    if guide is None:
        return None
    if len([e for e in m.joints if slider in (e.i, e.j)]) != 2 or len([e for e in m.joints if rod in (e.i, e.j)]) != 2:
        return None
    return jA, rod, jB, slider, guide


def _slider_crank(top):
    m = top.mech
    if m.n_bodies != 3 or len(top.rev) != 3 or len(top.pri) != 1:
        return None
    gp = top.ground_pins()
    if len(gp) != 1:
        return None
    p2 = gp[0]
    crank = top.other(p2, GROUND)
    st = _slider_stage(top, GROUND, p2, crank, set())
    if st is None:
        return None
    jA, rod, jB, slider, guide = st
    O2, A, B = p2.at, jA.at, jB.at
    u = guide.axis
    a, b = math.dist(O2, A), math.dist(A, B)
    if min(a, b) <= top.tol:
        return None
    e = _cross(u, _sub(B, O2))
    right = (B[0] - A[0]) * u[0] + (B[1] - A[1]) * u[1] > 0
    d = m.drivers[0]
    geo = {
        "O2": O2,
        "idx": (crank, rod, slider),
        "axis": u,
        "pins": (p2, jA, jB),
        "guide": guide,
        "theta2_sketch": _ang(_sub(A, O2)),
        "x_sketch": (B[0] - O2[0]) * u[0] + (B[1] - O2[1]) * u[1],
    }
    branches, keys = {}, {}
    if isinstance(d, AngleDriver):
        cd = _crank_driver(top, gp)
        if cd is None:
            return None
        geo["driver"] = (d, cd[3])
        drv = "crank"
        keys[jB.name] = "left" if right else "right"
    elif isinstance(d, TravelDriver) and d.joint == guide.name:
        geo["driver"] = (d, 1.0 if d.j == slider else -1.0)
        drv = "slider"
        above = _cross(_sub(B, O2), _sub(A, O2)) > 0
        branches["crank"] = "above" if above else "below"
        keys[jA.name] = "below" if above else "above"
    else:
        return None
    return ClassicMechanism(
        "slider_crank",
        {"crank": a, "rod": b, "offset": e},
        _ang(u),
        "right" if right else "left",
        {"crank": m.body_name(crank), "rod": m.body_name(rod), "slider": m.body_name(slider)},
        {"O2": p2.name, "A": jA.name, "B": jB.name, "slide": guide.name},
        drv,
        keys,
        branches,
        geo,
    )


def _isc_stage(top, gp):
    """Crank + block + rocker whose slide line passes through the rocker's pivot."""
    cd = _crank_driver(top, gp)
    if cd is None:
        return None
    d, p2, crank, sgn = cd
    others = [p for p in gp if p is not p2]
    if len(others) != 1:
        return None
    p4 = others[0]
    rocker = top.other(p4, GROUND)
    jAs = [e for e in top.rev if crank in (e.i, e.j) and e is not p2]
    if len(jAs) != 1:
        return None
    jA = jAs[0]
    block = top.other(jA, crank)
    if block in (GROUND, rocker):
        return None
    slide = top.pri_between(rocker, block)
    if slide is None or len([e for e in top.mech.joints if block in (e.i, e.j)]) != 2:
        return None
    O4, A = p4.at, jA.at
    u = slide.axis  # fixed in slide.i; rocker and block share the rotation, so in the sketch it is global
    if abs(_cross(u, _sub(A, O4))) > top.tol or math.dist(O4, A) <= top.tol:
        return None  # an offset slide: not this closed form
    positive = (A[0] - O4[0]) * u[0] + (A[1] - O4[1]) * u[1] > 0
    return d, sgn, p2, crank, jA, block, slide, p4, rocker, positive


def _inverted_slider_crank(top):
    m = top.mech
    if m.n_bodies != 3 or len(top.rev) != 3 or len(top.pri) != 1:
        return None
    gp = top.ground_pins()
    if len(gp) != 2:
        return None
    st = _isc_stage(top, gp)
    if st is None:
        return None
    d, sgn, p2, crank, jA, block, slide, p4, rocker, positive = st
    O2, O4, A = p2.at, p4.at, jA.at
    g, a = math.dist(O2, O4), math.dist(O2, A)
    if min(g, a) <= top.tol:
        return None
    return ClassicMechanism(
        "inverted_slider_crank",
        {"ground": g, "crank": a},
        _ang(_sub(O4, O2)),
        "positive" if positive else "negative",
        {"crank": m.body_name(crank), "block": m.body_name(block), "rocker": m.body_name(rocker)},
        {"O2": p2.name, "A": jA.name, "slide": slide.name, "O4": p4.name},
        "crank",
        {slide.name: "negative" if positive else "positive"},
        {},
        {
            "O2": O2,
            "O4": O4,
            "idx": (crank, block, rocker),
            "driver": (d, sgn),
            "pins": (p2, jA, p4),
            "theta2_sketch": _ang(_sub(A, O2)),
            "theta4_sketch": _ang(_sub(A, O4)),
        },
    )


def _crank_shaper(top):
    m = top.mech
    if m.n_bodies != 5 or len(top.rev) != 5 or len(top.pri) != 2:
        return None
    gp = top.ground_pins()
    if len(gp) != 2:
        return None
    st = _isc_stage(top, gp)
    if st is None:
        return None
    d, sgn, p2, crank, jA, block, slide, p4, lever, positive = st
    ss = _slider_stage(top, GROUND, p4, lever, {crank, block})
    if ss is None:
        return None
    jB, link, jC, ram, guide = ss
    O2, O4, A, B, C = p2.at, p4.at, jA.at, jB.at, jC.at
    a, dd, L, l = math.dist(O2, A), math.dist(O2, O4), math.dist(O4, B), math.dist(B, C)
    if min(a, dd, L, l) <= top.tol:
        return None
    u = guide.axis
    right = (C[0] - B[0]) * u[0] + (C[1] - B[1]) * u[1] > 0
    th4 = _ang(_sub(A, O4))
    return ClassicMechanism(
        "crank_shaper",
        {"crank": a, "pivot_distance": dd, "lever": L, "link": l, "ram_height": _cross(u, _sub(C, O4))},
        _ang(_sub(O4, O2)),
        "right" if right else "left",
        {
            "crank": m.body_name(crank),
            "block": m.body_name(block),
            "lever": m.body_name(lever),
            "link": m.body_name(link),
            "ram": m.body_name(ram),
        },
        {
            "O2": p2.name,
            "A": jA.name,
            "slot": slide.name,
            "O4": p4.name,
            "B": jB.name,
            "C": jC.name,
            "ram_guide": guide.name,
        },
        "crank",
        {slide.name: "lever flipped", jC.name: "left" if right else "right"},
        {"slot": "positive" if positive else "negative"},
        {
            "O2": O2,
            "O4": O4,
            "idx": (crank, block, lever, link, ram),
            "driver": (d, sgn),
            "pins": (p2, jA, p4, jB, jC),
            "axis": u,
            "theta2_sketch": _ang(_sub(A, O2)),
            "theta4_sketch": th4,
            "lever_offset": _ang(_sub(B, O4)) - th4,
            "x_sketch": (C[0] - O4[0]) * u[0] + (C[1] - O4[1]) * u[1],
        },
    )


def recognize(mech: Mechanism) -> ClassicMechanism | None:
    """Which classic mechanism *mech* is, with its dimensions and sketch branch; None if none.

    Recognised (any body and joint names, any placement and orientation of the ground):

    * ``four_bar``: three moving bodies and four pins, driven at a ground pivot;
    * ``slider_crank``: crank, rod and a slider on a ground guide, driven by the crank's angle or
      the slider's travel;
    * ``inverted_slider_crank``: a crank whose pin carries a block sliding on a pivoted rocker,
      the slide line through the rocker's pivot;
    * ``crank_shaper``: an inverted slider-crank whose rocker (the slotted lever) drives a ram on
      a ground guide through a link.

    Parameters
    ----------
    mech : Mechanism

    Returns
    -------
    ClassicMechanism or None
    """
    top = _Topology(mech)
    if not top.ok:
        return None
    for f in (_four_bar, _slider_crank, _inverted_slider_crank, _crank_shaper):
        found = f(top)
        if found is not None:
            return found
    return None


# ============================================================================ sweeps


def _rot(c, s, v):
    """Rotate the body-fixed (2,) vector v by the angles of cos c, sin s (arrays (n,)): (n, 2)."""
    return np.stack((c * v[0] - s * v[1], s * v[0] + c * v[1]), axis=-1)


class _Fill:
    """Writes bodies into q, qd, qdd from a point's motion and the body's rotation."""

    def __init__(self, mech, n):
        self.mech = mech
        self.q = np.empty((n, mech.nq))
        self.qd = np.empty((n, mech.nq))
        self.qdd = np.empty((n, mech.nq))

    def body(self, b, s_local, p, v, a, phi, w, al):
        """Body b, whose point at body coordinates s_local moves as p, v, a (n, 2), turned by phi (rad)."""
        n = self.q.shape[0]
        phi = np.broadcast_to(np.asarray(phi, float), (n,))
        w = np.broadcast_to(np.asarray(w, float), (n,))
        al = np.broadcast_to(np.asarray(al, float), (n,))
        As = _rot(np.cos(phi), np.sin(phi), s_local)
        perp = np.stack((-As[:, 1], As[:, 0]), axis=-1)
        sl = slice(3 * b, 3 * b + 2)
        self.q[:, sl] = p - As
        self.qd[:, sl] = v - w[:, None] * perp
        self.qdd[:, sl] = a - al[:, None] * perp + (w * w)[:, None] * As
        self.q[:, 3 * b + 2] = phi
        self.qd[:, 3 * b + 2] = w
        self.qdd[:, 3 * b + 2] = al


def _local(e, b):
    return e.s_i if e.i == b else e.s_j


def _rate_vec(v, n):
    return np.broadcast_to(np.asarray(v, float), (n,))


def _pt(p, n):
    return np.broadcast_to(np.asarray(p, float), (n, 2))


def _crank_input(desc, t):
    """t: the driver's (value, rate, second rate), arrays (n,)."""
    (d, sgn) = desc.geometry["driver"]
    f, fd, fdd = t
    phi2 = sgn * (f - d.offset)
    return phi2, desc.geometry["theta2_sketch"] + phi2, sgn * fd, sgn * fdd


def _rotate_pts(P, c, s):
    return np.stack((c * P[..., 0] - s * P[..., 1], s * P[..., 0] + c * P[..., 1]), axis=-1)


def _sweep_four_bar(desc, t, mirrored, fill):
    n = len(t[0])
    L, g = desc.lengths, desc.geometry
    O2 = np.asarray(g["O2"])
    crank, coupler, rocker = g["idx"]
    p2, jA, jB, p4 = g["pins"]
    phi2, th2, w2, a2 = _crank_input(desc, t)
    branch = desc.branch if not mirrored else ("crossed" if desc.branch == "open" else "open")
    s = CF.four_bar(
        L["ground"], L["crank"], L["coupler"], L["rocker"], th2, w2, a2, branch=branch, ground_angle=desc.ground_angle
    )
    A = s.A + O2
    vA = L["crank"] * np.stack((-np.sin(th2), np.cos(th2)), -1) * w2[:, None]
    aA = L["crank"] * (
        np.stack((-np.sin(th2), np.cos(th2)), -1) * a2[:, None]
        - np.stack((np.cos(th2), np.sin(th2)), -1) * (w2 * w2)[:, None]
    )
    th3_sk, th4_sk = _ang(_sub(jB.at, jA.at)), _ang(_sub(jB.at, p4.at))
    z = np.zeros(n)
    fill.body(crank, _local(p2, crank), _pt(p2.at, n), np.zeros((n, 2)), np.zeros((n, 2)), phi2, w2, a2)
    fill.body(coupler, _local(jA, coupler), A, vA, aA, s.theta3 - th3_sk, s.omega3, s.alpha3)
    fill.body(
        rocker,
        _local(p4, rocker),
        _pt(p4.at, n),
        np.zeros((n, 2)),
        np.zeros((n, 2)),
        s.theta4 - th4_sk,
        s.omega4,
        s.alpha4,
    )
    del z
    return np.abs(np.sin(s.transmission))


if CF.COMPILED:
    import numba as _nb

    @_nb.njit(cache=True, error_model="numpy", inline="always")
    def _put_body(q, qd, qdd, i, col, sx, sy, px, py, vx, vy, ax, ay, c, s, phi, w, al):  # pragma: no cover
        """_Fill.body for one sample: body at columns col.. whose point (sx, sy) moves as p, v, a,
        turned by phi (c, s = cos, sin phi).  Returns whether all 9 values are finite."""
        Asx, Asy = c * sx - s * sy, s * sx + c * sy
        q0, q1 = px - Asx, py - Asy
        d0, d1 = vx + w * Asy, vy - w * Asx
        ww = w * w
        e0, e1 = ax + al * Asy + ww * Asx, ay - al * Asx + ww * Asy
        q[i, col], q[i, col + 1], q[i, col + 2] = q0, q1, phi
        qd[i, col], qd[i, col + 1], qd[i, col + 2] = d0, d1, w
        qdd[i, col], qdd[i, col + 1], qdd[i, col + 2] = e0, e1, al
        return math.isfinite(q0 + q1 + phi + d0 + d1 + w + e0 + e1 + al)

    @_nb.njit(cache=True, error_model="numpy", nogil=True)
    def _four_bar_fill(
        c2a, s2a, phi2a, w2a, a2a, A, th, om, al, mu, B, geo, sk, loc, cols, tol, q, qd, qdd, sing, status
    ):  # pragma: no cover
        """The four-bar sweep's body coordinates from closed_form's kernel blocks in one pass: crank,
        coupler and rocker into q, qd, qdd (n, nq), the singularity measure |sin(transmission)| and
        the status; a sample with any non-finite value is NaN throughout.

        c2a, s2a : cos and sin of the crank angle (n,); A, th, om, al, mu, B : the kernel's blocks
        (rows, n) of one branch; geo = (a, b, c, d, cos gamma, sin gamma, O2x, O2y, O4x, O4y);
        sk = (cos, sin) of the sketch angles of the crank (O2->A), coupler (A->B) and rocker (O4->B),
        then those three angles; loc = body coordinates of O2 on the crank, A on the coupler, O4 on
        the rocker; cols = first q column of each body.
        """
        a, b, c, d, cg, sg = geo[0], geo[1], geo[2], geo[3], geo[4], geo[5]
        O2x, O2y, O4x, O4y = geo[6], geo[7], geo[8], geo[9]
        ib, ic = 1.0 / b, 1.0 / c
        th3s, th4s = sk[7], sk[8]
        nan = np.nan
        for i in range(q.shape[0]):
            c2, s2, w2, al2 = c2a[i], s2a[i], w2a[i], a2a[i]
            Ax, Ay, Bx, By = A[0, i], A[1, i], B[0, i], B[1, i]
            th3, th4, w3, w4, al3, al4 = th[0, i], th[1, i], om[0, i], om[1, i], al[0, i], al[1, i]
            vAx, vAy = -a * w2 * s2, a * w2 * c2
            aAx = -a * (al2 * s2 + w2 * w2 * c2)
            aAy = a * (al2 * c2 - w2 * w2 * s2)
            c3, s3 = (Bx - Ax) * ib, (By - Ay) * ib
            c4, s4 = (Bx - d * cg) * ic, (By - d * sg) * ic
            # the rotations from the sketch, and their cos and sin by composing with the sketch angles
            cph2, sph2 = c2 * sk[0] + s2 * sk[1], s2 * sk[0] - c2 * sk[1]
            cph3, sph3 = c3 * sk[2] + s3 * sk[3], s3 * sk[2] - c3 * sk[3]
            cph4, sph4 = c4 * sk[4] + s4 * sk[5], s4 * sk[4] - c4 * sk[5]
            ok = _put_body(
                q, qd, qdd, i, cols[0], loc[0], loc[1], O2x, O2y, 0.0, 0.0, 0.0, 0.0, cph2, sph2, phi2a[i], w2, al2
            )
            ok &= _put_body(
                q,
                qd,
                qdd,
                i,
                cols[1],
                loc[2],
                loc[3],
                O2x + Ax,
                O2y + Ay,
                vAx,
                vAy,
                aAx,
                aAy,
                cph3,
                sph3,
                th3 - th3s,
                w3,
                al3,
            )
            ok &= _put_body(
                q, qd, qdd, i, cols[2], loc[4], loc[5], O4x, O4y, 0.0, 0.0, 0.0, 0.0, cph4, sph4, th4 - th4s, w4, al4
            )
            m = abs(math.sin(mu[0, i]))
            if ok:
                sing[i] = m
                status[i] = OK if m >= tol else NEAR_SINGULAR
            else:
                sing[i] = nan
                status[i] = NOT_ASSEMBLED
                for k in range(q.shape[1]):
                    q[i, k] = nan
                    qd[i, k] = nan
                    qdd[i, k] = nan


def _four_bar_fast(desc, t, mirrored, mech):
    """q, qd, qdd, sing, status and the driver's (f, fd, fdd) of a four-bar sweep by _four_bar_fill."""
    n = len(t[0])
    L, g = desc.lengths, desc.geometry
    crank, coupler, rocker = g["idx"]
    p2, jA, jB, p4 = g["pins"]
    (d, sgn) = g["driver"]
    f, fd, fdd = (np.array(np.broadcast_to(np.asarray(x, float), (n,))) for x in t)
    phi2 = sgn * (f - d.offset)
    th2 = g["theta2_sketch"] + phi2
    w2, a2 = sgn * fd, sgn * fdd
    branch = desc.branch if not mirrored else ("crossed" if desc.branch == "open" else "open")
    ga = desc.ground_angle
    O2 = g["O2"]
    O4 = p4.at
    geo = np.array(
        [L["crank"], L["coupler"], L["rocker"], L["ground"], math.cos(ga), math.sin(ga), O2[0], O2[1], O4[0], O4[1]]
    )
    angs = (g["theta2_sketch"], _ang(_sub(jB.at, jA.at)), _ang(_sub(jB.at, p4.at)))
    sk = np.array([f(x) for x in angs for f in (math.cos, math.sin)] + list(angs))
    loc = np.array([*_local(p2, crank), *_local(jA, coupler), *_local(p4, rocker)], dtype=float)
    cols = np.array([3 * crank, 3 * coupler, 3 * rocker], dtype=np.int64)
    c2, s2 = np.cos(th2), np.sin(th2)
    A, (o,) = CF._fourbar_blocks(
        L["crank"], L["coupler"], L["rocker"], L["ground"], ga, th2, w2, a2, (branch,), None, None, c2, s2
    )
    q, qd, qdd = (np.empty((n, mech.nq)) for _ in range(3))
    sing, status = np.empty(n), np.empty(n, dtype=np.int8)
    _four_bar_fill(
        c2,
        s2,
        phi2,
        w2,
        a2,
        A,
        o["theta"],
        o["omega"],
        o["alpha"],
        o["transmission"],
        o["B"],
        geo,
        sk,
        loc,
        cols,
        SINGULAR_TOL,
        q,
        qd,
        qdd,
        sing,
        status,
    )
    return q, qd, qdd, sing, status, (f, fd, fdd)


def _slider_motion(sol_x, sol_xd, sol_xdd, e, origin, u):
    """World position, velocity, acceleration of a slider pin at x along u, e across it, from origin."""
    c, s = u
    P = np.stack((sol_x, e + 0 * sol_x), -1)
    V = np.stack((sol_xd, 0 * sol_xd), -1)
    Ac = np.stack((sol_xdd, 0 * sol_xdd), -1)
    return _rotate_pts(P, c, s) + np.asarray(origin), _rotate_pts(V, c, s), _rotate_pts(Ac, c, s)


def _sweep_slider_crank(desc, t, mirrored, fill):
    n = len(t[0])
    L, g = desc.lengths, desc.geometry
    O2 = np.asarray(g["O2"])
    crank, rod, slider = g["idx"]
    p2, jA, jB = g["pins"]
    u = g["axis"]
    gam = desc.ground_angle
    if desc.driver == "crank":
        phi2, th2, w2, a2 = _crank_input(desc, t)
        branch = desc.branch if not mirrored else ("left" if desc.branch == "right" else "right")
        s = CF.slider_crank(L["crank"], L["rod"], L["offset"], th2 - gam, w2, a2, branch=branch)
        th3, w3, a3 = s.theta3 + gam, s.omega3, s.alpha3
        x, xd, xdd = s.x, s.xdot, s.xddot
        sing = np.abs(np.cos(s.theta3))
    else:
        (d, sgn) = g["driver"]
        f, fd, fdd = t
        x, xd, xdd = g["x_sketch"] + sgn * f, sgn * fd, sgn * fdd
        br = desc.branches["crank"]
        if mirrored:
            br = "below" if br == "above" else "above"
        s = CF.slider_crank_inverse(L["crank"], L["rod"], L["offset"], x, xd, xdd, branch=br)
        th2, w2, a2 = s.theta2 + gam, s.omega2, s.alpha2
        phi2 = th2 - g["theta2_sketch"]
        th3, w3, a3 = s.theta3 + gam, s.omega3, s.alpha3
        # the dyad solver's measure for its RRR group (crank and rod about A)
        sing = np.abs(np.sin(s.theta3 - s.theta2))
    c2, s2 = np.cos(th2), np.sin(th2)
    a = L["crank"]
    A = O2 + a * np.stack((c2, s2), -1)
    vA = a * np.stack((-s2, c2), -1) * w2[:, None]
    aA = a * (np.stack((-s2, c2), -1) * a2[:, None] - np.stack((c2, s2), -1) * (w2 * w2)[:, None])
    PB, VB, AB = _slider_motion(x, xd, xdd, L["offset"], O2, u)
    th3_sk = _ang(_sub(jB.at, jA.at))
    zero2 = np.zeros((n, 2))
    fill.body(crank, _local(p2, crank), _pt(p2.at, n), zero2, zero2, phi2, w2, a2)
    fill.body(rod, _local(jA, rod), A, vA, aA, th3 - th3_sk, w3, a3)
    fill.body(slider, _local(jB, slider), PB, VB, AB, 0.0, 0.0, 0.0)
    return sing


def _sweep_isc_part(desc, t, mirrored, fill, crank, block, rocker, p2, jA, p4):
    """Crank, block and rocker; returns the rocker's angle of O4->A and its rates."""
    n = len(t[0])
    L, g = desc.lengths, desc.geometry
    O2 = np.asarray(g["O2"])
    phi2, th2, w2, a2 = _crank_input(desc, t)
    ground = L.get("ground", L.get("pivot_distance"))
    s = CF.inverted_slider_crank(ground, L["crank"], th2, w2, a2, ground_angle=desc.ground_angle)
    c2, s2 = np.cos(th2), np.sin(th2)
    a = L["crank"]
    A = O2 + s.A
    vA = a * np.stack((-s2, c2), -1) * w2[:, None]
    aA = a * (np.stack((-s2, c2), -1) * a2[:, None] - np.stack((c2, s2), -1) * (w2 * w2)[:, None])
    phi4 = s.theta4 - g["theta4_sketch"] + (np.pi if mirrored else 0.0)
    zero2 = np.zeros((n, 2))
    fill.body(crank, _local(p2, crank), _pt(p2.at, n), zero2, zero2, phi2, w2, a2)
    fill.body(block, _local(jA, block), A, vA, aA, phi4, s.omega4, s.alpha4)
    fill.body(rocker, _local(p4, rocker), _pt(p4.at, n), zero2, zero2, phi4, s.omega4, s.alpha4)
    return s, phi4


def _sweep_isc(desc, t, mirrored, fill):
    g = desc.geometry
    s, _ = _sweep_isc_part(desc, t, mirrored, fill, *g["idx"], *g["pins"])
    return np.where(np.isfinite(s.theta4), 1.0, np.nan)


def _sweep_shaper(desc, t, modes, fill):
    L, g = desc.lengths, desc.geometry
    crank, block, lever, link, ram = g["idx"]
    p2, jA, p4, jB, jC = g["pins"]
    slot, cj = desc.joints["slot"], desc.joints["C"]
    flip = modes.get(slot) == "mirrored"
    s, phi4 = _sweep_isc_part(desc, t, flip, fill, crank, block, lever, p2, jA, p4)
    u = g["axis"]
    eta = _ang(u)
    th_lever = _ang(_sub(jB.at, p4.at)) + phi4  # angle of O4->B
    branch = desc.branch
    if modes.get(cj) == "mirrored":
        branch = "left" if branch == "right" else "right"
    r = CF.slider_crank(L["lever"], L["link"], L["ram_height"], th_lever - eta, s.omega4, s.alpha4, branch=branch)
    O4 = np.asarray(g["O4"])
    cl, sl_ = np.cos(th_lever), np.sin(th_lever)
    Lv = L["lever"]
    w4, a4 = s.omega4, s.alpha4
    B = O4 + Lv * np.stack((cl, sl_), -1)
    vB = Lv * np.stack((-sl_, cl), -1) * w4[:, None]
    aB = Lv * (np.stack((-sl_, cl), -1) * a4[:, None] - np.stack((cl, sl_), -1) * (w4 * w4)[:, None])
    PC, VC, AC = _slider_motion(r.x, r.xdot, r.xddot, L["ram_height"], O4, u)
    th5_sk = _ang(_sub(jC.at, jB.at))
    fill.body(link, _local(jB, link), B, vB, aB, r.theta3 + eta - th5_sk, r.omega3, r.alpha3)
    fill.body(ram, _local(jC, ram), PC, VC, AC, 0.0, 0.0, 0.0)
    return np.fmin(np.where(np.isfinite(s.theta4), 1.0, np.nan), np.abs(np.cos(r.theta3)))


def closed_form_values(mech: Mechanism, drive, mirrored) -> tuple:
    """The closed form of a classic mechanism at driver values (the engine of ``method="closed_form"``).

    Parameters
    ----------
    mech : Mechanism
        One that :func:`recognize` accepts.
    drive : ndarray, shape (1, 3, n)
        The driver's value (rad or m), rate and second rate.
    mirrored : sequence of bool
        Per assembly key of ``recognize(mech).assembly_keys`` (in order): the other branch.

    Returns
    -------
    q, qd, qdd : ndarray, shape (n, nq)
        Rotations from the sketch (not unwrapped); NaN rows where a sample cannot be assembled.
    singularity : ndarray, shape (n,)
    """
    desc = classic_description(mech)
    if desc is None:
        raise KinematicaError(
            f"{mech.name!r} is not a four-bar, slider-crank, inverted slider-crank or crank-shaper "
            "that the closed forms solve; use solve_sweep"
        )
    drv = tuple(np.ascontiguousarray(drive[0, k], dtype=float) for k in range(3))
    keys = list(desc.assembly_keys)
    if desc.kind == "four_bar" and CF.COMPILED:
        q, qd, qdd, sing, _, _ = _four_bar_fast(desc, drv, bool(mirrored[0]), mech)
        return q, qd, qdd, sing
    fill = _Fill(mech, len(drv[0]))
    with np.errstate(invalid="ignore", divide="ignore"):
        if desc.kind == "four_bar":
            sing = _sweep_four_bar(desc, drv, bool(mirrored[0]), fill)
        elif desc.kind == "slider_crank":
            sing = _sweep_slider_crank(desc, drv, bool(mirrored[0]), fill)
        elif desc.kind == "inverted_slider_crank":
            sing = _sweep_isc(desc, drv, bool(mirrored[0]), fill)
        else:
            modes = {k: ("mirrored" if m else "as_sketched") for k, m in zip(keys, mirrored)}
            sing = _sweep_shaper(desc, drv, modes, fill)
    q, qd, qdd = fill.q, fill.qd, fill.qdd
    bad = ~np.all(np.isfinite(q), axis=1)  # (velocities at an exactly singular pose: see branches.py)
    sing = np.where(bad, np.nan, sing)
    q[bad] = qd[bad] = qdd[bad] = np.nan
    return q, qd, qdd, sing


def classic_description(mech: Mechanism):
    """What :func:`recognize` makes of *mech* (cached per mechanism), or None."""
    return cached(mech, "classic", lambda: recognize(mech))
