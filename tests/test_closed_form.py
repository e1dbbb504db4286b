"""Closed forms of the classic mechanisms against the general solver, the seeds' term examples,
the compiled kernel against NumPy, and a smoke run of benchmarks/bench_closed_form.py."""

import glob
import importlib.util
import math
import sys
from pathlib import Path

import numba  # noqa: F401  (required dependency: the compiled four-bar is tested, never skipped)
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from kinematica import load_mechanism
from kinematica.errors import KinematicaError
from kinematica.kinematics import closed_form as CF
from kinematica.kinematics import solve_sweep
from kinematica.kinematics.classic import recognize
from kinematica.kinematics.sweep import closed_form_sweep
from kinematica.model.catalogue import CATALOGUE, _finish, four_bar, slider_crank
from kinematica.model.mechanism import analysis_duration

ROOT = Path(__file__).resolve().parents[1]
IN = 0.0254
POS_TOL, REL_TOL = 1e-12, 1e-10


def _compare(res, ref, newton=False):
    """Closed form vs the general solver: positions to 1e-12, rates to 1e-10 relative."""
    assert res.method == "closed_form"
    assert np.array_equal(res.status >= 2, ref.status >= 2)
    ok = (res.status <= 1) & (ref.status <= 1)
    if newton and (ref.status >= 2).any():
        # past a range that cannot assemble Newton may come back on either branch: compare up to it
        ok[int(np.argmax(ref.status >= 2)) :] = False
    dq = res.q[ok] - ref.q[ok]
    # rotations as angles: whole turns apart are the same pose (Newton's may drift by turns after a
    # failed range, and a first sample at exactly +-pi may be wrapped either way)
    dq[:, 2::3] = np.angle(np.exp(1j * dq[:, 2::3]))
    assert np.all(np.abs(dq) <= POS_TOL * max(1.0, res.mechanism.characteristic_length))
    for a, b in ((res.qd, ref.qd), (res.qdd, ref.qdd)):
        scale = max(np.max(np.abs(b[ok]), initial=0.0), 1e-300)
        assert np.max(np.abs(a[ok] - b[ok]), initial=0.0) <= REL_TOL * scale
    for p in res.mechanism.points:
        for x, y in zip(res.point_state(p.name), ref.point_state(p.name)):
            assert np.allclose(x[ok], y[ok], rtol=REL_TOL, atol=POS_TOL)


def _mechanisms():
    out = {name: build() for name, build in CATALOGUE.items()}
    for f in sorted(glob.glob(str(ROOT / "examples" / "*.yaml"))):
        out[Path(f).name] = load_mechanism(f)
    return out


MECHS = _mechanisms()
RECOGNIZED = {k: m for k, m in MECHS.items() if recognize(m) is not None}


def _cases():
    for name, m in RECOGNIZED.items():
        yield pytest.param(name, None, id=f"{name}-as_sketched")
        for key in recognize(m).assembly_keys:
            yield pytest.param(name, key, id=f"{name}-{key}-mirrored")


def test_recognize_the_classics_only():
    kinds = {k: recognize(m).kind for k, m in RECOGNIZED.items()}
    assert kinds["four_bar"] == "four_bar" and kinds["four_bar.yaml"] == "four_bar"
    assert kinds["slider_crank"] == kinds["slider_crank.yaml"] == "slider_crank"
    assert kinds["inverted_slider_crank"] == "inverted_slider_crank"
    assert kinds["crank_shaper"] == kinds["crank_shaper.yaml"] == "crank_shaper"
    for other in ("scotch_yoke", "watt_ii", "stephenson_iii", "jansen_leg", "windshield_wiper", "scissor_lift"):
        assert recognize(MECHS[other]) is None
    d = recognize(MECHS["four_bar.yaml"])
    assert d.branch == "open" and recognize(MECHS["four_bar_crossed.yaml"]).branch == "crossed"
    assert d.lengths["ground"] == pytest.approx(math.hypot(11, 2) * IN)
    assert d.ground_angle == pytest.approx(math.atan2(2, 11))
    assert d.joints == {"O2": "O2", "A": "A", "B": "B", "O4": "O4"}
    with pytest.raises(KinematicaError):
        closed_form_sweep(MECHS["jansen_leg"], np.linspace(0, 1, 5))


