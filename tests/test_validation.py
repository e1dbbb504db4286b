"""One validation pass: every stage's problems at once, units as located errors, sane magnitudes."""

from __future__ import annotations

import copy

import pytest

from kinematica.errors import KinematicaError, MechanismFileError, ModelError
from kinematica.model.files import load_mechanism
from kinematica.units import MAX_MAGNITUDE, UnitError, check_unit, parse_quantity, to_si

FOUR_BAR = """name: t
units: {length: in, angle: deg}
bodies: {crank: null, coupler: null, rocker: null}
joints:
  O2: {type: revolute, links: [ground, crank], at: [0.0, 0.0]}
  O4: {type: revolute, links: [ground, rocker], at: [11.0, 2.0]}
  A: {type: revolute, links: [crank, coupler], at: [2.598, 1.5]}
  B: {type: revolute, links: [coupler, rocker], at: [7.322, 7.956]}
drivers:
  crank: {type: angle, joint: O2, motion: {type: constant_speed, speed: 1 rad/s}}
"""


def _load(tmp_path, text):
    p = tmp_path / "m.yaml"
    p.write_text(text)
    return p, load_mechanism(p)


def _error(tmp_path, text):
    p = tmp_path / "m.yaml"
    p.write_text(text)
    with pytest.raises(MechanismFileError) as e:
        load_mechanism(p)
    return str(e.value).replace(str(p), "m.yaml")


def test_the_base_file_loads(tmp_path):
    _, mech = _load(tmp_path, FOUR_BAR)
    assert mech.n_bodies == 3
    assert mech.joints[1].at == pytest.approx((11 * 0.0254, 2 * 0.0254))


# --------------------------------------------------------------------------- units
@pytest.mark.parametrize(
    ("text", "kind", "fragment"),
    [
        ("", "length", "empty string"),
        ("1e999", "length", "finite"),
        ("1e999 m", "length", "finite"),
        ("/etc/passwd", "length", "cannot read '/etc/passwd'"),
        ("3 furlongs/kg", "length", "expected a length"),
        ("5 kg", "length", "expected a length"),
        ("9**9**9 m", "length", "powers must not be chained"),
        ("2 m**99999", "length", "small literal exponent"),
        ("1e308 m", "length", "beyond the sane magnitude"),
        ("1e308 rpm", "angular_velocity", "beyond the sane magnitude"),
        ("nan", "mass", "finite"),
        ("3 in; rm -rf /", "length", "contains ';'"),
        ("x" * 500, "length", "too long"),
    ],
)
def test_quantity_text_errors_are_unit_errors(text, kind, fragment):
    with pytest.raises(UnitError) as e:
        parse_quantity(text, kind)
    assert fragment in str(e.value)
    assert isinstance(e.value, KinematicaError) and isinstance(e.value, ValueError)


@pytest.mark.parametrize("value", [float("nan"), float("inf"), -float("inf"), 10**400, 1e300])
def test_numbers_that_are_not_finite_or_not_sane_are_refused(value):
    with pytest.raises(UnitError):
        parse_quantity(value, "length")


@pytest.mark.parametrize("unit", ["", "furlong/kg", "/etc", "1e999", "m**9**9", "m/", "kg"])
def test_bad_units_are_unit_errors(unit):
    with pytest.raises(UnitError):
        check_unit(unit, "length")
    if unit:  # an empty unit is SI in to_si
        with pytest.raises(UnitError):
            to_si(1.0, "length", unit)


def test_good_quantities_still_read():
    assert parse_quantity("3 in", "length") == pytest.approx(0.0762)
    assert parse_quantity("1500 rpm", "angular_velocity") == pytest.approx(1500 * 2 * 3.141592653589793 / 60)
    assert parse_quantity("7.8e-6 kg*m^2", "inertia") == pytest.approx(7.8e-6)
    assert parse_quantity("9.81 m/s**2", "acceleration") == pytest.approx(9.81)
    assert parse_quantity(2, "length", "mm") == pytest.approx(0.002)
    assert parse_quantity(MAX_MAGNITUDE["length"], "length") == MAX_MAGNITUDE["length"]
    assert parse_quantity(1e20, "length", bounded=False) == 1e20


@pytest.mark.parametrize("unit", ["furlongs_per_fortnight", "", "1e999", "/etc/passwd", "kg"])
def test_units_section_mistakes_are_located(tmp_path, unit):
    msg = _error(tmp_path, FOUR_BAR.replace("{length: in, angle: deg}", f"{{length: '{unit}', angle: deg}}"))
    assert "m.yaml:2: units.length:" in msg


