"""The link-by-link matrix method (seeds/001) against the Lagrange multipliers."""

from __future__ import annotations

import numpy as np
import pytest

from kinematica import KinematicaError, solve_sweep
from kinematica.dynamics import inverse_dynamics
from kinematica.dynamics.link_by_link import four_bar_forces, link_by_link, single_link_forces, slider_crank_forces
from kinematica.dynamics.system import cg_kinematics
from kinematica.model import compile_mechanism, spec_from_data
from kinematica.model.catalogue import CATALOGUE
from test_inverse_dynamics import with_masses

TOL = 1e-10

LOADS = {
    "four_bar": {
        "push": {"type": "force", "body": "coupler", "at": "B", "value": ["4 N", "-7 N"]},
        "pulse": {
            "type": "force",
            "body": "rocker",
            "at": [2.0, 1.0],
            "expression": ["3*sin(2*pi*t)", "1"],
            "frame": "body",
        },
        "drag": {"type": "torque", "body": "coupler", "expression": "0.5*cos(2*pi*t)"},
    },
    "slider_crank": {
        "push": {"type": "force", "body": "slider", "at": "B", "value": ["-20 N", "5 N"]},
        "drag": {"type": "torque", "body": "rod", "value": "0.5 N*m"},
    },
}


def _compare(L, f, shaking=True):
    scale = max(np.max(np.abs(L.solution)), 1.0)
    np.testing.assert_allclose(L["tau2"], f.driver_efforts["crank"], rtol=0, atol=TOL * scale)
    for name, (joint, on) in L.joints.items():
        F = L[name]
        if L.kind == "slider_crank" and name == "F14":  # the multipliers give the guide's normal force
            u = np.asarray(L.guide_axis)
            nrm = np.array([-u[1], u[0]])
            F = (F @ nrm)[:, None] * nrm
        np.testing.assert_allclose(F, f.joint_force(joint, on=on), rtol=0, atol=TOL * scale, err_msg=name)
    if shaking:
        np.testing.assert_allclose(L.shaking_force, f.shaking_force, rtol=0, atol=TOL * scale)
        for P in ((0.0, 0.0), (0.3, -1.2)):
            np.testing.assert_allclose(L.shaking_moment(P), f.shaking_moment(P), rtol=0, atol=TOL * scale)


@pytest.mark.parametrize("loaded", [False, True])
@pytest.mark.parametrize("source", ["closed_form", "solver"])
@pytest.mark.parametrize("name", ["four_bar", "slider_crank"])
def test_equals_the_multipliers_over_a_full_sweep(name, source, loaded):
    mech = with_masses(CATALOGUE[name](), loads=LOADS[name] if loaded else None, seed=3)
    res = solve_sweep(mech, steps=721)
    _compare(link_by_link(res, source=source), inverse_dynamics(res))


def test_mirrored_four_bar_and_other_geometry():
    mech = with_masses(
        CATALOGUE["four_bar"](
            ground=0.3, crank=0.08, coupler=0.32, rocker=0.22, ground_angle="15 deg", theta="100 deg", speed=-7.0
        ),
        seed=5,
    )
    for assembly in (None, {"B": "mirrored"}):
        res = solve_sweep(mech, steps=181, assembly=assembly)
        _compare(four_bar_forces(res), inverse_dynamics(res))


def test_inclined_offset_slider_crank_from_a_mechanism_and_times():
    spec = CATALOGUE["slider_crank"](crank=0.1, rod=0.35, offset=0.04).spec.model_dump(mode="json")
    mech = with_masses(compile_mechanism(spec_from_data(spec)), gravity=(3.0, -9.0), seed=8)
    t = np.linspace(0, 1, 97)
    _compare(slider_crank_forces(mech, t), inverse_dynamics(solve_sweep(mech, t)))


