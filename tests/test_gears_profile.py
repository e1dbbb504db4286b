"""Generated tooth profiles: the rack's envelope is the ideal involute; base pitch; exports."""

import math

import numpy as np
import pytest
from scipy.optimize import brentq

from kinematica.gears import BasicRack, InvoluteGear, spur_pair
from kinematica.gears.profile import flank_point, generate_flank, plot_mesh, tooth_outline, write_dxf, write_svg

MM = 1e-3


def _ideal_involute(gear, n=2000):
    """The ideal flank from the base circle, by its parametric form x = rb(cos t + t sin t) ..."""
    rb = gear.base_radius
    t = np.linspace(0, math.sqrt((gear.tip_radius / rb) ** 2 - 1), n)
    # half tooth angle at the base circle: s/(2r) + inv(alpha)
    psi_b = gear.tooth_thickness / (2 * gear.pitch_radius) + math.tan(gear.pressure_angle) - gear.pressure_angle
    x, y = rb * (np.cos(t) + t * np.sin(t)), rb * (np.sin(t) - t * np.cos(t))
    c, s = math.cos(psi_b), math.sin(psi_b)
    # turned so that the flank on the +y side closes toward the tooth centreline (+x) as r grows
    return np.stack((c * x + s * y, s * x - c * y), axis=-1)


@pytest.mark.parametrize(
    "z, x, pa", [(20, 0.0, 20), (12, 0.6, 20), (40, -0.3, 20), (24, 0.2, 25), (30, 0.0, 14.5), (60, 0.5, 20)]
)
def test_generated_flank_is_the_ideal_involute(z, x, pa):
    g = InvoluteGear(z, 3 * MM, BasicRack(math.radians(pa), root_radius=0.3 if pa < 25 else 0.25), x)
    fl = generate_flank(g, n_involute=200)
    p = fl.involute
    r, th = np.hypot(p[:, 0], p[:, 1]), np.arctan2(p[:, 1], p[:, 0])
    # involutes of one base circle are parallel: the normal distance is rb * (angle difference)
    t = np.sqrt(np.maximum((r / g.base_radius) ** 2 - 1, 0))
    ideal_th = (g.tooth_thickness / (2 * g.pitch_radius) + math.tan(g.pressure_angle) - g.pressure_angle) - (
        t - np.arctan(t)
    )
    assert np.max(g.base_radius * np.abs(th - ideal_th)) <= 1e-9 * g.module
    # and against the parametric curve: every point lies on it (nearest point by dense sampling + refinement)
    ref = _ideal_involute(g)
    rr = np.hypot(ref[:, 0], ref[:, 1])
    ref_th = np.interp(r, rr, np.arctan2(ref[:, 1], ref[:, 0]))
    assert np.max(np.abs(th - ref_th)) < 1e-5  # interpolation of the sampled curve
    assert r.max() == pytest.approx(g.tip_radius)
    # the fillet reaches the root circle and joins the involute (not undercut)
    rf = np.hypot(*fl.fillet.T)
    assert rf.min() == pytest.approx(g.root_radius, abs=1e-12)
    if not fl.undercut:
        assert np.allclose(fl.fillet[-1], fl.involute[0], atol=1e-12)


def test_base_pitch_is_the_spacing_along_the_line_of_action():
    g = InvoluteGear(25, 2 * MM)
    fl = generate_flank(g)
    rb = g.base_radius
    n = np.array([math.cos(0.3), math.sin(0.3)])  # a line tangent to the base circle: n.X = rb

    def crossing(k):
        rot = 2 * math.pi * k / g.teeth
        c, s = math.cos(rot), math.sin(rot)

        def f(u):
            p = flank_point(g, u)[0]
            return n @ np.array([c * p[0] - s * p[1], s * p[0] + c * p[1]]) - rb

        us = np.linspace(fl.u_involute.min(), fl.u_involute.max(), 401)  # the generated involute only
        vals = np.array([f(u) for u in us])
        # the flank points that lie on the line, within the tooth between base and tip
        roots = []
        for a, b, fa, fb in zip(us[:-1], us[1:], vals[:-1], vals[1:]):
            if fa * fb < 0:
                u = brentq(f, a, b, xtol=1e-16)
                p = flank_point(g, u)[0]
                roots.append(np.array([c * p[0] - s * p[1], s * p[0] + c * p[1]]))
        return roots

    pts = [p for k in range(-3, 4) for p in crossing(k)]
    d = np.array([-n[1], n[0]])
    # on the ray where the roll length is the distance from the tangency point (the line also meets the
    # same-hand involutes once more on the other ray, near the base circle, where they curl back)
    s = np.sort([p @ d for p in pts if p @ d > 0])
    gaps = np.diff(s)
    assert len(s) >= 2
    assert np.allclose(gaps, g.base_pitch, rtol=0, atol=1e-12)


def test_outline_exports_and_picture(tmp_path):
    g = InvoluteGear(18, 2 * MM, name="p")
    o = tooth_outline(g)
    r = np.hypot(o[:, 0], o[:, 1])
    assert r.max() == pytest.approx(g.tip_radius) and r.min() == pytest.approx(g.root_radius)
    ring = InvoluteGear(60, 2 * MM, internal=True, name="r")
    ro = np.hypot(*tooth_outline(ring).T)
    assert ro.min() == pytest.approx(ring.tip_radius) and ro.max() == pytest.approx(ring.root_radius)
    write_svg(tmp_path / "g.svg", [o], circles=[((0, 0), g.pitch_radius)])
    assert "<polygon" in (tmp_path / "g.svg").read_text()
    write_dxf(tmp_path / "g.dxf", [o], circles=[((0, 0), g.pitch_radius)])
    import ezdxf

    doc = ezdxf.readfile(tmp_path / "g.dxf")
    polys = doc.modelspace().query("LWPOLYLINE")
    assert len(polys) == 1 and len(polys[0]) == len(o)
    plot_mesh(spur_pair(12, 24, 3 * MM, shifts=(0.6, 0.36)), tmp_path / "m.png")
    plot_mesh(spur_pair(18, 72, 3 * MM, internal=True), tmp_path / "i.png")
    assert (tmp_path / "m.png").stat().st_size > 1000
