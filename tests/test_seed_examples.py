"""Worked examples of the seed texts (shared/seeds), reproduced to their printed precision.

Williams' notes (seeds/001) print results in metres and radians; the minus signs
were lost in the PDF extraction, so signs come from the text's own words where it
gives them ("Both are negative") and otherwise from an independent loop-closure
computation in this file.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from scipy.optimize import fsolve

from kinematica import load_mechanism, solve_sweep
from kinematica.kinematics import solve_pose

EX = Path(__file__).resolve().parents[1] / "examples"
IN = 0.0254


def _deg(a):
    return math.degrees(math.atan2(math.sin(a), math.cos(a)))


def _four_bar_loop(theta2, branch):
    """Independent vector-loop solution of Term Example 1 (inches), numbers only from the text."""
    O4 = np.array([11.0, 2.0])
    A = 3.0 * np.array([math.cos(theta2), math.sin(theta2)])
    d = O4 - A
    D = np.linalg.norm(d)
    # triangle A-B-O4 with AB = 8, O4B = 7: angle at A from the law of cosines
    ang = math.acos((8**2 + D**2 - 7**2) / (2 * 8 * D))
    th3 = math.atan2(d[1], d[0]) + (ang if branch == "open" else -ang)
    B = A + 8 * np.array([math.cos(th3), math.sin(th3)])
    th4 = math.atan2(B[1] - O4[1], B[0] - O4[0])
    # velocity loop: r3 w3 e3' - r4 w4 e4' = -r2 w2 e2'
    w2 = math.pi
    M = np.array([[-8 * math.sin(th3), 7 * math.sin(th4)], [8 * math.cos(th3), -7 * math.cos(th4)]])
    rhs = np.array([3 * w2 * math.sin(theta2), -3 * w2 * math.cos(theta2)])
    w3, w4 = np.linalg.solve(M, rhs)
    rhs2 = np.array(
        [
            3 * w2**2 * math.cos(theta2) + 8 * w3**2 * math.cos(th3) - 7 * w4**2 * math.cos(th4),
            3 * w2**2 * math.sin(theta2) + 8 * w3**2 * math.sin(th3) - 7 * w4**2 * math.sin(th4),
        ]
    )
    a3, a4 = np.linalg.solve(M, rhs2)
    return th3, th4, w3, w4, a3, a4


@pytest.mark.parametrize("method", ["dyads", "newton"])
def test_term_example_1_open_branch_matches_printed_snapshot(method):
    mech = load_mechanism(EX / "four_bar.yaml")
    res = solve_pose(mech, 0.0, method=method)  # the sketch is at theta2 = 30 deg, omega2 = pi rad/s
    cp, cv, ca = res.point_state("C")
    th3 = res.body_state("coupler")["angle"][0]
    th4 = res.body_state("rocker")["angle"][0]
    assert _deg(th3) == pytest.approx(53.8, abs=0.05)  # printed 53.8 (seeds/001 L499)
    assert _deg(th4) == pytest.approx(121.7, abs=0.05)  # printed 121.7 (L501)
    # printed P_C = (0.06, 0.16) m from rounded metric inputs; the exact geometry gives 0.1651
    assert cp[0, 0] == pytest.approx(0.06, abs=0.005)
    assert cp[0, 1] == pytest.approx(0.16, abs=0.006)
    w3, w4 = res.body_state("coupler")["omega"][0], res.body_state("rocker")["omega"][0]
    assert w3 == pytest.approx(-1.271, abs=5e-4)  # printed 1.271 (L894), clockwise
    assert w4 == pytest.approx(-0.587, abs=5e-4)  # printed 0.587 (L896)
    a3, a4 = res.body_state("coupler")["alpha"][0], res.body_state("rocker")["alpha"][0]
    assert a3 == pytest.approx(0.213, abs=5e-4)  # printed 0.213, "both are positive"
    assert a4 == pytest.approx(6.030, abs=5e-4)  # printed 6.030
    assert ca[0, 0] == pytest.approx(-0.676, abs=5e-4)  # printed 0.676 (L1178)
    assert ca[0, 1] == pytest.approx(-0.582, abs=5e-4)  # printed 0.582 (L1182)
    # and to round-off against the independent loop-closure solution
    ref = _four_bar_loop(math.radians(30), "open")
    got = (th3, th4, w3, w4, a3, a4)
    for g, r in zip(got[:2], ref[:2]):
        assert abs(math.remainder(g - r, 2 * math.pi)) < 1e-9
    np.testing.assert_allclose(got[2:], ref[2:], rtol=1e-9, atol=1e-12)


@pytest.mark.parametrize("how", ["file", "mirrored"])
def test_term_example_1_crossed_branch(how):
    if how == "file":
        mech = load_mechanism(EX / "four_bar_crossed.yaml")
        res = solve_pose(mech, 0.0)
    else:  # the open sketch, assembled the other way
        mech = load_mechanism(EX / "four_bar.yaml")
        res = solve_pose(mech, 0.0, assembly={"B": "mirrored"})
    th3 = res.body_state("coupler")["angle"][0]
    th4 = res.body_state("rocker")["angle"][0]
    assert abs(_deg(th3)) == pytest.approx(47.0, abs=0.05)  # printed 47.0 (L500), below the ground line
    assert _deg(th3) < 0
    assert abs(_deg(th4)) == pytest.approx(114.9, abs=0.05)  # printed 114.9 (L502)
    cp, _, _ = res.point_state("C")
    assert cp[0, 0] == pytest.approx(0.19, abs=0.005)
    assert cp[0, 1] == pytest.approx(0.02, abs=0.005)
    ref = _four_bar_loop(math.radians(30), "crossed")
    assert abs(math.remainder(th3 - ref[0], 2 * math.pi)) < 1e-9
    assert abs(math.remainder(th4 - ref[1], 2 * math.pi)) < 1e-9
    np.testing.assert_allclose(
        [
            res.body_state("coupler")["omega"][0],
            res.body_state("rocker")["omega"][0],
            res.body_state("coupler")["alpha"][0],
            res.body_state("rocker")["alpha"][0],
        ],
        ref[2:],
        rtol=1e-9,
    )


def test_term_example_2_slider_crank_snapshot_and_travel():
    mech = load_mechanism(EX / "slider_crank.yaml")
    res = solve_pose(mech, 0.0)  # theta2 = 30 deg, omega2 = pi/2 rad/s
    s = res.body_state("slider")
    x, _, _ = res.point_state("B")
    assert x[0, 0] == pytest.approx(0.290, abs=5e-4)  # printed 0.290 m (L705)
    assert math.degrees(res.body_state("rod")["angle"][0]) == pytest.approx(7.2, abs=0.05)
    assert s["vx"][0] == pytest.approx(-0.062, abs=5e-4)  # printed 0.062, "both negative"
    assert res.body_state("rod")["omega"][0] == pytest.approx(-0.686, abs=5e-4)
    assert s["ax"][0] == pytest.approx(-0.329, abs=5e-4)  # printed 0.329 (L1285)
    assert res.body_state("rod")["alpha"][0] == pytest.approx(0.681, abs=5e-4)
    # the other branch: slider left of the crank (printed x = 0.114 m, theta3 = 172.8 deg)
    left = solve_pose(mech, 0.0, assembly={"B": "mirrored"})
    xl, _, _ = left.point_state("B")
    assert xl[0, 0] == pytest.approx(-0.114, abs=5e-4)
    assert math.degrees(left.body_state("rod")["angle"][0]) == pytest.approx(172.8, abs=0.05)
    # slider travel over a dense sweep. Exact limits: x_max = sqrt((4 + 8)^2 - 3^2) in = sqrt(135) in
    # = 0.2951213 m (printed 0.2951); x_min = sqrt((8 - 4)^2 - 3^2) in = sqrt(7) in = 0.0672021 m. The
    # notes print 0.0671 m, 1e-4 low: the exact geometry is 0.0672 m, which is what we assert.
    sweep = solve_sweep(mech, steps=200_001)
    xs, _, _ = sweep.point_state("B")
    assert xs[:, 0].max() == pytest.approx(math.sqrt(135) * IN, abs=1e-9)
    assert xs[:, 0].min() == pytest.approx(math.sqrt(7) * IN, abs=1e-9)
    assert round(xs[:, 0].max(), 4) == 0.2951
    assert round(xs[:, 0].min(), 4) == 0.0672


def _matlab_four_bar(T):
    """The MATLAB code of the multibody chapter (seeds/000 L5147-5487), ported line by line.

    q = [x1 y1 phi1 x2 y2 phi2 x3 y3 phi3] of crank, coupler and rocker (reference points at
    mid-length, phi3 the angle of B->C), solved by fsolve at each instant with the MATLAB
    code's extrapolated guess; velocities and accelerations from its Jacobian and Gamma.
    """

    def cons(X, t):
        x1, y1, p1, x2, y2, p2, x3, y3, p3 = X
        return np.array(
            [
                -x1 + 40 * np.cos(p1),
                -y1 + 40 * np.sin(p1),
                x1 + 40 * np.cos(p1) - x2 + 130 * np.cos(p2),
                y1 + 40 * np.sin(p1) - y2 + 130 * np.sin(p2),
                x2 + 130 * np.cos(p2) - x3 + 90 * np.cos(p3),
                y2 + 130 * np.sin(p2) - y3 + 90 * np.sin(p3),
                x3 + 90 * np.cos(p3) - 180,
                y3 + 90 * np.sin(p3),
                p1 - 2 * np.pi * t - np.pi / 2,
            ]
        )

    def jac(X):
        _, _, p1, _, _, p2, _, _, p3 = X
        J = np.zeros((9, 9))
        J[0, [0, 2]] = [-1, -40 * np.sin(p1)]
        J[1, [1, 2]] = [-1, 40 * np.cos(p1)]
        J[2, [0, 2, 3, 5]] = [1, -40 * np.sin(p1), -1, -130 * np.sin(p2)]
        J[3, [1, 2, 4, 5]] = [1, 40 * np.cos(p1), -1, 130 * np.cos(p2)]
        J[4, [3, 5, 6, 8]] = [1, -130 * np.sin(p2), -1, -90 * np.sin(p3)]
        J[5, [4, 5, 7, 8]] = [1, 130 * np.cos(p2), -1, 90 * np.cos(p3)]
        J[6, [6, 8]] = [1, -90 * np.sin(p3)]
        J[7, [7, 8]] = [1, 90 * np.cos(p3)]
        J[8, 2] = 1
        return J

    def gamma(X, V):
        _, _, p1, _, _, p2, _, _, p3 = X
        w1, w2, w3 = V[2], V[5], V[8]
        return np.array(
            [
                40 * np.cos(p1) * w1**2,
                40 * np.sin(p1) * w1**2,
                40 * np.cos(p1) * w1**2 + 130 * np.cos(p2) * w2**2,
                40 * np.sin(p1) * w1**2 + 130 * np.sin(p2) * w2**2,
                130 * np.cos(p2) * w2**2 + 90 * np.cos(p3) * w3**2,
                130 * np.sin(p2) * w2**2 + 90 * np.sin(p3) * w3**2,
                90 * np.cos(p3) * w3**2,
                90 * np.sin(p3) * w3**2,
                0.0,
            ]
        )

    beta = np.zeros(9)
    beta[8] = 2 * np.pi
    X = np.array([0, 50, np.pi / 2, 125.86, 132.55, 0.2531, 215.86, 82.55, 4.3026])  # the code's X0
    Xp = X.copy()
    out = []
    for k, t in enumerate(T):
        guess = X + (X - Xp) if k > 1 else X
        Xp = X
        X = fsolve(cons, guess, args=(t,), fprime=lambda X, t: jac(X), xtol=1e-12)
        V = np.linalg.solve(jac(X), beta)
        Acc = np.linalg.solve(jac(X), gamma(X, V))
        out.append((X, V, Acc))
    return [np.array(a) for a in zip(*out)]


def test_matlab_four_bar_time_responses():
    mech = load_mechanism(EX / "matlab_four_bar.yaml")
    T = np.round(np.arange(0, 2.0 + 1e-9, 0.01), 10)  # T_Int = 0:0.01:2
    Xm, Vm, Am = _matlab_four_bar(T)
    for method in ("dyads", "newton"):
        res = solve_sweep(mech, T, method=method)
        assert res.success
        mm = 1e3
        for k, name in enumerate(("crank", "coupler", "rocker")):
            b = res.body_state(name)
            # MATLAB's rocker angle is that of B->C, ours of O4(C)->B: they differ by pi
            shift = np.pi if name == "rocker" else 0.0
            np.testing.assert_allclose(b["x"] * mm, Xm[:, 3 * k], atol=1e-8)
            np.testing.assert_allclose(b["y"] * mm, Xm[:, 3 * k + 1], atol=1e-8)
            dphi = np.remainder(b["angle"] + shift - Xm[:, 3 * k + 2] + np.pi, 2 * np.pi) - np.pi
            assert np.max(np.abs(dphi)) < 1e-10
            np.testing.assert_allclose(b["vx"] * mm, Vm[:, 3 * k], atol=1e-7)
            np.testing.assert_allclose(b["vy"] * mm, Vm[:, 3 * k + 1], atol=1e-7)
            np.testing.assert_allclose(b["omega"], Vm[:, 3 * k + 2], atol=1e-10)
            np.testing.assert_allclose(b["ax"] * mm, Am[:, 3 * k], atol=1e-6)
            np.testing.assert_allclose(b["ay"] * mm, Am[:, 3 * k + 1], atol=1e-6)
            np.testing.assert_allclose(b["alpha"], Am[:, 3 * k + 2], atol=1e-9)
