"""Follower motion programs: segments stitched over one cam revolution (SVAJ).

A program is a list of :class:`Segment` s covering ``0 … 2 pi`` of cam angle
``theta``.  Each gives the follower displacement ``S`` (m for a translating
follower, rad for an oscillating one) and its exact derivatives per radian of
cam angle ``V = dS/dtheta``, ``A``, ``J``; at a constant cam speed ``omega``
(rad/s) the time rates are ``V omega``, ``A omega**2``, ``J omega**3``.
:meth:`MotionProgram.continuity` reports the jumps of S, V, A and J at every
junction (the fundamental law of cam design: S, V, A continuous, J finite).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..errors import Problem
from .errors import CamError
from .laws import PiecewiseLaw, get_law, polynomial_from_conditions

TWO_PI = 2 * math.pi
#: relative tolerance of the 360° coverage and of "no jump"
COVER_TOL = 1e-9


@dataclass(frozen=True)
class SegmentDef:
    """A segment as described (SI): what :func:`motion_program` stitches.

    Attributes
    ----------
    law : str
        A name of :data:`kinematica.cams.laws.LAWS`, an alias (``"345"``), or
        ``"polynomial"`` (solved from ``start``/``end`` conditions).
    duration : float
        Cam angle the segment lasts, rad.
    rise : float
        Change of displacement over the segment (negative for a fall), m or rad.
    name : str, optional
    start, end : dict, optional
        Polynomial segments: conditions ``{"s", "v", "a", "j"}`` (SI, per rad of
        cam angle).  ``start["s"]`` defaults to the previous segment's end and
        ``end["s"]`` to ``start["s"] + rise``.
    """

    law: str
    duration: float
    rise: float = 0.0
    name: str | None = None
    start: dict | None = None
    end: dict | None = None


@dataclass(frozen=True)
class Segment:
    """One compiled segment of a program.

    Attributes
    ----------
    name : str
    law : str
    start : float
        Cam angle where it begins, rad.
    duration : float
        rad.
    s0 : float
        Displacement at its start, m or rad.
    rise : float
        Displacement change, m or rad.
    shape : PiecewiseLaw or None
        The normalised law (None for a polynomial segment).
    coeffs : tuple of float
        Polynomial segments: ``S = sum(c_k x**k)``, ``x`` from the start, rad.
    """

    name: str
    law: str
    start: float
    duration: float
    s0: float
    rise: float
    shape: PiecewiseLaw | None = None
    coeffs: tuple = ()

    @property
    def stop(self) -> float:
        return self.start + self.duration

    def evaluate_local(self, x, order=3):
        """``S, V, A, J`` (per rad) at cam angle ``x`` from the segment's start; shape (order+1, n)."""
        x = np.atleast_1d(np.asarray(x, dtype=float))
        b = self.duration
        if self.shape is not None:
            y = self.shape.evaluate(x / b, order)
            scale = self.rise / b ** np.arange(order + 1)
            out = y * scale[:, None]
            out[0] += self.s0
            return out
        c = np.asarray(self.coeffs)
        out = np.empty((order + 1,) + x.shape)
        for n in range(order + 1):
            out[n] = np.polynomial.polynomial.polyval(x, c) if len(c) else 0.0
            c = np.polynomial.polynomial.polyder(c) if len(c) > 1 else np.zeros(1)
        return out

    def peaks(self) -> dict[str, float]:
        """Peak |V|, |A|, |J| over the segment, per rad, per rad², per rad³."""
        if self.shape is not None:
            p = self.shape.peaks
            b, h = self.duration, abs(self.rise)
            return {
                "velocity": h * p["velocity"] / b,
                "acceleration": h * p["acceleration"] / b**2,
                "jerk": h * p["jerk"] / b**3,
            }
        x = np.linspace(0.0, self.duration, 4001)
        y = np.abs(self.evaluate_local(x))
        return {"velocity": float(y[1].max()), "acceleration": float(y[2].max()), "jerk": float(y[3].max())}


@dataclass(frozen=True)
class Junction:
    """Where one segment meets the next.

    Attributes
    ----------
    index : int
        Index of the segment that begins here (0: the wrap at 360°/0°).
    angle : float
        Cam angle, rad.
    before, after : str
        Names of the segments on either side.
    jumps : dict
        ``{"S", "V", "A", "J"}`` → after minus before (SI per rad**k).
    discontinuous : tuple of str
        Which of S, V, A, J jump.
    """

    index: int
    angle: float
    before: str
    after: str
    jumps: dict
    discontinuous: tuple

    @property
    def describe(self) -> str:
        deg = math.degrees(self.angle)
        if not self.discontinuous:
            return f"junction {self.before!r} → {self.after!r} at {deg:.6g}°: S, V, A, J continuous"
        parts = ", ".join(f"{k} jumps by {self.jumps[k]:.6g}" for k in self.discontinuous)
        return f"junction {self.before!r} → {self.after!r} at {deg:.6g}°: {parts}"


