"""Crank-sweep benchmark: kinematica beside pylinkage and pyslvs, in ns per configuration.

Three mechanisms, each built once with kinematica's catalogue; the peers are built from
the *same* sketch (the joint coordinates ``mech.joints[k].at``, in metres), so every
solver traces the same curves:

* four-bar crank-rocker with a coupler point, 100 000 crank angles;
* Stephenson III six-bar (``catalogue.stephenson_iii``), 3 600 crank angles;
* Jansen's leg (``catalogue.jansen_leg``), 3 600 crank angles.

Solvers timed (one full sweep per call, best of ``--repeat`` calls, after a warm-up call):

* kinematica ``solve_sweep(mech, t)``: the general solver, positions, velocities and
  accelerations; every ratio in the table is relative to this row of the same mechanism;
* kinematica ``dyad_plan(mech).solve(t)``: the closed-form engine alone (same outputs,
  without the status/singularity bookkeeping of ``solve_sweep``);
* kinematica ``solve_sweep(mech, t, method="newton")``: four-bar only, at 3 600 angles;
* pylinkage ``Linkage.step_fast`` (numba), positions only;
* pyslvs ``expr_solving``, one call per angle (pyslvs has no batched sweep), positions only.

Before timing, each peer's joint positions are compared with kinematica's over the whole
sweep; the largest difference (m) is printed in the table.  A peer that cannot be imported
is listed as "not installed" and skipped.

Usage::

    python benchmarks/bench_sweep.py [--repeat N] [--quick] [--json PATH]
"""

from __future__ import annotations

import argparse
import gc
import json
import math
import os
import platform
import time

import numpy as np

import kinematica
from kinematica.kinematics import dyad_plan, point_kinematics, solve_sweep
from kinematica.model.catalogue import four_bar, jansen_leg, stephenson_iii

TAU = 2 * math.pi

HINTS = {
    "pylinkage": "pip install pylinkage numba   (or: pip install -e '.[bench]')",
    "pyslvs": "needs building from source with Cython 3.0.x, see benchmarks/README.md",
}


# ----------------------------------------------------------------------------- mechanisms


def fourbar_mech():
    """Crank-rocker: ground 3, crank 1, coupler 3, rocker 2.5 (m); coupler point C 1.5 m from A,
    28.65 deg (0.5 rad) off the line AB.  Sketched at crank angle 0."""
    return four_bar(ground=3.0, crank=1.0, coupler=3.0, rocker=2.5, theta=0.0, coupler_point=(1.5, 0.5))


#: name, kinematica builder, (crank pivot, crank pin), joints compared, sweep size, --quick size
CASES = [
    ("four-bar", fourbar_mech, ("O2", "A"), ("A", "B", "C"), 100_000, 2_000),
    ("Stephenson III", stephenson_iii, ("O2", "A"), ("A", "B", "C", "D"), 3_600, 360),
    ("Jansen's leg", jansen_leg, ("O", "M"), ("M", "B", "C", "D", "E", "F"), 3_600, 360),
]
NEWTON_N, NEWTON_N_QUICK = 3_600, 180


def sketch(mech) -> dict[str, tuple[float, float]]:
    """Sketch coordinates (m) of every joint and named point."""
    pts = {j.name: tuple(j.at) for j in mech.joints}
    pts.update({p.name: tuple(p.at) for p in mech.points})
    return pts


def crank_angles(mech, crank, n):
    """The n crank angles of one revolution from the sketch (rad), and the times that give them."""
    (px, py), (ax, ay) = (sketch(mech)[k] for k in crank)
    theta0 = math.atan2(ay - py, ax - px)
    theta = theta0 + TAU * np.arange(n) / n
    motion = mech.drivers[0].motion  # constant speed: angle = start + speed * t
    t = (theta - motion.start) / motion.speed
    return theta, t


def kin_positions(mech, q, names):
    """Positions (n, len(names), 2) of named points from body coordinates q."""
    z = np.zeros_like(q)
    return np.stack([point_kinematics(q, z, z, mech.point(k).body, mech.point(k).local)[0] for k in names], axis=1)


