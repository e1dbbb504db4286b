"""Instant centres (Kennedy's theorem) against the velocity solver and textbook values."""

import math

import numpy as np
import pytest

from kinematica.errors import KinematicaError, MobilityError
from kinematica.kinematics import OK, solve_sweep
from kinematica.kinematics.instant_centres import (
    KENNEDY,
    PRIMARY,
    VELOCITIES,
    angular_velocities_from_instant_centres,
    angular_velocity_ratio,
    instant_centres,
    velocity_from_instant_centres,
)
from kinematica.model import compile_mechanism
from kinematica.model.catalogue import CATALOGUE, scotch_yoke, slider_crank
from kinematica.model.mechanism import analysis_duration

TOL = 1e-9


def _sweep(mech, n=5, seed=0):
    """The solver's state at n random configurations of the default sweep (all assembled)."""
    rng = np.random.default_rng(seed)
    t = np.sort(rng.uniform(0.0, analysis_duration(mech), n))
    res = solve_sweep(mech, t)
    assert np.all(res.status == OK), res.message
    return res


def _omega(mech, qd):
    """Angular velocities by body index, the ground (-1) last: w[GROUND] == 0."""
    return np.append(qd[2::3], 0.0)


def _velocity(mech, q, qd, b, p):
    """Velocity of the point of body b at global p, straight from the solver's q, qd."""
    if b == -1:
        return np.zeros(2)
    r, rd, w = q[3 * b : 3 * b + 2], qd[3 * b : 3 * b + 2], qd[3 * b + 2]
    d = np.asarray(p) - r
    return rd + w * np.array([-d[1], d[0]])


def _check_centres(mech, q, qd, ics):
    """Every centre has the same velocity on both bodies (finite) or is a relative translation (infinite)."""
    w = _omega(mech, qd)
    L = mech.characteristic_length
    speed = max(np.max(np.abs(w)) * L, np.max(np.abs(qd.reshape(-1, 3)[:, :2])))
    n_finite = n_infinite = 0
    for (a, b), ic in ics.items():
        i, j = mech.body_index(a), mech.body_index(b)
        assert ic.method in (PRIMARY, KENNEDY, VELOCITIES), (a, b, ic)
        if ic.at_infinity:
            n_infinite += 1
            d = ic.direction
            assert abs(np.linalg.norm(d) - 1) < 1e-12
            assert abs(w[i] - w[j]) <= TOL * np.max(np.abs(w)), (a, b, w[i], w[j])
            # equal rotation rates: the relative velocity is the same everywhere, perpendicular to d
            dv = _velocity(mech, q, qd, j, (0, 0)) - _velocity(mech, q, qd, i, (0, 0))
            assert abs(dv @ d) <= TOL * speed, (a, b, dv, d)
        else:
            n_finite += 1
            p = ic.point
            vi, vj = _velocity(mech, q, qd, i, p), _velocity(mech, q, qd, j, p)
            scale = speed + np.max(np.abs(w)) * np.linalg.norm(p)
            assert np.linalg.norm(vi - vj) <= TOL * scale, (a, b, p, vi, vj)
    return n_finite, n_infinite


def _check_ratios(mech, qd, ics):
    """(w_j - w_k)/(w_i - w_k) from the centres equals the solver's, for every triple of bodies."""
    w = _omega(mech, qd)
    wmax = np.max(np.abs(w))
    names = ["ground"] + [b.name for b in mech.bodies]
    checked = 0
    for i in names:
        for j in names:
            for k in names:
                if len({i, j, k}) < 3:
                    continue
                wi, wj, wk = (w[mech.body_index(x)] for x in (i, j, k))
                r = angular_velocity_ratio(ics, i, j, k)
                if abs(wi - wk) <= 1e-7 * wmax:  # i does not turn relative to k: the ratio is infinite
                    assert ics[i, k].at_infinity
                    assert math.isinf(r) or math.isnan(r)
                    continue
                expected = (wj - wk) / (wi - wk)
                if math.isnan(r):  # only where the three centres coincide (a compound pin)
                    pts = [ics[x].homogeneous for x in ((i, j), (i, k), (j, k))]
                    assert np.allclose(pts[0], pts[1], atol=1e-12) and np.allclose(pts[0], pts[2], atol=1e-12)
                    continue
                assert abs(r - expected) <= TOL * max(abs(expected), 1e-3), (i, j, k, r, expected)
                checked += 1
    return checked


