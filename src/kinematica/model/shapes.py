"""Mass properties of planar bodies from their shapes (model layer, no solving).

A body's mass, centre of mass and moment of inertia about the z axis through
its centre of mass follow from the shapes it is cut from.  Every shape here is
frozen, SI, and placed in the sketch: its centre of mass is in the sketch's
global coordinates (m), like the joints.  Shapes compose: ``a + b`` and
``a - b`` (``b`` becomes a :class:`Hole`) give a :class:`Composite`, combined by
the parallel-axis theorem.

Primitives and their formulas (``m`` mass, about the centre of mass):

=====================  =======================================  ====================
shape                  mass from                                ``I_G``
=====================  =======================================  ====================
:class:`Rod`           ``mass`` or ``linear_density`` × L       m L² / 12
:class:`Bar`           ``mass``, ``areal_density`` × A, or      m (L² + w²) / 12
                       ``density`` × ``thickness`` × A
:class:`Plate`         as :class:`Bar`                          m (w² + h²) / 12
:class:`Disk`          as :class:`Bar`                          m r² / 2
:class:`Ring`          as :class:`Bar`                          m (rₒ² + rᵢ²) / 2
:class:`Polygon`       as :class:`Bar`                          exact polygon sums
:class:`PointMass`     ``mass``                                 0
=====================  =======================================  ====================

:func:`cylinder` (a solid cylinder seen end-on, its axis along z) is a
:class:`Disk` whose thickness is the cylinder's length; :func:`triangle` is a
three-vertex :class:`Polygon`.

:func:`shape_from_spec` reads the same shapes from plain data (a mechanism
file), with units, and reports every bad field with its path.
See docs/mass-properties.md.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from functools import cached_property

import pint

from ..errors import KinematicaError, ModelError, Problem
from ..units import UnitError, parse_quantity, ureg

__all__ = [
    "Bar",
    "Composite",
    "Disk",
    "Hole",
    "PointMass",
    "Polygon",
    "Plate",
    "Ring",
    "Rod",
    "Shape",
    "ShapeError",
    "cylinder",
    "shape_from_spec",
    "triangle",
]


class ShapeError(KinematicaError, ValueError):
    """A shape has a bad field.

    Attributes
    ----------
    shape : str
        The kind of shape, e.g. ``"bar"``.
    field : str or None
        The offending field, e.g. ``"width"``; None when no one field is to blame.
    """

    def __init__(self, shape: str, field: str | None, message: str):
        self.shape = shape
        self.field = field
        self.reason = message
        where = f"{shape}.{field}" if field else shape
        super().__init__(f"{where}: {message}")


# --------------------------------------------------------------------------- helpers


def _point(shape: str, name: str, p) -> tuple[float, float]:
    try:
        x, y = (float(c) for c in p)
    except (TypeError, ValueError):
        raise ShapeError(shape, name, f"expected a point [x, y] in metres, got {p!r}") from None
    if not (math.isfinite(x) and math.isfinite(y)):
        raise ShapeError(shape, name, f"expected a finite point, got {p!r}")
    return (x, y)


def _number(shape: str, name: str, v, *, positive: bool = False, nonnegative: bool = False) -> float:
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise ShapeError(shape, name, f"expected a number (SI), got {v!r}")
    v = float(v)
    if not math.isfinite(v):
        raise ShapeError(shape, name, f"expected a finite number, got {v!r}")
    if positive and not v > 0:
        raise ShapeError(shape, name, f"must be positive, got {v!r}")
    if nonnegative and v < 0:
        raise ShapeError(shape, name, f"must not be negative, got {v!r}")
    return v


def _resolve_areal(shape: str, area: float, mass, areal_density, density, thickness) -> tuple[float, float]:
    """(mass, areal density) of a plane figure of ``area`` m² from exactly one of
    ``mass``, ``areal_density`` or ``density`` × ``thickness``."""
    ways = [n for n, v in (("mass", mass), ("areal_density", areal_density), ("density", density)) if v is not None]
    if thickness is not None and density is None:
        raise ShapeError(shape, "thickness", "a thickness needs a (volume) density too")
    if not ways:
        raise ShapeError(
            shape, "mass", "give its mass, an areal_density (kg/m²), or a density (kg/m³) with a thickness (m)"
        )
    if len(ways) > 1:
        raise ShapeError(
            shape, ways[1], f"give only one of mass, areal_density or density × thickness (got {' and '.join(ways)})"
        )
    if mass is not None:
        m = _number(shape, "mass", mass, positive=True)
        return m, m / area
    if areal_density is not None:
        rho = _number(shape, "areal_density", areal_density, positive=True)
        return rho * area, rho
    rho = _number(shape, "density", density, positive=True)
    if thickness is None:
        raise ShapeError(shape, "thickness", "a density (kg/m³) needs a thickness (m)")
    t = _number(shape, "thickness", thickness, positive=True)
    return rho * t * area, rho * t


# --------------------------------------------------------------------------- the base class


class Shape:
    """Mass properties of a planar body or part of one.

    Every shape has :attr:`mass` (kg; negative for a :class:`Hole`),
    :attr:`centroid` (the centre of mass in the sketch, m) and :attr:`inertia`
    (kg·m², about the z axis through the centre of mass).
    """

    kind = "shape"

    # subclasses define these
    mass: float
    centroid: tuple[float, float]
    inertia: float

    @property
    def radius_of_gyration(self) -> float:
        """``k = sqrt(I_G / m)``, m."""
        if not self.mass > 0:
            raise ShapeError(self.kind, None, f"a radius of gyration needs a positive mass, not {self.mass!r} kg")
        return math.sqrt(max(self.inertia, 0.0) / self.mass)

    def inertia_about(self, point) -> float:
        """Moment of inertia about the z axis through ``point`` (sketch, m): ``I_G + m d²``."""
        px, py = _point(self.kind, "point", point)
        cx, cy = self.centroid
        return self.inertia + self.mass * ((cx - px) ** 2 + (cy - py) ** 2)

    def body_fields(self) -> dict:
        """``mass``, ``inertia`` and ``cg`` in SI, as a body of a mechanism file states them."""
        return {"mass": self.mass, "inertia": self.inertia, "cg": [self.centroid[0], self.centroid[1]]}

    def __add__(self, other):
        if not isinstance(other, Shape):
            return NotImplemented
        return Composite((*_parts(self), *_parts(other)))

    def __sub__(self, other):
        if not isinstance(other, Shape):
            return NotImplemented
        return Composite((*_parts(self), *(p.negated() for p in _parts(other))))

    def __neg__(self):
        return self.negated()

    def negated(self) -> Shape:
        """The same shape removed: a :class:`Hole`."""
        return Hole(self)


def _parts(s: Shape) -> tuple[Shape, ...]:
    return s.parts if isinstance(s, Composite) else (s,)


# --------------------------------------------------------------------------- primitives


@dataclass(frozen=True)
class Rod(Shape):
    """A slender rod (no width) from ``start`` to ``end``: ``I_G = m L² / 12``.

    Give ``mass`` (kg) or ``linear_density`` (kg/m).
    """

    start: tuple[float, float]
    end: tuple[float, float]
    mass: float | None = None
    linear_density: float | None = None
    kind = "rod"

    def __post_init__(self):
        a = _point("rod", "start", self.start)
        b = _point("rod", "end", self.end)
        L = math.dist(a, b)
        if not L > 0:
            raise ShapeError("rod", "end", "the rod has zero length (start and end coincide)")
        if (self.mass is None) == (self.linear_density is None):
            raise ShapeError(
                "rod",
                "mass" if self.mass is None else "linear_density",
                "give exactly one of mass (kg) or linear_density (kg/m)",
            )
        if self.mass is not None:
            m = _number("rod", "mass", self.mass, positive=True)
            lam = m / L
        else:
            lam = _number("rod", "linear_density", self.linear_density, positive=True)
            m = lam * L
        _set(self, start=a, end=b, mass=m, linear_density=lam)

    @property
    def length(self) -> float:
        return math.dist(self.start, self.end)

    @property
    def centroid(self):
        return _mid(self.start, self.end)

    @property
    def inertia(self) -> float:
        return self.mass * self.length**2 / 12.0


class _Areal(Shape):
    """Shared by the plane figures: mass from mass, areal density or density × thickness."""

    def _resolve(self, area: float):
        m, rho = _resolve_areal(self.kind, area, self.mass, self.areal_density, self.density, self.thickness)
        _set(self, mass=m, areal_density=rho)


@dataclass(frozen=True)
class Bar(_Areal):
    """A rectangular bar of ``width`` centred on the segment ``start``–``end`` (square ends):
    ``I_G = m (L² + w²) / 12``."""

    start: tuple[float, float]
    end: tuple[float, float]
    width: float
    mass: float | None = None
    areal_density: float | None = None
    density: float | None = None
    thickness: float | None = None
    kind = "bar"

    def __post_init__(self):
        a = _point("bar", "start", self.start)
        b = _point("bar", "end", self.end)
        w = _number("bar", "width", self.width, positive=True)
        L = math.dist(a, b)
        if not L > 0:
            raise ShapeError("bar", "end", "the bar has zero length (start and end coincide)")
        _set(self, start=a, end=b, width=w)
        self._resolve(L * w)

    @property
    def length(self) -> float:
        return math.dist(self.start, self.end)

    @property
    def area(self) -> float:
        return self.length * self.width

    @property
    def centroid(self):
        return _mid(self.start, self.end)

    @property
    def inertia(self) -> float:
        return self.mass * (self.length**2 + self.width**2) / 12.0


@dataclass(frozen=True)
class Plate(_Areal):
    """A rectangular plate ``width`` × ``height`` centred at ``centre``, its width along
    ``angle`` (rad) from the x axis: ``I_G = m (w² + h²) / 12``."""

    centre: tuple[float, float]
    width: float
    height: float
    angle: float = 0.0
    mass: float | None = None
    areal_density: float | None = None
    density: float | None = None
    thickness: float | None = None
    kind = "plate"

    def __post_init__(self):
        c = _point("plate", "centre", self.centre)
        w = _number("plate", "width", self.width, positive=True)
        h = _number("plate", "height", self.height, positive=True)
        ang = _number("plate", "angle", self.angle)
        _set(self, centre=c, width=w, height=h, angle=ang)
        self._resolve(w * h)

    @property
    def area(self) -> float:
        return self.width * self.height

    @property
    def centroid(self):
        return self.centre

    @property
    def inertia(self) -> float:
        return self.mass * (self.width**2 + self.height**2) / 12.0

    @property
    def corners(self) -> tuple[tuple[float, float], ...]:
        """The four corners, counter-clockwise from (−w/2, −h/2) in the plate's frame."""
        c, s = math.cos(self.angle), math.sin(self.angle)
        out = []
        for u, v in ((-1, -1), (1, -1), (1, 1), (-1, 1)):
            x, y = u * self.width / 2, v * self.height / 2
            out.append((self.centre[0] + c * x - s * y, self.centre[1] + s * x + c * y))
        return tuple(out)


