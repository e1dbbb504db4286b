"""Dynamics of serial chains cross-checked: identities, independent formulas, Pinocchio, the Robotics Toolbox."""

import numpy as np
import pinocchio as pin
import pytest

from kinematica.spatial import _kernels as K
from kinematica.spatial import (
    christoffel_symbols,
    coriolis_matrix,
    coriolis_vector,
    forward_dynamics,
    gravity_torques,
    horn_chain,
    horn_coefficients,
    inverse_dynamics,
    kinetic_energy,
    mass_matrix,
    mass_matrix_derivatives,
    point_kinematics,
    potential_energy,
    puma560,
    scheinman_arm,
    torque_components,
)
from kinematica.spatial.model import StateError, dh_chain, link, rigid_body, thin_rod
from kinematica.spatial.peers import to_pinocchio, to_rtb

rng = np.random.default_rng(7)


def _prismatic_chain():
    rows = [[0.1, np.pi / 2, 0.3, 0.2], [0.0, -np.pi / 2, 0.4, 0.0], [0.25, 0.3, 0.05, 0.1]]
    links = [
        link("a", [rigid_body(2.0, (0.01, -0.02, 0.03), (0.02, 0.03, 0.04, 0.001, -0.002, 0.003))]),
        link("b", [thin_rod(1.5, (0, 0, -0.4), (0, 0, 0))]),
        link("c", [rigid_body(0.7, (-0.1, 0.02, 0.0), (0.01, 0.01, 0.005))]),
    ]
    return dh_chain(rows, links, types=["revolute", "prismatic", "revolute"], gravity=(0.3, -1.0, -9.6))


CHAINS = {
    "horn": horn_chain(),
    "scheinman": scheinman_arm(),
    "puma560": puma560(payload=1.5),
    "prismatic": _prismatic_chain(),
    "modified": dh_chain(
        [[0, 0, 0.2, 0], [0.3, np.pi / 2, 0, 0.1], [0.4, 0, 0.1, 0]],
        [link("l", [thin_rod(1.0, (0, 0, 0), (0.3, 0, 0))])] * 3,
        convention="modified",
    ),
}


def _states(n, N=40):
    return rng.uniform(-np.pi, np.pi, (N, n)), rng.normal(0, 2, (N, n)), rng.normal(0, 3, (N, n))


@pytest.mark.parametrize("name", CHAINS)
def test_rnea_is_m_qdd_plus_c_qd_plus_g(name):
    ch = CHAINS[name]
    q, qd, qdd = _states(ch.n)
    tau = inverse_dynamics(ch, q, qd, qdd)
    M = mass_matrix(ch, q)
    C = coriolis_matrix(ch, q, qd)
    g = gravity_torques(ch, q)
    rhs = np.einsum("bij,bj->bi", M, qdd) + np.einsum("bij,bj->bi", C, qd) + g
    assert np.abs(tau - rhs).max() < 1e-12 * max(1, np.abs(tau).max())
    assert np.allclose(np.einsum("bij,bj->bi", C, qd), coriolis_vector(ch, q, qd), atol=1e-12)
    comp = torque_components(ch, q, qd, qdd)
    assert np.allclose(comp.inertial + comp.coriolis + comp.gravity, comp.total, atol=1e-12)


@pytest.mark.parametrize("name", CHAINS)
def test_mass_matrix_spd_and_dm_minus_2c_skew(name):
    ch = CHAINS[name]
    q, qd, _ = _states(ch.n)
    M = mass_matrix(ch, q)
    assert np.array_equal(M, np.swapaxes(M, -1, -2))
    assert np.linalg.eigvalsh(M).min() > 0
    Mdot = np.einsum("bijk,bk->bij", mass_matrix_derivatives(ch, q), qd)
    S = Mdot - 2 * coriolis_matrix(ch, q, qd)
    assert np.abs(S + np.swapaxes(S, -1, -2)).max() < 1e-12


