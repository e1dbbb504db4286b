"""The defect checker on designs built to have circuit, branch and order defects."""

import numpy as np
import pytest

from kinematica.synthesis import FourBarDesign, SynthesisError, four_bar_defects

R = np.radians
CRANK_ROCKER = FourBarDesign((0, 0), (10, 0), 4, 8, 7, 0.0)  # seeds/001 Grashof example 2
TRIPLE_ROCKER = FourBarDesign((0, 0), (10, 0), 6, 8, 7, 0.0)  # seeds/001 Grashof example 1


def test_kinds():
    assert CRANK_ROCKER.classify().kind == "crank-rocker"
    assert TRIPLE_ROCKER.classify().kind.startswith("triple-rocker")


def test_no_defect_in_order_either_way():
    th = R([0, 90, 180, 270])
    assert CRANK_ROCKER.defects(th).ok and CRANK_ROCKER.defects(th).direction == 1
    assert CRANK_ROCKER.defects(th[::-1]).direction == -1


def test_circuit_defect_grashof_positions_on_both_circuits():
    rep = CRANK_ROCKER.defects(R([0, 60, 120]), branches=["open", "open", "crossed"])
    assert rep.circuit and not rep.branch and not rep.ok
    assert rep.circuits == (0, 0, 1)
    assert "circuit defect" in rep.summary()


def test_branch_defect_non_grashof_positions_on_both_branches():
    rep = TRIPLE_ROCKER.defects(R([0, 40, 80]), branches=["open", "crossed", "crossed"])
    assert rep.branch and not rep.circuit
    assert rep.branches == (1, -1, -1)
    assert "branch defect" in rep.summary()


def test_order_defect_full_turn_crank():
    rep = CRANK_ROCKER.defects(R([0, 180, 90, 270]))
    assert rep.order and not rep.circuit and not rep.branch and rep.direction == 0


def test_order_defect_rocking_input():
    assert TRIPLE_ROCKER.defects(R([10, 50, 80])).ok
    rep = TRIPLE_ROCKER.defects(R([10, 80, 50]))
    assert rep.order


def test_positions_not_of_one_linkage():
    A = np.array([[1.0, 0], [0, 1.0]])
    B = np.array([[3.0, 1], [2.5, 3.5]])
    with pytest.raises(SynthesisError, match="not of one linkage"):
        four_bar_defects((0, 0), (3, 0), A, B)


def test_function_generator_reports_branch_of_each_point():
    from kinematica.synthesis import four_bar_function

    fs = four_bar_function("log10(x)", (1, 2), R((45, 105)), R((135, 225)))
    assert fs.defects.ok and set(fs.defects.branches) == {1 if fs.design.branch == "open" else -1}
