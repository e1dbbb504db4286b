"""Closed-form Euler–Lagrange dynamics (kinematica.spatial.symbolic) cross-checked.

* Horn, Hirokawa & Vazirani's chain (MIT AI Memo 478) without offsets: every derived
  coefficient I_ij, C_ijk, G_i equals the memo's hand-written closed form, symbolically
  (simplify(difference) == 0) and the torques numerically to 1e-12;
* invariants: M symmetric positive definite, the two Coriolis conventions agree, the
  power theorem q̇ᵀτ = dT/dt + dV/dt (symbolically for Horn's chain, numerically with
  offsets and for a chain with a prismatic joint);
* an independent numeric computation: a small recursive Newton–Euler written here from
  the DH transforms (and Pinocchio, when installed), on random states, to 1e-12 —
  for Horn's chain, the MIT–Scheinman-type chain with offsets, and an RPR chain with
  offset centres of mass and full inertia tensors.
"""

from __future__ import annotations

import types

import numpy as np
import pytest
import sympy as sp

from kinematica.spatial.symbolic import (
    ChainDescription,
    LinkDescription,
    SymbolicDynamics,
    as_description,
    derive,
    horn_chain,
    horn_memo_terms,
    horn_memo_torques,
    horn_parameters,
    print_equations,
    scheinman_chain,
)

RNG = np.random.default_rng(478)

# Numbers of the right size for a small arm (kg, m, kg·m², m/s² — gravity tilted on purpose).
HORN_VALUES = dict(I1=0.35, m2=4.2, a2=0.45, m3=2.3, a3=0.38, M2=0.9, M3=1.7, g1=0.7, g2=-1.3, g3=-9.6)
# Offsets along the shoulder and elbow axes, PUMA 560 (Scheinman's design as built by Unimation).
OFFSETS = dict(d2=0.2435, d3=-0.0934)


def rprchain():
    """A chain with a prismatic joint, off-axis centres of mass and full inertia tensors."""
    I2 = [[0.05, 0.004, -0.002], [0.004, 0.03, 0.001], [-0.002, 0.001, 0.06]]
    I3 = [[0.02, -0.001, 0.0], [-0.001, 0.025, 0.003], [0.0, 0.003, 0.01]]
    links = (
        LinkDescription(
            a=0.1,
            alpha=np.pi / 2,
            d=0.3,
            theta=0.0,
            joint="revolute",
            mass=3.0,
            com=(0.0, -0.1, 0.02),
            inertia=[0.1, 0.12, 0.08],
        ),
        LinkDescription(
            a=0.05,
            alpha=-np.pi / 2,
            d=0.2,
            theta=np.pi / 2,
            joint="prismatic",
            mass=2.0,
            com=(0.01, 0.02, -0.15),
            inertia=I2,
            point_masses=((0.5, (0.0, 0.0, 0.05)),),
        ),
        LinkDescription(
            a=0.25,
            alpha=0.0,
            d=0.04,
            theta=0.0,
            joint="revolute",
            mass=1.2,
            com=(-0.12, 0.01, 0.0),
            inertia=I3,
            point_masses=((0.8, (0.0, 0.0, 0.0)),),
        ),
    )
    return ChainDescription(links, gravity=(0.3, 0.0, -9.81), name="RPR test chain")


@pytest.fixture(scope="module")
def horn():
    return derive(horn_chain())


@pytest.fixture(scope="module")
def offsets():
    return derive(scheinman_chain())


@pytest.fixture(scope="module")
def rpr():
    return derive(rprchain())


def states(n=3, k=12):
    q = RNG.uniform(-np.pi, np.pi, (k, n))
    qd = RNG.uniform(-3, 3, (k, n))
    qdd = RNG.uniform(-5, 5, (k, n))
    return q, qd, qdd


def is_zero(e):
    e = sp.expand(e)
    return e == 0 or sp.simplify(e) == 0


# --------------------------------------------------------------------------- numeric reference
def _dh(a, alpha, d, theta):
    ct, st, ca, sa = np.cos(theta), np.sin(theta), np.cos(alpha), np.sin(alpha)
    return np.array(
        [[ct, -st * ca, st * sa, a * ct], [st, ct * ca, -ct * sa, a * st], [0.0, sa, ca, d], [0.0, 0.0, 0.0, 1.0]]
    )


