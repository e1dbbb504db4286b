"""Local sweep workers: one warm pool reused by later sweeps; chunk files the same bytes as a serial run."""

import hashlib

from kinematica.synthesis import sweep as SW

DATA = {
    "mechanism": {
        "type": "four_bar",
        "ground": 1.0,
        "crank": 0.25,
        "coupler": 0.9,
        "rocker": 0.7,
        "coupler_distance": 0.3,
        "linear_density": 1.2,
    },
    "parameters": {"crank": {"min": 0.1, "max": 0.4}, "rocker": {"min": 0.5, "max": 1.0}},
    "sampling": {"method": "sobol", "samples": 600, "seed": 5},
    "angles": 24,
    "metrics": ["grashof", "transmission_min", "coupler_path_length", "peak_input_torque"],
    "chunk_size": 100,
}


def digest(out):
    return hashlib.sha256(b"".join(p.read_bytes() for p in sorted((out / "chunks").glob("part-*.parquet")))).hexdigest()


def test_pool_is_reused_and_results_are_byte_identical(tmp_path):
    plan = SW.plan_from_data(DATA, "t")
    SW.run_sweep(plan, tmp_path / "serial", workers=1)
    SW.warm_workers(2)
    pool = SW._POOLS[2]
    pids = set(pool._processes)
    assert len(pids) == 2
    r1 = SW.run_sweep(plan, tmp_path / "p1", workers=2)

    class Stop(Exception):
        pass

    def stop(done, total):
        raise Stop

    try:  # interrupted: the pool stays usable
        SW.run_sweep(plan, tmp_path / "p2", workers=2, progress=stop)
    except Stop:
        pass
    r2 = SW.run_sweep(plan, tmp_path / "p2", workers=2)
    assert SW._POOLS[2] is pool  # no new processes were spawned for the later sweeps
    assert set(pool._processes) == pids  # the same two processes did every task
    assert r1.executor == r2.executor == "processes(2)"
    assert r2.resumed_chunks >= 1
    assert digest(tmp_path / "p1") == digest(tmp_path / "serial") == digest(tmp_path / "p2")
