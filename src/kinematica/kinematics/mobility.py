"""Mobility: the Gruebler/Kutzbach count and the numerical mobility from rank(Phi_q)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..model.mechanism import HALF_JOINTS, Mechanism
from . import constraints as C


@dataclass(frozen=True)
class Mobility:
    """Degrees of freedom of a mechanism.

    Attributes
    ----------
    gruebler : int
        ``3 (n - 1) - 2 j1 - j2`` with n links counting the ground, j1 full
        joints (a pin of m links counts m - 1) and j2 half joints.
    numerical : int
        ``nq - rank(Phi_q)`` at the configuration examined.
    redundant : int
        Constraint equations that repeat others there (``m - rank``).
    passive : tuple of str
        Bodies that can turn on their own without moving anything else.
    explanation : str
        Why the two counts differ, when they do.
    """

    gruebler: int
    numerical: int
    redundant: int
    n_links: int
    full_joints: int
    half_joints: int
    passive: tuple = ()
    explanation: str = ""


def mobility(mech: Mechanism, q=None, *, tol=1e-9) -> Mobility:
    """Count the degrees of freedom, by formula and from the Jacobian's rank.

    Parameters
    ----------
    mech : Mechanism
    q : ndarray, shape (nq,), optional
        Configuration for the numerical count (default: the sketch).
    """
    n_links = mech.n_bodies + 1
    j1 = sum(1 for e in mech.joints if not isinstance(e, HALF_JOINTS))
    j2 = sum(1 for e in mech.joints if isinstance(e, HALF_JOINTS))
    grub = 3 * (n_links - 1) - 2 * j1 - j2
    q = mech.sketch_q() if q is None else np.asarray(q, dtype=float)
    _, jac, _, _ = C.evaluate(mech, q, drivers=False)
    m = jac.shape[0]
    if m:
        scale = np.ones(mech.nq)
        scale[0::3] = scale[1::3] = 1.0 / mech.characteristic_length  # metres and radians on one footing
        sv = np.linalg.svd(jac * scale, compute_uv=False)
        rank = int(np.sum(sv > tol * sv[0])) if sv.size else 0
    else:
        rank = 0
    numerical = mech.nq - rank
    redundant = m - rank
    passive = []
    if numerical > 0 and m:
        _, _, vt = np.linalg.svd(jac)
        null = vt[rank:]
        for b in mech.bodies:
            # a null-space direction that turns only this body: a passive rotation
            e = np.zeros(mech.nq)
            e[3 * b.index + 2] = 1.0
            if np.linalg.norm(null @ e) > 1 - 1e-9 and np.linalg.norm(jac @ e) < 1e-12 * mech.characteristic_length:
                passive.append(b.name)
    why = []
    if numerical != grub:
        if redundant:
            why.append(
                f"{redundant} constraint equation{'s' if redundant > 1 else ''} repeat{'s' if redundant == 1 else ''} "
                "others in this geometry (a redundant constraint or special geometry such as a parallelogram)"
            )
        if passive:
            why.append("passive degree(s) of freedom: " + ", ".join(passive) + " can turn freely")
        if not why:
            why.append("the joints are dependent in this configuration (a singular pose)")
    return Mobility(grub, numerical, redundant, n_links, j1, j2, tuple(passive), "; ".join(why))