@dataclass(frozen=True)
class Disk(_Areal):
    """A circular disk: ``I_G = m r² / 2``. A solid cylinder seen end-on is the same
    (:func:`cylinder`)."""

    centre: tuple[float, float]
    radius: float
    mass: float | None = None
    areal_density: float | None = None
    density: float | None = None
    thickness: float | None = None
    kind = "disk"

    def __post_init__(self):
        c = _point(self.kind, "centre", self.centre)
        r = _number(self.kind, "radius", self.radius, positive=True)
        _set(self, centre=c, radius=r)
        self._resolve(math.pi * r * r)

    @property
    def area(self) -> float:
        return math.pi * self.radius**2

    @property
    def centroid(self):
        return self.centre

    @property
    def inertia(self) -> float:
        return self.mass * self.radius**2 / 2.0


@dataclass(frozen=True)
class Ring(_Areal):
    """A ring (annulus) between ``inner_radius`` and ``outer_radius``:
    ``I_G = m (rₒ² + rᵢ²) / 2``; ``inner_radius = 0`` is a disk."""

    centre: tuple[float, float]
    outer_radius: float
    inner_radius: float
    mass: float | None = None
    areal_density: float | None = None
    density: float | None = None
    thickness: float | None = None
    kind = "ring"

    def __post_init__(self):
        c = _point("ring", "centre", self.centre)
        ro = _number("ring", "outer_radius", self.outer_radius, positive=True)
        ri = _number("ring", "inner_radius", self.inner_radius, nonnegative=True)
        if not ri < ro:
            raise ShapeError("ring", "inner_radius", f"must be smaller than the outer radius {ro!r} m, got {ri!r} m")
        _set(self, centre=c, outer_radius=ro, inner_radius=ri)
        self._resolve(math.pi * (ro * ro - ri * ri))

    @property
    def area(self) -> float:
        return math.pi * (self.outer_radius**2 - self.inner_radius**2)

    @property
    def centroid(self):
        return self.centre

    @property
    def inertia(self) -> float:
        return self.mass * (self.outer_radius**2 + self.inner_radius**2) / 2.0


