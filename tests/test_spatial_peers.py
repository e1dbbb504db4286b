"""Serial chains against peer models built independently of kinematica's chain.

The peers here never see a kinematica model: the Robotics Toolbox's own ``models.DH.Puma560()``
(motor inertia, viscous and Coulomb friction set to zero) and Pinocchio's own URDF parser
(``pin.buildModelFromUrdf``) reading the same file as :func:`~kinematica.spatial.urdf.load_urdf`.
"""

import numpy as np
import pinocchio as pin
import pytest
import roboticstoolbox as rtb

from kinematica.spatial import (
    forward_dynamics,
    frame_placement,
    gravity_torques,
    inverse_dynamics,
    jacobian,
    link,
    mass_matrix,
    point_kinematics,
    point_mass,
    puma560,
    rigid_body,
)
from kinematica.spatial.model import combine, rot_x, rot_z, trans
from kinematica.spatial.urdf import load_urdf

rng = np.random.default_rng(16)


def _rel(a, b):
    return float(np.abs(a - b).max() / max(1.0, np.abs(b).max()))


# ----------------------------------------------------------------------------- mass properties


def test_a_pure_rotational_inertia_survives_combination():
    rot = rigid_body(0.0, (0.3, -0.2, 0.1), (0.0, 0.35, 0.0))
    m, c, inertia = combine([rot])
    assert m == 0.0 and np.allclose(c, 0.0)
    assert np.array_equal(inertia, np.diag([0.0, 0.35, 0.0]))
    # with a point mass: the rotational inertia is the same about every point, the point adds nothing
    m, c, inertia = combine([rot, point_mass(2.0, (1.0, 0.0, 0.0))])
    assert m == 2.0 and np.allclose(c, (1.0, 0.0, 0.0))
    assert np.allclose(inertia, np.diag([0.0, 0.35, 0.0]), atol=1e-15)
    # two offset masses and a rotational inertia: parallel axes for the masses only
    m, c, inertia = combine([rot, point_mass(1.0, (0.0, 0.0, 1.0)), point_mass(1.0, (0.0, 0.0, -1.0))])
    assert np.allclose(inertia, np.diag([2.0, 2.35, 0.0]), atol=1e-15)
    assert np.array_equal(link("l", [rot]).inertia, np.diag([0.0, 0.35, 0.0]))


def _rtb_puma():
    robot = rtb.models.DH.Puma560()
    for lk in robot.links:
        lk.Jm, lk.B, lk.Tc = 0.0, 0.0, [0.0, 0.0]
    return robot


def test_puma560_against_the_robotics_toolboxs_own_model():
    robot, ch = _rtb_puma(), puma560()
    assert robot.links[0].m == 0 and robot.links[0].I[1, 1] == 0.35  # the case that was dropped
    g = np.array(ch.gravity)
    for _ in range(20):
        q, qd, qdd = rng.uniform(-np.pi, np.pi, 6), rng.normal(0, 2, 6), rng.normal(0, 3, 6)
        assert _rel(mass_matrix(ch, q), robot.inertia(q)) < 1e-12
        assert _rel(inverse_dynamics(ch, q, qd, qdd), robot.rne(q, qd, qdd, gravity=g)) < 1e-12
        assert _rel(gravity_torques(ch, q), robot.gravload(q, gravity=g)) < 1e-12
    # with the motor inertia left in, the toolbox adds G² Jm to the diagonal, nothing else
    full = rtb.models.DH.Puma560()
    q = rng.uniform(-np.pi, np.pi, 6)
    added = np.array([lk.G**2 * lk.Jm for lk in full.links])
    assert _rel(full.inertia(q) - np.diag(added), mass_matrix(ch, q)) < 1e-12


# ----------------------------------------------------------------------------- URDF against Pinocchio's parser


def _inertial(m, xyz=(0, 0, 0), rpy=(0, 0, 0), I=(0, 0, 0, 0, 0, 0)):  # noqa: E741
    xx, yy, zz, xy, yz, xz = I
    return (
        f'<inertial><origin xyz="{" ".join(map(str, xyz))}" rpy="{" ".join(map(str, rpy))}"/>'
        f'<mass value="{m}"/><inertia ixx="{xx}" ixy="{xy}" ixz="{xz}" iyy="{yy}" iyz="{yz}" izz="{zz}"/></inertial>'
    )


