"""Motion laws and programs: exact derivatives (sympy), finite differences, peak coefficients, continuity."""

import math

import numpy as np
import pytest
import sympy as sp

from kinematica.cams import CamError, SegmentDef, motion_program
from kinematica.cams.laws import LAWS, polynomial_from_conditions

u = sp.Symbol("u")
A = sp.Symbol("A")
pi = sp.pi


def _from_accel(pieces):
    """Independent displacement pieces from acceleration shapes (sympy), scaled to a unit rise."""
    out, v0, s0 = [], 0, 0
    for lo, hi, a in pieces:
        v = sp.integrate(a, (u, lo, u)) + v0
        s = sp.integrate(v, (u, lo, u)) + s0
        out.append((lo, hi, s))
        v0, s0 = v.subs(u, hi), s.subs(u, hi)
    k = sp.solve(sp.Eq(s0, 1), A)[0]
    return [(lo, hi, sp.simplify(s.subs(A, k))) for lo, hi, s in out]


R = sp.Rational
SYMPY_LAWS = {
    "dwell": [(0, 1, sp.Integer(0))],
    "uniform_velocity": [(0, 1, u)],
    "parabolic": [(0, R(1, 2), 2 * u**2), (R(1, 2), 1, 1 - 2 * (1 - u) ** 2)],
    "simple_harmonic": [(0, 1, (1 - sp.cos(pi * u)) / 2)],
    "cycloidal": [(0, 1, u - sp.sin(2 * pi * u) / (2 * pi))],
    "polynomial_345": [(0, 1, 10 * u**3 - 15 * u**4 + 6 * u**5)],
    "polynomial_4567": [(0, 1, 35 * u**4 - 84 * u**5 + 70 * u**6 - 20 * u**7)],
    "modified_trapezoid": _from_accel(
        [
            (0, R(1, 8), A * sp.sin(4 * pi * u)),
            (R(1, 8), R(3, 8), A),
            (R(3, 8), R(5, 8), A * sp.cos(4 * pi * (u - R(3, 8)))),
            (R(5, 8), R(7, 8), -A),
            (R(7, 8), 1, -A * sp.sin(4 * pi * (1 - u))),
        ]
    ),
    "modified_sine": _from_accel(
        [
            (0, R(1, 8), A * sp.sin(4 * pi * u)),
            (R(1, 8), R(7, 8), A * sp.cos(R(4, 3) * pi * (u - R(1, 8)))),
            (R(7, 8), 1, -A * sp.sin(4 * pi * (1 - u))),
        ]
    ),
}

#: textbook peak coefficients (Norton, Design of Machinery, table 8-3), unit rise over unit duration
PEAKS = {
    "dwell": (0, 0, 0),
    "uniform_velocity": (1, 0, 0),
    "parabolic": (2, 4, 0),
    "simple_harmonic": (math.pi / 2, math.pi**2 / 2, math.pi**3 / 2),
    "cycloidal": (2, 2 * math.pi, 4 * math.pi**2),
    "polynomial_345": (1.875, 10 / math.sqrt(3), 60),
    "polynomial_4567": (2.1875, 7.5132, 52.5),
    "modified_trapezoid": (2.0, 4.8881, 61.426),
    "modified_sine": (1.7596, 5.5280, 69.466),
}


def test_every_law_is_checked():
    assert set(SYMPY_LAWS) == set(LAWS) == set(PEAKS)


@pytest.mark.parametrize("name", sorted(LAWS))
def test_law_matches_sympy_derivatives(name):
    law = LAWS[name]
    for lo, hi, s in SYMPY_LAWS[name]:
        xs = np.linspace(float(lo), float(hi), 9)[1:-1]
        got = law.evaluate(xs, 3)
        for n in range(4):
            f = sp.lambdify(u, sp.diff(s, u, n), "numpy")
            want = np.broadcast_to(np.asarray(f(xs), float), xs.shape)
            np.testing.assert_allclose(got[n], want, rtol=1e-11, atol=1e-9)
    y = law.evaluate([0.0, 1.0], 0)[0]
    assert y[0] == pytest.approx(0, abs=1e-14) and y[1] == pytest.approx(0 if name == "dwell" else 1, abs=1e-13)


@pytest.mark.parametrize("name", sorted(LAWS))
def test_law_derivatives_match_finite_differences(name):
    law = LAWS[name]
    h = 1e-6
    # avoid the breaks of piecewise laws
    xs = np.array([0.0625, 0.2, 0.31, 0.45, 0.55, 0.69, 0.8, 0.93])
    y0 = law.evaluate(xs, 4)
    yp, ym = law.evaluate(xs + h, 3), law.evaluate(xs - h, 3)
    for n in range(3):
        fd = (yp[n] - ym[n]) / (2 * h)
        np.testing.assert_allclose(fd, y0[n + 1], rtol=1e-6, atol=1e-6 * (1 + np.max(np.abs(y0[n + 1]))))


@pytest.mark.parametrize("name", sorted(LAWS))
def test_peak_coefficients(name):
    p = LAWS[name].peaks
    cv, ca, cj = PEAKS[name]
    assert p["velocity"] == pytest.approx(cv, rel=1e-4, abs=1e-12)
    assert p["acceleration"] == pytest.approx(ca, rel=1e-4, abs=1e-12)
    assert p["jerk"] == pytest.approx(cj, rel=1e-4, abs=1e-12)


