"""Input motions: exact derivatives, and mechanisms driven by each kind of motion."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from kinematica import compile_mechanism, solve_sweep
from kinematica.cli import main
from kinematica.model import spec_from_data
from kinematica.model.catalogue import four_bar
from kinematica.model.motion import ConstantAcceleration, ConstantSpeed, ExpressionMotion, RiseMotion, TableMotion

MOTIONS = [
    ConstantSpeed(0.3, 2.0),
    ConstantAcceleration(0.1, 1.0, -0.7),
    ExpressionMotion("0.5 + 2*pi*t + 0.1*sin(4*pi*t)"),
    TableMotion(tuple(np.linspace(0, 1, 9)), tuple(np.sin(np.linspace(0, 1, 9)) + np.linspace(0, 1, 9))),
    TableMotion(
        tuple(np.linspace(0, 1, 13)),
        tuple(2 * np.pi * np.linspace(0, 1, 13) + 0.2 * np.sin(2 * np.pi * np.linspace(0, 1, 13))),
        periodic=True,
    ),
    *(RiseMotion(0.2, 1.9, 2.0, law) for law in ("constant_speed", "constant_acceleration", "harmonic", "cycloidal")),
]


@pytest.mark.parametrize("motion", MOTIONS, ids=lambda m: type(m).__name__)
def test_rates_are_derivatives(motion):
    t = np.linspace(0.05, 1.9, 37)
    h = 1e-6
    f, fd, fdd = motion.evaluate(t)
    fp, fdp, _ = motion.evaluate(t + h)
    fm, fdm, _ = motion.evaluate(t - h)
    np.testing.assert_allclose((fp - fm) / (2 * h), fd, rtol=1e-6, atol=1e-7)
    np.testing.assert_allclose((fdp - fdm) / (2 * h), fdd, rtol=1e-5, atol=1e-5)


def test_periodic_table_continues_by_whole_turns():
    m = next(x for x in MOTIONS if isinstance(x, TableMotion) and x.periodic)
    f0, fd0, fdd0 = m.evaluate(np.array([0.25]))
    f1, fd1, fdd1 = m.evaluate(np.array([1.25]))
    np.testing.assert_allclose(f1 - f0, 2 * np.pi, rtol=1e-12)
    np.testing.assert_allclose([fd1, fdd1], [fd0, fdd0], rtol=1e-12)


def test_expression_errors_are_located():
    spec = four_bar().spec.model_dump(mode="json")
    spec["drivers"]["crank"]["motion"] = {"type": "expression", "value": "2*pi*t + omega"}
    with pytest.raises(Exception) as e:
        compile_mechanism(spec_from_data(spec))
    assert "drivers.crank.motion.value" in str(e.value) and "only the time t" in str(e.value)
    spec["drivers"]["crank"]["motion"] = {"type": "table", "time": [0, 1, 1, 2], "value": [0, 1, 2, 3]}
    with pytest.raises(Exception) as e:
        compile_mechanism(spec_from_data(spec))
    assert "drivers.crank.motion.time.2: times must increase strictly" in str(e.value)


@pytest.mark.parametrize(
    "motion",
    [
        {"type": "expression", "value": "1.0472 + 2*pi*t + 0.3*sin(2*pi*t)"},
        {"type": "constant_acceleration", "acceleration": "2 rad/s^2", "speed": "1 rad/s"},
        {
            "type": "table",
            "time": [0, 0.25, 0.5, 0.75, 1.0],
            "value": ["60 deg", "150 deg", "240 deg", "330 deg", "420 deg"],
            "periodic": True,
        },
    ],
)
def test_a_mechanism_follows_any_motion(motion):
    spec = four_bar().spec.model_dump(mode="json")
    spec["drivers"]["crank"]["motion"] = motion
    spec["analysis"] = {"duration": 1.0, "steps": 101}
    mech = compile_mechanism(spec_from_data(spec))
    res = solve_sweep(mech)
    assert res.success
    f, fd, fdd = mech.drivers[0].motion.evaluate(res.t)
    crank = res.body_state("crank")
    np.testing.assert_allclose(np.angle(np.exp(1j * (crank["angle"] - f))), 0, atol=1e-12)
    np.testing.assert_allclose(crank["omega"], fd, rtol=1e-12)
    np.testing.assert_allclose(crank["alpha"], fdd, rtol=1e-12, atol=1e-12)


def test_published_schema_is_current(capsys):
    assert main(["schema"]) == 0
    out = capsys.readouterr().out
    published = (Path(__file__).resolve().parents[1] / "docs" / "mechanism.schema.json").read_text()
    assert out == published, "run: kinematica schema > docs/mechanism.schema.json"


def test_point_at_any_sketch_location():
    mech = four_bar(coupler_point=(1.2, "30 deg"))
    res = solve_sweep(mech, np.linspace(0, 1, 9))
    c = mech.point("C")
    for got, want in zip(res.point_at("coupler", c.at), res.point_state("C")):
        np.testing.assert_allclose(got, want, rtol=0, atol=1e-14)


@pytest.mark.parametrize(
    "law, peak_v, peak_a",
    [
        ("constant_speed", 1.0, 0.0),
        ("constant_acceleration", 2.0, 4.0),
        ("harmonic", np.pi / 2, np.pi**2 / 2),
        ("cycloidal", 2.0, 2 * np.pi),
    ],
)
def test_rise_laws_reach_the_end_with_their_textbook_peaks(law, peak_v, peak_a):
    d, T = 1.5, 2.0  # a rise of 1.5 rad in 2 s
    m = RiseMotion(0.3, 0.3 + d, T, law)
    t = np.linspace(0, T, 200_001)
    f, fd, fdd = m.evaluate(t)
    assert f[0] == pytest.approx(0.3) and f[-1] == pytest.approx(0.3 + d, abs=1e-14)
    assert np.max(np.abs(fd)) == pytest.approx(peak_v * d / T, rel=1e-9)
    assert np.max(np.abs(fdd)) == pytest.approx(peak_a * d / T**2, rel=1e-9)
    # the integral of the velocity is the rise (trapezoid rule on a fine grid)
    assert np.sum(0.5 * (fd[1:] + fd[:-1]) * np.diff(t)) == pytest.approx(d, rel=1e-8)
    # dwell outside the rise
    g, gd, gdd = m.evaluate(np.array([-1.0, T + 1.0]))
    np.testing.assert_allclose(g, [0.3, 0.3 + d])
    np.testing.assert_allclose([*gd, *gdd], 0.0)
    if law == "cycloidal":  # zero velocity and acceleration at both ends: no jump into the dwells
        np.testing.assert_allclose([fd[0], fd[-1], fdd[0], fdd[-1]], 0.0, atol=1e-12)


def test_a_four_bar_driven_through_a_cycloidal_rise(tmp_path):
    spec = four_bar().spec.model_dump(mode="json")
    spec["drivers"]["crank"]["motion"] = {"type": "rise", "law": "cycloidal", "stop": "150 deg", "duration": "2 s"}
    mech = compile_mechanism(spec_from_data(spec))
    res = solve_sweep(mech)  # the sweep spans the rise
    assert res.t[-1] == pytest.approx(2.0) and res.success
    np.testing.assert_allclose(np.degrees(res.body_state("crank")["angle"][[0, -1]]), [60.0, 150.0])
    assert res.body_state("crank")["omega"][[0, -1]] == pytest.approx([0.0, 0.0], abs=1e-12)
    spec["drivers"]["crank"]["motion"]["duration"] = "-1 s"
    with pytest.raises(Exception, match="drivers.crank.motion.duration: must be positive"):
        compile_mechanism(spec_from_data(spec))