@dataclass(frozen=True)
class Polygon(_Areal):
    """A simple polygon plate (vertices in either order, not self-intersecting).

    Area, centroid and second moment come from the exact sums over the edges
    (Green's theorem), with ``c_i = x_i y_{i+1} − x_{i+1} y_i``::

        A    = ½ Σ c_i
        x̄    = Σ (x_i + x_{i+1}) c_i / 6A,   ȳ likewise
        J_O  = Σ (x_i² + x_i x_{i+1} + x_{i+1}² + y_i² + y_i y_{i+1} + y_{i+1}²) c_i / 12

    and ``I_G = ρ_A (J_O − A |G|²)``, computed about the first vertex for round-off.
    """

    vertices: tuple[tuple[float, float], ...]
    mass: float | None = None
    areal_density: float | None = None
    density: float | None = None
    thickness: float | None = None
    kind = "polygon"

    def __post_init__(self):
        try:
            n = len(self.vertices)
        except TypeError:
            raise ShapeError(self.kind, "vertices", f"expected a list of points, got {self.vertices!r}") from None
        if n < 3:
            raise ShapeError(self.kind, "vertices", f"a polygon needs at least 3 vertices, got {n}")
        vs = tuple(_point(self.kind, "vertices", v) for v in self.vertices)
        _set(self, vertices=vs)
        area, _, _ = self._moments
        scale = max(math.dist(vs[0], v) for v in vs)
        if not abs(area) > 1e-12 * scale * scale:
            raise ShapeError(self.kind, "vertices", "the polygon has zero area (its vertices are collinear)")
        bad = _self_intersection(vs)
        if bad is not None:
            raise ShapeError(self.kind, "vertices", f"the polygon crosses itself (edges {bad[0]} and {bad[1]})")
        self._resolve(abs(area))

    @cached_property
    def _moments(self):
        """(signed area, centroid, polar second moment about the centroid per unit area × A)."""
        vs = self.vertices
        x0, y0 = vs[0]
        pts = [(x - x0, y - y0) for x, y in vs]
        A = sx = sy = J = 0.0
        for (xi, yi), (xj, yj) in zip(pts, pts[1:] + pts[:1]):
            c = xi * yj - xj * yi
            A += c
            sx += (xi + xj) * c
            sy += (yi + yj) * c
            J += (xi * xi + xi * xj + xj * xj + yi * yi + yi * yj + yj * yj) * c
        A *= 0.5
        if A == 0.0:
            return 0.0, (x0, y0), 0.0
        gx, gy = sx / (6 * A), sy / (6 * A)
        J_G = J / 12.0 - A * (gx * gx + gy * gy)  # signed like A
        return A, (gx + x0, gy + y0), J_G

    @property
    def area(self) -> float:
        return abs(self._moments[0])

    @property
    def centroid(self):
        return self._moments[1]

    @property
    def inertia(self) -> float:
        A, _, J_G = self._moments
        return self.areal_density * J_G * (1.0 if A > 0 else -1.0)


