"""The one `simulate`: it picks minimal coordinates (compiled Eksergian) or the augmented DAE, says
which, and both give the same motion, forces and energies; point masses; the CLI on the fast path."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np
import pytest
from scipy.special import ellipk

from kinematica import compile_mechanism, load_mechanism
from kinematica.cli import main
from kinematica.dynamics import simulate
from kinematica.dynamics.simulate import SimulationError, sign_change
from kinematica.errors import UnsupportedError
from kinematica.model import spec_from_data
from kinematica.model.catalogue import slider_crank

sys.path.insert(0, str(Path(__file__).resolve().parent))
from test_simulate import seeds_four_bar

EX = Path(__file__).resolve().parents[1] / "examples"
TERM1 = EX / "dynamics" / "four_bar_term1.yaml"


def _close(a, b, rel):
    """max |a - b| <= rel * max |b| (over the whole trajectory)."""
    a, b = np.asarray(a), np.asarray(b)
    return float(np.max(np.abs(a - b))) <= rel * max(float(np.max(np.abs(b))), 1e-300)


def _agree(mini, dae, rq=1e-8, rv=1e-7, ra=1e-6):
    assert mini.formulation == "minimal" and dae.formulation == "dae"
    np.testing.assert_allclose(mini.t, dae.t, rtol=0, atol=0)
    assert np.max(np.abs(mini.q - dae.q)) <= rq
    assert _close(mini.qd, dae.qd, rv)
    assert _close(mini.qdd, dae.qdd, ra)
    assert _close(mini.multipliers, dae.multipliers, ra)
    assert _close(mini.kinetic_energy, dae.kinetic_energy, rv)
    assert _close(mini.potential_energy, dae.potential_energy, rv)
    assert _close(mini.input_power, dae.input_power, rv)
    assert _close(mini.dissipated_power, dae.dissipated_power, rv)
    assert mini.constraint_violation <= 1e-10
    for e in mini.mechanism.joints:  # joint forces read the same way from both
        assert _close(mini.joint_force(e.name), dae.joint_force(e.name), ra)


def test_term1_four_bar_auto_is_minimal_and_agrees_with_the_dae():
    m = load_mechanism(TERM1)
    t = np.linspace(0, 0.15, 16)
    mini = simulate(m, 0.15, efforts={"crank": 1.0}, t_eval=t)
    dae = simulate(m, 0.15, efforts={"crank": 1.0}, t_eval=t, method="dae")
    assert "four-bar closed form" in mini.message and mini.success
    _agree(mini, dae)
    assert mini.body_state("crank")["angle"][-1] > mini.body_state("crank")["angle"][0] + 2 * np.pi  # it turns


def _slider_crank(loads=None):
    mech = slider_crank(0.1, 0.3, 0.02, theta="40 deg", speed=1.0)
    spec = mech.spec.model_dump(mode="json")
    spec["bodies"] = {
        "crank": {"mass": "1.2 kg", "inertia": "0.004 kg*m^2", "cg": [0.03, 0.03]},
        "rod": {"mass": "2.0 kg", "inertia": "0.02 kg*m^2", "cg": spec["joints"]["A"]["at"]},
        "slider": {"mass": "0.8 kg", "inertia": "0.001 kg*m^2", "cg": spec["joints"]["B"]["at"]},
    }
    spec["points"] = {
        "P": {"body": "ground", "at": [0.6, 0.02]},
        "S": {"body": "slider", "at": spec["joints"]["B"]["at"]},
    }
    spec["gravity"] = ["0 m/s^2", "-9.81 m/s^2"]
    spec["loads"] = loads or {}
    return compile_mechanism(spec_from_data(spec))


SPRINGS = {
    "spring": {
        "type": "spring_damper",
        "ends": ["P", "S"],
        "stiffness": "300 N/m",
        "damping": "0 N*s/m",
        "free_length": "0.25 m",
    },
    "push": {"type": "force", "body": "slider", "at": "S", "value": ["-4 N", "0 N"]},
}
DAMPED = {
    **SPRINGS,
    "spring": {**SPRINGS["spring"], "damping": "3 N*s/m"},
    "pin": {"type": "damper", "joint": "O2", "coefficient": "0.02 N*m*s"},
}


@pytest.mark.parametrize("loads", [{}, DAMPED], ids=["gravity", "springs and dampers"])
def test_slider_crank_with_gravity_auto_vs_dae(loads):
    m = _slider_crank(loads)
    t = np.linspace(0, 0.6, 13)
    mini = simulate(m, 0.6, efforts={"crank": 3.0}, t_eval=t)
    dae = simulate(m, 0.6, efforts={"crank": 3.0}, t_eval=t, method="dae")
    assert "Fourier tables" in mini.message
    _agree(mini, dae)


def test_energy_balance_on_the_minimal_path():
    u = 3.0
    # conservative loads (gravity, spring, constant force): T + V - W_effort - W_force is constant
    m = _slider_crank(SPRINGS)
    t = np.linspace(0, 2.0, 4001)
    r = simulate(m, 2.0, efforts={"crank": u}, t_eval=t, rtol=1e-12, atol=1e-14)
    assert r.formulation == "minimal"
    theta = r.body_state("crank")["angle"]
    slider_x = r.body_state("slider")["x"]
    w_in = u * (theta - theta[0])
    w_ext = -4.0 * (slider_x - slider_x[0])
    E = r.energy - r.energy[0] - w_in - w_ext
    assert np.max(np.abs(E)) <= 1e-9 * np.max(np.abs(w_in))
    assert theta[-1] - theta[0] > 4 * np.pi
    # with dampers: the dissipated energy (>= 0) closes the balance (trapezoid on 4001 samples)
    r = simulate(_slider_crank(DAMPED), 2.0, efforts={"crank": u}, t_eval=t, rtol=1e-12, atol=1e-14)
    assert r.formulation == "minimal" and np.all(r.dissipated_power >= 0)
    theta = r.body_state("crank")["angle"]
    slider_x = r.body_state("slider")["x"]
    lost = np.concatenate([[0.0], np.cumsum(0.5 * (r.dissipated_power[1:] + r.dissipated_power[:-1]) * np.diff(t))])
    E = r.energy - r.energy[0] - u * (theta - theta[0]) + 4.0 * (slider_x - slider_x[0]) + lost
    assert lost[-1] > 0.1 * u * (theta[-1] - theta[0])
    assert np.max(np.abs(E)) <= 1e-5 * lost[-1]


def _pendulum(length, theta0_deg, driver, inertia=0.0, cg=None):
    th = np.radians(theta0_deg)
    spec = {
        "name": "point-mass pendulum",
        "units": {"length": "m", "angle": "deg"},
        "bodies": {
            "bob": {
                "mass": 2.0,
                "inertia": inertia,
                "cg": cg if cg is not None else [float(length * np.sin(th)), float(-length * np.cos(th))],
            }
        },
        "joints": {"O": {"type": "revolute", "links": ["ground", "bob"], "at": [0, 0]}},
        "gravity": ["0 m/s^2", "-9.81 m/s^2"],
    }
    if driver:
        spec["drivers"] = {"swing": {"type": "angle", "joint": "O", "motion": {"type": "constant_speed", "speed": 1.0}}}
    return compile_mechanism(spec_from_data(spec))


def test_point_mass_pendulum_period_on_both_paths():
    L, th0 = 0.8, 60.0
    period = 4 * np.sqrt(L / 9.81) * ellipk(np.sin(np.radians(th0) / 2) ** 2)  # exact, large amplitude
    free = _pendulum(L, th0, driver=False)
    turn = sign_change(lambda t, q, qd: qd[2], "turn")
    r = simulate(free, 1.2 * period, rtol=1e-12, atol=1e-14, events=[turn])
    assert r.formulation == "dae" and r.success
    np.testing.assert_allclose([e.t for e in r.events], [period / 2, period], rtol=0, atol=1e-9)
    # the same pendulum with its pivot as the coordinate goes through minimal coordinates
    t = np.linspace(0, 1.2 * period, 40)
    mini = simulate(_pendulum(L, th0, driver=True), 1.2 * period, rtol=1e-12, atol=1e-14, t_eval=t)
    dae = simulate(free, 1.2 * period, rtol=1e-12, atol=1e-14, t_eval=t)
    assert mini.formulation == "minimal"
    assert np.max(np.abs(mini.q - dae.q)) <= 1e-9
    assert _close(mini.multipliers, dae.multipliers, 1e-8)
    # the pin carries gravity and the centripetal force: at the bottom |F| = m g (3 - 2 cos th0)
    fb = simulate(free, period / 4, rtol=1e-12, atol=1e-14, t_eval=[period / 4])
    assert np.linalg.norm(fb.joint_force("O")[-1]) == pytest.approx(
        2.0 * 9.81 * (3 - 2 * np.cos(np.radians(th0))), rel=1e-8
    )
    # a point mass pinned at its centre has a free rotation: refused, naming the body
    with pytest.raises(SimulationError, match="bob"):
        simulate(_pendulum(L, th0, driver=False, cg=[0.0, 0.0]), 0.1)


def test_auto_falls_back_to_the_dae_and_says_why():
    fric = load_mechanism(EX / "dynamics" / "slider_crank_term2.yaml")
    r = simulate(fric, 0.01, efforts={"crank": 0.01})
    assert r.formulation == "dae" and "friction" in r.message and "augmented DAE" in r.message
    with pytest.raises(UnsupportedError, match="friction"):
        simulate(fric, 0.01, method="minimal")
    m = _slider_crank()
    r = simulate(m, 0.01, efforts={"crank": lambda t: 1.0})
    assert r.formulation == "dae" and "function" in r.message
    r = simulate(seeds_four_bar(), 0.01, efforts={"crank": 1.0})  # a change-point four-bar
    assert r.formulation == "dae" and "change point" in r.message
    two = {
        "name": "double pendulum, one driver",
        "bodies": {"upper": {"mass": 1.0, "inertia": 0.1, "cg": [0.5, 0.0]}, "lower": {"mass": 1.0, "inertia": 0.1}},
        "joints": {
            "O": {"type": "revolute", "links": ["ground", "upper"], "at": [0, 0]},
            "P": {"type": "revolute", "links": ["upper", "lower"], "at": [1, 0]},
        },
        "drivers": {"d": {"type": "angle", "joint": "O", "motion": {"type": "constant_speed", "speed": 1.0}}},
        "gravity": ["0 m/s^2", "-9.81 m/s^2"],
    }
    r = simulate(compile_mechanism(spec_from_data(two)), 0.05, efforts={"d": 0.5})
    assert r.success and r.formulation == "dae" and "degrees of freedom" in r.message
    r = simulate(m, 0.01, method="RK45")  # legacy: an integrator name means the DAE with it
    assert r.formulation == "dae" and r.method == "RK45"
    with pytest.raises(SimulationError, match="unknown integrator"):
        simulate(m, 0.01, integrator="Euler")


def test_cli_simulate_term1_takes_the_minimal_path(tmp_path, capsys):
    code = main(["simulate", str(TERM1), "--t-end", "1", "--effort", "crank=1", "-o", str(tmp_path / "a"), "--json"])
    out = capsys.readouterr().out
    assert code == 0
    s = json.loads(out)
    assert s["formulation"] == "minimal" and s["success"] and s["max_constraint_violation"] <= 1e-9
    assert json.loads((tmp_path / "a" / "summary.json").read_text())["formulation"] == "minimal"
    code = main(
        [
            "simulate",
            str(TERM1),
            "--t-end",
            "0.01",
            "--effort",
            "crank=1",
            "-o",
            str(tmp_path / "b"),
            "--json",
            "--method",
            "dae",
            "--samples",
            "5",
        ]
    )
    assert code == 0 and json.loads(capsys.readouterr().out)["formulation"] == "dae"
