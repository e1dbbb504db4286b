"""Mechanism files: units, round trips, the schema, and located errors."""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest

from kinematica import MechanismFileError, compile_mechanism, load_mechanism, save_mechanism
from kinematica.model import MechanismSpec, dumps_mechanism, spec_from_data
from kinematica.model.catalogue import CATALOGUE
from kinematica.units import UnitError, parse_quantity

EX = Path(__file__).resolve().parents[1] / "examples"


def test_units_are_read_into_si():
    assert parse_quantity("3 in", "length") == pytest.approx(0.0762, rel=1e-15)
    assert parse_quantity("10.3 deg", "angle") == pytest.approx(math.radians(10.3), rel=1e-15)
    assert parse_quantity("1500 rpm", "angular_velocity") == pytest.approx(1500 * 2 * math.pi / 60, rel=1e-15)
    assert parse_quantity(2, "length", "mm") == pytest.approx(0.002)
    assert parse_quantity("2", "length", "mm") == pytest.approx(0.002)
    with pytest.raises(UnitError, match="expected a length"):
        parse_quantity("3 kg", "length")
    with pytest.raises(UnitError, match="cannot read"):
        parse_quantity("three inches", "length")


@pytest.mark.parametrize("name", sorted(CATALOGUE))
@pytest.mark.parametrize("fmt", ["yaml", "json"])
def test_round_trip(tmp_path, name, fmt):
    mech = CATALOGUE[name]()
    path = tmp_path / f"m.{fmt}"
    save_mechanism(mech, path)
    again = load_mechanism(path)
    assert again == mech
    assert again.spec == mech.spec
    save_mechanism(again, tmp_path / f"n.{fmt}")
    assert (tmp_path / f"n.{fmt}").read_text() == path.read_text()


def test_example_files_match_the_builders():
    import importlib.util

    spec = importlib.util.spec_from_file_location("make_examples", EX / "make_examples.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    for name in mod.EXAMPLES:
        assert load_mechanism(EX / name) == mod.build(name), name


def test_schema_describes_the_format():
    schema = MechanismSpec.model_json_schema()
    assert set(schema["required"]) == {"name", "bodies", "joints"}
    text = json.dumps(schema)
    for kind in ("revolute", "prismatic", "pin_in_slot", "gear", "cam", "constant_speed", "table"):
        assert kind in text


def _write(tmp_path, text, name="m.yaml"):
    p = tmp_path / name
    p.write_text(text)
    return p


GOOD = """\
name: test
units: {length: mm, angle: deg}
bodies: {crank: null, coupler: null, rocker: null}
joints:
  O2: {type: revolute, links: [ground, crank], at: [0, 0]}
  O4: {type: revolute, links: [ground, rocker], at: [300, 0]}
  A: {type: revolute, links: [crank, coupler], at: [100, 0]}
  B: {type: revolute, links: [coupler, rocker], at: [300, 250]}
drivers:
  input: {type: angle, joint: O2, motion: {type: constant_speed, speed: 60 rpm}}
"""


def test_a_good_file_with_units(tmp_path):
    mech = load_mechanism(_write(tmp_path, GOOD))
    assert mech.point("A").at == pytest.approx((0.1, 0.0))
    assert mech.drivers[0].motion.speed == pytest.approx(2 * math.pi)


def test_yaml_syntax_error_names_the_line(tmp_path):
    p = _write(tmp_path, GOOD.replace("  A: {type: revolute", "  A: {type: revolute: x"))
    with pytest.raises(MechanismFileError) as e:
        load_mechanism(p)
    msg = str(e.value)
    assert f"{p}:7:" in msg and "does not parse" in msg


def test_duplicate_keys_are_an_error(tmp_path):
    p = _write(tmp_path, GOOD.replace("  B: {type", "  A: {type"))
    with pytest.raises(MechanismFileError, match="twice"):
        load_mechanism(p)


def test_every_problem_is_reported_at_once_with_lines(tmp_path):
    text = (
        GOOD.replace("at: [300, 0]}", "at: [300 kg, 0]}")  # wrong dimension, line 6
        .replace("links: [coupler, rocker]", "links: [coupler, rockr]")  # unknown link, line 8
        .replace("speed: 60 rpm", "sped: 60 rpm")
    )  # unknown field, line 10
    p = _write(tmp_path, text)
    with pytest.raises(MechanismFileError) as e:
        load_mechanism(p)
    probs = e.value.problems
    assert any(pr.line == 10 and "unknown field 'sped'" in pr.message and "speed" in pr.message for pr in probs)
    assert any(pr.line == 10 and "speed" in pr.message and "required" in pr.message for pr in probs)
    # structural problems are reported first; fix them and the semantic ones appear, located too
    p = _write(tmp_path, text.replace("sped:", "speed:"))
    with pytest.raises(MechanismFileError) as e:
        load_mechanism(p)
    msg = str(e.value)
    assert "2 problems" in msg
    assert f"{p}:6: joints.O4.at.0: expected a length" in msg
    assert f"{p}:8: joints.B.links: names the link 'rockr'" in msg


def test_model_errors_from_the_api_name_the_field():
    data = {
        "name": "x",
        "bodies": {"crank": None, "float": None},
        "joints": {"O": {"type": "revolute", "links": ["ground", "crank"], "at": [0, 0]}},
    }
    with pytest.raises(Exception) as e:
        compile_mechanism(spec_from_data(data))
    assert "bodies.float: is not connected by any joint" in str(e.value)


def test_empty_and_missing_files(tmp_path):
    with pytest.raises(MechanismFileError, match="empty"):
        load_mechanism(_write(tmp_path, ""))
    with pytest.raises(MechanismFileError, match="no such file"):
        load_mechanism(tmp_path / "nope.yaml")
    with pytest.raises(MechanismFileError, match="mapping"):
        load_mechanism(_write(tmp_path, "- a\n- b\n"))


def test_save_is_atomic(tmp_path, monkeypatch):
    mech = CATALOGUE["four_bar"]()
    path = tmp_path / "m.yaml"
    save_mechanism(mech, path)
    before = path.read_text()
    import kinematica.model.files as F

    def boom(*a, **k):
        raise RuntimeError("disk full")

    monkeypatch.setattr(F.os, "replace", boom)
    with pytest.raises(RuntimeError):
        save_mechanism(CATALOGUE["slider_crank"](), path)
    assert path.read_text() == before
    assert [p.name for p in tmp_path.iterdir()] == ["m.yaml"]


def test_dumped_text_reloads(tmp_path):
    text = dumps_mechanism(CATALOGUE["jansen_leg"]())
    assert load_mechanism(_write(tmp_path, text)) == CATALOGUE["jansen_leg"]()
