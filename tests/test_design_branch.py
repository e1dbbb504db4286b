"""Design numbers on the branch actually solved (issue 12).

With ``assembly={B: "mirrored"}`` the summary's branch name, limit positions, dead centres and
transmission angles must describe the mirrored branch that the sweep solved, not the sketch's.
Each number is checked against the solved table itself: the exact limits bound the sampled
extremes and lie within one sample step of them (the crank angle of the limit within one crank
step of the sample where the table peaks).
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from kinematica.cli import main
from kinematica.kinematics import solve_sweep
from kinematica.kinematics.design import solved_branches, solved_modes
from kinematica.kinematics.results import NOT_ASSEMBLED
from kinematica.kinematics.summary import summarize
from kinematica.model import catalogue
from kinematica.model.files import load_mechanism

EX = Path(__file__).resolve().parents[1] / "src" / "kinematica" / "examples_data"
STEPS = 721
OTHER = {"open": "crossed", "crossed": "open", "right": "left", "left": "right"}


def _joint(mech, name):
    return next(e for e in mech.joints if e.name == name)


def _wrapd(x):
    """Degrees into (-180, 180]."""
    return (np.asarray(x, dtype=float) + 180.0) % 360.0 - 180.0


def _crank_deg(res):
    return np.degrees(res.inputs[:, 0])


def _within_one_step(sample_deg, exact_deg, step_deg):
    assert abs(_wrapd(sample_deg - exact_deg)) <= step_deg * (1 + 1e-9) + 1e-9, (sample_deg, exact_deg, step_deg)


def _check_extremes(values, lo_exact, hi_exact):
    """Sampled extremes inside the exact range and within one sample step of it."""
    v = values[np.isfinite(values)]
    step = np.max(np.abs(np.diff(v)))
    assert v.min() >= lo_exact - 1e-9 * (1 + abs(lo_exact))
    assert v.max() <= hi_exact + 1e-9 * (1 + abs(hi_exact))
    assert v.min() - lo_exact <= step
    assert hi_exact - v.max() <= step
    return step


# ---------------------------------------------------------------------------------------- four-bar


def _four_bar_geometry(res):
    """Rocker angle O4 -> B (deg) and the side of B from the directed line A -> O4 (+1 open) per sample."""
    mech = res.mechanism
    O4 = np.array(_joint(mech, "O4").at)
    A, _, _ = res.point_at("crank", _joint(mech, "A").at)
    B, _, _ = res.point_at("rocker", _joint(mech, "B").at)
    th4 = np.degrees(np.arctan2(B[:, 1] - O4[1], B[:, 0] - O4[0]))
    u, w = O4 - A, B - A
    side = np.sign(u[:, 0] * w[:, 1] - u[:, 1] * w[:, 0])
    # transmission angle at B, between B -> A and B -> O4
    p, q = A - B, O4 - B
    mu = np.degrees(np.arctan2(np.abs(p[:, 0] * q[:, 1] - p[:, 1] * q[:, 0]), (p * q).sum(axis=1)))
    return th4, side, mu


FOUR_BARS = {
    "catalogue open": lambda: catalogue.four_bar(ground_angle="10 deg", branch="open"),
    "catalogue crossed": lambda: catalogue.four_bar(ground_angle="10 deg", branch="crossed"),
    "four_bar.yaml": lambda: load_mechanism(EX / "four_bar.yaml"),
    "four_bar_crossed.yaml": lambda: load_mechanism(EX / "four_bar_crossed.yaml"),
}


@pytest.mark.parametrize("method", ["auto", "dyads"])
@pytest.mark.parametrize("mode", ["as_sketched", "mirrored"])
@pytest.mark.parametrize("which", list(FOUR_BARS))
def test_four_bar_limits_on_the_solved_branch(which, mode, method):
    mech = FOUR_BARS[which]()
    res = solve_sweep(mech, steps=STEPS, assembly={"B": mode}, method=method)
    assert res.success
    c = summarize(res)["design"]["classic"]
    th4, side, mu = _four_bar_geometry(res)

    # the branch name: the sketch's when as sketched, the other one when mirrored, and the geometry's
    sketch = c["sketch_branch"]
    assert c["branch"] == (sketch if mode == "as_sketched" else OTHER[sketch])
    assert c["assembly_modes"] == {"B": mode}
    geometric = {1.0: "open", -1.0: "crossed"}
    assert set(side.tolist()) == {1.0 if c["branch"] == "open" else -1.0}
    assert geometric[side[0]] == c["branch"]
    assert c["limit_positions"]["branch"] == c["branch"]

    # the rocker's range of the solved table equals the limit positions, to the sampling
    lim = c["limit_positions"]
    r0, r1 = lim["rocker_deg"]
    mid = r0 + _wrapd(r1 - r0) / 2
    rel = _wrapd(th4 - mid)
    lo, hi = sorted((_wrapd(r0 - mid), _wrapd(r1 - mid)))
    _check_extremes(rel, lo, hi)
    assert lim["swing_deg"] == pytest.approx(hi - lo, abs=1e-9)

    # the crank angle of each limit lies within one crank step of the sample where the table peaks
    crank = _crank_deg(res)
    dstep = float(np.max(np.abs(np.diff(crank))))
    for k_ext in (int(np.argmin(rel)), int(np.argmax(rel))):
        i = int(np.argmin(np.abs(_wrapd(np.array([r0, r1]) - th4[k_ext]))))
        _within_one_step(crank[k_ext], lim["crank_deg"][i], dstep)

    # transmission angle extremes from the table itself
    ta = summarize(res)["design"]["transmission_angles"]["B"]
    assert ta["min_deg"] == pytest.approx(np.nanmin(mu), abs=1e-9)
    assert ta["max_deg"] == pytest.approx(np.nanmax(mu), abs=1e-9)


def test_four_bar_modes_give_mirror_branches():
    """Mirrored four_bar.yaml is four_bar_crossed.yaml: the same numbers, the other branch name."""
    a = summarize(solve_sweep(load_mechanism(EX / "four_bar.yaml"), steps=STEPS, assembly={"B": "mirrored"}))
    b = summarize(solve_sweep(load_mechanism(EX / "four_bar_crossed.yaml"), steps=STEPS))
    ca, cb = a["design"]["classic"], b["design"]["classic"]
    assert ca["branch"] == cb["branch"] == "crossed"
    for key in ("crank_deg", "rocker_deg"):
        np.testing.assert_allclose(
            _wrapd(np.subtract(ca["limit_positions"][key], cb["limit_positions"][key])), 0, atol=1e-9
        )
    s = summarize(solve_sweep(load_mechanism(EX / "four_bar.yaml"), steps=STEPS))["design"]["classic"]
    assert s["branch"] == "open"
    # the two branches' limits are mirror images in the ground line, not the same numbers
    ga = s["ground_angle_deg"]
    np.testing.assert_allclose(
        _wrapd(2 * ga - np.array(s["limit_positions"]["rocker_deg"]) - np.array(ca["limit_positions"]["rocker_deg"])),
        0,
        atol=1e-9,
    )
    assert np.all(
        np.abs(_wrapd(np.subtract(s["limit_positions"]["rocker_deg"], ca["limit_positions"]["rocker_deg"]))) > 30
    )


# ------------------------------------------------------------------------------------ slider-crank


def _slider_geometry(res):
    """Slider travel along the guide from O2's foot (m) and the side of B from A along the guide."""
    mech = res.mechanism
    O2 = np.array(_joint(mech, "O2").at)
    u = np.array(_joint(mech, "slide").axis, dtype=float)
    A, _, _ = res.point_at("crank", _joint(mech, "A").at)
    B, _, _ = res.point_at("slider", _joint(mech, "B").at)
    x = (B - O2) @ u
    side = np.sign((B - A) @ u)
    return x, side