def _urdf(name, links, joints):
    """A URDF document: links as (name, inertial-or-None), joints as (name, type, parent, child, xyz, rpy, axis)."""
    out = [f'<?xml version="1.0"?>\n<robot name="{name}">']
    for lname, inertial in links:
        out.append(f'  <link name="{lname}">{inertial or ""}</link>')
    for jname, jtype, parent, child, xyz, rpy, axis in joints:
        body = (
            f'<parent link="{parent}"/><child link="{child}"/>'
            f'<origin xyz="{" ".join(map(str, xyz))}" rpy="{" ".join(map(str, rpy))}"/>'
        )
        if jtype != "fixed":
            body += f'<axis xyz="{" ".join(map(str, axis))}"/>'
        if jtype in ("revolute", "prismatic"):
            body += '<limit lower="-3" upper="3" effort="100" velocity="3"/>'
        out.append(f'  <joint name="{jname}" type="{jtype}">{body}</joint>')
    out.append("</robot>\n")
    return "\n".join(out)


def _pin_q(model, chain, q):
    """Pinocchio's configuration from joint values (continuous joints are (cos, sin))."""
    qp = np.empty((len(q), model.nq))
    for i, name in enumerate(chain.joint_names):
        jm = model.joints[model.getJointId(name)]
        if jm.nq == 2:
            qp[:, jm.idx_q], qp[:, jm.idx_q + 1] = np.cos(q[:, i]), np.sin(q[:, i])
        else:
            qp[:, jm.idx_q] = q[:, i]
    return qp


def _pin_v(model, chain, v):
    out = np.empty((len(v), model.nv))
    for i, name in enumerate(chain.joint_names):
        out[:, model.joints[model.getJointId(name)].idx_v] = v[:, i]
    return out


def _against_pinocchio(path, N=25, tol=1e-10):
    """RNEA, CRBA, ABA and gravity of load_urdf(path) against pin.buildModelFromUrdf(path), relative."""
    ch = load_urdf(path)
    model = pin.buildModelFromUrdf(str(path))
    data = model.createData()
    assert model.nv == ch.n
    q = rng.uniform(-np.pi, np.pi, (N, ch.n))
    qd, qdd, tau = rng.normal(0, 2, (3, N, ch.n))
    qp, vp, ap, taup = _pin_q(model, ch, q), _pin_v(model, ch, qd), _pin_v(model, ch, qdd), _pin_v(model, ch, tau)
    perm = [model.joints[model.getJointId(nm)].idx_v for nm in ch.joint_names]
    ours = inverse_dynamics(ch, q, qd, qdd), mass_matrix(ch, q), forward_dynamics(ch, q, qd, tau)
    grav = gravity_torques(ch, q)
    for k in range(N):
        assert _rel(ours[0][k], pin.rnea(model, data, qp[k], vp[k], ap[k])[perm]) < tol
        Mp = pin.crba(model, data, qp[k])
        Mp = np.triu(Mp) + np.triu(Mp, 1).T
        assert _rel(ours[1][k], Mp[np.ix_(perm, perm)]) < tol
        assert _rel(ours[2][k], pin.aba(model, data, qp[k], vp[k], taup[k])[perm]) < tol
        assert _rel(grav[k], pin.computeGeneralizedGravity(model, data, qp[k])[perm]) < tol
    return ch, model


def test_zero_mass_urdf_link_keeps_its_inertia_against_pinocchio(tmp_path):
    """A URDF link of mass 0 with an inertia (rotated inertial frame) moves like Pinocchio's."""
    text = _urdf(
        "rotor_arm",
        [
            ("base", _inertial(5.0, I=(1, 1, 1, 0, 0, 0))),
            ("rotor", _inertial(0.0, (0.2, 0.1, -0.3), (0.3, -0.2, 0.5), (0.02, 0.35, 0.05, 0.001, -0.002, 0.003))),
            ("arm", _inertial(2.0, (0.25, 0.0, 0.01), (0, 0.1, 0), (0.01, 0.04, 0.045, 0.0, 0.001, 0.0))),
            ("hand", _inertial(0.0, (0.0, 0.0, 0.0), (0, 0, 0), (0.004, 0.002, 0.003, 0.0, 0.0, 0.0))),
        ],
        [
            ("j1", "revolute", "base", "rotor", (0, 0, 0.4), (0, 0, 0.2), (0, 0, 1)),
            ("j2", "revolute", "rotor", "arm", (0.05, 0.1, 0.2), (1.2, 0.1, -0.4), (0, 0.6, 0.8)),
            ("j3", "continuous", "arm", "hand", (0.5, 0, 0), (0, 0, 0), (1, 0, 0)),
        ],
    )
    path = tmp_path / "rotor_arm.urdf"
    path.write_text(text)
    ch, _ = _against_pinocchio(path)
    # the trace of an inertia is the same in every frame: 0.02 + 0.35 + 0.05
    assert ch.links[0].mass == 0.0 and np.trace(ch.links[0].inertia) == pytest.approx(0.42, rel=1e-14)


