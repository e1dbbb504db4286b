"""Gear trains: signs, idlers, compound and reverted trains, planetary by Willis and by the table, design."""

import numpy as np
import pytest

from kinematica.errors import KinematicaError
from kinematica.gears import PlanetaryAssemblyError, TrainError
from kinematica.gears.design import design, design_compound, design_planetary, design_simple
from kinematica.gears.trains import (
    GearTrain,
    Mesh,
    PlanetaryTrain,
    TrainGear,
    bicycle_ratios,
    compound_train,
    reverted_centre_distance,
    simple_train,
    willis,
)


def test_idlers_change_direction_only():
    assert simple_train(20, 40).ratio == pytest.approx(-0.5)
    assert simple_train(20, 50, 35, 40).ratio == pytest.approx(-0.5)  # odd number of meshes: reversed
    assert simple_train(20, 50, 40).ratio == pytest.approx(+0.5)


def test_compound_internal_and_belt():
    t = compound_train((18, 54), (15, 60, "internal"))
    assert t.ratio == pytest.approx(-18 / 54 * 15 / 60)
    g = [
        TrainGear("p1", 100, "m"),
        TrainGear("p2", 250, "s1"),
        TrainGear("a", 20, "s1"),
        TrainGear("b", 80, "s2"),
        TrainGear("c", 16, "s1"),
        TrainGear("d", 16, "s3"),
    ]
    tr = GearTrain(g, [Mesh("p1", "p2", "belt"), Mesh("a", "b"), Mesh("c", "d", "chain")], "m", "s2")
    res = tr.solve(1500.0)
    assert res.shaft_speeds["s1"] == pytest.approx(600) and res.ratio == pytest.approx(-0.1)
    assert res.direction("s2") == "opposite" and res.direction("s3") == "same"
    assert GearTrain(
        [TrainGear("a", 1, "x"), TrainGear("b", 1, "y")], [Mesh("a", "b", "crossed_belt", 3.0)], "x", "y"
    ).ratio == pytest.approx(-3.0)


def test_reverted_train():
    assert reverted_centre_distance([(20, 40), (25, 35)], 2e-3) == pytest.approx(60e-3)
    assert reverted_centre_distance([(20, 40), (24, 36)], (2e-3, 2e-3)) == pytest.approx(60e-3)
    with pytest.raises(TrainError, match="not coaxial"):
        reverted_centre_distance([(20, 40), (25, 36)], 2e-3)


def test_trains_that_do_not_close():
    g = [TrainGear("a", 20, "s0"), TrainGear("b", 40, "s1"), TrainGear("c", 30, "s2")]
    with pytest.raises(TrainError, match="not connected to the input"):
        GearTrain(g, [Mesh("a", "b")], "s0", "s2").solve()
    # a loop of three external gears locks
    loop = [Mesh("a", "b"), Mesh("b", "c"), Mesh("c", "a")]
    with pytest.raises(TrainError, match="loop that does not close"):
        GearTrain(g, loop, "s0", "s2").solve()
    with pytest.raises(TrainError, match="not in the train"):
        GearTrain(g, [Mesh("a", "zz")], "s0")
    with pytest.raises(KinematicaError, match="same shaft"):
        GearTrain([TrainGear("a", 20, "s"), TrainGear("b", 20, "s")], [Mesh("a", "b")], "s")