def _numeric(desc):
    """Floats of a description: per link (kind, a, alpha, d, theta, bodies[(m, c, I)])."""
    out = []
    for l in desc.links:
        bodies = [(float(l.mass), np.array(l.com, dtype=float).ravel(), np.array(l.inertia, dtype=float))]
        bodies += [(float(m), np.array(p, dtype=float).ravel(), np.zeros((3, 3))) for m, p in l.point_masses]
        out.append((l.joint, float(l.a), float(l.alpha), float(l.d), float(l.theta), bodies))
    return out, np.array(desc.gravity, dtype=float).ravel()


def newton_euler(desc, q, qd, qdd):
    """Recursive Newton–Euler in base-frame vectors (Craig ch. 6 / Luh–Walker–Paul), one state.

    Returns the joint forces and the kinetic and potential energies, for cross-checks.
    """
    links, g = _numeric(desc)
    n = len(links)
    T = np.eye(4)
    w = np.zeros(3)
    dw = np.zeros(3)
    acc = -g  # gravity as a base acceleration
    vel = np.zeros(3)
    frames, KE, PE = [], 0.0, 0.0
    for i, (kind, a, alpha, d, theta, bodies) in enumerate(links):
        z, o_prev = T[:3, 2].copy(), T[:3, 3].copy()
        th, dd = (theta + q[i], d) if kind == "revolute" else (theta, d + q[i])
        T = T @ _dh(a, alpha, dd, th)
        r = T[:3, 3] - o_prev
        if kind == "revolute":
            w_new = w + z * qd[i]
            dw_new = dw + z * qdd[i] + np.cross(w, z * qd[i])
            vel = vel + np.cross(w_new, r)
            acc = acc + np.cross(dw_new, r) + np.cross(w_new, np.cross(w_new, r))
        else:
            w_new, dw_new = w, dw
            vel = vel + np.cross(w, r) + z * qd[i]
            acc = acc + np.cross(dw, r) + np.cross(w, np.cross(w, r)) + 2 * np.cross(w, z * qd[i]) + z * qdd[i]
        w, dw = w_new, dw_new
        R, o = T[:3, :3], T[:3, 3]
        F, N = np.zeros(3), np.zeros(3)  # resultant force, moment about o_prev
        for m, c, I in bodies:
            rc = R @ c
            pc = o + rc
            a_c = acc + np.cross(dw, rc) + np.cross(w, np.cross(w, rc))
            v_c = vel + np.cross(w, rc)
            Iw = R @ I @ R.T
            f = m * a_c  # includes the weight through acc = -g at the base
            F += f
            N += np.cross(pc - o_prev, f) + Iw @ dw + np.cross(w, Iw @ w)
            KE += 0.5 * m * v_c @ v_c + 0.5 * w @ Iw @ w
            PE += -m * g @ pc
        frames.append((kind, z, o_prev, T[:3, 3].copy(), F, N))
    tau = np.zeros(n)
    f_next, n_next, o_next = np.zeros(3), np.zeros(3), None
    for i in range(n - 1, -1, -1):
        kind, z, o_prev, o_i, F, N = frames[i]
        f_i = F + f_next
        n_i = N + n_next + np.cross(o_i - o_prev, f_next)
        tau[i] = n_i @ z if kind == "revolute" else f_i @ z
        f_next, n_next = f_i, n_i
    return tau, KE, PE


def horn_numeric_chain(offsets=False):
    p = {k: sp.nsimplify(v, rational=True) for k, v in HORN_VALUES.items()}
    if offsets:
        return scheinman_chain(p, **{k: sp.nsimplify(v, rational=True) for k, v in OFFSETS.items()})
    return horn_chain(p)


CASES = {
    "horn": (lambda: horn_numeric_chain(False), HORN_VALUES),
    "offsets": (lambda: horn_numeric_chain(True), {**HORN_VALUES, **OFFSETS}),
    "rpr": (rprchain, {}),
}


