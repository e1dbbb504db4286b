"""Inverse dynamics of Horn's chain with a payload: kinematica beside Pinocchio and the Robotics Toolbox.

One run, same machine, same model (built from kinematica's chain in each library; the torques are
compared before timing), 100 000 random states (``--quick``: 2 000):

* kinematica ``inverse_dynamics(chain, q, qd, qdd)`` — the compiled, batched RNEA (reference row);
* Pinocchio ``rnea(model, data, q, v, a)`` called per state from Python;
* Pinocchio ``rneaInParallel(threads, ModelPool(model), q, v, a, tau)`` over the whole batch, when available;
* Robotics Toolbox ``DHRobot.rne(q, qd, qdd)`` on the (N, n) batch.

Usage::

    python benchmarks/bench_arm.py [--quick] [--repeat N] [--states N] [--json PATH]
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import time
from pathlib import Path

import numpy as np

from kinematica.spatial import horn_chain, inverse_dynamics  # noqa: E402

GOAL_NS = 150.0


def _best(fn, repeat):
    fn()
    best = np.inf
    for _ in range(repeat):
        t = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t)
    return best


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--states", type=int, default=None)
    ap.add_argument("--json", type=Path, default=None)
    args = ap.parse_args(argv)
    N = args.states or (2_000 if args.quick else 100_000)
    chain = horn_chain(payload=2.0)
    rng = np.random.default_rng(0)
    q = rng.uniform(-np.pi, np.pi, (N, 3))
    qd, qdd = rng.normal(0, 2, (2, N, 3))
    ref = inverse_dynamics(chain, q, qd, qdd)
    rows = []

    def row(solver, seconds=None, dev=None, status="ok", note=""):
        rows.append(
            {
                "solver": solver,
                "status": status,
                "note": note,
                "ns_per_state": None if seconds is None else seconds / N * 1e9,
                "max_dev": dev,
            }
        )

    row("kinematica inverse_dynamics", _best(lambda: inverse_dynamics(chain, q, qd, qdd), args.repeat), 0.0)
    try:
        import pinocchio as pin

        from kinematica.spatial.peers import to_pinocchio

        model = to_pinocchio(chain)
        data = model.createData()
        M = min(N, 20_000)

        def per_state():
            for k in range(M):
                pin.rnea(model, data, q[k], qd[k], qdd[k])

        out = np.array([pin.rnea(model, data, q[k], qd[k], qdd[k]).copy() for k in range(min(N, 2000))])
        t = _best(per_state, max(1, args.repeat // 2)) * N / M
        row("pinocchio rnea (per state, Python loop)", t, float(np.abs(out - ref[: len(out)]).max()))
        if hasattr(pin, "rneaInParallel"):
            threads = os.cpu_count() or 1
            Q, V, A = (np.asfortranarray(x.T) for x in (q, qd, qdd))
            res = np.zeros((3, N), order="F")

            pool = pin.ModelPool(model, threads)

            def par():
                pin.rneaInParallel(threads, pool, Q, V, A, res)

            try:
                par()
                row(
                    f"pinocchio rneaInParallel ({threads} threads)",
                    _best(par, args.repeat),
                    float(np.abs(res.T - ref).max()),
                )
            except Exception as exc:  # noqa: BLE001 - signature differs between versions
                row("pinocchio rneaInParallel", status="failed", note=str(exc)[:80])
        else:
            row("pinocchio rneaInParallel", status="not available", note="pinocchio without it")
    except ImportError:
        row("pinocchio", status="not installed", note="pip install pin")
    try:
        from kinematica.spatial.peers import to_rtb

        robot = to_rtb(chain)
        g = np.array(chain.gravity)
        out = np.asarray(robot.rne(q, qd, qdd, gravity=g))
        row(
            "roboticstoolbox DHRobot.rne (batch)",
            _best(lambda: robot.rne(q, qd, qdd, gravity=g), max(1, args.repeat // 2)),
            float(np.abs(out - ref).max()),
        )
    except ImportError:
        row("roboticstoolbox", status="not installed", note="pip install roboticstoolbox-python")
    base = rows[0]["ns_per_state"]
    for r in rows:
        r["ratio"] = None if r["ns_per_state"] is None else r["ns_per_state"] / base
    print(
        f"inverse dynamics of {chain.name}, {N} states; {platform.processor() or platform.machine()}, "
        f"{os.cpu_count()} CPUs; goal <= {GOAL_NS:g} ns/state"
    )
    print(f"{'solver':45s} {'ns/state':>10s} {'ratio':>8s} {'max |dtau| N m':>15s}  status")
    for r in rows:
        ns = "" if r["ns_per_state"] is None else f"{r['ns_per_state']:10.1f}"
        ratio = "" if r["ratio"] is None else f"{r['ratio']:8.2f}"
        dev = "" if r["max_dev"] is None else f"{r['max_dev']:15.2e}"
        print(f"{r['solver']:45s} {ns:>10s} {ratio:>8s} {dev:>15s}  {r['status']} {r['note']}")
    if args.json:
        args.json.write_text(json.dumps({"rows": rows, "states": N, "quick": args.quick}, indent=2))
    return rows


if __name__ == "__main__":
    main()