@dataclass(frozen=True)
class MotionProgram:
    """A follower motion program over one cam revolution.

    Attributes
    ----------
    segments : tuple of Segment
        Consecutive, from 0 to 2 pi.
    kind : str
        ``"length"`` (translating follower, S in m) or ``"angle"`` (oscillating, S in rad).
    name : str
    """

    segments: tuple
    kind: str = "length"
    name: str = ""
    warnings: tuple = field(default=(), compare=False)

    def evaluate(self, theta, order: int = 3):
        """Displacement and its derivatives with respect to cam angle.

        Parameters
        ----------
        theta : array_like, shape (n,)
            Cam angle, rad (any value; taken modulo 2 pi).
        order : int
            Highest derivative (≤ 4).

        Returns
        -------
        ndarray, shape (order + 1, n)
            ``S`` (m or rad), ``V`` per rad, ``A`` per rad², ``J`` per rad³.
            At a junction the following segment's values are used.
        """
        th = np.mod(np.atleast_1d(np.asarray(theta, dtype=float)), TWO_PI)
        starts = np.array([s.start for s in self.segments[1:]])
        k = np.searchsorted(starts, th, side="right")
        out = np.empty((order + 1,) + th.shape)
        for m, seg in enumerate(self.segments):
            sel = k == m
            if np.any(sel):
                out[:, sel] = seg.evaluate_local(th[sel] - seg.start, order)
        return out

    def svaj(self, theta, omega: float | None = None):
        """S, V, A, J at cam angles *theta*; per second when *omega* (rad/s, constant) is given.

        Returns
        -------
        dict of ndarray, shape (n,)
            ``"S"`` (m or rad), ``"V"``, ``"A"``, ``"J"`` — per rad**k of cam angle,
            or per s**k (m/s, m/s², m/s³; rad/s… for an oscillating follower) with *omega*.
        """
        y = self.evaluate(theta)
        w = 1.0 if omega is None else float(omega)
        return {"S": y[0], "V": y[1] * w, "A": y[2] * w**2, "J": y[3] * w**3}

    def continuity(self, tol: float | None = None) -> list[Junction]:
        """Jumps of S, V, A and J at every junction, the 360°→0° wrap included.

        Parameters
        ----------
        tol : float, optional
            A jump counts when larger than ``tol`` times the scale of that
            quantity in the program (default 1e-9).
        """
        tol = COVER_TOL if tol is None else tol
        segs = self.segments
        ends = [s.evaluate_local([s.duration])[:, 0] for s in segs]
        begins = [s.evaluate_local([0.0])[:, 0] for s in segs]
        th = np.linspace(0, TWO_PI, 2881)
        scale = np.maximum(np.max(np.abs(self.evaluate(th)), axis=1), 1e-300)
        scale[0] = max(scale[0], max(abs(s.s0) + abs(s.rise) for s in segs))
        out = []
        for k in range(len(segs)):
            prev = segs[k - 1]
            jump = begins[k] - ends[k - 1]
            names = ("S", "V", "A", "J")
            jumps = {n: float(jump[m]) for m, n in enumerate(names)}
            disc = tuple(n for m, n in enumerate(names) if abs(jump[m]) > tol * max(scale[m], scale[0]))
            out.append(Junction(k, segs[k].start, prev.name, segs[k].name, jumps, disc))
        return out

    def peaks(self, omega: float | None = None) -> dict:
        """Peak |V|, |A|, |J| over the program and the cam angle of each, rad (and per s with *omega*)."""
        th = np.linspace(0, TWO_PI, 20001)
        y = self.svaj(th, omega)
        out = {}
        for key, n in (("velocity", "V"), ("acceleration", "A"), ("jerk", "J")):
            k = int(np.argmax(np.abs(y[n])))
            exact = max(s.peaks()[key] for s in self.segments) * (1.0 if omega is None else omega ** (" VAJ".index(n)))
            out[key] = {"value": float(max(exact, abs(y[n][k]))), "cam_angle": float(th[k])}
        return out

    @property
    def stroke(self) -> float:
        th = np.linspace(0, TWO_PI, 20001)
        s = self.evaluate(th, 0)[0]
        return float(s.max() - s.min())


