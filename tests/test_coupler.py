"""Coupler curves: extremes located exactly, ranges, closed paths."""

from __future__ import annotations

import math

import numpy as np
import pytest

from kinematica.kinematics.coupler import coupler_curve
from kinematica.model.catalogue import four_bar, jansen_leg, slider_crank


def test_slider_crank_pin_travel_is_the_exact_stroke():
    mech = slider_crank(1.0, 3.0, 0.5, theta="30 deg")
    curve = coupler_curve(mech, "B", steps=181)
    # dead centres: x = sqrt((r + l)^2 - e^2) and sqrt((l - r)^2 - e^2)
    assert curve.extremes["x_max"].x == pytest.approx(math.sqrt(16 - 0.25), abs=1e-12)
    assert curve.extremes["x_min"].x == pytest.approx(math.sqrt(4 - 0.25), abs=1e-12)
    assert curve.width == pytest.approx(math.sqrt(15.75) - math.sqrt(3.75), abs=1e-12)
    assert curve.height == pytest.approx(0.0, abs=1e-12)
    assert curve.closed


def test_crank_pin_traces_its_circle():
    mech = four_bar(3.0, 1.0, 3.5, 2.5, theta="10 deg")
    curve = coupler_curve(mech, "A", steps=97)
    for key, (x, y) in {"x_max": (1, 0), "x_min": (-1, 0), "y_max": (0, 1), "y_min": (0, -1)}.items():
        e = curve.extremes[key]
        assert (e.x, e.y) == pytest.approx((x, y), abs=1e-12)
    assert curve.length == pytest.approx(2 * math.pi, rel=1e-3)  # the sampled polygon, 96 chords


def test_extremes_are_extremes_of_a_dense_sweep():
    mech = jansen_leg()
    curve = coupler_curve(mech, "F", steps=73)
    dense = coupler_curve(mech, "F", steps=20001, refine=False)
    for key in curve.extremes:
        axis = 0 if key[0] == "x" else 1
        exact = getattr(curve.extremes[key], "xy"[axis])
        sampled = getattr(dense.extremes[key], "xy"[axis])
        # the exact extreme is at least as extreme as any sample, and the dense sweep gets within 1e-6
        assert (exact <= sampled + 1e-12) if key.endswith("min") else (exact >= sampled - 1e-12)
        assert abs(exact - sampled) < 1e-6
    assert curve.closed and np.all(np.isfinite(curve.xy))