@dataclass(frozen=True)
class PointMass(Shape):
    """A concentrated mass (a pin, a bolt, a counterweight): ``I_G = 0``."""

    at: tuple[float, float]
    mass: float
    kind = "point_mass"

    def __post_init__(self):
        _set(self, at=_point("point_mass", "at", self.at), mass=_number("point_mass", "mass", self.mass, positive=True))

    @property
    def centroid(self):
        return self.at

    @property
    def inertia(self) -> float:
        return 0.0


def cylinder(
    centre, radius: float, *, length: float | None = None, density: float | None = None, mass: float | None = None
) -> Disk:
    """A solid cylinder seen end-on (axis along z): a :class:`Disk` of thickness ``length``.

    Give ``mass`` (kg), or ``density`` (kg/m³) and ``length`` (m).
    """
    if mass is not None and (density is not None or length is not None):
        raise ShapeError("cylinder", "mass", "give either its mass or a density with a length, not both")
    if density is None and length is not None:
        raise ShapeError("cylinder", "density", "a length needs a (volume) density too")
    if density is not None and length is None:
        raise ShapeError("cylinder", "length", "a density (kg/m³) needs the cylinder's length (m)")
    try:
        return Disk(centre, radius, mass=mass, density=density, thickness=length)
    except ShapeError as exc:
        raise ShapeError("cylinder", "length" if exc.field == "thickness" else exc.field, exc.reason) from None


