"""The external Geneva mechanism with n slots: geometry and wheel kinematics.

The crank (drive pin on radius ``a``) turns at constant ``omega``; the wheel
centre is ``C = a / sin(pi/n)`` from the crank centre so the pin enters and
leaves the slots tangentially.  With ``lambda = a / C = sin(pi/n)`` and the
crank angle ``theta`` measured from the line of centres (pin deepest in the
slot at ``theta = 0``), during indexing (``|theta| <= pi/2 - pi/n``)::

    tan(beta) = lambda sin(theta) / (1 - lambda cos(theta))
    omega_w / omega = lambda (cos(theta) - lambda) / (1 - 2 lambda cos(theta) + lambda**2)
    alpha_w / omega**2 = -lambda (1 - lambda**2) sin(theta) / (1 - 2 lambda cos(theta) + lambda**2)**2

(signs for the wheel turning opposite to the crank are dropped: magnitudes are
what matters; :func:`geneva_motion` returns the wheel angle positive in the
index direction).  Peak velocity ratio ``lambda / (1 - lambda)`` at ``theta = 0``
(2.4142 for 4 slots); peak acceleration where
``cos(theta) = -(1 + lambda**2)/(4 lambda) + sqrt(((1 + lambda**2)/(4 lambda))**2 + 2)``
(5.407 omega**2 at ±11.46° for 4 slots).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import Problem
from .errors import CamError


@dataclass(frozen=True)
class GenevaGeometry:
    """Dimensions of an external Geneva drive (SI).

    Attributes
    ----------
    slots : int
    crank_radius : float
        Drive-pin circle radius ``a``, m.
    centre_distance : float
        Crank centre to wheel centre ``C = a / sin(pi/n)``, m.
    wheel_radius : float
        Wheel centre to the slot mouths ``sqrt(C**2 - a**2)``, m.
    slot_depth : float
        Least slot length ``a + R - C`` the pin travels, m.
    index_angle : float
        Crank rotation while the wheel moves, ``pi - 2 pi/n``, rad.
    dwell_angle : float
        Crank rotation while the wheel is locked, ``pi + 2 pi/n``, rad.
    wheel_step : float
        Wheel rotation per index, ``2 pi / n``, rad.
    """

    slots: int
    crank_radius: float
    centre_distance: float
    wheel_radius: float
    slot_depth: float
    index_angle: float
    dwell_angle: float
    wheel_step: float

    @property
    def ratio(self) -> float:
        """``lambda = a / C = sin(pi/n)``."""
        return self.crank_radius / self.centre_distance


def geneva_geometry(slots: int, crank_radius: float = 1.0) -> GenevaGeometry:
    """Geometry of an external Geneva with *slots* slots and a drive pin on radius *crank_radius* (m).

    Raises
    ------
    CamError
        Fewer than 3 slots or a non-positive crank radius.
    """
    problems = []
    if int(slots) != slots or slots < 3:
        problems.append(Problem(("slots",), f"a Geneva wheel needs at least 3 slots, got {slots}"))
    if not crank_radius > 0:
        problems.append(Problem(("crank_radius",), f"must be positive, got {crank_radius:g} m"))
    if problems:
        raise CamError(problems)
    n = int(slots)
    a = float(crank_radius)
    c = a / math.sin(math.pi / n)
    r = math.sqrt(c * c - a * a)
    return GenevaGeometry(n, a, c, r, a + r - c, math.pi - 2 * math.pi / n, math.pi + 2 * math.pi / n, 2 * math.pi / n)


@dataclass(frozen=True)
class GenevaMotion:
    """Wheel motion over crank angles (SI).

    Attributes
    ----------
    crank_angle : ndarray, shape (m,)
        Crank angle from the line of centres, rad, in ``[-pi, pi)`` order as given.
    engaged : ndarray of bool, shape (m,)
    wheel_angle : ndarray, shape (m,)
        Wheel rotation from its mid-index position, rad (``±pi/n`` at the ends; held in the dwell).
    wheel_velocity, wheel_acceleration : ndarray, shape (m,)
        rad/s, rad/s² at crank speed ``omega``.
    omega : float
        Crank speed, rad/s.
    geometry : GenevaGeometry
    """

    crank_angle: np.ndarray
    engaged: np.ndarray
    wheel_angle: np.ndarray
    wheel_velocity: np.ndarray
    wheel_acceleration: np.ndarray
    omega: float
    geometry: GenevaGeometry


def geneva_motion(geometry: GenevaGeometry, crank_angle, omega: float = 1.0) -> GenevaMotion:
    """Wheel angle, velocity and acceleration at crank angles (rad, from the line of centres).

    Computed from the pin's position relative to the wheel centre
    (``beta = atan2``), with exact time derivatives.
    """
    th = np.asarray(crank_angle, dtype=float)
    wrapped = np.mod(th + np.pi, 2 * np.pi) - np.pi
    half = geometry.index_angle / 2
    engaged = np.abs(wrapped) <= half + 1e-15
    lam = geometry.ratio
    c, s = np.cos(wrapped), np.sin(wrapped)
    # pin relative to the wheel centre, in units of C: (lam c - 1, lam s); wheel angle measured from -x
    x, y = 1 - lam * c, lam * s
    beta = np.arctan2(y, x)
    den = 1 - 2 * lam * c + lam * lam
    ratio = lam * (c - lam) / den
    accel = -lam * (1 - lam * lam) * s / den**2
    step = geometry.wheel_step / 2
    beta = np.where(engaged, beta, np.where(wrapped > 0, step, -step))
    return GenevaMotion(
        th,
        engaged,
        beta,
        np.where(engaged, ratio * omega, 0.0),
        np.where(engaged, accel * omega**2, 0.0),
        float(omega),
        geometry,
    )


def geneva_peaks(geometry: GenevaGeometry) -> dict:
    """Peaks of the wheel motion per unit crank speed, from the closed forms.

    Returns
    -------
    dict
        ``velocity_ratio`` (max omega_w/omega, at crank angle 0), ``acceleration``
        (max |alpha_w|/omega**2) and ``acceleration_at`` (crank angle, rad, of the
        positive-side peak; the other is its negative), ``entry_acceleration``
        (|alpha_w|/omega**2 as the pin enters, the jump from the dwell: tan(pi/n)),
        ``index_angle``, ``dwell_angle`` (rad).
    """
    lam = geometry.ratio
    k = (1 + lam * lam) / (4 * lam)
    cth = -k + math.sqrt(k * k + 2)
    th = math.acos(cth)
    sth = math.sin(th)
    acc = lam * (1 - lam * lam) * sth / (1 - 2 * lam * cth + lam * lam) ** 2
    half = geometry.index_angle / 2
    if th > half:  # the peak lies outside the engagement: the largest value is at entry
        th = half
        acc = math.tan(math.pi / geometry.slots)
    return {
        "velocity_ratio": lam / (1 - lam),
        "velocity_at": 0.0,
        "acceleration": acc,
        "acceleration_at": th,
        "entry_acceleration": math.tan(math.pi / geometry.slots),
        "index_angle": geometry.index_angle,
        "dwell_angle": geometry.dwell_angle,
    }
