"""kinematics.geometry: circle–circle, circle–line and the rotation, against independent computations."""

import math

import numba
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from kinematica.kinematics import geometry as g

coord = st.floats(-10, 10, allow_nan=False)
radius = st.floats(0.1, 10, allow_nan=False)


def newton_circle_circle(A, r1, B, r2, start, iters=60):
    """|P - A| = r1, |P - B| = r2 by Newton's method from ``start`` (independent of the closed form)."""
    P = np.array(start, dtype=float)
    for _ in range(iters):
        F = np.array([np.sum((P - A) ** 2) - r1 * r1, np.sum((P - B) ** 2) - r2 * r2])
        J = 2 * np.array([P - A, P - B])
        P = P - np.linalg.solve(J, F)
    return P


def _meeting(ax, ay, bx, by, r1, r2):
    d = math.hypot(bx - ax, by - ay)
    # well inside the meeting range, so Newton from the side converges to that side's root
    return d > 0.05 and abs(r1 - r2) + 1e-3 * d < d < r1 + r2 - 1e-3 * d


@settings(max_examples=200, deadline=None)
@given(coord, coord, coord, coord, radius, radius, st.sampled_from([1.0, -1.0]))
def test_circle_circle_on_both_circles_and_side(ax, ay, bx, by, r1, r2, sign):
    if not _meeting(ax, ay, bx, by, r1, r2):
        return
    A, B = np.array([ax, ay]), np.array([bx, by])
    P, m = g.circle_circle(A, r1, B, r2, sign)
    assert np.linalg.norm(P - A) == pytest.approx(r1, rel=1e-9, abs=1e-9)
    assert np.linalg.norm(P - B) == pytest.approx(r2, rel=1e-9, abs=1e-9)
    d, e = B - A, P - A
    cross = d[0] * e[1] - d[1] * e[0]
    assert np.sign(cross) == sign  # +1: left of A->B
    # the measure is |sin| of the angle between the radii at P (law of cosines, independently)
    cosmu = (r1 * r1 + r2 * r2 - d @ d) / (2 * r1 * r2)
    assert m == pytest.approx(math.sqrt(max(0.0, 1 - cosmu * cosmu)), abs=1e-7)
    # Newton from a start on the same side
    mid = A + 0.5 * d
    start = mid + sign * np.array([-d[1], d[0]]) / np.linalg.norm(d) * max(r1, r2)
    assert np.allclose(newton_circle_circle(A, r1, B, r2, start), P, atol=1e-8)


def test_circle_circle_batch_shapes_and_nan():
    rng = np.random.default_rng(1)
    A = rng.normal(size=(4, 3, 2))
    B = A + rng.normal(size=(4, 3, 2))
    d = np.linalg.norm(B - A, axis=-1)
    r1 = 0.7 * d + 0.1
    r2 = np.full((3,), 0.6) * d  # broadcasting radii of another shape
    sign = np.where(rng.random((4, 1)) > 0.5, 1.0, -1.0)
    P, m = g.circle_circle(A, r1, B, r2, sign)
    assert P.shape == (4, 3, 2) and m.shape == (4, 3)
    ok = np.isfinite(m)
    assert np.allclose(np.linalg.norm(P - A, axis=-1)[ok], r1[ok])
    assert np.allclose(np.linalg.norm(P - B, axis=-1)[ok], r2[ok])
    # circles that do not meet: NaN in every output, no warning, no exception
    P, m = g.circle_circle([0, 0], 1.0, [5, 0], 1.0)
    assert np.all(np.isnan(P)) and np.isnan(m)
    P, m = g.circle_circle([0, 0], 1.0, [0, 0], 1.0)  # concentric
    assert np.all(np.isnan(P))


def test_tangent_round_off_is_a_point_not_a_gap():
    # r1 + r2 == |AB| up to round-off: h² slightly negative is taken as 0
    A, B = np.array([0.1, 0.0]), np.array([0.1 + 0.3, 0.0])
    P, m = g.circle_circle(A, 0.1, B, 0.2)
    assert np.allclose(P, [0.2, 0.0], atol=1e-7) and m == pytest.approx(0.0, abs=1e-6)
    # clearly apart: NaN
    P, _ = g.circle_circle(A, 0.1, B, 0.2 * (1 - 1e-6))
    assert np.all(np.isnan(P))