# ----------------------------------------------------------------------------- pylinkage


def _dist(p, q):
    return math.hypot(q[0] - p[0], q[1] - p[1])


def _angle(p, q, r):
    """Angle of p->r measured from p->q (rad): FixedDyad's convention."""
    return math.atan2(r[1] - p[1], r[0] - p[0]) - math.atan2(q[1] - p[1], q[0] - p[0])


def pylinkage_linkage(case, P, n):
    """A pylinkage Linkage of the same sketch; step k of step_fast is at sketch angle + k*TAU/n."""
    from pylinkage import Crank, FixedDyad, Ground, Linkage, RRRDyad

    def crank(pivot, pin):
        a0 = math.atan2(P[pin][1] - P[pivot][1], P[pin][0] - P[pivot][0])
        # step_fast rotates first, then records: start one step early
        return Crank(
            G[pivot], radius=_dist(P[pivot], P[pin]), angular_velocity=TAU / n, initial_angle=a0 - TAU / n, name=pin
        )

    def rrr(name, a, b, pa, pb):  # pinned to a and b; branch hint: the sketch position
        return RRRDyad(a, b, _dist(P[pa], P[name]), _dist(P[pb], P[name]), x=P[name][0], y=P[name][1], name=name)

    def fixed(name, a, b, pa, pb):  # rigidly on the link through pa, pb
        return FixedDyad(a, b, _dist(P[pa], P[name]), _angle(P[pa], P[pb], P[name]), name=name)

    G = {k: Ground(*P[k], name=k) for k in ("O2", "O4", "O6", "O", "Q") if k in P}
    if case in ("four-bar", "Stephenson III"):
        A = crank("O2", "A")
        B = rrr("B", A.output, G["O4"], "A", "O4")
        C = fixed("C", A.output, B, "A", "B")
        moving = [A, B, C]
        if case == "Stephenson III":
            moving.append(rrr("D", C, G["O6"], "C", "O6"))
    else:  # Jansen's leg
        M = crank("O", "M")
        B = rrr("B", M.output, G["Q"], "M", "Q")
        C = rrr("C", M.output, G["Q"], "M", "Q")
        D = fixed("D", B, G["Q"], "B", "Q")  # triangle Q-B-D
        E = rrr("E", D, C, "D", "C")
        F = fixed("F", C, E, "C", "E")  # foot link C-E-F
        moving = [M, B, C, D, E, F]
    comps = list(G.values()) + moving
    return Linkage(comps, name=case), [c.name for c in comps]


# ----------------------------------------------------------------------------- pyslvs


def pyslvs_model(mech, crank):
    """pyslvs' expression of the same sketch (revolute joints only): (vpoints, exprs, input pair, joint names).

    pyslvs takes the link lengths from the joints' initial coordinates and fixes each
    triangle's orientation from them, so the sketch coordinates say everything."""
    from pyslvs import parse_vpoints, t_config

    P, spec = sketch(mech), mech.spec
    links = {"ground": "ground"} | {b.name: f"L{b.index + 1}" for b in mech.bodies}  # pyslvs: [A-Za-z0-9]
    members = {k: j.links for k, j in spec.joints.items()} | {k: [p.body] for k, p in spec.points.items()}
    names = list(members)
    text = ", ".join(f"J[R, P[{P[k][0]!r}, {P[k][1]!r}], L[{', '.join(links[b] for b in members[k])}]]" for k in names)
    vpoints = parse_vpoints(f"M[{text}]")
    pair = (names.index(crank[0]), names.index(crank[1]))
    return vpoints, t_config(vpoints, (pair,)), pair, names


# ----------------------------------------------------------------------------- timing


def best_ns(fn, repeat):
    """Best wall time of fn() over `repeat` calls (ns), with the garbage collector off; and fn's last result."""
    best, out = math.inf, None
    for _ in range(repeat):
        gc_was = gc.isenabled()
        gc.disable()
        try:
            t0 = time.perf_counter_ns()
            out = fn()
            dt = time.perf_counter_ns() - t0
        finally:
            if gc_was:
                gc.enable()
        best = min(best, dt)
    return best, out


