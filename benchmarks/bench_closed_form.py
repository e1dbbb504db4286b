"""Four-bar closed-form benchmark: ns per configuration over 1 000 000 crank angles.

The crank-rocker of ``bench_sweep.fourbar_mech`` (ground 3, crank 1, coupler 3, rocker 2.5 m,
coupler point C 1.5 m from A at 0.5 rad), timed as:

* (a) a bare NumPy expression of the Freudenstein formulas: theta3 and theta4 of one branch,
  positions only — the practical limit of "just write the formula in NumPy"; every ratio in the
  table is relative to this row;
* (b) ``kinematica.kinematics.closed_form.four_bar(..., branch="both")``: every output
  (theta3, theta4, their rates and accelerations, A, B, the transmission angle) of both
  branches, by the compiled kernel; then the same with the coupler point C (position, velocity,
  acceleration), and the same by the NumPy engine;
* ``closed_form_sweep(mech, t)``: the whole :class:`KinematicResult` (body coordinates) from the closed form;
* (c) kinematica's general solver ``solve_sweep(mech, t, method="dyads")`` at the same size (with
  ``method="auto"`` solve_sweep hands a recognised classic to closed_form_sweep);
* pylinkage ``Linkage.step_fast`` (positions) and pyslvs ``expr_solving`` (positions, one call per
  angle, so timed over at most 20 000 angles), when installed — built by ``bench_sweep``'s peer builders.

Each row's largest deviation from the general solver's joint B (or theta4 for the bare
expression) is printed beside it.

Usage::

    python benchmarks/bench_closed_form.py [--quick] [--repeat N] [--n N]
"""

from __future__ import annotations

import argparse
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bench_sweep as BS  # noqa: E402  (the peer builders and timing helpers)
from kinematica.kinematics import closed_form as CF  # noqa: E402
from kinematica.kinematics import solve_sweep  # noqa: E402
from kinematica.kinematics.classic import recognize  # noqa: E402
from kinematica.kinematics.sweep import closed_form_sweep  # noqa: E402

N_FULL, N_QUICK = 1_000_000, 20_000
PYSLVS_MAX = 20_000
GOAL = 1.5


def bare_numpy(theta, a, b, c, d):
    """theta3, theta4 (rad) of the open branch by the textbook Freudenstein expressions, in NumPy."""
    K1, K2, K3 = d / a, d / c, (a * a - b * b + c * c + d * d) / (2 * a * c)
    K4, K5 = d / b, (c * c - d * d - a * a - b * b) / (2 * a * b)
    c2, s2 = np.cos(theta), np.sin(theta)
    A = c2 - K1 - K2 * c2 + K3
    B = -2 * s2
    C = K1 - (K2 + 1) * c2 + K3
    D = c2 - K1 + K4 * c2 + K5
    F = K1 + (K4 - 1) * c2 + K5
    th4 = 2 * np.arctan2(-B - np.sqrt(B * B - 4 * A * C), 2 * A)
    th3 = 2 * np.arctan2(-B - np.sqrt(B * B - 4 * D * F), 2 * D)
    return th3, th4


