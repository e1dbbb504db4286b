"""Gear trains as shafts and meshes; planetary trains by Willis and by the tabular method.

Sign convention (seeds/001): a speed ratio carries the direction —
an external mesh reverses (``ω_b/ω_a = −z_a/z_b``), an internal mesh does
not (``+z_a/z_b``), an open belt or chain does not (``+d_a/d_b``, or a
given ratio), a crossed belt does.  Gears on one shaft turn together
(compound gears); an idler changes the direction but not the size of the
ratio.  Speeds are in rad/s (any unit works: they are all scaled alike).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from fractions import Fraction

import numpy as np

from .errors import PlanetaryAssemblyError, TrainError


@dataclass(frozen=True)
class TrainGear:
    """A gear (or pulley, sprocket) of a train.

    Attributes
    ----------
    name : str
    teeth : int or float
        Teeth (or a pitch diameter for a pulley: only ratios matter).
    shaft : str
        The shaft it is keyed to.
    module : float or None
        m, for centre distances.
    """

    name: str
    teeth: float
    shaft: str
    module: float | None = None


@dataclass(frozen=True)
class Mesh:
    """A connection between two gears: ``kind`` external, internal, belt, crossed_belt or chain.

    ``ratio`` (optional, belts and chains): ``ω_b / ω_a`` in size, overriding the teeth.
    """

    a: str
    b: str
    kind: str = "external"
    ratio: float | None = None

    def factor(self, ga: TrainGear, gb: TrainGear) -> float:
        """``ω_b / ω_a`` with sign."""
        if self.kind not in ("external", "internal", "belt", "crossed_belt", "chain"):
            raise TrainError(
                "mesh",
                f"{self.a}–{self.b}: kind must be external, internal, belt, crossed_belt or chain, got {self.kind!r}",
            )
        size = self.ratio if self.ratio is not None else ga.teeth / gb.teeth
        return -size if self.kind in ("external", "crossed_belt") else size


@dataclass(frozen=True)
class TrainResult:
    """Speeds of every shaft and gear of a train.

    Attributes
    ----------
    shaft_speeds : dict of str to float
        rad/s (same unit as the input speed), signed.
    ratio : float
        Speed ratio ``ω_out / ω_in`` with sign (None when no output is named).
    train_value : float
        Same as ``ratio`` (the textbook "train value").
    path : tuple of str
        The meshes from the input to the output.
    """

    shaft_speeds: dict
    ratio: float | None
    path: tuple = ()
    input: str = ""
    output: str | None = None

    @property
    def train_value(self):
        return self.ratio

    def direction(self, shaft: str) -> str:
        """``"same"``, ``"opposite"`` or ``"still"`` relative to the input shaft."""
        w, w0 = self.shaft_speeds[shaft], self.shaft_speeds[self.input]
        if abs(w) < 1e-12 * max(1.0, abs(w0)):
            return "still"
        return "same" if w * w0 > 0 else "opposite"


@dataclass(frozen=True)
class GearTrain:
    """An ordinary gear train (all shafts on fixed axes): gears on shafts, joined by meshes.

    Attributes
    ----------
    gears : tuple of TrainGear
    meshes : tuple of Mesh
    input : str
        Input shaft.
    output : str or None
        Output shaft.
    name : str
    """

    gears: tuple
    meshes: tuple
    input: str
    output: str | None = None
    name: str = "train"

    def __post_init__(self):
        object.__setattr__(self, "gears", tuple(self.gears))
        object.__setattr__(self, "meshes", tuple(self.meshes))
        p = []
        names = [g.name for g in self.gears]
        for n in set(names):
            if names.count(n) > 1:
                p.append(f"the gear {n!r} is listed twice")
        byname = {g.name: g for g in self.gears}
        for g in self.gears:
            if not g.teeth > 0:
                p.append(f"gear {g.name!r}: the number of teeth must be positive, got {g.teeth!r}")
        for m in self.meshes:
            for n in (m.a, m.b):
                if n not in byname:
                    p.append(
                        f"the mesh {m.a}–{m.b} names the gear {n!r}, which is not in the train "
                        f"(gears: {', '.join(sorted(byname)) or 'none'})"
                    )
            if m.a in byname and m.b in byname and byname[m.a].shaft == byname[m.b].shaft:
                p.append(f"the mesh {m.a}–{m.b} joins two gears on the same shaft {byname[m.a].shaft!r}")
            if m.kind not in ("external", "internal", "belt", "crossed_belt", "chain"):
                p.append(
                    f"the mesh {m.a}–{m.b}: kind must be external, internal, belt, crossed_belt or chain, "
                    f"got {m.kind!r}"
                )
            if m.ratio is not None and not m.ratio > 0:
                p.append(
                    f"the mesh {m.a}–{m.b}: a ratio must be positive (the kind gives the direction), got {m.ratio!r}"
                )
        shafts = {g.shaft for g in self.gears}
        if self.input not in shafts:
            p.append(f"the input shaft {self.input!r} carries no gear (shafts: {', '.join(sorted(shafts))})")
        if self.output is not None and self.output not in shafts:
            p.append(f"the output shaft {self.output!r} carries no gear (shafts: {', '.join(sorted(shafts))})")
        if p:
            raise TrainError(f"gear train {self.name!r}", p)

    @property
    def shafts(self) -> tuple:
        seen = []
        for g in self.gears:
            if g.shaft not in seen:
                seen.append(g.shaft)
        return tuple(seen)

    def solve(self, input_speed: float = 1.0) -> TrainResult:
        """Every shaft's speed for *input_speed* on the input shaft.

        Raises
        ------
        TrainError
            A shaft not connected to the input (the train does not close), or
            a loop of meshes whose ratios disagree (the train would lock).
        """
        if not math.isfinite(input_speed):
            raise TrainError(f"gear train {self.name!r}", f"the input speed must be finite, got {input_speed!r}")
        if input_speed == 0:  # speeds are linear in the input: solve at unit speed for the ratios, then scale
            unit = self.solve(1.0)
            return TrainResult(
                {k: 0.0 * v for k, v in unit.shaft_speeds.items()}, unit.ratio, unit.path, self.input, self.output
            )
        byname = {g.name: g for g in self.gears}
        speed = {self.input: float(input_speed)}
        via = {self.input: ()}
        # rational bookkeeping for exact loop checks when teeth are integers
        pending = list(self.meshes)
        changed = True
        problems = []
        while changed:
            changed = False
            for m in list(pending):
                ga, gb = byname[m.a], byname[m.b]
                f = m.factor(ga, gb)
                sa, sb = ga.shaft, gb.shaft
                if sa in speed and sb not in speed:
                    speed[sb] = speed[sa] * f
                    via[sb] = via[sa] + (f"{m.a}–{m.b}",)
                elif sb in speed and sa not in speed:
                    speed[sa] = speed[sb] / f
                    via[sa] = via[sb] + (f"{m.a}–{m.b}",)
                elif sa in speed and sb in speed:
                    want = speed[sa] * f
                    if not math.isclose(want, speed[sb], rel_tol=1e-9, abs_tol=1e-12 * abs(input_speed)):
                        problems.append(
                            f"the meshes form a loop that does not close: through {' → '.join(via[sb]) or 'the input'} "
                            f"shaft {sb!r} turns at {speed[sb] / input_speed:.6g} × input, but the mesh {m.a}–{m.b} "
                            f"makes it {want / input_speed:.6g} × input; the train would lock"
                        )
                else:
                    continue
                pending.remove(m)
                changed = True
        missing = [s for s in self.shafts if s not in speed]
        if missing:
            problems.append(
                f"the shaft{'s' if len(missing) > 1 else ''} {', '.join(repr(s) for s in missing)} "
                f"{'are' if len(missing) > 1 else 'is'} not connected to the input {self.input!r} by "
                "any mesh: the train does not close"
            )
        if problems:
            raise TrainError(f"gear train {self.name!r}", problems)
        ratio = speed[self.output] / input_speed if self.output is not None else None
        return TrainResult(speed, ratio, via.get(self.output, ()), self.input, self.output)

    @property
    def ratio(self) -> float:
        """``ω_out / ω_in`` with sign."""
        if self.output is None:
            raise TrainError(f"gear train {self.name!r}", "no output shaft is named")
        return self.solve(1.0).ratio

    def centre_distance(self, a: str, b: str) -> float:
        """Standard centre distance (m) of the mesh between gears *a* and *b* (their modules)."""
        byname = {g.name: g for g in self.gears}
        mesh = next((m for m in self.meshes if {m.a, m.b} == {a, b}), None)
        if mesh is None:
            raise TrainError(f"gear train {self.name!r}", f"the gears {a!r} and {b!r} do not mesh")
        ga, gb = byname[a], byname[b]
        if ga.module is None or gb.module is None:
            raise TrainError(f"gear train {self.name!r}", f"the mesh {a}–{b} needs modules for a centre distance")
        if mesh.kind not in ("external", "internal"):
            raise TrainError(f"gear train {self.name!r}", f"the {mesh.kind} {a}–{b} has no gear centre distance")
        ra, rb = ga.teeth * ga.module / 2, gb.teeth * gb.module / 2
        return ra + rb if mesh.kind == "external" else abs(rb - ra)


def simple_train(*teeth, name="simple train") -> GearTrain:
    """A simple train of external gears in a row (the middle ones idlers), shafts s0, s1, ..."""
    gears = [TrainGear(f"g{k}", z, f"s{k}") for k, z in enumerate(teeth)]
    meshes = [Mesh(f"g{k}", f"g{k + 1}") for k in range(len(teeth) - 1)]
    return GearTrain(gears, meshes, "s0", f"s{len(teeth) - 1}", name)


def compound_train(*stages, name="compound train") -> GearTrain:
    """A compound train from stages ``(driver teeth, driven teeth[, kind])``; the driven gear of each
    stage shares its shaft with the driver of the next."""
    gears, meshes = [], []
    for k, st in enumerate(stages):
        zd, zn = st[0], st[1]
        kind = st[2] if len(st) > 2 else "external"
        gears += [TrainGear(f"d{k}", zd, f"s{k}"), TrainGear(f"n{k}", zn, f"s{k + 1}")]
        meshes.append(Mesh(f"d{k}", f"n{k}", kind))
    return GearTrain(gears, meshes, "s0", f"s{len(stages)}", name)


def reverted_centre_distance(stages, modules) -> float:
    """The common centre distance (m) of a reverted train, checking that every stage has it.

    Parameters
    ----------
    stages : sequence of (int, int)
        Teeth of driver and driven of each stage.
    modules : float or sequence of float
        m, one per stage or one for all.

    Raises
    ------
    TrainError
        The stages' centre distances differ (input and output shafts would not be coaxial).
    """
    ms = [modules] * len(stages) if np.isscalar(modules) else list(modules)
    ds = [m * (a + b) / 2 for (a, b), m in zip(stages, ms)]
    if not np.allclose(ds, ds[0], rtol=1e-9, atol=0):
        raise TrainError(
            "reverted train",
            "the stages have different centre distances ("
            + ", ".join(f"{d * 1e3:.6g} mm" for d in ds)
            + "): the output shaft is not coaxial with the "
            "input; a reverted train needs m₁(z₁ + z₂) = m₂(z₃ + z₄)",
        )
    return float(ds[0])


# --------------------------------------------------------------------------- planetary

MEMBERS = ("sun", "ring", "arm", "planet")


@dataclass(frozen=True)
class PlanetaryTrain:
    """A planetary (epicyclic) train: sun, planets on an arm (carrier), ring.

    The planet meshes the sun with its gear ``planet`` and the ring (the
    last gear, internal or, for a sun–planet–planet–sun train, external)
    with ``planet_last`` (a compound planet when it differs).

    Attributes
    ----------
    sun, planet, ring : int
        Teeth.
    planet_last : int or None
        Teeth of the planet gear meshing the ring (compound planet); default ``planet``.
    ring_mesh : {"internal", "external"}
    n_planets : int
    module, module_last : float or None
        m, of the sun mesh and of the ring mesh (default the same); for the assembly checks.
    clearance : float
        Least gap between the tip circles of neighbouring planets, in modules.
    """

    sun: int
    planet: int
    ring: int
    planet_last: int | None = None
    ring_mesh: str = "internal"
    n_planets: int = 1
    module: float | None = None
    module_last: float | None = None
    clearance: float = 0.0
    addendum: float = 1.0
    name: str = "planetary train"

    def __post_init__(self):
        p = []
        for k in ("sun", "planet", "ring"):
            v = getattr(self, k)
            if int(v) != v or v < 3:
                p.append(f"the {k} needs an integer number of teeth ≥ 3, got {v!r}")
        if self.planet_last is not None and (int(self.planet_last) != self.planet_last or self.planet_last < 3):
            p.append(f"planet_last needs an integer number of teeth ≥ 3, got {self.planet_last!r}")
        if self.ring_mesh not in ("internal", "external"):
            p.append(f"ring_mesh must be 'internal' or 'external', got {self.ring_mesh!r}")
        if int(self.n_planets) != self.n_planets or self.n_planets < 1:
            p.append(f"the number of planets must be an integer ≥ 1, got {self.n_planets!r}")
        if p:
            raise PlanetaryAssemblyError(f"planetary train {self.name!r}", p)

    @property
    def z_last_planet(self) -> int:
        return self.planet if self.planet_last is None else self.planet_last

    @property
    def train_value(self) -> float:
        """Willis' train value ``e = (ω_ring − ω_arm) / (ω_sun − ω_arm)`` (the ratio with the arm held).

        ``e = (−z_s / z_p)(± z_p' / z_r)``, + for an internal ring.
        """
        e = -self.sun / self.planet * self.z_last_planet / self.ring
        return e if self.ring_mesh == "internal" else -e

    # -- Willis
    def speeds(self, **known) -> dict:
        """Speeds of sun, ring, arm and planet from any two of them (the Willis formula).

        ``(ω_ring − ω_arm) = e (ω_sun − ω_arm)`` and
        ``(ω_planet − ω_arm) = −(z_s / z_p)(ω_sun − ω_arm)``; a fixed member
        is given speed 0.  Two inputs (a differential) are two given speeds.

        Parameters
        ----------
        **known : float
            Exactly two of ``sun``, ``ring``, ``arm``, ``planet``, rad/s (any unit).

        Returns
        -------
        dict of str to float
            Absolute speeds, same unit; ``"planet_relative"`` is the planet's speed relative to the arm.
        """
        self._check_known(known)
        e, kp = self.train_value, -self.sun / self.planet
        # unknowns (sun, ring, arm, planet); rows: ring - arm - e(sun - arm) = 0, planet - arm - kp(sun - arm) = 0
        A = [[-e, 1.0, e - 1.0, 0.0], [-kp, 0.0, kp - 1.0, 1.0]]
        b = [0.0, 0.0]
        for k, v in known.items():
            row = [0.0] * 4
            row[MEMBERS.index(k)] = 1.0
            A.append(row)
            b.append(float(v))
        A, b = np.array(A), np.array(b)
        if abs(np.linalg.det(A)) < 1e-12:
            raise PlanetaryAssemblyError(
                f"planetary train {self.name!r}", [f"the speeds of {' and '.join(known)} do not determine the train"]
            )
        x = np.linalg.solve(A, b)
        out = dict(zip(MEMBERS, (float(v) for v in x)))
        out["planet_relative"] = out["planet"] - out["arm"]
        return out

    def _check_known(self, known):
        bad = [k for k in known if k not in MEMBERS]
        if bad or len(known) != 2:
            raise PlanetaryAssemblyError(
                f"planetary train {self.name!r}",
                [
                    f"give the speeds of exactly two members of {', '.join(MEMBERS)} (a fixed one has speed 0); got "
                    f"{', '.join(known) or 'none'}" + (f" (unknown: {', '.join(bad)})" if bad else "")
                ],
            )

    # -- the tabular method
    def table(self, **known) -> dict:
        """The tabular (superposition) method, independent of :meth:`speeds`.

        Row 1: everything locked to the arm turns by ``a``; row 2: the arm held,
        the sun turns by ``b`` and the others follow as an ordinary train (the
        planet by ``−z_s/z_p``, the ring by ``−z_s/z_p · ±z_p'/z_r``, each mesh in
        turn).  ``a`` and ``b`` are found from the two known totals.

        Returns
        -------
        dict
            ``{"rows": {"locked": {...}, "arm fixed": {...}}, "total": {...}, "a": a, "b": b}``.
        """
        self._check_known(known)
        # row 2 per unit sun turn, mesh by mesh (an ordinary train with the arm as frame)
        unit = {"sun": Fraction(1), "arm": Fraction(0)}
        unit["planet"] = unit["sun"] * Fraction(-self.sun, self.planet)
        ring_factor = Fraction(self.z_last_planet, self.ring) * (1 if self.ring_mesh == "internal" else -1)
        unit["ring"] = unit["planet"] * ring_factor
        lock = {k: Fraction(1) for k in MEMBERS}
        # totals: lock[k] * a + unit[k] * b = known[k]
        (k1, v1), (k2, v2) = known.items()
        M = np.array([[float(lock[k1]), float(unit[k1])], [float(lock[k2]), float(unit[k2])]])
        if abs(np.linalg.det(M)) < 1e-12:
            raise PlanetaryAssemblyError(
                f"planetary train {self.name!r}", [f"the speeds of {k1} and {k2} do not determine the train"]
            )
        a, b = np.linalg.solve(M, [float(v1), float(v2)])
        rows = {"locked": {k: a for k in MEMBERS}, "arm fixed": {k: float(unit[k]) * b for k in MEMBERS}}
        total = {k: rows["locked"][k] + rows["arm fixed"][k] for k in MEMBERS}
        return {"rows": rows, "total": total, "a": float(a), "b": float(b)}

    # -- assembly
    def centre_distances(self) -> tuple[float, float]:
        """Standard centre distances of the sun mesh and of the ring mesh, in m (modules of 1 mm if none)."""
        m1 = self.module or 1e-3
        m2 = self.module_last or m1
        a1 = m1 * (self.sun + self.planet) / 2
        a2 = (
            m2
            * ((self.ring - self.z_last_planet) if self.ring_mesh == "internal" else (self.ring + self.z_last_planet))
            / 2
        )
        return a1, a2

    def problems(self) -> list[str]:
        """Every reason the set cannot be assembled: coaxiality, equal spacing, planet clash."""
        out = []
        a1, a2 = self.centre_distances()
        m1 = self.module or 1e-3
        if not math.isclose(a1, a2, rel_tol=1e-9):
            need = (
                f"z_ring = z_sun + 2 z_planet = {self.sun + 2 * self.planet}"
                if self.planet_last is None and self.module_last is None and self.ring_mesh == "internal"
                else "equal centre distances"
            )
            out.append(
                f"not coaxial: the sun–planet centre distance is {a1 * 1e3:.6g} mm but the planet–ring one is "
                f"{a2 * 1e3:.6g} mm (module {m1 * 1e3:g} mm); it needs {need}"
            )
        n = self.n_planets
        zp1, zp2 = self.planet, self.z_last_planet
        if n > 1:
            h = math.gcd(zp1, zp2)
            num = (
                self.sun * zp2 + self.ring * zp1
                if self.ring_mesh == "internal"
                else abs(self.sun * zp2 - self.ring * zp1)
            )
            if num % (n * h):
                if self.planet_last is None:
                    out.append(
                        f"{n} planets cannot be equally spaced: (z_sun + z_ring)/n = "
                        f"({self.sun} + {self.ring})/{n} = {(self.sun + self.ring) / n:.4g} is not an integer"
                    )
                else:
                    out.append(
                        f"{n} compound planets cannot be equally spaced: (z_s z_p' ± z_r z_p)/(n gcd(z_p, z_p'))"
                        f" = {num}/{n * h} is not an integer"
                    )
            # clash: neighbouring planets' tip circles
            gap_needed = (
                max(zp1 * m1, zp2 * (self.module_last or m1))
                + 2 * self.addendum * max(m1, self.module_last or m1)
                + self.clearance * m1
            )
            chord = 2 * a1 * math.sin(math.pi / n)
            if chord < gap_needed - 1e-12:
                out.append(
                    f"{n} planets clash: neighbouring planet centres are {chord * 1e3:.5g} mm apart but their "
                    f"tip circles need {gap_needed * 1e3:.5g} mm; use fewer or smaller planets"
                )
        return out

    def check(self) -> PlanetaryTrain:
        """Raise :class:`PlanetaryAssemblyError` listing every problem; return the train otherwise."""
        p = self.problems()
        if p:
            raise PlanetaryAssemblyError(
                f"planetary train {self.name!r} (sun {self.sun}, planet {self.planet}"
                f"{'/' + str(self.planet_last) if self.planet_last else ''}, ring {self.ring}, "
                f"{self.n_planets} planet{'s' if self.n_planets != 1 else ''})",
                p,
            )
        return self


def willis(first: float, last: float, arm: float | None = None, *, train_value: float) -> float:
    """Solve the Willis formula ``(ω_L − ω_A) / (ω_F − ω_A) = e`` for the one argument given as None.

    Parameters
    ----------
    first, last, arm : float or None
        Speeds of the first gear, last gear and arm; exactly one is None.
    train_value : float
        e, the ratio with the arm held (with sign).
    """
    e = train_value
    vals = [first, last, arm]
    if sum(v is None for v in vals) != 1:
        raise TrainError("Willis formula", "give exactly two of first, last and arm (the third is solved)")
    if first is None:
        return arm + (last - arm) / e
    if last is None:
        return arm + e * (first - arm)
    if math.isclose(e, 1.0):
        raise TrainError("Willis formula", "e = 1: the arm speed is not determined")
    return (last - e * first) / (1 - e)


# --------------------------------------------------------------------------- bicycles


def bicycle_ratios(chainrings, sprockets, hub=1.0) -> np.ndarray:
    """The bicycle gear-ratio table of seeds/001: ``n = N_rear / (N_front · hub)``.

    ``n`` is the pedal turns per wheel turn (ω_in / ω_out); the wheel turns
    ``1/n`` times per crank turn.

    Parameters
    ----------
    chainrings : sequence of int, shape (f,)
        Front teeth.
    sprockets : sequence of int, shape (r,)
        Rear teeth.
    hub : float
        Internal hub ratio (wheel : sprocket speed), e.g. 1.2913 or 0.7.

    Returns
    -------
    ndarray, shape (f, r)
    """
    f = np.asarray(chainrings, dtype=float)[:, None]
    r = np.asarray(sprockets, dtype=float)[None, :]
    if np.any(f <= 0) or np.any(r <= 0) or not hub > 0:
        raise TrainError("bicycle gears", "teeth and hub ratio must be positive")
    return r / (f * hub)