@pytest.mark.parametrize("name", sorted(CATALOGUE))
def test_catalogue_centres_match_the_velocity_solver(name):
    mech = CATALOGUE[name]()
    res = _sweep(mech, n=4, seed=len(name))
    n = mech.n_bodies + 1
    all_ics = instant_centres(mech, res.q, res.qd)
    assert len(all_ics) == len(res.t)
    for s, ics in enumerate(all_ics):
        assert len(ics) == n * (n - 1) // 2
        n_finite, n_inf = _check_centres(mech, res.q[s], res.qd[s], ics)
        assert n_finite >= mech.n_bodies  # at least a chain of pins to the ground
        assert _check_ratios(mech, res.qd[s], ics) > 0
        # every catalogue mechanism is solved by the joints and Kennedy's theorem alone
        assert ics.kennedy_complete
        assert len(ics.by_method(PRIMARY)) + len(ics.by_method(KENNEDY)) == len(ics)


@pytest.mark.parametrize("name", ["slider_crank", "crank_shaper", "scotch_yoke", "windshield_wiper", "scissor_lift"])
def test_centres_at_infinity(name):
    """Sliders, and bodies that stay parallel (parallelogram, scissor platform), have centres at infinity."""
    mech = CATALOGUE[name]()
    res = _sweep(mech, n=2, seed=3)
    ics = instant_centres(mech, res.q[0])
    inf = {k for k, c in ics.items() if c.at_infinity}
    expected = {
        "slider_crank": {("ground", "slider")},
        "crank_shaper": {("ground", "ram"), ("block", "lever")},
        "scotch_yoke": {("ground", "yoke")},
        "windshield_wiper": {("ground", "tandem_link"), ("wiper1", "wiper2")},
        "scissor_lift": {
            ("ground", "roller0"),
            ("ground", "platform"),
            ("ground", "roller1"),
            ("arm1a", "arm2a"),
            ("arm1b", "arm2b"),
            ("roller0", "platform"),
            ("roller0", "roller1"),
            ("platform", "roller1"),
            ("barrel", "rod"),
        },
    }[name]
    assert inf == expected
    # a prismatic joint's centre is primary, perpendicular to the slide axis (horizontal guides here)
    if name == "slider_crank":
        c = ics["slider", "ground"]
        assert c.method == PRIMARY and c.via == ("slide",)
        assert abs(c.direction[0]) < 1e-15 and abs(abs(c.direction[1]) - 1) < 1e-15


def test_slider_crank_textbook():
    """Crank 1, rod 3, no offset, crank at 45 deg: P13 is where O2A meets the normal to the slide through B."""
    mech = slider_crank(crank=1.0, rod=3.0, offset=0.0, theta="45 deg")
    ics = instant_centres(mech, mech.sketch_q())
    xb = math.sqrt(0.5) + math.sqrt(8.5)  # B = (cos45 + sqrt(3^2 - sin^2 45), 0)
    p13 = ics["rod", "ground"]
    assert p13.method == KENNEDY and not p13.at_infinity
    np.testing.assert_allclose(p13.point, [xb, xb], rtol=1e-11)  # on y = x tan 45, above B
    # P24 (crank-slider): on the vertical through O2 and on AB; its height is the slider's speed per rad
    p24 = ics["crank", "slider"]
    np.testing.assert_allclose(p24.point, [0.0, math.sqrt(0.5) + 0.5 / math.sqrt(8.5)], rtol=1e-11, atol=1e-14)
    # w_rod / w_crank = -a cos(theta) / (b cos(beta)) = -(sqrt(2)/2) / sqrt(8.5) = -1/sqrt(17)
    assert angular_velocity_ratio(ics, "crank", "rod") == pytest.approx(-1 / math.sqrt(17), rel=1e-12)
    # slider speed for w_crank = 1 rad/s: -(sin45 + sin45 cos45 / sqrt(8.5)), to the left
    v = velocity_from_instant_centres(ics, "slider", (xb, 0.0), "crank", 1.0)
    np.testing.assert_allclose(v, [-(math.sqrt(0.5) + 0.5 / math.sqrt(8.5)), 0.0], rtol=1e-11, atol=1e-14)


def test_scotch_yoke_pin_in_slot():
    """The pin-in-slot gives the line P(crank, yoke) lies on: the normal to the slot through the pin."""
    mech = scotch_yoke(crank=1.0, theta="30 deg")
    ics = instant_centres(mech, mech.sketch_q())
    c = ics["crank", "yoke"]
    assert c.method == KENNEDY and "pin" in c.via
    # the yoke translates with the crank's point straight above O2, at the pin's height
    np.testing.assert_allclose(c.point, [0.0, 0.5], atol=1e-12)
    v = velocity_from_instant_centres(ics, "yoke", (3.0, -1.0), "crank", 2.0)
    np.testing.assert_allclose(v, [-2.0 * 0.5, 0.0], atol=1e-12)  # d/dt cos(theta) = -sin(theta) w


