"""Limit positions, time ratios, transmission angles and toggles (kinematics/limits.py).

The closed forms are checked against the general solver: at each predicted limit the
output velocity vanishes (to 1e-9 of its peak over the cycle) and the positions agree
to 1e-12.  The lengths are read back from the compiled mechanism (the catalogue
writes the sketch at 12 significant digits), so the comparison is to round-off.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from kinematica import load_mechanism
from kinematica.kinematics import solve_sweep
from kinematica.kinematics.grashof import classify_four_bar
from kinematica.kinematics.limits import (
    crank_shaper_limit_positions,
    find_toggle_positions,
    four_bar_limit_positions,
    quick_return_time_ratio,
    slider_crank_limit_positions,
    toggle_positions,
    transmission_angles,
)
from kinematica.model.catalogue import crank_shaper, four_bar, slider_crank

EX = Path(__file__).resolve().parents[1] / "examples"
IN = 0.0254


def _joint(mech, name):
    return next(j for j in mech.joints if j.name == name)


def _dist(mech, j1, j2):
    p, q = _joint(mech, j1).at, _joint(mech, j2).at
    return math.hypot(q[0] - p[0], q[1] - p[1])


def _t_at(mech, theta):
    """Time (within the first turn) at which the driver reaches crank angle theta (rad)."""
    mo = mech.drivers[0].motion
    period = 2 * math.pi / abs(mo.speed)
    return ((theta - mo.start) / mo.speed) % period


def _cycle(mech, n=20001):
    mo = mech.drivers[0].motion
    return np.linspace(0.0, 2 * math.pi / abs(mo.speed), n)


def _wrapdiff(a, b):
    return np.angle(np.exp(1j * (np.asarray(a) - np.asarray(b))))


# ------------------------------------------------------------------ slider-crank


def test_term_example_2_slider_limits_seed_numbers():
    lim = slider_crank_limit_positions(4 * IN, 8 * IN, 3 * IN)
    assert lim.x[0] == pytest.approx(math.sqrt(135) * IN, rel=1e-15)
    assert lim.x[1] == pytest.approx(math.sqrt(7) * IN, rel=1e-15)
    assert lim.x[0] == pytest.approx(0.2951213, abs=1e-7)
    assert lim.x[1] == pytest.approx(0.0672021, abs=1e-7)
    # seeds/001 prints "0.0671 <= x <= 0.2951": the 0.0671 is about 1e-4 m low (exact 0.0672021)
    assert lim.x[1] == pytest.approx(0.0671, abs=2e-4) and lim.x[0] == pytest.approx(0.2951, abs=1e-4)
    assert np.degrees(lim.crank_angles) == pytest.approx([14.47751, 228.59038], abs=1e-5)
    assert math.degrees(lim.crank_travel) == pytest.approx(214.113, abs=1e-3)
    assert lim.time_ratio == pytest.approx(1.46766, abs=1e-5)
    assert lim.time_ratio == pytest.approx((math.pi + lim.imbalance) / (math.pi - lim.imbalance), rel=1e-14)
    assert lim.stroke == pytest.approx((math.sqrt(135) - math.sqrt(7)) * IN, rel=1e-14)
    left = slider_crank_limit_positions(4 * IN, 8 * IN, 3 * IN, branch="left")
    assert left.x == pytest.approx((-lim.x[0], -lim.x[1]), rel=1e-15)
    assert left.time_ratio == pytest.approx(lim.time_ratio, rel=1e-14)


def test_slider_crank_refuses_a_crank_that_cannot_turn():
    with pytest.raises(ValueError, match="cannot turn fully"):
        slider_crank_limit_positions(4, 6, 3)  # seeds/001: needs r3 >= h + r2


@pytest.mark.parametrize("branch", ["right", "left"])
def test_slider_limits_against_the_solver(branch):
    mech = slider_crank(crank="4 in", rod="8 in", offset="3 in", theta="30 deg", branch=branch)
    a, b, e = _dist(mech, "O2", "A"), _dist(mech, "A", "B"), _joint(mech, "B").at[1]
    lim = slider_crank_limit_positions(a, b, e, branch=branch)
    B0 = _joint(mech, "B").at
    full = solve_sweep(mech, _cycle(mech))
    x = full.point_at("slider", B0)[0][:, 0]
    v_peak = np.abs(full.body_state("slider")["vx"]).max()
    # the dense sweep's extremes agree with the closed form (stationary there: error ~ step**2)
    assert x.max() == pytest.approx(max(lim.x), abs=1e-8) and x.min() == pytest.approx(min(lim.x), abs=1e-8)
    for k in range(2):
        tl = _t_at(mech, lim.crank_angles[k])
        t = tl + np.array([-1e-6, -1e-7, 0.0, 1e-7, 1e-6])
        res = solve_sweep(mech, t)
        p = res.point_at("slider", B0)[0]
        vx = res.body_state("slider")["vx"]
        assert abs(vx[2]) <= 1e-9 * v_peak
        assert np.sign(vx[0]) == -np.sign(vx[-1]) != 0  # it turns back there
        assert p[2, 0] == pytest.approx(lim.x[k], abs=1e-12)
        assert p[2, 1] == pytest.approx(e, abs=1e-12)
        assert _wrapdiff(res.body_state("rod")["angle"][2], lim.rod_angles[k]) == pytest.approx(0, abs=1e-9)


# ---------------------------------------------------------------------- four-bar


def _four_bar_lengths(mech):
    O4 = _joint(mech, "O4").at
    return (
        _dist(mech, "O2", "O4"),
        _dist(mech, "O2", "A"),
        _dist(mech, "A", "B"),
        _dist(mech, "O4", "B"),
        math.atan2(O4[1], O4[0]),
    )


def _check_four_bar_limits(mech, branch, assembly=None):
    """*branch*: the circuit that the sweep with *assembly* runs on."""
    g, a, b, c, ga = _four_bar_lengths(mech)
    lim = four_bar_limit_positions(g, a, b, c, ga, branch=branch)
    full = solve_sweep(mech, _cycle(mech), assembly=assembly)
    assert full.success
    w_peak = np.abs(full.body_state("rocker")["omega"]).max()
    rocker = full.body_state("rocker")["angle"]
    assert np.ptp(rocker) == pytest.approx(lim.swing, abs=1e-7)
    for k in range(2):
        tl = _t_at(mech, lim.crank_angles[k])
        t = tl + np.array([-1e-6, -1e-7, 0.0, 1e-7, 1e-6])
        res = solve_sweep(mech, t, assembly=assembly)
        w = res.body_state("rocker")["omega"]
        assert abs(w[2]) <= 1e-9 * w_peak
        assert np.sign(w[0]) == -np.sign(w[-1]) != 0
        B = res.point_at("rocker", _joint(mech, "B").at)[0][2]
        np.testing.assert_allclose(B, lim.B[k], atol=1e-12)
        assert abs(_wrapdiff(res.body_state("rocker")["angle"][2], lim.rocker_angles[k])) < 1e-12
        assert abs(_wrapdiff(res.body_state("coupler")["angle"][2], lim.coupler_angles[k])) < 1e-9
    # time ratio: the fraction of the turn in which the rocker swings one way
    frac = np.mean(full.body_state("rocker")["omega"][:-1] > 0)
    assert max(frac, 1 - frac) / min(frac, 1 - frac) == pytest.approx(lim.time_ratio, abs=1e-3)
    return lim


@pytest.mark.parametrize("branch", ["open", "crossed"])
def test_seed_crank_rocker_limits_against_the_solver(branch):
    # seeds/001 Grashof Example 2: r1 = 10, r2 = 4, r3 = 8, r4 = 7, a crank-rocker
    mech = four_bar(10, 4, 8, 7, theta="30 deg", branch=branch)
    lim = _check_four_bar_limits(mech, branch)
    # extended: |O2 B| = 12; folded: |O2 B| = 4
    assert np.hypot(*lim.B.T) == pytest.approx([12.0, 4.0], abs=1e-9)
    assert math.cos(lim.crank_angles[0]) == pytest.approx((100 + 144 - 49) / 240, abs=1e-9)


@pytest.mark.parametrize("branch", ["open", "crossed"])
def test_term_example_1_limits_against_the_solver(branch):
    mech = load_mechanism(EX / "four_bar.yaml")  # ground at 10.3 deg (O4 at (11, 2) in), open sketch
    _check_four_bar_limits(mech, branch, {} if branch == "open" else {"B": "mirrored"})


def test_four_bar_limits_need_a_crank_rocker():
    for L in ((10, 6, 8, 7), (2, 7, 9, 6), (9, 6, 2, 7)):
        with pytest.raises(ValueError, match="not a crank-rocker"):
            four_bar_limit_positions(*L)


crank_rockers = st.tuples(st.floats(0.2, 1.0), st.floats(2.0, 6.0), st.floats(2.0, 6.0), st.floats(2.0, 6.0))


@settings(max_examples=40, deadline=None)
@given(crank_rockers, st.floats(-180, 180), st.sampled_from(["open", "crossed"]))
def test_limit_positions_have_zero_output_velocity(L, ground_deg, branch):
    a, g, b, c = L
    srt = sorted((g, a, b, c))
    assume(srt[3] < 0.95 * (srt[0] + srt[1] + srt[2]))  # the loop closes, not nearly flat
    assume(srt[0] + srt[3] < 0.95 * (srt[1] + srt[2]))  # clear of the change point
    assume(classify_four_bar(g, a, b, c).kind == "crank-rocker")
    mech = four_bar(
        g, a, b, c, ground_angle=math.radians(ground_deg), theta=math.radians(ground_deg + 45.0), branch=branch
    )
    g, a, b, c, ga = _four_bar_lengths(mech)
    lim = four_bar_limit_positions(g, a, b, c, ga, branch=branch)
    assembly = {}  # the sketch is on *branch*
    t = np.concatenate([_cycle(mech, 721), [_t_at(mech, x) for x in lim.crank_angles]])
    res = solve_sweep(mech, t, assembly=assembly)
    w = res.body_state("rocker")["omega"]
    assert np.all(np.abs(w[-2:]) <= 1e-9 * np.abs(w).max())
    phi = res.body_state("rocker")["angle"]
    assert np.all(phi[:-2] <= phi[-2:].max() + 1e-12) and np.all(phi[:-2] >= phi[-2:].min() - 1e-12)


# ------------------------------------------------------------------ crank-shaper


def test_quick_return_time_ratio_closed_form():
    gam = math.asin(0.1 / 0.25)
    assert quick_return_time_ratio(0.1, 0.25) == pytest.approx((math.pi + 2 * gam) / (math.pi - 2 * gam), rel=1e-15)
    with pytest.raises(ValueError):
        quick_return_time_ratio(0.3, 0.25)  # a Whitworth drive: the lever turns fully


def test_crank_shaper_against_a_dense_sweep():
    mech = crank_shaper(theta="60 deg")  # crank 0.1 about O2 = (0, 0.25), lever pivot O4 = (0, 0)
    a, d = _dist(mech, "O2", "A"), _dist(mech, "O2", "O4")
    L, l, h = _dist(mech, "O4", "B"), _dist(mech, "B", "C"), _joint(mech, "C").at[1]
    lim = crank_shaper_limit_positions(a, d, L, l, h)
    assert lim.time_ratio == pytest.approx(quick_return_time_ratio(0.1, 0.25), rel=1e-10)
    assert lim.stroke == pytest.approx(2 * 0.6 * 0.1 / 0.25, rel=1e-10)  # 2 L sin(gamma)
    full = solve_sweep(mech, _cycle(mech, 36001))
    assert full.success
    lever = full.body_state("lever")
    w = lever["omega"]
    crank = mech.drivers[0].motion.start + mech.drivers[0].motion.speed * full.t
    # crank angles where the lever turns back, from the sign changes of its speed (linear interpolation)
    k = np.nonzero(np.sign(w[:-1]) != np.sign(w[1:]))[0]
    assert len(k) == 2
    th = crank[k] - w[k] * (crank[k + 1] - crank[k]) / (w[k + 1] - w[k])
    got = sorted(np.mod(th, 2 * math.pi))
    np.testing.assert_allclose(got, sorted(lim.crank_angles), atol=1e-7)
    travel = got[1] - got[0]
    assert max(travel, 2 * math.pi - travel) / min(travel, 2 * math.pi - travel) == pytest.approx(
        lim.time_ratio, rel=1e-6
    )
    assert lever["angle"].min() == pytest.approx(lim.lever_angles[0], abs=1e-8)
    assert lever["angle"].max() == pytest.approx(lim.lever_angles[1], abs=1e-8)
    ram = full.point_at("ram", _joint(mech, "C").at)[0][:, 0]
    assert np.ptp(ram) == pytest.approx(lim.stroke, abs=1e-8)
    # exactly at the limits: the lever stops, at the closed-form angle
    res = solve_sweep(mech, [_t_at(mech, x) for x in lim.crank_angles])
    assert np.all(np.abs(res.body_state("lever")["omega"]) <= 1e-9 * np.abs(w).max())
    np.testing.assert_allclose(res.body_state("lever")["angle"], lim.lever_angles, atol=1e-12)
    np.testing.assert_allclose(res.point_at("ram", _joint(mech, "C").at)[0][:, 0], lim.ram_x, atol=1e-12)


# ------------------------------------------------------------ transmission angle


@pytest.mark.parametrize("assembly", [None, {"B": "mirrored"}], ids=["open", "crossed"])
def test_term_example_1_transmission_angle(assembly):
    mech = load_mechanism(EX / "four_bar.yaml")  # 30 deg crank; seeds/001 prints mu = 67.9 on both branches
    res = solve_sweep(mech, [0.0], assembly=assembly)
    ta = transmission_angles(res)
    assert list(ta) == ["B"] and ta["B"].kind == "RRR" and ta["B"].bodies == ("coupler", "rocker")
    assert math.degrees(ta["B"].mu[0]) == pytest.approx(67.9, abs=0.05)
    assert math.degrees(ta["B"].mu[0]) == pytest.approx(67.8886, abs=1e-4)
    th3, th4 = res.body_state("coupler")["angle"][0], res.body_state("rocker")["angle"][0]
    assert ta["B"].mu[0] == pytest.approx(abs(_wrapdiff(th4, th3)), abs=1e-12)


def test_four_bar_transmission_over_a_turn():
    # the seed crank-rocker: mu is extreme with the crank along the ground line, cos(mu) = (b^2 + c^2 - d^2) / 2bc
    mech = four_bar(10, 4, 8, 7, theta=0.0)
    t = _cycle(mech, 3601)
    res = solve_sweep(mech, t)
    tb = transmission_angles(res)["B"]
    assert tb.min == pytest.approx(math.acos((64 + 49 - 36) / 112), abs=1e-12)
    assert tb.max == pytest.approx(math.acos((64 + 49 - 196) / 112), abs=1e-12)
    assert abs(_wrapdiff(tb.input_at_min[0], 0.0)) < 1e-12
    assert tb.input_at_max[0] == pytest.approx(math.pi, abs=1e-12)
    assert not tb.outside and tb.outside_ranges == []  # 46.6 to 137.8 deg
    np.testing.assert_allclose(np.sin(tb.mu), res.singularity, atol=1e-12)
    # the rate is the time derivative of mu
    np.testing.assert_allclose(np.gradient(tb.mu, t)[1:-1], tb.rate[1:-1], atol=2e-3 * np.abs(tb.rate).max())
    # a drag link with a poor transmission angle is flagged, with the input ranges where it is poor
    res2 = solve_sweep(four_bar(2, 7, 9, 6, theta=0.0), t)
    t2 = transmission_angles(res2)["B"]
    assert t2.outside and t2.outside_ranges
    lo, hi = t2.good
    for r in t2.outside_ranges:
        seg = t2.mu[r["start"] : r["stop"] + 1]
        assert np.all((seg < lo) | (seg > hi))
        for k in (r["start"] - 1, r["stop"] + 1):
            if 0 <= k < len(t2.mu):
                assert lo <= t2.mu[k] <= hi
        assert r["inputs"].shape == (2, 1)


def test_slider_crank_transmission_angle_is_90_minus_the_rod_angle():
    mech = slider_crank(crank="4 in", rod="8 in", offset="3 in", theta="30 deg")
    res = solve_sweep(mech, _cycle(mech, 1441))
    tb = transmission_angles(res)["B"]
    assert tb.kind == "RRP" and tb.bodies == ("rod", "slider")
    th3 = res.body_state("rod")["angle"]
    np.testing.assert_allclose(tb.mu, math.pi / 2 - th3, atol=1e-12)
    assert math.degrees(tb.mu[0]) == pytest.approx(90 - 7.18076, abs=1e-5)  # Term Example 2: theta3 = 7.2 deg
    np.testing.assert_allclose(np.sin(tb.mu), res.singularity, atol=1e-12)
    # the rod is steepest (90 deg - asin((h + r2) / r3)) with the crank straight up, at 28.96 deg: flagged
    assert tb.min == pytest.approx(math.pi / 2 - math.asin(7 / 8), abs=1e-6)
    assert tb.outside and all(r["worst"] < math.radians(40) for r in tb.outside_ranges)


# --------------------------------------------------------------------- toggles


def test_toggle_of_the_seed_double_rocker_to_1e_9():
    mech = four_bar(10, 6, 8, 7, theta=0.0)
    t = _cycle(mech, 361)
    res = solve_sweep(mech, t)
    exact = math.acos(-89 / 120)  # 137.8736 deg
    found = find_toggle_positions(res)
    assert [p.kind for p in found] == ["assembly limit", "assembly limit"]
    got = [p.inputs[0] for p in found]
    assert abs(_wrapdiff(got[0], exact)) < 1e-9 and abs(_wrapdiff(got[1], -exact)) < 1e-9
    # directly, between the two samples where the status changes
    k = int(np.nonzero(res.status[:-1] != res.status[1:])[0][0])
    tp = toggle_positions(mech, t[k], t[k + 1])
    assert abs(tp.inputs[0] - exact) < 1e-9 and tp.key == "B" and abs(tp.margin) < 1e-12
    assert math.degrees(tp.inputs[0]) == pytest.approx(137.8736, abs=1e-4)
    # just inside the limit it assembles, just outside it does not
    s = solve_sweep(mech, [tp.t - 1e-9, tp.t + 1e-9]).status
    assert s[0] < 2 <= s[1]


def test_toggle_of_a_change_point_is_a_singular_dip():
    # change-point crank-rocker 8, 4, 10, 6: coupler and rocker fold into line at crank angle 0
    mech = four_bar(8, 4, 10, 6, theta="30 deg")
    mo = mech.drivers[0].motion
    tp = toggle_positions(mech, _t_at(mech, -0.05), _t_at(mech, -0.05) + 0.1 / mo.speed)
    assert tp.kind == "singular"
    assert tp.inputs[0] % (2 * math.pi) == pytest.approx(0.0, abs=1e-6) or tp.inputs[0] % (
        2 * math.pi
    ) == pytest.approx(2 * math.pi, abs=1e-6)
    assert abs(tp.margin) < 1e-9


def test_toggles_of_a_grashof_double_rocker_match_the_grashof_limits():
    # 9, 6, 2, 7: the crank rocks in two mirror-image intervals, limited by extended and folded dyads
    mech = four_bar(9, 6, 2, 7, theta="45 deg")
    res = solve_sweep(mech, _cycle(mech, 721))
    found = find_toggle_positions(res)
    want = classify_four_bar(9, 6, 2, 7).input_limits
    assert len(found) == len(want) == 4
    got = np.sort(np.angle(np.exp(1j * np.array([p.inputs[0] for p in found]))))
    np.testing.assert_allclose(got, np.sort(want), atol=1e-9)


def test_toggle_by_newton_singularity_measure():
    mech = four_bar(10, 6, 8, 7, theta=0.0)
    lim = math.acos(-89 / 120)
    tp = toggle_positions(mech, _t_at(mech, lim - 0.01), _t_at(mech, lim + 0.01), method="newton")
    assert tp.kind == "assembly limit" and tp.key is None
    assert abs(tp.inputs[0] - lim) < 1e-8
