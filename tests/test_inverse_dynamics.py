"""Inverse dynamics by Lagrange multipliers: power balance, whole-system Newton, loads."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from kinematica import ModelError, compile_mechanism, load_mechanism, solve_sweep
from kinematica.dynamics import energies, inverse_dynamics
from kinematica.dynamics.system import cg_kinematics
from kinematica.model import spec_from_data
from kinematica.model.catalogue import CATALOGUE

IN = 0.0254


def with_masses(mech, gravity=(0.0, -9.81), loads=None, seed=0):
    """The mechanism with made-up masses, inertias and offset centres of mass."""
    rng = np.random.default_rng(seed)
    spec = mech.spec.model_dump(mode="json")
    spec["bodies"] = {}
    for b in mech.bodies:
        o = np.array(b.origin)
        spec["bodies"][b.name] = {
            "mass": float(rng.uniform(0.5, 3)),
            "inertia": float(rng.uniform(0.01, 0.2)),
            "cg": (o + rng.uniform(-0.05, 0.05, 2)).tolist(),
        }
        if mech.spec.bodies.get(b.name) is not None and mech.spec.bodies[b.name].line is not None:
            spec["bodies"][b.name]["line"] = list(mech.spec.bodies[b.name].line)
        if mech.spec.bodies.get(b.name) is not None and mech.spec.bodies[b.name].origin is not None:
            spec["bodies"][b.name]["origin"] = list(mech.spec.bodies[b.name].origin)
    spec["gravity"] = [f"{gravity[0]} m/s^2", f"{gravity[1]} m/s^2"]
    spec["loads"] = loads or {}
    return compile_mechanism(spec_from_data(spec))


def _balance(f):
    lhs = f.input_power + f.external_power
    rhs = f.kinetic_rate + f.potential_rate + f.dissipated_power
    return np.max(np.abs(lhs - rhs)) / max(np.max(np.abs(lhs)), np.max(np.abs(rhs)), 1e-300)


@pytest.mark.parametrize("name", sorted(CATALOGUE))
def test_power_balance_and_whole_system_newton(name):
    mech = with_masses(CATALOGUE[name]())
    res = solve_sweep(mech, steps=61)
    f = inverse_dynamics(res)
    assert _balance(f) <= 1e-8
    # Newton for all moving bodies together: the frame takes sum(F_ext) - sum(m a)
    _, _, a = cg_kinematics(mech, res.q, res.qd, res.qdd)
    m = np.array([b.mass for b in mech.bodies])
    weight = m.sum() * np.array(mech.gravity)
    expected = weight - np.einsum("b,nbi->ni", m, a)
    np.testing.assert_allclose(f.shaking_force, expected, atol=1e-9 * np.max(np.abs(expected)))
    # and dT/dt agrees with finite differences of T
    h = 1e-6 * res.t[-1]
    Tp, Vp = energies(mech, *(lambda r: (r.q, r.qd))(solve_sweep(mech, res.t + h)))
    Tm, Vm = energies(mech, *(lambda r: (r.q, r.qd))(solve_sweep(mech, res.t - h)))
    scale = np.max(np.abs(f.kinetic_rate)) + np.max(np.abs(f.potential_rate)) + 1e-12
    np.testing.assert_allclose((Tp - Tm) / (2 * h), f.kinetic_rate, atol=1e-6 * scale)
    np.testing.assert_allclose((Vp - Vm) / (2 * h), f.potential_rate, atol=1e-6 * scale)


def test_loads_springs_dampers_and_friction_keep_the_balance():
    mech = CATALOGUE["slider_crank"]()
    loads = {
        "push": {"type": "force", "body": "slider", "at": "B", "value": ["-20 N", "5 N"]},
        "pulse": {
            "type": "force",
            "body": "rod",
            "at": [1.0, 1.0],
            "expression": ["3*sin(2*pi*t)", "0"],
            "frame": "body",
        },
        "motor_drag": {"type": "torque", "body": "rod", "value": "0.5 N*m"},
        "spring": {
            "type": "spring_damper",
            "ends": ["A", "B"],
            "stiffness": "100 N/m",
            "damping": "2 N*s/m",
            "free_length": 2.5,
        },
        "pin_damping": {"type": "damper", "joint": "O2", "coefficient": "0.1 N*m*s"},
        "slide_damping": {"type": "damper", "joint": "slide", "coefficient": "0.3 N*s/m"},
        "slide_friction": {"type": "friction", "joint": "slide", "coefficient": 0.2},
        "pin_friction": {"type": "friction", "joint": "A", "coefficient": 0.1, "pin_radius": "5 mm"},
    }
    m = with_masses(mech, loads=loads)
    res = solve_sweep(m, steps=73)
    f = inverse_dynamics(res)
    assert f.friction_iterations > 1
    assert _balance(f) <= 1e-8
    assert np.all(f.dissipated_power >= -1e-12)


def test_missing_masses_are_named():
    with pytest.raises(ModelError) as e:
        inverse_dynamics(solve_sweep(CATALOGUE["four_bar"](), steps=5))
    msg = str(e.value)
    assert "bodies.crank.mass" in msg and "bodies.rocker.inertia" in msg


def test_masses_from_shapes_in_the_file(tmp_path):
    """Term Example 1 with links cut from one plate (seeds/001, NOTES): the coupler's centre of
    mass is the coupler point C, and the shapes give the same numbers as the formulas."""
    text = (Path(__file__).resolve().parents[1] / "examples" / "four_bar.yaml").read_text()
    text = text.replace(
        "bodies: {crank: null, coupler: null, rocker: null}",
        """bodies:
  crank: {shape: {shape: bar, from: [0, 0], to: [2.598076211353316, 1.5], width: 0.75, areal_density: 10.555 kg/m^2}}
  coupler: null
  rocker: {shape: {shape: bar, from: [11, 2], to: [7.32236530112, 7.95608957468], width: -0.75,
                   areal_density: 10.555 kg/m^2}}""",
    )
    p = tmp_path / "m.yaml"
    p.write_text(text)
    with pytest.raises(ModelError) as e:
        load_mechanism(p)
    assert "bodies.rocker.shape.width" in str(e.value) and (":9:" in str(e.value) or ":10:" in str(e.value))
    p.write_text(text.replace("width: -0.75", "width: 0.75"))
    mech = load_mechanism(p)
    crank = mech.bodies[mech.body_index("crank")]
    m = 10.555 * 3 * 0.75 * IN**2
    assert crank.mass == pytest.approx(m, rel=1e-12)
    assert crank.inertia == pytest.approx(m * ((3 * IN) ** 2 + (0.75 * IN) ** 2) / 12, rel=1e-12)
    assert crank.cg == pytest.approx((0.0, 0.0), abs=1e-15)  # the bar's centre is the crank's reference point
