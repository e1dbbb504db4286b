"""Design to a target ratio: search tooth counts, ranked by ratio error, with constraints.

Every search returns a list of :class:`Candidate` sorted by the relative
error ``|ratio/target − 1|`` (then by fewer teeth in total).  Ratios are
sizes (reductions ``ω_in/ω_out`` ≥ or ≤ 1 as the target asks); the sign
of each candidate's speed ratio is reported in ``signed_ratio``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .errors import DesignError
from .trains import PlanetaryTrain


@dataclass(frozen=True)
class Candidate:
    """One design.

    Attributes
    ----------
    kind : str
        ``"simple"``, ``"compound"``, ``"reverted"`` or ``"planetary"``.
    teeth : tuple of int
        Driver, driven of each stage in order (planetary: sun, planet, ring).
    ratio : float
        ``ω_in / ω_out`` in size.
    error : float
        ``ratio / target − 1``.
    signed_ratio : float
        ``ω_out / ω_in`` with sign.
    centre_distance : float or None
        m, when a module was given.
    """

    kind: str
    teeth: tuple
    ratio: float
    error: float
    signed_ratio: float
    centre_distance: float | None = None


def _check(target, teeth_range, min_teeth):
    lo, hi = teeth_range
    if not target > 0:
        raise DesignError("gear design", f"the target ratio must be positive, got {target!r}")
    if not (int(lo) == lo and int(hi) == hi and 3 <= lo <= hi):
        raise DesignError("gear design", f"the teeth range must be integers 3 ≤ low ≤ high, got {teeth_range!r}")
    return max(int(lo), int(min_teeth)), int(hi)


def _ranked(cands, n):
    cands = [
        Candidate(
            c.kind,
            tuple(int(z) for z in c.teeth),
            float(c.ratio),
            float(c.error),
            float(c.signed_ratio),
            None if c.centre_distance is None else float(c.centre_distance),
        )
        for c in cands
    ]
    cands.sort(key=lambda c: (round(abs(c.error), 14), sum(c.teeth)))
    return cands[:n]


def design_simple(target: float, teeth=(12, 100), *, min_teeth=12, n=10, module=None, max_centre_distance=None):
    """One external pair ``z_driven / z_driver ≈ target``.

    Parameters
    ----------
    target : float
        ``ω_in / ω_out``, size.
    teeth : (int, int)
        Range of teeth of each gear.
    min_teeth : int
        Least teeth (e.g. to avoid undercut: 18 at 20°).
    module, max_centre_distance : float, optional
        m; candidates whose centre distance exceeds the limit are dropped.
    """
    lo, hi = _check(target, teeth, min_teeth)
    z = np.arange(lo, hi + 1)
    out = []
    for z1 in z:
        z2 = int(np.clip(round(z1 * target), lo, hi))
        for zz in {z2, max(lo, z2 - 1), min(hi, z2 + 1)}:
            a = module * (z1 + zz) / 2 if module else None
            if max_centre_distance and a and a > max_centre_distance:
                continue
            r = zz / z1
            out.append(Candidate("simple", (int(z1), int(zz)), r, r / target - 1, -1 / r, a))
    if not out:
        raise DesignError("gear design", "no simple pair meets the constraints")
    return _ranked(list({c.teeth: c for c in out}.values()), n)


def design_compound(
    target: float, teeth=(12, 80), *, stages=2, min_teeth=12, n=10, reverted=False, module=None, modules=None
):
    """Compound (or reverted) train of *stages* stages: ``Π z_driven / z_driver ≈ target``.

    For two stages the search is exhaustive (each first-stage ratio is
    completed by the nearest second-stage ratio, by bisection in the sorted
    list of all pairs).  ``reverted=True`` keeps input and output coaxial:
    ``m₁(z₁ + z₂) = m₂(z₃ + z₄)`` with ``modules = (m₁, m₂)`` (equal by default).
    """
    lo, hi = _check(target, teeth, min_teeth)
    if stages < 2:
        raise DesignError("gear design", f"a compound train needs at least 2 stages, got {stages}")
    z = np.arange(lo, hi + 1)
    Z1, Z2 = np.meshgrid(z, z, indexing="ij")
    pr = (Z2 / Z1).ravel()
    pz1, pz2 = Z1.ravel(), Z2.ravel()
    order = np.argsort(pr)
    sr, s1, s2 = pr[order], pz1[order], pz2[order]
    out = []
    if reverted:
        if stages != 2:
            raise DesignError("gear design", "reverted trains are searched with 2 stages")
        m1, m2 = modules if modules is not None else (module or 1.0, module or 1.0)
        sums = {}
        for a_, b_ in zip(pz1, pz2):
            sums.setdefault(m1 * (a_ + b_), []).append((a_, b_))
        for za, zb in zip(pz1, pz2):
            need = m1 * (za + zb) / m2
            if abs(need - round(need)) > 1e-9:
                continue
            S = int(round(need))
            for zc in range(lo, min(hi, S - lo) + 1):
                zd = S - zc
                if not lo <= zd <= hi:
                    continue
                r = (zb / za) * (zd / zc)
                if abs(r / target - 1) < 0.05:
                    a = m1 * (za + zb) / 2 if (module or modules) else None
                    out.append(
                        Candidate("reverted", (int(za), int(zb), int(zc), int(zd)), r, r / target - 1, r and 1 / r, a)
                    )
        if not out:
            raise DesignError("gear design", f"no reverted train within 5% of {target:g} in teeth {lo}..{hi}")
        return _ranked(out, n)
    # stages - 2 leading stages fixed at the nearest equal split, then an exhaustive 2-stage completion
    lead = target ** ((stages - 2) / stages)
    prefix = []
    for _ in range(stages - 2):
        k = int(np.argmin(np.abs(np.log(sr / lead ** (1 / (stages - 2))))))
        prefix.append((int(s1[k]), int(s2[k])))
    rest = target / float(np.prod([b / a for a, b in prefix])) if prefix else target
    for r1, a, b in zip(pr, pz1, pz2):
        want = rest / r1
        k = np.searchsorted(sr, want)
        for kk in (k - 1, k):
            if 0 <= kk < sr.size:
                r = r1 * sr[kk] * (rest and target / rest)
                teeth_t = tuple(x for p in prefix for x in p) + (int(a), int(b), int(s1[kk]), int(s2[kk]))
                sign = (-1) ** stages
                out.append(Candidate("compound", teeth_t, r, r / target - 1, sign / r))
    out = _ranked(out, 50 * n)
    seen, uniq = set(), []
    for c in out:
        key = tuple(sorted(zip(c.teeth[::2], c.teeth[1::2])))
        if key not in seen:
            seen.add(key)
            uniq.append(c)
    return uniq[:n]


def design_planetary(
    target: float,
    teeth=(12, 120),
    *,
    n_planets=3,
    min_teeth=12,
    n=10,
    module=None,
    input="sun",
    output="arm",
    fixed="ring",
):
    """Simple planetary sets (sun, planets, ring) for a speed ratio ``ω_input / ω_output ≈ target``.

    Only sets that assemble are returned: ``z_r = z_s + 2 z_p``, ``(z_s + z_r)/n``
    an integer, planets that do not clash.
    """
    lo, hi = _check(target, teeth, min_teeth)
    members = {input, output, fixed}
    if members != {"sun", "ring", "arm"}:
        raise DesignError("gear design", "input, output and fixed must be sun, ring and arm in some order")
    out = []
    for zs in range(lo, hi + 1):
        for zp in range(lo, hi + 1):
            zr = zs + 2 * zp
            if zr > hi * 3:
                break
            pt = PlanetaryTrain(zs, zp, zr, n_planets=n_planets, module=module)
            if pt.problems():
                continue
            sp = pt.speeds(**{fixed: 0.0, input: 1.0})
            if abs(sp[output]) < 1e-12:
                continue
            r = 1.0 / sp[output]
            out.append(
                Candidate(
                    "planetary",
                    (zs, zp, zr),
                    abs(r),
                    abs(r) / target - 1,
                    sp[output],
                    pt.centre_distances()[0] if module else None,
                )
            )
    if not out:
        raise DesignError("gear design", f"no planetary set with {n_planets} planets assembles in teeth {lo}..{hi}")
    return _ranked(out, n)


def design(kind: str, target: float, **kw):
    """Dispatch by name: ``"simple"``, ``"compound"``, ``"reverted"``, ``"planetary"``."""
    if kind == "simple":
        return design_simple(target, **kw)
    if kind == "compound":
        return design_compound(target, **kw)
    if kind == "reverted":
        return design_compound(target, reverted=True, **kw)
    if kind == "planetary":
        return design_planetary(target, **kw)
    raise DesignError("gear design", f"kind must be simple, compound, reverted or planetary, got {kind!r}")


__all__ = ["Candidate", "design", "design_simple", "design_compound", "design_planetary"]