# --------------------------------------------------------------------------- every stage at once
def test_an_unknown_link_does_not_hide_a_unit_error(tmp_path):
    text = FOUR_BAR.replace("links: [ground, rocker], at: [11.0, 2.0]", "links: [ground, rockr], at: [11.0, '2 kg']")
    text = text.replace("crank: null", "crank: {mass: 3 furlong}")
    msg = _error(tmp_path, text)
    assert "3 problems" in msg
    assert "m.yaml:6: joints.O4.links: names the link 'rockr'" in msg and "(did you mean 'rocker'?)" in msg
    assert "m.yaml:6: joints.O4.at.1: expected a length (e.g. in m), got '2 kg'" in msg
    assert "m.yaml:3: bodies.crank.mass: expected a mass" in msg
    assert "nan" not in msg


def test_a_schema_error_does_not_hide_unit_errors_and_references(tmp_path):
    text = FOUR_BAR.replace("at: [11.0, 2.0]}", "at: [11.0, '2 kg'], extra: 1}")
    text = text.replace("links: [crank, coupler]", "lnks: [crank, coupler]")
    text = text.replace("speed: 1 rad/s", "speed: 1 kg")
    msg = _error(tmp_path, text)
    assert "m.yaml:6: joints.O4.extra: unknown field 'extra'" in msg
    assert "m.yaml:7: joints.A.lnks: unknown field 'lnks' (did you mean 'links'?)" in msg
    assert "m.yaml:6: joints.O4.at.1: expected a length" in msg
    assert (
        "m.yaml:10: drivers.crank.motion.speed: expected a angular velocity" in msg
        or "m.yaml:10: drivers.crank.motion.speed: expected an angular velocity" in msg
    )
    # nothing reported as a consequence of the joint A taken out for the schema error
    assert "'A'" not in msg.replace("joints.A.", "")


def test_a_schema_error_in_a_list_still_reports_the_schema_error(tmp_path):
    text = FOUR_BAR.replace("at: [0.0, 0.0]", "at: [0.0, 0.0, 0.0]")
    msg = _error(tmp_path, text)
    assert "joints.O2.at" in msg


# --------------------------------------------------------------------------- ranges and geometry
def test_zero_length_link_is_refused(tmp_path):
    msg = _error(tmp_path, FOUR_BAR.replace("at: [7.322, 7.956]", "at: [2.598, 1.5]"))
    assert "m.yaml:3: bodies.coupler: is a zero-length link: its joints A, B are at the same point" in msg


def test_a_slider_block_with_coincident_joints_is_not_a_zero_length_link(tmp_path):
    text = """name: s
bodies: {crank: null, rod: null, slider: null}
joints:
  O: {type: revolute, links: [ground, crank], at: [0, 0]}
  A: {type: revolute, links: [crank, rod], at: [1, 0]}
  B: {type: revolute, links: [rod, slider], at: [4, 0]}
  P: {type: prismatic, links: [ground, slider], at: [4, 0], axis: 0}
drivers:
  d: {type: angle, joint: O, motion: {type: constant_speed, speed: 1}}
"""
    _, mech = _load(tmp_path, text)
    assert mech.n_bodies == 3


def test_negative_cylinder_radius_is_refused(tmp_path):
    text = FOUR_BAR.replace(
        "crank: null", "crank: {shape: {shape: cylinder, centre: [1, 0.5], radius: -0.1, length: 1, density: 7800}}"
    )
    msg = _error(tmp_path, text)
    assert "bodies.crank.shape.radius: cylinder: must be positive, got -0.00254" in msg  # -0.1 in


@pytest.mark.parametrize("coordinate", ["1e308", "1e12", "-1e10 m"])
def test_huge_coordinates_are_refused_before_mobility(tmp_path, coordinate):
    msg = _error(tmp_path, FOUR_BAR.replace("at: [11.0, 2.0]", f"at: ['{coordinate}', 2.0]"))
    assert "m.yaml:6: joints.O4.at.0:" in msg and "beyond the sane magnitude of a length" in msg
    assert "degrees of freedom" not in msg


def test_huge_mass_and_speed_are_refused(tmp_path):
    text = FOUR_BAR.replace("crank: null", "crank: {mass: 1e300}").replace("speed: 1 rad/s", "speed: 1e300 rpm")
    msg = _error(tmp_path, text)
    assert "bodies.crank.mass:" in msg and "drivers.crank.motion.speed:" in msg
    assert msg.count("beyond the sane magnitude") == 2


def test_errors_stay_model_errors():
    assert issubclass(MechanismFileError, ModelError)
    assert copy.copy(UnitError("x")).args == ("x",)
