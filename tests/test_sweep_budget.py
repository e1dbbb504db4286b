"""A sweep file is counted before anything is built (issue 13): huge grids and hypercubes are refused at once."""

import time

import pytest

from kinematica.synthesis.sweep import SweepError, plan_from_data

BASE = {
    "mechanism": {"type": "four_bar", "ground": 1.0, "crank": 0.3, "coupler": 1.0, "rocker": 0.8},
    "metrics": ["grashof"],
}


@pytest.mark.parametrize(
    "parameters, sampling, where, words",
    [
        ({"crank": {"min": 0.1, "max": 0.4, "steps": 10**9}}, {}, "parameters.crank.steps", "memory"),
        (
            {
                "crank": {"min": 0.1, "max": 0.4, "steps": 10**5},
                "coupler": {"min": 0.5, "max": 1.5, "steps": 10**5},
                "rocker": {"min": 0.5, "max": 1.5, "steps": 10**3},
            },
            {},
            "sampling",
            "10,000,000,000,000 designs",
        ),
        ({"crank": {"min": 0.1, "max": 0.4}}, {"method": "lhs", "samples": 10**11}, "sampling.samples", "LHS"),
    ],
)
def test_huge_sweeps_are_refused_before_anything_is_built(parameters, sampling, where, words):
    t = time.perf_counter()
    with pytest.raises(SweepError) as exc:
        plan_from_data({**BASE, "parameters": parameters, "sampling": sampling or {"method": "grid"}})
    assert time.perf_counter() - t < 2.0  # nothing of that size was allocated
    msg = str(exc.value)
    assert where in msg and words in msg
    assert "nothing varies" not in msg  # one problem, the real one


def test_a_large_sampled_sweep_is_fine():
    plan = plan_from_data(
        {**BASE, "parameters": {"crank": {"min": 0.1, "max": 0.4}}, "sampling": {"method": "sobol", "samples": 10**9}}
    )
    assert plan.n_designs == 10**9