def triangle(a, b, c, *, mass=None, areal_density=None, density=None, thickness=None) -> Polygon:
    """A triangular plate with vertices ``a``, ``b``, ``c``: a three-vertex :class:`Polygon`."""
    return Polygon((a, b, c), mass=mass, areal_density=areal_density, density=density, thickness=thickness)


# --------------------------------------------------------------------------- holes and composites


@dataclass(frozen=True)
class Hole(Shape):
    """A shape removed from a body: negative mass and inertia, same centroid.

    Its mass is that of the material removed, so a hole in a plate takes the
    plate's density (e.g. ``Disk(c, r, areal_density=plate.areal_density)``).
    """

    shape: Shape
    kind = "hole"

    def __post_init__(self):
        if not isinstance(self.shape, Shape):
            raise ShapeError("hole", "shape", f"expected a shape, got {self.shape!r}")

    @property
    def mass(self) -> float:
        return -self.shape.mass

    @property
    def centroid(self):
        return self.shape.centroid

    @property
    def inertia(self) -> float:
        return -self.shape.inertia

    def negated(self) -> Shape:
        return self.shape


@dataclass(frozen=True)
class Composite(Shape):
    """Parts added together (holes among them, negative), by the parallel-axis theorem::

        m = Σ m_i,   G = Σ m_i G_i / m,   I_G = Σ (I_i + m_i |G_i − G|²)

    The total mass must be positive (a hole larger than its plate is an error),
    and so must the inertia about the centre of mass.
    """

    parts: tuple[Shape, ...]
    kind = "composite"

    def __post_init__(self):
        parts = tuple(self.parts)
        if not parts:
            raise ShapeError("composite", "parts", "a composite needs at least one part")
        for k, p in enumerate(parts):
            if not isinstance(p, Shape):
                raise ShapeError("composite", "parts", f"part {k} is not a shape: {p!r}")
        _set(self, parts=parts)
        m = sum(p.mass for p in parts)
        scale = sum(abs(p.mass) for p in parts)
        if not m > 1e-12 * scale:
            removed = -sum(p.mass for p in parts if p.mass < 0)
            raise ShapeError(
                "composite",
                "holes",
                f"the holes remove {removed:.6g} kg from parts of "
                f"{removed + m:.6g} kg, leaving a mass of {m:.6g} kg; "
                f"a hole is larger than (or not inside) its plate",
            )
        if not self.inertia >= 0:
            raise ShapeError(
                "composite",
                "holes",
                f"the holes leave a negative moment of inertia "
                f"({self.inertia:.6g} kg·m²); a hole is not inside its plate",
            )

    @cached_property
    def mass(self) -> float:
        return math.fsum(p.mass for p in self.parts)

    @cached_property
    def centroid(self):
        m = self.mass
        return (
            math.fsum(p.mass * p.centroid[0] for p in self.parts) / m,
            math.fsum(p.mass * p.centroid[1] for p in self.parts) / m,
        )

    @cached_property
    def inertia(self) -> float:
        gx, gy = self.centroid
        return math.fsum(
            p.inertia + p.mass * ((p.centroid[0] - gx) ** 2 + (p.centroid[1] - gy) ** 2) for p in self.parts
        )

    @property
    def holes(self) -> tuple[Shape, ...]:
        """The shapes removed."""
        return tuple(p.shape for p in self.parts if isinstance(p, Hole))