def test_transport_keeps_a_rotational_inertia():
    """A massless link with an inertia behind a rotated, offset child transform: M[0,0] = its z-inertia."""
    from kinematica.spatial.model import Joint, _ro, build_chain

    B = rot_x(0.7) @ trans(0.3, 0.2, 0.1)
    I = np.array([[0.2, 0.01, 0.0], [0.01, 0.3, 0.02], [0.0, 0.02, 0.4]])  # noqa: E741
    j = Joint("j", "revolute", _ro(np.eye(4)), _ro([0.0, 0.0, 1.0]), _ro(B))
    ch = build_chain([j], [link("l", [rigid_body(0.0, (1.0, 2.0, 3.0), I)])])
    R = B[:3, :3]
    assert mass_matrix(ch, [0.4])[0, 0] == pytest.approx((R @ I @ R.T)[2, 2], rel=1e-14)


HALF_PI = 1.570796325
UR5_LINKS = [  # ur_description's UR5 (Universal Robots' published masses, cylinder inertias)
    ("world", None),
    ("base_link", _inertial(4.0, I=(0.00443333156, 0.00443333156, 0.0072, 0, 0, 0))),
    ("base", None),
    ("shoulder_link", _inertial(3.7, I=(0.010267495893, 0.010267495893, 0.00666, 0, 0, 0))),
    ("upper_arm_link", _inertial(8.393, (0, 0, 0.28), I=(0.22689067591, 0.22689067591, 0.0151074, 0, 0, 0))),
    ("forearm_link", _inertial(2.275, (0, 0, 0.25), I=(0.049443313556, 0.049443313556, 0.004095, 0, 0, 0))),
    ("camera", _inertial(0.35, (0.02, -0.01, 0.03), (0.4, 0.2, -0.1), (4e-4, 3e-4, 2e-4, 1e-5, 0, -2e-5))),
    ("wrist_1_link", _inertial(1.219, I=(0.111172755531, 0.111172755531, 0.21942, 0, 0, 0))),
    ("wrist_2_link", _inertial(1.219, I=(0.111172755531, 0.111172755531, 0.21942, 0, 0, 0))),
    ("wrist_3_link", _inertial(0.1879, I=(0.0171364731454, 0.0171364731454, 0.033822, 0, 0, 0))),
    ("ee_link", None),
    ("tool0", None),
    ("gripper", _inertial(0.8, (0.0, 0.0, 0.06), (0, 0, 0.3), (2e-3, 2.5e-3, 1e-3, 0, 0, 0))),
]
UR5_JOINTS = [
    ("world_joint", "fixed", "world", "base_link", (0, 0, 0), (0, 0, 0), None),
    ("base_link-base_fixed_joint", "fixed", "base_link", "base", (0, 0, 0), (0, 0, -3.14159265), None),
    ("shoulder_pan_joint", "revolute", "base_link", "shoulder_link", (0, 0, 0.089159), (0, 0, 0), (0, 0, 1)),
    ("shoulder_lift_joint", "revolute", "shoulder_link", "upper_arm_link", (0, 0.13585, 0), (0, HALF_PI, 0), (0, 1, 0)),
    ("elbow_joint", "revolute", "upper_arm_link", "forearm_link", (0, -0.1197, 0.425), (0, 0, 0), (0, 1, 0)),
    ("camera_mount", "fixed", "forearm_link", "camera", (0.05, 0.04, 0.2), (0.1, -0.3, 0.7), None),
    ("wrist_1_joint", "revolute", "forearm_link", "wrist_1_link", (0, 0, 0.39225), (0, HALF_PI, 0), (0, 1, 0)),
    ("wrist_2_joint", "revolute", "wrist_1_link", "wrist_2_link", (0, 0.093, 0), (0, 0, 0), (0, 0, 1)),
    ("wrist_3_joint", "revolute", "wrist_2_link", "wrist_3_link", (0, 0, 0.09465), (0, 0, 0), (0, 1, 0)),
    ("ee_fixed_joint", "fixed", "wrist_3_link", "ee_link", (0, 0.0823, 0), (0, 0, HALF_PI), None),
    ("wrist_3_link-tool0_fixed_joint", "fixed", "wrist_3_link", "tool0", (0, 0.0823, 0), (-HALF_PI, 0, 0), None),
    ("gripper_mount", "fixed", "tool0", "gripper", (0, 0, 0.01), (0, 0, 0.5), None),
]