# --------------------------------------------------------------------------- the memo, term by term
def test_horn_coefficients_equal_the_memo_symbolically(horn):
    memo = horn_memo_terms(q=horn.q)
    for i in range(3):
        for j in range(3):
            assert is_zero(horn.mass_matrix[i, j] - memo.inertia[(i + 1, j + 1)]), (i + 1, j + 1)
        for j in range(3):
            for k in range(j, 3):
                ref = memo.coriolis.get((i + 1, j + 1, k + 1), 0)
                assert is_zero(horn.coriolis[i, j, k] - ref), (i + 1, j + 1, k + 1)
        assert is_zero(horn.gravity[i] - memo.gravity[i + 1]), i + 1


def test_horn_torques_equal_the_memo_numerically(horn):
    q, qd, qdd = states()
    tau = horn.numpy_function(HORN_VALUES)(q, qd, qdd)
    ref = horn_memo_torques(HORN_VALUES, q, qd, qdd)
    assert tau.shape == ref.shape == (12, 3)
    np.testing.assert_allclose(tau, ref, rtol=1e-12, atol=1e-12 * np.abs(ref).max())


def test_memo_torques_symbolic_input_matches_derivation(horn):
    tau = horn_memo_torques(None, horn.q, horn.qd, horn.qdd)
    for i in range(3):
        assert is_zero(tau[i] - horn.torque[i])


def test_memo_special_cases():
    """The memo's remarks: the ice-skater term vanishes at θ2 = 0°, 90°; the centrifugal
    pull on link 2 vanishes at 90° (horizontal) and tends to lay the link down."""
    p = dict(HORN_VALUES, m3=0.0, M2=0.0, M3=0.0, g1=0.0, g2=0.0, g3=0.0)
    for th2 in (0.0, np.pi / 2):
        t = horn_memo_torques(p, [0.3, th2, 0.2], [2.0, 1.5, 0.0], [0, 0, 0])
        assert abs(t[0]) < 1e-12 and abs(t[1]) < 1e-12
    # at 45° spinning the column needs a negative shoulder torque to hold the link up:
    t = horn_memo_torques(p, [0.0, np.pi / 4, 0.0], [2.0, 0.0, 0.0], [0, 0, 0])
    m2, a2 = p["m2"], p["a2"]
    assert t[1] == pytest.approx(-(m2 * a2**2 / 3) * 0.5 * 4.0, rel=1e-12)
    # pulling link 2 in (θ2 decreasing from 45°) with the column spinning needs a
    # negative column torque to keep its speed: free, it would spin faster (ice skater).
    t = horn_memo_torques(p, [0.0, np.pi / 4, 0.0], [2.0, -1.0, 0.0], [0, 0, 0])
    assert t[0] < 0


# --------------------------------------------------------------------------- invariants
@pytest.mark.parametrize("case", ["horn", "offsets", "rpr"])
def test_mass_matrix_symmetric_positive_definite(case, horn, offsets, rpr):
    dyn = {"horn": horn, "offsets": offsets, "rpr": rpr}[case]
    values = CASES[case][1]
    assert dyn.mass_matrix == dyn.mass_matrix.T
    subs = {s: values[str(s)] for s in dyn.parameters}
    Mf = sp.lambdify(dyn.q, dyn.mass_matrix.xreplace(subs), "numpy")
    q, _, _ = states(k=40)
    for qi in q:
        M = np.array(Mf(*qi), dtype=float)
        np.testing.assert_array_equal(M, M.T)
        assert np.linalg.eigvalsh(M).min() > 0


def test_memo_convention_and_christoffel_agree(offsets):
    dyn = offsets
    n = dyn.n
    for i in range(n):
        full = sum(dyn.christoffel[i, j, k] * dyn.qd[j] * dyn.qd[k] for j in range(n) for k in range(n))
        upper = sum(dyn.coriolis[i, j, k] * dyn.qd[j] * dyn.qd[k] for j in range(n) for k in range(j, n))
        assert sp.expand(full - upper) == 0
        for j in range(n):
            for k in range(j):
                assert dyn.coriolis[i, j, k] == 0
                assert dyn.christoffel[i, j, k] == dyn.christoffel[i, k, j]


