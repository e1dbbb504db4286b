"""Write examples/andrews.yaml: Andrews' squeezing mechanism as a kinematica mechanism file.

Source of every number: E. Hairer and G. Wanner, *Solving Ordinary Differential Equations II*
(2nd ed., Springer 1996), section VII.7, and the "Test Set for IVP Solvers" (F. Mazzia,
C. Magherini et al., University of Bari / CWI Amsterdam; problem "andrews", the seven-body
mechanism of Manning / Schiehlen).  The test set writes the mechanism in the seven angles
beta, Theta, gamma, Phi, delta, Omega, epsilon (Theta, Phi, Omega relative to beta, delta,
epsilon); here each body gets Cartesian coordinates and the sketch is the test set's
consistent initial configuration, so the file starts from rest at t = 0 exactly as the
test problem does.  Run ``python examples/make_andrews.py`` to regenerate.
"""

from __future__ import annotations

import math
from pathlib import Path

# --- parameters of the test set (SI units) ---
m1, m2, m3, m4, m5, m6, m7 = 0.04325, 0.00365, 0.02373, 0.00706, 0.07050, 0.00706, 0.05498
i1, i2, i3, i4, i5, i6, i7 = 2.194e-6, 4.410e-7, 5.255e-6, 5.667e-7, 1.169e-5, 5.667e-7, 1.912e-5
xa, ya, xb, yb, xc, yc = -0.06934, -0.00227, -0.03635, 0.03273, 0.014, 0.072
c0, l0 = 4530.0, 0.07785
d, da, e, ea, rr, ra = 28e-3, 115e-4, 2e-2, 1.421e-2, 7e-3, 0.92e-3
ss, sa, sb, sc, sd = 35e-3, 1.874e-2, 1.043e-2, 1.8e-2, 2e-2
ta, tb, u, ua, ub = 2.308e-2, 9.16e-3, 4e-2, 1.228e-2, 4.49e-3
zf, zt, fa, mom = 2e-2, 4e-2, 1.421e-2, 33e-3

# --- consistent initial values of the test set (rad) ---
INITIAL = {
    "beta": -0.0617138900142764496358948458001,
    "Theta": 0.0,
    "gamma": 0.455279819163070380255912382449,
    "Phi": 0.222668390165885884674473185609,
    "delta": 0.487364979543842550225598953530,
    "Omega": -0.222668390165885884674473185609,
    "epsilon": 1.23054744454982119249735015568,
}
# --- reference solution at t = 0.03 s (test set, the seven angles) ---
REFERENCE = {
    "beta": 0.1581077119629904e2,
    "Theta": -0.1575637105984298e2,
    "gamma": 0.4082224013073101e-1,
    "Phi": -0.5347301163226948e0,
    "delta": 0.5244099658805304e0,
    "Omega": 0.5347301163226948e0,
    "epsilon": 0.1048080741042263e1,
}


def geometry(be, th, ga, ph, de, om, ep):
    """Joint, centre-of-mass and spring points of the configuration given by the seven angles."""
    E_ = lambda a: (math.cos(a), math.sin(a))  # noqa: E731
    W_ = lambda a: (math.sin(a), -math.cos(a))  # noqa: E731

    def add(*terms):
        return [sum(k * v[0] for k, v in terms), sum(k * v[1] for k, v in terms)]

    O, A, B, C = (0.0, 0.0), (xa, ya), (xb, yb), (xc, yc)
    F = add((rr, E_(be)))
    E = add((1, F), (-d, E_(be + th)))
    G = add((1, A), (zt, E_(de)))
    H = add((1, A), (u, W_(ep)))
    D = add((1, B), (sd, E_(ga)), (sc, W_(ga)))
    cg = {
        "K1": add((ra, E_(be))),
        "K2": add((1, F), (-da, E_(be + th))),
        "K3": add((1, B), (sa, W_(ga)), (sb, E_(ga))),
        "K4": add((1, G), (e - ea, W_(ph + de))),
        "K5": add((1, A), (ta, E_(de)), (tb, (-math.sin(de), math.cos(de)))),
        "K6": add((1, H), (zf - fa, E_(om + ep))),
        "K7": add((1, A), (ua, W_(ep)), (ub, E_(ep))),
    }
    checks = {  # the three closures of the test set's constraints g(q) = 0
        "E from B": add((1, B), (ss, W_(ga)), (-1, E)),
        "E from G": add((1, G), (e, W_(ph + de)), (-1, E)),
        "E from H": add((1, H), (zf, E_(om + ep)), (-1, E)),
    }
    return dict(O=O, A=A, B=B, C=C, D=D, E=E, F=F, G=G, H=H), cg, checks


