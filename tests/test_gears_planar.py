"""The gear joint in the planar solver: exact Jacobian and gamma, Willis agreement, a geared five-bar."""

import math

import numpy as np
import pytest

from kinematica import load_mechanism
from kinematica.gears.planar import geared_five_bar, planetary_train
from kinematica.gears.trains import PlanetaryTrain
from kinematica.kinematics import constraints as C
from kinematica.kinematics import solve_sweep
from kinematica.kinematics.mobility import mobility

RPM = 2 * math.pi / 60


@pytest.mark.parametrize(
    "build", [lambda: planetary_train(), lambda: planetary_train(fixed="sun"), lambda: geared_five_bar()]
)
def test_jacobian_and_gamma_by_finite_differences(build):
    mech = build()
    rng = np.random.default_rng(3)
    q = mech.sketch_q() + rng.normal(size=mech.nq) * 0.01
    qd = rng.normal(size=mech.nq)
    _, J, _, g = C.evaluate(mech, q, 0.0, qd, need_gamma=True)
    h = 1e-6
    Jfd = np.stack(
        [
            (C.evaluate(mech, q + h * e, 0.0)[0] - C.evaluate(mech, q - h * e, 0.0)[0]) / (2 * h)
            for e in np.eye(mech.nq)
        ],
        axis=1,
    )
    assert np.allclose(J, Jfd, atol=1e-7 * max(1.0, np.abs(J).max()))

    def jqd(qq):
        return C.evaluate(mech, qq, 0.0)[1] @ qd

    gfd = -(jqd(q + h * qd) - jqd(q - h * qd)) / (2 * h)
    assert np.allclose(g, gfd, atol=1e-6 * max(1.0, np.abs(g).max()))


def test_planetary_by_the_planar_solver_agrees_with_willis():
    mech = planetary_train(32, 20, 72, module="2 mm", arm_speed="18 rpm")
    assert mobility(mech).numerical == 1 and mobility(mech).gruebler == 1
    t = np.linspace(0.0, 5.0, 101)  # 1.5 arm turns: the line of centres goes round
    res = solve_sweep(mech, t, method="newton")
    assert np.all(res.status == 0)
    w = PlanetaryTrain(32, 20, 72).speeds(ring=0.0, arm=18.0)
    assert np.allclose(res.body_state("arm")["omega"] / RPM, 18.0)
    assert np.allclose(res.body_state("sun")["omega"] / RPM, w["sun"])  # 58.5 rpm, with the arm
    assert np.allclose(res.body_state("planet")["omega"] / RPM, w["planet"])  # -46.8 rpm, against it
    assert np.allclose(res.body_state("sun")["alpha"], 0.0, atol=1e-9)
    # positions too: the sun has turned 58.5/18 times as far as the arm
    arm = res.body_state("arm")["angle"] - res.body_state("arm")["angle"][0]
    sun = res.body_state("sun")["angle"] - res.body_state("sun")["angle"][0]
    assert np.allclose(sun, arm * 58.5 / 18.0, atol=1e-9)
    # auto falls back on Newton for gear joints and gives the same
    assert np.allclose(solve_sweep(mech, t).body_state("sun")["omega"], res.body_state("sun")["omega"])


def test_planetary_with_three_planets_redundant_but_solved():
    mech = planetary_train(32, 20, 72, n_planets=2)
    res = solve_sweep(mech, np.linspace(0, 2, 21), method="newton")
    assert np.allclose(res.body_state("planet2")["omega"] / RPM, -46.8)


def test_geared_five_bar():
    mech = geared_five_bar(r2="24 mm", ground="60 mm")
    assert mobility(mech).gruebler == 1
    res = solve_sweep(mech, np.linspace(0.0, 1.0, 61), method="newton")
    ok = res.status < 2
    assert ok.sum() > 50
    w2, w5 = res.body_state("crank2")["omega"][ok], res.body_state("crank5")["omega"][ok]
    assert np.allclose(w5, -(24.0 / 36.0) * w2)


def test_example_files_load_and_solve():
    for f in ("examples/gears/planetary.yaml", "examples/gears/geared_five_bar.yaml"):
        mech = load_mechanism(f)
        res = solve_sweep(mech, np.linspace(0, 1, 11), method="newton")
        assert np.all(res.status < 2)