def test_any_names_and_placement():
    """A four-bar with other names, its crank pivot off the origin and the joints listed in another order."""
    ref = four_bar(ground=3.0, crank=1.0, coupler=3.5, rocker=2.5, ground_angle="25 deg", theta="70 deg")
    sh = np.array([0.7, -0.4])
    at = {j.name: list(np.array(j.at) + sh) for j in ref.joints}
    m = _finish(
        {
            "name": "renamed",
            "bodies": {"out": None, "input": None, "floating": None},
            "joints": {
                "q4": {"type": "revolute", "links": ["out", "ground"], "at": at["O4"]},
                "qb": {"type": "revolute", "links": ["out", "floating"], "at": at["B"]},
                "qa": {"type": "revolute", "links": ["floating", "input"], "at": at["A"]},
                "q2": {"type": "revolute", "links": ["input", "ground"], "at": at["O2"]},
            },
            "drivers": {
                "motor": {"type": "angle", "joint": "q2", "motion": {"type": "constant_speed", "speed": "-3 rad/s"}}
            },
        },
        "m",
    )
    d = recognize(m)
    assert d.kind == "four_bar" and d.bodies == {"crank": "input", "coupler": "floating", "rocker": "out"}
    t = np.linspace(0, 2.2, 97)
    for asm in (None, {"qb": "mirrored"}):
        _compare(closed_form_sweep(m, t, asm), solve_sweep(m, t, method="dyads", assembly=asm))


@pytest.mark.parametrize("name,key", list(_cases()))
def test_catalogue_sweeps_match_the_general_solver(name, key):
    m = MECHS[name]
    t = np.linspace(0.0, analysis_duration(m), 241)
    asm = {key: "mirrored"} if key else None
    res = closed_form_sweep(m, t, asm)
    assert res.assembly == {k: ("mirrored" if k == key else "as_sketched") for k in recognize(m).assembly_keys}
    _compare(res, solve_sweep(m, t, method="dyads", assembly=asm))
    if not (recognize(m).kind == "crank_shaper" and key == recognize(m).joints["slot"]):  # nothing assembles
        _compare(res, solve_sweep(m, t, method="newton", assembly=asm), newton=True)


def test_slider_driven_slider_crank():
    """The engine: the slider's travel drives the crank (slider_crank_inverse inside the sweep)."""
    base = slider_crank(crank=1.0, rod=3.0, offset=0.4, theta="50 deg")
    data = base.spec.model_dump(mode="json", exclude_none=True)
    data["drivers"] = {
        "piston": {"type": "travel", "joint": "slide", "motion": {"type": "constant_speed", "speed": "-0.5 m/s"}}
    }
    m = _finish(data, "m")
    d = recognize(m)
    assert d.kind == "slider_crank" and d.driver == "slider" and d.branches["crank"] == "above"
    t = np.linspace(0.0, 4.0, 161)  # runs out of reach: those samples fail in both
    for asm in (None, {"A": "mirrored"}):
        res = closed_form_sweep(m, t, asm)
        assert (res.status >= 2).any() and (res.status <= 1).any()
        _compare(res, solve_sweep(m, t, method="dyads", assembly=asm))


# ----------------------------------------------------------------------------- hypothesis


def _times(m, n=73):
    return np.linspace(0.0, analysis_duration(m), n)


@settings(max_examples=15, deadline=None)
@given(
    s=st.floats(0.2, 1.0),
    rest=st.lists(st.floats(1.2, 4.0), min_size=3, max_size=3),
    ga=st.floats(-180, 180),
    th=st.floats(-180, 180),
    crossed=st.booleans(),
    cp=st.tuples(st.floats(0.1, 2.0), st.floats(-90, 90)),
)
def test_random_crank_rockers(s, rest, ga, th, crossed, cp):
    p, q, l = sorted(rest)
    if s + l > p + q - 0.15:  # a crank-rocker, kept away from the change point s + l = p + q
        return
    m = four_bar(
        ground=p,
        crank=s,
        coupler=l,
        rocker=q,
        ground_angle=math.radians(ga),
        theta=math.radians(th),
        coupler_point=(cp[0], math.radians(cp[1])),
        branch="crossed" if crossed else "open",
    )
    assert recognize(m).branch == ("crossed" if crossed else "open")
    t = _times(m)
    for asm in (None, {"B": "mirrored"}):
        res = closed_form_sweep(m, t, asm)
        assert res.success
        _compare(res, solve_sweep(m, t, method="dyads", assembly=asm))
    _compare(closed_form_sweep(m, t), solve_sweep(m, t, method="newton"), newton=True)


@settings(max_examples=15, deadline=None)
@given(
    a=st.floats(0.2, 1.0), b=st.floats(1.5, 4.0), e=st.floats(-0.4, 0.4), th=st.floats(-180, 180), left=st.booleans()
)
def test_random_slider_cranks(a, b, e, th, left):
    m = slider_crank(crank=a, rod=b, offset=e, theta=math.radians(th), branch="left" if left else "right")
    t = _times(m)
    for asm in (None, {"B": "mirrored"}):
        _compare(closed_form_sweep(m, t, asm), solve_sweep(m, t, method="dyads", assembly=asm))
    _compare(closed_form_sweep(m, t), solve_sweep(m, t, method="newton"), newton=True)