MERIAM_KRAIGE_5_8 = {
    "name": "Meriam & Kraige sample 5/8",
    "units": {"length": "mm"},
    "bodies": {"OA": None, "AB": None, "BC": None},
    "joints": {
        "O": {"type": "revolute", "links": ["ground", "OA"], "at": [0, 0]},
        "A": {"type": "revolute", "links": ["OA", "AB"], "at": [0, 100]},
        "B": {"type": "revolute", "links": ["AB", "BC"], "at": [175, 50]},
        "C": {"type": "revolute", "links": ["ground", "BC"], "at": [250, 50]},
    },
    "drivers": {"rocker": {"type": "angle", "joint": "C", "motion": {"type": "constant_speed", "speed": "2 rad/s"}}},
}


def test_meriam_kraige_sample_5_8():
    """w_CB = 2 rad/s ccw gives w_OA = -3/7 rad/s and w_AB = -6/7 rad/s (cw)."""
    mech = compile_mechanism(MERIAM_KRAIGE_5_8)
    ics = instant_centres(mech, mech.sketch_q())
    # P(AB, ground): OA (x = 0) meets CB (y = 50 mm)
    np.testing.assert_allclose(ics["AB", "ground"].point, [0.0, 0.050], atol=1e-15)
    assert angular_velocity_ratio(ics, "BC", "OA") == pytest.approx(-3 / 14, rel=1e-12)
    assert angular_velocity_ratio(ics, "BC", "AB") == pytest.approx(-6 / 14, rel=1e-12)
    w = angular_velocities_from_instant_centres(ics, "BC", 2.0)
    assert w["OA"] == pytest.approx(-3 / 7, rel=1e-12)
    assert w["AB"] == pytest.approx(-6 / 7, rel=1e-12)
    assert w["ground"] == 0.0 and w["BC"] == 2.0
    # v_A = w_AB x (A - P) = (300/7, 0) mm/s; v_B = w_CB x (B - C) = (0, -150) mm/s
    np.testing.assert_allclose(
        velocity_from_instant_centres(ics, "AB", (0, 0.1), "BC", 2.0), [0.3 / 7, 0.0], atol=1e-15
    )
    np.testing.assert_allclose(
        velocity_from_instant_centres(ics, "AB", (0.175, 0.05), "BC", 2.0), [0.0, -0.150], atol=1e-15
    )
    # and the velocity solver agrees at the sketch
    res = solve_sweep(mech, [0.0])
    assert res.body_state("OA")["omega"][0] == pytest.approx(-3 / 7, rel=1e-12)
    assert res.body_state("AB")["omega"][0] == pytest.approx(-6 / 7, rel=1e-12)


def test_velocity_helper_matches_named_points():
    """velocity_from_instant_centres reproduces the solver's velocity of every named point."""
    for name in ("four_bar", "crank_shaper", "jansen_leg", "windshield_wiper", "scissor_lift"):
        mech = CATALOGUE[name]()
        res = _sweep(mech, n=2, seed=7)
        for s in range(2):
            ics = instant_centres(mech, res.q[s])
            w = res.qd[s, 2::3]
            known = mech.bodies[int(np.argmax(np.abs(w)))].name
            for pt in mech.points:
                p, v, _ = res.point_state(pt.name)
                got = velocity_from_instant_centres(
                    ics, mech.body_name(pt.body), p[s], known, np.max(np.abs(w)) * np.sign(w[int(np.argmax(np.abs(w)))])
                )
                scale = np.max(np.abs(w)) * mech.characteristic_length
                assert np.linalg.norm(got - v[s]) <= TOL * scale, (name, pt.name, got, v[s])


# a four-bar carrying a triad (a ternary link held by three binaries to the crank, the rocker
# and the ground): an eight-bar where no Kennedy triple closes for most centres
FOUR_BAR_AND_TRIAD = {
    "name": "four-bar with a triad",
    "bodies": {n: None for n in ("crank", "coupler", "rocker", "ternary", "b1", "b2", "b3")},
    "joints": {
        "O2": {"type": "revolute", "links": ["ground", "crank"], "at": [0, 0]},
        "O4": {"type": "revolute", "links": ["ground", "rocker"], "at": [4, 0]},
        "A": {"type": "revolute", "links": ["crank", "coupler"], "at": [0.5, 1]},
        "B": {"type": "revolute", "links": ["coupler", "rocker"], "at": [3.5, 2]},
        "C1": {"type": "revolute", "links": ["crank", "b1"], "at": [-0.5, 1.5]},
        "C2": {"type": "revolute", "links": ["rocker", "b2"], "at": [4.5, 2.5]},
        "O6": {"type": "revolute", "links": ["ground", "b3"], "at": [6, 5]},
        "P1": {"type": "revolute", "links": ["b1", "ternary"], "at": [1, 4]},
        "P2": {"type": "revolute", "links": ["b2", "ternary"], "at": [3.5, 3.8]},
        "P3": {"type": "revolute", "links": ["b3", "ternary"], "at": [2.5, 5.5]},
    },
    "drivers": {"crank": {"type": "angle", "joint": "O2", "motion": {"type": "constant_speed", "speed": 0.2}}},
    "analysis": {"duration": 1.0},
}