def _power_residual(dyn):
    """q̇ᵀτ − (dT/dt + dV/dt), with d/dt f(q, q̇) = Σ ∂f/∂q q̇ + ∂f/∂q̇ q̈."""
    T, V = dyn.kinetic_energy, dyn.potential_energy
    ddt = lambda f: (
        sum(sp.diff(f, q) * qd for q, qd in zip(dyn.q, dyn.qd))
        + sum(  # noqa: E731
            sp.diff(f, qd) * qdd for qd, qdd in zip(dyn.qd, dyn.qdd)
        )
    )
    power = sum(qd * t for qd, t in zip(dyn.qd, dyn.torque))
    return power - ddt(T) - ddt(V)


def test_power_theorem_symbolically(horn):
    assert is_zero(_power_residual(horn))


@pytest.mark.parametrize("case", ["offsets", "rpr"])
def test_power_theorem_numerically(case, offsets, rpr):
    dyn = {"offsets": offsets, "rpr": rpr}[case]
    values = CASES[case][1]
    r = _power_residual(dyn).xreplace({s: values[str(s)] for s in dyn.parameters})
    f = sp.lambdify((*dyn.q, *dyn.qd, *dyn.qdd), r, "numpy")
    q, qd, qdd = states()
    res = np.array([f(*a, *b, *c) for a, b, c in zip(q, qd, qdd)], dtype=float)
    tau = dyn.numpy_function(values)(q, qd, qdd)
    assert np.abs(res).max() <= 1e-12 * max(1.0, np.abs(tau * qd).max())


# --------------------------------------------------------------------------- independent numerics
@pytest.mark.parametrize("case", ["horn", "offsets", "rpr"])
def test_symbolic_equals_recursive_newton_euler(case, horn, offsets, rpr):
    dyn = {"horn": horn, "offsets": offsets, "rpr": rpr}[case]
    make, values = CASES[case]
    desc = make()
    q, qd, qdd = states()
    tau = dyn.numpy_function(values)(q, qd, qdd)
    subs = {s: values[str(s)] for s in dyn.parameters}
    KEf = sp.lambdify((*dyn.q, *dyn.qd), dyn.kinetic_energy.xreplace(subs), "numpy")
    PEf = sp.lambdify(dyn.q, dyn.potential_energy.xreplace(subs), "numpy")
    for k in range(len(q)):
        ref, KE, PE = newton_euler(desc, q[k], qd[k], qdd[k])
        scale = max(1.0, np.abs(ref).max())
        np.testing.assert_allclose(tau[k], ref, rtol=0, atol=1e-12 * scale)
        assert KEf(*q[k], *qd[k]) == pytest.approx(KE, rel=1e-12, abs=1e-12)
        assert PEf(*q[k]) == pytest.approx(PE, rel=1e-12, abs=1e-12)


def _pinocchio_model(desc):
    import pinocchio as pin  # a [dev] dependency: the cross-check always runs

    links, g = _numeric(desc)
    model = pin.Model()
    parent, prev_B = 0, np.eye(4)
    se3 = lambda H: pin.SE3(H[:3, :3].copy(), H[:3, 3].copy())  # noqa: E731
    for i, (kind, a, alpha, d, theta, bodies) in enumerate(links):
        Rz = _dh(0.0, 0.0, 0.0, theta)
        Tz = _dh(0.0, 0.0, d, 0.0)
        TxRx = _dh(a, alpha, 0.0, 0.0)
        if kind == "revolute":
            P, B, jm = prev_B @ Rz, Tz @ TxRx, pin.JointModelRZ()
        else:
            P, B, jm = prev_B @ Rz @ Tz, TxRx, pin.JointModelPZ()
        jid = model.addJoint(parent, jm, se3(P), f"j{i + 1}")
        inertia = pin.Inertia.Zero()
        for m, c, I in bodies:
            cb = B[:3, :3] @ c + B[:3, 3]
            inertia = inertia + pin.Inertia(m, cb, B[:3, :3] @ I @ B[:3, :3].T)
        model.appendBodyToJoint(jid, inertia, pin.SE3.Identity())
        parent, prev_B = jid, B
    model.gravity = pin.Motion(g, np.zeros(3))
    return pin, model