@settings(max_examples=40, deadline=None)
@given(
    a=st.floats(0.2, 1.0),
    b=st.floats(1.5, 4.0),
    e=st.floats(-0.4, 0.4),
    th=st.floats(-3.1, 3.1),
    w=st.floats(-5, 5),
    al=st.floats(-20, 20),
    left=st.booleans(),
)
def test_slider_crank_inverse_round_trips(a, b, e, th, w, al, left):
    f = CF.slider_crank(a, b, e, th, w, al, branch="left" if left else "right")
    A, B = f.A, f.B
    above = (B[0] * A[1] - B[1] * A[0]) > 0
    if abs(math.sin(float(f.theta3) - th)) < 1e-2:  # a dead centre: the crank's rates are singular
        return
    g = CF.slider_crank_inverse(a, b, e, f.x, f.xdot, f.xddot, branch="above" if above else "below")
    assert float(CF.wrap(g.theta2 - th)) == pytest.approx(0.0, abs=1e-12)
    assert float(g.theta3) == pytest.approx(float(f.theta3), abs=1e-12)
    assert float(g.omega2) == pytest.approx(w, rel=1e-9, abs=1e-9)
    assert float(g.alpha2) == pytest.approx(al, rel=1e-9, abs=1e-8)
    assert float(g.omega3) == pytest.approx(float(f.omega3), rel=1e-9, abs=1e-9)


# ----------------------------------------------------------------------------- term examples


def test_term_example_1_four_bar():
    d, ga = math.hypot(11, 2) * IN, math.atan2(2, 11)
    op, cr = CF.four_bar(d, 3 * IN, 8 * IN, 7 * IN, math.radians(30), branch="both", ground_angle=ga, engine="numpy")
    assert math.degrees(float(op.theta3)) == pytest.approx(53.8, abs=0.05)
    assert math.degrees(float(op.theta4)) == pytest.approx(121.7, abs=0.05)
    assert math.degrees(float(cr.theta3)) == pytest.approx(-47.0, abs=0.05)
    assert math.degrees(float(cr.theta4)) == pytest.approx(-114.9, abs=0.05)
    for eng in ("numpy", "compiled"):
        o = CF.four_bar(d, 3 * IN, 8 * IN, 7 * IN, np.radians([30.0]), branch="open", ground_angle=ga, engine=eng)
        assert math.degrees(o.theta4[0]) == pytest.approx(121.7, abs=0.05)
    # the open branch is the catalogue's: B left of A->O4
    O4 = d * np.array([math.cos(ga), math.sin(ga)])
    u, v = O4 - op.A, op.B - op.A
    assert u[0] * v[1] - u[1] * v[0] > 0
    assert float(op.transmission) == pytest.approx(float(op.theta4 - op.theta3), abs=1e-12)


def test_term_example_2_slider_crank():
    r = CF.slider_crank(4 * IN, 8 * IN, 3 * IN, math.radians(30), math.pi / 2, 0.0)
    assert float(r.x) == pytest.approx(0.290, abs=5e-4)
    assert math.degrees(float(r.theta3)) == pytest.approx(7.2, abs=0.05)
    assert float(r.xdot) == pytest.approx(-0.0624, abs=5e-5)
    assert float(r.omega3) == pytest.approx(-0.6856, abs=5e-5)
    assert float(r.xddot) == pytest.approx(-0.3291, abs=5e-5)
    assert float(r.alpha3) == pytest.approx(0.6809, abs=5e-5)
    left = CF.slider_crank(4 * IN, 8 * IN, 3 * IN, math.radians(30), math.pi / 2, branch="left")
    assert float(left.x) == pytest.approx(-0.1136, abs=5e-5)
    assert math.degrees(float(left.theta3)) == pytest.approx(172.8, abs=0.05)


# ----------------------------------------------------------------------------- closed forms themselves