def _set(obj, **values):
    for k, v in values.items():
        object.__setattr__(obj, k, v)


def _mid(a, b):
    return (0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1]))


def _self_intersection(vs):
    """First pair of non-adjacent edges that meet, or None (O(n²); polygons are small)."""
    n = len(vs)

    def orient(p, q, r):
        v = (q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0])
        return (v > 0) - (v < 0)

    def on_seg(p, q, r):
        return min(p[0], r[0]) <= q[0] <= max(p[0], r[0]) and min(p[1], r[1]) <= q[1] <= max(p[1], r[1])

    def meet(p1, p2, p3, p4):
        d1, d2, d3, d4 = orient(p3, p4, p1), orient(p3, p4, p2), orient(p1, p2, p3), orient(p1, p2, p4)
        if d1 != d2 and d3 != d4 and 0 not in (d1, d2, d3, d4):
            return True
        return (
            (d1 == 0 and on_seg(p3, p1, p4))
            or (d2 == 0 and on_seg(p3, p2, p4))
            or (d3 == 0 and on_seg(p1, p3, p2))
            or (d4 == 0 and on_seg(p1, p4, p2))
        )

    for i in range(n):
        for j in range(i + 1, n):
            if j == i + 1 or (i == 0 and j == n - 1):
                continue  # adjacent edges share a vertex
            if meet(vs[i], vs[(i + 1) % n], vs[j], vs[(j + 1) % n]):
                return (i, j)
    return None


# --------------------------------------------------------------------------- plain data (files)

#: Units of the densities; a bare number is read in these unless ``units`` names others.
DENSITY_UNITS = {"areal_density": "kg/m**2", "density": "kg/m**3", "linear_density": "kg/m"}

_MATERIAL = ("mass", "areal_density", "density", "thickness")
_FIELDS = {
    "rod": {"from", "to", "mass", "linear_density"},
    "bar": {"from", "to", "width", *_MATERIAL},
    "plate": {"centre", "width", "height", "angle", *_MATERIAL},
    "disk": {"centre", "radius", *_MATERIAL},
    "cylinder": {"centre", "radius", "length", "density", "mass"},
    "ring": {"centre", "outer_radius", "inner_radius", *_MATERIAL},
    "triangle": {"vertices", *_MATERIAL},
    "polygon": {"vertices", *_MATERIAL},
    "point_mass": {"at", "mass"},
    "composite": {"parts", "holes", "areal_density", "density", "thickness", "linear_density"},
}
_REQUIRED = {
    "rod": ("from", "to"),
    "bar": ("from", "to", "width"),
    "plate": ("centre", "width", "height"),
    "disk": ("centre", "radius"),
    "cylinder": ("centre", "radius"),
    "ring": ("centre", "outer_radius", "inner_radius"),
    "triangle": ("vertices",),
    "polygon": ("vertices",),
    "point_mass": ("at", "mass"),
    "composite": ("parts",),
}
_ALIASES = {"rectangle": "plate", "annulus": "ring", "circle": "disk", "disc": "disk", "point": "point_mass"}
_KIND_OF = {
    "from": "point",
    "to": "point",
    "centre": "point",
    "at": "point",
    "vertices": "points",
    "width": "length",
    "height": "length",
    "radius": "length",
    "outer_radius": "length",
    "inner_radius": "length",
    "thickness": "length",
    "length": "length",
    "angle": "angle",
    "mass": "mass",
    "areal_density": "areal_density",
    "density": "density",
    "linear_density": "linear_density",
}
# to the Python field names
_RENAME = {"from": "start", "to": "end"}

SHAPE_KINDS = tuple(sorted(_FIELDS)) + tuple(sorted(_ALIASES))


def _units_get(units, key, default=None):
    if units is None:
        return default
    if isinstance(units, Mapping):
        return units.get(key, default)
    return getattr(units, key, default)