@pytest.fixture(scope="module")
def ur5_path(tmp_path_factory):
    path = tmp_path_factory.mktemp("ur5") / "ur5.urdf"
    path.write_text(_urdf("ur5", UR5_LINKS, UR5_JOINTS))
    return path


def test_ur5_with_massless_fixed_frames_loads_as_written_and_matches_pinocchio(ur5_path):
    """Massless ``world``, ``base``, ``ee_link``, ``tool0``; fixed frames branching at base_link and wrist_3_link."""
    ch, model = _against_pinocchio(ur5_path)
    assert ch.joint_names == (
        "shoulder_pan_joint",
        "shoulder_lift_joint",
        "elbow_joint",
        "wrist_1_joint",
        "wrist_2_joint",
        "wrist_3_joint",
    )
    assert set(ch.frame_names) == {"world", "base_link", "base", "camera", "ee_link", "tool0", "gripper"}
    # the camera's and the gripper's masses are folded into their moving links
    assert ch.links[2].mass == pytest.approx(2.275 + 0.35) and ch.links[5].mass == pytest.approx(0.1879 + 0.8)
    data = model.createData()
    q = rng.uniform(-np.pi, np.pi, (10, 6))
    qp = _pin_q(model, ch, q)
    for name in ("tool0", "ee_link", "gripper", "camera", "base", "wrist_2_link"):
        T = frame_placement(ch, q, name)
        J = jacobian(ch, q, name)
        fid = model.getFrameId(name)
        for k in range(len(q)):
            pin.framesForwardKinematics(model, data, qp[k])
            assert np.abs(T[k] - data.oMf[fid].homogeneous).max() < 1e-12, name
            Jp = pin.computeFrameJacobian(model, data, qp[k], fid, pin.LOCAL_WORLD_ALIGNED)
            assert np.abs(J[k] - Jp).max() < 1e-12, name
    # a frame on the base does not move; a point on tool0 moves as the Jacobian says
    assert np.abs(jacobian(ch, q, "base")).max() == 0.0
    assert np.allclose(frame_placement(ch, q, "base")[3], rot_z(-3.14159265), atol=1e-15)
    qd = rng.normal(size=(10, 6))
    pk = point_kinematics(ch, q, qd, link="tool0", point=(0.0, 0.0, 0.1))
    Jp = jacobian(ch, q, "tool0", point=(0.0, 0.0, 0.1))
    assert np.abs(pk.velocity - np.einsum("nij,nj->ni", Jp[:, :3], qd)).max() < 1e-12
    tip = frame_placement(ch, q, "tool0") @ np.array([0.0, 0.0, 0.1, 1.0])
    assert np.abs(pk.position - tip[:, :3]).max() < 1e-12


def test_unknown_frame_names_the_choices(ur5_path):
    from kinematica.spatial import StateError

    ch = load_urdf(ur5_path)
    with pytest.raises(StateError, match=r"no link or frame 'tool1'.*tool0"):
        frame_placement(ch, np.zeros(6), "tool1")
    # the frames survive a change of gravity or payload
    assert ch.with_gravity((0, 0, -1.62)).frame_names == ch.frame_names == ch.with_payload(1.0).frame_names