def test_slider_friction():
    loads = {**LOADS["slider_crank"], "friction": {"type": "friction", "joint": "slide", "coefficient": 0.25}}
    mech = with_masses(CATALOGUE["slider_crank"](), loads=loads, seed=2)
    res = solve_sweep(mech, steps=361)
    L, f = link_by_link(res), inverse_dynamics(res)
    _compare(L, f, shaking=False)
    # Coulomb's law holds exactly: the friction opposes the sliding, |F14x| = mu |F14y|
    v = res.point_state("B")[1][:, 0]
    F14 = L["F14"]
    np.testing.assert_allclose(np.abs(F14[:, 0]), 0.25 * np.abs(F14[:, 1]) * (v != 0), atol=1e-12)
    assert np.all(F14[:, 0] * v <= 1e-12)
    # the shaking force is Newton's law for the moving links taken together
    _, _, a = cg_kinematics(mech, res.q, res.qd, res.qdd)
    m = np.array([b.mass for b in mech.bodies])
    expected = m.sum() * np.array(mech.gravity) + np.array([-20.0, 5.0]) - np.einsum("b,nbi->ni", m, a)
    np.testing.assert_allclose(L.shaking_force, expected, atol=1e-10 * np.max(np.abs(expected)))


def test_multiplier_shaking_force_with_friction():
    loads = {"friction": {"type": "friction", "joint": "slide", "coefficient": 0.25}}
    mech = with_masses(CATALOGUE["slider_crank"](), loads=loads, seed=2)
    res = solve_sweep(mech, steps=37)
    np.testing.assert_allclose(inverse_dynamics(res).shaking_force, link_by_link(res).shaking_force, atol=1e-9)


def _single_link(speed="100 rad/s", start=None):
    motion = {"type": "constant_speed", "speed": speed}
    if start is not None:
        motion["start"] = start
    data = {
        "name": "rotating link",
        "units": {"angle": "deg"},
        "bodies": {"link": {"mass": 2.0, "inertia": 2.0 / 12, "cg": [-0.43301270189, 0.25]}},
        "joints": {"O2": {"type": "revolute", "links": ["ground", "link"], "at": [0, 0]}},
        "points": {"tip": {"body": "link", "at": [-0.86602540378, 0.5]}},
        "drivers": {"crank": {"type": "angle", "joint": "O2", "toward": "tip", "motion": motion}},
        "gravity": [0, -9.81],
        "loads": {
            "F": {"type": "force", "body": "link", "at": "tip", "value": [150, 0]},
            "M": {"type": "torque", "body": "link", "expression": "3*t"},
        },
    }
    return compile_mechanism(spec_from_data(data))


def test_single_link_equals_the_multipliers():
    mech = _single_link("3 rad/s")
    res = solve_sweep(mech, steps=91)
    for source in ("closed_form", "solver"):
        L, f = single_link_forces(res, source=source), inverse_dynamics(res)
        np.testing.assert_allclose(L["tau2"], f.driver_efforts["crank"], atol=1e-10)
        np.testing.assert_allclose(L["F12"], f.joint_force("O2", on="link"), atol=1e-10)
        np.testing.assert_allclose(L.shaking_force, f.shaking_force, atol=1e-10)
        np.testing.assert_allclose(L.shaking_moment((1, 2)), f.shaking_moment((1, 2)), atol=1e-10)


def test_names_and_errors():
    res = solve_sweep(with_masses(CATALOGUE["four_bar"]()), steps=5)
    L = link_by_link(res)
    assert L.unknowns == ("F21x", "F21y", "F32x", "F32y", "F43x", "F43y", "F14x", "F14y", "tau2")
    assert L.matrix.shape == (5, 9, 9) and L.rhs.shape == (5, 9)
    np.testing.assert_array_equal(L["F23"], -L["F32"])
    np.testing.assert_array_equal(L["F41y"], -L["F14y"])
    with pytest.raises(KeyError):
        L["F13"]
    with pytest.raises(KinematicaError):
        link_by_link(with_masses(CATALOGUE["watt_ii"]()), [0.0])
    with pytest.raises(KinematicaError):
        four_bar_forces(with_masses(CATALOGUE["slider_crank"]()), [0.0])
    spring = {"s": {"type": "spring_damper", "ends": ["A", "O4"], "stiffness": 10}}
    with pytest.raises(KinematicaError, match="spring|SpringDamper"):
        link_by_link(with_masses(CATALOGUE["four_bar"](), loads=spring), [0.0])