def _parse_density(value, key: str, default_unit: str) -> float:
    """A density of one of the kinds of :data:`DENSITY_UNITS`, as an SI float."""
    si = DENSITY_UNITS[key]
    target = ureg.Unit(si)
    if isinstance(value, bool) or not isinstance(value, (int, float, str)):
        raise UnitError(f"expected a {key.replace('_', ' ')} (a number or a string like '10 kg/m^2'), got {value!r}")
    try:
        if isinstance(value, str):
            q = ureg.Quantity(value.strip())
            if not isinstance(q, pint.Quantity) or (q.dimensionless and str(q.units) in ("dimensionless", "")):
                q = ureg.Quantity(float(q.magnitude if isinstance(q, pint.Quantity) else q), default_unit)
        else:
            q = ureg.Quantity(float(value), default_unit)
    except UnitError:
        raise
    except Exception as exc:  # pint raises many kinds of errors on bad text
        raise UnitError(f"cannot read {value!r} as a {key.replace('_', ' ')}") from exc
    if q.dimensionality != target.dimensionality:
        raise UnitError(
            f"expected a {key.replace('_', ' ')} (e.g. in {si.replace('**', '^')}), "
            f"got {value!r} which is in {q.units:~}"
        )
    out = float(q.to(target).magnitude)
    if not math.isfinite(out):
        raise UnitError(f"expected a finite {key.replace('_', ' ')}, got {value!r}")
    return out


def _parse_value(key, value, units):
    kind = _KIND_OF[key]
    if kind in ("point", "points"):
        pts = value if kind == "points" else [value]
        if not isinstance(pts, (list, tuple)):
            raise UnitError(f"expected a list of points [[x, y], ...], got {value!r}")
        out = []
        for p in pts:
            if isinstance(p, (str, bytes)) or not isinstance(p, Sequence) or len(p) != 2:
                raise UnitError(f"expected a point [x, y], got {p!r}")
            out.append(tuple(parse_quantity(c, "length", _units_get(units, "length")) for c in p))
        return tuple(out) if kind == "points" else out[0]
    if kind in DENSITY_UNITS:
        return _parse_density(value, kind, _units_get(units, kind) or DENSITY_UNITS[kind])
    return parse_quantity(value, kind, _units_get(units, kind))


def shape_from_spec(data, units=None, path: tuple = ()) -> Shape:
    """Build a shape from plain data (a mechanism file's ``shape:`` entry).

    Parameters
    ----------
    data : dict
        ``{"shape": KIND, ...fields}``. Kinds: ``rod`` (``from``, ``to``, ``mass`` or
        ``linear_density``), ``bar`` (``from``, ``to``, ``width``), ``plate`` / ``rectangle``
        (``centre``, ``width``, ``height``, ``angle``), ``disk``, ``cylinder`` (``centre``,
        ``radius``, ``length`` with ``density``, or ``mass``), ``ring`` / ``annulus``
        (``centre``, ``outer_radius``, ``inner_radius``), ``triangle`` / ``polygon``
        (``vertices``), ``point_mass`` (``at``, ``mass``) and ``composite`` (``parts``, a list
        of shapes, and ``holes``, a list of shapes removed). Plane figures take one of
        ``mass``, ``areal_density`` or ``density`` with ``thickness``. A composite's
        ``areal_density``, ``density``/``thickness`` and ``linear_density`` are the defaults of
        its parts and holes that state no material of their own. A pydantic model is read
        through its ``model_dump(by_alias=True)``.
    units : dict or UnitsSpec, optional
        Units of bare numbers by kind (``length``, ``angle``, ``mass``; and ``areal_density``,
        ``density``, ``linear_density``, which are kg/m², kg/m³ and kg/m unless given). SI when
        not given, as in :func:`kinematica.units.parse_quantity`.
    path : tuple, optional
        Location of ``data`` in the file, prefixed to every problem's location.

    Raises
    ------
    ModelError
        With one :class:`~kinematica.errors.Problem` per bad field, each located by its path,
        e.g. ``(*path, "parts", 1, "width")``.
    """
    problems: list[Problem] = []
    shape = _build(data, units, tuple(path), problems, {})
    if problems or shape is None:
        raise ModelError(problems or [Problem(tuple(path), "not a shape")])
    return shape


