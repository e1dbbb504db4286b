"""Direct dynamics timing: the regular four-bar (ground 0.17 m) for 2 s under 1 N·m, and
Andrews' squeezing mechanism to 0.03 s; wall time and final-time error against a reference.

Peers: Exudyn and MuJoCo (the ``[dev]`` extra) are imported to report their versions; their
models of these two problems are NOT written yet, so only kinematica rows are timed.

    python benchmarks/bench_simulate.py
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "examples"))
sys.path.insert(0, str(ROOT / "tests"))


def main():
    import make_andrews as MA
    from test_simulate import seeds_four_bar

    from kinematica import load_mechanism
    from kinematica.dynamics.simulate import simulate, simulate_one_dof

    rows = []
    fb = seeds_four_bar(ground=0.17)
    ref = simulate_one_dof(fb, 2.0, effort=1.0, rtol=1e-13, atol=1e-14).theta[-1]
    for rtol in (1e-8, 1e-10):
        t0 = time.perf_counter()
        r = simulate(fb, 2.0, efforts={"crank": 1.0}, rtol=rtol, atol=rtol * 1e-2)
        rows.append(("four-bar 2 s", f"kinematica DOP853 rtol={rtol:g}", time.perf_counter() - t0,
                     abs(r.body_state("crank")["angle"][-1] - ref)))
    an = load_mechanism(ROOT / "examples" / "andrews.yaml")
    aref = MA.relative_coordinates_solution(0.03)
    for rtol in (1e-7, 1e-9):
        t0 = time.perf_counter()
        r = simulate(an, 0.03, rtol=rtol, atol=1e-13)
        err = np.max(np.abs(MA.angles(r.q[-1], an) - aref) / np.abs(aref))
        rows.append(("Andrews 0.03 s", f"kinematica DOP853 rtol={rtol:g}", time.perf_counter() - t0, err))
    for name in ("exudyn", "mujoco"):
        try:
            mod = __import__(name)
            rows.append(("-", f"{name} {getattr(mod, '__version__', '?')}: model not written yet", float("nan"),
                         float("nan")))
        except ImportError:
            rows.append(("-", f"{name}: not installed (skipped)", float("nan"), float("nan")))
    print(f"{'problem':16s} {'solver':48s} {'wall [s]':>9s} {'final error':>12s}")
    for p, s, w, e in rows:
        print(f"{p:16s} {s:48s} {w:9.3f} {e:12.2e}")


if __name__ == "__main__":
    main()