def run(n, repeat):
    mech = BS.fourbar_mech()
    desc = recognize(mech)
    L = desc.lengths
    a, b, c, d = L["crank"], L["coupler"], L["rocker"], L["ground"]
    cp = mech.point("C").at
    A0, B0 = mech.point("A").at, mech.point("B").at
    cpd = math.dist(A0, cp)
    cpa = math.atan2(cp[1] - A0[1], cp[0] - A0[0]) - math.atan2(B0[1] - A0[1], B0[0] - A0[0])
    theta, t = BS.crank_angles(mech, ("O2", "A"), n)
    w2 = mech.drivers[0].motion.speed
    rows = []

    def row(name, outputs, ns=None, dev=None, status="ok", note="", nn=n):
        rows.append(
            {
                "solver": name,
                "outputs": outputs,
                "n": nn,
                "ns_per_config": ns,
                "ratio": None,
                "max_dev": dev,
                "status": status,
                "note": note,
            }
        )

    ref = solve_sweep(mech, t, method="dyads")  # the general solver, not the closed form
    Bref = BS.kin_positions(mech, ref.q, ["B"])[:, 0]
    th4_ref = CF.wrap(np.arctan2(Bref[:, 1] - 0.0, Bref[:, 0] - d))

    bare = lambda: bare_numpy(theta, a, b, c, d)  # noqa: E731
    bare()
    ns, (_, th4) = BS.best_ns(bare, repeat)
    row(
        "(a) bare NumPy Freudenstein",
        "theta3, theta4; open",
        ns / n,
        float(np.max(np.abs(CF.wrap(th4 - th4_ref)))),
        note="rad",
    )

    for name, kw, outs in (
        ("(b) closed_form.four_bar compiled", {}, "all, both branches"),
        ("(b) closed_form.four_bar compiled", {"coupler_point": (cpd, cpa)}, "all + C, both branches"),
        ("    closed_form.four_bar numpy", {"engine": "numpy"}, "all, both branches"),
    ):
        fn = lambda kw=kw: CF.four_bar(d, a, b, c, theta, w2, 0.0, branch="both", **kw)  # noqa: E731
        op, _ = fn()
        ns, _ = BS.best_ns(fn, repeat)
        row(name, outs, ns / n, BS.max_dev(op.B, Bref), note="m")

    closed_form_sweep(mech, t)
    ns, res = BS.best_ns(lambda: closed_form_sweep(mech, t), repeat)
    row(
        "closed_form_sweep",
        "KinematicResult",
        ns / n,
        BS.max_dev(BS.kin_positions(mech, res.q, ["B"])[:, 0], Bref),
        note="m",
    )

    ns, _ = BS.best_ns(lambda: solve_sweep(mech, t, method="dyads"), repeat)
    row("(c) solve_sweep (general)", "pos+vel+acc, one branch", ns / n, note=f"method={ref.method}")

    try:
        import pylinkage
    except ImportError:
        row("pylinkage step_fast", "pos", status="not installed", note=BS.HINTS["pylinkage"])
    else:
        try:
            BS.pylinkage_linkage("four-bar", BS.sketch(mech), n)[0].step_fast(iterations=16)
            lk, comps = BS.pylinkage_linkage("four-bar", BS.sketch(mech), n)
            traj = lk.step_fast(iterations=n)
            dev = BS.max_dev(traj[:, comps.index("B")], Bref)
            ns, _ = BS.best_ns(lambda: lk.step_fast(iterations=n), repeat)
            row("pylinkage step_fast", "pos, one branch", ns / n, dev, note=f"m; pylinkage {pylinkage.__version__}")
        except Exception as exc:  # a peer's failure is reported, not fatal
            row("pylinkage step_fast", "pos", status="failed", note=f"{type(exc).__name__}: {exc}")

    try:
        import pyslvs
        from pyslvs import expr_solving
    except ImportError:
        row("pyslvs expr_solving", "pos", status="not installed", note=BS.HINTS["pyslvs"])
    else:
        try:
            m = min(n, PYSLVS_MAX)
            vpoints, exprs, pair, joints = BS.pyslvs_model(mech, ("O2", "A"))
            deg = np.degrees(theta[:m]).tolist()

            def sweep():
                return [expr_solving(exprs, vpoints, {pair: x}) for x in deg]

            out = np.array(sweep())
            dev = BS.max_dev(out[:, joints.index("B")], Bref[:m])
            ns, _ = BS.best_ns(sweep, repeat)
            row(
                "pyslvs expr_solving",
                "pos, one branch",
                ns / m,
                dev,
                nn=m,
                note=f"m; pyslvs {pyslvs.__version__}; Python loop",
            )
        except Exception as exc:
            row("pyslvs expr_solving", "pos", status="failed", note=f"{type(exc).__name__}: {exc}")

    base = rows[0]["ns_per_config"]
    for r in rows:
        if r["ns_per_config"] is not None:
            r["ratio"] = r["ns_per_config"] / base
    return rows


def table(rows) -> str:
    head = ("solver", "outputs", "N", "ns/config", "x bare", "max dev", "note")
    body = []
    for r in rows:
        if r["status"] != "ok":
            body.append((r["solver"], r["outputs"], "", r["status"], "", "", r["note"]))
            continue
        dev = "(reference)" if r["max_dev"] is None else f"{r['max_dev']:.1e}"
        body.append(
            (
                r["solver"],
                r["outputs"],
                f"{r['n']:,}",
                f"{r['ns_per_config']:,.1f}",
                f"{r['ratio']:.2f}",
                dev,
                r["note"],
            )
        )
    w = [max(len(str(x[i])) for x in [head] + body) for i in range(len(head))]
    right = {2, 3, 4, 5}
    fmt = lambda cells: "  ".join(
        str(x).rjust(w[i]) if i in right else str(x).ljust(w[i])  # noqa: E731
        for i, x in enumerate(cells)
    ).rstrip()
    return "\n".join([fmt(head), fmt(["-" * x for x in w])] + [fmt(x) for x in body])


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--quick", action="store_true", help=f"{N_QUICK:,} angles, one timed call (smoke runs)")
    ap.add_argument("--repeat", type=int, default=None, help="timed calls per row, best kept (default 5; 1 quick)")
    ap.add_argument("--n", type=int, default=None, help="number of crank angles")
    args = ap.parse_args(argv)
    n = args.n or (N_QUICK if args.quick else N_FULL)
    repeat = args.repeat or (1 if args.quick else 5)
    if n < 2 or repeat < 1:
        ap.error("--n must be at least 2 and --repeat at least 1")
    v = BS.versions()
    print(
        f"kinematica four-bar closed-form benchmark on {BS.cpu_name()} ({os.cpu_count()} CPUs), "
        f"python {v['python']}, numpy {v['numpy']}, numba {v['numba']}"
    )
    print("  " + ", ".join(f"{k} {v[k] or 'not installed'}" for k in ("pylinkage", "pyslvs")))
    print(f"  best of {repeat} calls, ns per configuration (one crank angle); x bare: over row (a)")
    rows = run(n, repeat)
    print()
    print(table(rows))
    b = next(r for r in rows if r["solver"].startswith("(b)"))
    print(
        f"\n  goal: all outputs, both branches within {GOAL}x of (a): {b['ratio']:.2f}x -> "
        f"{'met' if b['ratio'] <= GOAL else 'NOT met'}"
    )
    return rows


if __name__ == "__main__":
    main()
