"""Mass matrix, applied forces and energies of a planar mechanism, batched.

Bodies carry their reference point (x, y) and rotation phi (the kinematic
coordinates); the centre of mass may sit at a body offset ``rho``, so the mass
matrix of body b is

    M_b = [[m, 0, -m (A rho)_y], [0, m, m (A rho)_x], [-m (A rho)_y, m (A rho)_x, I + m |rho|^2]]

and the equations of motion read ``M q'' + Phi_q^T lambda = Q + Q_v`` with the
quadratic-velocity force ``Q_v = [m w^2 (A rho), 0]`` (Nikravesh's non-centroidal form).
"""

from __future__ import annotations

import numpy as np

from ..errors import ModelError, Problem
from ..kinematics.constraints import cross, perp, rotate
from ..model.mechanism import GROUND, BodyTorque, JointDamper, Mechanism, PointForce, Revolute, SpringDamper


def check_masses(mech: Mechanism):
    """Raise :class:`ModelError` naming every body without a mass or a moment of inertia."""
    probs = []
    for b in mech.bodies:
        if b.mass is None:
            probs.append(Problem(("bodies", b.name, "mass"), "dynamics needs the mass of every moving body"))
        if b.inertia is None:
            probs.append(
                Problem(
                    ("bodies", b.name, "inertia"),
                    "dynamics needs the moment of inertia (about the centre of mass) of every moving body",
                )
            )
    if probs:
        raise ModelError(probs, mech.source)


def _cg(b):
    return np.asarray(b.cg if b.cg is not None else (0.0, 0.0), dtype=float)


def _phi_c_s(q, b):
    phi = q[..., 3 * b + 2]
    return np.cos(phi), np.sin(phi)


def mass_matrix(mech: Mechanism, q):
    """The mass matrix, shape (..., nq, nq), kg and kg·m."""
    check_masses(mech)
    q = np.asarray(q, dtype=float)
    M = np.zeros(q.shape[:-1] + (mech.nq, mech.nq))
    for b in mech.bodies:
        k = 3 * b.index
        c, s = _phi_c_s(q, b.index)
        Ar = rotate(c, s, _cg(b))
        m = b.mass
        M[..., k, k] = M[..., k + 1, k + 1] = m
        M[..., k, k + 2] = M[..., k + 2, k] = -m * Ar[..., 1]
        M[..., k + 1, k + 2] = M[..., k + 2, k + 1] = m * Ar[..., 0]
        M[..., k + 2, k + 2] = b.inertia + m * float(_cg(b) @ _cg(b))
    return M


def cg_kinematics(mech: Mechanism, q, qd, qdd=None):
    """Position, velocity (and acceleration) of every body's centre of mass.

    Returns
    -------
    p, v, a : ndarray, shape (..., n_bodies, 2)
        (``a`` is None without ``qdd``.)
    """
    q, qd = np.asarray(q, dtype=float), np.asarray(qd, dtype=float)
    ps, vs, accs = [], [], []
    for b in mech.bodies:
        k = 3 * b.index
        c, s = _phi_c_s(q, b.index)
        Ar = rotate(c, s, _cg(b))
        w = qd[..., k + 2 : k + 3]
        ps.append(q[..., k : k + 2] + Ar)
        vs.append(qd[..., k : k + 2] + w * perp(Ar))
        if qdd is not None:
            al = qdd[..., k + 2 : k + 3]
            accs.append(qdd[..., k : k + 2] + al * perp(Ar) - w * w * Ar)
    stack = lambda xs: np.stack(xs, axis=-2)  # noqa: E731
    return stack(ps), stack(vs), (stack(accs) if qdd is not None else None)


def quadratic_velocity_forces(mech: Mechanism, q, qd):
    """``Q_v``, shape (..., nq): the centripetal terms of bodies whose centre of mass is offset."""
    q, qd = np.asarray(q, dtype=float), np.asarray(qd, dtype=float)
    Qv = np.zeros(q.shape)
    for b in mech.bodies:
        k = 3 * b.index
        c, s = _phi_c_s(q, b.index)
        Ar = rotate(c, s, _cg(b))
        w2 = qd[..., k + 2 : k + 3] ** 2
        Qv[..., k : k + 2] = b.mass * w2 * Ar
    return Qv


