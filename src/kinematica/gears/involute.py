"""Involute spur and helical gear geometry: circles, pitches, thickness, shifted pairs.

Everything is in SI (m, rad) and vectorised where the argument is a radius
or an angle.  A gear is cut by an explicit tool, its :class:`BasicRack`, so
the undercut rules (17, 18 and 14 teeth at 20°; 32 at 14.5°; 12 at 25°)
come out of one model:

* undercut by a rack: ``z sin²α / 2 < h₀ − x`` with ``h₀`` the height of
  the tool's straight flank above its reference line, in modules;
* interference with a mating gear: the mate's tip circle passes the
  tangency point of the line of action on this gear's base circle.

Helical gears are described by normal quantities (the tool's module and
pressure angle) and a helix angle; the plane geometry uses the transverse
ones (``m_t = m_n / cos β``, ``tan α_t = tan α_n / cos β``).

References: seeds/001 "Gear trains and gear standardization"; ISO 53, ISO 54,
ISO 21771; Shigley's Mechanical Engineering Design §13-5 (interference);
KHK "Gear technical reference" (profile-shifted pairs).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np

from .errors import GearGeometryError, InterferenceError

MM = 1e-3
INCH = 0.0254


# --------------------------------------------------------------------------- involute function


def involute(alpha):
    """The involute function ``inv α = tan α − α``.

    Parameters
    ----------
    alpha : float or array_like, shape (...)
        Pressure angle, rad, in ``[0, π/2)``.

    Returns
    -------
    float or ndarray, shape (...)
        rad.  The Taylor series is used below 0.1 rad so small angles keep full relative precision.
    """
    a = np.asarray(alpha, dtype=float)
    small = np.abs(a) < 0.1
    a2 = a * a
    series = (
        a
        * a2
        * (
            1 / 3
            + a2
            * (
                2 / 15
                + a2
                * (
                    17 / 315
                    + a2 * (62 / 2835 + a2 * (1382 / 155925 + a2 * (21844 / 6081075 + a2 * 929569 / 638512875)))
                )
            )
        )
    )
    out = np.where(small, series, np.tan(a) - a)
    return float(out) if out.ndim == 0 else out


def inverse_involute(value, *, tol=1e-15, max_iter=50):
    """The pressure angle whose involute is *value* (``inv⁻¹``).

    Newton's method on ``tan α − α − v`` from Cheng's series start
    ``α ≈ (3v)^(1/3) − 2v/5``; converges to round-off in a few steps.

    Parameters
    ----------
    value : float or array_like, shape (...)
        ``inv α`` (rad), ≥ 0.

    Returns
    -------
    float or ndarray, shape (...)
        α, rad, in ``[0, π/2)``.
    """
    v = np.asarray(value, dtype=float)
    if np.any(v < 0) or not np.all(np.isfinite(v)):
        raise GearGeometryError("inverse involute", f"needs finite values ≥ 0, got {value!r}")
    c = np.cbrt(3 * v)
    a = np.minimum(c - 0.4 * v, np.pi / 2 - 1e-9)
    a = np.where(v > 1.0, np.pi / 2 - 1 / (v + np.pi / 2), a)  # tan α ≈ v + π/2 for large v
    for _ in range(max_iter):
        t = np.tan(a)
        f = involute(a) - v
        step = np.where(a > 0, f / np.where(t == 0, 1.0, t * t), 0.0)
        a_new = np.clip(a - step, 0.0, np.pi / 2 - 1e-15)
        done = np.all(np.abs(a_new - a) <= tol * np.abs(a_new))
        a = a_new
        if done:
            break
    a = np.where(v == 0, 0.0, a)
    return float(a) if a.ndim == 0 else a


# --------------------------------------------------------------------------- tables

#: ISO 54 modules, mm: series I (preferred) and series II
MODULES_MM = {
    "I": (
        0.1,
        0.12,
        0.15,
        0.2,
        0.25,
        0.3,
        0.4,
        0.5,
        0.6,
        0.8,
        1,
        1.25,
        1.5,
        2,
        2.5,
        3,
        4,
        5,
        6,
        8,
        10,
        12,
        16,
        20,
        25,
        32,
        40,
        50,
    ),
    "II": (
        0.11,
        0.14,
        0.18,
        0.22,
        0.28,
        0.35,
        0.45,
        0.55,
        0.7,
        0.9,
        1.125,
        1.375,
        1.75,
        2.25,
        2.75,
        3.5,
        4.5,
        5.5,
        7,
        9,
        11,
        14,
        18,
        22,
        28,
        36,
        45,
    ),
}

#: diametral pitches, teeth per inch of pitch diameter (AGMA): coarse and fine
DIAMETRAL_PITCHES = {
    "coarse": (1, 1.25, 1.5, 1.75, 2, 2.5, 3, 4, 5, 6, 8, 10, 12, 16),
    "fine": (20, 24, 32, 40, 48, 64, 80, 96, 120, 150, 200),
}


def standard_modules(series: str = "I") -> np.ndarray:
    """ISO 54 modules of a series (``"I"``, ``"II"`` or ``"all"``), m, shape (n,), ascending."""
    if series == "all":
        vals = MODULES_MM["I"] + MODULES_MM["II"]
    elif series in MODULES_MM:
        vals = MODULES_MM[series]
    else:
        raise GearGeometryError("standard modules", f"series must be 'I', 'II' or 'all', got {series!r}")
    return np.sort(np.array(vals)) * MM


def standard_diametral_pitches() -> np.ndarray:
    """Standard diametral pitches, 1/m (teeth per metre of pitch diameter), shape (n,), ascending."""
    return np.array(DIAMETRAL_PITCHES["coarse"] + DIAMETRAL_PITCHES["fine"], dtype=float) / INCH


def nearest_standard_module(module: float, series: str = "I") -> float:
    """The standard module (m) nearest to *module* (m), by ratio."""
    ms = standard_modules(series)
    return float(ms[np.argmin(np.abs(np.log(ms / module)))])


def module_from_diametral_pitch(pitch: float) -> float:
    """Module (m) of diametral pitch *pitch* (teeth per inch): ``m = 25.4 mm / P``."""
    if not pitch > 0:
        raise GearGeometryError("diametral pitch", f"must be positive, got {pitch!r}")
    return INCH / pitch


# --------------------------------------------------------------------------- the cutting tool


@dataclass(frozen=True)
class BasicRack:
    """The basic rack that defines (and, as the cutter, generates) the teeth.

    Heights are coefficients of the (normal) module.

    Attributes
    ----------
    pressure_angle : float
        Flank angle α of the rack, rad.
    addendum : float
        Gear addendum coefficient ``h_a*`` (1 for full depth, 0.8 for stub).
    dedendum : float
        Gear dedendum coefficient ``h_f*`` = the cutter's addendum (1.25 ISO).
    root_radius : float
        Root fillet radius coefficient ``ρ_f*`` of the basic rack = the
        cutter's tip radius (0.38 ISO 53 A; 0 for a sharp rack).
    name : str
    """

    pressure_angle: float = math.radians(20.0)
    addendum: float = 1.0
    dedendum: float = 1.25
    root_radius: float = 0.38
    name: str = "ISO 53 A"

    def __post_init__(self):
        p = []
        if not 0 < self.pressure_angle < math.radians(45):
            p.append(f"the pressure angle must be between 0 and 45 deg, got {math.degrees(self.pressure_angle):g} deg")
        if not self.addendum > 0:
            p.append(f"the addendum coefficient must be positive, got {self.addendum:g}")
        if self.dedendum < self.addendum:
            p.append(
                f"the dedendum coefficient ({self.dedendum:g}) must be at least the addendum coefficient "
                f"({self.addendum:g}) so the mate's tip clears the root"
            )
        if self.root_radius < 0:
            p.append(f"the root radius coefficient must be ≥ 0, got {self.root_radius:g}")
        if p:
            raise GearGeometryError(f"basic rack {self.name!r}", p)
        if self.tip_half_width() < -1e-12:
            raise GearGeometryError(
                f"basic rack {self.name!r}",
                [
                    f"the cutter tooth tip is too narrow for a tip radius of {self.root_radius:g} module "
                    f"(pressure angle {math.degrees(self.pressure_angle):g} deg, height {self.dedendum:g})"
                ],
            )

    @classmethod
    def sharp(cls, pressure_angle_deg: float, addendum: float = 1.0, name: str | None = None) -> BasicRack:
        """A full-depth sharp rack: straight flanks up to ``addendum``, no clearance, no tip radius."""
        return cls(
            math.radians(pressure_angle_deg),
            addendum,
            addendum,
            0.0,
            name or f"sharp {pressure_angle_deg:g} deg, h_a* = {addendum:g}",
        )

    @classmethod
    def stub(cls, pressure_angle_deg: float = 20.0) -> BasicRack:
        """The 20° stub tooth: addendum 0.8, dedendum 1.0, the cutter's straight flank up to 0.8."""
        a = math.radians(pressure_angle_deg)
        return cls(a, 0.8, 1.0, 0.2 / (1 - math.sin(a)), f"stub {pressure_angle_deg:g} deg")

    @property
    def clearance(self) -> float:
        """Tip-to-root clearance coefficient ``c* = h_f* − h_a*``."""
        return self.dedendum - self.addendum

    @property
    def generating_height(self) -> float:
        """Height of the cutter's straight flank above its reference line, modules.

        ``h₀ = h_f* − ρ*(1 − sin α)``; above it the tip rounding cuts the fillet.
        """
        return self.dedendum - self.root_radius * (1 - math.sin(self.pressure_angle))

    def tip_half_width(self) -> float:
        """Half width of the cutter tooth's flat tip, modules (negative: too narrow for the radius)."""
        a = self.pressure_angle
        w_tip = math.pi / 4 - self.dedendum * math.tan(a)  # half width at the tip line
        # the tip circle, tangent to tip line and flank, leaves this much flat
        return w_tip - self.root_radius * (1 - math.sin(a)) / math.cos(a)

    def limit_teeth(self, shift: float = 0.0, helix_angle: float = 0.0) -> float:
        """The theoretical limit number of teeth for no undercut, ``2 (h₀ − x) cos β / sin²α_t``.

        For a sharp 20° full-depth rack this is 17.1 (the "17 teeth" rule).
        """
        at = math.atan(math.tan(self.pressure_angle) / math.cos(helix_angle))
        return 2 * (self.generating_height - shift) * math.cos(helix_angle) / math.sin(at) ** 2

    def min_teeth_no_undercut(self, shift: float = 0.0, *, practical: bool = False, helix_angle: float = 0.0) -> int:
        """Smallest number of teeth a gear cut by this rack has without undercut.

        Parameters
        ----------
        shift : float
            Profile shift coefficient x.
        practical : bool
            The practical limit ``z' = 5/6 z_g`` (DIN 3960), which admits a
            harmless undercut (14 teeth at 20°).
        helix_angle : float
            rad (a helical gear's limit is in real teeth).

        Returns
        -------
        int
            32 at 14.5°, 18 at 20°, 12 at 25° for a sharp full-depth rack.
        """
        zg = self.limit_teeth(shift, helix_angle)
        if practical:
            return max(1, math.floor(5 / 6 * zg + 0.5))
        return max(1, math.ceil(zg - 1e-9))

    def min_shift_no_undercut(self, teeth: int, helix_angle: float = 0.0) -> float:
        """Smallest profile shift coefficient that avoids undercut: ``h₀ − z sin²α_t / (2 cos β)``."""
        at = math.atan(math.tan(self.pressure_angle) / math.cos(helix_angle))
        return self.generating_height - teeth * math.sin(at) ** 2 / (2 * math.cos(helix_angle))


