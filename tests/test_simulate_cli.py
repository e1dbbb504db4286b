"""kinematica simulate: a thin face over dynamics.simulate."""

from __future__ import annotations

import csv
import json
from pathlib import Path

import numpy as np
import pytest

from kinematica.cli import main

EX = Path(__file__).resolve().parents[1] / "examples"


def _run(args, capsys):
    code = main([str(a) for a in args])
    o = capsys.readouterr()
    return code, o.out, o.err


def test_simulate_writes_a_table_and_a_summary(tmp_path, capsys):
    out = tmp_path / "sim"
    code, stdout, err = _run(
        [
            "simulate",
            EX / "dynamics" / "four_bar_term1.yaml",
            "--t-end",
            "0.2",
            "--effort",
            "crank=0.01 N*m",
            "-o",
            out,
            "--samples",
            "21",
        ],
        capsys,
    )
    assert code == 0, err
    s = json.loads((out / "summary.json").read_text())
    assert s["success"] and s["max_constraint_violation"] <= 1e-9
    with open(out / "simulation.csv") as fh:
        rows = list(csv.reader(fh))
    assert len(rows) == 22 and "crank.angle [rad]" in rows[0]
    t = np.array([float(r[0]) for r in rows[1:]])
    np.testing.assert_allclose(t, np.linspace(0, 0.2, 21))


def test_simulate_bad_input(tmp_path, capsys):
    f = EX / "dynamics" / "four_bar_term1.yaml"
    code, _, err = _run(["simulate", f, "--t-end", "0.1", "--effort", "motor=1", "-o", tmp_path / "a"], capsys)
    assert code == 2 and "names no driver: motor" in err
    code, _, err = _run(["simulate", f, "--t-end", "0.1", "--effort", "crank=3 kg", "-o", tmp_path / "b"], capsys)
    assert code == 2 and "crank" in err
    code, _, err = _run(["simulate", EX / "four_bar.yaml", "--t-end", "0.1", "-o", tmp_path / "c"], capsys)
    assert code == 2 and "mass" in err
    assert not any((tmp_path / d).exists() for d in "abc")


def test_simulate_reports_progress():
    from kinematica import load_mechanism
    from kinematica.dynamics import simulate

    seen = []
    res = simulate(
        load_mechanism(EX / "dynamics" / "four_bar_term1.yaml"),
        0.05,
        efforts={"crank": 0.01},
        method="dae",  # the DAE reports every step
        progress=lambda t, T: seen.append((t, T)),
    )
    assert res.success and len(seen) == res.n_steps
    ts = [t for t, _ in seen]
    assert ts == sorted(ts) and ts[-1] == pytest.approx(0.05) and all(T == 0.05 for _, T in seen)
    # the compiled minimal path reports once, at the end
    seen.clear()
    res = simulate(
        load_mechanism(EX / "dynamics" / "four_bar_term1.yaml"),
        0.05,
        efforts={"crank": 0.01},
        progress=lambda t, T: seen.append((t, T)),
    )
    assert res.formulation == "minimal" and seen == [(pytest.approx(0.05), 0.05)]