def _point(q, qd, b, local):
    """Position, velocity and the vector A s of a body point, batched (ground: fixed)."""
    local = np.asarray(local, dtype=float)
    if b == GROUND:
        p = np.broadcast_to(local, q.shape[:-1] + (2,))
        return p, np.zeros_like(p), None
    k = 3 * b
    c, s = _phi_c_s(q, b)
    As = rotate(c, s, local)
    return q[..., k : k + 2] + As, qd[..., k : k + 2] + qd[..., k + 2 : k + 3] * perp(As), As


def _add_point_force(Q, b, As, F, frame=None, p=None):
    """Add force F (at body vector As of body b) to Q; on the ground, to *frame* (Fx, Fy, M about O)."""
    if b == GROUND:
        if frame is not None:
            frame[..., :2] += F
            frame[..., 2] += cross(np.broadcast_to(p, np.shape(F)), F)
        return
    k = 3 * b
    Q[..., k : k + 2] += F
    Q[..., k + 2] += cross(As, F)


def _add_torque(Q, b, tau, frame=None):
    if b == GROUND:
        if frame is not None:
            frame[..., 2] += tau
        return
    Q[..., 3 * b + 2] += tau


def _joint(mech, name):
    return next(e for e in mech.joints if e.name == name)


def applied_forces(mech: Mechanism, q, qd, t, frame_out=None):
    """Generalised forces of gravity and of every load except friction, shape (..., nq).

    Returns
    -------
    Q : ndarray, shape (..., nq)
    power_external : ndarray, shape (...)
        Power of the point forces and torques (not of gravity or springs, which have potentials), W.
    power_dissipated : ndarray, shape (...)
        Power lost in dampers (>= 0), W.

    If *frame_out* (shape (..., 3)) is given, the loads' reactions on the ground (springs and
    dampers attached to it) are added to it: force, N, and moment about the origin, N·m.
    """
    q, qd = np.asarray(q, dtype=float), np.asarray(qd, dtype=float)
    batch = q.shape[:-1]
    t = np.broadcast_to(np.asarray(t, dtype=float), batch)
    Q = np.zeros(q.shape)
    p_ext = np.zeros(batch)
    p_diss = np.zeros(batch)
    g = np.asarray(mech.gravity, dtype=float)
    if np.any(g):
        for b in mech.bodies:
            k = 3 * b.index
            c, s = _phi_c_s(q, b.index)
            Ar = rotate(c, s, _cg(b))
            F = b.mass * g
            Q[..., k : k + 2] += F
            Q[..., k + 2] += cross(Ar, np.broadcast_to(F, Ar.shape))
    for ld in mech.loads:
        if isinstance(ld, PointForce):
            p, v, As = _point(q, qd, ld.body, ld.local)
            if ld.value is not None:
                F = np.broadcast_to(np.asarray(ld.value, dtype=float), p.shape)
            else:
                F = np.stack([f.evaluate(t)[0] for f in ld.function], axis=-1)
            if ld.frame == "body":
                c, s = _phi_c_s(q, ld.body)
                F = rotate(c, s, F)
            _add_point_force(Q, ld.body, As, F)
            p_ext += np.sum(F * v, axis=-1)
        elif isinstance(ld, BodyTorque):
            tau = ld.value if ld.value is not None else ld.function.evaluate(t)[0]
            Q[..., 3 * ld.body + 2] += tau
            p_ext += tau * qd[..., 3 * ld.body + 2]
        elif isinstance(ld, SpringDamper):
            pa, va, Aa = _point(q, qd, ld.body_a, ld.local_a)
            pb, vb, Ab = _point(q, qd, ld.body_b, ld.local_b)
            d = pb - pa
            L = np.linalg.norm(d, axis=-1)
            e = d / L[..., None]
            Ld = np.sum(e * (vb - va), axis=-1)
            f = ld.stiffness * (L - ld.free_length) + ld.damping * Ld  # tension
            _add_point_force(Q, ld.body_a, Aa, f[..., None] * e, frame_out, pa)
            _add_point_force(Q, ld.body_b, Ab, -f[..., None] * e, frame_out, pb)
            p_diss += ld.damping * Ld**2
        elif isinstance(ld, JointDamper):
            el = _joint(mech, ld.joint)
            if isinstance(el, Revolute):
                wi = 0.0 if el.i == GROUND else qd[..., 3 * el.i + 2]
                wj = 0.0 if el.j == GROUND else qd[..., 3 * el.j + 2]
                tau = -ld.coefficient * (wj - wi)  # on j; the reaction on i
                _add_torque(Q, el.j, tau, frame_out)
                _add_torque(Q, el.i, -tau, frame_out)
                p_diss += ld.coefficient * (wj - wi) ** 2
            else:
                vrel, u, Ai, Aj, pi, pj = _sliding(mech, el, q, qd, points=True)
                F = -ld.coefficient * vrel[..., None] * u
                _add_point_force(Q, el.j, Aj, F, frame_out, pj)
                _add_point_force(Q, el.i, Ai, -F, frame_out, pj)
                p_diss += ld.coefficient * vrel**2
    return Q, p_ext, p_diss


