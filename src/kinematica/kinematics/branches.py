"""One branch policy for every solver: assembly modes through change points, gaps and singular samples.

An assembly mode is the sign of a dyad's orientation (:meth:`~.dyads.DyadPlan.orientations`).
Closed-form solvers (the dyads, the classic closed forms) give each sample on a fixed set of
signs; a sweep with fixed signs passes a *change point* (the two modes meet: a parallelogram's
folded pose, a kite's, any s + l = p + q linkage) onto the other smooth branch with a kink in
velocity (or, for a kite, a jump in position).  :func:`track` follows the branch that is smooth
in velocity instead: at each local minimum of a group's singularity measure it extrapolates the
positions of the last samples (quadratic in the distance travelled by the inputs, i.e. continuity
of velocity) and keeps, after the singular sample, the mode whose positions are the closer.  After
a gap (samples that cannot be assembled) every solver resumes on the requested modes.

:func:`repair_singular` gives every method the same answer at an exactly singular sample: its
velocities and accelerations are the limit from the smooth branch (interpolated from the
neighbours on both sides), its position is the solver's where that agrees, else the interpolated
pose polished by Newton's method; such samples are ``NEAR_SINGULAR``.
"""

from __future__ import annotations

import numpy as np

#: a sample whose measure is below this is singular (velocities from the neighbours)
SINGULAR_TOL = 1e-6
#: a local minimum of a group's measure below this is a candidate change point (the measure is about
#: |sin| of the angle to the change point, so a grid of up to ~10 degrees per sample still finds it)
CANDIDATE_TOL = 0.1


def wrap(a):
    return np.angle(np.exp(1j * a))


def pose_distance(q1, q2, length):
    """A distance between poses (..., nq): positions over *length* plus rotations (wrapped), summed."""
    d = q1 - q2
    d[..., 2::3] = wrap(d[..., 2::3])
    return np.sqrt(np.sum(d[..., 0::3] ** 2 + d[..., 1::3] ** 2, axis=-1)) / length + np.sqrt(
        np.sum(d[..., 2::3] ** 2, axis=-1)
    )


def arc(inputs):
    """Distance travelled by the inputs along each sweep, shape (B, n), from inputs (B, n, nd)."""
    step = np.sqrt(np.sum(np.diff(inputs, axis=1) ** 2, axis=-1))
    return np.concatenate((np.zeros(inputs.shape[:1] + (1,)), np.cumsum(step, axis=1)), axis=1)


def lagrange(xs, ys, x):
    """Value at x of the polynomial through (xs[k], ys[k]); ys (m, ...)."""
    out = 0.0
    for k in range(len(xs)):
        w = 1.0
        for j in range(len(xs)):
            if j != k:
                w *= (x - xs[j]) / (xs[k] - xs[j])
        out = out + w * ys[k]
    return out


def _extrapolate(qrow, s, base):
    """Poses at abscissa s from the samples *base*: rotations unwrapped first."""
    qs = qrow[base].copy()
    qs[:, 2::3] = np.unwrap(qs[:, 2::3], axis=0)
    return qs


def solve_patterns(solve_fixed, drv, signs):
    """Solve every sample with its own signs (N, G) by grouping the samples by sign pattern."""
    N = drv.shape[-1]
    if signs.shape[1] == 0 or np.all(signs == signs[:1]):
        return solve_fixed(drv, signs[0] if N else signs.reshape(-1))
    pats, inv = np.unique(signs, axis=0, return_inverse=True)
    inv = inv.reshape(-1)
    out = None
    for p, pat in enumerate(pats):
        idx = np.nonzero(inv == p)[0]
        part = solve_fixed(drv[..., idx], pat)
        if out is None:
            out = [np.empty((N,) + x.shape[1:]) for x in part]
        for o, x in zip(out, part):
            o[idx] = x
    return tuple(out)


def isolated_singular(ok, gm):
    """Failed samples (B, n) between two assembled ones whose measure is small: a singular pose, not a gap."""
    iso = np.zeros_like(ok)
    if ok.shape[1] >= 3:
        small = np.nanmin(np.where(np.isfinite(gm), gm, np.inf), axis=-1) < CANDIDATE_TOL
        iso[:, 1:-1] = ~ok[:, 1:-1] & ok[:, :-2] & ok[:, 2:] & small[:, :-2] & small[:, 2:]
        # the first or last sample, next to two assembled ones
        iso[:, 0] = ~ok[:, 0] & ok[:, 1] & ok[:, 2] & small[:, 1]
        iso[:, -1] = ~ok[:, -1] & ok[:, -2] & ok[:, -3] & small[:, -2]
    return iso