PANDA_LINKS = [  # franka_description's Panda; masses, centres and inertias identified by Gaz et al. (2019)
    ("panda_link0", _inertial(2.9, (-0.025566, -2.88e-05, 0.057332), I=(0.00782, 0.0109, 0.0102, 0, 0, 0))),
    (
        "panda_link1",
        _inertial(
            4.970684, (0.003875, 0.002081, -0.04762), I=(0.70337, 0.70661, 0.0091170, -0.000139, 0.019169, 0.0067720)
        ),
    ),
    (
        "panda_link2",
        _inertial(
            0.646926, (-0.003141, -0.02872, 0.003495), I=(0.0079620, 0.028110, 0.025995, -0.003925, 0.000704, 0.010254)
        ),
    ),
    (
        "panda_link3",
        _inertial(
            3.228604, (0.027518, 0.039252, -0.066502), I=(0.037242, 0.036155, 0.010830, -0.004761, -0.012805, -0.011396)
        ),
    ),
    (
        "panda_link4",
        _inertial(
            3.587895, (-0.05317, 0.104419, 0.027454), I=(0.025853, 0.019552, 0.028323, 0.007796, 0.008641, -0.001332)
        ),
    ),
    (
        "panda_link5",
        _inertial(
            1.225946, (-0.011953, 0.041065, -0.038437), I=(0.035549, 0.029474, 0.008627, -0.002117, 0.000229, -0.004037)
        ),
    ),
    (
        "panda_link6",
        _inertial(
            1.666555,
            (0.060149, -0.014117, -0.010517),
            I=(0.0019640, 0.0043540, 0.0054330, 0.000109, 0.000341, -0.001158),
        ),
    ),
    (
        "panda_link7",
        _inertial(
            0.735522,
            (0.010517, -0.004252, 0.061597),
            I=(0.012516, 0.010027, 0.0048150, -0.000428, -0.000741, -0.001196),
        ),
    ),
    ("panda_link8", None),
    ("panda_hand", _inertial(0.73, (-0.01, 0.0, 0.03), I=(0.001, 0.0025, 0.0017, 0, 0, 0))),
    ("panda_leftfinger", _inertial(0.015, (0.0, 0.01, 0.02), I=(2.375e-6, 2.375e-6, 7.5e-7, 0, 0, 0))),
    ("panda_rightfinger", _inertial(0.015, (0.0, -0.01, 0.02), I=(2.375e-6, 2.375e-6, 7.5e-7, 0, 0, 0))),
    ("panda_hand_tcp", None),
]
_P = 1.5707963267948966
PANDA_JOINTS = [
    ("panda_joint1", "revolute", "panda_link0", "panda_link1", (0, 0, 0.333), (0, 0, 0), (0, 0, 1)),
    ("panda_joint2", "revolute", "panda_link1", "panda_link2", (0, 0, 0), (-_P, 0, 0), (0, 0, 1)),
    ("panda_joint3", "revolute", "panda_link2", "panda_link3", (0, -0.316, 0), (_P, 0, 0), (0, 0, 1)),
    ("panda_joint4", "revolute", "panda_link3", "panda_link4", (0.0825, 0, 0), (_P, 0, 0), (0, 0, 1)),
    ("panda_joint5", "revolute", "panda_link4", "panda_link5", (-0.0825, 0.384, 0), (-_P, 0, 0), (0, 0, 1)),
    ("panda_joint6", "revolute", "panda_link5", "panda_link6", (0, 0, 0), (_P, 0, 0), (0, 0, 1)),
    ("panda_joint7", "revolute", "panda_link6", "panda_link7", (0.088, 0, 0), (_P, 0, 0), (0, 0, 1)),
    ("panda_joint8", "fixed", "panda_link7", "panda_link8", (0, 0, 0.107), (0, 0, 0), None),
    ("panda_hand_joint", "fixed", "panda_link8", "panda_hand", (0, 0, 0), (0, 0, -0.7853981633974483), None),
    ("panda_finger_joint1", "prismatic", "panda_hand", "panda_leftfinger", (0, 0, 0.0584), (0, 0, 0), (0, 1, 0)),
    ("panda_finger_joint2", "prismatic", "panda_hand", "panda_rightfinger", (0, 0, 0.0584), (0, 0, 0), (0, -1, 0)),
    ("panda_hand_tcp_joint", "fixed", "panda_hand", "panda_hand_tcp", (0, 0, 0.1034), (0, 0, 0), None),
]


