"""Disk-cam synthesis checked against independent computations from the generated profile points."""

import math

import numpy as np
import pytest

from kinematica.cams import CamError, Follower, SegmentDef, UndercutError, cam_profile, motion_program, size_base_circle
from kinematica.cams.export import export_angles, write_csv, write_dxf, write_svg

D = math.radians


def _lin():
    return motion_program(
        [
            SegmentDef("cycloidal", D(100), 0.02, "rise"),
            SegmentDef("dwell", D(80), name="top"),
            SegmentDef("polynomial_345", D(110), -0.02, "fall"),
            SegmentDef("dwell", D(70), name="low"),
        ]
    )


def _ang(swing=15):
    return motion_program(
        [
            SegmentDef("cycloidal", D(120), D(swing), "rise"),
            SegmentDef("dwell", D(60), name="top"),
            SegmentDef("polynomial_4567", D(120), -D(swing), "fall"),
            SegmentDef("dwell", D(60), name="low"),
        ],
        kind="angle",
    )


FOLLOWERS = {
    "knife_edge": (_lin, Follower("knife_edge", 0.06, offset=0.01)),
    "roller": (_lin, Follower("roller", 0.05, 0.012, offset=-0.008)),
    "roller_cw": (_lin, Follower("roller", 0.05, 0.012, offset=0.008, rotation="cw")),
    "flat_face": (_lin, Follower("flat_face", 0.05, offset=0.004)),
    "oscillating_roller": (_ang, Follower("oscillating_roller", 0.04, 0.01, pivot_distance=0.1, arm_length=0.08)),
    "oscillating_flat_face": (
        lambda: _ang(10),
        Follower("oscillating_flat_face", 0.06, pivot_distance=0.15, face_offset=-0.03),
    ),
}


def _ground_follower(prog, f, th):
    """The follower placed independently from the program: reference point (points) or face line (flat)."""
    s = prog.evaluate(th, 0)[0]
    if f.type in ("knife_edge", "roller"):
        d = math.sqrt((f.base_radius + f.roller_radius) ** 2 - f.offset**2)
        return np.stack((np.full_like(s, f.offset), d + s), -1), np.array([0.0, 1.0])
    if f.type == "oscillating_roller":
        Dp, L, Rp = f.pivot_distance, f.arm_length, f.base_radius + f.roller_radius
        g0 = math.acos((Rp**2 - Dp**2 - L**2) / (2 * Dp * L))
        g = g0 - s
        return np.array([Dp, 0.0]) + L * np.stack((np.cos(g), np.sin(g)), -1), None
    if f.type == "flat_face":
        return f.base_radius + s, np.full_like(s, math.pi / 2)  # support h, normal angle (ground)
    a0 = math.acos((f.base_radius - f.face_offset) / f.pivot_distance)
    a = a0 - s
    return f.pivot_distance * np.cos(a) + f.face_offset, a


def _rot(a, v):
    c, s = np.cos(a), np.sin(a)
    return np.stack((c * v[..., 0] - s * v[..., 1], s * v[..., 0] + c * v[..., 1]), -1)


