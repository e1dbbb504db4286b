"""Function generation: Freudenstein's equation, exact at 3 precision points, cross-checked with the solver."""

import math

import numpy as np
import pytest

from kinematica import solve_sweep
from kinematica.synthesis import (
    SynthesisError,
    chebyshev_spacing,
    four_bar_function,
    slider_crank_function,
)

R = np.radians


def test_chebyshev_spacing():
    x = chebyshev_spacing(1.0, 2.0, 3)
    assert np.allclose(x, [1.5 - 0.5 * math.cos(math.pi / 6), 1.5, 1.5 + 0.5 * math.cos(math.pi / 6)], atol=1e-15)


@pytest.mark.parametrize("f,t2,t4", [("log10(x)", (45, 105), (135, 225)), ("x**2", (30, 120), (240, 300))])
def test_freudenstein_three_points_exact_and_solver_agrees(f, t2, t4):
    fs = four_bar_function(f, (1.0, 2.0), R(t2), R(t4))
    assert fs.defects.ok
    # the closed form hits the precision points
    err = fs.generated_output(fs.x_points) - fs.output_points
    assert np.max(np.abs(err)) < 1e-12
    # the structural error from the closed form agrees with the general (Newton) solver on the built mechanism
    x = np.linspace(1.0, 2.0, 41)
    mech = fs.mechanism()
    for method in ("newton", "auto"):
        res = solve_sweep(mech, fs.times(x), method=method)
        assert res.success
        B = res.point_at("rocker", fs.design.sketch()["B"])[0]
        th4 = np.arctan2(B[:, 1] - fs.design.O4[1], B[:, 0] - fs.design.O4[0])
        d = np.angle(np.exp(1j * (th4 - fs.generated_output(x))))
        assert np.max(np.abs(d)) < 1e-10
    # and at the precision points themselves, through the solver
    res = solve_sweep(mech, fs.times(fs.x_points), method="newton")
    B = res.point_at("rocker", fs.design.sketch()["B"])[0]
    th4 = np.arctan2(B[:, 1] - fs.design.O4[1], B[:, 0] - fs.design.O4[0])
    assert np.max(np.abs(np.angle(np.exp(1j * (th4 - fs.output_points))))) < 1e-12
    se = fs.structural_error()
    assert 0 < se.max_abs < 0.1 * abs(fs.function(2.0) - fs.function(1.0))


def test_least_squares_more_points_reduces_to_small_error():
    f3 = four_bar_function("log10(x)", (1, 2), R((45, 105)), R((135, 225)))
    f5 = four_bar_function("log10(x)", (1, 2), R((45, 105)), R((135, 225)), n_points=7)
    assert len(f5.x_points) == 7
    assert np.isfinite(f5.structural_error().max_abs)
    assert f5.structural_error().max_abs < 5 * f3.structural_error().max_abs


def test_slider_crank_function_exact_and_solver_agrees():
    fs = slider_crank_function("x**2", (0.0, 1.0), R((30, 120)), (2.0, 1.2))
    assert np.max(np.abs(fs.generated_output(fs.x_points) - fs.output_points)) < 1e-12
    x = np.linspace(0, 1, 21)
    res = solve_sweep(fs.mechanism(), fs.times(x), method="newton")
    p = res.body_state("slider")["x"]
    assert np.max(np.abs(p - fs.generated_output(x))) < 1e-10


@pytest.mark.parametrize(
    "kw,msg",
    [
        ({"x_range": (1, 1)}, "input range is empty"),
        ({"theta2_range": (0.5, 0.5)}, "crank-angle range is empty"),
        ({"points": [1.2, 1.8]}, "at least 3 precision points"),
        ({"f": "x**0"}, "output range is empty"),
        ({"f": "x + y"}, "may use only x"),
    ],
)
def test_bad_input(kw, msg):
    args = {"f": "log10(x)", "x_range": (1, 2), "theta2_range": R((45, 105)), "theta4_range": R((135, 225))}
    args.update(kw)
    with pytest.raises(SynthesisError, match=msg):
        four_bar_function(
            args.pop("f"), args.pop("x_range"), args.pop("theta2_range"), args.pop("theta4_range"), **args
        )


def test_structural_error_plot(tmp_path):
    from kinematica.report.synthesis import plot_structural_error

    fs = four_bar_function("log10(x)", (1, 2), R((45, 105)), R((135, 225)))
    plot_structural_error(fs, tmp_path / "e.png")
    assert (tmp_path / "e.png").stat().st_size > 1000