def test_panda_with_two_fingers_is_a_tree_and_matches_pinocchio(tmp_path):
    """Seven revolute joints and two prismatic fingers on the hand: RNEA, CRBA, ABA against Pinocchio's parser."""
    path = tmp_path / "panda.urdf"
    path.write_text(_urdf("panda", PANDA_LINKS, PANDA_JOINTS))
    ch, model = _against_pinocchio(path)
    assert ch.n == 9 and not ch.is_chain and ch.parents == (-1, 0, 1, 2, 3, 4, 5, 6, 6)
    assert ch.joint_names[7:] == ("panda_finger_joint1", "panda_finger_joint2")
    q = rng.uniform(-1, 1, (12, 9))
    M = mass_matrix(ch, q)
    assert np.abs(M[:, 7, 8]).max() == 0.0  # the fingers are on different branches: no coupling
    assert np.all(np.linalg.eigvalsh(M) > 0)
    # every link's and frame's placement and Jacobian: a finger's moves with joints 1-7 and its own only
    data = model.createData()
    qp = _pin_q(model, ch, q)
    perm = [model.joints[model.getJointId(nm)].idx_v for nm in ch.joint_names]
    for name in ("panda_leftfinger", "panda_rightfinger", "panda_hand_tcp", "panda_link4"):
        T, J = frame_placement(ch, q, name), jacobian(ch, q, name)
        fid = model.getFrameId(name)
        for k in range(len(q)):
            pin.framesForwardKinematics(model, data, qp[k])
            assert np.abs(T[k] - data.oMf[fid].homogeneous).max() < 1e-12, name
            Jp = pin.computeFrameJacobian(model, data, qp[k], fid, pin.LOCAL_WORLD_ALIGNED)[:, perm]
            assert np.abs(J[k] - Jp).max() < 1e-12, name
    assert np.abs(jacobian(ch, q, "panda_leftfinger")[..., 8]).max() == 0.0
    # the tree through the same identities as the chains: RNEA = M qdd + C qd + g, ABA inverts RNEA
    qd, qdd = rng.normal(size=(2, 12, 9))
    tau = inverse_dynamics(ch, q, qd, qdd)
    b = inverse_dynamics(ch, q, qd, np.zeros_like(qdd))
    assert _rel(tau, b + np.einsum("nij,nj->ni", M, qdd)) < 1e-12
    assert _rel(forward_dynamics(ch, q, qd, tau), qdd) < 1e-9
    assert _rel(forward_dynamics(ch, q, qd, tau, method="mass_matrix"), qdd) < 1e-9
    # a large batch goes through the parallel kernels and agrees with the small one
    qb = rng.uniform(-1, 1, (25_000, 9))
    big = inverse_dynamics(ch, qb, qb, qb)
    assert _rel(big[:50], inverse_dynamics(ch, qb[:50], qb[:50], qb[:50])) < 1e-13


def test_a_tree_from_parents_and_bad_parents_are_named():
    from kinematica.spatial import ArmModelError, build_chain
    from kinematica.spatial.model import Joint, _ro

    def j(name, z):
        return Joint(name, "revolute", _ro(trans(0.1, 0.0, z)), _ro([0.0, 1.0, 0.0]), _ro(np.eye(4)))

    lk = [link(f"l{i}", [rigid_body(1.0, (0.2, 0, 0), (0.01, 0.02, 0.03))]) for i in range(3)]
    tree = build_chain([j("a", 0.0), j("b", 0.1), j("c", -0.1)], lk, parents=[-1, 0, 0])
    assert tree.parents == (-1, 0, 0) and tree.with_payload(1.0).parents == (-1, 0, 0)
    with pytest.raises(ArmModelError, match=r"joints\.c\.parent: expected a link index in -1\.\.1"):
        build_chain([j("a", 0.0), j("b", 0.1), j("c", -0.1)], lk, parents=[-1, 0, 2])


@pytest.mark.parametrize("name", ["ur5", "panda"])
def test_example_urdfs_are_the_tested_ones_and_match_pinocchio(name):
    """examples/arms/{ur5,panda}.urdf (the benchmark's models) are the documents written above."""
    from pathlib import Path

    path = Path(__file__).resolve().parents[1] / "examples" / "arms" / f"{name}.urdf"
    links, joints = (UR5_LINKS, UR5_JOINTS) if name == "ur5" else (PANDA_LINKS, PANDA_JOINTS)
    text = path.read_text()
    body = [ln for ln in text.splitlines() if not ln.startswith("<!--")]
    assert body == _urdf(name, links, joints).splitlines()
    _against_pinocchio(path, N=5)