SLIDER_CRANKS = {
    "catalogue right": lambda: catalogue.slider_crank(1.0, 3.0, 0.5, branch="right"),
    "catalogue left": lambda: catalogue.slider_crank(1.0, 3.0, -0.4, branch="left"),
    "slider_crank.yaml": lambda: load_mechanism(EX / "slider_crank.yaml"),
}


@pytest.mark.parametrize("method", ["auto", "dyads"])
@pytest.mark.parametrize("mode", ["as_sketched", "mirrored"])
@pytest.mark.parametrize("which", list(SLIDER_CRANKS))
def test_slider_crank_dead_centres_on_the_solved_branch(which, mode, method):
    mech = SLIDER_CRANKS[which]()
    res = solve_sweep(mech, steps=STEPS, assembly={"B": mode}, method=method)
    assert res.success
    c = summarize(res)["design"]["classic"]
    x, side = _slider_geometry(res)

    sketch = c["sketch_branch"]
    assert c["branch"] == (sketch if mode == "as_sketched" else OTHER[sketch])
    assert set(side.tolist()) == {1.0 if c["branch"] == "right" else -1.0}

    lim = c["limit_positions"]
    assert lim["branch"] == c["branch"]
    x_ext, x_fold = lim["slider_x"]
    # sign included: the dead centres lie on the side of O2 the slider runs on
    assert np.sign(x_ext) == np.sign(x_fold) == np.sign(x[0]) == (1 if c["branch"] == "right" else -1)
    assert abs(x_ext) > abs(x_fold)
    lo, hi = sorted((x_ext, x_fold))
    _check_extremes(x, lo, hi)
    assert lim["stroke"] == pytest.approx(np.ptp(x), rel=1e-4)

    crank = _crank_deg(res)
    dstep = float(np.max(np.abs(np.diff(crank))))
    far = int(np.argmax(np.abs(x)))
    near = int(np.argmin(np.abs(x)))
    _within_one_step(crank[far], lim["crank_deg"][0], dstep)
    _within_one_step(crank[near], lim["crank_deg"][1], dstep)


