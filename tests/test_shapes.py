"""Mass properties of planar shapes (kinematica.model.shapes), each formula checked against an
independent computation: midpoint-rule integration over a fine grid, Monte Carlo with a fixed
seed, triangle decomposition, the annulus as a disk minus a disk, and parallel-axis identities."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st
from matplotlib.path import Path as MplPath

from kinematica.errors import ModelError
from kinematica.model import load_mechanism
from kinematica.model.shapes import (
    Bar,
    Composite,
    Disk,
    Hole,
    Plate,
    PointMass,
    Polygon,
    Ring,
    Rod,
    ShapeError,
    cylinder,
    shape_from_spec,
    triangle,
)

IN = 0.0254


# --------------------------------------------------------------------------- independent references


def grid_properties(inside, bbox, areal_density, n=2400):
    """Mass, centroid and I_G of the region ``inside(X, Y)`` by the midpoint rule on an n × n grid."""
    x0, x1, y0, y1 = bbox
    hx, hy = (x1 - x0) / n, (y1 - y0) / n
    xs = x0 + hx * (np.arange(n) + 0.5)
    ys = y0 + hy * (np.arange(n) + 0.5)
    X, Y = np.meshgrid(xs, ys)
    w = inside(X, Y).astype(float) * areal_density * hx * hy
    m = w.sum()
    cx, cy = (w * X).sum() / m, (w * Y).sum() / m
    return m, (cx, cy), (w * ((X - cx) ** 2 + (Y - cy) ** 2)).sum()


def assert_props(shape, m, c, inertia, rtol, atol_c):
    assert shape.mass == pytest.approx(m, rel=rtol)
    assert shape.centroid[0] == pytest.approx(c[0], abs=atol_c)
    assert shape.centroid[1] == pytest.approx(c[1], abs=atol_c)
    assert shape.inertia == pytest.approx(inertia, rel=rtol)


def in_rotated_rect(centre, w, h, angle):
    c, s = math.cos(angle), math.sin(angle)

    def inside(X, Y):
        dx, dy = X - centre[0], Y - centre[1]
        u, v = c * dx + s * dy, -s * dx + c * dy
        return (np.abs(u) <= w / 2) & (np.abs(v) <= h / 2)

    return inside


def in_polygon(vertices):
    path = MplPath(np.asarray(vertices, float))

    def inside(X, Y):
        pts = np.column_stack([X.ravel(), Y.ravel()])
        return path.contains_points(pts).reshape(X.shape)

    return inside


def triangle_reference(a, b, c, rho):
    """Classical triangle formulas: A = |cross|/2, G = mean of vertices, I_G = m (a² + b² + c²) / 36."""
    a, b, c = (np.asarray(p, float) for p in (a, b, c))
    area = 0.5 * abs((b - a)[0] * (c - a)[1] - (b - a)[1] * (c - a)[0])
    m = rho * area
    sides2 = np.sum((b - a) ** 2) + np.sum((c - b) ** 2) + np.sum((a - c) ** 2)
    return m, (a + b + c) / 3, m * sides2 / 36


# --------------------------------------------------------------------------- primitives vs the grid


def test_rod_against_monte_carlo():
    rod = Rod((0.3, -0.2), (1.5, 0.7), mass=2.5)
    rng = np.random.default_rng(12345)
    t = rng.random(1_000_000)
    p = np.array(rod.start) + t[:, None] * (np.array(rod.end) - np.array(rod.start))
    g = p.mean(axis=0)
    assert rod.centroid == pytest.approx(tuple(g), abs=2e-3)
    i_mc = 2.5 * np.mean(np.sum((p - np.array(rod.centroid)) ** 2, axis=1))
    assert rod.inertia == pytest.approx(i_mc, rel=3e-3)
    assert rod.inertia == pytest.approx(2.5 * 1.5**2 / 12)  # L = hypot(1.2, 0.9) = 1.5


def test_rod_from_linear_density():
    rod = Rod((0, 0), (0, 2), linear_density=3.0)
    assert rod.mass == pytest.approx(6.0)
    assert rod.linear_density == 3.0
    assert rod.inertia == pytest.approx(6.0 * 4 / 12)


def test_single_rotating_link_seed():
    # the seeds' single rotating link: 2 kg, 1 m, uniform -> I_G = 2 * 1**2 / 12 = 1/6 kg m^2
    link = Rod((0, 0), (1, 0), mass=2.0)
    assert link.inertia == pytest.approx(1 / 6, rel=1e-15)
    assert link.centroid == (0.5, 0.0)
    assert link.inertia_about((0, 0)) == pytest.approx(2 / 3)  # about the pivot, m L^2 / 3
    assert link.radius_of_gyration == pytest.approx(1 / math.sqrt(12))


def test_bar_against_grid():
    a, b, w, rho = (0.1, 0.2), (0.9, 0.8), 0.25, 7.5
    bar = Bar(a, b, w, areal_density=rho)
    ang = math.atan2(b[1] - a[1], b[0] - a[0])
    m, c, i = grid_properties(
        in_rotated_rect(((a[0] + b[0]) / 2, (a[1] + b[1]) / 2), 1.0, w, ang), (-0.2, 1.2, -0.1, 1.1), rho
    )
    assert_props(bar, m, c, i, rtol=3e-3, atol_c=1e-3)
    assert bar.length == pytest.approx(1.0)
    assert bar.mass == pytest.approx(rho * 1.0 * w)


@pytest.mark.parametrize("angle", [0.0, 0.4, -2.1])
def test_plate_against_grid(angle):
    centre, w, h = (0.5, -0.3), 0.8, 0.3
    plate = Plate(centre, w, h, angle, density=2700.0, thickness=0.004)
    m, c, i = grid_properties(in_rotated_rect(centre, w, h, angle), (-0.1, 1.1, -0.9, 0.3), 2700 * 0.004)
    assert_props(plate, m, c, i, rtol=4e-3, atol_c=1e-3)
    assert plate.areal_density == pytest.approx(10.8)
    # the corners are where the rectangle says
    corners = np.array(plate.corners)
    assert np.allclose(np.linalg.norm(corners - centre, axis=1), math.hypot(w, h) / 2)
    assert math.dist(corners[0], corners[1]) == pytest.approx(w)
    assert math.dist(corners[1], corners[2]) == pytest.approx(h)


def test_disk_against_grid():
    disk = Disk((0.2, 0.1), 0.5, mass=3.0)
    m, c, i = grid_properties(
        lambda X, Y: (X - 0.2) ** 2 + (Y - 0.1) ** 2 <= 0.25, (-0.35, 0.75, -0.45, 0.65), disk.areal_density
    )
    assert_props(disk, m, c, i, rtol=3e-3, atol_c=1e-4)
    assert disk.areal_density == pytest.approx(3.0 / (math.pi * 0.25))


def test_ring_against_grid():
    ring = Ring((0.0, 0.0), 0.5, 0.3, areal_density=4.0)
    r2 = lambda X, Y: X**2 + Y**2  # noqa: E731
    m, c, i = grid_properties(lambda X, Y: (r2(X, Y) <= 0.25) & (r2(X, Y) >= 0.09), (-0.55, 0.55, -0.55, 0.55), 4.0)
    assert_props(ring, m, c, i, rtol=3e-3, atol_c=1e-4)


def test_solid_cylinder_end_on_is_a_disk():
    cyl = cylinder((1.0, 2.0), 0.05, length=0.2, density=7850.0)
    assert isinstance(cyl, Disk)
    m = 7850.0 * math.pi * 0.05**2 * 0.2
    assert cyl.mass == pytest.approx(m)
    # I_z of a solid cylinder about its axis, by integrating shells dm = rho L 2 pi r dr times r^2
    r = np.linspace(0, 0.05, 200_001)
    f = 7850.0 * 0.2 * 2 * np.pi * r**3
    i_shells = float(np.sum((f[1:] + f[:-1]) / 2 * np.diff(r)))
    assert cyl.inertia == pytest.approx(i_shells, rel=1e-8)
    assert cylinder((0, 0), 0.05, mass=m).inertia == pytest.approx(cyl.inertia)


def test_point_mass():
    p = PointMass((1.0, 2.0), 0.5)
    assert p.inertia == 0.0
    assert p.inertia_about((1.0, 0.0)) == pytest.approx(0.5 * 4.0)


# --------------------------------------------------------------------------- polygons

L_SHAPE = [(0, 0), (3, 0), (3, 1), (1, 1), (1, 2.5), (0, 2.5)]  # non-convex


def test_polygon_against_grid():
    poly = Polygon(L_SHAPE, areal_density=2.0)
    m, c, i = grid_properties(in_polygon(L_SHAPE), (-0.1, 3.1, -0.1, 2.6), 2.0)
    assert_props(poly, m, c, i, rtol=3e-3, atol_c=2e-3)
    assert poly.area == pytest.approx(3 * 1 + 1 * 1.5)


def test_polygon_against_triangle_decomposition():
    # a convex hexagon fanned from its first vertex; classical triangle formulas, parallel axis by hand
    vs = [(0.0, 0.0), (2.0, -0.5), (3.5, 0.5), (3.0, 2.0), (1.5, 2.8), (-0.2, 1.6)]
    poly = Polygon(vs, areal_density=1.7)
    tris = [triangle_reference(vs[0], vs[k], vs[k + 1], 1.7) for k in range(1, len(vs) - 1)]
    m = sum(t[0] for t in tris)
    g = sum(t[0] * t[1] for t in tris) / m
    i = sum(t[2] + t[0] * np.sum((t[1] - g) ** 2) for t in tris)
    assert poly.mass == pytest.approx(m, rel=1e-12)
    assert poly.centroid == pytest.approx(tuple(g), abs=1e-12)
    assert poly.inertia == pytest.approx(i, rel=1e-12)


def test_triangle_against_classical_formula_and_composite():
    a, b, c = (0.2, 0.1), (1.3, 0.4), (0.5, 1.1)
    t = triangle(a, b, c, mass=0.8)
    m, g, i = triangle_reference(a, b, c, t.areal_density)
    assert t.mass == pytest.approx(m)
    assert t.centroid == pytest.approx(tuple(g))
    assert t.inertia == pytest.approx(i, rel=1e-12)
    # the L shape as the sum of its two rectangles (Composite) equals the polygon formula
    poly = Polygon(L_SHAPE, areal_density=2.0)
    parts = Plate((1.5, 0.5), 3, 1, areal_density=2.0) + Plate((0.5, 1.75), 1, 1.5, areal_density=2.0)
    assert poly.mass == pytest.approx(parts.mass)
    assert poly.centroid == pytest.approx(parts.centroid)
    assert poly.inertia == pytest.approx(parts.inertia, rel=1e-12)


def test_polygon_orientation_and_far_from_origin():
    ccw = Polygon(L_SHAPE, areal_density=1.0)
    cw = Polygon(L_SHAPE[::-1], areal_density=1.0)
    assert cw.mass == pytest.approx(ccw.mass) and cw.inertia == pytest.approx(ccw.inertia)
    far = Polygon([(x + 1e6, y - 2e6) for x, y in L_SHAPE], areal_density=1.0)
    assert far.inertia == pytest.approx(ccw.inertia, rel=1e-9)
    assert far.centroid[0] - 1e6 == pytest.approx(ccw.centroid[0], abs=1e-8)


def test_rectangle_polygon_equals_plate():
    plate = Plate((0.4, 0.2), 0.9, 0.35, 0.7, areal_density=3.0)
    poly = Polygon(plate.corners, areal_density=3.0)
    assert poly.mass == pytest.approx(plate.mass)
    assert poly.centroid == pytest.approx(plate.centroid)
    assert poly.inertia == pytest.approx(plate.inertia, rel=1e-12)


# --------------------------------------------------------------------------- composites and holes


def test_disk_minus_disk_is_the_annulus():
    rho = 5.0
    annulus = Disk((1, 1), 0.5, areal_density=rho) - Disk((1, 1), 0.2, areal_density=rho)
    ring = Ring((1, 1), 0.5, 0.2, areal_density=rho)
    assert isinstance(annulus, Composite)
    assert annulus.mass == pytest.approx(ring.mass, rel=1e-14)
    assert annulus.centroid == pytest.approx(ring.centroid)
    assert annulus.inertia == pytest.approx(ring.inertia, rel=1e-13)
    assert annulus.holes == (Disk((1, 1), 0.2, areal_density=rho),)


def test_plate_with_offset_hole_against_grid():
    rho = 3.0
    plate = Plate((0, 0), 1.0, 0.6, areal_density=rho)
    hole = Disk((0.25, 0.1), 0.15, areal_density=rho)
    body = plate - hole
    inside = lambda X, Y: (np.abs(X) <= 0.5) & (np.abs(Y) <= 0.3) & ((X - 0.25) ** 2 + (Y - 0.1) ** 2 > 0.0225)  # noqa: E731
    m, c, i = grid_properties(inside, (-0.5, 0.5, -0.3, 0.3), rho)
    assert_props(body, m, c, i, rtol=2e-3, atol_c=5e-4)
    # the hole moves the centre of mass away from it
    assert body.centroid[0] < 0 and body.centroid[1] < 0


def test_composite_against_monte_carlo():
    # a bar with a boss (disk) at one end and a hole at the other, sampled uniformly
    rho = 2.0
    bar = Bar((0, 0), (1, 0), 0.2, areal_density=rho)
    boss = Disk((1, 0), 0.15, areal_density=rho)
    hole = Disk((0, 0), 0.05, areal_density=rho)
    body = bar + boss - hole
    rng = np.random.default_rng(2024)
    n = 2_000_000
    X, Y = rng.uniform(-0.2, 1.2, n), rng.uniform(-0.2, 0.2, n)
    in_bar = (X >= 0) & (X <= 1) & (np.abs(Y) <= 0.1)
    # the boss overlaps the bar: count the overlap twice, as adding the two parts does
    w = in_bar.astype(float) + ((X - 1) ** 2 + Y**2 <= 0.15**2) - (X**2 + Y**2 <= 0.05**2)
    dA = 1.4 * 0.4 / n
    m = rho * w.sum() * dA
    cx, cy = (w * X).sum() / w.sum(), (w * Y).sum() / w.sum()
    i = rho * dA * (w * ((X - cx) ** 2 + (Y - cy) ** 2)).sum()
    assert_props(body, m, (cx, cy), i, rtol=3e-3, atol_c=2e-3)


def test_parallel_axis_identities():
    a = Bar((0, 0), (2, 1), 0.3, areal_density=4.0)
    b = Disk((2, 1), 0.4, areal_density=4.0)
    c = a + b
    for p in [(0, 0), (1.5, -2.0), c.centroid]:
        # I about P of a sum is the sum of the parts' I about P
        assert c.inertia_about(p) == pytest.approx(a.inertia_about(p) + b.inertia_about(p), rel=1e-13)
        # and I_P = I_G + m d^2
        d2 = (c.centroid[0] - p[0]) ** 2 + (c.centroid[1] - p[1]) ** 2
        assert c.inertia_about(p) == pytest.approx(c.inertia + c.mass * d2, rel=1e-13)
    assert c.inertia_about(c.centroid) == pytest.approx(c.inertia)
    assert c.mass == pytest.approx(a.mass + b.mass)
    # the centroid is the mass-weighted mean
    assert c.centroid[0] == pytest.approx((a.mass * a.centroid[0] + b.mass * b.centroid[0]) / c.mass)
    assert c.radius_of_gyration == pytest.approx(math.sqrt(c.inertia / c.mass))


def test_composites_flatten_and_nested_holes_subtract_each_part():
    a = Plate((0, 0), 2, 2, areal_density=1.0)
    h1, h2 = Disk((0.5, 0), 0.2, areal_density=1.0), Disk((-0.5, 0), 0.3, areal_density=1.0)
    one = a - h1 - h2
    two = a - (h1 + h2)
    assert len(one.parts) == len(two.parts) == 3
    assert one.mass == pytest.approx(two.mass) and one.inertia == pytest.approx(two.inertia)
    assert one.mass == pytest.approx(4 - math.pi * (0.04 + 0.09))
    assert -(-h1) == h1 and isinstance(-h1, Hole) and (-h1).mass == -h1.mass


def test_shapes_are_frozen():
    bar = Bar((0, 0), (1, 0), 0.1, mass=1.0)
    with pytest.raises(dataclasses.FrozenInstanceError):
        bar.width = 0.2
    assert hash(bar) == hash(Bar((0, 0), (1, 0), 0.1, mass=1.0))


def test_body_fields():
    body = Plate((0.1, 0.2), 1, 2, mass=3.0)
    assert body.body_fields() == {"mass": 3.0, "inertia": pytest.approx(3.0 * 5 / 12), "cg": [0.1, 0.2]}


# --------------------------------------------------------------------------- the seeds' four-bar


@pytest.fixture(scope="module")
def term_example_1():
    mech = load_mechanism("examples/four_bar.yaml")
    at = {j.name: j.at for j in mech.joints}
    pts = {p.name: p for p in mech.points}
    return at, pts


def test_term_example_1_link_masses_and_inertias(term_example_1):
    # all links cut from one plate of areal density 10.555 kg/m^2; crank and rocker are bars
    # 0.75 in wide between their pins; the coupler an 8 x 6 in rectangle, A and B at two corners,
    # centre at C.
    at, _ = term_example_1
    rho = 10.555
    crank = Bar(at["O2"], at["A"], 0.75 * IN, areal_density=rho)
    rocker = Bar(at["O4"], at["B"], 0.75 * IN, areal_density=rho)
    assert crank.length == pytest.approx(3 * IN)
    assert rocker.length == pytest.approx(7 * IN)
    # hand values: m = rho * L * w, I_G = m (L^2 + w^2) / 12
    assert crank.mass == pytest.approx(0.01532174, rel=1e-6)  # kg
    assert crank.inertia == pytest.approx(7.877090e-6, rel=1e-6)  # kg m^2
    assert rocker.mass == pytest.approx(0.03575073, rel=1e-6)
    assert rocker.inertia == pytest.approx(9.526302e-5, rel=1e-6)
    assert crank.centroid == pytest.approx(((at["O2"][0] + at["A"][0]) / 2, (at["O2"][1] + at["A"][1]) / 2))


def test_term_example_1_coupler(term_example_1):
    at, pts = term_example_1
    A, B = np.array(at["A"]), np.array(at["B"])
    C = pts["C"].at  # the coupler point C, in the sketch
    assert C == pytest.approx((2.53918716573283 * IN, 6.49965319600329 * IN))
    angle = math.atan2(*(B - A)[::-1])
    coupler = Plate(C, 8 * IN, 6 * IN, angle, areal_density=10.555)
    corners = np.array(coupler.corners)
    # A and B are two (adjacent) corners of the rectangle
    assert min(np.linalg.norm(corners - A, axis=1)) < 1e-12
    assert min(np.linalg.norm(corners - B, axis=1)) < 1e-12
    assert coupler.mass == pytest.approx(0.3268639, rel=1e-6)  # 48 in^2 * 10.555 kg/m^2
    assert coupler.inertia == pytest.approx(1.757329e-3, rel=1e-6)  # m (8^2 + 6^2) in^2 / 12
    assert coupler.inertia_about(tuple(A)) == pytest.approx(coupler.inertia + coupler.mass * (5 * IN) ** 2)
    # the same from the file form, in inches, against a grid over the rotated rectangle
    spec = shape_from_spec(
        {
            "shape": "rectangle",
            "centre": [2.53918716573283, 6.49965319600329],
            "width": 8,
            "height": 6,
            "angle": f"{math.degrees(angle)!r} deg",
            "areal_density": "10.555 kg/m^2",
        },
        {"length": "in"},
    )
    assert spec.mass == pytest.approx(coupler.mass) and spec.inertia == pytest.approx(coupler.inertia)
    m, c, i = grid_properties(
        in_rotated_rect(C, 8 * IN, 6 * IN, angle), (C[0] - 0.13, C[0] + 0.13, C[1] - 0.13, C[1] + 0.13), 10.555
    )
    assert_props(coupler, m, c, i, rtol=4e-3, atol_c=5e-4)


# --------------------------------------------------------------------------- validation


@pytest.mark.parametrize(
    "make, shape, field",
    [
        (lambda: Bar((0, 0), (1, 0), -0.1, mass=1), "bar", "width"),
        (lambda: Bar((0, 0), (0, 0), 0.1, mass=1), "bar", "end"),
        (lambda: Bar((0, 0), (1, 0), 0.1), "bar", "mass"),
        (lambda: Bar((0, 0), (1, 0), 0.1, mass=1, areal_density=2), "bar", "areal_density"),
        (lambda: Bar((0, 0), (1, 0), 0.1, density=7850), "bar", "thickness"),
        (lambda: Bar((0, 0), (1, 0), 0.1, thickness=0.01), "bar", "thickness"),
        (lambda: Plate((0, 0), 1, 0, mass=1), "plate", "height"),
        (lambda: Plate((0, 0), 1, 1, mass=-1), "plate", "mass"),
        (lambda: Plate((0, float("nan")), 1, 1, mass=1), "plate", "centre"),
        (lambda: Disk((0, 0), -1, mass=1), "disk", "radius"),
        (lambda: Ring((0, 0), 0.2, 0.3, mass=1), "ring", "inner_radius"),
        (lambda: Rod((0, 0), (1, 0)), "rod", "mass"),
        (lambda: Rod((0, 0), (1, 0), mass=1, linear_density=1), "rod", "linear_density"),
        (lambda: Polygon([(0, 0), (1, 0)], mass=1), "polygon", "vertices"),
        (lambda: Polygon([(0, 0), (1, 1), (2, 2)], mass=1), "polygon", "vertices"),
        (lambda: Polygon([(0, 0), (1, 1), (1, 0), (0, 1)], mass=1), "polygon", "vertices"),  # a bow tie
        (lambda: cylinder((0, 0), 0.1, density=7850), "cylinder", "length"),
        (lambda: PointMass((0, 0), 0), "point_mass", "mass"),
        (lambda: Plate((0, 0), 1, 1, areal_density=1) - Disk((0, 0), 1, areal_density=1), "composite", "holes"),
        (lambda: Composite(()), "composite", "parts"),
    ],
)
def test_bad_fields_raise_naming_shape_and_field(make, shape, field):
    with pytest.raises(ShapeError) as info:
        make()
    assert isinstance(info.value, ValueError)
    assert (info.value.shape, info.value.field) == (shape, field)
    assert str(info.value).startswith(f"{shape}.{field}: ")


def test_hole_larger_than_plate_message():
    with pytest.raises(ValueError, match=r"leaving a mass of -\d"):
        Disk((0, 0), 0.1, areal_density=1) - Disk((0, 0), 0.2, areal_density=1)


def test_radius_of_gyration_of_a_hole_is_refused():
    with pytest.raises(ShapeError, match="positive mass"):
        Hole(Disk((0, 0), 1, mass=1)).radius_of_gyration


# --------------------------------------------------------------------------- from plain data


def test_spec_bar_with_units_matches_the_class():
    s = shape_from_spec(
        {"shape": "bar", "from": [0, 0], "to": [3, 0], "width": "0.75 in", "areal_density": "10.555 kg/m^2"},
        {"length": "in"},
    )
    assert s == Bar((0, 0), (3 * IN, 0), 0.75 * IN, areal_density=10.555)


@pytest.mark.parametrize(
    "value, units, expected",
    [
        ("1.0555 g/cm^2", {}, 10.555),
        ("10.555 kg/m**2", {}, 10.555),
        (10.555, {}, 10.555),
        ("2 lb/ft^2", {}, 2 * 0.45359237 / 0.3048**2),
        (3.0, {"areal_density": "g/cm^2"}, 30.0),
    ],
)
def test_spec_areal_density_units(value, units, expected):
    s = shape_from_spec({"shape": "disk", "centre": [0, 0], "radius": 1, "areal_density": value}, units)
    assert s.areal_density == pytest.approx(expected, rel=1e-12)


def test_spec_all_kinds():
    u = {"length": "mm", "mass": "g"}
    rod = shape_from_spec({"shape": "rod", "from": [0, 0], "to": [1000, 0], "mass": 2000}, u)
    assert rod.inertia == pytest.approx(1 / 6)
    rod2 = shape_from_spec({"shape": "rod", "from": [0, 0], "to": ["1 m", 0], "linear_density": "2 kg/m"}, u)
    assert rod2.mass == pytest.approx(2.0)
    plate = shape_from_spec(
        {
            "shape": "plate",
            "center": [0, 0],
            "width": 100,
            "height": 50,
            "angle": "30 deg",
            "density": "2.7 g/cm^3",
            "thickness": 5,
        },
        u,
    )
    assert plate.mass == pytest.approx(2700 * 0.1 * 0.05 * 0.005) and plate.angle == pytest.approx(math.pi / 6)
    cyl = shape_from_spec(
        {"shape": "cylinder", "centre": [0, 0], "radius": 50, "length": 200, "density": "7850 kg/m^3"}, u
    )
    assert cyl.mass == pytest.approx(7850 * math.pi * 0.05**2 * 0.2)
    ring = shape_from_spec(
        {"shape": "annulus", "centre": [0, 0], "outer_radius": 50, "inner_radius": 20, "mass": 500}, u
    )
    assert ring == Ring((0, 0), 0.05, 0.02, mass=0.5)
    tri = shape_from_spec({"shape": "triangle", "vertices": [[0, 0], [1000, 0], [0, 1000]], "areal_density": 1}, u)
    assert tri.inertia == pytest.approx(1 / 18)
    pm = shape_from_spec({"shape": "point_mass", "at": [10, 0], "mass": 100}, u)
    assert pm == PointMass((0.01, 0.0), 0.1)


def test_spec_composite_inherits_material_and_subtracts_holes():
    data = {
        "shape": "composite",
        "areal_density": "10 kg/m^2",
        "parts": [{"shape": "disk", "centre": [0, 0], "radius": 0.5}],
        "holes": [{"shape": "disk", "centre": [0, 0], "radius": 0.2}],
    }
    s = shape_from_spec(data, {})
    ring = Ring((0, 0), 0.5, 0.2, areal_density=10.0)
    assert s.mass == pytest.approx(ring.mass) and s.inertia == pytest.approx(ring.inertia)
    # a part's own material wins over the composite's
    data["parts"].append({"shape": "point_mass", "at": [1, 0], "mass": 1})
    data["parts"].append({"shape": "disk", "centre": [2, 0], "radius": 0.1, "mass": 3})
    s = shape_from_spec(data, {})
    assert s.mass == pytest.approx(ring.mass + 4.0)


def test_spec_errors_list_every_bad_field_with_its_path():
    data = {
        "shape": "composite",
        "parts": [
            {"shape": "bar", "from": [0, 0], "to": [3, 0], "width": "0.75 in", "areal_density": 1},
            {"shape": "bar", "from": [0, 0], "to": [3, 0], "width": "-0.75 in", "areal_density": 1},
            {"shape": "plate", "centre": [0, 0], "width": "2 kg", "height": 1, "mass": 1, "colour": "red"},
        ],
        "holes": [
            {"shape": "hexagon"},
            {"radius": 1},
            {"shape": "disk", "centre": [0, 0], "radius": 1, "areal_density": "3 kg/m^3"},
        ],
    }
    with pytest.raises(ModelError) as info:
        shape_from_spec(data, {"length": "in"}, path=("bodies", "coupler", "shape"))
    locs = [p.location for p in info.value.problems]
    pre = ("bodies", "coupler", "shape")
    assert locs == [
        (*pre, "parts", 1, "width"),
        (*pre, "parts", 2, "colour"),
        (*pre, "parts", 2, "width"),
        (*pre, "holes", 0, "shape"),
        (*pre, "holes", 1, "shape"),
        (*pre, "holes", 2, "areal_density"),
    ]
    msgs = [p.message for p in info.value.problems]
    assert "must be positive" in msgs[0] and "colour" in msgs[1] and "length" in msgs[2]
    assert "hexagon" in msgs[3] and "areal density" in msgs[5]
    assert "bodies.coupler.shape.parts.1.width" in str(info.value)


def test_spec_hole_larger_than_plate_is_located_at_the_holes():
    with pytest.raises(ModelError) as info:
        shape_from_spec(
            {
                "shape": "composite",
                "areal_density": 1,
                "parts": [{"shape": "disk", "centre": [0, 0], "radius": 1}],
                "holes": [{"shape": "disk", "centre": [0, 0], "radius": 2}],
            },
            {},
        )
    (p,) = info.value.problems
    assert p.location == ("holes",)
    assert "leaving a mass of -" in p.message


def test_spec_missing_fields_and_material():
    with pytest.raises(ModelError) as info:
        shape_from_spec({"shape": "ring", "centre": [0, 0], "outer_radius": 1}, {})
    assert [p.location for p in info.value.problems] == [("inner_radius",)]
    with pytest.raises(ModelError) as info:
        shape_from_spec({"shape": "disk", "centre": [0, 0], "radius": 1}, {})
    assert [p.location for p in info.value.problems] == [("mass",)]
    assert "areal_density" in info.value.problems[0].message
    with pytest.raises(ModelError) as info:
        shape_from_spec({"shape": "triangle", "vertices": [[0, 0], [1, 0], [0, 1], [1, 1]], "mass": 1}, {})
    assert [p.location for p in info.value.problems] == [("vertices",)]
    with pytest.raises(ModelError) as info:
        shape_from_spec({"shape": "disk", "centre": [0], "radius": 1, "mass": 1}, {})
    assert [p.location for p in info.value.problems] == [("centre",)]


# --------------------------------------------------------------------------- properties

coord = st.floats(-5, 5, allow_nan=False)
size = st.floats(0.05, 3, allow_nan=False)
rho_s = st.floats(0.1, 100, allow_nan=False)
point = st.tuples(coord, coord)


@st.composite
def shapes(draw):
    kind = draw(st.sampled_from(["rod", "bar", "plate", "disk", "ring", "triangle", "point"]))
    rho = draw(rho_s)
    if kind == "rod":
        a = draw(point)
        return Rod(a, (a[0] + draw(size), a[1] + draw(coord)), linear_density=rho)
    if kind == "bar":
        a = draw(point)
        return Bar(a, (a[0] + draw(coord), a[1] + draw(size)), draw(size), areal_density=rho)
    if kind == "plate":
        return Plate(draw(point), draw(size), draw(size), draw(st.floats(-4, 4)), areal_density=rho)
    if kind == "disk":
        return Disk(draw(point), draw(size), areal_density=rho)
    if kind == "ring":
        ro = draw(size)
        return Ring(draw(point), ro, ro * draw(st.floats(0, 0.95)), areal_density=rho)
    if kind == "triangle":
        a = draw(point)
        return triangle(a, (a[0] + draw(size), a[1]), (a[0] + draw(coord), a[1] + draw(size)), areal_density=rho)
    return PointMass(draw(point), rho)


@given(parts=st.lists(shapes(), min_size=1, max_size=5), p=point)
def test_mass_is_additive_and_inertia_is_least_about_the_centroid(parts, p):
    total = parts[0]
    for s in parts[1:]:
        total = total + s
    assert total.mass == pytest.approx(math.fsum(s.mass for s in parts), rel=1e-12)
    assert total.inertia_about(p) >= total.inertia * (1 - 1e-12)
    assert total.inertia_about(p) == pytest.approx(math.fsum(s.inertia_about(p) for s in parts), rel=1e-9)
    for s in parts:
        assert s.inertia_about(p) >= s.inertia >= 0


@given(s=shapes(), dx=coord, dy=coord)
def test_hole_undoes_its_part(s, dx, dy):
    base = Disk((dx, dy), 0.3, areal_density=1.0)
    both = base + s - s
    assert both.mass == pytest.approx(base.mass, rel=1e-9)
    assert both.centroid == pytest.approx(base.centroid, abs=1e-7)
    assert both.inertia == pytest.approx(base.inertia, rel=1e-6, abs=1e-9)


@given(
    vs=st.lists(
        st.tuples(st.floats(0.2, 3), st.floats(0, 2 * math.pi)),
        min_size=3,
        max_size=9,
        unique_by=lambda t: round(t[1], 2),
    )
)
def test_star_polygon_equals_its_triangle_fan(vs):
    # a polygon star-shaped about the origin: vertices by increasing polar angle, fanned from (0, 0)
    vs = sorted(vs, key=lambda t: t[1])
    angles = [t[1] for t in vs]
    gaps = np.diff(angles + [angles[0] + 2 * math.pi])
    assume(max(gaps) < math.pi * 0.95 and min(gaps) >= 1e-2)  # the origin strictly inside, vertices distinct
    pts = [(r * math.cos(a), r * math.sin(a)) for r, a in vs]
    poly = Polygon(pts, areal_density=1.3)
    fan = [triangle((0, 0), pts[k], pts[(k + 1) % len(pts)], areal_density=1.3) for k in range(len(pts))]
    m = math.fsum(t.mass for t in fan)
    g = (math.fsum(t.mass * t.centroid[0] for t in fan) / m, math.fsum(t.mass * t.centroid[1] for t in fan) / m)
    i = math.fsum(t.inertia + t.mass * ((t.centroid[0] - g[0]) ** 2 + (t.centroid[1] - g[1]) ** 2) for t in fan)
    assert poly.mass == pytest.approx(m, rel=1e-10)
    assert poly.centroid == pytest.approx(g, abs=1e-10)
    assert poly.inertia == pytest.approx(i, rel=1e-9)
    for t in fan:  # each triangle also matches the classical formula
        ref = triangle_reference(*t.vertices, 1.3)
        assert t.inertia == pytest.approx(ref[2], rel=1e-9)