def test_mass_matrix_derivatives_match_central_differences():
    ch = CHAINS["puma560"]
    q = rng.uniform(-2, 2, ch.n)
    dM = mass_matrix_derivatives(ch, q)
    h = 1e-6
    for k in range(ch.n):
        e = np.zeros(ch.n)
        e[k] = h
        fd = (mass_matrix(ch, q + e) - mass_matrix(ch, q - e)) / (2 * h)
        assert np.allclose(dM[..., k], fd, atol=1e-8)


@pytest.mark.parametrize("name", CHAINS)
def test_forward_dynamics_inverts_rnea_both_methods(name):
    ch = CHAINS[name]
    q, qd, qdd = _states(ch.n)
    tau = inverse_dynamics(ch, q, qd, qdd)
    a1 = forward_dynamics(ch, q, qd, tau, method="aba")
    a2 = forward_dynamics(ch, q, qd, tau, method="mass_matrix")
    assert np.abs(a1 - qdd).max() < 1e-9 and np.abs(a2 - qdd).max() < 1e-9
    assert np.abs(a1 - a2).max() < 1e-9


@pytest.mark.parametrize("name", CHAINS)
def test_power_theorem_and_independent_energies(name):
    ch = CHAINS[name]
    q, qd, qdd = _states(ch.n, 20)
    tau = inverse_dynamics(ch, q, qd, qdd)
    M = mass_matrix(ch, q)
    Mdot = np.einsum("bijk,bk->bij", mass_matrix_derivatives(ch, q), qd)
    dT = np.einsum("bi,bij,bj->b", qd, M, qdd) + 0.5 * np.einsum("bi,bij,bj->b", qd, Mdot, qd)
    # dV/dt and T from the motion of every centre of mass (forward recursion, independent of RNEA/CRBA)
    dV = np.zeros(len(q))
    T = np.zeros(len(q))
    from kinematica.spatial import forward_kinematics

    F = forward_kinematics(ch, q)
    for k, lk in enumerate(ch.links):
        pk = point_kinematics(ch, q, qd, qdd, link=k, point=lk.com)
        dV -= lk.mass * pk.velocity @ ch.gravity
        Rk = F[:, k, :3, :3]
        Iw = Rk @ lk.inertia @ np.swapaxes(Rk, -1, -2)
        w = pk.angular_velocity
        T += 0.5 * lk.mass * np.sum(pk.velocity**2, -1) + 0.5 * np.einsum("bi,bij,bj->b", w, Iw, w)
    power = np.sum(qd * tau, -1)
    assert np.abs(power - dT - dV).max() < 1e-10 * max(1, np.abs(power).max())
    assert np.allclose(kinetic_energy(ch, q, qd), T, rtol=1e-12, atol=1e-12)
    # g(q) is the gradient of V (central differences of the independent FK-based potential)
    h = 1e-6
    g = gravity_torques(ch, q[0])
    for k in range(ch.n):
        e = np.zeros(ch.n)
        e[k] = h
        assert abs((potential_energy(ch, q[0] + e) - potential_energy(ch, q[0] - e)) / (2 * h) - g[k]) < 1e-6


