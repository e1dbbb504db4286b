"""URDF input is checked strictly: XML errors with their position, missing links, loops, values."""

from __future__ import annotations

import re
import time
from pathlib import Path

import pytest

from kinematica.errors import KinematicaError, MechanismFileError
from kinematica.spatial.urdf import check_urdf_structure, load_urdf

HORN = Path(__file__).resolve().parents[1] / "src" / "kinematica" / "examples_data" / "arms" / "horn_chain.urdf"


def _write(tmp_path, text, name="robot.urdf"):
    p = tmp_path / name
    p.write_text(text)
    return p


def _problems(path):
    with pytest.raises(MechanismFileError) as e:
        load_urdf(path)
    assert isinstance(e.value, KinematicaError)
    return str(e.value)


def test_the_sample_still_loads():
    chain = load_urdf(HORN)
    assert chain.n == 3
    assert list(chain.joint_names) == ["waist", "shoulder", "elbow"]


def test_truncated_xml_names_the_position(tmp_path):
    text = HORN.read_text()
    cut = text[: len(text) * 2 // 3]
    msg = _problems(_write(tmp_path, cut))
    assert "not well-formed XML" in msg
    m = re.search(r"line (\d+), column (\d+)", msg)
    assert m is not None and int(m.group(1)) >= cut.count("\n")


def test_malformed_tag_names_its_line(tmp_path):
    text = HORN.read_text().replace('<link name="tool"/>', '<link name="tool">', 1)
    msg = _problems(_write(tmp_path, text))
    assert "not well-formed XML" in msg and re.search(r"robot\.urdf:\d+:", msg)


def test_missing_parent_link_names_the_joint(tmp_path):
    text = HORN.read_text().replace('<parent link="column"/>', '<parent link="colum"/>', 1)
    msg = _problems(_write(tmp_path, text))
    assert "joint.shoulder.parent: the parent link 'colum' does not exist (did you mean 'column'?)" in msg


def test_missing_child_and_missing_parent_element_are_both_reported(tmp_path):
    text = HORN.read_text().replace('<child link="column"/>', '<child link="nowhere"/>', 1)
    text = text.replace('<parent link="column"/>', "", 1)
    msg = _problems(_write(tmp_path, text))
    assert "2 problems" in msg
    assert "joint.waist.child: the child link 'nowhere' does not exist" in msg
    assert "joint.shoulder.parent: the joint has no <parent link=...>" in msg


def test_a_closed_loop_is_refused_quickly(tmp_path):
    # a link with two parents ...
    extra = (
        '  <joint name="loop" type="revolute"><parent link="forearm"/><child link="column"/>'
        '<axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>\n</robot>'
    )
    text = HORN.read_text().replace("</robot>", extra)
    t0 = time.perf_counter()
    msg = _problems(_write(tmp_path, text))
    assert time.perf_counter() - t0 < 5
    assert "joint.loop.child: the link 'column' already has the parent joint 'waist'" in msg


def test_a_cycle_without_a_root_is_refused(tmp_path):
    text = """<robot name="r">
  <link name="a"/><link name="b"/>
  <joint name="ab" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/></joint>
  <joint name="ba" type="revolute"><parent link="b"/><child link="a"/><axis xyz="0 0 1"/></joint>
</robot>"""
    t0 = time.perf_counter()
    with pytest.raises(MechanismFileError, match="closed loop through the links"):
        check_urdf_structure(_write(tmp_path, text))
    assert time.perf_counter() - t0 < 5


def test_duplicate_names_and_self_joints(tmp_path):
    text = """<robot name="r">
  <link name="a"/><link name="a"/><link name="b"/>
  <joint name="j" type="revolute"><parent link="a"/><child link="a"/></joint>
  <joint name="j" type="revolute"><parent link="a"/><child link="b"/></joint>
</robot>"""
    with pytest.raises(MechanismFileError) as e:
        check_urdf_structure(_write(tmp_path, text))
    msg = str(e.value)
    assert "a second link named 'a' (the first is on line 2)" in msg
    assert "a second joint named 'j'" in msg and "connects the link 'a' to itself" in msg


def test_entities_are_refused(tmp_path):
    text = """<?xml version="1.0"?>
<!DOCTYPE lolz [<!ENTITY lol "lol"><!ENTITY lol2 "&lol;&lol;&lol;&lol;">]>
<robot name="&lol2;"><link name="a"/></robot>"""
    with pytest.raises(MechanismFileError, match="DTDs and entities are not allowed"):
        check_urdf_structure(_write(tmp_path, text))


def test_wrong_root_and_empty_file(tmp_path):
    with pytest.raises(MechanismFileError, match="expected <robot>"):
        check_urdf_structure(_write(tmp_path, "<sdf/>"))
    with pytest.raises(MechanismFileError, match="not well-formed"):
        check_urdf_structure(_write(tmp_path, ""))
    with pytest.raises(MechanismFileError, match="no such file"):
        load_urdf(tmp_path / "absent.urdf")


@pytest.mark.parametrize("value", ["1e308", "nan", "inf"])
def test_huge_or_non_finite_origins_are_refused(tmp_path, value):
    text = HORN.read_text().replace('<origin xyz="0 0 0.5"', f'<origin xyz="0 0 {value}"', 1)
    msg = _problems(_write(tmp_path, text))
    assert "joint.shoulder.origin: the origin must be finite" in msg


def test_negative_mass_is_refused(tmp_path):
    text = HORN.read_text().replace('<mass value="10"/>', '<mass value="-10"/>', 1)
    msg = _problems(_write(tmp_path, text))
    assert "link.column.mass: the mass must be finite and not negative, got -10" in msg