def motion_program(segments, kind: str = "length", name: str = "", *, loc=("segments",)) -> MotionProgram:
    """Stitch segment definitions into a full-revolution program, checking it.

    Parameters
    ----------
    segments : sequence of SegmentDef
        In order of cam angle, starting at 0.
    kind : {"length", "angle"}
        Translating (S in m) or oscillating (S in rad) follower.

    Returns
    -------
    MotionProgram
        Its ``warnings`` name each junction where V or A jumps.

    Raises
    ------
    CamError
        Segments that do not cover 360° exactly, a displacement that does not
        return to its start, unknown laws, bad durations or polynomial
        conditions — every problem, each naming its segment.
    """
    problems = []
    compiled = []
    start = 0.0
    s = 0.0
    for k, d in enumerate(segments):
        nm = d.name or f"segment {k + 1}"
        where = (*loc, k)
        if not d.duration > 0:
            problems.append(
                Problem(
                    (*where, "duration"), f"{nm!r}: the duration must be positive, got {math.degrees(d.duration):g}°"
                )
            )
            continue
        if d.law == "polynomial":
            st = dict(d.start or {})
            en = dict(d.end or {})
            st.setdefault("s", s)
            en.setdefault("s", st["s"] + d.rise)
            try:
                c, _ = polynomial_from_conditions(st, en, d.duration)
            except ValueError as exc:
                problems.append(Problem(where, f"{nm!r}: {exc}"))
                continue
            seg = Segment(
                nm,
                "polynomial",
                start,
                d.duration,
                float(st["s"]),
                float(en["s"] - st["s"]),
                None,
                tuple(float(x) for x in c),
            )
        else:
            try:
                law = get_law(d.law)
            except KeyError as exc:
                problems.append(Problem((*where, "law"), f"{nm!r}: {exc.args[0]}"))
                continue
            rise = 0.0 if law.name == "dwell" else d.rise
            if law.name == "dwell" and d.rise:
                problems.append(Problem((*where, "rise"), f"{nm!r}: a dwell cannot rise or fall"))
            if law.name != "dwell" and d.rise == 0:
                problems.append(
                    Problem(
                        (*where, "rise"),
                        f"{nm!r}: a {law.name} segment needs a non-zero rise or fall (use 'dwell' for none)",
                    )
                )
            seg = Segment(nm, law.name, start, d.duration, s, rise, law)
        compiled.append(seg)
        start += d.duration
        s = seg.s0 + seg.rise
    total = sum(d.duration for d in segments)
    if segments and abs(total - TWO_PI) > COVER_TOL * TWO_PI:
        short = math.degrees(TWO_PI - total)
        acc = 0.0
        detail = ""
        for k, d in enumerate(segments):
            acc += max(d.duration, 0.0)
            if acc > TWO_PI * (1 + COVER_TOL):
                detail = f"; segment {k + 1} ({d.name or 'unnamed'!r}) runs past 360°, to {math.degrees(acc):.6g}°"
                break
        else:
            last = segments[-1].name or f"segment {len(segments)}"
            detail = f"; the last segment ({last!r}) ends at {math.degrees(total):.6g}°"
        problems.append(
            Problem(
                tuple(loc),
                f"the segments cover {math.degrees(total):.6g}°, "
                f"{'short of' if short > 0 else 'more than'} 360° by "
                f"{abs(short):.6g}°{detail}",
            )
        )
    if not segments:
        problems.append(Problem(tuple(loc), "a program needs at least one segment"))
    if compiled and not problems:
        s_first = compiled[0].s0
        s_last = compiled[-1].s0 + compiled[-1].rise
        span = max(max(abs(x.s0), abs(x.s0 + x.rise)) for x in compiled) or 1.0
        if abs(s_last - s_first) > 1e-9 * span:
            problems.append(
                Problem(
                    (*loc, len(compiled) - 1),
                    f"the follower does not return to its start over the revolution: it ends "
                    f"segment {compiled[-1].name!r} at {s_last:.6g}, starts at {s_first:.6g} "
                    f"(net rise {s_last - s_first:.6g})",
                )
            )
    if problems:
        raise CamError(problems)
    prog = MotionProgram(tuple(compiled), kind, name)
    warns = []
    for jn in prog.continuity():
        if "S" in jn.discontinuous:
            warns.append(f"displacement jumps at the {jn.describe.split(':', 1)[0]} (impossible motion)")
        elif "V" in jn.discontinuous:
            warns.append(f"velocity jumps (infinite acceleration) at the {jn.describe.split(':', 1)[0]}")
        elif "A" in jn.discontinuous:
            warns.append(f"acceleration jumps (infinite jerk) at the {jn.describe.split(':', 1)[0]}")
    # interior breaks of piecewise laws with jumps (parabolic: jerk infinite in the middle)
    return MotionProgram(prog.segments, kind, name, tuple(warns))