def track(solve_fixed, drv, signs0, B, n, inputs, length, keyed, first=None):
    """Solve a batch of sweeps on the branches that are smooth in velocity.

    Parameters
    ----------
    solve_fixed : callable
        ``solve_fixed(drv, signs) -> (q, qd, qdd, measures)`` for samples drv (nd, 3, N) on
        signs (G,): coordinates (N, nq) and each group's singularity measure (N, G).
    drv : ndarray, shape (nd, 3, B * n)
    signs0 : ndarray, shape (G,)
        The requested modes; the sweep starts on them and resumes on them after a gap.
    inputs : ndarray, shape (B, n, nd)
    length : float
        Characteristic length, m.
    keyed : ndarray of bool, shape (G,)
        Groups with two assembly modes.
    first : tuple, optional
        ``solve_fixed(drv, signs0)`` when the caller has it already (not solved again).

    Returns
    -------
    q, qd, qdd : ndarray, shape (B * n, nq)
    measures : ndarray, shape (B * n, G)
    signs : ndarray, shape (B * n, G)
    """
    G = len(signs0)
    signs0 = np.asarray(signs0, float)
    q, qd, qdd, gm = solve_fixed(drv, signs0) if first is None else first
    S = np.broadcast_to(signs0, (B * n, G))  # read-only until a flip
    if G == 0 or not keyed.any() or n < 3:
        return q, qd, qdd, gm, S
    if np.min(np.min(gm, axis=0)[keyed], initial=np.inf) >= CANDIDATE_TOL:  # NaN (failed samples) compares False
        return q, qd, qdd, gm, S  # every sample well away from a change point
    S0, S = S, S.copy()
    rows = np.nonzero(~(np.min(gm.reshape(B, n, G)[..., keyed], axis=(1, 2)) >= CANDIDATE_TOL))[0]
    xs_all = arc(inputs[rows])
    flipped = False
    for r, b in enumerate(rows):
        flipped |= _track_row(solve_fixed, drv, S, q, qd, qdd, gm, b, n, G, xs_all[r], length, keyed)
    if not flipped:
        S = S0  # one mode throughout (a broadcast view: callers test its stride)
    return q, qd, qdd, gm, S


def _candidates(gr, ok, keyed, k0):
    """Candidate change points (sample, group) at or after k0 of one sweep, in order."""
    iso = isolated_singular(ok[None], gr[None])[0]
    ge = np.where(np.isfinite(gr), gr, np.where(iso[:, None], 0.0, np.inf))
    ge[:, ~keyed] = np.inf
    c = (ge[1:-1] < CANDIDATE_TOL) & (ge[1:-1] <= ge[:-2]) & (ge[1:-1] <= ge[2:])
    ks, gs = np.nonzero(c)
    ks = ks + 1
    sel = ks >= k0
    return list(zip(ks[sel].tolist(), gs[sel].tolist())), iso


def _track_row(solve_fixed, drv, S, q, qd, qdd, gm, b, n, G, xs, length, keyed):
    """Follow one sweep through its change points (in place); True where a group was flipped."""
    off = b * n
    any_flip = False
    k = 1
    ok = np.all(np.isfinite(q[off : off + n]), axis=-1)
    cands, iso = _candidates(gm[off : off + n], ok, keyed, k)
    while k < n - 1:
        flipped = None
        alts = _alternatives(solve_fixed, drv, S, off, n, cands)
        for kk, g in cands:
            s = _decide(alts, S, q, gm, off, kk, g, n, xs, length, ok, iso)
            if s is not None:
                flipped = (s, g)
                break
        if flipped is None:
            return any_flip
        s, g = flipped
        any_flip = True
        # to the end of this run of assembled (or singular) samples
        e = s
        while e < n and (ok[e] or iso[e]):
            e += 1
        S[off + s : off + e, g] *= -1.0
        idx = np.arange(off + s, off + e)
        part = solve_patterns(solve_fixed, drv[..., idx], S[idx])
        for arr, x in zip((q, qd, qdd, gm), part):
            arr[idx] = x
        k = s + 1
        ok = np.all(np.isfinite(q[off : off + n]), axis=-1)
        cands, iso = _candidates(gm[off : off + n], ok, keyed, k)
    return any_flip