def max_dev(a, b):
    """Largest absolute difference; inf when either side has NaN (an unassembled pose)."""
    d = np.abs(np.asarray(a, float) - np.asarray(b, float))
    return float(d.max()) if np.all(np.isfinite(d)) else math.inf


def bench_case(case, build, crank, names, n, n_newton, repeat):
    mech = build()
    theta, t = crank_angles(mech, crank, n)
    rows = []

    def row(solver, outputs, nn, ns=None, dev=None, status="ok", note=""):
        r = {
            "case": case,
            "solver": solver,
            "outputs": outputs,
            "n": nn,
            "ns_per_config": ns,
            "ratio": None,
            "max_dev_m": dev,
            "status": status,
            "note": note,
        }
        rows.append(r)
        return r

    # kinematica, general solver: the reference for positions and for the ratios
    res = solve_sweep(mech, t)  # warm-up
    assert res.success, f"{case}: {res.message}"
    assert np.allclose(res.inputs[:, 0], theta, atol=1e-9), "the times do not give the intended crank angles"
    ref = kin_positions(mech, res.q, names)
    ns, _ = best_ns(lambda: solve_sweep(mech, t), repeat)
    row("kinematica solve_sweep", "pos+vel+acc", n, ns / n, note=f"method={res.method}")

    plan = dyad_plan(mech)
    if plan is not None:
        q = plan.solve(t)[0]
        ns, _ = best_ns(lambda: dyad_plan(mech).solve(t), repeat)
        row("kinematica dyad_plan.solve", "pos+vel+acc", n, ns / n, max_dev(kin_positions(mech, q, names), ref))

    if n_newton:
        m = min(n_newton, n)
        _, tn = crank_angles(mech, crank, m)
        rn = solve_sweep(mech, tn, method="newton")
        ns, _ = best_ns(lambda: solve_sweep(mech, tn, method="newton"), repeat)
        dev = max_dev(kin_positions(mech, rn.q, names), kin_positions(mech, solve_sweep(mech, tn).q, names))
        row("kinematica solve_sweep newton", "pos+vel+acc", m, ns / m, dev)

    # pylinkage: Linkage.step_fast (numba kernel)
    try:
        import pylinkage
        from pylinkage._numba_compat import HAS_NUMBA
    except ImportError:
        row("pylinkage step_fast", "pos", n, status="not installed", note=HINTS["pylinkage"])
    else:
        try:
            pylinkage_linkage(case, sketch(mech), n)[0].step_fast(iterations=16)  # numba compile / cache load
            lk, comps = pylinkage_linkage(case, sketch(mech), n)
            traj = lk.step_fast(iterations=n)  # one revolution: back where it started
            dev = max_dev(traj[:, [comps.index(k) for k in names]], ref)
            ns, _ = best_ns(lambda: lk.step_fast(iterations=n), repeat)
            note = f"pylinkage {pylinkage.__version__}" + ("" if HAS_NUMBA else "; NO numba: pure-Python fallback")
            row("pylinkage step_fast", "pos", n, ns / n, dev, note=note)
        except Exception as exc:  # a peer's failure is reported, not fatal
            row("pylinkage step_fast", "pos", n, status="failed", note=f"{type(exc).__name__}: {exc}")

    # pyslvs: expr_solving, one call per crank angle (degrees)
    try:
        import pyslvs
        from pyslvs import expr_solving
    except ImportError:
        row("pyslvs expr_solving", "pos", n, status="not installed", note=HINTS["pyslvs"])
    else:
        try:
            vpoints, exprs, pair, joints = pyslvs_model(mech, crank)
            deg = np.degrees(theta).tolist()

            def sweep():
                return [expr_solving(exprs, vpoints, {pair: a}) for a in deg]

            out = np.array(sweep())  # (n, n_joints, 2)
            dev = max_dev(out[:, [joints.index(k) for k in names]], ref)
            ns, _ = best_ns(sweep, repeat)
            row("pyslvs expr_solving", "pos", n, ns / n, dev, note=f"pyslvs {pyslvs.__version__}; Python loop")
        except Exception as exc:
            row("pyslvs expr_solving", "pos", n, status="failed", note=f"{type(exc).__name__}: {exc}")

    base = rows[0]["ns_per_config"]
    for r in rows:
        if r["ns_per_config"] is not None:
            r["ratio"] = r["ns_per_config"] / base
    return rows


