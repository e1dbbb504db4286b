"""Sweeps: solve a mechanism over many times, on one assembly branch."""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from ..errors import AssemblyError, KinematicaError, MobilityError
from ..model.mechanism import Mechanism, analysis_duration
from . import newton as N
from .dyads import DyadPlan, build_plan
from .mobility import mobility
from .results import NEAR_SINGULAR, NOT_ASSEMBLED, NOT_CONVERGED, OK, KinematicResult

#: a pose whose singularity measure is below this is flagged NEAR_SINGULAR
SINGULAR_TOL = 1e-6

METHODS = ("auto", "closed_form", "dyads", "newton")


@lru_cache(maxsize=64)
def dyad_plan(mech: Mechanism) -> DyadPlan | None:
    """The closed-form group decomposition of *mech*, or None (cached per mechanism)."""
    return build_plan(mech)


@lru_cache(maxsize=64)
def classic_description(mech: Mechanism):
    """What :func:`~.classic.recognize` makes of *mech* (cached per mechanism), or None."""
    from .classic import recognize

    return recognize(mech)


@lru_cache(maxsize=64)
def _sketch_mobility(mech: Mechanism):
    return mobility(mech)


def check_drivers(mech: Mechanism):
    """Raise :class:`MobilityError` unless the drivers match the degrees of freedom."""
    mob = _sketch_mobility(mech)
    nd = len(mech.drivers)
    if nd != mob.numerical:
        names = ", ".join(d.name for d in mech.drivers) or "none"
        why = f" ({mob.explanation})" if mob.explanation else ""
        raise MobilityError(
            f"{mech.name!r} has {mob.numerical} degree{'s' if mob.numerical != 1 else ''} of freedom "
            f"(Gruebler count {mob.gruebler}{why}) but {nd} driver{'s are' if nd != 1 else ' is'} given "
            f"({names}); give exactly {mob.numerical}")
    return mob


def sweep_times(mech: Mechanism, steps: int | None = None) -> np.ndarray:
    """The default sweep: ``analysis.steps`` times over one input revolution (or the duration)."""
    n = steps or mech.spec.analysis.steps
    return np.linspace(0.0, analysis_duration(mech), n)


def solve_sweep(mech: Mechanism, t=None, *, method: str = "auto", assembly: dict | None = None,
                steps: int | None = None, progress=None) -> KinematicResult:
    """Positions, velocities and accelerations over a sweep of times.

    Parameters
    ----------
    mech : Mechanism
    t : array_like, shape (n,), optional
        Times, s (default :func:`sweep_times`).
    method : {"auto", "closed_form", "dyads", "newton"}
        ``"closed_form"``: the textbook closed form of a recognised classic
        mechanism (four-bar, slider-crank, inverted slider-crank, crank-shaper);
        ``"dyads"``: closed-form Assur groups (fast, exact); ``"newton"``:
        Newton–Raphson with a predictor from step to step; ``"auto"``: the
        first of these that applies.
    assembly : dict, optional
        ``{dyad middle joint: "as_sketched" | "mirrored"}``; defaults to the
        file's ``analysis.assembly``.
    progress : callable, optional
        ``progress(done, total)`` is called as a Newton sweep advances (for progress bars).

    Returns
    -------
    KinematicResult
        With per-sample status; samples that cannot be assembled are NaN.
    """
    if method not in METHODS:
        raise KinematicaError(f"unknown method {method!r}; choose one of {', '.join(METHODS)}")
    check_drivers(mech)
    t = sweep_times(mech, steps) if t is None else np.atleast_1d(np.asarray(t, dtype=float))
    if t.ndim != 1:
        raise KinematicaError(f"t must be 1-dimensional, got shape {t.shape}")
    if method == "closed_form" or (method == "auto" and classic_description(mech) is not None):
        from .classic import closed_form_sweep

        return closed_form_sweep(mech, t, assembly)
    assembly = {**mech.spec.analysis.assembly, **(assembly or {})}
    plan = dyad_plan(mech)
    if method == "dyads" and plan is None:
        raise KinematicaError(f"{mech.name!r} does not decompose into closed-form groups; use method='newton'")
    if plan is None and any(v == "mirrored" for v in assembly.values()):
        raise KinematicaError("assembly modes can be chosen only for mechanisms made of dyads; "
                              "this one is solved by Newton's method from the sketch")
    use = ("dyads" if plan is not None else "newton") if method == "auto" else method
    modes = {}
    if plan is not None:
        plan.signs(assembly)  # validates the keys
        modes = {k: assembly.get(k, "as_sketched") for k in plan.assembly_keys}
    if use == "dyads":
        q, qd, qdd, sing = plan.solve(t, assembly)
        status = np.where(np.isfinite(sing), OK, NOT_ASSEMBLED).astype(np.int8)
    else:
        q, qd, qdd, sing, status = _newton_sweep(mech, t, plan, assembly, progress)
    status[(status == OK) & (sing < SINGULAR_TOL)] = NEAR_SINGULAR
    failed = status >= NOT_ASSEMBLED
    q[failed] = qd[failed] = qdd[failed] = np.nan  # a sample is assembled whole, or not at all
    f = np.array([d.motion.evaluate(t) for d in mech.drivers]).reshape(len(mech.drivers), 3, len(t))
    res = KinematicResult(mech, t, q, qd, qdd, f[:, 0].T.copy(), f[:, 1].T.copy(), f[:, 2].T.copy(),
                          status, sing, modes, use)
    msg = _message(res)
    return KinematicResult(mech, t, q, qd, qdd, res.inputs, res.input_rates, res.input_rates2,
                           status, sing, modes, use, msg)