def _alternatives(solve_fixed, drv, S, off, n, cands):
    """Poses of the samples k, k+1, k+2 of every candidate (k, g) with group g flipped, in one solve."""
    keys = [(s, g) for k, g in cands for s in range(k, min(k + 3, n))]
    keys = list(dict.fromkeys(keys))
    if not keys:
        return {}
    idx = np.array([off + s for s, _ in keys])
    sig = S[idx].copy()
    sig[np.arange(len(keys)), [g for _, g in keys]] *= -1.0
    qa = solve_patterns(solve_fixed, drv[..., idx], sig)[0]
    return {key: qa[m] for m, key in enumerate(keys)}


def _decide(alts, S, q, gm, off, k, g, n, xs, length, ok, iso):
    """The sample from which group g flips at the candidate k, or None."""
    base = []
    j = k - 1
    while j >= 0 and len(base) < 3 and (ok[j] or iso[j]):
        if ok[j] and gm[off + j, g] > SINGULAR_TOL:
            base.append(j)
        j -= 1
    if len(base) < 2:
        return None
    base = base[::-1]
    for s in range(k, min(k + 3, n)):
        if not ok[s]:
            if iso[s]:
                continue
            return None
        if gm[off + s, g] < SINGULAR_TOL:
            continue  # the modes meet here: the next sample decides
        qs = _extrapolate(q[off : off + n], s, base)
        pred = lagrange(xs[base], qs, xs[s])
        alt = alts[(s, g)]
        d_fix = pose_distance(pred, q[off + s], length)
        d_alt = pose_distance(pred, alt, length) if np.all(np.isfinite(alt)) else np.inf
        if d_alt < 0.5 * d_fix:
            return s
        if d_fix < 0.5 * d_alt:
            return None
        base = base[1:] + [s]
    return None


def repair_singular(q, qd, qdd, sing, iso, xs, B, n, polish):
    """Exactly singular samples from their neighbours (in place); returns the mask of samples repaired.

    q, qd, qdd : (B * n, nq); sing : (B * n,) smallest group measure (NaN where failed);
    iso : (B, n) failed samples that are singular poses; xs : (B, n) abscissae;
    polish(q0, index) -> (q, converged): Newton's method at that sample's driver values.
    """
    ok = np.all(np.isfinite(q), axis=-1).reshape(B, n)
    s3 = np.where(np.isfinite(sing), sing, np.inf).reshape(B, n)
    target = (ok & (s3 < SINGULAR_TOL)) | iso
    done = np.zeros(B * n, dtype=bool)
    good = ok & (s3 >= SINGULAR_TOL)
    for b, k in np.argwhere(target):
        left = [j for j in range(k - 1, max(k - 3, -1), -1) if good[b, j]]
        right = [j for j in range(k + 1, min(k + 3, n)) if good[b, j]]
        # only neighbours next to k on each side (no gap in between)
        left = [j for m, j in enumerate(left) if j == k - 1 - m]
        right = [j for m, j in enumerate(right) if j == k + 1 + m]
        if not left and not right:
            continue
        if not left or not right:  # at an end of a run: extrapolate from one side
            side = left if left else right
            j = side[-1]
            step = -1 if left else 1
            while len(side) < 3 and 0 <= j + step < n and good[b, j + step]:
                j += step
                side.append(j)
            left, right = (side, []) if left else ([], side)
        nodes = np.array(sorted(left + right)) + b * n
        x = xs[b, nodes - b * n]
        qs = q[nodes].copy()
        qs[:, 2::3] = np.unwrap(qs[:, 2::3], axis=0)
        qi = lagrange(x, qs, xs[b, k])
        i = b * n + k
        if iso[b, k] or not np.all(np.isfinite(q[i])) or pose_distance(q[i], qi, 1.0) > 1e-3:
            qn, conv = polish(qi, i)
            if not conv:
                continue
            q[i] = qn
        else:
            q[i, 2::3] = qi[2::3] + wrap(q[i, 2::3] - qi[2::3])
        qd[i] = lagrange(x, qd[nodes], xs[b, k])
        qdd[i] = lagrange(x, qdd[nodes], xs[b, k])
        done[i] = True
    return done
