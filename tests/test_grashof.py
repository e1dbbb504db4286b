"""Grashof classification of four-bars (kinematics/grashof.py), checked against the seeds and the solver."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from kinematica.kinematics import solve_sweep
from kinematica.kinematics.grashof import classify_four_bar
from kinematica.model.catalogue import four_bar

# (ground, crank, coupler, rocker), kind, Barker code, grashof, input full, output full, coupler full.
# Each block is one set of four lengths with every link in turn as the ground (the cyclic
# inversions), so the classes must follow the inversion rules.
TABLE = [
    # Grashof, s = 2, l = 9: 11 < 13
    ((2, 7, 9, 6), "double-crank", "GCCC", True, True, True, True),
    ((7, 9, 6, 2), "rocker-crank", "GRRC", True, False, True, False),
    ((9, 6, 2, 7), "double-rocker", "GRCR", True, False, False, True),
    ((6, 2, 7, 9), "crank-rocker", "GCRR", True, True, False, False),
    # non-Grashof, s = 6, l = 10: 16 > 15 (seeds/001 Example 1 and its inversions)
    ((10, 6, 8, 7), "triple-rocker (longest: ground)", "RRR1", False, False, False, False),
    ((6, 8, 7, 10), "triple-rocker (longest: rocker)", "RRR4", False, False, False, False),
    ((8, 7, 10, 6), "triple-rocker (longest: coupler)", "RRR3", False, False, False, False),
    ((7, 10, 6, 8), "triple-rocker (longest: crank)", "RRR2", False, False, False, False),
    # change point, s = 4, l = 10: 14 = 14
    ((4, 10, 6, 8), "change point double-crank", "SCCC", None, True, True, True),
    ((10, 6, 8, 4), "change point rocker-crank", "SRRC", None, False, True, False),
    ((6, 8, 4, 10), "change point double-rocker", "SRCR", None, False, False, True),
    ((8, 4, 10, 6), "change point crank-rocker", "SCRR", None, True, False, False),
    # two equal pairs (S2X): parallelograms, deltoids (kites), rhombus
    ((10, 4, 10, 4), "parallelogram double-crank", "S2X", None, True, True, False),
    ((4, 10, 4, 10), "parallelogram double-crank", "S2X", None, True, True, True),
    ((10, 10, 4, 4), "deltoid rocker-crank", "S2X", None, False, True, True),
    ((10, 4, 4, 10), "deltoid crank-rocker", "S2X", None, True, False, True),
    ((4, 4, 10, 10), "deltoid double-crank", "S2X", None, True, True, True),
    ((4, 10, 10, 4), "deltoid double-crank", "S2X", None, True, True, True),
    ((5, 5, 5, 5), "rhombus double-crank", "S2X", None, True, True, True),
]


@pytest.mark.parametrize("lengths, kind, code, grashof, inp, out, cpl", TABLE, ids=[str(r[0]) for r in TABLE])
def test_classification_table(lengths, kind, code, grashof, inp, out, cpl):
    c = classify_four_bar(*lengths)
    assert (c.kind, c.barker, c.grashof) == (kind, code, grashof)
    assert (c.input_turns_fully, c.output_turns_fully, c.coupler_turns_fully) == (inp, out, cpl)
    assert c.joint_turns_fully["O2"] == inp and c.joint_turns_fully["O4"] == out
    # scale invariance (SI floats of any size)
    c2 = classify_four_bar(*(0.0254 * x for x in lengths))
    assert (c2.kind, c2.barker, c2.grashof) == (kind, code, grashof)
    np.testing.assert_allclose(c2.input_limits, c.input_limits, atol=1e-12)


def test_grashof_shortest_link_turns_fully_relative_to_all():
    # Grashof: the two joints at the shortest link turn fully, the other two do not
    for lengths, joints in (
        ((2, 7, 9, 6), {"O2", "O4"}),
        ((6, 2, 7, 9), {"O2", "A"}),
        ((9, 6, 2, 7), {"A", "B"}),
        ((7, 9, 6, 2), {"B", "O4"}),
    ):
        c = classify_four_bar(*lengths)
        assert {j for j, full in c.joint_turns_fully.items() if full} == joints
    # non-Grashof: no joint turns fully
    assert not any(classify_four_bar(10, 6, 8, 7).joint_turns_fully.values())


def test_seed_example_1_double_rocker_limits():
    # seeds/001 "Grashof's Law" Example 1: r1 = 10, r2 = 6, r3 = 8, r4 = 7: L + S > P + Q (16 > 15)
    c = classify_four_bar(10, 6, 8, 7)
    assert c.grashof is False and not c.input_turns_fully
    arg = (10**2 + 6**2 - (8 + 7) ** 2) / (2 * 10 * 6)
    assert arg == pytest.approx(-0.741667, abs=1e-6)  # printed acos[-0.742]
    assert c.input_limits == pytest.approx((-math.acos(arg), math.acos(arg)), abs=1e-15)
    assert math.degrees(c.input_limits[1]) == pytest.approx(137.87, abs=0.005)  # printed 137.9, +-137.87
    assert c.input_limit_kinds == ("extended", "extended")  # coupler and rocker stretched out
    assert c.input_ranges == (c.input_limits,)


def test_seed_example_2_crank_rocker_has_no_joint_limits():
    # Example 2: r1 = 10, r2 = 4: 14 < 15, a crank-rocker; the limit formula gives acos[-1.3625] (undefined)
    c = classify_four_bar(10, 4, 8, 7)
    assert (c.kind, c.grashof, c.input_turns_fully) == ("crank-rocker", True, True)
    assert (10**2 + 4**2 - 15**2) / (2 * 10 * 4) == pytest.approx(-1.3625)
    assert c.input_limits == () and c.input_ranges == ((-math.pi, math.pi),)
    assert c.input_assembles(np.linspace(-7, 7, 101)).all()


@pytest.mark.parametrize("bad", [(0, 1, 1, 1), (-1, 2, 2, 2), (10, 1, 2, 3), (6, 1, 2, 3), (math.nan, 1, 1, 1)])
def test_impossible_lengths_are_refused(bad):
    with pytest.raises(ValueError):
        classify_four_bar(*bad)


# ------------------------------------------------------------ against the solver


def _sweep(lengths, branch, n=4001):
    """Sweep the catalogue four-bar over one crank turn; crank angles (rad, from O2 -> O4) and result."""
    c = classify_four_bar(*lengths)
    lo, hi = c.input_ranges[0]
    th0 = 1.0 if c.input_turns_fully else lo + 0.37 * (hi - lo)  # a sketch pose that assembles
    mech = four_bar(*lengths, theta=th0, branch=branch)
    mo = mech.drivers[0].motion
    t = np.linspace(0.0, 2 * math.pi / mo.speed, n)
    res = solve_sweep(mech, t)
    return c, mo.start + mo.speed * t, res


def _near_limits(c, theta, tol=1e-9):
    near = np.zeros(theta.shape, dtype=bool)
    for lim in c.input_limits:
        near |= np.abs(np.angle(np.exp(1j * (theta - lim)))) < tol
    return near


def _check_against_sweep(lengths, branch, n=4001):
    c, theta, res = _sweep(lengths, branch, n)
    ok = res.status < 2
    pred = c.input_assembles(theta)
    judged = ~_near_limits(c, theta)
    assert np.array_equal(ok[judged], pred[judged]), f"{lengths}: assembled samples differ from the prediction"
    if c.input_turns_fully:
        assert ok.all()
    rocker = res.body_state("rocker")["angle"]
    # every assembled rocker angle lies inside the predicted output ranges
    assert c.output_assembles(rocker[ok], tol=1e-9).all()
    return c, theta, res, ok, rocker


@pytest.mark.parametrize("branch", ["open", "crossed"])
@pytest.mark.parametrize("row", TABLE, ids=[str(r[0]) for r in TABLE])
def test_assembled_samples_are_exactly_those_inside_the_limits(row, branch):
    c, theta, res, ok, rocker = _check_against_sweep(row[0], branch)
    if not c.input_turns_fully:
        # the sampled range reaches the limits to within one sample step
        step = theta[1] - theta[0]
        rel = np.mod(theta[ok] - c.input_ranges[0][0] + 1e-9, 2 * math.pi) - 1e-9
        assert rel.min() < step + 1e-9
    if c.input_turns_fully and c.grashof is not None:
        # a full crank turn moves the rocker through 2 pi exactly when the output turns fully.  (At a
        # change point the sweep, which keeps each dyad on one side of its line, may switch circuits.)
        advance = abs(rocker[-1] - rocker[0])
        assert advance == pytest.approx(2 * math.pi if c.output_turns_fully else 0.0, abs=1e-9)
        coupler = res.body_state("coupler")["angle"]
        assert abs(coupler[-1] - coupler[0]) == pytest.approx(2 * math.pi if c.coupler_turns_fully else 0.0, abs=1e-9)


def test_the_seed_double_rocker_stops_at_137_87_degrees_in_the_sweep():
    c, theta, res, ok, _ = _check_against_sweep((10, 6, 8, 7), "open", n=36001)
    lim = math.acos(-89 / 120)
    th = np.angle(np.exp(1j * theta))
    assert np.abs(th[ok]).max() <= lim
    assert np.abs(th[ok]).max() > lim - math.radians(0.01)
    assert np.abs(th[~ok]).min() > lim


# ------------------------------------------------------------------ properties

lengths = st.tuples(*[st.floats(0.5, 10.0) for _ in range(4)])


def _usable(L):
    srt = sorted(L)
    if srt[3] > 0.97 * (srt[0] + srt[1] + srt[2]):
        return False  # nearly flat: poorly conditioned sketch
    return abs(srt[0] + srt[3] - srt[1] - srt[2]) > 0.02 * sum(L)  # clear of the change point


@settings(max_examples=40, deadline=None)
@given(lengths)
def test_rules_agree_with_the_exact_geometry(L):
    assume(_usable(L))
    c = classify_four_bar(*L)
    s = min(range(4), key=lambda k: L[k])
    names = ("ground", "crank", "coupler", "rocker")
    if c.grashof:
        assert c.shortest == (names[s],)
        assert c.input_turns_fully == (names[s] in ("ground", "crank"))
        assert c.output_turns_fully == (names[s] in ("ground", "rocker"))
        # exactly the two joints at the shortest link turn fully
        at = {"ground": {"O2", "O4"}, "crank": {"O2", "A"}, "coupler": {"A", "B"}, "rocker": {"B", "O4"}}
        assert {j for j, f in c.joint_turns_fully.items() if f} == at[names[s]]
    else:
        assert not any(c.joint_turns_fully.values()) and c.kind.startswith("triple-rocker")
    # mirror image: reading the loop the other way round swaps crank and rocker
    m = classify_four_bar(L[0], L[3], L[2], L[1])
    assert (m.input_turns_fully, m.output_turns_fully) == (c.output_turns_fully, c.input_turns_fully)
    # ... and the mirror's input limits are this linkage's output limits (both measured from O2 -> O4
    # at their own pivot: theta2' = pi - theta4 seen from the far side)
    np.testing.assert_allclose(
        sorted(np.mod(m.input_limits, 2 * math.pi)),
        sorted(np.mod(math.pi - np.array(c.output_limits), 2 * math.pi)),
        atol=1e-9,
    )


@settings(max_examples=40, deadline=None)
@given(lengths, st.sampled_from(["open", "crossed"]))
def test_prediction_matches_the_sweep_for_random_linkages(L, branch):
    assume(_usable(L))
    c, theta, res, ok, rocker = _check_against_sweep(L, branch, n=2001)
    if c.input_turns_fully:
        advance = abs(rocker[-1] - rocker[0])
        assert advance == pytest.approx(2 * math.pi if c.output_turns_fully else 0.0, abs=1e-8)
