"""Mobility by Gruebler's count and by the rank of the constraint Jacobian."""

from __future__ import annotations

import pytest

from kinematica import MobilityError, compile_mechanism, solve_sweep
from kinematica.kinematics import mobility
from kinematica.model import spec_from_data
from kinematica.model.catalogue import CATALOGUE


@pytest.mark.parametrize("name", sorted(CATALOGUE))
def test_catalogue_mechanisms_have_one_degree_of_freedom(name):
    mob = mobility(CATALOGUE[name]())
    assert mob.gruebler == 1 and mob.numerical == 1 and mob.redundant == 0


def _linkage(joints, drivers=None):
    bodies = sorted({l for j in joints.values() for l in j["links"]} - {"ground"})
    return compile_mechanism(
        spec_from_data({"name": "t", "bodies": {b: None for b in bodies}, "joints": joints, "drivers": drivers or {}})
    )


def R(a, b, x, y):
    return {"type": "revolute", "links": [a, b], "at": [x, y]}


def test_double_parallelogram_is_redundant():
    """Gruebler says 0 (a structure); the special geometry moves with 1 degree of freedom."""
    m = _linkage(
        {
            "O2": R("ground", "l2", 0, 0),
            "O4": R("ground", "l4", 2, 0),
            "O6": R("ground", "l6", 1, 0),
            "A": R("l2", "c", 0, 1),
            "B": R("c", "l4", 2, 1),
            "C": R("c", "l6", 1, 1),
        }
    )
    mob = mobility(m)
    assert mob.gruebler == 0 and mob.numerical == 1 and mob.redundant == 1
    assert "redundant" in mob.explanation


def test_compound_pin_counts_m_minus_one_joints():
    m = CATALOGUE["jansen_leg"]()
    mob = mobility(m)
    assert mob.n_links == 8 and mob.full_joints == 10 and mob.gruebler == 1


def test_drivers_must_match_the_mobility():
    five_bar = {
        "O2": R("ground", "a", 0, 0),
        "O5": R("ground", "d", 3, 0),
        "A": R("a", "b", 0, 1),
        "B": R("b", "c", 1.5, 2),
        "C": R("c", "d", 3, 1),
    }
    drv = {"in": {"type": "angle", "joint": "O2", "motion": {"type": "constant_speed", "speed": 1}}}
    m = _linkage(five_bar, drv)
    assert mobility(m).numerical == 2
    with pytest.raises(MobilityError, match=r"2 degrees of freedom \(Gruebler count 2\) but 1 driver is given"):
        solve_sweep(m)
    m0 = _linkage({k: v for k, v in five_bar.items()})
    with pytest.raises(MobilityError, match="0 drivers are given"):
        solve_sweep(m0, [0.0])
