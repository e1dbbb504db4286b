"""Circuit, branch and order defects of a four-bar between its precision positions.

A synthesised four-bar meets its precision positions, but perhaps not in one motion of
its crank.  With the crank O2A driving (Chase & Mirth, *Circuits and branches of
single-degree-of-freedom planar linkages*, 1993; Balli & Chand, *Defects in link
mechanisms and solution rectification*, 2002):

* **circuit defect** -- the positions lie on different *circuits*: assembly sets that
  cannot be reached from one another without taking the linkage apart;
* **branch defect** -- they lie on one circuit but on different *branches* of it,
  separated by a stationary (toggle) configuration at which the crank cannot drive on;
* **order defect** -- they lie on one branch but the crank, turning one way, meets them
  in another order.

For the crank-driven four-bar all three follow exactly from the Grashof classification
(:func:`kinematica.kinematics.grashof.classify_four_bar`) and the side ``sigma`` of the
directed line A->O4 on which B lies (+1 "open", -1 "crossed"): at a crank angle the dyad
A-B-O4 has the two assemblies ``sigma = +-1``, which meet only where coupler and rocker
are in line -- the input's limits.  So

* a crank that turns fully has two circuits, ``sigma = +1`` and ``sigma = -1``, each one
  branch;
* a crank limited to an interval ``[lo, hi]`` (a rocker) has one circuit per interval
  (one for a non-Grashof linkage, two mirror-image ones for a Grashof double-rocker or
  rocker-crank), made of the two branches ``sigma = +-1`` joined at the limits;
* on a branch the crank angle is monotonic; on a full-turn circuit it is cyclic.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .errors import SynthesisError

TWO_PI = 2 * math.pi

__all__ = ["DefectReport", "four_bar_defects"]


@dataclass(frozen=True)
class DefectReport:
    """Defects of a four-bar's precision positions (see :func:`four_bar_defects`).

    Attributes
    ----------
    circuit, branch, order : bool
        True when the positions have that defect.
    circuits : tuple of int
        Circuit index of each position (0, 1).
    branches : tuple of int
        ``sigma`` of each position: +1 (open: B left of A->O4) or -1 (crossed).
    input_angles : ndarray, shape (n,)
        Crank angle of each position relative to the ground line O2->O4, rad.
    direction : int
        +1 when the crank turning counter-clockwise (increasing angle) meets the
        positions in order, -1 clockwise, 0 when neither (or with a circuit or branch defect).
    kind : str
        The Grashof kind of the linkage.
    input_turns_fully : bool
    messages : list of str
        One sentence per defect found.
    unassembled : tuple of int
        Positions (0-based) at which the linkage does not assemble at all (then ``ok`` is False).
    """

    circuit: bool
    branch: bool
    order: bool
    circuits: tuple
    branches: tuple
    input_angles: np.ndarray
    direction: int
    kind: str
    input_turns_fully: bool
    messages: list = field(default_factory=list)
    unassembled: tuple = ()

    @property
    def ok(self) -> bool:
        """True when there is no defect."""
        return not (self.circuit or self.branch or self.order or self.unassembled)

    def summary(self) -> str:
        """One line: ``"no defects"`` or the defects found."""
        return "no defects" if self.ok else "; ".join(self.messages)

    def to_dict(self) -> dict:
        """Plain data for JSON/YAML reports."""
        return {
            "circuit": self.circuit,
            "branch": self.branch,
            "order": self.order,
            "circuits": list(self.circuits),
            "branches": list(self.branches),
            "input_angles_deg": [math.degrees(v) for v in self.input_angles],
            "direction": self.direction,
            "kind": self.kind,
            "messages": list(self.messages),
            "unassembled": list(self.unassembled),
        }


def _strictly_increasing(u):
    return bool(np.all(np.diff(u) > 0))


def four_bar_defects(O2, O4, A, B, *, rtol: float = 1e-7) -> DefectReport:
    """Check a crank-driven four-bar's precision positions for circuit, branch and order defects.

    Parameters
    ----------
    O2, O4 : array_like, shape (2,)
        Ground pivots of the crank and the rocker, m.
    A, B : array_like, shape (n, 2)
        The crank pin and the coupler-rocker pin at each precision position, in the order
        the positions are to be met, m.
    rtol : float
        Relative tolerance on the link lengths being the same in every position.

    Returns
    -------
    DefectReport

    Raises
    ------
    SynthesisError
        When the positions are not of one linkage (the lengths differ between them).
    """
    from ..kinematics.grashof import classify_four_bar

    O2, O4 = np.asarray(O2, dtype=float), np.asarray(O4, dtype=float)
    A, B = np.atleast_2d(np.asarray(A, dtype=float)), np.atleast_2d(np.asarray(B, dtype=float))
    if A.shape != B.shape or A.ndim != 2 or A.shape[1] != 2 or len(A) < 1:
        raise SynthesisError(f"A and B must both have shape (n, 2); got {A.shape} and {B.shape}")
    a = np.hypot(*(A - O2).T)
    b = np.hypot(*(B - A).T)
    c = np.hypot(*(B - O4).T)
    d = float(np.hypot(*(O4 - O2)))
    scale = d + a[0] + b[0] + c[0]
    for name, v in (("crank", a), ("coupler", b), ("rocker", c)):
        if np.ptp(v) > rtol * scale:
            raise SynthesisError(
                f"the positions are not of one linkage: the {name} length varies from "
                f"{v.min():.9g} m to {v.max():.9g} m"
            )
    cls = classify_four_bar(d, float(a[0]), float(b[0]), float(c[0]))
    gamma = math.atan2(O4[1] - O2[1], O4[0] - O2[0])
    phi = np.arctan2(A[:, 1] - O2[1], A[:, 0] - O2[0]) - gamma
    phi = np.pi - np.mod(np.pi - phi, TWO_PI)  # (-pi, pi]
    u, w = O4 - A, B - A
    cross = u[:, 0] * w[:, 1] - u[:, 1] * w[:, 0]
    sigma = np.where(cross >= 0, 1, -1)
    n = len(phi)
    msgs = []
    if cls.input_turns_fully:
        circuits = tuple(0 if s > 0 else 1 for s in sigma)
        intervals = [0] * n
    else:
        intervals = []
        for p in phi:
            k_best, dist = 0, math.inf
            for k, (lo, hi) in enumerate(cls.input_ranges):
                y = lo + np.mod(p - lo, TWO_PI)
                dd = 0.0 if y <= hi else min(y - hi, lo + TWO_PI - y)
                if dd < dist:
                    k_best, dist = k, dd
            intervals.append(k_best)
        circuits = tuple(intervals)
    circuit = len(set(circuits)) > 1
    branch = False
    if circuit:
        msgs.append(
            f"circuit defect: the positions lie on {len(set(circuits))} circuits "
            f"(circuit of each position: {list(circuits)}); the linkage must be taken apart to reach them all"
        )
    else:
        branch = len(set(sigma.tolist())) > 1
        if branch:
            msgs.append(
                "branch defect: the positions lie on both branches of one circuit "
                f"(branch of each position: {['open' if s > 0 else 'crossed' for s in sigma]}), separated "
                "by a toggle position the crank cannot drive through"
            )
    order, direction = False, 0
    if not (circuit or branch) and n >= 2:
        if cls.input_turns_fully:
            ccw = np.mod(phi - phi[0], TWO_PI)
            cw = np.mod(phi[0] - phi, TWO_PI)
            if _strictly_increasing(ccw):
                direction = 1
            elif _strictly_increasing(cw):
                direction = -1
        else:
            lo, _ = cls.input_ranges[intervals[0]]
            v = lo + np.mod(phi - lo + 1e-12, TWO_PI) - 1e-12
            if _strictly_increasing(v):
                direction = 1
            elif _strictly_increasing(-v):
                direction = -1
        order = direction == 0
        if order:
            msgs.append(
                "order defect: turning either way the crank meets the positions in another order "
                f"(crank angles from the ground line: {[round(math.degrees(x), 4) for x in phi]} deg)"
            )
    elif n == 1:
        direction = 1
    return DefectReport(
        circuit,
        branch,
        order,
        circuits,
        tuple(int(s) for s in sigma),
        phi,
        direction,
        cls.kind,
        cls.input_turns_fully,
        msgs,
    )
