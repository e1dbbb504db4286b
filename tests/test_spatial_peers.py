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
    gravity_torques,
    inverse_dynamics,
    link,
    mass_matrix,
    point_mass,
    puma560,
    rigid_body,
)
from kinematica.spatial.model import combine, rot_x, trans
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