@pytest.mark.parametrize("mode", ["as_sketched", "mirrored"])
def test_newton_gives_the_same_design_numbers(mode):
    mech = load_mechanism(EX / "slider_crank.yaml")
    ref = summarize(solve_sweep(mech, steps=181, assembly={"B": mode}))["design"]["classic"]
    new = summarize(solve_sweep(mech, steps=181, assembly={"B": mode}, method="newton"))["design"]["classic"]
    assert new["branch"] == ref["branch"]
    assert new["limit_positions"] == ref["limit_positions"]


# ------------------------------------------------------------------------------ modes, branches


def test_solved_modes_fill_unknown_samples_from_the_nearest_known():
    res = solve_sweep(load_mechanism(EX / "four_bar.yaml"), steps=37, assembly={"B": "mirrored"})
    modes = np.array(res.modes, copy=True)
    modes[:5] = 0  # as if the first samples had failed
    modes[20] = 0
    from dataclasses import replace

    r2 = replace(res, modes=modes)
    M = solved_modes(r2)
    assert M.shape == (37, 1) and np.all(M == -1)
    sb = solved_branches(r2)
    assert sb["branch"] == "crossed" and sb["modes"] == {"B": "mirrored"}
    assert sb["segments"] == [{"branch": "crossed", "from": 0, "to": 36}]


def test_a_change_of_branch_is_reported_with_both_branches_limits():
    """A result whose mode changes along the sweep names both branches and gives each one's limits."""
    res = solve_sweep(load_mechanism(EX / "four_bar.yaml"), steps=73)
    from dataclasses import replace

    modes = np.array(res.modes, copy=True)
    modes[40:] = -1
    c = summarize(replace(res, modes=modes))["design"]["classic"]
    assert c["branch"] == "mixed"
    assert [s["branch"] for s in c["branch_segments"]] == ["open", "crossed"]
    assert c["branch_segments"][0]["to_index"] == 39 and c["branch_segments"][1]["from_index"] == 40
    assert set(c["limit_positions_by_branch"]) == {"open", "crossed"}
    assert c["assembly_modes"] == {"B": "mixed"}


@pytest.mark.parametrize("mode", ["as_sketched", "mirrored"])
def test_assembly_limits_of_a_double_rocker_are_its_grashof_limits(mode):
    """A triple rocker driven past its limits on either mode: the located assembly limits are the exact ones."""
    mech = load_mechanism(EX / "double_rocker.yaml")
    res = solve_sweep(mech, steps=361, assembly={"B": mode})
    ok = res.status < NOT_ASSEMBLED
    assert ok.any() and not ok.all()
    d = summarize(res)["design"]
    limits = np.ravel(d["classic"]["grashof"]["crank_ranges_deg"])
    assert limits.size == 2
    toggles = [p for p in d["toggle_positions"] if p["kind"] == "assembly limit"]
    assert len(toggles) == int(np.sum(ok[:-1] != ok[1:]))
    for p in toggles:
        assert abs(p["margin"]) < 1e-9
        assert np.min(np.abs(_wrapd(limits - p["crank_deg"]))) < 1e-6