def test_compiled_four_bar_matches_numpy():
    rng = np.random.default_rng(7)
    th = np.concatenate((rng.uniform(-10, 10, 3000), [0.0, np.pi, -np.pi, np.pi / 2]))
    w, al = rng.normal(size=th.size), rng.normal(size=th.size)
    for geo in ((3.0, 1.0, 3.0, 2.5, 0.3), (2.0, 1.5, 1.2, 1.8, -2.0)):  # the second fails to assemble in places
        for kw in ({}, {"coupler_point": (1.3, 0.4)}):
            for branch in ("open", "crossed", "both"):
                for ww, aa in ((w, al), (2.0, 0.0)):
                    c = CF.four_bar(*geo[:4], th, ww, aa, branch=branch, ground_angle=geo[4], engine="compiled", **kw)
                    n = CF.four_bar(*geo[:4], th, ww, aa, branch=branch, ground_angle=geo[4], engine="numpy", **kw)
                    for sc, sn in zip(*(((x,) if branch != "both" else x) for x in (c, n))):
                        assert sc.branch == sn.branch
                        for f in ("theta3", "theta4", "transmission", "A", "B", "C"):
                            x, y = getattr(sc, f), getattr(sn, f)
                            if x is None:
                                assert y is None
                                continue
                            assert np.array_equal(np.isnan(x), np.isnan(y))
                            ok = ~np.isnan(y)
                            d = np.abs(x[ok] - y[ok])
                            if f.startswith("theta"):
                                d = np.abs(CF.wrap(x[ok] - y[ok]))
                            assert np.all(d <= 1e-12), f
                        for f in ("omega3", "omega4", "alpha3", "alpha4", "vC", "aC"):
                            x, y = getattr(sc, f), getattr(sn, f)
                            if x is None:
                                continue
                            ok = np.isfinite(y)
                            assert np.allclose(x[ok], y[ok], rtol=1e-10, atol=1e-12), f


def test_four_bar_broadcasts_and_fails_whole():
    ground = np.array([[3.0], [3.2]])
    s = CF.four_bar(ground, 1.0, 3.0, 2.5, np.linspace(0, 6, 5), 2.0, 0.0)
    assert s.theta4.shape == (2, 5) and s.B.shape == (2, 5, 2)
    bad = CF.four_bar(10.0, 1.0, 1.0, 1.0, 0.3, 1.0)  # cannot assemble
    assert np.isnan(bad.theta3) and np.isnan(bad.omega4) and np.all(np.isnan(bad.B))


def test_inverted_slider_crank_kinematics():
    th = np.linspace(0, 2 * np.pi, 50)
    w, al = 3.0, -2.0
    s = CF.inverted_slider_crank(2.0, 1.0, th, w, al)
    e4 = np.stack((np.cos(s.theta4), np.sin(s.theta4)), -1)
    n4 = np.stack((-e4[:, 1], e4[:, 0]), -1)
    assert np.allclose(np.array([2.0, 0.0]) + s.s[:, None] * e4, s.A, atol=1e-14)
    aA = 1.0 * (al * np.stack((-np.sin(th), np.cos(th)), -1) - w * w * np.stack((np.cos(th), np.sin(th)), -1))
    rebuilt = (s.sddot - s.s * s.omega4**2)[:, None] * e4 + (s.s * s.alpha4)[:, None] * n4 + s.coriolis
    assert np.allclose(rebuilt, aA, atol=1e-12)
    assert np.allclose(s.coriolis, (2 * s.omega4 * s.sdot)[:, None] * n4)


def test_crank_shaper_closed_form_matches_the_catalogue_sweep():
    m = CATALOGUE["crank_shaper"]()
    t = np.linspace(0.0, analysis_duration(m), 181)
    ref = solve_sweep(m, t, method="dyads")
    th2 = ref.inputs[:, 0]  # the crank's angle: the driver measures O2->A
    s = CF.crank_shaper(0.1, 0.25, 0.6, 0.3, 0.55, th2, 2 * np.pi, 0.0)
    C, vC, aC = ref.point_state("C")
    assert np.allclose(s.x, C[:, 0], atol=1e-12)
    assert np.allclose(s.xdot, vC[:, 0], rtol=1e-10, atol=1e-12)
    assert np.allclose(s.xddot, aC[:, 0], rtol=1e-10, atol=1e-10)
    lever = ref.body_state("lever")
    assert np.allclose(CF.wrap(s.theta_lever - lever["angle"]), 0.0, atol=1e-12)
    assert np.allclose(s.omega_lever, lever["omega"], rtol=1e-10, atol=1e-12)


# ----------------------------------------------------------------------------- benchmark smoke


def test_benchmark_quick_run(capsys):
    path = ROOT / "benchmarks" / "bench_closed_form.py"
    spec = importlib.util.spec_from_file_location("bench_closed_form", path)
    mod = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = mod
    spec.loader.exec_module(mod)
    rows = mod.main(["--quick", "--repeat", "1", "--n", "2000"])
    out = capsys.readouterr().out
    assert "bare NumPy" in out and "goal" in out
    by = {(r["solver"], r["outputs"]): r for r in rows}
    assert rows[0]["ratio"] == 1.0
    for r in rows:
        if r["status"] == "ok":
            assert r["ns_per_config"] > 0
            if r["max_dev"] is not None:
                assert r["max_dev"] < 1e-9, r
        else:
            assert r["status"] == "not installed" or r["status"] == "failed", r
    assert by[("(b) closed_form.four_bar compiled", "all, both branches")]["status"] == "ok"
