"""The external Geneva drive against its closed forms."""

import math

import numpy as np
import pytest

from kinematica.cams import CamError, geneva_geometry, geneva_motion, geneva_peaks


def _closed_form(n):
    lam = math.sin(math.pi / n)
    k = (1 + lam**2) / (4 * lam)
    c = -k + math.sqrt(k * k + 2)
    s = math.sqrt(1 - c * c)
    return lam / (1 - lam), lam * (1 - lam**2) * s / (1 - 2 * lam * c + lam**2) ** 2, math.acos(c)


def test_four_slots():
    g = geneva_geometry(4, 0.05)
    pk = geneva_peaks(g)
    assert pk["velocity_ratio"] == pytest.approx(2.4142, abs=1e-4)
    assert pk["acceleration"] == pytest.approx(5.407, abs=1e-3)
    assert math.degrees(pk["acceleration_at"]) == pytest.approx(11.46, abs=0.01)
    assert math.degrees(g.index_angle) == pytest.approx(90) and math.degrees(g.dwell_angle) == pytest.approx(270)
    assert g.centre_distance == pytest.approx(0.05 * math.sqrt(2)) and g.wheel_radius == pytest.approx(0.05)
    assert pk["entry_acceleration"] == pytest.approx(1.0)


@pytest.mark.parametrize("n", [3, 4, 6, 8])
def test_peaks_match_closed_form_and_the_sampled_motion(n):
    g = geneva_geometry(n, 1.0)
    v, a, at = _closed_form(n)
    pk = geneva_peaks(g)
    assert pk["velocity_ratio"] == pytest.approx(v, rel=1e-12)
    assert pk["acceleration"] == pytest.approx(a, rel=1e-12)
    assert pk["acceleration_at"] == pytest.approx(at, rel=1e-12)
    w = 3.0
    th = np.linspace(-np.pi, np.pi, 200001)
    m = geneva_motion(g, th, w)
    assert np.max(m.wheel_velocity) / w == pytest.approx(v, rel=1e-9)
    assert np.max(np.abs(m.wheel_acceleration)) / w**2 == pytest.approx(a, rel=1e-6)
    # the wheel turns one step per index and the rates are the derivatives of the angle (crank at speed w)
    assert m.wheel_angle.max() - m.wheel_angle.min() == pytest.approx(2 * np.pi / n, rel=1e-12)
    eng = m.engaged
    dt = (th[1] - th[0]) / w
    vfd = np.gradient(m.wheel_angle, dt)
    afd = np.gradient(m.wheel_velocity, dt)
    inner = eng & np.roll(eng, 1) & np.roll(eng, -1)
    np.testing.assert_allclose(vfd[inner], m.wheel_velocity[inner], atol=1e-6 * w * v)
    np.testing.assert_allclose(afd[inner], m.wheel_acceleration[inner], atol=1e-5 * w * w * a)
    assert int(np.sum(eng)) / len(th) == pytest.approx(g.index_angle / (2 * np.pi), abs=1e-4)


def test_bad_geneva():
    with pytest.raises(CamError, match="at least 3 slots"):
        geneva_geometry(2)