def test_fallback_from_velocities_where_kennedy_does_not_close():
    mech = compile_mechanism(FOUR_BAR_AND_TRIAD)
    res = _sweep(mech, n=3, seed=1)
    for s in range(3):
        only = instant_centres(mech, res.q[s], fallback=False)
        assert not only.kennedy_complete
        assert len(only) == 12  # the 10 pins, and the four-bar's P13 and P24
        assert set(only.by_method(KENNEDY)) == {("ground", "coupler"), ("crank", "rocker")}
        ics = instant_centres(mech, res.q[s], res.qd[s])
        assert len(ics) == 28 and len(ics.by_method(VELOCITIES)) == 16
        for k in only:
            assert ics[k] == only[k]
        _check_centres(mech, res.q[s], res.qd[s], ics)
        assert _check_ratios(mech, res.qd[s], ics) > 0
        # without qd the direction of motion comes from the joint Jacobian: the same centres
        bare = instant_centres(mech, res.q[s])
        for k, c in ics.items():
            np.testing.assert_allclose(bare[k].homogeneous, c.homogeneous, rtol=1e-9, atol=1e-12)


def test_two_degrees_of_freedom_need_qd():
    """A five-bar: Kennedy locates only the pins; the rest needs the actual velocities."""
    spec = {
        "name": "five-bar",
        "bodies": {"l1": None, "l2": None, "l3": None, "l4": None},
        "joints": {
            "O1": {"type": "revolute", "links": ["ground", "l1"], "at": [0, 0]},
            "A": {"type": "revolute", "links": ["l1", "l2"], "at": [0.2, 1]},
            "B": {"type": "revolute", "links": ["l2", "l3"], "at": [1.5, 1.6]},
            "C": {"type": "revolute", "links": ["l3", "l4"], "at": [2.6, 1.1]},
            "O4": {"type": "revolute", "links": ["ground", "l4"], "at": [3, 0]},
        },
        "drivers": {
            "d1": {"type": "angle", "joint": "O1", "motion": {"type": "constant_speed", "speed": 1.0}},
            "d2": {"type": "angle", "joint": "O4", "motion": {"type": "constant_speed", "speed": -0.5}},
        },
        "analysis": {"duration": 1.0},
    }
    mech = compile_mechanism(spec)
    q = mech.sketch_q()
    assert len(instant_centres(mech, q, fallback=False)) == 5
    with pytest.raises(MobilityError, match="degrees of freedom"):
        instant_centres(mech, q)
    res = solve_sweep(mech, [0.0, 0.02, 0.04])
    assert np.all(res.status == OK), res.message
    ics = instant_centres(mech, res.q[-1], res.qd[-1])
    assert len(ics.by_method(VELOCITIES)) == 5
    _check_centres(mech, res.q[-1], res.qd[-1], ics)


def test_result_is_a_frozen_mapping():
    mech = slider_crank()
    ics = instant_centres(mech, mech.sketch_q())
    assert list(ics) == [
        ("ground", "crank"),
        ("ground", "rod"),
        ("ground", "slider"),
        ("crank", "rod"),
        ("crank", "slider"),
        ("rod", "slider"),
    ]
    assert ics["crank", "ground"] is ics["ground", "crank"] is ics[-1, 0]
    assert ics["crank", "ground"].via == ("O2",) and ics["crank", "ground"].method == PRIMARY
    np.testing.assert_allclose(ics["crank", "ground"].point, [0, 0], atol=1e-15)
    assert ics["crank", "ground"].direction is None and ics["ground", "slider"].point is None
    with pytest.raises(AttributeError):
        ics.q = None
    with pytest.raises(TypeError):
        ics.centres[("ground", "crank")] = None
    with pytest.raises(ValueError):
        ics.q[0] = 1.0
    with pytest.raises(KeyError):
        ics["crank", "crank"]
    with pytest.raises(KeyError):
        ics["crank", "nothing"]
    with pytest.raises(KinematicaError):
        instant_centres(mech, np.zeros(4))
