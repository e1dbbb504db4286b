"""Static force analysis: multipliers at rest equal virtual work; joint forces balance each link."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from kinematica import ModelError, compile_mechanism, solve_sweep
from kinematica.dynamics.link_by_link import link_by_link
from kinematica.dynamics.statics import solve_at_inputs, static_forces, virtual_work_efforts
from kinematica.model import spec_from_data
from kinematica.model.catalogue import CATALOGUE
from test_inverse_dynamics import with_masses


def _loads(mech):
    """A force on the last body, a torque on the first, a spring from a ground pivot to a moving joint."""
    last, first = mech.bodies[-1], mech.bodies[0]
    loads = {
        "f": {
            "type": "force",
            "body": last.name,
            "at": [last.origin[0] + 0.1, last.origin[1]],
            "value": ["3 N", "-2 N"],
        },
        "g": {
            "type": "force",
            "body": first.name,
            "at": list(first.origin),
            "expression": ["sin(t)", "2*t"],
            "frame": "body",
        },
        "m": {"type": "torque", "body": first.name, "value": "0.7 N*m"},
    }
    ground_pins = [e for e in mech.joints if -1 in (e.i, e.j) and hasattr(e, "at")]
    moving = [p for p in mech.points if p.name not in {e.name for e in ground_pins}]
    if ground_pins and moving:
        loads["k"] = {
            "type": "spring_damper",
            "ends": [ground_pins[0].name, moving[-1].name],
            "stiffness": "40 N/m",
            "damping": "3 N*s/m",
            "free_length": 0.05,
        }
    return loads


@pytest.mark.parametrize("name", sorted(CATALOGUE))
def test_multipliers_equal_virtual_work(name):
    mech = with_masses(CATALOGUE[name](), loads=_loads(CATALOGUE[name]()), seed=4)
    res = solve_sweep(mech, steps=37)
    s, v = static_forces(res), virtual_work_efforts(res)
    for k in v:
        scale = max(np.nanmax(np.abs(v[k])), 1.0)
        np.testing.assert_allclose(s.driver_efforts[k], v[k], rtol=0, atol=1e-10 * scale)
    assert np.allclose(s.kinematics.qd, 0) and np.allclose(s.kinematics.qdd, 0)


@settings(max_examples=25, deadline=None)
@given(
    theta=st.floats(0, 2 * math.pi),
    name=st.sampled_from(["four_bar", "slider_crank", "crank_shaper"]),
    seed=st.integers(0, 1000),
    gx=st.floats(-10, 10),
    gy=st.floats(-10, 10),
)
def test_random_configurations_and_loads(theta, name, seed, gx, gy):
    base = CATALOGUE[name]()
    mech = with_masses(base, gravity=(gx, gy), loads=_loads(base), seed=seed)
    res = solve_at_inputs(mech, [theta])
    if res.status[0] >= 2:
        return
    assert res.inputs[0, 0] == pytest.approx(theta)
    s, v = static_forces(res), virtual_work_efforts(res)
    scale = max(abs(v["crank"][0]), 1.0)
    assert s.driver_efforts["crank"][0] == pytest.approx(v["crank"][0], abs=1e-9 * scale)


def test_joint_forces_equal_the_link_by_link_at_rest():
    for name in ("four_bar", "slider_crank"):
        base = CATALOGUE[name]()
        loads = {
            "f": {
                "type": "force",
                "body": base.bodies[1].name,
                "at": list(base.bodies[1].origin),
                "value": ["5 N", "1 N"],
            }
        }
        mech = with_masses(base, loads=loads, seed=9)
        s = static_forces(solve_at_inputs(mech, np.linspace(0, 2 * np.pi, 25)))
        L = link_by_link(s.kinematics)
        np.testing.assert_allclose(L["tau2"], s.driver_efforts["crank"], atol=1e-10)
        for k, (joint, on) in L.joints.items():
            if k != "F14" or name == "four_bar":
                np.testing.assert_allclose(L[k], s.joint_force(joint, on=on), atol=1e-10)


def test_hand_cases():
    # a horizontal link under gravity: tau = m g L/2; the pin carries the weight
    data = {
        "name": "arm",
        "bodies": {"arm": {"mass": 2.0, "inertia": 0.1, "cg": [0.5, 0]}},
        "joints": {"O": {"type": "revolute", "links": ["ground", "arm"], "at": [0, 0]}},
        "points": {"tip": {"body": "arm", "at": [1, 0]}},
        "drivers": {
            "d": {"type": "angle", "joint": "O", "toward": "tip", "motion": {"type": "constant_speed", "speed": 1.0}}
        },
        "gravity": [0, -9.81],
    }
    mech = compile_mechanism(spec_from_data(data))
    s = static_forces(solve_at_inputs(mech, [0.0, math.pi / 3]))
    np.testing.assert_allclose(s.driver_efforts["d"], 2 * 9.81 * 0.5 * np.cos([0.0, math.pi / 3]), atol=1e-12)
    np.testing.assert_allclose(s.joint_force("O", on="arm"), [[0, 2 * 9.81]] * 2, atol=1e-12)
    # without gravity no masses are needed; with gravity they are
    data2 = {
        **data,
        "bodies": {"arm": None},
        "gravity": None,
        "loads": {"P": {"type": "force", "body": "arm", "at": "tip", "value": [0, -10]}},
    }
    s2 = static_forces(solve_at_inputs(compile_mechanism(spec_from_data(data2)), [0.0]))
    assert s2.driver_efforts["d"][0] == pytest.approx(10.0)
    with pytest.raises(ModelError, match="bodies.arm.mass"):
        static_forces(compile_mechanism(spec_from_data({**data, "bodies": {"arm": None}})), [0.0])
    # a slider-crank pushed by a force on the piston: the crank torque is -F v_B / omega (virtual work)
    sc = CATALOGUE["slider_crank"]()
    m = compile_mechanism(
        spec_from_data(
            {
                **sc.spec.model_dump(mode="json"),
                "loads": {"gas": {"type": "force", "body": "slider", "at": "B", "value": [-100, 0]}},
            }
        )
    )
    r = solve_sweep(m, steps=9)
    vB = r.point_state("B")[1][:, 0] / r.input_rates[:, 0]
    np.testing.assert_allclose(static_forces(r).driver_efforts["crank"], 100 * vB, atol=1e-9)


def test_multiple_drivers():
    mech = CATALOGUE["scissor_lift"]()
    loads = {
        "w": {"type": "force", "body": mech.bodies[-1].name, "at": list(mech.bodies[-1].origin), "value": [0, -500]}
    }
    m = with_masses(mech, loads=loads)
    res = solve_sweep(m, steps=5)
    s, v = static_forces(res), virtual_work_efforts(res)
    for k in v:
        np.testing.assert_allclose(s.driver_efforts[k], v[k], atol=1e-9 * np.max(np.abs(v[k])))


def test_inputs_per_sample_rows():
    mech = with_masses(CATALOGUE["four_bar"]())
    a = solve_at_inputs(mech, np.array([[0.3], [1.1]]))
    b = solve_at_inputs(mech, [0.3, 1.1])
    np.testing.assert_allclose(a.q, b.q, atol=1e-10)
    np.testing.assert_allclose(
        static_forces(a).driver_efforts["crank"], static_forces(b).driver_efforts["crank"], atol=1e-9
    )
