"""Numerical failures: located messages for single poses, status flags inside sweeps."""

from __future__ import annotations

import math

import numpy as np
import pytest

from kinematica import AssemblyError, KinematicaError, compile_mechanism, solve_sweep
from kinematica.kinematics import NEAR_SINGULAR, NOT_ASSEMBLED, OK, assemble, solve_pose
from kinematica.model import spec_from_data
from kinematica.model.catalogue import four_bar


def test_newton_failure_names_the_time_input_and_residual():
    mech = four_bar(10, 6, 8, 7, theta=0.0)  # a double-rocker: 137.87 deg < theta < 222.13 deg is unreachable
    t = 0.5  # crank at 180 deg
    with pytest.raises(AssemblyError) as e:
        assemble(mech, t)
    msg = str(e.value)
    assert "t = 0.5 s" in msg and "crank = 180 deg" in msg and "largest residual" in msg and " in joint " in msg
    assert e.value.time == t and e.value.residual > 0


@pytest.mark.parametrize("method", ["dyads", "newton"])
def test_single_pose_that_cannot_assemble_raises(method):
    mech = four_bar(10, 6, 8, 7, theta=0.0)
    with pytest.raises(AssemblyError, match="crank = 180 deg"):
        solve_pose(mech, 0.5, method=method)


@pytest.mark.parametrize("method", ["dyads", "newton"])
def test_sweep_returns_the_assembled_part_with_status(method):
    mech = four_bar(10, 6, 8, 7, theta=0.0)
    t = np.linspace(0, 1, 361)
    res = solve_sweep(mech, t, method=method)
    theta = np.degrees(res.inputs[:, 0])
    lim = math.degrees(math.acos((36 + 100 - 225) / 120))  # 137.87 deg: coupler and rocker in line
    inside = (theta > lim + 0.5) & (theta < 360 - lim - 0.5)
    outside = (theta < lim - 0.5) | (theta > 360 - lim + 0.5)
    assert np.all(res.status[inside] >= NOT_ASSEMBLED)
    assert np.all(res.status[outside] <= NEAR_SINGULAR)
    assert np.all(np.isnan(res.q[inside])) and np.all(np.isfinite(res.q[outside]))
    assert not res.success and "cannot be assembled" in res.message
    ((a, b, _),) = res.failed_ranges()
    assert theta[a] == pytest.approx(lim, abs=1.0) and theta[b] == pytest.approx(360 - lim, abs=1.0)


def _toggle_four_bar():
    """The double-rocker sketched exactly at its limit: coupler and rocker in line."""
    lim = math.acos((36 + 100 - 225) / 120)
    A = (6 * math.cos(lim), 6 * math.sin(lim))
    O4 = (10.0, 0.0)
    B = tuple(a + 8 / 15 * (o - a) for a, o in zip(A, O4))
    R = lambda a, b, p: {"type": "revolute", "links": [a, b], "at": list(p)}  # noqa: E731
    return compile_mechanism(
        spec_from_data(
            {
                "name": "toggle",
                "bodies": {"crank": None, "coupler": None, "rocker": None},
                "joints": {
                    "O2": R("ground", "crank", (0, 0)),
                    "O4": R("ground", "rocker", O4),
                    "A": R("crank", "coupler", A),
                    "B": R("coupler", "rocker", B),
                },
                "drivers": {
                    "crank": {"type": "angle", "joint": "O2", "motion": {"type": "constant_speed", "speed": 1}}
                },
            }
        )
    )


@pytest.mark.parametrize("method", ["dyads", "newton"])
def test_a_toggle_position_is_flagged(method):
    mech = _toggle_four_bar()
    res = solve_sweep(mech, np.array([-0.2, -0.1, 0.0]), method=method)
    assert res.status[0] == OK and res.status[-1] == NEAR_SINGULAR
    assert res.singularity[-1] < 1e-6 < res.singularity[0]


def test_unknown_method_and_bad_times():
    mech = four_bar()
    with pytest.raises(KinematicaError, match="unknown method"):
        solve_sweep(mech, [0.0], method="magic")
    with pytest.raises(KinematicaError, match="1-dimensional"):
        solve_sweep(mech, np.zeros((2, 2)))
