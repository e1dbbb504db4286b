"""A sweep of 1 000 000 four-bar designs with full-cycle metrics (72 crank angles each).

Runs the same sweep (Latin-hypercube lengths, coupler point, Monte-Carlo ground tolerance, every
kinematic metric and the dynamic ones from slender links) five ways and checks they agree:

1. in this process (1 core): designs/s and design-cycles/s per core;
2. in 2 local processes (concurrent.futures): the speed-up from 1 to 2 workers;
3. interrupted after a few chunks (the progress callback raises, as Ctrl-C would) and resumed:
   the Parquet chunk files must be byte-identical to run 1's;
4. on a dask.distributed LocalCluster of 1 and then 2 workers (loopback only): identical results,
   and the speed-up from 1 to 2 Dask workers.

Usage: ``python benchmarks/bench_sweep_designs.py [--designs N] [--chunk-size C] [--out DIR]``
"""

from __future__ import annotations

import argparse
import hashlib
import os
import shutil
import tempfile
import time
from pathlib import Path

from kinematica.synthesis.sweep import plan_from_data, read_results, run_sweep, warm_workers


def sweep_data(n, chunk_size):
    return {
        "name": f"bench {n} four-bars",
        "units": {"length": "mm", "angle": "deg"},
        "mechanism": {
            "type": "four_bar",
            "ground": 100,
            "crank": 25,
            "coupler": 90,
            "rocker": 70,
            "coupler_distance": 40,
            "coupler_angle": 30,
            "speed": "120 rpm",
            "linear_density": "1.5 kg/m",
            "gravity": "9.81 m/s^2",
        },
        "parameters": {
            "crank": {"min": 10, "max": 40},
            "coupler": {"min": 50, "max": 150},
            "rocker": {"min": 30, "max": 130},
            "coupler_distance": {"min": 0, "max": 80},
            "coupler_angle": {"min": -90, "max": 90},
            "ground": {"nominal": 100, "tolerance": 0.05},
        },
        "sampling": {"method": "lhs", "samples": n, "seed": 2024},
        "angles": 72,
        "metrics": [
            "grashof",
            "linkage_kind",
            "crank_turns_fully",
            "rocker_swing",
            "time_ratio",
            "assembled_fraction",
            "transmission_min",
            "transmission_max",
            "coupler_travel_x",
            "coupler_travel_y",
            "coupler_path_length",
            "peak_rocker_velocity",
            "peak_input_torque",
            "peak_joint_force",
            "peak_shaking_force",
            "peak_shaking_moment",
        ],
        "filters": [{"metric": "grashof", "in": ["GCRR"]}, {"metric": "transmission_min", "min": "40 deg"}],
        "pareto": {"minimize": ["peak_input_torque", "peak_shaking_force"], "maximize": ["rocker_swing"]},
        "chunk_size": chunk_size,
    }


def digest(out: Path) -> str:
    h = hashlib.sha256()
    for p in sorted((out / "chunks").glob("part-*.parquet")):
        h.update(p.name.encode())
        h.update(p.read_bytes())
    return h.hexdigest()


class Interrupt(Exception):
    pass


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--designs", type=int, default=1_000_000)
    ap.add_argument("--chunk-size", type=int, default=25_000)
    ap.add_argument("--angles", type=int, default=72)
    ap.add_argument("--out", type=Path, default=None, help="scratch folder (default: a temporary one)")
    ap.add_argument("--no-dask", action="store_true")
    args = ap.parse_args()
    data = sweep_data(args.designs, args.chunk_size)
    data["angles"] = args.angles
    plan = plan_from_data(data, "bench")
    root = Path(args.out or tempfile.mkdtemp(prefix="kinematica-bench-sweep-"))
    shutil.rmtree(root, ignore_errors=True)
    root.mkdir(parents=True)
    n, m = plan.n_designs, plan.angles
    print(
        f"{n:,} four-bar designs x {m} crank angles, chunks of {args.chunk_size:,} ({plan.n_chunks(args.chunk_size)} "
        f"tasks), {os.cpu_count()} CPUs"
    )
    # warm the numba cache in this process (compile time is not sweep time)
    run_sweep(plan_from_data(sweep_data(2000, 1000), "warm"), root / "warm", workers=1)
    warm_workers(2)  # the local pool's processes started, package imported, kernels loaded (kept between sweeps)

    rows = []

    def timed(label, out, **kw):
        t = time.perf_counter()
        res = run_sweep(plan, out, **kw)
        dt = time.perf_counter() - t
        rows.append((label, dt, n / dt, res))
        print(
            f"  {label:34s} {dt:7.2f} s  {n / dt:12,.0f} designs/s  {n * m / dt / 1e6:7.2f} M design-angles/s"
            f"  front {res.front.num_rows}, passing {res.passing:,}"
        )
        return res, dt

    _, t1 = timed("1 core (this process)", root / "serial", workers=1)
    ref = digest(root / "serial")
    print(f"    -> {n / t1:,.0f} design-cycles/s per core (goal 150,000, issue 12)")
    _, t2 = timed("2 local processes", root / "proc2", workers=2)
    print(f"    -> speed-up 1 -> 2 processes: {t1 / t2:.2f}x")
    same = digest(root / "proc2") == ref
    print(f"    2 processes == 1 core (chunk files byte-identical): {same}")

    # interrupted, then resumed
    k_stop = max(1, plan.n_chunks(args.chunk_size) // 3)
    out = root / "interrupted"

    def stop_after(done, total, _k=[0]):
        _k[0] += 1
        if _k[0] >= k_stop:
            raise Interrupt

    try:
        run_sweep(plan, out, workers=2, progress=stop_after)
    except Interrupt:
        pass
    kept = len(list((out / "chunks").glob("part-*.parquet")))
    t = time.perf_counter()
    res = run_sweep(plan, out, workers=2)
    print(
        f"  interrupted after {kept} chunks; resume computed {res.computed_chunks}, kept {res.resumed_chunks} "
        f"in {time.perf_counter() - t:.2f} s"
    )
    print(f"    resumed == uninterrupted (byte-identical): {digest(out) == ref}")

    if not args.no_dask:
        from distributed import Client, LocalCluster

        times = {}
        for nw in (1, 2):
            with (
                LocalCluster(
                    n_workers=nw, threads_per_worker=1, processes=True, host="127.0.0.1", dashboard_address=None
                ) as cluster,
                Client(cluster) as client,
            ):
                client.run(lambda: __import__("kinematica.synthesis.sweep"))  # import (and numba cache) on the workers
                _, times[nw] = timed(f"Dask LocalCluster, {nw} worker(s)", root / f"dask{nw}", scheduler=client)
                print(f"    Dask {nw} worker(s) == 1 core (byte-identical): {digest(root / f'dask{nw}') == ref}")
        print(f"    -> speed-up 1 -> 2 Dask workers: {times[1] / times[2]:.2f}x")
    t = read_results(root / "serial", columns=["design", "passes"])
    print(f"result table: {t.num_rows:,} rows; {sum(t['passes'].to_pylist()):,} pass the filters")
    if args.out is None:
        shutil.rmtree(root, ignore_errors=True)


if __name__ == "__main__":
    main()
