"""The cam joint in the planar model: exact Jacobian and gamma, and cam-driven linkages solved by Newton."""

import math
from pathlib import Path

import numpy as np
import pytest

from kinematica.cams import design_from_data
from kinematica.cams.mechanisms import cam_follower_mechanism
from kinematica.cams.profile import _arm_start
from kinematica.errors import ModelError
from kinematica.kinematics import solve_sweep
from kinematica.kinematics.constraints import BodyStates, element_rows
from kinematica.model import compile_mechanism, load_mechanism

EX = Path(__file__).resolve().parents[1] / "examples" / "cams"

ROCKER = {
    "name": "rocker cam",
    "units": {"length": "mm", "angle": "deg"},
    "speed": "60 rpm",
    "follower": {
        "type": "oscillating_roller",
        "base_radius": 40,
        "roller_radius": 10,
        "pivot_distance": 100,
        "arm_length": 80,
    },
    "segments": [
        {"name": "rise", "law": "cycloidal", "rise": 15, "duration": 120},
        {"name": "top", "law": "dwell", "duration": 60},
        {"name": "return", "law": "polynomial_345", "fall": 15, "duration": 120},
        {"name": "low", "law": "dwell", "duration": 60},
    ],
}
SLIDER = {
    "name": "offset roller",
    "units": {"length": "mm", "angle": "deg"},
    "speed": "2 rad/s",
    "follower": {"type": "roller", "base_radius": 40, "roller_radius": 8, "offset": 6, "rotation": "cw"},
    "segments": [
        {"name": "rise", "law": "modified_sine", "rise": 12, "duration": 150},
        {"name": "top", "law": "dwell", "duration": 30},
        {"name": "return", "law": "cycloidal", "fall": 12, "duration": 150},
        {"name": "low", "law": "dwell", "duration": 30},
    ],
}


def test_jacobian_and_gamma_match_finite_differences():
    d = design_from_data(ROCKER)
    mech = compile_mechanism(cam_follower_mechanism(ROCKER, d))
    cam = next(e for e in mech.joints if type(e).__name__ == "Cam")
    rng = np.random.default_rng(1)
    q = mech.sketch_q() + rng.normal(scale=0.01, size=mech.nq)
    qd = rng.normal(size=mech.nq)
    qdd = rng.normal(size=mech.nq)

    def rows(qq, qqd=None):
        st = BodyStates(qq, qqd)
        phi, ji, jj, _, g = element_rows(cam, st, need_gamma=qqd is not None)
        J = np.zeros((1, mech.n_bodies + 1, 3))
        J[:, cam.i] += ji
        J[:, cam.j] += jj
        return phi, J[:, :-1].reshape(1, -1), g

    phi0, J0, g0 = rows(q, qd)
    h = 1e-6
    Jfd = np.array([(rows(q + h * e)[0] - rows(q - h * e)[0]) / (2 * h) for e in np.eye(mech.nq)]).T
    np.testing.assert_allclose(J0, Jfd.reshape(J0.shape), atol=1e-8)

    # second time derivative of Phi along q(t) = q + qd t + qdd t²/2 equals J qdd - gamma
    def phi_t(t):
        return rows(q + qd * t + 0.5 * qdd * t * t)[0][0]

    ddphi = (phi_t(1e-4) - 2 * phi_t(0.0) + phi_t(-1e-4)) / 1e-8
    assert ddphi == pytest.approx(float((J0 @ qdd)[0] - g0[0]), rel=1e-5)


def test_cam_driven_rocker_and_slider_follow_the_program():
    d = design_from_data(ROCKER)
    mech = compile_mechanism(cam_follower_mechanism(ROCKER, d, output_arm=0.05, coupler=0.15))
    t = np.linspace(0, 1.0, 241)  # one revolution at 60 rpm
    res = solve_sweep(mech, t, method="newton")
    assert res.success
    th = d.speed * t
    S, V, A, _ = d.program.evaluate(th)
    b = res.body_state("follower")
    w = d.speed
    np.testing.assert_allclose(b["angle"] - b["angle"][0], -S, atol=1e-10)
    np.testing.assert_allclose(b["omega"], -V * w, atol=1e-9)
    np.testing.assert_allclose(b["alpha"], -A * w * w, atol=1e-7)
    # the slider of the downstream linkage: closed form from the rocker angle
    f = d.follower
    g = _arm_start(f) - S
    B = np.stack((f.pivot_distance - 0.05 * np.cos(g), -0.05 * np.sin(g)), -1)
    x = B[:, 0] + np.sqrt(0.15**2 - B[:, 1] ** 2)
    np.testing.assert_allclose(res.body_state("slider")["x"] - res.body_state("slider")["x"][0], x - x[0], atol=1e-10)


def test_offset_translating_roller_follows_the_program():
    d = design_from_data(SLIDER)
    mech = compile_mechanism(cam_follower_mechanism(SLIDER, d))
    t = np.linspace(0, math.pi, 181)  # one revolution at 2 rad/s
    res = solve_sweep(mech, t, method="newton")
    assert res.success
    S, V, A, _ = d.program.evaluate(d.speed * t)
    b = res.body_state("follower")
    np.testing.assert_allclose(b["y"] - b["y"][0], S, atol=1e-10)
    np.testing.assert_allclose(b["vy"], V * d.speed, atol=1e-9)
    np.testing.assert_allclose(b["ay"], A * d.speed**2, atol=1e-8)


def test_mechanism_file_with_a_cam_file():
    mech = load_mechanism(EX / "cam_rocker.yaml")
    res = solve_sweep(mech, np.linspace(0, 1, 73), method="newton")
    assert res.success
    cam = next(e for e in mech.joints if type(e).__name__ == "Cam")
    S = cam.design.program.evaluate(cam.design.speed * res.t)[0]
    ang = res.body_state("rocker")["angle"]
    np.testing.assert_allclose(ang - ang[0], -S, atol=1e-8)


def test_cam_joint_problems_are_named():
    d = design_from_data(ROCKER)
    data = cam_follower_mechanism(ROCKER, d)
    data["joints"]["contact"]["follower_point"] = [0.03, 0.05]
    with pytest.raises(
        ModelError, match=r"joints.contact.follower_point: is 0.0583095189 m from the cam centre, but the pitch"
    ):
        compile_mechanism(data)
    bad = dict(ROCKER, segments=ROCKER["segments"][:3])
    data = cam_follower_mechanism(ROCKER, d)
    data["joints"]["contact"]["profile"] = bad
    with pytest.raises(ModelError, match=r"joints.contact.profile: the cam: segments: the segments cover 300°"):
        compile_mechanism(data)