def test_horn_coefficients_reproduce_torques_and_known_terms():
    ch = horn_chain(payload=2.0)
    q, qd, qdd = _states(3)
    hc = horn_coefficients(ch, q)
    assert np.abs(hc.torques(qd, qdd) - inverse_dynamics(ch, q, qd, qdd)).max() < 1e-12
    assert np.all(hc.C[:, :, 1, 0] == 0)  # only k >= j
    # Memo 478: I_22 = m2 a2^2/3 + M2 a2^2 + m3 (a2^2 + a3^2/3 + a2 a3 c3) + M3 (a2^2 + a3^2 + 2 a2 a3 c3)
    m2, a2, m3, a3, M2, M3 = 4.0, 0.5, 3.0, 0.4, 1.0, 2.0
    c3 = np.cos(q[:, 2])
    I22 = (
        m2 * a2**2 / 3 + M2 * a2**2 + m3 * (a2**2 + a3**2 / 3 + a2 * a3 * c3) + M3 * (a2**2 + a3**2 + 2 * a2 * a3 * c3)
    )
    assert np.allclose(hc.I[:, 1, 1], I22, rtol=1e-13)
    # I_11 = m1 R^2/2 + (m2/3 + M2) a2^2 s2^2 + ... at the column alone (arm straight up: s2 = s23 = 0)
    z = np.zeros(3)
    assert np.isclose(horn_coefficients(ch, z).I[0, 0], 10.0 * 0.1**2 / 2, rtol=1e-13)
    # gravity on the shoulder: -(m2 a2/2 + M2 a2 + (m3 + M3) a2) g s2 - (m3 a3/2 + M3 a3) g s23 (theta from vertical)
    g = 9.81
    s2, s23 = np.sin(q[:, 1]), np.sin(q[:, 1] + q[:, 2])
    G2 = -g * ((m2 / 2 + M2 + m3 + M3) * a2 * s2 + (m3 / 2 + M3) * a3 * s23)
    assert np.allclose(hc.G[:, 1], G2, rtol=1e-12, atol=1e-12)
    assert np.allclose(christoffel_symbols(ch, q), np.swapaxes(christoffel_symbols(ch, q), -1, -2))


@pytest.mark.parametrize("name", ["horn", "puma560"])
def test_agrees_with_pinocchio(name):
    ch = CHAINS[name]
    model = to_pinocchio(ch)
    data = model.createData()
    q, qd, qdd = _states(ch.n, 30)
    tau = inverse_dynamics(ch, q, qd, qdd)
    M = mass_matrix(ch, q)
    a = forward_dynamics(ch, q, qd, tau)
    for k in range(len(q)):
        assert np.abs(pin.rnea(model, data, q[k], qd[k], qdd[k]) - tau[k]).max() < 1e-10
        Mp = pin.crba(model, data, q[k])
        Mp = np.triu(Mp) + np.triu(Mp, 1).T
        assert np.abs(Mp - M[k]).max() < 1e-10
        assert np.abs(pin.aba(model, data, q[k], qd[k], tau[k]) - a[k]).max() < 1e-9
        assert np.abs(pin.computeGeneralizedGravity(model, data, q[k]) - gravity_torques(ch, q[k])).max() < 1e-10
        assert abs(pin.computeKineticEnergy(model, data, q[k], qd[k]) - kinetic_energy(ch, q[k], qd[k])) < 1e-10
        Cp = pin.computeCoriolisMatrix(model, data, q[k], qd[k])
        assert np.abs(Cp @ qd[k] - coriolis_vector(ch, q[k], qd[k])).max() < 1e-10


@pytest.mark.parametrize("name", ["horn", "puma560"])
def test_agrees_with_robotics_toolbox(name):
    ch = CHAINS[name]
    robot = to_rtb(ch)
    q, qd, qdd = _states(ch.n, 30)
    tau = inverse_dynamics(ch, q, qd, qdd)
    ref = np.asarray(robot.rne(q, qd, qdd, gravity=np.array(ch.gravity)))
    assert np.abs(ref - tau).max() < 1e-10
    for k in range(3):
        assert np.abs(robot.inertia(q[k]) - mass_matrix(ch, q[k])).max() < 1e-10
        assert np.abs(robot.gravload(q[k], gravity=ch.gravity) - gravity_torques(ch, q[k])).max() < 1e-10
        assert (
            np.abs(
                robot.fkine(q[k]).A - __import__("kinematica.spatial", fromlist=["x"]).forward_kinematics(ch, q[k])[-1]
            ).max()
            < 1e-12
        )


