"""Involute geometry: known answers (KHK, Shigley, seeds/001) and an independent line-of-action check."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from kinematica.errors import KinematicaError
from kinematica.gears import (
    ISO_53_A,
    BasicRack,
    GearGeometryError,
    GearPair,
    InterferenceError,
    InvoluteGear,
    inverse_involute,
    involute,
    max_gear_teeth,
    min_pinion_teeth,
    nearest_standard_module,
    spur_pair,
    standard_diametral_pitches,
    standard_modules,
)

MM = 1e-3


def test_involute_function_known_values():
    assert round(involute(math.radians(20)), 6) == 0.014904
    assert round(involute(math.radians(14.5)), 6) == 0.005545


def test_inverse_involute_round_trips():
    a = np.linspace(0.0, math.radians(80), 20001)
    assert np.max(np.abs(inverse_involute(involute(a)) - a)) < 1e-12
    v = np.geomspace(1e-9, 10.0, 500)
    assert np.max(np.abs(involute(inverse_involute(v)) - v) / v) < 1e-12
    assert inverse_involute(0.0) == 0.0
    with pytest.raises(KinematicaError, match="≥ 0"):
        inverse_involute(-1.0)


def test_contact_ratio_standard_20_40():
    assert round(spur_pair(20, 40, 2 * MM).contact_ratio, 3) == 1.635


def test_profile_shifted_pair_khk():
    p = spur_pair(12, 24, 3 * MM, shifts=(0.6, 0.36))
    assert math.degrees(p.working_pressure_angle) == pytest.approx(26.0886, abs=5e-5)
    assert p.working_centre_distance / MM == pytest.approx(56.50, abs=5e-3)
    assert round(p.contact_ratio, 3) == 1.202
    assert p.centre_distance_modification == pytest.approx(0.8333, abs=1e-4)
    assert abs(p.backlash) < 1e-12 and p.problems() == []


def test_min_teeth_against_a_rack():
    assert BasicRack.sharp(14.5).min_teeth_no_undercut() == 32
    assert BasicRack.sharp(20).min_teeth_no_undercut() == 18
    assert BasicRack.sharp(25).min_teeth_no_undercut() == 12
    # the 17 / 18 / 14 rules at 20° from one model: the limit, the integer, the practical 5/6 limit
    r = BasicRack.sharp(20)
    assert int(r.limit_teeth()) == 17 and r.min_teeth_no_undercut(practical=True) == 14
    assert ISO_53_A.min_teeth_no_undercut() == 18  # the ISO cutter's straight flank ends at 1 module
    assert BasicRack.stub().min_teeth_no_undercut() == 14
    # a shift moves the limit: 12 teeth need x >= 1 - 12 sin^2(20)/2
    assert ISO_53_A.min_shift_no_undercut(12) == pytest.approx(
        ISO_53_A.generating_height - 6 * math.sin(math.radians(20)) ** 2
    )
    assert r.min_shift_no_undercut(12) == pytest.approx(1 - 6 * math.sin(math.radians(20)) ** 2)
    assert InvoluteGear(17, MM).undercut() and not InvoluteGear(18, MM).undercut()


def test_pinion_gear_pairs_consistent_with_rack_formula():
    r = BasicRack.sharp(20)
    # Shigley Example 13-2: 13 teeth mesh with 13 (1:1), 16 with 4x, 18 with a rack
    assert min_pinion_teeth(1, r) == 13
    assert min_pinion_teeth(4, r) == 16
    assert min_pinion_teeth(1e9, r) == r.min_teeth_no_undercut()
    assert int(max_gear_teeth(13, r)) == 16 and int(max_gear_teeth(16, r)) == 101 and int(max_gear_teeth(17, r)) == 1309
    assert max_gear_teeth(18, r) == math.inf
    # the pair's geometric interference check agrees with the formula, tooth count by tooth count
    for z1 in (13, 14, 15, 16, 17):
        zmax = int(max_gear_teeth(z1, r))
        ok = GearPair(InvoluteGear(z1, MM, r, name="p"), InvoluteGear(zmax, MM, r, name="g"), tips="as_cut")
        bad = GearPair(InvoluteGear(z1, MM, r, name="p"), InvoluteGear(zmax + 1, MM, r, name="g"), tips="as_cut")
        assert ok.line_of_action()["start"] >= 0 > bad.line_of_action()["start"]


def _contact_by_intersection(p):
    """Independent: put the gears on the x axis, intersect both tip circles with the line of action."""
    g1, g2 = p.pinion, p.gear
    a = p.working_centre_distance
    rb1, rb2 = g1.base_radius, g2.base_radius
    ra1, ra2 = p.tip_radii()
    # the common internal tangent of the base circles: unit normal n with n.O1 = rb1, n.O2 = -rb2
    O2 = np.array([a, 0.0])
    c = (rb1 + rb2) / a
    n = np.array([c, math.sqrt(1 - c * c)])
    T1 = rb1 * n
    T2 = O2 - rb2 * n
    d = (T2 - T1) / np.linalg.norm(T2 - T1)  # direction of the line, T1 -> T2

    def hits(O, r):
        # points T1 + s d on the circle |X - O| = r
        w = T1 - O
        b = w @ d
        disc = b * b - (w @ w - r * r)
        return np.array([-b - math.sqrt(disc), -b + math.sqrt(disc)])

    s1 = hits(np.zeros(2), ra1)
    s2 = hits(O2, ra2)
    sT2 = (T2 - T1) @ d
    # contact lies between the tangency points, within both tip circles
    lo = max(0.0, s1.min(), s2.min())
    hi = min(sT2, s1.max(), s2.max())
    return (hi - lo) / (2 * math.pi * rb1 / g1.teeth)


@settings(max_examples=60, deadline=None)
@given(
    z1=st.integers(18, 60),
    z2=st.integers(18, 150),
    pa=st.sampled_from([14.5, 20.0, 22.5, 25.0]),
    x1=st.floats(0.0, 0.5),
    x2=st.floats(-0.3, 0.5),
    m=st.sampled_from([1.0, 2.5, 4.0]),
)
def test_contact_ratio_matches_line_of_action(z1, z2, pa, x1, x2, m):
    rack = BasicRack(math.radians(pa), root_radius=0.25)
    try:
        p = GearPair(InvoluteGear(z1, m * MM, rack, x1, name="p"), InvoluteGear(z2, m * MM, rack, x2, name="g"))
    except GearGeometryError:
        return
    if p.line_of_action()["start"] < 0 or p.line_of_action()["end"] > p.line_of_action()["T1T2"]:
        return  # interference: the formula no longer applies
    assert p.contact_ratio == pytest.approx(_contact_by_intersection(p), rel=1e-9)


def test_internal_pair_and_backlash():
    p = spur_pair(20, 80, 2 * MM, internal=True)
    assert p.ratio == pytest.approx(0.25) and p.standard_centre_distance == pytest.approx(60 * MM)
    assert abs(p.backlash) < 1e-15
    q = GearPair(p.pinion, p.gear, 59.8 * MM)
    # an internal pair opens a backlash of about 2 da tan(alpha_w) when brought closer by da
    assert q.backlash == pytest.approx(2 * 0.2 * MM * math.tan(q.working_pressure_angle), rel=2e-2)
    with pytest.raises(InterferenceError, match="jam"):
        GearPair(p.pinion, p.gear, 60.2 * MM)
    assert GearPair(p.pinion, p.gear, p.centre_distance_for_backlash(0.05 * MM)).backlash == pytest.approx(0.05 * MM)
    e = spur_pair(20, 40, 2 * MM)
    a = e.centre_distance_for_backlash(0.1 * MM)
    assert GearPair(e.pinion, e.gear, a).backlash == pytest.approx(0.1 * MM, rel=1e-9)


def test_thickness_at_radius_and_circles():
    g = InvoluteGear(20, 2 * MM)
    assert g.thickness_at(g.pitch_radius) == pytest.approx(math.pi * MM)
    assert g.base_pitch == pytest.approx(2 * math.pi * g.base_radius / 20)
    assert (g.tip_radius, g.root_radius) == pytest.approx((22 * MM, 17.5 * MM))
    # the involute closes to a point where thickness 0
    rp = g.base_radius / math.cos(
        inverse_involute(g.tooth_thickness / (2 * g.pitch_radius) + involute(g.pressure_angle))
    )
    assert g.thickness_at(rp) == pytest.approx(0.0, abs=1e-15)
    d = InvoluteGear.from_diametral_pitch(24, 8)
    assert d.pitch_radius == pytest.approx(1.5 * 0.0254) and d.diametral_pitch == pytest.approx(8)


def test_helical_transverse_normal():
    b = math.radians(30)
    g = InvoluteGear(20, 2 * MM, helix_angle=b, face_width=20 * MM, name="h1")
    assert g.transverse_module == pytest.approx(2 * MM / math.cos(b))
    assert math.tan(g.pressure_angle) == pytest.approx(math.tan(math.radians(20)) / math.cos(b))
    p = GearPair(g, InvoluteGear(40, 2 * MM, helix_angle=-b, face_width=20 * MM, name="h2"))
    assert p.overlap_ratio == pytest.approx(20 * math.sin(b) / (2 * math.pi))
    with pytest.raises(GearGeometryError, match="opposite hands"):
        GearPair(g, InvoluteGear(40, 2 * MM, helix_angle=b))


def test_tables():
    ms = standard_modules()
    assert 3 * MM in ms and nearest_standard_module(2.9 * MM) == pytest.approx(3 * MM)
    assert 3.5 * MM in standard_modules("II")
    assert np.any(np.isclose(standard_diametral_pitches(), 8 / 0.0254))


def test_bad_gears_have_clear_messages():
    with pytest.raises(InterferenceError, match="involute interference"):
        spur_pair(12, 60, MM, rack=BasicRack.sharp(20), tips="as_cut").check()
    with pytest.raises(InterferenceError, match="undercut"):
        spur_pair(10, 30, MM).check()
    with pytest.raises(GearGeometryError, match="pointed"):
        InvoluteGear(10, MM, shift=1.2)
    with pytest.raises(GearGeometryError, match="modules differ"):
        GearPair(InvoluteGear(20, MM), InvoluteGear(30, 2 * MM))
    with pytest.raises(InterferenceError, match="jam"):
        GearPair(InvoluteGear(20, MM), InvoluteGear(30, MM), centre_distance=24 * MM)