ISO_53_A = BasicRack()


def min_pinion_teeth(ratio: float, rack: BasicRack = ISO_53_A) -> int:
    """Smallest pinion that meshes with a gear ``ratio`` times larger without interference.

    Shigley eq. (13-11) with ``k = h_a*``::

        N_P = 2k / ((1 + 2m) sin²α) · (m + sqrt(m² + (1 + 2m) sin²α)),   m = N_G / N_P

    As ``m → ∞`` it becomes the rack's ``2k / sin²α``; 13 teeth mesh with
    themselves at 20°.
    """
    k, s2, m = rack.addendum, math.sin(rack.pressure_angle) ** 2, float(ratio)
    if not m >= 1:
        raise GearGeometryError("minimum pinion teeth", f"the gear ratio must be ≥ 1, got {ratio!r}")
    n = 2 * k / ((1 + 2 * m) * s2) * (m + math.sqrt(m * m + (1 + 2 * m) * s2))
    return math.ceil(n - 1e-9)


def max_gear_teeth(pinion_teeth: int, rack: BasicRack = ISO_53_A) -> float:
    """Largest gear that meshes with a pinion of *pinion_teeth* without interference.

    Shigley eq. (13-12): ``N_G = (N_P² sin²α − 4k²) / (4k − 2 N_P sin²α)``;
    ``inf`` when the pinion also meshes with the rack.
    """
    k, s2, n = rack.addendum, math.sin(rack.pressure_angle) ** 2, pinion_teeth
    den = 4 * k - 2 * n * s2
    if den <= 0:
        return math.inf
    return (n * n * s2 - 4 * k * k) / den