def _build(data, units, path, problems, inherited):
    if hasattr(data, "model_dump"):
        data = data.model_dump(by_alias=True, exclude_none=True)
    if not isinstance(data, Mapping):
        problems.append(Problem(path, f"expected a shape (a mapping with a 'shape' field), got {data!r}"))
        return None
    raw_kind = data.get("shape")
    if raw_kind is None:
        hint = f" (write shape: {data['type']}, not type: {data['type']})" if isinstance(data.get("type"), str) else ""
        problems.append(
            Problem(path + ("shape",), f"the field 'shape' is required (one of {', '.join(SHAPE_KINDS)})" + hint)
        )
        return None
    kind = _ALIASES.get(raw_kind, raw_kind) if isinstance(raw_kind, str) else None
    if kind not in _FIELDS:
        problems.append(
            Problem(path + ("shape",), f"unknown shape {raw_kind!r}; expected one of {', '.join(SHAPE_KINDS)}")
        )
        return None
    n_before = len(problems)
    data = {("centre" if k == "center" else k): v for k, v in data.items()}
    for k in data:
        if k != "shape" and k not in _FIELDS[kind]:
            problems.append(
                Problem(path + (k,), f"unknown field {k!r} of a {kind}; expected {', '.join(sorted(_FIELDS[kind]))}")
            )
    for k in _REQUIRED[kind]:
        if k not in data:
            problems.append(Problem(path + (k,), f"the field {k!r} is required for a {kind}"))

    values = {}
    for k, v in data.items():
        if k in ("shape", "parts", "holes") or k not in _FIELDS[kind]:
            continue
        try:
            values[k] = _parse_value(k, v, units)
        except UnitError as exc:
            problems.append(Problem(path + (k,), str(exc)))

    if kind == "composite":
        material = dict(inherited)
        for k in ("areal_density", "density", "thickness", "linear_density"):
            if k in values:
                material[k] = values[k]
        parts = []
        for group, sign in (("parts", 1), ("holes", -1)):
            items = data.get(group, [])
            if not isinstance(items, (list, tuple)):
                problems.append(Problem(path + (group,), f"expected a list of shapes, got {items!r}"))
                continue
            if group == "parts" and not items and "parts" in data:
                problems.append(Problem(path + (group,), "a composite needs at least one part"))
            for n, item in enumerate(items):
                s = _build(item, units, path + (group, n), problems, material)
                if s is not None:
                    parts.append(s if sign > 0 else Hole(s))
        if len(problems) > n_before:
            return None
        try:
            return Composite(tuple(parts))
        except ShapeError as exc:
            problems.append(Problem(path + ((exc.field,) if exc.field else ()), exc.reason))
            return None

    if len(problems) > n_before:
        return None
    # material inherited from an enclosing composite
    if kind == "rod":
        if "mass" not in values and "linear_density" not in values and "linear_density" in inherited:
            values["linear_density"] = inherited["linear_density"]
    elif kind in ("bar", "plate", "disk", "ring", "triangle", "polygon"):
        if not any(k in values for k in ("mass", "areal_density", "density")):
            for k in ("areal_density", "density", "thickness"):
                if k in inherited:
                    values[k] = inherited[k]
    elif kind == "cylinder":
        if "mass" not in values and "density" not in values and "density" in inherited:
            values["density"] = inherited["density"]

    kwargs = {_RENAME.get(k, k): v for k, v in values.items()}
    builders = {
        "rod": Rod,
        "bar": Bar,
        "plate": Plate,
        "disk": Disk,
        "cylinder": cylinder,
        "ring": Ring,
        "polygon": Polygon,
        "point_mass": PointMass,
    }
    try:
        if kind == "triangle":
            vs = kwargs.pop("vertices")
            if len(vs) != 3:
                raise ShapeError("triangle", "vertices", f"a triangle has 3 vertices, got {len(vs)}")
            return triangle(*vs, **kwargs)
        return builders[kind](**kwargs)
    except ShapeError as exc:
        field = {"start": "from", "end": "to"}.get(exc.field, exc.field)
        problems.append(Problem(path + ((field,) if field else ()), f"{kind}: {exc.reason}"))
        return None
