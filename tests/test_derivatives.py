"""Velocities are derivatives of positions, accelerations of velocities: central differences
on every catalogue mechanism, with both solvers."""

from __future__ import annotations

import numpy as np
import pytest

from kinematica.kinematics import dyad_plan, solve_sweep
from kinematica.kinematics.results import point_kinematics
from kinematica.model.catalogue import CATALOGUE


def _times(mech, n=24):
    from kinematica.model import analysis_duration

    T = analysis_duration(mech)
    return np.linspace(0.05 * T, 0.95 * T, n)


def _methods(mech):
    return ["dyads", "newton"] if dyad_plan(mech) is not None else ["newton"]


def _rel_err(num, ana):
    scale = np.max(np.abs(ana)) + 1e-30
    return np.max(np.abs(num - ana)) / scale


@pytest.mark.parametrize("name", sorted(CATALOGUE))
def test_rates_are_derivatives(name):
    mech = CATALOGUE[name]()
    t = _times(mech)
    h = 1e-5 * (t[-1] - t[0])
    for method in _methods(mech):
        r0 = solve_sweep(mech, t, method=method)
        rp = solve_sweep(mech, t + h, method=method)
        rm = solve_sweep(mech, t - h, method=method)
        assert r0.success and rp.success and rm.success
        dq = rp.q - rm.q
        dq[:, 2::3] = np.angle(np.exp(1j * dq[:, 2::3]))  # rotations modulo 2 pi
        assert _rel_err(dq / (2 * h), r0.qd) <= 1e-6, method
        assert _rel_err((rp.qd - rm.qd) / (2 * h), r0.qdd) <= 1e-6, method
        # named points too (their rates come from the body rates)
        for p in mech.points:
            pp, _, _ = point_kinematics(rp.q, rp.qd, rp.qdd, p.body, p.local)
            pm, _, _ = point_kinematics(rm.q, rm.qd, rm.qdd, p.body, p.local)
            _, v0, a0 = point_kinematics(r0.q, r0.qd, r0.qdd, p.body, p.local)
            if np.max(np.abs(v0)) > 0:
                assert _rel_err((pp - pm) / (2 * h), v0) <= 1e-6, p.name


@pytest.mark.parametrize("name", sorted(n for n in CATALOGUE if n != "scissor_lift"))
def test_dyads_agree_with_newton(name):
    """The closed-form groups and the general Newton solver agree to round-off over a full cycle."""
    mech = CATALOGUE[name]()
    t = np.linspace(0, 1, 361)
    a = solve_sweep(mech, t, method="dyads")
    b = solve_sweep(mech, t, method="newton")
    dq = a.q - b.q
    dq[:, 2::3] = np.angle(np.exp(1j * dq[:, 2::3]))
    assert np.max(np.abs(dq)) <= 1e-12
    assert np.max(np.abs(a.qd - b.qd)) <= 1e-10 * max(1.0, np.max(np.abs(a.qd)))
    assert np.max(np.abs(a.qdd - b.qdd)) <= 1e-9 * max(1.0, np.max(np.abs(a.qdd)))
