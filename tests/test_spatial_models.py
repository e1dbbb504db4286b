"""Serial-chain models: DH, URDF and arm files agree; kinematics cross-checked; errors are clear."""

from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

from kinematica.errors import KinematicaError, MechanismFileError
from kinematica.spatial import (
    ArmModelError,
    analytic_jacobian,
    dh_chain,
    forward_kinematics,
    horn_chain,
    inverse_dynamics,
    jacobian,
    jacobian_derivative,
    link,
    mass_matrix,
    point_kinematics,
    puma560,
    rigid_body,
)
from kinematica.spatial.files import ArmFileError, load_arm
from kinematica.spatial.urdf import load_urdf

ARMS = Path(__file__).resolve().parents[1] / "examples" / "arms"
rng = np.random.default_rng(3)


def test_yaml_urdf_and_catalogue_give_the_same_dynamics():
    h, y, u = horn_chain(), load_arm(ARMS / "horn_chain.yaml"), load_urdf(ARMS / "horn_chain.urdf")
    q, qd, qdd = rng.normal(size=(3, 30, 3))
    ref = inverse_dynamics(h, q, qd, qdd)
    assert np.abs(inverse_dynamics(y, q, qd, qdd) - ref).max() < 1e-12
    assert np.abs(inverse_dynamics(u, q, qd, qdd) - ref).max() < 1e-12
    assert np.abs(mass_matrix(u, q) - mass_matrix(h, q)).max() < 1e-12
    assert u.joint_names == ("waist", "shoulder", "elbow") and u.joints[1].limits == (-3.1, 3.1)


def test_urdf_agrees_with_pinocchios_own_urdf_parser():
    u = load_urdf(ARMS / "horn_chain.urdf")
    model = pin.buildModelFromUrdf(str(ARMS / "horn_chain.urdf"))
    data = model.createData()
    q, qd, qdd = rng.normal(size=(3, 3))
    # pinocchio's continuous joint uses (cos, sin); build its configuration from the angles
    qp = pin.neutral(model)
    qp[0:2] = np.cos(q[0]), np.sin(q[0])
    qp[2:] = q[1:]
    assert np.abs(pin.rnea(model, data, qp, qd, qdd) - inverse_dynamics(u, q, qd, qdd)).max() < 1e-10


def test_forward_kinematics_of_horn_chain_matches_the_memo():
    ch = horn_chain()
    q = rng.normal(size=(10, 3))
    p = forward_kinematics(ch, q)[:, -1, :3, 3]
    c1, s1, s2, c2 = np.cos(q[:, 0]), np.sin(q[:, 0]), np.sin(q[:, 1]), np.cos(q[:, 1])
    s23, c23 = np.sin(q[:, 1] + q[:, 2]), np.cos(q[:, 1] + q[:, 2])
    r = 0.5 * s2 + 0.4 * s23
    assert np.allclose(p, np.stack([c1 * r, s1 * r, 0.5 + 0.5 * c2 + 0.4 * c23], -1), atol=1e-14)


def test_jacobians_and_point_motion_against_pinocchio_and_differences():
    ch = puma560()
    q, qd, qdd = rng.normal(size=(3, 6))
    J = jacobian(ch, q)
    pk = point_kinematics(ch, q, qd, qdd, link=-1, point=(0.01, 0.02, 0.1))
    Jp = jacobian(ch, q, point=(0.01, 0.02, 0.1))
    assert np.allclose(Jp @ qd, np.concatenate([pk.velocity, pk.angular_velocity]), atol=1e-12)
    acc = Jp @ qdd + jacobian_derivative(ch, q, qd, point=(0.01, 0.02, 0.1))
    assert np.allclose(acc, np.concatenate([pk.acceleration, pk.angular_acceleration]), atol=1e-12)
    # J̇ qd by central differences along the motion
    h = 1e-6
    dJ = (jacobian(ch, q + h * qd, point=(0.01, 0.02, 0.1)) - jacobian(ch, q - h * qd, point=(0.01, 0.02, 0.1))) / (
        2 * h
    )
    assert np.allclose(dJ @ qd, jacobian_derivative(ch, q, qd, point=(0.01, 0.02, 0.1)), atol=1e-6)
    from kinematica.spatial.peers import to_pinocchio

    model = to_pinocchio(ch)
    data = model.createData()
    pin.computeJointJacobians(model, data, q)
    pin.updateFramePlacements(model, data)
    Jw = pin.getJointJacobian(model, data, 6, pin.LOCAL_WORLD_ALIGNED)
    B = ch.arrays.B[-1]  # the joint frame's origin, in the link frame
    Jo = jacobian(ch, q, point=B[:3, :3].T @ -B[:3, 3])
    assert np.allclose(Jw, Jo, atol=1e-12)
    # analytic Jacobian: rates of RPY angles, by differences
    Ja, ang = analytic_jacobian(ch, q)
    _, ang2 = analytic_jacobian(ch, q + h * qd)
    _, ang1 = analytic_jacobian(ch, q - h * qd)
    assert np.allclose(Ja[3:] @ qd, (ang2 - ang1) / (2 * h), atol=1e-6)
    assert forward_kinematics(ch, np.zeros((2, 7, 6))).shape == (2, 7, 6, 4, 4)


