"""Smoke test of benchmarks/bench_sweep.py: a --quick run in-process.

pylinkage is a dev dependency, so it is imported directly (no skip); pyslvs is checked
only where it is installed (it has to be built from source).
"""

import importlib.util
import json
import math
import sys
from pathlib import Path

import pylinkage  # noqa: F401  (dev dependency: the benchmark must compare against it)

BENCH = Path(__file__).resolve().parents[1] / "benchmarks" / "bench_sweep.py"
CASES = ("four-bar", "Stephenson III", "Jansen's leg")


def _load_bench():
    spec = importlib.util.spec_from_file_location("bench_sweep", BENCH)
    mod = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = mod
    spec.loader.exec_module(mod)
    return mod


def _pyslvs_installed():
    return importlib.util.find_spec("pyslvs") is not None


def test_quick_run_produces_a_like_for_like_table(tmp_path, capsys):
    out = tmp_path / "bench.json"
    rows = _load_bench().main(["--quick", "--repeat", "1", "--json", str(out)])
    printed = capsys.readouterr().out

    def get(case, solver):
        found = [r for r in rows if r["case"] == case and r["solver"] == solver]
        assert len(found) == 1, (case, solver, rows)
        return found[0]

    for case in CASES:
        ref = get(case, "kinematica solve_sweep")
        assert ref["status"] == "ok"
        assert math.isfinite(ref["ns_per_config"]) and ref["ns_per_config"] > 0
        assert ref["ratio"] == 1.0
        plan = get(case, "kinematica dyad_plan.solve")
        assert plan["status"] == "ok" and plan["ns_per_config"] > 0 and plan["max_dev_m"] < 1e-9

        peers = [("pylinkage step_fast", True), ("pyslvs expr_solving", _pyslvs_installed())]
        for solver, installed in peers:
            r = get(case, solver)
            if not installed:
                assert r["status"] == "not installed" and r["note"]
                continue
            assert r["status"] == "ok", r
            assert math.isfinite(r["ns_per_config"]) and r["ns_per_config"] > 0
            assert r["max_dev_m"] < 1e-9, r  # same geometry, same joint positions
        assert case in printed

    newton = get("four-bar", "kinematica solve_sweep newton")
    assert newton["status"] == "ok" and newton["ns_per_config"] > 0 and newton["max_dev_m"] < 1e-9

    data = json.loads(out.read_text())
    assert len(data["rows"]) == len(rows)
    assert data["quick"] is True