# ----------------------------------------------------------------------------- output


def cpu_name() -> str:
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def versions():
    out = {
        "python": platform.python_version(),
        "kinematica": getattr(kinematica, "__version__", "?"),
        "numpy": np.__version__,
    }
    for mod in ("pylinkage", "numba", "pyslvs"):
        try:
            out[mod] = getattr(__import__(mod), "__version__", "?")
        except ImportError:
            out[mod] = None
    return out


def table(rows) -> str:
    head = ("mechanism", "solver", "outputs", "N", "ns/config", "x solve_sweep", "max dev [m]", "note")
    body = []
    for r in rows:
        if r["status"] != "ok":
            body.append((r["case"], r["solver"], r["outputs"], "", r["status"], "", "", r["note"]))
            continue
        dev = "(reference)" if r["max_dev_m"] is None else f"{r['max_dev_m']:.1e}"
        body.append(
            (
                r["case"],
                r["solver"],
                r["outputs"],
                f"{r['n']:,}",
                f"{r['ns_per_config']:,.0f}",
                f"{r['ratio']:.2f}",
                dev,
                r["note"],
            )
        )
    w = [max(len(str(x[i])) for x in [head] + body) for i in range(len(head))]
    right = {3, 4, 5, 6}
    fmt = lambda cells: "  ".join(
        str(c).rjust(w[i]) if i in right else str(c).ljust(w[i])  # noqa: E731
        for i, c in enumerate(cells)
    ).rstrip()
    lines = [fmt(head), fmt(["-" * x for x in w])]
    prev = None
    for r, cells in zip(rows, body):
        if prev is not None and r["case"] != prev:
            lines.append("")
        lines.append(fmt(cells))
        prev = r["case"]
    return "\n".join(lines)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument(
        "--repeat", type=int, default=None, help="timed calls per solver, best kept (default 5; 2 with --quick)"
    )
    ap.add_argument("--quick", action="store_true", help="small sweeps, for CI smoke runs")
    ap.add_argument("--json", metavar="PATH", help="also write the table as JSON")
    args = ap.parse_args(argv)
    if args.repeat is not None and args.repeat < 1:
        ap.error("--repeat must be at least 1")
    repeat = args.repeat or (2 if args.quick else 5)

    v = versions()
    print(f"kinematica sweep benchmark on {cpu_name()} ({os.cpu_count()} CPUs), python {v['python']}")
    libs = ("kinematica", "numpy", "pylinkage", "numba", "pyslvs")
    print("  " + ", ".join(f"{k} {v[k] or 'not installed'}" for k in libs))
    print(f"  best of {repeat} calls per solver, ns per configuration (one crank angle)")
    print("  x solve_sweep: ns/config over kinematica solve_sweep's ns/config for the same mechanism")
    print("  max dev: largest |position difference| of the compared joints from kinematica solve_sweep, m")
    rows = []
    for case, build, crank, names, n, n_quick in CASES:
        rows += bench_case(
            case,
            build,
            crank,
            names,
            n_quick if args.quick else n,
            (NEWTON_N_QUICK if args.quick else NEWTON_N) if case == "four-bar" else 0,
            repeat,
        )
    print()
    print(table(rows))
    if args.json:
        with open(args.json, "w") as f:
            finite = [
                {k: (None if isinstance(x, float) and not math.isfinite(x) else x) for k, x in r.items()} for r in rows
            ]  # strict JSON: an unassembled pose's inf deviation becomes null
            json.dump(
                {
                    "cpu": cpu_name(),
                    "platform": platform.platform(),
                    "versions": v,
                    "repeat": repeat,
                    "quick": args.quick,
                    "rows": finite,
                },
                f,
                indent=2,
            )
    return rows


if __name__ == "__main__":
    main()
