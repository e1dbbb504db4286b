"""Static force analysis: the input efforts that hold given loads in equilibrium, the joint
forces, and the same efforts by virtual work.

* :func:`static_forces` — the Lagrange multipliers of ``Phi_q^T lambda = Q`` with ``q' = 0``
  and ``q'' = 0``: driver efforts, joint forces, the forces on the frame
  (a :class:`~kinematica.dynamics.ForceResult`).  Loads: gravity (bodies need masses only
  when there is gravity), point forces, torques and springs; dampers and Coulomb friction do
  nothing at rest (static friction is indeterminate and is not modelled).
* :func:`virtual_work_efforts` — the efforts from ``delta W = 0``: with the velocity
  coefficients of every body for a unit rate of each input in turn,
  ``effort_k + sum_bodies m g . v_G + sum_forces F . v_P + sum_torques M omega - sum_springs f L' = 0``
  (each load's virtual power from its own point's velocity).

Positions come from any solved sweep (its velocities and accelerations are ignored), or are
solved at given times, or at given input values with :func:`solve_at_inputs`.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from ..errors import KinematicaError, ModelError, Problem
from ..kinematics import constraints as C
from ..kinematics.results import NOT_ASSEMBLED, KinematicResult, point_kinematics
from ..kinematics.sweep import solve_positions, solve_sweep
from ..model.mechanism import BodyTorque, Mechanism, PointForce, SpringDamper
from .inverse import ForceResult, inverse_dynamics

__all__ = ["static_forces", "virtual_work_efforts", "solve_at_inputs", "at_rest"]


def _massless(mech: Mechanism) -> Mechanism:
    """The mechanism with bodies without mass data treated as massless (an error under gravity)."""
    missing = [b for b in mech.bodies if b.mass is None or b.inertia is None]
    if not missing:
        return mech
    if any(mech.gravity) and any(b.mass is None for b in missing):
        raise ModelError(
            [
                Problem(
                    ("bodies", b.name, "mass"), "a static analysis under gravity needs the mass of every moving body"
                )
                for b in missing
                if b.mass is None
            ],
            mech.source,
        )
    bodies = tuple(
        dataclasses.replace(
            b, mass=b.mass if b.mass is not None else 0.0, inertia=b.inertia if b.inertia is not None else 0.0
        )
        for b in mech.bodies
    )
    return dataclasses.replace(mech, bodies=bodies)


def at_rest(res: KinematicResult) -> KinematicResult:
    """The same positions with every velocity and acceleration zero (and massless bodies filled in)."""
    z = np.zeros_like(res.qd)
    zi = np.zeros_like(res.input_rates)
    z[~np.isfinite(res.q)] = np.nan
    return dataclasses.replace(
        res, mechanism=_massless(res.mechanism), qd=z, qdd=z.copy(), input_rates=zi, input_rates2=zi.copy()
    )


def solve_at_inputs(mech: Mechanism, values, *, method: str = "auto", assembly: dict | None = None) -> KinematicResult:
    """Positions at given driver values (rad for angle drivers, m of travel from the sketch).

    Parameters
    ----------
    values : array_like, shape (n,) or (n, n_drivers)
        Input values, one row per sample.
    """
    v = np.asarray(values, dtype=float)
    nd = len(mech.drivers)
    if v.ndim == 1 and nd == 1:
        return solve_positions(mech, v, method=method, assembly=assembly)
    v = np.atleast_2d(v)
    if v.shape[-1] != nd:
        raise KinematicaError(f"{mech.name!r} has {nd} drivers; give {nd} input values per sample")
    if nd == 1:
        return solve_positions(mech, v[:, 0], method=method, assembly=assembly)
    return solve_positions(mech, v, method=method, assembly=assembly, rates=np.zeros_like(v))


def _positions(obj, t):
    if isinstance(obj, KinematicResult):
        return obj
    if isinstance(obj, Mechanism):
        return solve_sweep(obj, t)
    raise TypeError(f"expected a Mechanism or a KinematicResult, got {type(obj).__name__}")


def static_forces(obj, t=None) -> ForceResult:
    """Driver efforts and joint forces holding the loads in static equilibrium.

    Parameters
    ----------
    obj : KinematicResult or Mechanism
        The positions: a solved sweep (only its positions are used), or a mechanism solved at
        the times *t* (default: its sweep).  For given input values use :func:`solve_at_inputs`.

    Returns
    -------
    ForceResult
        ``driver_efforts`` (the torque or force each actuator applies to its driver's second
        link), ``joint_force(...)``, ``shaking_force`` (the forces on the frame); its kinematics
        are the positions at rest.
    """
    return inverse_dynamics(at_rest(_positions(obj, t)))


def virtual_work_efforts(obj, t=None) -> dict:
    """Driver efforts of static equilibrium by virtual work, from the velocity coefficients.

    For each driver k in turn, the velocities that a unit rate of input k (the others held)
    gives every body solve ``Phi_q q' = e_k``; then ``effort_k = -(sum of the loads' virtual
    powers)``, each load's from the velocity of its own point.

    Returns
    -------
    dict
        Driver name -> ndarray (n,): N·m or N.
    """
    res = at_rest(_positions(obj, t))
    mech = res.mechanism
    ok = res.status < NOT_ASSEMBLED
    q = np.where(ok[:, None], res.q, 0.0)
    n = len(res.t)
    _, jac, _, _ = C.evaluate(mech, q, res.t)
    nj = mech.n_joint_equations
    g = np.asarray(mech.gravity, dtype=float)
    out = {}
    for k, d in enumerate(mech.drivers):
        e = np.zeros((n, mech.n_equations))
        e[:, nj + k] = 1.0
        if jac.shape[-2] == jac.shape[-1]:
            qd = np.linalg.solve(jac, e[..., None])[..., 0]
        else:
            qd = (np.linalg.pinv(jac) @ e[..., None])[..., 0]
        zero = np.zeros_like(qd)
        power = np.zeros(n)
        if np.any(g):
            for b in mech.bodies:
                cg = b.cg if b.cg is not None else (0.0, 0.0)
                _, vG, _ = point_kinematics(q, qd, zero, b.index, cg)
                power += b.mass * (vG @ g)
        for ld in mech.loads:
            if isinstance(ld, PointForce):
                _, vP, _ = point_kinematics(q, qd, zero, ld.body, ld.local)
                if ld.value is not None:
                    F = np.broadcast_to(np.asarray(ld.value, float), (n, 2))
                else:
                    F = np.stack([np.broadcast_to(f.evaluate(res.t)[0], (n,)) for f in ld.function], axis=-1)
                if ld.frame == "body":
                    F = C.rotate(np.cos(q[:, 3 * ld.body + 2]), np.sin(q[:, 3 * ld.body + 2]), F)
                power += np.sum(F * vP, axis=-1)
            elif isinstance(ld, BodyTorque):
                tau = ld.value if ld.value is not None else ld.function.evaluate(res.t)[0]
                power += tau * qd[:, 3 * ld.body + 2]
            elif isinstance(ld, SpringDamper) and ld.stiffness:
                pa, va, _ = point_kinematics(q, qd, zero, ld.body_a, ld.local_a)
                pb, vb, _ = point_kinematics(q, qd, zero, ld.body_b, ld.local_b)
                dvec = pb - pa
                L = np.linalg.norm(dvec, axis=-1)
                Ld = np.sum(dvec * (vb - va), axis=-1) / L
                power -= ld.stiffness * (L - ld.free_length) * Ld  # tension does negative work as it stretches
        eff = -power
        eff[~ok] = np.nan
        out[d.name] = eff
    return out
