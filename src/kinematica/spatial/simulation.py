"""Forward simulation of serial chains with scipy.integrate.solve_ivp, and joint controllers.

Efforts are callables ``tau(t, q, qd) -> (n,)`` (N m or N); controllers are such callables built
from the chain (:func:`pd_gravity_controller`, :func:`computed_torque_controller`).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from scipy.integrate import solve_ivp

from .dynamics import forward_dynamics, gravity_torques, inverse_dynamics, kinetic_energy, potential_energy
from .model import SerialChain, StateError

__all__ = [
    "simulate",
    "SimulationResult",
    "pd_gravity_controller",
    "computed_torque_controller",
    "quintic_trajectory",
    "sinusoidal_trajectory",
    "Trajectory",
]


@dataclass(frozen=True)
class SimulationResult:
    """A simulated motion.

    Attributes
    ----------
    t : ndarray, shape (m,), s
    q, qd, qdd : ndarray, shape (m, n)
        rad or m, rad/s or m/s, rad/s² or m/s².
    tau : ndarray, shape (m, n)
        Applied efforts, N m or N.
    kinetic, potential : ndarray, shape (m,)
        Energies, J.
    success : bool
    message : str
    nfev : int
    """

    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    tau: np.ndarray
    kinetic: np.ndarray
    potential: np.ndarray
    success: bool
    message: str
    nfev: int

    @property
    def energy(self) -> np.ndarray:
        """Total mechanical energy T + V, J, shape (m,)."""
        return self.kinetic + self.potential


def _effort(chain, torque):
    n = chain.n
    if torque is None:
        return lambda t, q, qd: np.zeros(n)
    if callable(torque):
        return torque
    arr = np.asarray(torque, dtype=float)
    if arr.shape != (n,):
        raise StateError(f"torque must be a callable tau(t, q, qd) or a constant of shape ({n},), got {arr.shape}")
    return lambda t, q, qd: arr


def simulate(
    chain: SerialChain,
    q0,
    qd0,
    t_span,
    torque=None,
    *,
    t_eval=None,
    method: str = "DOP853",
    rtol: float = 1e-10,
    atol: float = 1e-10,
    max_step: float = np.inf,
) -> SimulationResult:
    """Integrate the equations of motion from (q0, qd0) under efforts.

    Parameters
    ----------
    q0, qd0 : array_like, shape (n,)
    t_span : (float, float), s
    torque : callable ``tau(t, q, qd)``, array_like (n,), or None (unactuated)
    t_eval : array_like, optional
        Output times, s.
    method, rtol, atol, max_step
        Passed to :func:`scipy.integrate.solve_ivp`; accelerations by the articulated body algorithm.

    Returns
    -------
    SimulationResult
    """
    n = chain.n
    q0, qd0 = np.asarray(q0, float), np.asarray(qd0, float)
    if q0.shape != (n,) or qd0.shape != (n,):
        raise StateError(f"q0 and qd0 must have shape ({n},), got {q0.shape} and {qd0.shape}")
    f = _effort(chain, torque)

    def rhs(t, y):
        q, qd = y[:n], y[n:]
        tau = np.asarray(f(t, q, qd), dtype=float)
        return np.concatenate([qd, forward_dynamics(chain, q, qd, tau)])

    sol = solve_ivp(
        rhs, t_span, np.concatenate([q0, qd0]), method=method, t_eval=t_eval, rtol=rtol, atol=atol, max_step=max_step
    )
    q, qd = sol.y[:n].T, sol.y[n:].T
    tau = np.array([np.asarray(f(t, a, b), float) for t, a, b in zip(sol.t, q, qd)]).reshape(len(sol.t), n)
    qdd = forward_dynamics(chain, q, qd, tau) if len(sol.t) else np.zeros((0, n))
    return SimulationResult(
        sol.t,
        q,
        qd,
        qdd,
        tau,
        kinetic_energy(chain, q, qd),
        potential_energy(chain, q),
        bool(sol.success),
        str(sol.message),
        int(sol.nfev),
    )


Trajectory = Callable[[float], tuple]


def quintic_trajectory(q_start, q_end, duration: float) -> Trajectory:
    """A rest-to-rest quintic from ``q_start`` to ``q_end`` (rad or m) over ``duration`` s.

    Returns ``traj(t) -> (q, qd, qdd)``, each of shape (..., n) for t of shape (...).
    """
    a, b = np.asarray(q_start, float), np.asarray(q_end, float)
    T = float(duration)
    if not T > 0:
        raise StateError(f"duration must be > 0 s, got {duration!r}")

    def traj(t):
        s = np.clip(np.asarray(t, float) / T, 0.0, 1.0)[..., None]
        inside = (np.asarray(t, float)[..., None] >= 0) & (np.asarray(t, float)[..., None] <= T)
        p = 10 * s**3 - 15 * s**4 + 6 * s**5
        dp = (30 * s**2 - 60 * s**3 + 30 * s**4) / T * inside
        ddp = (60 * s - 180 * s**2 + 120 * s**3) / T**2 * inside
        return a + (b - a) * p, (b - a) * dp, (b - a) * ddp

    return traj


def sinusoidal_trajectory(centre, amplitude, frequency) -> Trajectory:
    """``q = centre + amplitude sin(2π f t)`` per joint (rad or m; f in Hz)."""
    c, A, fr = (np.asarray(x, float) for x in (centre, amplitude, frequency))
    w = 2 * np.pi * fr

    def traj(t):
        t = np.asarray(t, float)[..., None]
        return c + A * np.sin(w * t), A * w * np.cos(w * t), -A * w**2 * np.sin(w * t)

    return traj


def pd_gravity_controller(chain: SerialChain, q_target, kp, kd):
    """PD control with gravity compensation: ``tau = Kp (q* − q) − Kd qd + g(q)``.

    ``kp`` (N m/rad) and ``kd`` (N m s/rad) are scalars or (n,) arrays.  Drives the chain to rest at
    ``q_target`` (globally, for positive gains).
    """
    qt, kp, kd = (np.broadcast_to(np.asarray(x, float), (chain.n,)) for x in (q_target, kp, kd))

    def tau(t, q, qd):
        return kp * (qt - q) - kd * qd + gravity_torques(chain, q)

    return tau


def computed_torque_controller(chain: SerialChain, trajectory: Trajectory, kp, kd, model: SerialChain | None = None):
    """Computed-torque (inverse dynamics) control along a trajectory.

    ``tau = ID(q, qd, qdd* + Kd (qd* − qd) + Kp (q* − q))`` with the RNEA of ``model`` (default the
    chain itself); the tracking error then obeys ``ë + Kd ė + Kp e = 0``.
    """
    kp, kd = (np.broadcast_to(np.asarray(x, float), (chain.n,)) for x in (kp, kd))
    mdl = chain if model is None else model

    def tau(t, q, qd):
        qs, qds, qdds = trajectory(t)
        return inverse_dynamics(mdl, q, qd, qdds + kd * (qds - qd) + kp * (qs - q))

    return tau
