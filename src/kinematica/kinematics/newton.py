"""The general solver: Newton–Raphson positions and linear velocity/acceleration solves.

Works for every joint and driver type of the Cartesian formulation
(:mod:`kinematica.kinematics.constraints`), batched over leading axes.
"""

from __future__ import annotations

import numpy as np

from ..errors import AssemblyError
from ..model.mechanism import Mechanism
from . import constraints as C


def _solve(jac, rhs):
    """Solve ``jac x = rhs`` batched; least squares when not square (redundant constraints)."""
    m, n = jac.shape[-2:]
    if m == n:
        try:
            return np.linalg.solve(jac, rhs[..., None])[..., 0]
        except np.linalg.LinAlgError:
            pass
    return (np.linalg.pinv(jac, rcond=1e-10) @ rhs[..., None])[..., 0]


def newton_positions(mech: Mechanism, q0, t, *, tol=1e-12, max_iter=30):
    """Newton–Raphson on ``Phi(q, t) = 0``, batched.

    Parameters
    ----------
    mech : Mechanism
    q0 : array_like, shape (..., nq)
        Initial guesses.
    t : array_like, shape (...)
        Times, s.
    tol : float
        Convergence when the largest residual is below ``tol`` times the
        mechanism's characteristic length (m; rad rows likewise).

    Returns
    -------
    q : ndarray, shape (..., nq)
    converged : ndarray of bool, shape (...)
    residual : ndarray, shape (...)
        Largest absolute residual at the end.
    worst_row : ndarray of int, shape (...)
        Row of the largest residual (see :func:`constraints.row_labels`).
    """
    q0 = np.asarray(q0, dtype=float)
    shape = q0.shape[:-1]
    q = q0.reshape(-1, q0.shape[-1]).copy()
    t = np.broadcast_to(np.asarray(t, dtype=float), shape).reshape(-1)
    scale = tol * mech.characteristic_length
    res = np.full(len(q), np.inf)
    worst = np.zeros(len(q), dtype=int)
    active = np.arange(len(q))
    for it in range(max_iter + 1):
        phi, jac, _, _ = C.evaluate(mech, q[active], t[active], need_jac=it < max_iter)
        r = np.max(np.abs(phi), axis=-1)
        res[active] = r
        worst[active] = np.argmax(np.abs(phi), axis=-1)
        go = (r > scale) & np.isfinite(r)
        if it == max_iter:
            break
        if not go.any():
            # one more step to polish the converged poses to round-off (quadratic convergence)
            q[active] += _solve(jac, -phi)
            break
        active, jac, phi = active[go], jac[go], phi[go]
        q[active] += _solve(jac, -phi)
    q = q.reshape(q0.shape)
    res, worst = res.reshape(shape), worst.reshape(shape)
    converged = np.asarray(res <= scale) & np.all(np.isfinite(q), axis=-1)
    return q, converged, res, worst


def velocities(mech: Mechanism, q, t):
    """Solve ``Phi_q q' = nu``.

    Parameters
    ----------
    q : ndarray, shape (..., nq)
    t : ndarray, shape (...)

    Returns
    -------
    qd : ndarray, shape (..., nq)
    jac : ndarray, shape (..., m, nq)
    """
    _, jac, nu, _ = C.evaluate(mech, q, t)
    return _solve(jac, nu), jac


def accelerations(mech: Mechanism, q, qd, t):
    """Solve ``Phi_q q'' = gamma``; returns qdd, shape (..., nq)."""
    _, jac, _, gamma = C.evaluate(mech, q, t, qd, need_gamma=True)
    return _solve(jac, gamma)


def singularity_measure(jac):
    """``sigma_min / sigma_max`` of the (row-normalised) constraint Jacobian; 0 at a singular pose."""
    norms = np.linalg.norm(jac, axis=-1, keepdims=True)
    norms[norms == 0] = 1.0
    sv = np.linalg.svd(jac / norms, compute_uv=False)
    return sv[..., -1] / sv[..., 0]


def assemble(mech: Mechanism, t=0.0, q0=None, *, steps=24):
    """Assemble the mechanism at one time, continuing from the sketch.

    The drivers are moved from their sketch values to their values at *t* in
    ``steps`` increments, so the pose found is the one the sketch leads to.

    Returns
    -------
    q : ndarray, shape (nq,)

    Raises
    ------
    AssemblyError
        Naming the time, the joint or driver with the largest residual, and its value.
    """
    q = mech.sketch_q() if q0 is None else np.array(q0, dtype=float)
    t = float(t)
    if q0 is None and mech.drivers:
        target = np.array([d.motion.evaluate(t)[0] for d in mech.drivers], dtype=float)
        start = mech.sketch_driver_values()
        if np.max(np.abs(target - start)) > 0:
            for lam in np.linspace(0.0, 1.0, steps + 1)[1:]:
                q, ok, res, worst = _newton_shifted(mech, q, t, (1 - lam) * (start - target))
                if not ok:
                    raise _assembly_error(mech, t, res, worst, lam)
            return q
    q, ok, res, worst = newton_positions(mech, q, t)
    if not ok:
        raise _assembly_error(mech, t, res, worst, 1.0)
    return q


class _Shifted:
    """A driver whose motion is shifted by a constant (for continuation)."""

    def __init__(self, motion, shift):
        self.motion, self.shift = motion, shift

    def evaluate(self, t):
        f, fd, fdd = self.motion.evaluate(t)
        return f + self.shift, fd, fdd


def _newton_shifted(mech, q, t, shifts):
    import dataclasses

    drivers = tuple(dataclasses.replace(d, motion=_Shifted(d.motion, s)) for d, s in zip(mech.drivers, shifts))
    m2 = dataclasses.replace(mech, drivers=drivers)
    return newton_positions(m2, q, t)


def _assembly_error(mech, t, res, worst, lam):
    labels = C.row_labels(mech)
    what = labels[int(worst)] if np.ndim(worst) == 0 else "?"
    inputs = ", ".join(
        f"{d.name} = {np.degrees(d.motion.evaluate(t)[0]):.6g} deg" if d.kind == "angle"
        else f"{d.name} = {d.motion.evaluate(t)[0]:.6g} m" for d in mech.drivers)
    frac = "" if lam >= 1 else f" ({lam:.0%} of the way from the sketch)"
    return AssemblyError(
        f"cannot assemble {mech.name!r} at t = {t:.6g} s ({inputs}){frac}: Newton's method did not converge; "
        f"largest residual {float(res):.3g} in {what}",
        time=t, residual=float(res), constraint=what)