@settings(max_examples=200, deadline=None)
@given(coord, coord, radius, coord, coord, st.floats(0, 2 * math.pi), st.sampled_from([1.0, -1.0]))
def test_circle_line(cx, cy, r, lx, ly, ang, sign):
    u = np.array([math.cos(ang), math.sin(ang)])
    C, L0 = np.array([cx, cy]), np.array([lx, ly])
    w = L0 - C
    dist = abs(w[0] * u[1] - w[1] * u[0])  # distance of C from the line
    P, s, m = g.circle_line(C, r, L0, u, sign)
    if dist > r * (1 + 1e-6):
        assert np.all(np.isnan(P)) and np.isnan(s)
    if dist > r * (1 - 1e-6):  # missing or (nearly) tangent
        return
    assert np.linalg.norm(P - C) == pytest.approx(r, rel=1e-9, abs=1e-9)
    assert np.allclose(L0 + s * u, P)
    # the other branch is on the other side of the foot of the perpendicular
    foot = -(w @ u)
    assert np.sign(s - foot) == sign
    assert m == pytest.approx(math.sqrt(max(0.0, 1 - (dist / r) ** 2)), abs=1e-6)


def test_numba_twins_match_numpy():
    rng = np.random.default_rng(2)
    A, B = rng.normal(size=(50, 2)), rng.normal(size=(50, 2))
    r1, r2 = rng.uniform(0.3, 1.5, 50), rng.uniform(0.3, 1.5, 50)
    P, m = g.circle_circle(A, r1, B, r2, -1.0)

    @numba.njit
    def run(A, r1, B, r2):
        out = np.empty((A.shape[0], 3))
        for i in range(A.shape[0]):
            out[i, 0], out[i, 1], out[i, 2] = g.circle_circle_nb(A[i, 0], A[i, 1], r1[i], B[i, 0], B[i, 1], r2[i], -1.0)
        return out

    o = run(A, r1, B, r2)
    assert np.array_equal(np.isnan(o[:, 0]), np.isnan(P[:, 0]))
    ok = ~np.isnan(o[:, 0])
    assert ok.sum() > 10
    assert np.allclose(o[ok, :2], P[ok], rtol=0, atol=1e-14) and np.allclose(o[ok, 2], m[ok], atol=1e-14)
    px, py, s, mm = g.circle_line_nb(0.0, 0.0, 1.0, -5.0, 0.5, 1.0, 0.0, 1.0)
    assert (px, py) == pytest.approx((math.sqrt(0.75), 0.5)) and s == pytest.approx(5 + math.sqrt(0.75))
    assert g.rotate_nb(0.0, 1.0, 1.0, 0.0) == (0.0, 1.0)


@settings(max_examples=100, deadline=None)
@given(st.floats(-20, 20), coord, coord)
def test_rotation_and_derivative(phi, x, y):
    R = g.rotation(phi)
    assert np.allclose(R @ R.T, np.eye(2)) and np.linalg.det(R) == pytest.approx(1.0)
    assert np.allclose(g.rotate(phi, [x, y]), R @ [x, y])
    h = 1e-6
    fd = (g.rotation(phi + h) - g.rotation(phi - h)) / (2 * h)
    assert np.allclose(g.rotation_derivative(phi), fd, atol=1e-8)
    assert np.allclose(g.rotation_derivative(phi), R @ [[0, -1], [1, 0]])


def test_rotation_batch_shape():
    phi = np.linspace(0, 3, 12).reshape(3, 4)
    assert g.rotation(phi).shape == (3, 4, 2, 2) and g.rotation_derivative(phi).shape == (3, 4, 2, 2)
    v = g.rotate(phi[..., None], np.array([[1.0, 0.0], [0.0, 1.0]]))
    assert v.shape == (3, 4, 2, 2)
    assert np.allclose(v[..., 0, :], np.stack((np.cos(phi), np.sin(phi)), -1))