@pytest.mark.parametrize("case", ["horn", "offsets", "rpr"])
def test_symbolic_equals_pinocchio(case, horn, offsets, rpr):
    dyn = {"horn": horn, "offsets": offsets, "rpr": rpr}[case]
    make, values = CASES[case]
    pin, model = _pinocchio_model(make())
    data = model.createData()
    q, qd, qdd = states()
    tau = dyn.numpy_function(values)(q, qd, qdd)
    Mf = sp.lambdify(dyn.q, dyn.mass_matrix.xreplace({s: values[str(s)] for s in dyn.parameters}), "numpy")
    for k in range(len(q)):
        ref = pin.rnea(model, data, q[k], qd[k], qdd[k])
        np.testing.assert_allclose(tau[k], ref, rtol=0, atol=1e-12 * max(1.0, np.abs(ref).max()))
        M = pin.crba(model, data, q[k])
        M = np.triu(M) + np.triu(M, 1).T
        np.testing.assert_allclose(np.array(Mf(*q[k]), dtype=float), M, rtol=0, atol=1e-12)


# --------------------------------------------------------------------------- API
def test_numpy_function_broadcasts_and_checks(horn):
    f = horn.numpy_function(HORN_VALUES)
    q = RNG.uniform(-1, 1, (4, 5, 3))
    out = f(q, np.zeros(3), np.zeros((5, 3)))
    assert out.shape == (4, 5, 3)
    np.testing.assert_allclose(out[1, 2], f(q[1, 2], np.zeros(3), np.zeros(3)), rtol=1e-14)
    assert "def " in f.source
    with pytest.raises(ValueError, match="no value given for .*M3"):
        horn.numpy_function({k: v for k, v in HORN_VALUES.items() if k != "M3"})
    with pytest.raises(ValueError, match="shape"):
        f(np.zeros(2), np.zeros(2), np.zeros(2))
    with pytest.raises(ValueError, match="unknown parameter"):
        horn.numpy_function({**HORN_VALUES, "m9": 1.0})


def test_substitute(horn):
    a = horn.substitute(HORN_VALUES)
    assert a.parameters == ()
    q, qd, qdd = states(k=4)
    np.testing.assert_allclose(a.numpy_function()(q, qd, qdd), horn.numpy_function(HORN_VALUES)(q, qd, qdd), rtol=1e-12)
    part = horn.substitute({"g1": 0, "g2": 0})
    assert {str(s) for s in part.parameters} == set(HORN_VALUES) - {"g1", "g2"}


def test_print_equations_reads_duck_typed_chains(horn):
    """An object with DH rows under other attribute names (as the numeric SerialChain)."""
    p = horn_parameters()
    desc = horn_chain()
    rows = [
        types.SimpleNamespace(
            a=l.a,
            alpha=l.alpha,
            d=l.d,
            theta_offset=l.theta,
            kind="R",
            name=l.name,
            mass=l.mass,
            center_of_mass=tuple(l.com),
            inertia=l.inertia,
            point_masses=[types.SimpleNamespace(mass=m, position=tuple(c)) for m, c in l.point_masses],
        )
        for l in desc.links
    ]
    chain = types.SimpleNamespace(joints=rows, gravity=(p["g1"], p["g2"], p["g3"]), name=desc.name)
    assert as_description(chain) == desc  # so print_equations(chain) == horn.text()
    text = print_equations(horn)
    assert text == horn.text()
    assert "I11 = I1 + M2*a2**2*s2**2" in text
    assert "C223 = -2*M3*a2*a3*s3 - a2*a3*m3*s3" in text
    assert "tau3 =" in text
    tex = print_equations(horn, latex=True)
    assert tex.startswith("\\begin{align*}") and "C_{211}" in tex
    assert isinstance(horn, SymbolicDynamics)


def test_bad_descriptions_are_reported():
    from kinematica.errors import ModelError

    with pytest.raises(ModelError, match="DH rows"):
        derive(object())
    with pytest.raises(ModelError, match="links.1"):
        derive(types.SimpleNamespace(links=[dict(a=1), dict(a=1, kind="helical")]))
    with pytest.raises(ValueError, match="unknown Horn parameters"):
        horn_parameters(m4=1)
