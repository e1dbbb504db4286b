"""The compiled (numba) dyad engine against the NumPy engine."""

import math

import numba  # noqa: F401  (a required dependency: the compiled engine must be tested, never skipped)
import numpy as np
import pytest

from kinematica.errors import KinematicaError
from kinematica.kinematics import dyad_plan
from kinematica.kinematics._compiled import compile_plan
from kinematica.model.catalogue import CATALOGUE, _finish

TOL = 1e-12
COMPILED_KINDS = {"Rotor", "Slider", "RRR", "RRP", "RPR"}


def slotted_lever():
    """A crank whose pin runs in the slot of a pivoted lever: RPR in its one-body form."""
    A = (0.1 * math.cos(1.0), 0.25 + 0.1 * math.sin(1.0))
    return _finish(
        {
            "name": "slotted lever",
            "bodies": {"crank": None, "lever": None},
            "joints": {
                "O2": {"type": "revolute", "links": ["ground", "crank"], "at": [0.0, 0.25]},
                "O4": {"type": "revolute", "links": ["ground", "lever"], "at": [0.0, 0.0]},
                "pin": {
                    "type": "pin_in_slot",
                    "links": ["lever", "crank"],
                    "at": list(A),
                    "axis": math.degrees(math.atan2(A[1], A[0])),
                },
            },
            "drivers": {
                "crank": {"type": "angle", "joint": "O2", "motion": {"type": "constant_speed", "speed": 2 * math.pi}}
            },
        },
        "m",
    )


def slider_driven():
    """A four-bar driven by the travel of a slider: a Slider group, then RRR (it fails to assemble late)."""
    return _finish(
        {
            "name": "slider-driven four-bar",
            "bodies": {"slider": None, "coupler": None, "rocker": None},
            "joints": {
                "guide": {"type": "prismatic", "links": ["ground", "slider"], "at": [0.0, 0.0], "axis": 0.0},
                "A": {"type": "revolute", "links": ["slider", "coupler"], "at": [0.0, 0.0]},
                "B": {"type": "revolute", "links": ["coupler", "rocker"], "at": [0.8, 0.9]},
                "O4": {"type": "revolute", "links": ["ground", "rocker"], "at": [1.5, 0.2]},
            },
            "drivers": {
                "push": {
                    "type": "travel",
                    "joint": "guide",
                    "motion": {"type": "constant_acceleration", "speed": -0.3, "acceleration": -1.5},
                }
            },
        },
        "m",
    )


BUILDERS = {**CATALOGUE, "slotted_lever": slotted_lever, "slider_driven": slider_driven}


def _cases():
    for name, build in BUILDERS.items():
        plan = dyad_plan(build())
        if plan is None:
            continue
        yield pytest.param(name, None, id=f"{name}-as_sketched")
        for key in plan.assembly_keys:
            yield pytest.param(name, {key: "mirrored"}, id=f"{name}-{key}-mirrored")


def _assert_same(a, b):
    qa, qda, qdda, sa = a
    qb, qdb, qddb, sb = b
    for x, y, what in ((qa, qb, "q"), (qda, qdb, "qd"), (qdda, qddb, "qdd"), (sa, sb, "singularity")):
        assert x.shape == y.shape, what
        nan = np.isnan(x)
        assert np.array_equal(nan, np.isnan(y)), f"{what}: NaN masks differ"
        d = np.abs(x - y)
        if what == "q":  # rotations modulo 2 pi
            d[:, 2::3] = np.abs(np.angle(np.exp(1j * (x[:, 2::3] - y[:, 2::3]))))
        d = d[~nan]
        assert d.size == 0 or d.max() <= TOL, f"{what}: max abs difference {d.max():.3g}"


@pytest.mark.parametrize("name, assembly", list(_cases()))
def test_compiled_matches_numpy(name, assembly):
    plan = dyad_plan(BUILDERS[name]())
    t = np.linspace(0, 1, 721)
    kinds = {g.kind for g in plan.groups}
    if not kinds <= COMPILED_KINDS:
        # RotorPin / SliderSlot: no compiled form; "auto" falls back to NumPy, "compiled" refuses
        assert compile_plan(plan) is None
        with pytest.raises(KinematicaError):
            plan.solve(t, assembly, engine="compiled")
        _assert_same(plan.solve(t, assembly), plan.solve(t, assembly, engine="numpy"))
        return
    assert compile_plan(plan) is not None
    ref = plan.solve(t, assembly, engine="numpy")
    got = plan.solve(t, assembly, engine="compiled")
    _assert_same(ref, got)
    _assert_same(ref, plan.solve(t, assembly))  # "auto" takes the compiled engine
    assert np.isfinite(ref[0]).any(), "the sweep should assemble somewhere"


def test_mirrored_modes_that_fail_to_assemble_are_covered():
    """The sweeps above include samples where a dyad cannot assemble (NaN in both engines)."""
    t = np.linspace(0, 1, 721)
    plan = dyad_plan(CATALOGUE["jansen_leg"]())
    q, _, _, s = plan.solve(t, {"B": "mirrored"}, engine="compiled")
    assert np.isnan(s).any() and np.isfinite(s).any()
    plan = dyad_plan(slider_driven())
    q, _, _, s = plan.solve(t, engine="compiled")
    assert np.isnan(s).any() and np.isfinite(s).any()


def test_compiled_long_sweep_and_partial_chunks():
    """Longer than the NumPy engine's chunking threshold: the engines still agree."""
    plan = dyad_plan(CATALOGUE["four_bar"]())
    t = np.linspace(0, 3, 10001)
    _assert_same(plan.solve(t, engine="numpy"), plan.solve(t, engine="compiled"))


def test_compiled_solve_signs_and_single_sample():
    plan = dyad_plan(CATALOGUE["stephenson_iii"]())
    cp = compile_plan(plan)
    q, qd, qdd, s = cp.solve(np.array([0.3]), plan.signs(None))
    assert q.shape == (1, plan.mechanism.nq) and s.shape == (1,)
    with pytest.raises(ValueError):
        cp.solve(np.array([0.3]), [1.0])
    _assert_same(plan.solve(0.3, engine="numpy"), plan.solve(0.3, engine="compiled"))


def test_bad_engine_name():
    plan = dyad_plan(CATALOGUE["four_bar"]())
    with pytest.raises(KinematicaError):
        plan.solve(np.zeros(3), engine="fortran")
