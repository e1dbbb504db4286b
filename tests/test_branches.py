"""One branch policy for every method: change points, limits, gaps, far sketches.

Each case is driven through its change points over several turns; closed form, dyads and Newton
must give the same continuous answer, report the passages, and have velocities and accelerations
that match finite differences of the positions next to the change points.
"""

import math

import numpy as np
import pytest

from kinematica.kinematics import NEAR_SINGULAR, NOT_ASSEMBLED, solve_positions, solve_sweep
from kinematica.model.catalogue import four_bar

TURNS = 3
TH = np.linspace(0.0, TURNS * 2 * math.pi, TURNS * 360 + 1)  # crank angle, rad: change points on samples

#: name: (ground, crank, coupler, rocker, branch), m
CASES = {
    "parallelogram": (5.0, 2.0, 5.0, 2.0, "open"),
    "antiparallelogram": (5.0, 2.0, 5.0, 2.0, "crossed"),
    "kite": (5.0, 2.0, 2.0, 5.0, "open"),
    "galloway": (2.0, 2.0, 5.0, 5.0, "open"),
}
METHODS = ("closed_form", "dyads", "newton")


def _mech(name):
    g, a, b, c, br = CASES[name]
    return four_bar(g, a, b, c, theta="30 deg", branch=br, speed=1.0)


@pytest.fixture(scope="module")
def solved():
    return {(name, meth): solve_positions(_mech(name), TH, method=meth) for name in CASES for meth in METHODS}


def _angles(res, body):
    return res.body_state(body)["angle"]


@pytest.mark.parametrize("name", list(CASES))
def test_every_method_gives_the_same_continuous_answer(solved, name):
    ref = solved[(name, "closed_form")]
    assert ref.success, ref.message
    sing = ref.status == NEAR_SINGULAR
    for meth in METHODS:
        r = solved[(name, meth)]
        assert r.success and r.method == meth
        assert np.array_equal(r.status, ref.status)
        # continuous rotations: no step larger than the largest true one (no 2 pi jumps, no winding)
        assert np.max(np.abs(np.diff(r.q[:, 2::3], axis=0))) < 0.05
        assert np.all(np.abs(r.q[0, 2::3]) <= math.pi)
        tol_q = np.where(sing, 1e-5, 1e-9)[:, None]  # at a singular pose Newton converges to sqrt(eps)
        assert np.all(np.abs(r.q - ref.q) <= tol_q)
        np.testing.assert_allclose(r.qd, ref.qd, atol=1e-8)
        np.testing.assert_allclose(r.qdd, ref.qdd, atol=1e-7)
        # the passages are reported, the same for every method
        assert [(p.index, p.joint, p.change) for p in r.passages] == [
            (p.index, p.joint, p.change) for p in ref.passages
        ]


def test_parallelogram_stays_a_parallelogram(solved):
    for meth in METHODS:
        r = solved[("parallelogram", meth)]
        crank, rocker, coupler = (_angles(r, b) for b in ("crank", "rocker", "coupler"))
        np.testing.assert_allclose(rocker - rocker[0], crank - crank[0], atol=1e-5)  # rocker turns with the crank
        np.testing.assert_allclose(coupler, coupler[0], atol=1e-5)  # the coupler translates
        np.testing.assert_allclose(r.body_state("rocker")["omega"], 1.0, atol=1e-8)
        np.testing.assert_allclose(
            r.body_state("rocker")["alpha"], 0.0, atol=1e-7
        )  # no 1e9 rad/s² beside a change point
        # two change points per turn (crank along the ground), each reported
        cp = [p for p in r.passages if p.kind == "change point"]
        assert len(cp) == 2 * TURNS - 1 and all(p.joint == "B" for p in cp)
        assert (r.status == NEAR_SINGULAR).sum() == 2 * TURNS + 1


def test_galloway_turns_the_rocker_once_per_two_crank_turns(solved):
    for meth in METHODS:
        r = solved[("galloway", meth)]
        rocker = _angles(r, "rocker")
        np.testing.assert_allclose(rocker[-1] - rocker[0], TURNS * math.pi, atol=1e-6)
        assert np.isfinite(r.q).all()  # the fold (crank pin on the rocker's pivot) is assembled


def test_kite_and_antiparallelogram_make_full_turns(solved):
    for name in ("kite", "antiparallelogram"):
        r = solved[(name, "dyads")]
        assert np.isfinite(r.qdd).all() and np.max(np.abs(r.qdd)) < 20.0


@pytest.mark.parametrize("name", list(CASES))
@pytest.mark.parametrize("meth", METHODS)
def test_finite_differences_next_to_change_points(solved, name, meth):
    r = solved[(name, meth)]
    h = TH[1] - TH[0]
    q = r.q.copy()
    q[:, 2::3] = np.unwrap(q[:, 2::3], axis=0)
    fd1 = (q[2:] - q[:-2]) / (2 * h)
    fd2 = (q[2:] - 2 * q[1:-1] + q[:-2]) / h**2
    k = np.arange(1, len(TH) - 1)
    # next to the singular samples (but not at them: there qd is the smooth limit, checked above)
    sing = np.nonzero(r.status == NEAR_SINGULAR)[0]
    near = np.isin(k, np.concatenate([sing + 2, sing - 2, sing + 3, sing - 3]))
    assert near.any()
    np.testing.assert_allclose(fd1[near], r.qd[k[near]], atol=2e-3 * np.max(np.abs(r.qd)))
    np.testing.assert_allclose(fd2[near], r.qdd[k[near]], atol=5e-3 * max(1.0, np.max(np.abs(r.qdd))))


