"""The inverse-dynamics snapshots of seeds/001 (Williams) and Meriam & Kraige samples of seeds/000.

Williams' prints lose their minus signs in the text extraction, so the printed numbers are
compared in magnitude and the signs are asserted from the physics.  Links: 1 ground, 2 crank,
3 coupler, 4 rocker/slider; F_ij is the force of link i on link j.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from kinematica import compile_mechanism, load_mechanism, solve_sweep
from kinematica.dynamics import inverse_dynamics
from kinematica.dynamics.link_by_link import link_by_link, solve_system
from kinematica.model import spec_from_data

IN = 0.0254
RHO = 10.555  # kg/m^2, the plate all of Williams' links are cut from
EXAMPLES = Path(__file__).resolve().parents[1] / "examples" / "dynamics"


def bar(length_in, width_in):
    """Mass (kg) and centroidal inertia (kg m^2) of a rectangle of the plate: m (L^2 + w^2)/12."""
    m = RHO * length_in * width_in * IN**2
    return m, m * (length_in**2 + width_in**2) * IN**2 / 12


def printed(value, expected, digits, units=0.5):
    """``value`` rounds to the printed magnitude ``expected`` (given to ``digits`` decimals);
    ``units``: the tolerance in units of the last printed digit."""
    assert abs(abs(value) - expected) <= units * 10**-digits + 1e-12, (value, expected)


# ------------------------------------------------------------------ single rotating link


def test_single_rotating_link():
    """2 kg, 1 m uniform link at a constant 100 rad/s, snapshot at 150 deg, gravity -y, (150, 0) N at the tip.

    Printed: A_G = (4330, 2500) m/s^2, F12 = (8510, 4980) N, M_S = 66.5 N m.
    """
    tip = (math.cos(math.radians(150)), math.sin(math.radians(150)))
    data = {
        "name": "rotating link",
        "bodies": {"link": {"mass": 2.0, "inertia": 2.0 / 12, "cg": [tip[0] / 2, tip[1] / 2]}},
        "joints": {"O2": {"type": "revolute", "links": ["ground", "link"], "at": [0, 0]}},
        "points": {"tip": {"body": "link", "at": list(tip)}},
        "drivers": {
            "crank": {
                "type": "angle",
                "joint": "O2",
                "toward": "tip",
                "motion": {"type": "constant_speed", "speed": 100.0},
            }
        },
        "gravity": [0, -9.81],
        "loads": {"F": {"type": "force", "body": "link", "at": "tip", "value": [150, 0]}},
    }
    res = solve_sweep(compile_mechanism(spec_from_data(data)), [0.0])
    L, f = link_by_link(res), inverse_dynamics(res)
    aG = L.vectors["aG2"][0]
    np.testing.assert_allclose(aG, [4330.127, -2500.0], atol=1e-3)  # centripetal, towards O2
    F12 = L["F12"][0]
    np.testing.assert_allclose(F12, [8510.254, -4980.38], atol=1e-2)  # m a_G - m g - F
    printed(F12[0], 8510, 0), printed(F12[1], 4980, 0)
    printed(L["tau2"][0], 66.5, 1)
    np.testing.assert_allclose(L["tau2"], f.driver_efforts["crank"], atol=1e-9)
    # shaking force F_S = F21 = -F12; shaking moment about O2 = the motor's reaction -tau2
    np.testing.assert_allclose(L.shaking_force, -L["F12"], atol=1e-9)
    np.testing.assert_allclose(f.shaking_force, -L["F12"], atol=1e-9)
    printed(f.shaking_moment((0, 0))[0], 66.5, 1)


# ------------------------------------------------------------------ four-bar


def term1_spec():
    m2, I2 = bar(3, 0.75)
    m3, I3 = bar(8, 6)  # the 8 x 6 in rectangle, A and B at two corners, centre at C
    m4, I4 = bar(7, 0.75)
    A, B = (2.59807621135, 1.5), (7.32236530112, 7.95608957468)
    C = (2.53918716573, 6.499653196)  # (4, 3) in from A in the coupler's frame
    return {
        "name": "Term Example 1",
        "units": {"length": "in", "angle": "deg"},
        "bodies": {
            "crank": {"mass": f"{m2!r} kg", "inertia": f"{I2!r} kg*m^2", "cg": [A[0] / 2, A[1] / 2]},
            "coupler": {"mass": f"{m3!r} kg", "inertia": f"{I3!r} kg*m^2", "cg": list(C)},
            "rocker": {"mass": f"{m4!r} kg", "inertia": f"{I4!r} kg*m^2", "cg": [(B[0] + 11) / 2, (B[1] + 2) / 2]},
        },
        "joints": {
            "O2": {"type": "revolute", "links": ["ground", "crank"], "at": [0, 0]},
            "O4": {"type": "revolute", "links": ["ground", "rocker"], "at": [11, 2]},
            "A": {"type": "revolute", "links": ["crank", "coupler"], "at": list(A)},
            "B": {"type": "revolute", "links": ["coupler", "rocker"], "at": list(B)},
        },
        "drivers": {
            "crank": {"type": "angle", "joint": "O2", "motion": {"type": "constant_speed", "speed": "20 rad/s"}}
        },
        "gravity": ["0 m/s^2", "-9.81 m/s^2"],
    }


PRINT_RHS = (0.202, 0.034, 0, 8.955, 4.497, 0.015, 0.638, 0.095, 0.0233)
PRINT_V = {"F32x": 5.99, "F32y": 10.11, "F43x": 2.96, "F43y": 5.61, "F14x": 3.60, "F14y": 5.52, "tau2": 0.43}


def test_four_bar_snapshot_reproduces_the_print():
    """theta2 = 30 deg, omega2 = 20 rad/s, alpha2 = 0 (Williams' 9 x 9 system)."""
    mech = compile_mechanism(spec_from_data(term1_spec()))
    res = solve_sweep(mech, [0.0])
    L, f = link_by_link(res), inverse_dynamics(res)
    # the right-hand side {b}: m2 aG2 - m2 g, I2 alpha2, ..., I4 alpha4
    for got, want in zip(L.rhs[0], PRINT_RHS):
        printed(got, want, 4 if want == 0.0233 else 3)
    # the geometry entries of [A]: r23, r43 in the coupler's moment row; r34, r14 in the rocker's
    A = L.matrix[0]
    for got, want in zip(A[5, 2:6], (0.127, 0.002, 0.037, 0.122)):
        printed(got, want, 3, units=0.51)  # r23y = 0.0014958 is printed 0.002
    for got, want in zip(A[8, 4:8], (0.076, 0.047, 0.076, 0.047)):
        printed(got, want, 3)
    # the answer, to every printed digit (signs: F43 and F14 point -x, the motor drives clockwise)
    for k, want in PRINT_V.items():
        printed(L[k][0], want, 2)
    assert L["F43x"][0] < 0 and L["F14x"][0] < 0 and L["tau2"][0] < 0
    np.testing.assert_allclose(L.shaking_force[0], [9.795, 4.559], atol=5e-4)
    # the multiplier method gives the same to round-off
    assert L["tau2"][0] == pytest.approx(f.driver_efforts["crank"][0], abs=1e-12)
    np.testing.assert_allclose(L["F32"], f.joint_force("A", on="crank"), atol=1e-12)
    np.testing.assert_allclose(L["F43"], f.joint_force("B", on="coupler"), atol=1e-12)
    np.testing.assert_allclose(L["F14"], f.joint_force("O4", on="rocker"), atol=1e-12)
    np.testing.assert_allclose(L.shaking_force, f.shaking_force, atol=1e-12)
    # The printed M_S = 1.68 N m is not reproduced (NOTES.md): we use the moment of all the forces
    # on the frame about O2, the motor's reaction -tau2 included, -1.290 N m (-2.066 about O4).
    assert f.shaking_moment((0, 0))[0] == pytest.approx(-1.2903, abs=1e-4)
    assert L.shaking_moment((0, 0))[0] == pytest.approx(f.shaking_moment((0, 0))[0], abs=1e-12)


def test_four_bar_print_why_other_numbers_differ():
    """Earlier notes quoted tau2 = 0.4233, F32 = (5.951, 9.925), F43 = (3.004, 5.428),
    F14 = (3.641, 5.333) as the exact-geometry answer, 1-3 % off the print.

    * Solving the printed 3-decimal system is *not* the cause: it stays within a few units of
      the print's last digit (the system is well conditioned, cond ~ 25).
    * Those numbers satisfy every row of the exact system except the coupler's and the rocker's
      moment rows, whose residuals are exactly -I3 alpha3 and -I4 alpha4: they come from leaving
      out the rotary inertia of links 3 and 4.  With it, the exact geometry gives the print.
    """
    mech = compile_mechanism(spec_from_data(term1_spec()))
    L = link_by_link(solve_sweep(mech, [0.0]))
    A, b = L.matrix[0], L.rhs[0]
    assert np.linalg.cond(A) < 30
    v_rounded = solve_system(np.round(A, 3)[None], np.round(b, 4)[None])[0]
    for k, want in PRINT_V.items():
        assert abs(abs(v_rounded[L.unknowns.index(k)]) - want) < 0.02
    # the quoted numbers: F21 from the crank's force rows, signs as the exact solution's
    F32, F43, F14, tau = (5.951, 9.925), (-3.004, 5.428), (-3.641, 5.333), -0.4233
    F21 = np.array(F32) - b[:2]
    quoted = np.array([*F21, *F32, *F43, *F14, tau])
    residual = A @ quoted - b
    I3a3, I4a4 = b[5], b[8]
    np.testing.assert_allclose(residual[[5, 8]], [-I3a3, -I4a4], atol=2e-3)
    assert np.all(np.abs(np.delete(residual, [5, 8])) < 2e-3)
    # and without I3 alpha3, I4 alpha4 the exact system gives them
    b0 = b.copy()
    b0[[5, 8]] = 0
    v0 = np.linalg.solve(A, b0)
    np.testing.assert_allclose(v0[2:], [*F32, *F43, *F14, tau], atol=2e-3)


def test_four_bar_example_file():
    """examples/dynamics/four_bar_term1.yaml holds the same masses as the formulas."""
    mech = load_mechanism(EXAMPLES / "four_bar_term1.yaml")
    ref = compile_mechanism(spec_from_data(term1_spec()))
    for a, b in zip(mech.bodies, ref.bodies):
        assert a.mass == pytest.approx(b.mass, rel=1e-9) and a.inertia == pytest.approx(b.inertia, rel=1e-9)
        np.testing.assert_allclose(np.add(a.origin, a.cg), np.add(b.origin, b.cg), atol=1e-10)
    res = solve_sweep(mech, steps=73)
    L, f = link_by_link(res), inverse_dynamics(res)
    np.testing.assert_allclose(L["tau2"], f.driver_efforts["crank"], atol=1e-10)
    printed(L["tau2"][0], 0.43, 2)


# ------------------------------------------------------------------ slider-crank


def test_slider_crank_snapshot_reproduces_the_print():
    """Term Example 2 at theta2 = 30 deg, omega2 = pi/2 rad/s (the Term Example 2 snapshot: the printed
    right-hand side m2 (aG2y + g) = 0.199 and m2 aG2x = -0.002 need omega2^2 ~ 2.5, and the printed
    r entries 0.013, 0.101 are those of theta3 = asin(1/8) at theta2 = 30 deg).

    External force (-1, 0) N on the slider, Coulomb friction mu = 0.2 at the guide.
    """
    mech = load_mechanism(EXAMPLES / "slider_crank_term2.yaml")
    m2, I2 = bar(4, 0.75)
    m3, I3 = bar(8, 0.75)
    m4, _ = bar(3, 0.75)
    assert [b.mass for b in mech.bodies] == pytest.approx([m2, m3, m4], rel=1e-9)
    assert [b.inertia for b in mech.bodies[:2]] == pytest.approx([I2, I3], rel=1e-9)
    res = solve_sweep(mech, [0.0])
    assert res.body_state("crank")["angle"][0] == pytest.approx(math.radians(30))
    L, f = link_by_link(res), inverse_dynamics(res)
    for got, want in zip(L.rhs[0], (0.002, 0.199, 0, 0.011, 0.398, 0.0001, 0.995, 0.150)):
        printed(got, want, 4 if want == 0.0001 else 3)
    A = L.matrix[0]
    for got, want in zip(A[5, 2:6], (0.013, 0.101, 0.013, 0.101)):
        printed(got, want, 3)
    assert A[6, 6] == pytest.approx(0.2)  # F14x = mu' F14y: the slider moves -x, so mu' = +0.2
    answer = {
        "F21x": -0.935,
        "F21y": -0.517,
        "F32x": -0.938,
        "F32y": -0.318,
        "F43x": -0.949,
        "F43y": 0.081,
        "F14y": 0.231,
        "tau2": -0.011,
    }
    for k, want in answer.items():
        # F32y = -0.31748 is printed -0.318: the print's last digit is one off there
        assert L[k][0] == pytest.approx(want, abs=1e-3 if k == "F32y" else 5e-4), k
    # shaking force F_S = F21 + F41 (printed (0.982, 0.748), signs lost: both are negative here)
    np.testing.assert_allclose(L.shaking_force[0], [-0.982, -0.748], atol=5e-4)
    # M_S = 0.053 N m in magnitude: the moment about O2 of all the forces on the ground
    assert L.shaking_moment((0, 0))[0] == pytest.approx(-0.053, abs=5e-4)
    # the multipliers agree on the joint forces and the input torque ...
    assert f.driver_efforts["crank"][0] == pytest.approx(L["tau2"][0], abs=1e-12)
    for name, (joint, on) in L.joints.items():
        if name != "F14":
            np.testing.assert_allclose(f.joint_force(joint, on=on), L[name], atol=1e-12)
    np.testing.assert_allclose(f.joint_force("slide", on="slider")[0], [0, L["F14y"][0]], atol=1e-12)
    # ... and on the forces on the frame, which include the friction on the guide (mu F14y = 0.046 N)
    np.testing.assert_allclose(f.shaking_force[0], L.shaking_force[0], atol=1e-12)
    assert f.shaking_moment((0, 0))[0] == pytest.approx(L.shaking_moment((0, 0))[0], abs=1e-12)


# ------------------------------------------------------------------ Meriam & Kraige (seeds/000)


def _from_rest(build, key):
    """The input acceleration at which the actuator's effort vanishes (the free motion from rest)."""
    e = [inverse_dynamics(solve_sweep(build(a), [0.0])).driver_efforts[key][0] for a in (0.0, 1.0)]
    a = -e[0] / (e[1] - e[0])
    return a, solve_sweep(build(a), [0.0])


def test_meriam_bar_in_guides_under_a_30_lb_force():
    """Sample 6/7: a 60-lb, 4-ft slender bar with its ends A (on a horizontal guide) and B (on a
    vertical guide), at rest at theta = 30 deg from the vertical, a 30-lb force at A toward the
    wall.  Printed: alpha = 4.42 rad/s^2, A = 68.2 lb, B = 15.74 lb."""
    c, s = math.cos(math.radians(30)), math.sin(math.radians(30))
    A, B = (4 * s, 0.0), (0.0, 4 * c)

    def build(acc):
        data = {
            "name": "bar in guides",
            "units": {"length": "ft", "mass": "slug", "force": "lbf"},
            "bodies": {
                "bar": {"mass": 60 / 32.2, "inertia": 60 / 32.2 * 16 / 12},
                "roller_a": {"mass": 1e-12, "inertia": 1e-12},  # (masses must be positive)
                "roller_b": {"mass": 1e-12, "inertia": 1e-12},
            },
            "joints": {
                "A": {"type": "revolute", "links": ["bar", "roller_a"], "at": list(A)},
                "B": {"type": "revolute", "links": ["bar", "roller_b"], "at": list(B)},
                "floor": {"type": "prismatic", "links": ["ground", "roller_a"], "at": list(A), "axis": [1, 0]},
                "wall": {"type": "prismatic", "links": ["ground", "roller_b"], "at": list(B), "axis": [0, 1]},
            },
            "drivers": {
                "x_A": {
                    "type": "travel",
                    "joint": "floor",
                    "motion": {"type": "constant_acceleration", "acceleration": acc},
                }
            },
            "gravity": ["0 ft/s^2", "-32.2 ft/s^2"],
            "loads": {"P": {"type": "force", "body": "roller_a", "at": "A", "value": [-30, 0]}},
        }
        return compile_mechanism(spec_from_data(data))

    _, res = _from_rest(build, "x_A")
    f = inverse_dynamics(res)
    LBF = 4.4482216152605
    alpha = res.body_state("bar")["alpha"][0]
    assert alpha == pytest.approx(-4.42, abs=0.005)  # clockwise here: A moves toward the wall, B rises
    NA = f.joint_force("floor", on="roller_a")[0] / LBF
    NB = f.joint_force("wall", on="roller_b")[0] / LBF
    np.testing.assert_allclose(NA, [0, 68.2], atol=0.05)
    np.testing.assert_allclose(NB, [15.74, 0], atol=0.005)


def test_meriam_hinged_plate_released_from_rest():
    """Problem 6/34: a 20-kg uniform plate, 0.4 m from its hinge to its far edge, hinged on two
    bearings and released from rest horizontal.  Printed: alpha = 36.8 rad/s^2, and 24.5 N on
    each bearing (49.0 N in all)."""

    def build(acc):
        data = {
            "name": "hinged plate",
            "bodies": {"plate": {"mass": 20, "inertia": 20 * 0.4**2 / 12, "cg": [0.2, 0]}},
            "joints": {"O": {"type": "revolute", "links": ["ground", "plate"], "at": [0, 0]}},
            "points": {"edge": {"body": "plate", "at": [0.4, 0]}},
            "drivers": {
                "hinge": {
                    "type": "angle",
                    "joint": "O",
                    "toward": "edge",
                    "motion": {"type": "constant_acceleration", "acceleration": acc},
                }
            },
            "gravity": [0, -9.81],
        }
        return compile_mechanism(spec_from_data(data))

    alpha, res = _from_rest(build, "hinge")
    assert alpha == pytest.approx(-3 * 9.81 / (2 * 0.4)) and abs(alpha) == pytest.approx(36.8, abs=0.05)
    R = inverse_dynamics(res).joint_force("O", on="plate")[0]
    np.testing.assert_allclose(R, [0, 20 * 9.81 / 4], atol=1e-9)  # m g / 4
    assert R[1] / 2 == pytest.approx(24.5, abs=0.05)
    assert R[1] == pytest.approx(49.0, abs=0.1)