# --------------------------------------------------------------------------- one gear


@dataclass(frozen=True)
class InvoluteGear:
    """An involute spur (or helical) gear, external or internal.

    Attributes
    ----------
    teeth : int
        Number of teeth z.
    module : float
        (Normal) module, m.  Use :meth:`from_diametral_pitch` for inch gears.
    rack : BasicRack
        Cutting tool; its pressure angle is the gear's (normal) pressure angle.
    shift : float
        Profile shift coefficient x (positive away from the gear centre for
        an external gear; for an internal gear positive widens the spaces).
    internal : bool
        An internal (ring) gear.
    helix_angle : float
        Helix angle β at the reference cylinder, rad (0: spur).
    thickness_allowance : float
        Reduction of the circular tooth thickness at the reference circle
        (for backlash), m.
    tip_radius_override : float or None
        A tip circle other than the one cut from the blank (e.g. truncated), m.
    face_width : float or None
        m (for the overlap ratio of helical gears).
    name : str
    """

    teeth: int
    module: float
    rack: BasicRack = ISO_53_A
    shift: float = 0.0
    internal: bool = False
    helix_angle: float = 0.0
    thickness_allowance: float = 0.0
    tip_radius_override: float | None = None
    face_width: float | None = None
    name: str = "gear"

    def __post_init__(self):
        p = []
        if int(self.teeth) != self.teeth or self.teeth < 3:
            p.append(f"the number of teeth must be an integer ≥ 3, got {self.teeth!r}")
        if not self.module > 0:
            p.append(f"the module must be positive, got {self.module!r} m")
        if not 0 <= abs(self.helix_angle) < math.radians(60):
            p.append(f"the helix angle must be below 60 deg, got {math.degrees(self.helix_angle):g} deg")
        if p:
            raise GearGeometryError(f"gear {self.name!r}", p)
        object.__setattr__(self, "teeth", int(self.teeth))
        p = []
        if self.internal and self.tip_radius < self.base_radius:
            p.append(
                f"the internal gear's tip circle (radius {self.tip_radius / MM:.4g} mm) lies inside its base "
                f"circle ({self.base_radius / MM:.4g} mm): its tips would have no involute; use more teeth or "
                "a larger (positive) shift"
            )
        if self.tip_thickness <= 0:
            p.append(
                f"the teeth are pointed before the tip circle (thickness at the tip "
                f"{self.tip_thickness / MM:.4g} mm); reduce the shift or the addendum"
            )
        if p:
            raise GearGeometryError(f"gear {self.name!r} ({self.teeth} teeth, module {self.module / MM:g} mm)", p)

    @classmethod
    def from_diametral_pitch(cls, teeth: int, pitch: float, **kw) -> InvoluteGear:
        """A gear of diametral pitch *pitch* (teeth per inch of pitch diameter)."""
        return cls(teeth, module_from_diametral_pitch(pitch), **kw)

    # -- transverse quantities
    @property
    def pressure_angle(self) -> float:
        """Transverse pressure angle at the reference circle α_t, rad."""
        return math.atan(math.tan(self.rack.pressure_angle) / math.cos(self.helix_angle))

    @property
    def normal_pressure_angle(self) -> float:
        """α_n, rad (the rack's)."""
        return self.rack.pressure_angle

    @property
    def transverse_module(self) -> float:
        """``m_t = m_n / cos β``, m."""
        return self.module / math.cos(self.helix_angle)

    @property
    def diametral_pitch(self) -> float:
        """Teeth per inch of pitch diameter (transverse), 1/in."""
        return INCH / self.transverse_module

    @property
    def base_helix_angle(self) -> float:
        """``tan β_b = tan β cos α_t``, rad."""
        return math.atan(math.tan(self.helix_angle) * math.cos(self.pressure_angle))

    @property
    def virtual_teeth(self) -> float:
        """Virtual (equivalent spur) number of teeth ``z / (cos²β_b cos β)``."""
        return self.teeth / (math.cos(self.base_helix_angle) ** 2 * math.cos(self.helix_angle))

    # -- circles, m
    @property
    def pitch_radius(self) -> float:
        """Reference (pitch) circle radius ``r = z m_t / 2``, m."""
        return self.teeth * self.transverse_module / 2

    @property
    def base_radius(self) -> float:
        """Base circle radius ``r_b = r cos α_t``, m."""
        return self.pitch_radius * math.cos(self.pressure_angle)

    @property
    def addendum(self) -> float:
        """Addendum ``(h_a* + x) m`` (external) or ``(h_a* − x) m`` (internal) as cut, m."""
        return (self.rack.addendum + (-self.shift if self.internal else self.shift)) * self.module

    @property
    def dedendum(self) -> float:
        """Dedendum ``(h_f* − x) m`` (external) or ``(h_f* + x) m`` (internal), m."""
        return (self.rack.dedendum - (-self.shift if self.internal else self.shift)) * self.module

    @property
    def tip_radius(self) -> float:
        """Tip (addendum) circle radius, m (inside the reference circle for an internal gear)."""
        if self.tip_radius_override is not None:
            return self.tip_radius_override
        return self.pitch_radius - self.addendum if self.internal else self.pitch_radius + self.addendum

    @property
    def root_radius(self) -> float:
        """Root (dedendum) circle radius, m."""
        return self.pitch_radius + self.dedendum if self.internal else self.pitch_radius - self.dedendum

    # -- pitches, m
    @property
    def circular_pitch(self) -> float:
        """Transverse circular pitch at the reference circle ``p = π m_t``, m."""
        return math.pi * self.transverse_module

    @property
    def normal_pitch(self) -> float:
        """Normal circular pitch ``π m_n``, m."""
        return math.pi * self.module

    @property
    def base_pitch(self) -> float:
        """Transverse base pitch ``p_b = p cos α_t = 2π r_b / z``, m."""
        return self.circular_pitch * math.cos(self.pressure_angle)

    @property
    def axial_pitch(self) -> float:
        """``π m_n / sin β``, m (inf for spur gears)."""
        return math.inf if self.helix_angle == 0 else self.normal_pitch / math.sin(abs(self.helix_angle))

    # -- thickness
    @property
    def tooth_thickness(self) -> float:
        """Transverse circular tooth thickness at the reference circle, m.

        External ``m_t (π/2 + 2 x tan α_n)``, internal ``m_t (π/2 − 2 x tan α_n)``,
        less the thickness allowance.
        """
        sgn = -1.0 if self.internal else 1.0
        return (
            self.transverse_module * (math.pi / 2 + sgn * 2 * self.shift * math.tan(self.rack.pressure_angle))
            - self.thickness_allowance
        )

    def pressure_angle_at(self, radius):
        """Transverse pressure angle of the involute at *radius* (m, ≥ r_b), rad, ``arccos(r_b / r)``."""
        r = np.asarray(radius, dtype=float)
        if np.any(r < self.base_radius * (1 - 1e-12)):
            raise GearGeometryError(
                f"gear {self.name!r}",
                f"radius {np.min(r):.6g} m is inside the base circle "
                f"({self.base_radius:.6g} m): there is no involute there",
            )
        out = np.arccos(np.clip(self.base_radius / r, -1, 1))
        return float(out) if out.ndim == 0 else out

    def thickness_at(self, radius):
        """Transverse circular tooth thickness at *radius*, m.

        External ``s_r = 2r (s/(2r_p) + inv α_t − inv α_r)``; internal (the ring
        tooth, the complement of an external space)
        ``s_r = 2r (s/(2r_p) − inv α_t + inv α_r)``.

        Parameters
        ----------
        radius : float or array_like, shape (...)
            m, at or outside the base circle.

        Returns
        -------
        float or ndarray, shape (...)
            m (negative beyond the point where the tooth is pointed).
        """
        r = np.asarray(radius, dtype=float)
        ar = self.pressure_angle_at(r)
        sgn = -1.0 if self.internal else 1.0
        out = (
            2
            * r
            * (self.tooth_thickness / (2 * self.pitch_radius) + sgn * (involute(self.pressure_angle) - involute(ar)))
        )
        return float(out) if np.ndim(out) == 0 else out

    def half_angle_at(self, radius):
        """Half the angle the tooth subtends at *radius*, rad: ``thickness_at(r) / (2 r)``."""
        return np.asarray(self.thickness_at(radius)) / (2 * np.asarray(radius, dtype=float))

    @property
    def tip_thickness(self) -> float:
        """Tooth thickness at the tip circle, m."""
        r = max(self.tip_radius, self.base_radius)
        return self.thickness_at(r)

    # -- undercut by its own tool
    def undercut(self) -> bool:
        """Whether the generating rack undercuts the tooth (external gears)."""
        if self.internal:
            return False
        return self.teeth < self.rack.limit_teeth(self.shift, self.helix_angle) - 1e-9

    def problems(self) -> list[str]:
        """Every problem of the gear on its own (undercut), as sentences."""
        out = []
        if self.undercut():
            xmin = self.rack.min_shift_no_undercut(self.teeth, self.helix_angle)
            out.append(
                f"gear {self.name!r}: {self.teeth} teeth cut by the {self.rack.name} rack "
                f"(pressure angle {math.degrees(self.rack.pressure_angle):g} deg) are undercut: it needs at "
                f"least {self.rack.min_teeth_no_undercut(self.shift, helix_angle=self.helix_angle)} teeth, "
                f"or a profile shift x ≥ {xmin:.4f} (has {self.shift:g})"
            )
        return out

    def summary(self) -> dict:
        """The gear's geometry as a flat dict of floats (SI)."""
        return {
            "teeth": self.teeth,
            "module": self.module,
            "transverse_module": self.transverse_module,
            "pressure_angle": self.pressure_angle,
            "helix_angle": self.helix_angle,
            "shift": self.shift,
            "pitch_radius": self.pitch_radius,
            "base_radius": self.base_radius,
            "tip_radius": self.tip_radius,
            "root_radius": self.root_radius,
            "addendum": self.addendum,
            "dedendum": self.dedendum,
            "circular_pitch": self.circular_pitch,
            "base_pitch": self.base_pitch,
            "tooth_thickness": self.tooth_thickness,
            "tip_thickness": self.tip_thickness,
            "internal": self.internal,
        }