def _sliding(mech, el, q, qd, points=False):
    """Sliding velocity of a prismatic joint, its axis, and the joint points' body vectors."""
    pi, vi, Ai = _point(q, qd, el.i, el.s_i)
    pj, vj, Aj = _point(q, qd, el.j, el.s_j)
    if el.i == GROUND:
        u = np.broadcast_to(np.asarray(el.axis, dtype=float), pi.shape)
        wi = 0.0
    else:
        c, s = _phi_c_s(q, el.i)
        u = rotate(c, s, np.asarray(el.axis, dtype=float))
        wi = qd[..., 3 * el.i + 2]
    # velocity of j's point relative to the guide's coincident point
    vc = vi + (wi[..., None] * perp(pj - pi) if el.i != GROUND else 0.0)
    if points:
        return np.sum((vj - vc) * u, axis=-1), u, Ai, Aj, pi, pj
    return np.sum((vj - vc) * u, axis=-1), u, Ai, Aj


def energies(mech: Mechanism, q, qd):
    """Kinetic and potential energy (gravity and springs), J, shapes (...)."""
    check_masses(mech)
    q, qd = np.asarray(q, dtype=float), np.asarray(qd, dtype=float)
    p, v, _ = cg_kinematics(mech, q, qd)
    m = np.array([b.mass for b in mech.bodies])
    inertia = np.array([b.inertia for b in mech.bodies])
    w = qd[..., 2::3]
    T = 0.5 * np.sum(m * np.sum(v * v, axis=-1) + inertia * w * w, axis=-1)
    g = np.asarray(mech.gravity, dtype=float)
    V = -np.sum(m * (p @ g), axis=-1)
    for ld in mech.loads:
        if isinstance(ld, SpringDamper) and ld.stiffness:
            pa, _, _ = _point(q, qd, ld.body_a, ld.local_a)
            pb, _, _ = _point(q, qd, ld.body_b, ld.local_b)
            V = V + 0.5 * ld.stiffness * (np.linalg.norm(pb - pa, axis=-1) - ld.free_length) ** 2
    return T, V


def energy_rates(mech: Mechanism, q, qd, qdd):
    """Exact time derivatives of the kinetic and potential energy, W, shapes (...)."""
    q, qd, qdd = (np.asarray(x, dtype=float) for x in (q, qd, qdd))
    p, v, a = cg_kinematics(mech, q, qd, qdd)
    m = np.array([b.mass for b in mech.bodies])
    inertia = np.array([b.inertia for b in mech.bodies])
    dT = np.sum(m * np.sum(v * a, axis=-1) + inertia * qd[..., 2::3] * qdd[..., 2::3], axis=-1)
    g = np.asarray(mech.gravity, dtype=float)
    dV = -np.sum(m * (v @ g), axis=-1)
    for ld in mech.loads:
        if isinstance(ld, SpringDamper) and ld.stiffness:
            pa, va, _ = _point(q, qd, ld.body_a, ld.local_a)
            pb, vb, _ = _point(q, qd, ld.body_b, ld.local_b)
            d = pb - pa
            L = np.linalg.norm(d, axis=-1)
            dV = dV + ld.stiffness * (L - ld.free_length) * np.sum(d * (vb - va), axis=-1) / L
    return dT, dV
