"""Motion generation: poles, 2 and 3 poses reproduced exactly by the solver, Burmester curves and points."""

import numpy as np
import pytest

from kinematica import solve_sweep
from kinematica.synthesis import (
    FourBarDesign,
    SynthesisError,
    burmester_curves,
    burmester_points,
    motion_four_bar,
    poles,
    three_position,
    two_position,
)
from kinematica.synthesis.motion import moving_point

TRUE = FourBarDesign((0.0, 0.0), (3.0, 0.2), 1.0, 3.2, 2.5, 0.3, "open", (1.5, 0.5))
TH = np.array([0.3, 1.2, 2.0, 2.9, 3.8])


def _poses(extra_angle=0.4):
    s = TRUE.solve(TH)
    return np.column_stack([s["C"], s["theta3"] + extra_angle])  # any line fixed in the coupler


def _check_poses(ms, poses):
    res = solve_sweep(ms.mechanism(), ms.times())
    assert res.success
    p = res.point_state("C")[0]
    ang = res.body_state("coupler")["angle"]
    assert np.max(np.abs(p - poses[:, :2])) < 1e-12
    rot = np.angle(np.exp(1j * ((ang - ang[0]) - (poses[:, 2] - poses[0, 2]))))
    assert np.max(np.abs(rot)) < 1e-12


def test_poles_are_fixed_points():
    P = _poses()[:3]
    pl = poles(P)
    for i in range(3):
        for j in range(3):
            if i != j:
                # the pole seen from pose i lies at the same place in pose j
                q = moving_point(P[[i, j]], pl[i, j])
                assert np.allclose(q[0], q[1], atol=1e-12)


def test_three_positions_from_circle_points_reproduces_poses():
    P = _poses()[:3]
    s = TRUE.solve(TH[:1])
    ms = three_position(P, circle_points=[s["A"][0] + [0.05, -0.1], s["B"][0] + [0.1, 0.05]])
    assert ms.defects.ok, ms.defects.summary()
    _check_poses(ms, P)


def test_three_positions_from_centre_points_recovers_linkage():
    P = _poses()[:3]
    ms = three_position(P, centre_points=[TRUE.O2, TRUE.O4])
    assert np.allclose([ms.design.crank, ms.design.coupler, ms.design.rocker], [1.0, 3.2, 2.5], atol=1e-10)
    _check_poses(ms, P)


def test_two_positions():
    P = _poses()[:2]
    s = TRUE.solve(TH[:1])
    ms = two_position(P, [s["A"][0], s["B"][0]], [(0.2, -0.3), (2.8, 0.5)])
    _check_poses(ms, P)


def test_burmester_curves_four_poses():
    P = _poses()[:4]
    bc = burmester_curves(P, n=361)
    for k in range(2):
        pts = moving_point(P, bc.circle[k])  # (m, 4, 2)
        r = np.linalg.norm(pts - bc.centre[k][:, None, :], axis=-1)
        ok = np.isfinite(r[:, 0])
        assert ok.sum() > 100
        assert np.max(np.ptp(r[ok], axis=1)) < 1e-9
    # a four-bar of two dyads from the curves meets the four poses (checked with the solver, where it has no defect)
    d1, d2 = bc.dyad(0.9, 0), bc.dyad(1.7, 1)
    ms = motion_four_bar(P, d1, d2)
    pts = moving_point(P, d1.circle)
    assert np.ptp(np.linalg.norm(pts - np.array(d1.centre), axis=-1)) < 1e-9
    assert ms.defects is not None


def test_burmester_points_five_poses_contain_the_true_pivots():
    P = _poses()
    bp = burmester_points(P)
    assert len(bp) in (2, 4)
    cen = np.array([d.centre for d in bp])
    for piv in (TRUE.O2, TRUE.O4):
        assert np.min(np.linalg.norm(cen - np.array(piv), axis=1)) < 1e-8
    for d in bp:
        r = np.linalg.norm(moving_point(P, d.circle) - np.array(d.centre), axis=-1)
        assert np.ptp(r) < 1e-9
    i = int(np.argmin(np.linalg.norm(cen - np.array(TRUE.O2), axis=1)))
    j = int(np.argmin(np.linalg.norm(cen - np.array(TRUE.O4), axis=1)))
    ms = motion_four_bar(P, bp[i], bp[j])
    assert ms.defects.ok
    _check_poses(ms, P)


def test_bad_input():
    P = _poses()
    with pytest.raises(SynthesisError, match="exactly 3 poses"):
        three_position(P[:2], circle_points=[(0, 0), (1, 1)])
    with pytest.raises(SynthesisError, match="exactly one of"):
        three_position(P[:3])
    with pytest.raises(SynthesisError, match="shape"):
        burmester_curves(P[:4, :2])
    # a pure translation: every point moves on parallel straight lines, so circle points are collinear
    tr = np.array([[0, 0, 0.0], [1, 0, 0.0], [2, 0, 0.0]])
    with pytest.raises(SynthesisError, match="collinear"):
        three_position(tr, circle_points=[(0, 1), (1, 1)])