def build() -> dict:
    pts, cg, checks = geometry(*INITIAL.values())
    worst = max(abs(c) for v in checks.values() for c in v)
    assert worst < 1e-15, f"the initial values do not close the loops ({worst:.3g} m)"
    masses = dict(zip(cg, (m1, m2, m3, m4, m5, m6, m7)))
    inertias = dict(zip(cg, (i1, i2, i3, i4, i5, i6, i7)))
    P = lambda p: [float(p[0]), float(p[1])]  # noqa: E731
    return {
        "name": "Andrews' squeezing mechanism",
        "description": "seven-body planar test problem (Hairer & Wanner; Test Set for IVP Solvers, 'andrews')",
        "units": {"length": "m", "angle": "rad", "mass": "kg", "time": "s", "force": "N"},
        "bodies": {k: {"mass": masses[k], "inertia": inertias[k], "cg": P(cg[k])} for k in cg},
        "joints": {
            "O": {"type": "revolute", "links": ["ground", "K1"], "at": P(pts["O"])},
            "F": {"type": "revolute", "links": ["K1", "K2"], "at": P(pts["F"])},
            "B": {"type": "revolute", "links": ["ground", "K3"], "at": P(pts["B"])},
            "A": {"type": "revolute", "links": ["ground", "K5", "K7"], "at": P(pts["A"])},
            "G": {"type": "revolute", "links": ["K4", "K5"], "at": P(pts["G"])},
            "H": {"type": "revolute", "links": ["K6", "K7"], "at": P(pts["H"])},
            "E": {"type": "revolute", "links": ["K2", "K3", "K4", "K6"], "at": P(pts["E"])},
        },
        "points": {"D": {"body": "K3", "at": P(pts["D"])}, "C": {"body": "ground", "at": P(pts["C"])}},
        "loads": {
            "drive": {"type": "torque", "body": "K1", "value": f"{mom} N*m"},
            "spring": {
                "type": "spring_damper",
                "ends": ["D", "C"],
                "stiffness": f"{c0} N/m",
                "damping": "0 N*s/m",
                "free_length": f"{l0} m",
            },
        },
    }


def angles(q, mech):
    """The test set's seven angles from kinematica coordinates q (rotations from the sketch), shape (..., 7)."""
    import numpy as np

    phi = {b.name: q[..., 3 * b.index + 2] for b in mech.bodies}
    s = INITIAL
    return np.stack(
        [
            s["beta"] + phi["K1"],
            s["Theta"] + phi["K2"] - phi["K1"],
            s["gamma"] + phi["K3"],
            s["Phi"] + phi["K4"] - phi["K5"],
            s["delta"] + phi["K5"],
            s["Omega"] + phi["K6"] - phi["K7"],
            s["epsilon"] + phi["K7"],
        ],
        axis=-1,
    )


def main():
    from ruamel.yaml import YAML

    out = Path(__file__).with_name("andrews.yaml")
    yaml = YAML()
    yaml.default_flow_style = None
    with out.open("w") as fh:
        fh.write(
            "# Andrews' squeezing mechanism: Hairer & Wanner, Solving ODEs II, sec. VII.7, and the\n"
            "# 'Test Set for IVP Solvers' (problem andrews); generated by examples/make_andrews.py\n"
            "# (which holds the sources' parameters, initial values and the reference at t = 0.03 s).\n"
        )
        yaml.dump(build(), fh)


if __name__ == "__main__":
    main()