@pytest.mark.parametrize("key", sorted(FOLLOWERS))
def test_curvature_and_pressure_angle_from_the_surface_points(key):
    mk, f = FOLLOWERS[key]
    prog = mk()
    th = np.linspace(0.01, 2 * np.pi - 0.01, 97)
    h = 1e-4
    starts = np.array([sg.start for sg in prog.segments] + [2 * np.pi])
    th = th[np.min(np.abs(th[:, None] - starts[None, :]), axis=1) > 5 * h]  # the stencil must not straddle a junction
    prof = cam_profile(prog, f, theta=th)
    pts = [cam_profile(prog, f, theta=th + k * h, check=False).surface for k in (-2, -1, 0, 1, 2)]
    d1 = (pts[0] - 8 * pts[1] + 8 * pts[3] - pts[4]) / (12 * h)
    d2 = (-pts[0] + 16 * pts[1] - 30 * pts[2] + 16 * pts[3] - pts[4]) / (12 * h * h)
    cross = d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0]
    speed = np.hypot(d1[:, 0], d1[:, 1])
    rho_fd = -f.sigma * speed**3 / cross  # the surface runs clockwise in the cam frame for a ccw cam
    big = np.abs(rho_fd) < 50 * f.base_radius  # leave out nearly straight parts (rho -> infinity)
    np.testing.assert_allclose(prof.radius_of_curvature[big], rho_fd[big], rtol=2e-5)
    assert np.all(np.abs(prof.radius_of_curvature[~big]) > 20 * f.base_radius)
    # pressure angle: the surface normal (from the points) against the follower point's velocity
    nrm_cam = f.sigma * np.stack((-d1[:, 1], d1[:, 0]), -1) / speed[:, None]
    nrm = _rot(f.sigma * th, nrm_cam)
    if f.type in ("knife_edge", "roller", "oscillating_roller"):
        gp = _ground_follower(prog, f, th + h)[0]
        gm = _ground_follower(prog, f, th - h)[0]
        vel = gp - gm
    else:
        contact = _rot(f.sigma * th, prof.surface)
        if f.type == "flat_face":
            vel = np.broadcast_to([0.0, 1.0], contact.shape)
        else:
            r = contact - np.array([f.pivot_distance, 0.0])
            vel = np.stack((-r[:, 1], r[:, 0]), -1)
    ang = np.arctan2(vel[:, 0] * nrm[:, 1] - vel[:, 1] * nrm[:, 0], np.sum(vel * nrm, -1))
    ang = np.where(ang > np.pi / 2, ang - np.pi, np.where(ang <= -np.pi / 2, ang + np.pi, ang))
    moving = np.hypot(vel[:, 0], vel[:, 1]) > 1e-9 if f.type != "flat_face" else np.ones(len(th), bool)
    np.testing.assert_allclose(np.abs(prof.pressure_angle[moving]), np.abs(ang[moving]), atol=1e-6)
    assert prof.max_pressure_angle[0] == pytest.approx(np.max(np.abs(prof.pressure_angle)))


def test_translating_roller_pressure_angle_matches_the_textbook_formula():
    prog = _lin()
    f = Follower("roller", 0.05, 0.012, offset=0.0)
    th = np.linspace(0, 2 * np.pi, 361)
    prof = cam_profile(prog, f, theta=th)
    s, v = prog.evaluate(th, 1)
    np.testing.assert_allclose(prof.pressure_angle, np.arctan(v / (0.062 + s)), atol=1e-12)
    ff = cam_profile(prog, Follower("flat_face", 0.05), theta=th)
    np.testing.assert_allclose(ff.radius_of_curvature, 0.05 + s + prog.evaluate(th, 2)[2], rtol=1e-12)


@pytest.mark.parametrize("key", sorted(FOLLOWERS))
def test_follower_touches_the_surface_without_penetrating(key):
    mk, f = FOLLOWERS[key]
    prog = mk()
    surf = cam_profile(prog, f, 20000).surface
    th = np.linspace(0, 2 * np.pi, 73)[:-1]
    tol = 1e-9 * f.base_radius
    ref, extra = _ground_follower(prog, f, th)
    at = cam_profile(prog, f, theta=th, check=False).surface
    for k, t in enumerate(th):
        if f.type in ("knife_edge", "roller", "oscillating_roller"):
            c = _rot(-f.sigma * t, ref[k])  # follower point in the cam frame, at the programmed displacement
            dist = np.hypot(*(surf - c).T)
            assert dist.min() >= f.roller_radius - tol
            assert math.hypot(*(at[k] - c)) == pytest.approx(f.roller_radius, abs=tol)
            if f.type == "knife_edge":  # the tip is outside the cam (a point a little outward is outside)
                from matplotlib.path import Path

                assert not Path(surf).contains_point(c * (1 + 1e-7))
        else:
            hk, ak = ref[k], extra[k]
            nu = np.array([math.cos(ak - f.sigma * t), math.sin(ak - f.sigma * t)])
            gap = surf @ nu - hk
            assert gap.max() <= tol  # the whole cam is on its side of the face
            assert float(at[k] @ nu - hk) == pytest.approx(0.0, abs=tol)