@pytest.mark.parametrize("law, v, a, j", [("cycloidal", 8.0, 100.53, 2527.0), ("polynomial_345", 7.5, 92.38, 3840.0)])
def test_one_inch_rise_over_90_degrees_at_2pi(law, v, a, j):
    inch = 0.0254
    prog = motion_program(
        [
            SegmentDef(law, math.pi / 2, inch, "rise"),
            SegmentDef("dwell", math.pi / 2, name="top"),
            SegmentDef(law, math.pi / 2, -inch, "fall"),
            SegmentDef("dwell", math.pi / 2, name="low"),
        ]
    )
    pk = prog.peaks(2 * math.pi)
    assert pk["velocity"]["value"] / inch == pytest.approx(v, rel=1e-4)
    assert pk["acceleration"]["value"] / inch == pytest.approx(a, rel=1e-4)
    assert pk["jerk"]["value"] / inch == pytest.approx(j, rel=2e-4)
    # per second = per radian times omega**k
    th = np.linspace(0, 2 * np.pi, 50)
    per_s, per_rad = prog.svaj(th, 2 * math.pi), prog.svaj(th)
    for k, n in enumerate("SVAJ"):
        np.testing.assert_allclose(per_s[n], per_rad[n] * (2 * math.pi) ** k)


def test_program_finite_differences_across_the_revolution():
    prog = motion_program(
        [
            SegmentDef("modified_sine", 1.0, 0.02, "up"),
            SegmentDef("dwell", 2.0, name="hold"),
            SegmentDef("polynomial_4567", 2 * math.pi - 3.0, -0.02, "down"),
        ]
    )
    th = np.array([0.3, 0.7, 1.5, 2.5, 3.3, 4.0, 5.5])
    h = 1e-6
    y, yp, ym = prog.evaluate(th), prog.evaluate(th + h), prog.evaluate(th - h)
    for n in range(3):
        np.testing.assert_allclose((yp[n] - ym[n]) / (2 * h), y[n + 1], rtol=1e-6, atol=1e-9)


def test_continuity_report_and_acceleration_jump_warning():
    prog = motion_program(
        [
            SegmentDef("cycloidal", math.pi / 2, 0.01, "rise"),
            SegmentDef("dwell", math.pi / 2, name="top"),
            SegmentDef("simple_harmonic", math.pi / 2, -0.01, "fall"),
            SegmentDef("dwell", math.pi / 2, name="bottom"),
        ]
    )
    js = prog.continuity()
    assert len(js) == 4
    by = {(j.before, j.after): j for j in js}
    assert by[("bottom", "rise")].discontinuous == ("J",)
    assert by[("top", "fall")].discontinuous == ("A", "J") or "A" in by[("top", "fall")].discontinuous
    shm_a = 0.01 * (math.pi**2 / 2) / (math.pi / 2) ** 2
    assert by[("top", "fall")].jumps["A"] == pytest.approx(-shm_a)
    assert any("'top' → 'fall'" in w and "acceleration jumps" in w for w in prog.warnings)
    assert any("'fall' → 'bottom'" in w for w in prog.warnings)
    assert not any("'rise'" in w for w in prog.warnings)


def test_segments_must_cover_360_degrees():
    with pytest.raises(CamError, match=r"cover 350°.*short of 360° by 10°.*'fall'"):
        motion_program(
            [
                SegmentDef("cycloidal", math.radians(90), 0.01, "rise"),
                SegmentDef("dwell", math.radians(170), name="dwell"),
                SegmentDef("cycloidal", math.radians(90), -0.01, "fall"),
            ]
        )
    with pytest.raises(CamError, match=r"segment 3 \('fall'\) runs past 360°"):
        motion_program(
            [
                SegmentDef("cycloidal", math.radians(90), 0.01, "rise"),
                SegmentDef("dwell", math.radians(190), name="dwell"),
                SegmentDef("cycloidal", math.radians(90), -0.01, "fall"),
            ]
        )
    with pytest.raises(CamError, match="does not return to its start.*'fall'"):
        motion_program(
            [SegmentDef("cycloidal", math.pi, 0.01, "rise"), SegmentDef("cycloidal", math.pi, -0.005, "fall")]
        )
    with pytest.raises(CamError, match="unknown motion law 'cycloid'"):
        motion_program([SegmentDef("cycloid", 2 * math.pi, 0.0, "x")])


def test_polynomial_segment_meets_its_boundary_conditions():
    beta = math.radians(60)
    start = {"s": 0.0, "v": 0.0, "a": 0.0, "j": 0.0}
    end = {"s": 0.01, "v": 0.02, "a": 0.0}
    c, n = polynomial_from_conditions(start, end, beta)
    assert n == 7
    P = np.polynomial.Polynomial(c)
    for d, key in enumerate("svaj"):
        if key in start:
            assert P.deriv(d)(0.0) == pytest.approx(start[key], abs=1e-12)
        if key in end:
            assert P.deriv(d)(beta) == pytest.approx(end[key], abs=1e-12)
    # stitched: matches the uniform-velocity stroke that follows in S, V, A
    v = 0.25e-3 / math.radians(1)
    prog = motion_program(
        [
            SegmentDef(
                "polynomial",
                math.radians(60),
                name="up",
                start={"s": 0, "v": 0, "a": 0},
                end={"s": 0.01, "v": v, "a": 0},
            ),
            SegmentDef("uniform_velocity", math.radians(60), v * math.radians(60), "stroke"),
            SegmentDef(
                "polynomial", math.radians(60), name="down", start={"v": v, "a": 0}, end={"s": 0.035, "v": 0, "a": 0}
            ),
            SegmentDef("cycloidal", math.radians(120), -0.035, "return"),
            SegmentDef("dwell", math.radians(60), name="low"),
        ]
    )
    for j in prog.continuity():
        assert not set(j.discontinuous) & {"S", "V", "A"}, j.describe