def test_four_bar_units_agree_with_closed_form():
    """catalogue.four_bar's theta with a unit string and closed_form's radians describe one pose."""
    from kinematica.kinematics.closed_form import four_bar as cf_four_bar

    m = four_bar(5.0, 2.0, 4.0, 3.0, theta=f"{math.radians(40.0)} rad", speed=1.0)
    r = solve_positions(m, math.radians(40.0))
    s = cf_four_bar(5.0, 2.0, 4.0, 3.0, math.radians(40.0), 1.0, 0.0, branch="open")
    np.testing.assert_allclose(r.body_state("rocker")["angle"][0] + 0, s.theta4 + 0 - 0, atol=1e-12)


def test_double_rocker_driven_past_its_limits():
    """Grashof double rocker, input driven round: gaps where it cannot assemble, every method resumes on
    the requested mode after each gap and says so."""
    m = four_bar(3.0, 2.5, 1.0, 2.0, theta="60 deg", speed=1.0)
    th = np.linspace(0.0, 2 * 2 * math.pi, 721)
    out = {meth: solve_positions(m, th, method=meth) for meth in METHODS}
    ref = out["closed_form"]
    assert (ref.status >= NOT_ASSEMBLED).any() and (ref.status < NOT_ASSEMBLED).any()
    res_ref = [p for p in ref.passages if p.kind == "resumed"]
    assert res_ref and all(p.modes == {"B": "as_sketched"} for p in res_ref)
    for meth, r in out.items():
        assert np.array_equal(r.status >= NOT_ASSEMBLED, ref.status >= NOT_ASSEMBLED), meth
        ok = r.status < NOT_ASSEMBLED
        np.testing.assert_allclose(r.q[ok], ref.q[ok], atol=1e-6)
        assert [(p.index, p.modes) for p in r.passages if p.kind == "resumed"] == [(p.index, p.modes) for p in res_ref]
        assert "resumed" in r.message


def test_newton_from_a_sketch_far_from_the_first_sample():
    """Sketched at 30 deg, the sweep starts 200 deg away: Newton lands on the sketch's branch (as the
    closed form), for the requested mode and for the mirrored one."""
    m = four_bar(3.0, 1.0, 3.5, 2.5, theta="30 deg", speed=1.0)
    th = math.radians(230.0) + np.linspace(0.0, 2 * math.pi, 181)
    for asm in (None, {"B": "mirrored"}):
        ref = solve_positions(m, th, method="closed_form", assembly=asm)
        r = solve_positions(m, th, method="newton", assembly=asm)
        assert r.success
        np.testing.assert_allclose(r.q, ref.q, atol=1e-9)
        assert np.all(r.modes == ref.modes)


def test_solve_positions_batches_and_rates():
    m = four_bar(3.0, 1.0, 3.5, 2.5, theta="30 deg", speed=1.0)
    th = np.linspace(0.0, 2 * math.pi, 37)
    batch = np.stack([th, th + 0.1])
    r = solve_positions(m, batch, rates=2.0, rates2=0.5)
    assert r.q.shape == (2, 37, m.nq) and r.status.shape == (2, 37)
    one = solve_positions(m, th + 0.1, rates=2.0, rates2=0.5)
    np.testing.assert_allclose(r.q[1], one.q, atol=1e-14)
    np.testing.assert_allclose(r.qd[1], one.qd, atol=1e-12)
    # qd = dq/dtheta * rate; qdd = d2q/dtheta2 * rate^2 + dq/dtheta * rate2
    unit = solve_positions(m, th + 0.1)
    np.testing.assert_allclose(one.qd, 2.0 * unit.qd, atol=1e-12)
    np.testing.assert_allclose(one.qdd, 4.0 * unit.qdd + 0.5 * unit.qd, atol=1e-10)
    # solve_sweep is solve_positions at the motions' values
    s = solve_sweep(m, th)  # speed 1 rad/s from the sketch angle
    np.testing.assert_allclose(s.q, solve_positions(m, th + math.radians(30.0)).q, atol=1e-13)


def test_parallelogram_simulate_matches():
    """simulate (the crank prescribed) keeps the parallelogram through its change points: its positions
    at the sample times match solve_sweep's."""
    import dataclasses

    from kinematica.dynamics import simulate

    m = four_bar(5.0, 2.0, 5.0, 2.0, theta="30 deg", speed=1.0)
    # the catalogue gives no masses; dynamics needs them (the kinematics does not depend on them)
    m = dataclasses.replace(m, bodies=tuple(dataclasses.replace(b, mass=1.0, inertia=0.1) for b in m.bodies))
    t = np.linspace(0.0, 2 * 2 * math.pi, 145)
    sim = simulate(m, float(t[-1]), prescribed=["crank"], t_eval=t)
    r = solve_sweep(m, t)
    q = sim.q.copy()
    q[:, 2::3] = np.unwrap(q[:, 2::3], axis=0)
    q[:, 2::3] -= 2 * math.pi * np.round(q[:1, 2::3] / (2 * math.pi))
    np.testing.assert_allclose(q, r.q, atol=1e-6)