def test_undercut_named_with_its_cam_angle_and_segment():
    prog = motion_program(
        [
            SegmentDef("cycloidal", D(40), 0.03, "steep rise"),
            SegmentDef("dwell", D(140), name="top"),
            SegmentDef("cycloidal", D(180), -0.03, "fall"),
        ]
    )
    with pytest.raises(
        UndercutError,
        match=r"roller \(radius 0.02 m\) is larger than the pitch curve's radius of "
        r"curvature .* cam angle .*°.*segment 'steep rise'",
    ) as e:
        cam_profile(prog, Follower("roller", 0.02, 0.02))
    assert len(e.value.cam_angles)
    prof = cam_profile(prog, Follower("roller", 0.02, 0.02), check=False)
    assert prof.undercut_ranges()
    with pytest.raises(UndercutError, match=r"cusp .*cam angle.*segment 'steep rise'.*Rb \+ S \+ A"):
        cam_profile(prog, Follower("flat_face", 0.02))


def test_bad_follower_geometry():
    with pytest.raises(CamError, match="offset 0.1 m must be smaller than the prime-circle radius"):
        cam_profile(_lin(), Follower("roller", 0.05, 0.01, offset=0.1))
    with pytest.raises(CamError, match="needs a program of angles"):
        cam_profile(_lin(), Follower("oscillating_roller", 0.05, 0.01, pivot_distance=0.1, arm_length=0.08))


def test_base_circle_sizing():
    prog = _lin()
    f = Follower("roller", 1.0, 0.01, offset=0.0)
    rb = size_base_circle(prog, f, max_pressure_angle=D(30))
    from dataclasses import replace

    fine = np.linspace(0, 2 * np.pi, 1441, endpoint=False)
    assert cam_profile(prog, replace(f, base_radius=rb), theta=fine).max_pressure_angle[0] == pytest.approx(
        D(30), abs=1e-9
    )
    ff = Follower("flat_face", 1.0)
    rb2 = size_base_circle(prog, ff, min_radius_of_curvature=0.01)
    s, _, a = prog.evaluate(fine, 2)
    assert rb2 == pytest.approx(0.01 - np.min(s + a), rel=1e-9)
    rb3 = size_base_circle(prog, f, min_radius_of_curvature=0.02)
    assert cam_profile(prog, replace(f, base_radius=rb3), theta=fine).min_convex_radius[0] == pytest.approx(
        0.02, rel=1e-6
    )


def test_face_width():
    prog = _lin()
    prof = cam_profile(prog, Follower("flat_face", 0.05))
    _, v = prog.evaluate(prof.theta, 1)
    fw = prof.face_width()
    assert fw["max"] == pytest.approx(v.max(), rel=1e-12) and fw["min"] == pytest.approx(v.min(), rel=1e-12)


def test_exports(tmp_path):
    import ezdxf

    prof = cam_profile(_lin(), Follower("roller", 0.05, 0.012))
    tol = 1e-5
    th = export_angles(prof, tolerance=tol)
    exp = cam_profile(prof.program, prof.follower, theta=th)
    dense = cam_profile(prof.program, prof.follower, 40000).surface
    # largest distance of the true curve from the exported polygon
    a, b = exp.surface, np.roll(exp.surface, -1, axis=0)
    k = np.searchsorted(th, cam_profile(prof.program, prof.follower, 40000).theta, side="right") - 1
    ab = b[k] - a[k]
    t = np.clip(np.sum((dense - a[k]) * ab, 1) / np.sum(ab * ab, 1), 0, 1)
    dev = np.hypot(*(dense - a[k] - t[:, None] * ab).T)
    assert dev.max() <= tol and dev.max() > 0.3 * tol  # within the tolerance, and not wastefully fine
    write_csv(exp, tmp_path / "p.csv", "mm")
    data = np.loadtxt(tmp_path / "p.csv", delimiter=",", skiprows=1)
    np.testing.assert_allclose(data[:, 1:3], exp.surface * 1000, rtol=1e-10)
    write_dxf(exp, tmp_path / "p.dxf", "mm")
    doc = ezdxf.readfile(tmp_path / "p.dxf")
    poly = doc.modelspace().query("LWPOLYLINE")[0]
    assert poly.closed and len(poly) == len(th)
    np.testing.assert_allclose(np.array(poly.get_points("xy")), exp.surface * 1000, rtol=1e-9)
    write_svg(exp, tmp_path / "p.svg", "mm")
    assert (tmp_path / "p.svg").read_text().count(" L ") == len(th) - 1
    assert len(export_angles(prof, points=100)) == 100