def _message(res: KinematicResult) -> str:
    ranges = res.failed_ranges()
    if not ranges:
        n_sing = int(np.sum(res.status == NEAR_SINGULAR))
        return "all samples assembled" + (f"; {n_sing} near a singular pose" if n_sing else "")
    parts = []
    for a, b, s in ranges:
        parts.append(f"{describe_inputs(res, a)} to {describe_inputs(res, b)}")
    n_bad = int(np.sum(res.status >= NOT_ASSEMBLED))
    return f"{n_bad} of {res.n_samples} samples cannot be assembled: " + "; ".join(parts)


def describe_inputs(res: KinematicResult, k: int) -> str:
    """The driver values of sample k, in words (deg for angles, m for travels)."""
    out = []
    for n, d in enumerate(res.mechanism.drivers):
        v = res.inputs[k, n]
        out.append(f"{d.name} = {np.degrees(v):.4g} deg" if d.kind == "angle" else f"{d.name} = {v:.4g} m")
    return f"t = {res.t[k]:.4g} s (" + ", ".join(out) + ")"


def _newton_sweep(mech, t, plan, assembly, progress=None):
    n = len(t)
    nq = mech.nq
    q = np.full((n, nq), np.nan)
    status = np.full(n, NOT_CONVERGED, dtype=np.int8)
    # start: the dyad solution when there is one (it honours the assembly modes), else continuation
    q_start = None
    if plan is not None:
        with np.errstate(all="ignore"):
            qs, _, _, _ = plan.solve(t[:1], assembly)
        if np.all(np.isfinite(qs)):
            q_start = qs[0]
    if q_start is None:
        try:
            q_start = N.assemble(mech, t[0])
        except AssemblyError:
            q_start = None
    stride = max(1, int(np.ceil(n / 720)))
    coarse = np.arange(0, n, stride)
    prev = None  # (index, q, qd, qdd) of the last good coarse sample
    for n_done, k in enumerate(coarse):
        if progress is not None and n_done % 16 == 0:
            progress(int(k), n)
        if prev is None:
            guess = q_start if q_start is not None else mech.sketch_q()
        else:
            k0, q0, qd0, qdd0 = prev
            dt = t[k] - t[k0]
            guess = q0 + qd0 * dt + 0.5 * qdd0 * dt * dt
        qk, ok, _, _ = N.newton_positions(mech, guess, t[k])
        if not ok and prev is not None:
            qk, ok, _, _ = N.newton_positions(mech, prev[1], t[k])  # without the predictor
        if not ok:
            continue
        qdk, _ = N.velocities(mech, qk, t[k])
        qddk = N.accelerations(mech, qk, qdk, t[k])
        q[k], status[k] = qk, OK
        prev = (k, qk, qdk, qddk)
    fill = np.setdiff1d(np.arange(n), coarse)
    if len(fill):
        good = coarse[status[coarse] == OK]
        if len(good):
            base = good[np.clip(np.searchsorted(good, fill, side="right") - 1, 0, len(good) - 1)]
            qb = q[base]
            qdb, _ = N.velocities(mech, qb, t[base])
            qddb = N.accelerations(mech, qb, qdb, t[base])
            dt = (t[fill] - t[base])[:, None]
            guess = qb + qdb * dt + 0.5 * qddb * dt * dt
            qf, okf, _, _ = N.newton_positions(mech, guess, t[fill])
            q[fill[okf]] = qf[okf]
            status[fill[okf]] = OK
    if progress is not None:
        progress(n, n)
    qd = np.full_like(q, np.nan)
    qdd = np.full_like(q, np.nan)
    sing = np.full(n, np.nan)
    good = status == OK
    if good.any():
        qd[good], jac = N.velocities(mech, q[good], t[good])
        qdd[good] = N.accelerations(mech, q[good], qd[good], t[good])
        sing[good] = N.singularity_measure(jac)
    return q, qd, qdd, sing, status


def solve_pose(mech: Mechanism, t: float = 0.0, *, method: str = "auto", assembly: dict | None = None):
    """Solve one pose; raises :class:`AssemblyError` (naming the input value) when it cannot assemble."""
    res = solve_sweep(mech, np.array([float(t)]), method=method, assembly=assembly)
    if res.status[0] >= NOT_ASSEMBLED:
        raise AssemblyError(f"cannot assemble {mech.name!r} at {describe_inputs(res, 0)}", time=float(t))
    return res