# ------------------------------------------------------------------------------------------- CLI


def _cli_json(capsys, tmp_path, file, *extra):
    code = main(
        [
            "analyze",
            str(file),
            "-o",
            str(tmp_path / "o"),
            "--json",
            "--no-plots",
            "--no-report",
            "--steps",
            str(STEPS),
            *extra,
        ]
    )
    out = capsys.readouterr().out
    return code, json.loads(out)


@pytest.mark.parametrize("mode", ["as_sketched", "mirrored"])
def test_cli_four_bar_reports_the_solved_branch(capsys, tmp_path, mode):
    code, s = _cli_json(capsys, tmp_path, EX / "four_bar.yaml", "--assembly", f"B={mode}")
    assert code == 0
    c = s["design"]["classic"]
    assert c["branch"] == ("open" if mode == "as_sketched" else "crossed")
    assert s["assembly"] == s["assembly_solved"] == c["assembly_modes"] == {"B": mode}
    assert s["passages"] == []
    # the table's rocker angle range (the summary's own body ranges) is the limit positions' range
    lo, hi = s["bodies"]["rocker"]["angle_deg"]
    r = sorted(np.array(c["limit_positions"]["rocker_deg"]) % 360)
    assert (lo % 360) == pytest.approx(r[0], abs=0.5) and (hi % 360) == pytest.approx(r[1], abs=0.5)
    mech = load_mechanism(EX / "four_bar.yaml")
    th4, _, _ = _four_bar_geometry(solve_sweep(mech, steps=STEPS, assembly={"B": mode}))
    assert np.min(th4 % 360) == pytest.approx(r[0], abs=0.5) and np.max(th4 % 360) == pytest.approx(r[1], abs=0.5)


@pytest.mark.parametrize("mode", ["as_sketched", "mirrored"])
def test_cli_slider_crank_reports_dead_centres_with_sign(capsys, tmp_path, mode):
    code, s = _cli_json(capsys, tmp_path, EX / "slider_crank.yaml", "--assembly", f"B={mode}")
    assert code == 0
    c = s["design"]["classic"]
    assert c["branch"] == ("right" if mode == "as_sketched" else "left")
    sign = 1 if mode == "as_sketched" else -1
    # seeds/001 Term Example 2: x_max = sqrt(135) in, x_min = sqrt(7) in, on the slider's side of O2
    x_ext, x_fold = c["limit_positions"]["slider_x"]
    assert x_ext == pytest.approx(sign * math.sqrt(135) * 0.0254, rel=1e-12)
    assert x_fold == pytest.approx(sign * math.sqrt(7) * 0.0254, rel=1e-12)
    xlo, xhi = s["bodies"]["slider"]["x"]
    lo, hi = sorted((x_ext, x_fold))
    step = 2 * math.pi * 0.0508 / (STEPS - 1)  # the crank pin's travel per sample bounds the slider's
    assert lo - 1e-12 <= xlo <= lo + step and hi - step <= xhi <= hi + 1e-12


@pytest.mark.parametrize("mode", ["as_sketched", "mirrored"])
def test_crank_shaper_ram_on_the_solved_side(mode):
    mech = catalogue.crank_shaper()
    res = solve_sweep(mech, steps=STEPS, assembly={"C": mode})
    c = summarize(res)["design"]["classic"]
    assert c["branch"] == ("right" if mode == "as_sketched" else "left")
    B, _, _ = res.point_at("link", _joint(mech, "B").at)
    C, _, _ = res.point_at("ram", _joint(mech, "C").at)
    assert set(np.sign(C[:, 0] - B[:, 0]).tolist()) == {1.0 if mode == "as_sketched" else -1.0}
    lim = c["limit_positions"]
    lo, hi = sorted(lim["ram_x"])
    _check_extremes(C[:, 0], lo, hi)
    assert lim["stroke"] == pytest.approx(np.ptp(C[:, 0]), rel=1e-4)
