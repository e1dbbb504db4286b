"""Smoke test of benchmarks/bench_arm.py: a --quick run in-process, every peer present and agreeing."""

import importlib.util
import json
import sys
from pathlib import Path

BENCH = Path(__file__).resolve().parents[1] / "benchmarks" / "bench_arm.py"


def test_quick_run_gives_a_like_for_like_table(tmp_path, capsys):
    spec = importlib.util.spec_from_file_location("bench_arm", BENCH)
    mod = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = mod
    spec.loader.exec_module(mod)
    rows = mod.main(["--quick", "--repeat", "1", "--json", str(tmp_path / "b.json")])
    assert rows[0]["solver"] == "kinematica inverse_dynamics" and rows[0]["ratio"] == 1.0
    solvers = [r["solver"] for r in rows]
    assert any(s.startswith("pinocchio rnea (per") for s in solvers)
    assert any(s.startswith("roboticstoolbox") for s in solvers)
    for r in rows:
        if r["status"] == "ok":
            assert r["ns_per_state"] > 0 and r["max_dev"] < 1e-10, r
    assert "ns/state" in capsys.readouterr().out
    assert json.loads((tmp_path / "b.json").read_text())["quick"] is True