def test_model_is_frozen_and_payload_adds_mass():
    ch = horn_chain(payload=0)
    with pytest.raises(Exception):
        ch.name = "x"
    with pytest.raises(ValueError):
        ch.arrays.mass[0] = 1
    heavy = ch.with_payload(2.0)
    q, qd, qdd = rng.normal(size=(3, 5, 3))
    assert np.abs(inverse_dynamics(heavy, q, qd, qdd) - inverse_dynamics(horn_chain(), q, qd, qdd)).max() < 1e-12
    d = ch.symbolic_description()
    assert len(d["links"]) == 3 and d["links"][1]["point_masses"] == ((1.0, (0.0, 0.0, 0.0)),)


def test_bad_models_list_every_problem_with_the_joint():
    bad = link("l", [rigid_body(-1.0, (0, 0, 0), [[1, 2, 0], [0, 1, 0], [0, 0, 1]])])
    with pytest.raises(ArmModelError) as e:
        dh_chain(
            [[0, 0, 0, 0], [0, 0, 0, 0]],
            [bad, link("m")],
            types=["revolute", "spherical"],
            names=["j1", "j2"],
            gravity=(0, 0),
        )
    msg = str(e.value)
    assert "joints.j2.type" in msg and "gravity" in msg and "joints.j1.link.parts.0.mass" in msg
    assert "symmetric" in msg and isinstance(e.value, KinematicaError)
    with pytest.raises(ArmModelError, match=r"expected shape \(n, 4\)"):
        dh_chain([[0, 0, 0]])


def test_arm_file_errors_have_lines(tmp_path):
    f = tmp_path / "arm.yaml"
    f.write_text(
        "name: x\njoints:\n  - name: a\n    dh: {a: 3 kg}\n    link:\n      parts:\n"
        "        - {type: point_mass, mass: 1 kg, at: [0, 0]}\n  - name: a\n",
        encoding="utf-8",
    )
    with pytest.raises(ArmFileError) as e:
        load_arm(f)
    msg = str(e.value)
    assert f"{f}:4: joints.0.dh.a" in msg and "length" in msg and f"{f}:7:" in msg
    f.write_text("joints:\n  - name: a\n    typ: revolute\n", encoding="utf-8")
    with pytest.raises(ArmFileError, match=r":3: joints\.0\.typ: unknown field 'typ'"):
        load_arm(f)
    f.write_text("joints:\n  - name: a\n  - name: a\n", encoding="utf-8")
    with pytest.raises(ArmFileError, match=r"used twice"):
        load_arm(f)
    with pytest.raises(MechanismFileError, match="no such file"):
        load_urdf(tmp_path / "none.urdf")
    u = tmp_path / "branch.urdf"
    u.write_text(
        '<robot name="b"><link name="a"/><link name="b"/><link name="c"/>'
        '<joint name="j1" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/>'
        '<limit lower="-1" upper="1" effort="1" velocity="1"/></joint>'
        '<joint name="j2" type="floating"><parent link="a"/><child link="c"/></joint></robot>'
    )
    with pytest.raises(MechanismFileError) as e:
        load_urdf(u)
    assert "'floating' is not supported" in str(e.value) and "j2" in str(e.value)  # trees load; floating does not
