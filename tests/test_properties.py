"""Properties over many random valid four-bars and slider-cranks (hypothesis): loop closure
holds over full sweeps and no sweep flips its assembly branch."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import assume, given
from hypothesis import strategies as st

from kinematica.kinematics import evaluate_constraints, solve_sweep
from kinematica.model.catalogue import four_bar, slider_crank

length = st.floats(0.2, 5.0, allow_nan=False)


def _check_closure(mech, res):
    phi, _, _, _ = evaluate_constraints(mech, res.q, res.t, drivers=True, need_jac=False)
    assert np.max(np.abs(phi)) <= 1e-10 * mech.characteristic_length


side = st.floats(1.0, 5.0, allow_nan=False)


@given(
    g=side,
    b=side,
    c=side,
    frac=st.floats(0.05, 0.95),
    theta=st.floats(0, 360),
    ga=st.floats(-180, 180),
    branch=st.sampled_from(["open", "crossed"]),
    method=st.sampled_from(["dyads", "newton"]),
)
def test_random_crank_rockers_close_and_keep_their_branch(g, b, c, frac, theta, ga, branch, method):
    # a Grashof crank-rocker built directly: the crank a is shortest and a + l < p + q (by a margin,
    # away from change points), so the crank turns fully
    l = max(g, b, c)
    room = min(min(g, b, c), (g + b + c - l) - l - 0.02 * l)
    assume(room > 0.05)
    a = frac * room
    mech = four_bar(g, a, b, c, ground_angle=math.radians(ga), theta=math.radians(theta), branch=branch)
    res = solve_sweep(mech, np.linspace(0, 1, 241), method=method)
    assert res.success
    _check_closure(mech, res)
    A, _, _ = res.point_state("A")
    B, _, _ = res.point_state("B")
    O4 = np.array(mech.joints[1].at)
    side = np.sign((O4[0] - A[:, 0]) * (B[:, 1] - A[:, 1]) - (O4[1] - A[:, 1]) * (B[:, 0] - A[:, 0]))
    assert np.all(side == (1 if branch == "open" else -1))


@given(
    a=length,
    b=length,
    e=st.floats(-2.0, 2.0),
    theta=st.floats(0, 360),
    branch=st.sampled_from(["right", "left"]),
    method=st.sampled_from(["dyads", "newton"]),
)
def test_random_slider_cranks_close_and_keep_their_branch(a, b, e, theta, branch, method):
    assume(a + abs(e) < 0.95 * b)  # the crank turns fully
    mech = slider_crank(a, b, e, theta=math.radians(theta), branch=branch)
    res = solve_sweep(mech, np.linspace(0, 1, 241), method=method)
    assert res.success
    _check_closure(mech, res)
    A, _, _ = res.point_state("A")
    B, _, _ = res.point_state("B")
    assert np.all(np.sign(B[:, 0] - A[:, 0]) == (1 if branch == "right" else -1))
    np.testing.assert_allclose(B[:, 1], e, atol=1e-10)