def test_planetary_willis_table_agree():
    pt = PlanetaryTrain(32, 20, 72, n_planets=2, module=2e-3).check()
    w = pt.speeds(ring=0.0, arm=18.0)
    assert w["sun"] == pytest.approx(58.5) and w["planet"] == pytest.approx(-46.8)
    tab = pt.table(ring=0.0, arm=18.0)
    for k in ("sun", "ring", "arm", "planet"):
        assert tab["total"][k] == pytest.approx(w[k])
    assert willis(None, 0.0, 18.0, train_value=pt.train_value) == pytest.approx(58.5)
    assert willis(58.5, 0.0, None, train_value=pt.train_value) == pytest.approx(18.0)
    # any member fixed or driven, and two inputs (a differential)
    rng = np.random.default_rng(1)
    for _ in range(20):
        a, b = rng.choice(["sun", "ring", "arm", "planet"], 2, replace=False)
        known = {a: float(rng.normal()), b: float(rng.normal())}
        w, t = pt.speeds(**known), pt.table(**known)["total"]
        assert all(w[k] == pytest.approx(t[k]) for k in t)
    # compound planets and a sun-planet-planet-sun train
    c = PlanetaryTrain(20, 30, 80, planet_last=10)
    assert c.speeds(ring=0, sun=1)["arm"] == pytest.approx(1 / (1 + 30 * 80 / (20 * 10)))
    e = PlanetaryTrain(101, 100, 99, planet_last=100, ring_mesh="external")  # (coaxial only with shifts)
    # Ferguson-like: ring fixed, arm turns, the last sun barely moves relative
    assert e.speeds(ring=0, arm=1)["sun"] == pytest.approx(1 - 99 / 101)


def test_planetary_that_cannot_assemble():
    with pytest.raises(PlanetaryAssemblyError, match="not coaxial"):
        PlanetaryTrain(30, 20, 72).check()
    with pytest.raises(PlanetaryAssemblyError, match="cannot be equally spaced"):
        PlanetaryTrain(32, 20, 72, n_planets=5).check()
    with pytest.raises(PlanetaryAssemblyError, match="clash"):
        PlanetaryTrain(12, 30, 72, n_planets=6).check()
    with pytest.raises(PlanetaryAssemblyError, match="exactly two"):
        PlanetaryTrain(32, 20, 72).speeds(ring=0)


def test_bicycle_table_seed_values():
    # seeds/001 (the table rounds some values down: 22/28 is listed as 0.78)
    t = bicycle_ratios([48, 38, 28], [14, 16, 18, 22, 26, 30])
    seed = [
        [0.29, 0.33, 0.38, 0.46, 0.54, 0.62],
        [0.37, 0.42, 0.47, 0.58, 0.68, 0.79],
        [0.50, 0.57, 0.64, 0.78, 0.93, 1.07],
    ]
    assert np.allclose(t, seed, atol=0.0075)
    bike_e = {
        1.2913: [0.25, 0.30, 0.34, 0.41, 0.48, 0.55, 0.64],
        1.0: [0.32, 0.38, 0.44, 0.53, 0.62, 0.70, 0.82],
        0.7: [0.46, 0.55, 0.63, 0.76, 0.88, 1.01, 1.18],
    }
    for hub, row in bike_e.items():
        assert np.allclose(bicycle_ratios([34], [11, 13, 15, 18, 21, 24, 28], hub)[0], row, atol=0.0075)


def test_design_searches():
    best = design_simple(3.7)[0]
    assert best.error == 0 and best.teeth[1] / best.teeth[0] == pytest.approx(3.7)
    c = design_compound(30.0, teeth=(12, 80), min_teeth=14)
    assert all(min(x.teeth) >= 14 for x in c)
    errs = [abs(x.error) for x in c]
    assert all(b >= a - 1e-12 for a, b in zip(errs, errs[1:])) and c[0].ratio == pytest.approx(30.0, rel=5e-3)
    r = design("reverted", 12.0, teeth=(12, 60))[0]
    assert r.teeth[0] + r.teeth[1] == r.teeth[2] + r.teeth[3] and r.ratio == pytest.approx(12.0)
    p = design_planetary(4.25, n_planets=3, teeth=(12, 60))[0]
    zs, zp, zr = p.teeth
    assert zr == zs + 2 * zp and (zs + zr) % 3 == 0 and 1 + zr / zs == pytest.approx(4.25)
    assert PlanetaryTrain(zs, zp, zr, n_planets=3).problems() == []