@pytest.mark.parametrize("name", ["prismatic", "tree"])
def test_generic_and_z_axis_kernels_agree(name):
    from pathlib import Path

    from kinematica.spatial.urdf import load_urdf

    ch = CHAINS.get(name) or load_urdf(Path(__file__).resolve().parents[1] / "examples" / "arms" / "panda.urdf")
    assert ch.is_chain == (name != "tree")
    q, qd, qdd = _states(ch.n)
    a = ch.arrays
    t1 = np.empty_like(q)
    K.rnea_batch(*a.kernel_args(), a.gravity, q, qd, qdd, t1)
    assert np.abs(t1 - inverse_dynamics(ch, q, qd, qdd)).max() < 1e-12


def test_batches_broadcast_over_leading_axes():
    ch = horn_chain()
    q = rng.normal(size=(4, 5, 3))
    tau = inverse_dynamics(ch, q, np.zeros(3), np.ones(3))
    assert tau.shape == (4, 5, 3)
    assert np.allclose(tau[2, 3], inverse_dynamics(ch, q[2, 3], np.zeros(3), np.ones(3)))
    assert mass_matrix(ch, q).shape == (4, 5, 3, 3)
    assert horn_coefficients(ch, q).C.shape == (4, 5, 3, 3, 3)
    assert kinetic_energy(ch, q, q).shape == (4, 5)


def test_bad_states_name_the_argument():
    ch = horn_chain()
    with pytest.raises(StateError, match=r"qd must have a last axis of length 3.*waist"):
        inverse_dynamics(ch, np.zeros(3), np.zeros(2), np.zeros(3))
    with pytest.raises(StateError, match=r"q must be finite.*'elbow'"):
        mass_matrix(ch, [0, 0, np.nan])
    with pytest.raises(StateError, match="do not broadcast"):
        inverse_dynamics(ch, np.zeros((4, 3)), np.zeros((5, 3)), np.zeros(3))
    with pytest.raises(StateError, match="method must be one of"):
        forward_dynamics(ch, np.zeros(3), np.zeros(3), np.zeros(3), method="euler")


def test_kernels_get_writeable_copies_while_the_public_arrays_stay_read_only():
    """Read-only arrays compile to a slower numba type: the chain hands its kernels private writeable copies."""
    ch = puma560()
    a = ch.arrays
    public = (a.Rp, a.pp, a.axis, a.kind, a.mass, a.h, a.Io)
    assert not any(x.flags.writeable for x in public)
    fast = a.kernel_args()
    assert all(x.flags.writeable and x.flags.c_contiguous for x in fast)
    assert all(np.array_equal(x, y) and x.dtype == y.dtype for x, y in zip(fast, public))
    assert not any(np.shares_memory(x, y) for x, y in zip(fast, public))
    assert a.kernel_args() is fast  # made once, at build time
    q, qd, qdd = _states(6, 50)
    before = [x.copy() for x in fast]
    inverse_dynamics(ch, q, qd, qdd), mass_matrix(ch, q), forward_dynamics(ch, q, qd, qdd)
    assert all(np.array_equal(x, y) for x, y in zip(fast, before))  # the kernels never write them
    assert ch.with_gravity((0, 0, -1.0)).arrays.kernel_args()[0].flags.writeable


def test_block_inertia_transform_equals_the_dense_product():
    """ABA's X^T Ia X by 3x3 blocks equals the dense 6x6 product for random transforms and inertias."""
    for _ in range(20):
        A = rng.normal(size=(6, 6))
        Ia = A @ A.T
        Q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
        R = Q * np.sign(np.linalg.det(Q))
        r = rng.normal(size=3)
        X = np.empty((6, 6))
        K._xmat(R, r, X)
        out = np.full((6, 6), 0.5)
        K._inertia_to_parent(R, r, Ia, out, np.empty((6, 6)))
        assert np.abs(out - 0.5 - X.T @ Ia @ X).max() < 1e-12 * np.abs(Ia).max()