def _test_set_equations(y, yp):
    """Mass matrix, forces and constraint Jacobian of the test set (the seven angles)."""
    import numpy as np

    be, th, ga, ph, de, om, ep = y
    si, co = np.sin(y), np.cos(y)
    sibe, sith, siga, siph, side, siom, siep = si
    cobe, coth, coga, coph, code, coom, coep = co
    sibeth, cobeth = np.sin(be + th), np.cos(be + th)
    siphde, cophde = np.sin(ph + de), np.cos(ph + de)
    siomep, coomep = np.sin(om + ep), np.cos(om + ep)
    bep, thp, gap, php, dep, omp, epp = yp
    M = np.zeros((7, 7), dtype=np.result_type(y, float))
    M[0, 0] = m1 * ra**2 + m2 * (rr**2 - 2 * da * rr * coth + da**2) + i1 + i2
    M[1, 0] = M[0, 1] = m2 * (da**2 - da * rr * coth) + i2
    M[1, 1] = m2 * da**2 + i2
    M[2, 2] = m3 * (sa**2 + sb**2) + i3
    M[3, 3] = m4 * (e - ea) ** 2 + i4
    M[4, 3] = M[3, 4] = m4 * ((e - ea) ** 2 + zt * (e - ea) * siph) + i4
    M[4, 4] = m4 * (zt**2 + 2 * zt * (e - ea) * siph + (e - ea) ** 2) + m5 * (ta**2 + tb**2) + i4 + i5
    M[5, 5] = m6 * (zf - fa) ** 2 + i6
    M[6, 5] = M[5, 6] = m6 * ((zf - fa) ** 2 - u * (zf - fa) * siom) + i6
    M[6, 6] = m6 * ((zf - fa) ** 2 - 2 * u * (zf - fa) * siom + u**2) + m7 * (ua**2 + ub**2) + i6 + i7
    xd, yd = sd * coga + sc * siga + xb, sd * siga - sc * coga + yb
    L = np.sqrt((xd - xc) ** 2 + (yd - yc) ** 2)
    force = -c0 * (L - l0) / L
    fx, fy = force * (xd - xc), force * (yd - yc)
    ff = np.array(
        [
            mom - m2 * da * rr * thp * (thp + 2 * bep) * sith,
            m2 * da * rr * bep**2 * sith,
            fx * (sc * coga - sd * siga) + fy * (sd * coga + sc * siga),
            m4 * zt * (e - ea) * dep**2 * coph,
            -m4 * zt * (e - ea) * php * (php + 2 * dep) * coph,
            -m6 * u * (zf - fa) * epp**2 * coom,
            m6 * u * (zf - fa) * omp * (omp + 2 * epp) * coom,
        ]
    )
    G = np.zeros((6, 7), dtype=M.dtype)
    G[0, :3] = [-rr * sibe + d * sibeth, d * sibeth, -ss * coga]
    G[1, :3] = [rr * cobe - d * cobeth, -d * cobeth, -ss * siga]
    G[2, [0, 1, 3, 4]] = [-rr * sibe + d * sibeth, d * sibeth, -e * cophde, -e * cophde + zt * side]
    G[3, [0, 1, 3, 4]] = [rr * cobe - d * cobeth, -d * cobeth, -e * siphde, -e * siphde - zt * code]
    G[4, [0, 1, 5, 6]] = [-rr * sibe + d * sibeth, d * sibeth, zf * siomep, zf * siomep - u * coep]
    G[5, [0, 1, 5, 6]] = [rr * cobe - d * cobeth, -d * cobeth, -zf * coomep, -zf * coomep - u * siep]
    return M, ff, G


def relative_coordinates_solution(t_end=0.03, rtol=1e-12, atol=1e-14):
    """The test set's own equations (seven angles, index 1, DOP853): an independent cross-check, shape (7,)."""
    import numpy as np
    from scipy.integrate import solve_ivp

    def f(t, z):
        y, yp = z[:7], z[7:]
        M, ff, G = _test_set_equations(y, yp)
        h = 1e-30  # complex step: d/dt (G) yp exactly
        Gd = _test_set_equations(y + 1j * h * yp, yp)[2].imag / h
        K = np.block([[M, G.T], [G, np.zeros((6, 6))]])
        return np.concatenate([yp, np.linalg.solve(K, np.concatenate([ff, -Gd @ yp]))[:7]])

    z0 = np.concatenate([list(INITIAL.values()), np.zeros(7)])
    return solve_ivp(f, (0, t_end), z0, method="DOP853", rtol=rtol, atol=atol).y[:7, -1]
