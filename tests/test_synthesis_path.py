"""Path generation recovers random linkages from their own coupler points (fixed seeds)."""

import numpy as np
import pytest

from kinematica import solve_sweep
from kinematica.synthesis import FourBarDesign, SynthesisError, path_four_bar


def _random_crank_rocker(rng):
    while True:
        O2 = rng.uniform(-0.2, 0.2, 2)
        g, d = rng.uniform(-0.3, 0.3), rng.uniform(0.8, 1.2)
        a, b, c = rng.uniform(0.2, 0.35), rng.uniform(0.8, 1.2), rng.uniform(0.6, 1.0)
        O4 = O2 + d * np.array([np.cos(g), np.sin(g)])
        des = FourBarDesign(tuple(O2), tuple(O4), a, b, c, 0.0, "open", (rng.uniform(0.3, 0.8), rng.uniform(-1, 1)))
        if des.classify().kind == "crank-rocker":
            return des


def _regions(des, w=0.3):
    return {k: ((p[0] - w, p[0] + w), (p[1] - w, p[1] + w)) for k, p in (("O2", des.O2), ("O4", des.O4))}


@pytest.mark.parametrize("seed", [0, 1])
def test_recovers_random_linkage_with_timing(seed):
    rng = np.random.default_rng(100 + seed)
    true = _random_crank_rocker(rng)
    th = np.linspace(0, 2 * np.pi, 8, endpoint=False) + rng.uniform(-3, 3)
    T = true.solve(th)["C"]
    res = path_four_bar(
        T, timing=th - th[0], pivot_regions=_regions(true), seed=seed, popsize=15, maxiter=600, samples=20
    )
    assert res.success, res.message
    assert res.max_error < 1e-3
    assert res.defects.ok
    # the general solver on the built mechanism passes the targets at the synthesised times
    sol = solve_sweep(res.mechanism(), res.times(), method="newton")
    assert np.max(np.linalg.norm(sol.point_state("C")[0] - T, axis=1)) < 1e-3


def test_close_to_traced_curve_without_timing():
    rng = np.random.default_rng(7)
    for _ in range(3):
        true = _random_crank_rocker(rng)
    th = np.linspace(0, 2 * np.pi, 8, endpoint=False) + 0.5
    T = true.solve(th)["C"]
    res = path_four_bar(T, pivot_regions=_regions(true), seed=2, popsize=10, maxiter=300, samples=40)
    assert res.max_error < 1e-3, res.message
    sol = solve_sweep(res.mechanism(), res.times())
    assert np.max(np.linalg.norm(sol.point_state("C")[0] - T, axis=1)) < 1e-3


def test_constraints_reported():
    rng = np.random.default_rng(100)
    true = _random_crank_rocker(rng)
    th = np.linspace(0, 2 * np.pi, 6, endpoint=False)
    T = true.solve(th)["C"]
    res = path_four_bar(
        T,
        timing=th,
        pivot_regions=_regions(true),
        grashof="crank-rocker",
        min_transmission=np.radians(10),
        max_length_ratio=8,
        seed=0,
        popsize=8,
        maxiter=80,
        samples=16,
    )
    assert set(res.constraints) == {"grashof", "min_transmission", "max_length_ratio"}
    assert res.constraints["grashof"]["ok"] == (res.design.classify().kind == "crank-rocker")


def test_bad_input():
    T = [[0, 0], [1, 0], [1, 1]]
    with pytest.raises(SynthesisError, match="at least 3 target points"):
        path_four_bar(T[:2])
    with pytest.raises(SynthesisError, match="coincide"):
        path_four_bar([[0, 0], [0, 0], [0, 0]])
    with pytest.raises(SynthesisError, match="pivot region of O2 is empty"):
        path_four_bar(T, pivot_regions={"O2": ((1, 0), (0, 1))})
    with pytest.raises(SynthesisError, match="unknown Grashof type"):
        path_four_bar(T, grashof="crank-crank")
    with pytest.raises(SynthesisError, match="one crank rotation per target"):
        path_four_bar(T, timing=[0, 1])


def test_impossible_target_is_reported_not_hidden():
    # four points on a straight line plus one far off it, with tiny pivot regions: out of reach
    T = np.array([[0, 0], [1, 0], [2, 0], [3, 0], [1.5, 5.0]])
    kw = {
        "timing": np.radians([0, 10, 20, 30, 40]),
        "seed": 0,
        "popsize": 5,
        "maxiter": 20,
        "samples": 10,
        "polish": False,
    }
    with pytest.raises(SynthesisError, match="out of reach"):  # nothing in the bounds even closes its loop
        path_four_bar(
            T,
            pivot_regions={"O2": ((0, 0.01), (0, 0.01)), "O4": ((0.5, 0.51), (0, 0.01))},
            length_bounds=(0.01, 0.05),
            **kw,
        )
    res = path_four_bar(
        T, pivot_regions={"O2": ((0, 0.1), (0, 0.1)), "O4": ((0.5, 0.6), (0, 0.1))}, length_bounds=(0.2, 0.5), **kw
    )
    assert not res.success
    assert "misses a target" in res.message
