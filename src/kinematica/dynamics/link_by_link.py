"""Inverse dynamics link by link: the matrix form of Williams' course notes (seeds/001).

An independent Newton–Euler formulation of the classic mechanisms, written the way the
textbook writes it.  Links are numbered 1 (the ground), 2 (the crank), 3 (the coupler or
connecting rod), 4 (the rocker or slider); ``F_ij`` is the force of link *i* on link *j*
(so ``F_ji = -F_ij``), ``r_ij`` the vector from the centre of gravity ``G_j`` of link *j*
to its joint with link *i*.  Each moving link gives

    sum F = m a_G            (two rows)
    sum M_G = I_G alpha       (one row; dropped for a slider)

with the unknown joint forces and the input torque ``tau2`` (on the crank) on the left,
and the inertial terms, gravity and the given external forces and moments on the right:
``[A]{v} = {b}``, solved per sample.  The unknowns are

* single rotating link: ``F12x, F12y, tau2`` (3 × 3);
* four-bar: ``F21x, F21y, F32x, F32y, F43x, F43y, F14x, F14y, tau2`` (9 × 9);
* slider-crank: ``F21x, F21y, F32x, F32y, F43x, F43y, F14y, tau2`` (8 × 8): the slider's
  friction ``F14x = mu' F14y`` (Coulomb, ``mu' = -mu sgn(v) sgn(F14y)``) eliminates one unknown
  and the slider's moment equation is dropped (it only places the normal force; the couple
  ``M14`` of the guide on the slider is computed from it afterwards).  For a guide that is not
  horizontal, ``x``/``y`` of ``F14`` in the unknowns mean along/normal to the guide.

The kinematics come from the closed forms of :mod:`kinematica.kinematics.closed_form`
(``source="closed_form"``, the default: nothing of the Cartesian solver is used) or from a
solved :class:`~kinematica.kinematics.results.KinematicResult` (``source="solver"``).
The results equal those of the Lagrange multipliers (:func:`kinematica.dynamics.inverse_dynamics`)
to round-off.

This module is a cross-check **by design**: it is the seeds' own method, kept independent of
:mod:`kinematica.dynamics.inverse` (its own equations, its own unknowns, kinematics from the closed
forms), so that the tests can compare two formulations.  Do not route it through
:func:`~kinematica.dynamics.inverse_dynamics`; code that needs the joint forces and the driving
torque of a swept mechanism calls that function instead.

Supported loads: gravity, :class:`~kinematica.model.mechanism.PointForce`,
:class:`~kinematica.model.mechanism.BodyTorque`, and Coulomb friction
(:class:`~kinematica.model.mechanism.JointFriction`) at the slider's guide.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import KinematicaError
from ..kinematics import closed_form as CF
from ..kinematics.classic import recognize
from ..kinematics.results import KinematicResult
from ..model.mechanism import AngleDriver, BodyTorque, JointFriction, Mechanism, PointForce, Revolute
from .system import check_masses

__all__ = [
    "LinkByLinkResult",
    "link_by_link",
    "single_link_forces",
    "four_bar_forces",
    "slider_crank_forces",
    "single_link_system",
    "four_bar_system",
    "slider_crank_system",
    "solve_system",
]


def _cross(a, b):
    return a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]


def _perp(v):
    return np.stack((-v[..., 1], v[..., 0]), axis=-1)


def _rot(ang, v):
    """Rotate body-fixed vectors v (2,) or (n, 2) by angles (n,)."""
    c, s = np.cos(ang), np.sin(ang)
    v = np.asarray(v, dtype=float)
    return np.stack((c * v[..., 0] - s * v[..., 1], s * v[..., 0] + c * v[..., 1]), axis=-1)


@dataclass(frozen=True)
class LinkByLinkResult:
    """The link-by-link system and its solution over samples.

    Attributes
    ----------
    kind : {"single_link", "four_bar", "slider_crank"}
    t : ndarray, shape (n,)
        Times, s.
    unknowns : tuple of str
        Names of the entries of ``{v}`` (``"F21x"``, ..., ``"tau2"``).
    matrix : ndarray, shape (n, k, k)
        ``[A]``, dimensionless and m.
    rhs : ndarray, shape (n, k)
        ``{b}``, N and N·m.
    solution : ndarray, shape (n, k)
        ``{v}``, N and N·m.
    vectors : dict
        ``r_ij`` (``"r12"``, ``"r32"``, ...), the centres' accelerations ``"aG2"``, ... (n, 2),
        and ``"alpha2"``, ... (n,).
    joints : dict
        Textbook force name (``"F21"``, ``"F32"``, ...) -> (joint name, the body it acts on) in the
        mechanism, for comparisons with :meth:`ForceResult.joint_force`.
    pivots : dict
        Current position of each joint with the ground, (n, 2) m: ``"O2"``, ``"O4"`` or the
        slider's guide point ``"Q4"``.
    M14 : ndarray, shape (n,) or None
        Slider-crank: the couple of the guide on the slider, N·m (from the slider's moment equation).
    friction_sign : ndarray, shape (n,) or None
        Slider-crank: ``mu'`` with ``F14x = mu' F14y``.
    """

    kind: str
    t: np.ndarray
    unknowns: tuple
    matrix: np.ndarray
    rhs: np.ndarray
    solution: np.ndarray
    vectors: dict
    joints: dict
    pivots: dict
    M14: np.ndarray | None = None
    friction_sign: np.ndarray | None = None
    guide_axis: tuple | None = None

    def __getitem__(self, name: str) -> np.ndarray:
        """``"tau2"`` (n,); ``"F32x"`` (n,); ``"F32"`` (n, 2) global components; ``"F23"`` = -``"F32"``."""
        if name in self.unknowns and not name.startswith("F14") or name == "tau2":
            return self.solution[:, self.unknowns.index(name)]
        if len(name) == 4 and name[0] == "F" and name[3] in "xy":
            return self[name[:3]][:, "xy".index(name[3])]
        if len(name) == 3 and name[0] == "F":
            i, j = name[1], name[2]
            if f"F{i}{j}x" in self.unknowns or f"F{i}{j}y" in self.unknowns:
                return self._pair(f"F{i}{j}")
            if f"F{j}{i}x" in self.unknowns or f"F{j}{i}y" in self.unknowns:
                return -self._pair(f"F{j}{i}")
        raise KeyError(f"no force or effort named {name!r}; the unknowns are {', '.join(self.unknowns)}")

    def _pair(self, key):
        if key == "F14" and self.kind == "slider_crank":
            N = self.solution[:, self.unknowns.index("F14y")]
            u = np.asarray(self.guide_axis, dtype=float)
            n = np.array([-u[1], u[0]])
            return N[:, None] * (n + self.friction_sign[:, None] * u)
        k = self.unknowns.index(key + "x")
        return self.solution[:, k : k + 2]

    @property
    def input_torque(self) -> np.ndarray:
        """``tau2``: the torque of the motor on the crank, N·m, shape (n,)."""
        return self["tau2"]

    @property
    def shaking_force(self) -> np.ndarray:
        """Net force of the moving links on the frame, N, shape (n, 2)."""
        if self.kind == "single_link":
            return self["F21"]
        return self["F21"] + self["F41"]

    def shaking_moment(self, about=(0.0, 0.0)) -> np.ndarray:
        """Moment of all the forces on the frame about a point (m), the motor's reaction
        ``-tau2`` included, N·m, shape (n,)."""
        P = np.asarray(about, dtype=float)
        M = -self["tau2"] + _cross(self.pivots["O2"] - P, self["F21"])
        if self.kind == "four_bar":
            M = M + _cross(self.pivots["O4"] - P, self["F41"])
        elif self.kind == "slider_crank":
            M = M + _cross(self.pivots["Q4"] - P, self["F41"]) - self.M14
        return M


# ------------------------------------------------------------------ the textbook systems


def _rows(n, k):
    return np.zeros((n, k, k)), np.zeros((n, k))


def _moment_coeffs(r):
    """Coefficients of (Fx, Fy) in r × F: (-r_y, r_x)."""
    return -r[..., 1], r[..., 0]


def solve_system(A, b):
    """``{v} = [A]^-1 {b}`` per sample, shape (n, k)."""
    return np.linalg.solve(A, b[..., None])[..., 0]


def single_link_system(r12, m, I, aG, alpha, g=(0.0, -9.81), FE=0.0, rE=0.0, ME=0.0):
    """``[A]``, ``{b}`` of a single link pinned to the ground, unknowns ``F12x, F12y, tau2``.

    Parameters
    ----------
    r12 : (n, 2)
        From the centre of gravity to the pivot, m.
    m, I : float
        Mass (kg), moment of inertia about the centre (kg·m²).
    aG : (n, 2), alpha : (n,)
        Acceleration of the centre (m/s²), angular acceleration (rad/s²).
    g : (2,)
        Gravitational acceleration, m/s².
    FE, rE, ME : (n, 2), (n, 2), (n,)
        Resultant external force (N), from the centre to its point (m), external moment (N·m).
    """
    r12 = np.asarray(r12, float)
    n = r12.shape[0]
    A, b = _rows(n, 3)
    FE = np.broadcast_to(np.asarray(FE, float), (n, 2))
    rE = np.broadcast_to(np.asarray(rE, float), (n, 2))
    A[:, 0, 0] = A[:, 1, 1] = 1.0
    A[:, 2, 0], A[:, 2, 1] = _moment_coeffs(r12)
    A[:, 2, 2] = 1.0
    b[:, :2] = m * (np.asarray(aG, float) - np.asarray(g, float)) - FE
    b[:, 2] = I * np.asarray(alpha, float) - _cross(rE, FE) - ME
    return A, b


def _link_rows(A, b, row, col_in, r_in, col_out, r_out, m, I, aG, alpha, g, FE, MEt, moment=True):
    """Rows of one link: ``-F_in + F_out = m (aG - g) - FE``; ``-r_in × F_in + r_out × F_out = I alpha - ME``.

    ``F_in`` is the force of this link on the previous one (unknown at ``col_in``), ``F_out``
    the force of the next link on this one (unknown at ``col_out``; None when eliminated).
    """
    if col_in is not None:
        A[:, row, col_in] = -1.0
        A[:, row + 1, col_in + 1] = -1.0
    if col_out is not None:
        A[:, row, col_out] = 1.0
        A[:, row + 1, col_out + 1] = 1.0
    b[:, row : row + 2] = m * (aG - np.asarray(g, float)) - FE
    if moment:
        cx, cy = _moment_coeffs(r_in)
        A[:, row + 2, col_in], A[:, row + 2, col_in + 1] = -cx, -cy
        if col_out is not None:
            cx, cy = _moment_coeffs(r_out)
            A[:, row + 2, col_out], A[:, row + 2, col_out + 1] = cx, cy
        b[:, row + 2] = I * alpha - MEt


def _ext(n, ext, k):
    """External resultant force (n, 2) and moment about the centre (n,) of link k from ``ext``."""
    if ext is None or k not in ext:
        return np.zeros((n, 2)), np.zeros(n)
    F, M = ext[k]
    return np.broadcast_to(np.asarray(F, float), (n, 2)), np.broadcast_to(np.asarray(M, float), (n,))


def _pinned_links(A, b, n, links, r, m, I, aG, alpha, g, ext):
    """The three Newton–Euler rows of each link pinned at both ends: ``links`` holds (first row,
    link number k, column of the force in, its r key, column of the force out, its r key)."""
    for row, k, cin, rin, cout, rout in links:
        FE, ME = _ext(n, ext, k)
        _link_rows(
            A,
            b,
            row,
            cin,
            np.asarray(r[rin], float),
            cout,
            np.asarray(r[rout], float),
            m[k - 2],
            I[k - 2],
            np.asarray(aG[k - 2], float),
            np.asarray(alpha[k - 2], float),
            g,
            FE,
            ME,
        )


def four_bar_system(r, m, I, aG, alpha, g=(0.0, -9.81), ext=None):
    """``[A]``, ``{b}`` of the four-bar (Williams' 9 × 9 system).

    Parameters
    ----------
    r : dict
        ``r12, r32`` (crank), ``r23, r43`` (coupler), ``r34, r14`` (rocker), each (n, 2), m.
    m, I : sequence of 3 floats
        Masses (kg) and centroidal inertias (kg·m²) of links 2, 3, 4.
    aG : sequence of 3 arrays (n, 2); alpha : sequence of 3 arrays (n,)
    g : (2,)
    ext : dict, optional
        Link number (2, 3, 4) -> (resultant external force (n, 2), its moment about the link's
        centre, the external couples included (n,)).

    Returns
    -------
    A : (n, 9, 9), b : (n, 9)
        Unknowns ``F21x, F21y, F32x, F32y, F43x, F43y, F14x, F14y, tau2``.
    """
    n = np.asarray(r["r12"]).shape[0]
    A, b = _rows(n, 9)
    _pinned_links(
        A,
        b,
        n,
        ((0, 2, 0, "r12", 2, "r32"), (3, 3, 2, "r23", 4, "r43"), (6, 4, 4, "r34", 6, "r14")),
        r,
        m,
        I,
        aG,
        alpha,
        g,
        ext,
    )
    A[:, 2, 8] = 1.0
    return A, b


def slider_crank_system(r, m, I, aG, alpha, g=(0.0, -9.81), ext=None, mu_signed=0.0, axis=(1.0, 0.0)):
    """``[A]``, ``{b}`` of the slider-crank (Williams' 8 × 8 system with the slider's friction).

    ``r`` holds ``r12, r32, r23, r43``; ``m``, ``I``, ``aG``, ``alpha`` as for
    :func:`four_bar_system` (the slider's ``I`` and ``alpha`` are not used).  ``mu_signed``
    (scalar or (n,)) is ``mu'`` of ``F14 = F14y (n + mu' u)`` with ``u`` the guide's ``axis``
    and ``n`` its normal (90° counter-clockwise); for a horizontal guide ``F14x = mu' F14y``.

    Returns
    -------
    A : (n, 8, 8), b : (n, 8)
        Unknowns ``F21x, F21y, F32x, F32y, F43x, F43y, F14y, tau2``.
    """
    n = np.asarray(r["r12"]).shape[0]
    A, b = _rows(n, 8)
    _pinned_links(A, b, n, ((0, 2, 0, "r12", 2, "r32"), (3, 3, 2, "r23", 4, "r43")), r, m, I, aG, alpha, g, ext)
    FE, _ = _ext(n, ext, 4)
    _link_rows(A, b, 6, 4, None, None, None, m[2], 0.0, np.asarray(aG[2], float), 0.0, g, FE, 0.0, moment=False)
    u = np.asarray(axis, float)
    nrm = np.array([-u[1], u[0]])
    mu = np.broadcast_to(np.asarray(mu_signed, float), (n,))
    A[:, 6, 6] = nrm[0] + mu * u[0]
    A[:, 7, 6] = nrm[1] + mu * u[1]
    A[:, 2, 7] = 1.0
    return A, b


# ------------------------------------------------------------------ from a mechanism


def _inputs(mech, desc, res, t):
    """Crank angle (absolute), speed, acceleration at the samples."""
    d, sgn = desc.geometry["driver"]
    if res is not None:
        k = list(mech.drivers).index(d)
        f, fd, fdd = res.inputs[:, k], res.input_rates[:, k], res.input_rates2[:, k]
    else:
        f, fd, fdd = d.motion.evaluate(t)
    return desc.geometry["theta2_sketch"] + sgn * (f - d.offset), sgn * fd, sgn * fdd


def _prepare(obj, t):
    if isinstance(obj, KinematicResult):
        return obj.mechanism, obj, np.asarray(obj.t, float)
    if isinstance(obj, Mechanism):
        if t is None:
            from ..kinematics.sweep import sweep_times

            t = sweep_times(obj)
        return obj, None, np.atleast_1d(np.asarray(t, dtype=float))
    raise TypeError(f"expected a Mechanism or a KinematicResult, got {type(obj).__name__}")


def _branch(mech, desc, res, flip):
    modes = dict(res.assembly) if res is not None else dict(mech.spec.analysis.assembly)
    mirrored = any(modes.get(k) == "mirrored" for k in desc.assembly_keys)
    return flip(desc.branch) if mirrored else desc.branch


class _Link:
    """A moving link's motion about one of its joints P: the centre and external loads follow."""

    def __init__(self, body, P_sketch, theta_sketch, P, aP, theta, omega, alpha):
        self.body = body
        self.P_sketch = np.asarray(P_sketch, float)
        self.theta_sketch = theta_sketch
        self.P, self.aP = P, aP
        self.phi = theta - theta_sketch
        self.omega, self.alpha = omega, alpha

    def point(self, sketch_point):
        """Position (n, 2) and the vector from P of a body point given in the sketch."""
        rel = _rot(self.phi, np.asarray(sketch_point, float) - self.P_sketch)
        return self.P + rel, rel

    def accel(self, sketch_point):
        p, rel = self.point(sketch_point)
        return self.aP + self.alpha[:, None] * _perp(rel) - (self.omega**2)[:, None] * rel

    @property
    def cg_sketch(self):
        b = self.body
        cg = b.cg if b.cg is not None else (0.0, 0.0)
        return (b.origin[0] + cg[0], b.origin[1] + cg[1])

    @property
    def G(self):
        return self.point(self.cg_sketch)[0]

    @property
    def aG(self):
        return self.accel(self.cg_sketch)


def _loads(mech, links, t, n):
    """External resultant force and moment about the centre per link number; and the friction."""
    by_body = {lk.body.index: (num, lk) for num, lk in links.items()}
    ext = {num: [np.zeros((n, 2)), np.zeros(n)] for num in links}
    friction = []
    for ld in mech.loads:
        if isinstance(ld, PointForce):
            num, lk = by_body[ld.body]
            b = mech.bodies[ld.body]
            sk = (b.origin[0] + ld.local[0], b.origin[1] + ld.local[1])
            P, _ = lk.point(sk)
            if ld.value is not None:
                F = np.broadcast_to(np.asarray(ld.value, float), (n, 2))
            else:
                F = np.stack([np.broadcast_to(f.evaluate(t)[0], (n,)) for f in ld.function], axis=-1)
            if ld.frame == "body":
                F = _rot(lk.phi, F)
            ext[num][0] = ext[num][0] + F
            ext[num][1] = ext[num][1] + _cross(P - lk.G, F)
        elif isinstance(ld, BodyTorque):
            num, _ = by_body[ld.body]
            tau = ld.value if ld.value is not None else ld.function.evaluate(t)[0]
            ext[num][1] = ext[num][1] + tau
        elif isinstance(ld, JointFriction):
            friction.append(ld)
        else:
            raise KinematicaError(
                f"the link-by-link method takes gravity, point forces, torques and slider "
                f"friction; the load {ld.name!r} is a {type(ld).__name__}"
            )
    return {k: tuple(v) for k, v in ext.items()}, friction


def _check_input(t, n):
    return np.broadcast_to(np.asarray(t, float), (n,))


def single_link_forces(obj, t=None, *, source="closed_form") -> LinkByLinkResult:
    """The single rotating link (one body pinned to the ground, driven at the pin).

    Parameters
    ----------
    obj : Mechanism or KinematicResult
        With a Mechanism, the samples are the times *t* (default: its sweep).
    source : {"closed_form", "solver"}
        Where the link's motion comes from: the driver's motion, or the result's coordinates.
    """
    mech, res, t = _prepare(obj, t)
    check_masses(mech)
    if (
        mech.n_bodies != 1
        or len(mech.joints) != 1
        or not isinstance(mech.joints[0], Revolute)
        or len(mech.drivers) != 1
        or not isinstance(mech.drivers[0], AngleDriver)
    ):
        raise KinematicaError(f"{mech.name!r} is not a single link pinned to the ground and driven at the pin")
    pin, d = mech.joints[0], mech.drivers[0]
    body = mech.bodies[0]
    sgn = 1.0 if d.j == body.index else -1.0
    n = len(t)
    if source == "solver":
        if res is None:
            raise KinematicaError("source='solver' needs a KinematicResult")
        phi, w, al = res.q[:, 2], res.qd[:, 2], res.qdd[:, 2]
    else:
        if res is not None:
            f, fd, fdd = res.inputs[:, 0], res.input_rates[:, 0], res.input_rates2[:, 0]
        else:
            f, fd, fdd = d.motion.evaluate(t)
        phi, w, al = sgn * (f - d.offset), sgn * fd, sgn * fdd
    P = np.broadcast_to(np.asarray(pin.at, float), (n, 2))
    lk = _Link(body, pin.at, 0.0, P, np.zeros((n, 2)), _check_input(phi, n), _check_input(w, n), _check_input(al, n))
    ext, fr = _loads(mech, {2: lk}, t, n)
    if fr:
        raise KinematicaError("friction is not supported by the single-link method")
    G = lk.G
    A, b = single_link_system(P - G, body.mass, body.inertia, lk.aG, lk.alpha, mech.gravity, ext[2][0], 0.0, ext[2][1])
    v = solve_system(A, b)
    names = ("F12x", "F12y", "tau2")
    return LinkByLinkResult(
        "single_link",
        t,
        names,
        A,
        b,
        v,
        {"r12": P - G, "aG2": lk.aG, "alpha2": lk.alpha},
        {"F12": (pin.name, body.name)},
        {"O2": P},
    )


def four_bar_forces(obj, t=None, *, source="closed_form") -> LinkByLinkResult:
    """The four-bar's joint forces and input torque by Williams' 9 × 9 system.

    Parameters
    ----------
    obj : Mechanism or KinematicResult
        A four-bar that :func:`kinematica.kinematics.classic.recognize` accepts, with masses.
    t : array_like, optional
        Times (s) when *obj* is a Mechanism.
    source : {"closed_form", "solver"}
        ``closed_form``: link angles, speeds and accelerations from
        :func:`kinematica.kinematics.closed_form.four_bar` and the driver's motion;
        ``solver``: from the result's coordinates.
    """
    mech, res, t = _prepare(obj, t)
    check_masses(mech)
    desc = recognize(mech)
    if desc is None or desc.kind != "four_bar":
        raise KinematicaError(f"{mech.name!r} is not a four-bar driven at its crank")
    n = len(t)
    crank, coupler, rocker = desc.geometry["idx"]
    p2, jA, jB, p4 = desc.geometry["pins"]
    O2, O4 = np.asarray(p2.at, float), np.asarray(p4.at, float)
    sk = {
        "2": math.atan2(jA.at[1] - p2.at[1], jA.at[0] - p2.at[0]),
        "3": math.atan2(jB.at[1] - jA.at[1], jB.at[0] - jA.at[0]),
        "4": math.atan2(jB.at[1] - p4.at[1], jB.at[0] - p4.at[0]),
    }
    if source == "solver":
        if res is None:
            raise KinematicaError("source='solver' needs a KinematicResult")
        th = {k: res.q[:, 3 * b + 2] + sk[k] for k, b in zip("234", (crank, coupler, rocker))}
        om = {k: res.qd[:, 3 * b + 2] for k, b in zip("234", (crank, coupler, rocker))}
        al = {k: res.qdd[:, 3 * b + 2] for k, b in zip("234", (crank, coupler, rocker))}
    elif source == "closed_form":
        th2, w2, a2 = _inputs(mech, desc, res, t)
        L = desc.lengths
        branch = _branch(mech, desc, res, lambda b: "crossed" if b == "open" else "open")
        s = CF.four_bar(
            L["ground"],
            L["crank"],
            L["coupler"],
            L["rocker"],
            th2,
            w2,
            a2,
            branch=branch,
            ground_angle=desc.ground_angle,
            engine="numpy",
        )
        th = {"2": th2, "3": s.theta3, "4": s.theta4}
        om = {"2": _check_input(w2, n), "3": s.omega3, "4": s.omega4}
        al = {"2": _check_input(a2, n), "3": s.alpha3, "4": s.alpha4}
    else:
        raise ValueError(f"source must be 'closed_form' or 'solver', got {source!r}")
    zero = np.zeros((n, 2))
    l2 = _Link(mech.bodies[crank], p2.at, sk["2"], np.broadcast_to(O2, (n, 2)), zero, th["2"], om["2"], al["2"])
    A_pos = l2.point(jA.at)[0]
    l3 = _Link(mech.bodies[coupler], jA.at, sk["3"], A_pos, l2.accel(jA.at), th["3"], om["3"], al["3"])
    l4 = _Link(mech.bodies[rocker], p4.at, sk["4"], np.broadcast_to(O4, (n, 2)), zero, th["4"], om["4"], al["4"])
    B_pos = l4.point(jB.at)[0]
    G2, G3, G4 = l2.G, l3.G, l4.G
    r = {"r12": O2 - G2, "r32": A_pos - G2, "r23": A_pos - G3, "r43": B_pos - G3, "r34": B_pos - G4, "r14": O4 - G4}
    ext, fr = _loads(mech, {2: l2, 3: l3, 4: l4}, t, n)
    if fr:
        raise KinematicaError("pin friction is not supported by the link-by-link method")
    bodies = [mech.bodies[k] for k in (crank, coupler, rocker)]
    aG = [l2.aG, l3.aG, l4.aG]
    alpha = [l2.alpha, l3.alpha, l4.alpha]
    A, b = four_bar_system(r, [x.mass for x in bodies], [x.inertia for x in bodies], aG, alpha, mech.gravity, ext)
    v = solve_system(A, b)
    names = ("F21x", "F21y", "F32x", "F32y", "F43x", "F43y", "F14x", "F14y", "tau2")
    bn = [x.name for x in bodies]
    joints = {"F21": (p2.name, "ground"), "F32": (jA.name, bn[0]), "F43": (jB.name, bn[1]), "F14": (p4.name, bn[2])}
    vec = {**r, "aG2": aG[0], "aG3": aG[1], "aG4": aG[2], "alpha2": alpha[0], "alpha3": alpha[1], "alpha4": alpha[2]}
    return LinkByLinkResult("four_bar", t, names, A, b, v, vec, joints, {"O2": l2.P, "O4": l4.P})


def slider_crank_forces(obj, t=None, *, source="closed_form") -> LinkByLinkResult:
    """The offset slider-crank's joint forces and input torque by Williams' 8 × 8 system.

    Coulomb friction at the slider's guide (a :class:`JointFriction` on the prismatic joint)
    enters as ``F14x = mu' F14y``, ``mu' = -mu sgn(v) sgn(F14y)``, with ``sgn(F14y)`` found
    by solving both signs and keeping the consistent one (exact, no iteration).

    Parameters as for :func:`four_bar_forces` (a slider-crank driven at its crank).
    """
    mech, res, t = _prepare(obj, t)
    check_masses(mech)
    desc = recognize(mech)
    if desc is None or desc.kind != "slider_crank" or desc.driver != "crank":
        raise KinematicaError(f"{mech.name!r} is not a slider-crank driven at its crank")
    n = len(t)
    crank, rod, slider = desc.geometry["idx"]
    p2, jA, jB = desc.geometry["pins"]
    guide = desc.geometry["guide"]
    u = np.asarray(desc.geometry["axis"], float)
    O2 = np.asarray(p2.at, float)
    gam = desc.ground_angle
    sk2 = math.atan2(jA.at[1] - p2.at[1], jA.at[0] - p2.at[0])
    sk3 = math.atan2(jB.at[1] - jA.at[1], jB.at[0] - jA.at[0])
    if source == "solver":
        if res is None:
            raise KinematicaError("source='solver' needs a KinematicResult")
        th2, w2, a2 = res.q[:, 3 * crank + 2] + sk2, res.qd[:, 3 * crank + 2], res.qdd[:, 3 * crank + 2]
        th3, w3, a3 = res.q[:, 3 * rod + 2] + sk3, res.qd[:, 3 * rod + 2], res.qdd[:, 3 * rod + 2]
        k = 3 * slider
        vB_axis = res.qd[:, k : k + 2] @ u
        aB = res.qdd[:, k : k + 2]
        sB = jB.s_i if jB.i == slider else jB.s_j
        B_pos = res.q[:, k : k + 2] + np.asarray(sB)  # the slider does not rotate
    elif source == "closed_form":
        th2, w2, a2 = _inputs(mech, desc, res, t)
        L = desc.lengths
        branch = _branch(mech, desc, res, lambda b: "left" if b == "right" else "right")
        s = CF.slider_crank(L["crank"], L["rod"], L["offset"], th2 - gam, w2, a2, branch=branch)
        th3, w3, a3 = s.theta3 + gam, s.omega3, s.alpha3
        c, sn = u
        rotu = lambda P: np.stack((c * P[..., 0] - sn * P[..., 1], sn * P[..., 0] + c * P[..., 1]), -1)  # noqa
        B_pos = rotu(s.B) + O2
        aB = rotu(np.stack((s.xddot, 0 * s.xddot), -1))
        vB_axis = s.xdot
    else:
        raise ValueError(f"source must be 'closed_form' or 'solver', got {source!r}")
    w2, a2 = _check_input(w2, n), _check_input(a2, n)
    zero = np.zeros((n, 2))
    l2 = _Link(mech.bodies[crank], p2.at, sk2, np.broadcast_to(O2, (n, 2)), zero, th2, w2, a2)
    A_pos = l2.point(jA.at)[0]
    l3 = _Link(mech.bodies[rod], jA.at, sk3, A_pos, l2.accel(jA.at), th3, w3, a3)
    l4 = _Link(mech.bodies[slider], jB.at, 0.0, B_pos, aB, np.zeros(n), np.zeros(n), np.zeros(n))
    G2, G3, G4 = l2.G, l3.G, l4.G
    r = {"r12": O2 - G2, "r32": A_pos - G2, "r23": A_pos - G3, "r43": B_pos - G3, "r34": B_pos - G4}
    ext, fr = _loads(mech, {2: l2, 3: l3, 4: l4}, t, n)
    mu = 0.0
    for f in fr:
        if f.joint != guide.name:
            raise KinematicaError(
                f"the link-by-link method takes friction only at the slider's guide, not at {f.joint!r}"
            )
        mu += f.coefficient
    bodies = [mech.bodies[k] for k in (crank, rod, slider)]
    aG = [l2.aG, l3.aG, l4.aG]
    alpha = [l2.alpha, l3.alpha, np.zeros(n)]
    args = (r, [x.mass for x in bodies], [x.inertia for x in bodies], aG, alpha, mech.gravity, ext)
    sv = np.sign(vB_axis)
    if mu:
        sols = []
        for sN in (1.0, -1.0):
            A_, b_ = slider_crank_system(*args, mu_signed=-mu * sv * sN, axis=u)
            sols.append((A_, b_, solve_system(A_, b_), -mu * sv * sN))
        ok_pos = sols[0][2][:, 6] >= 0
        ok_neg = sols[1][2][:, 6] <= 0
        if np.any(~ok_pos & ~ok_neg):
            raise KinematicaError(
                "the slider's friction admits no consistent normal force at some samples "
                "(the friction coefficient is too large for this mechanism)"
            )
        pick = ok_pos[:, None]
        A = np.where(pick[..., None], sols[0][0], sols[1][0])
        b = np.where(pick, sols[0][1], sols[1][1])
        v = np.where(pick, sols[0][2], sols[1][2])
        mus = np.where(ok_pos, sols[0][3], sols[1][3])
    else:
        A, b = slider_crank_system(*args, mu_signed=0.0, axis=u)
        v = solve_system(A, b)
        mus = np.zeros(n)
    names = ("F21x", "F21y", "F32x", "F32y", "F43x", "F43y", "F14y", "tau2")
    bn = [x.name for x in bodies]
    # the guide's point on the slider, and the slider's moment equation for the guide's couple M14
    sQ = guide.s_j if guide.j == slider else guide.s_i
    Q4 = l4.P + (np.asarray(bodies[2].origin) + np.asarray(sQ) - np.asarray(jB.at))
    out = LinkByLinkResult(
        "slider_crank",
        t,
        names,
        A,
        b,
        v,
        {**r, "aG2": aG[0], "aG3": aG[1], "aG4": aG[2], "alpha2": alpha[0], "alpha3": alpha[1]},
        {"F21": (p2.name, "ground"), "F32": (jA.name, bn[0]), "F43": (jB.name, bn[1]), "F14": (guide.name, bn[2])},
        {"O2": l2.P, "Q4": Q4},
        None,
        mus,
        tuple(u),
    )
    F34, F14 = -out["F43"], out["F14"]
    M14 = -(_cross(r["r34"], F34) + _cross(Q4 - G4, F14) + ext[4][1])
    return LinkByLinkResult(out.kind, t, names, A, b, v, out.vectors, out.joints, out.pivots, M14, mus, tuple(u))


def link_by_link(obj, t=None, *, source="closed_form") -> LinkByLinkResult:
    """The link-by-link inverse dynamics of a single link, a four-bar or a slider-crank."""
    mech, _, _ = _prepare(obj, t)
    if mech.n_bodies == 1:
        return single_link_forces(obj, t, source=source)
    desc = recognize(mech)
    if desc is not None and desc.kind == "four_bar":
        return four_bar_forces(obj, t, source=source)
    if desc is not None and desc.kind == "slider_crank":
        return slider_crank_forces(obj, t, source=source)
    raise KinematicaError(
        f"the link-by-link method covers a single link, the four-bar and the slider-crank; "
        f"{mech.name!r} is none of them"
    )