# --------------------------------------------------------------------------- a pair


@dataclass(frozen=True)
class GearPair:
    """Two meshing involute gears: pinion (external) and gear (external or internal).

    Attributes
    ----------
    pinion, gear : InvoluteGear
        The gear is internal for an internal mesh.  Same module, rack and
        (opposite) helix angle.
    centre_distance : float or None
        Working centre distance, m; default the zero-backlash distance of the
        shifted pair, :attr:`operating_centre_distance`.
    tips : {"clearance", "as_cut"}
        ``"clearance"``: tips truncated so the tip-to-root clearance stays
        ``c* m`` at the working centre distance (the usual design, KHK);
        ``"as_cut"``: the blanks' tips.
    """

    pinion: InvoluteGear
    gear: InvoluteGear
    centre_distance: float | None = None
    tips: str = "clearance"
    name: str = field(default="pair")

    def __post_init__(self):
        p = []
        a, b = self.pinion, self.gear
        if a.internal:
            p.append("the pinion (first gear) must be external; give the internal gear second")
        if not math.isclose(a.module, b.module, rel_tol=1e-9):
            p.append(f"the modules differ ({a.module / MM:g} mm and {b.module / MM:g} mm): they cannot mesh")
        if not math.isclose(a.rack.pressure_angle, b.rack.pressure_angle, rel_tol=1e-9):
            p.append(
                f"the pressure angles differ ({math.degrees(a.rack.pressure_angle):g} and "
                f"{math.degrees(b.rack.pressure_angle):g} deg): they cannot mesh"
            )
        want = a.helix_angle if b.internal else -a.helix_angle
        if not math.isclose(b.helix_angle, want, abs_tol=1e-12):
            p.append(
                f"helix angles {math.degrees(a.helix_angle):g} and {math.degrees(b.helix_angle):g} deg do not "
                f"mesh on parallel axes ({'equal' if b.internal else 'opposite'} hands are needed)"
            )
        if b.internal and b.teeth <= a.teeth:
            p.append(f"the internal gear needs more teeth than the pinion ({b.teeth} ≤ {a.teeth})")
        if self.tips not in ("clearance", "as_cut"):
            p.append(f"tips must be 'clearance' or 'as_cut', got {self.tips!r}")
        if p:
            raise GearGeometryError(f"gear pair {self.name!r}", p)
        if self.centre_distance is not None:
            a, aw = self.centre_distance, self.operating_centre_distance
            if (a < aw * (1 - 1e-12)) if not self.internal else (a > aw * (1 + 1e-12)):
                raise InterferenceError(
                    f"gear pair {self.name!r}",
                    [
                        f"at a centre distance of {a / MM:.6g} mm the teeth jam: the tightest mesh (zero backlash) is at "
                        f"{aw / MM:.6g} mm ({'larger' if not self.internal else 'smaller'} distances give backlash)"
                    ],
                )

    @property
    def internal(self) -> bool:
        return self.gear.internal

    @property
    def ratio(self) -> float:
        """Speed ratio with sign ``ω_gear / ω_pinion``: ``−z1/z2`` external, ``+z1/z2`` internal."""
        return (1 if self.internal else -1) * self.pinion.teeth / self.gear.teeth

    @property
    def _sgn(self) -> float:
        return -1.0 if self.internal else 1.0

    @property
    def standard_centre_distance(self) -> float:
        """``a = (r2 ± r1)``, the distance at which the reference circles roll, m."""
        return self.gear.pitch_radius + self._sgn * self.pinion.pitch_radius

    @property
    def operating_pressure_angle_tight(self) -> float:
        """Working transverse pressure angle of the zero-backlash mesh, rad.

        ``inv α_w = inv α_t + 2 tan α_n (x2 ± x1) / (z2 ± z1)`` (with the
        thickness allowances counted, so a pair with allowances closes in).
        """
        a, b = self.pinion, self.gear
        at = a.pressure_angle
        # zero backlash: s1(r1w) + s2(r2w) = p_w (external), s1(r1w) = e2(r2w) (internal)
        if not self.internal:
            val = involute(at) + (a.tooth_thickness + b.tooth_thickness - a.circular_pitch) / (
                2 * (a.pitch_radius + b.pitch_radius)
            )
        else:
            e2 = b.circular_pitch - b.tooth_thickness  # ring space at the reference circle
            val = involute(at) + (e2 - a.tooth_thickness) / (2 * (b.pitch_radius - a.pitch_radius))
        return inverse_involute(val)

    @property
    def operating_centre_distance(self) -> float:
        """Zero-backlash centre distance ``a_w = a cos α_t / cos α_w``, m."""
        return (
            self.standard_centre_distance
            * math.cos(self.pinion.pressure_angle)
            / math.cos(self.operating_pressure_angle_tight)
        )

    @property
    def working_centre_distance(self) -> float:
        """The centre distance used: given, else :attr:`operating_centre_distance`, m."""
        return self.operating_centre_distance if self.centre_distance is None else self.centre_distance

    @property
    def working_pressure_angle(self) -> float:
        """Working transverse pressure angle at the working centre distance, rad."""
        c = self.standard_centre_distance * math.cos(self.pinion.pressure_angle) / self.working_centre_distance
        return math.acos(min(1.0, c))

    @property
    def centre_distance_modification(self) -> float:
        """``y = (a_w − a) / m`` (centre distance modification coefficient)."""
        return (self.working_centre_distance - self.standard_centre_distance) / self.pinion.module

    def working_pitch_radii(self) -> tuple[float, float]:
        """Working (operating) pitch radii ``r_i cos α_t / cos α_w``, m."""
        k = math.cos(self.pinion.pressure_angle) / math.cos(self.working_pressure_angle)
        return self.pinion.pitch_radius * k, self.gear.pitch_radius * k

    def tip_radii(self) -> tuple[float, float]:
        """Tip radii used in the mesh (see ``tips``), m."""
        a, b, aw = self.pinion, self.gear, self.working_centre_distance
        ra1, ra2 = a.tip_radius, b.tip_radius
        if self.tips == "as_cut" or a.tip_radius_override is not None or b.tip_radius_override is not None:
            return ra1, ra2
        c1, c2 = a.rack.clearance * a.module, b.rack.clearance * b.module
        if not self.internal:
            return min(ra1, aw - b.root_radius - c2), min(ra2, aw - a.root_radius - c1)
        return min(ra1, b.root_radius - aw - c2), max(ra2, a.root_radius + aw + c1)

    def truncated(self) -> tuple[InvoluteGear, InvoluteGear]:
        """The two gears with the tip radii the mesh uses."""
        r1, r2 = self.tip_radii()
        return replace(self.pinion, tip_radius_override=r1), replace(self.gear, tip_radius_override=r2)

    # -- contact
    def line_of_action(self) -> dict:
        """Lengths along the line of action, m.

        Returns
        -------
        dict
            ``T1T2`` (between the base-circle tangency points), ``approach``
            and ``recess`` (from the pitch point to the start and the end of
            contact), ``length`` (of the path of contact), and
            ``start``/``end``: distances of those points from T1.
        """
        a, b = self.pinion, self.gear
        aw, alw = self.working_centre_distance, self.working_pressure_angle
        ra1, ra2 = self.tip_radii()
        rb1, rb2 = a.base_radius, b.base_radius
        t1t2 = aw * math.sin(alw)
        g1 = math.sqrt(max(ra1**2 - rb1**2, 0.0))  # from T1 to the pinion's tip point
        g2 = math.sqrt(max(ra2**2 - rb2**2, 0.0))  # from T2 to the gear's tip point
        t1p = rb1 * math.tan(alw)  # T1 to the pitch point
        if not self.internal:
            start, end = t1t2 - g2, g1
        else:
            start, end = g2 - t1t2, g1
        return {
            "T1T2": t1t2,
            "start": start,
            "end": end,
            "length": end - start,
            "approach": t1p - start,
            "recess": end - t1p,
            "T1P": t1p,
        }

    @property
    def contact_ratio(self) -> float:
        """Transverse contact ratio ε_α = path of contact / base pitch.

        External ``(√(r_a1² − r_b1²) + √(r_a2² − r_b2²) − a_w sin α_w) / p_bt``;
        internal ``(√(r_a1² − r_b1²) − √(r_a2² − r_b2²) + a_w sin α_w) / p_bt``.
        """
        return self.line_of_action()["length"] / self.pinion.base_pitch

    @property
    def overlap_ratio(self) -> float:
        """Overlap (face) ratio of helical gears ``b sin|β| / (π m_n)``; 0 for spur or without a face width."""
        b = self.pinion.face_width or 0.0
        if self.gear.face_width:
            b = min(b, self.gear.face_width) if b else self.gear.face_width
        return b * math.sin(abs(self.pinion.helix_angle)) / (math.pi * self.pinion.module)

    @property
    def total_contact_ratio(self) -> float:
        return self.contact_ratio + self.overlap_ratio

    # -- backlash
    @property
    def backlash(self) -> float:
        """Circumferential backlash on the working pitch circles, m.

        ``j_t = p_w − s1(r_1w) − s2(r_2w)`` (external) or ``e2(r_2w) − s1(r_1w)``
        (internal) with the thicknesses at the working pitch radii.
        """
        a, b = self.pinion, self.gear
        r1w, r2w = self.working_pitch_radii()
        pw = 2 * math.pi * r1w / a.teeth
        s1 = a.thickness_at(r1w)
        s2 = b.thickness_at(r2w)  # arcs of equal length roll on each other
        return pw - s1 - s2

    @property
    def normal_backlash(self) -> float:
        """Backlash along the line of action (normal to the teeth), m: ``j_t cos α_w cos β_b``."""
        return self.backlash * math.cos(self.working_pressure_angle) * math.cos(self.pinion.base_helix_angle)

    def centre_distance_for_backlash(self, backlash: float) -> float:
        """Centre distance (m) that gives circumferential backlash *backlash* (m, ≥ 0) on the pinion."""
        from scipy.optimize import brentq

        a0 = self.operating_centre_distance
        sgn = -1.0 if self.internal else 1.0  # an internal pair opens when brought closer

        def f(aw):
            return replace(self, centre_distance=aw).backlash - backlash

        step = 1e-3 * a0
        while f(a0 + sgn * step) < 0:
            step *= 2
        lo, hi = sorted((a0, a0 + sgn * step))
        return float(brentq(f, lo, hi, xtol=1e-15))

    # -- checks
    def problems(self) -> list[str]:
        """Every problem of the mesh: interference, undercut, jam, contact ratio < 1, as sentences."""
        out = self.pinion.problems() + self.gear.problems()
        a, b = self.pinion, self.gear
        loa = self.line_of_action()
        ra1, ra2 = self.tip_radii()
        if self.backlash < -1e-12:
            out.append(f"the teeth jam (backlash {self.backlash / MM:.4g} mm < 0)")
        if loa["start"] < -1e-12:
            out.append(
                f"involute interference: the tip of {b.name!r} (radius {ra2 / MM:.5g} mm) reaches past the "
                f"tangency point of the line of action on the base circle of {a.name!r} by "
                f"{-loa['start'] / MM:.4g} mm; use fewer teeth on {b.name!r}, more on {a.name!r}, a "
                "positive shift on the pinion or a shorter addendum"
            )
        if loa["end"] > loa["T1T2"] + 1e-12 and not self.internal:
            out.append(
                f"involute interference: the tip of {a.name!r} reaches past the tangency point on the base "
                f"circle of {b.name!r} by {(loa['end'] - loa['T1T2']) / MM:.4g} mm"
            )
        if self.internal and b.teeth - a.teeth < 10 and b.rack.addendum >= 1:
            out.append(
                f"tip interference is likely: the internal gear has only {b.teeth - a.teeth} teeth more than "
                "the pinion (keep the difference at 10 or more for full-depth teeth, or shift the profiles)"
            )
        for g, r in ((a, ra1), (b, ra2)):
            if r != g.tip_radius:
                try:
                    t = replace(g, tip_radius_override=r).tip_thickness
                except GearGeometryError:
                    continue
                if t <= 0:
                    out.append(f"the teeth of {g.name!r} are pointed before the tip circle")
        if self.contact_ratio < 1 + 1e-12 and loa["length"] > -math.inf:
            out.append(f"the contact ratio is {self.contact_ratio:.4f} < 1: contact is lost between teeth")
        return out

    def check(self) -> GearPair:
        """Raise :class:`InterferenceError` listing every problem; return the pair otherwise."""
        p = self.problems()
        if p:
            raise InterferenceError(f"gear pair {self.name!r} ({self.pinion.teeth}/{self.gear.teeth} teeth)", p)
        return self

    def summary(self) -> dict:
        """The pair's geometry as a flat dict (SI)."""
        ra1, ra2 = self.tip_radii()
        loa = self.line_of_action()
        r1w, r2w = self.working_pitch_radii()
        return {
            "ratio": self.ratio,
            "standard_centre_distance": self.standard_centre_distance,
            "operating_centre_distance": self.operating_centre_distance,
            "working_centre_distance": self.working_centre_distance,
            "working_pressure_angle": self.working_pressure_angle,
            "centre_distance_modification": self.centre_distance_modification,
            "working_pitch_radius_1": r1w,
            "working_pitch_radius_2": r2w,
            "tip_radius_1": ra1,
            "tip_radius_2": ra2,
            "path_of_contact": loa["length"],
            "approach": loa["approach"],
            "recess": loa["recess"],
            "contact_ratio": self.contact_ratio,
            "overlap_ratio": self.overlap_ratio,
            "backlash": self.backlash,
            "normal_backlash": self.normal_backlash,
        }


def spur_pair(
    z1: int,
    z2: int,
    module: float,
    *,
    pressure_angle_deg: float = 20.0,
    shifts=(0.0, 0.0),
    internal: bool = False,
    rack: BasicRack | None = None,
    centre_distance: float | None = None,
    tips: str = "clearance",
) -> GearPair:
    """A spur pair from tooth counts, module (m) and shifts; the second gear internal if asked."""
    rack = rack or BasicRack(math.radians(pressure_angle_deg), name=f"ISO 53 {pressure_angle_deg:g} deg")
    g1 = InvoluteGear(z1, module, rack, shifts[0], name="pinion")
    g2 = InvoluteGear(z2, module, rack, shifts[1], internal=internal, name="gear")
    return GearPair(g1, g2, centre_distance, tips)
