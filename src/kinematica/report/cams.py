"""Cam pictures and tables: SVAJ diagrams, the cam profile with the follower drawn at a few positions,
pressure angle and curvature, Geneva plots (matplotlib, PNG)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from ..cams.profile import CamProfile
from ..cams.program import MotionProgram
from ..kinematics.constraints import rotate
from .diagram import _pyplot


def _plt():
    return _pyplot()


def _rot(angle, v):
    return rotate(np.cos(angle), np.sin(angle), v)


def svaj_table(program: MotionProgram, theta, omega: float | None = None) -> dict:
    """Columns of the SVAJ table: cam angle (deg), S, V, A, J (per rad, and per s with *omega*), segment."""
    th = np.asarray(theta, float)
    y = program.evaluate(th)
    out = {"theta_deg": np.degrees(th), "S": y[0], "V_per_rad": y[1], "A_per_rad2": y[2], "J_per_rad3": y[3]}
    if omega is not None:
        out.update({"V_per_s": y[1] * omega, "A_per_s2": y[2] * omega**2, "J_per_s3": y[3] * omega**3})
    return out


def plot_svaj(
    program: MotionProgram, path, omega: float | None = None, n: int = 1441, scale: float = 1.0, unit: str = "m"
) -> Path:
    """Four stacked plots of S, V, A, J against cam angle; per second when *omega* is given."""
    plt = _plt()
    th = np.linspace(0, 2 * np.pi, n)
    y = program.evaluate(th)
    w = 1.0 if omega is None else omega
    per = "s" if omega is not None else "rad"
    fig, axes = plt.subplots(4, 1, sharex=True, figsize=(8, 9))
    labels = [f"S [{unit}]", f"V [{unit}/{per}]", f"A [{unit}/{per}²]", f"J [{unit}/{per}³]"]
    for k, ax in enumerate(axes):
        ax.plot(np.degrees(th), y[k] * scale * w**k, lw=1.2)
        ax.set_ylabel(labels[k])
        ax.grid(True, alpha=0.3)
        for seg in program.segments:
            ax.axvline(math.degrees(seg.start), color="0.7", lw=0.6)
    axes[-1].set_xlabel("cam angle [deg]")
    axes[-1].set_xlim(0, 360)
    fig.suptitle(f"SVAJ — {program.name}" if program.name else "SVAJ")
    fig.tight_layout()
    path = Path(path)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def plot_profile(profile: CamProfile, path, positions: int = 4, scale: float = 1.0, unit: str = "m") -> Path:
    """The cam (ground frame, turned to each of *positions* cam angles) with the follower drawn on it."""
    plt = _plt()
    f = profile.follower
    n = len(profile.theta)
    cols = max(1, min(positions, 4))
    rows = max(1, math.ceil(positions / cols)) if positions else 1
    fig, axes = plt.subplots(rows, cols, figsize=(4 * cols, 4 * rows), squeeze=False)
    picks = np.linspace(0, n, max(positions, 1), endpoint=False).astype(int)
    R = float(np.max(np.hypot(profile.surface[:, 0], profile.surface[:, 1])))
    for ax, k in zip(axes.flat, picks):
        th = profile.theta[k]
        cam = _rot(f.sigma * th, profile.surface) * scale
        ax.plot(np.append(cam[:, 0], cam[0, 0]), np.append(cam[:, 1], cam[0, 1]), "k-", lw=1.2)
        ax.plot(0, 0, "k+")
        c = profile.contact[k] * scale
        ax.plot(*c, "ro", ms=3)
        if f.is_point:
            P = _rot(f.sigma * th, profile.pitch[k : k + 1])[0] * scale
            if f.roller_radius > 0:
                ax.add_patch(plt.Circle(P, f.roller_radius * scale, fill=False, color="C0"))
            if f.type == "oscillating_roller":
                ax.plot([f.pivot_distance * scale, P[0]], [0, P[1]], "C0-", lw=2)
                ax.plot(f.pivot_distance * scale, 0, "C0^")
            else:
                ax.plot([P[0], P[0]], [P[1], P[1] + 0.6 * R * scale], "C0-", lw=2)
        else:
            nrm = _rot(f.sigma * th, profile.normal[k : k + 1])[0]
            tan = np.array([-nrm[1], nrm[0]])
            fw = profile.face_width()
            a, b = fw["min"] * scale * 1.2 - 0.05 * R * scale, fw["max"] * scale * 1.2 + 0.05 * R * scale
            if f.type == "flat_face":
                base = np.array([f.offset * scale, c[1]])
            else:
                O = np.array([f.pivot_distance, 0.0]) * scale
                base = c - tan * np.dot(tan, c - O)
            ends = np.array([base + a * tan, base + b * tan])
            ax.plot(ends[:, 0], ends[:, 1], "C0-", lw=2)
            if f.type == "oscillating_flat_face":
                ax.plot([f.pivot_distance * scale, base[0]], [0, base[1]], "C0-", lw=1)
                ax.plot(f.pivot_distance * scale, 0, "C0^")
        ax.set_aspect("equal")
        ax.set_title(f"cam angle {math.degrees(th):.0f}°", fontsize=9)
        ax.set_xlabel(f"x [{unit}]")
        ax.grid(True, alpha=0.3)
    for ax in list(axes.flat)[len(picks) :]:
        ax.set_visible(False)
    fig.tight_layout()
    path = Path(path)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def plot_profile_data(profile: CamProfile, path) -> Path:
    """Pressure angle and radius of curvature against cam angle."""
    plt = _plt()
    fig, (a1, a2) = plt.subplots(2, 1, sharex=True, figsize=(8, 6))
    d = np.degrees(profile.theta)
    a1.plot(d, np.degrees(profile.pressure_angle))
    a1.set_ylabel("pressure angle [deg]")
    r = np.clip(profile.radius_of_curvature, -10 * profile.follower.base_radius, 10 * profile.follower.base_radius)
    a2.plot(d, r)
    a2.set_ylabel("radius of curvature [m]")
    a2.set_xlabel("cam angle [deg]")
    for a in (a1, a2):
        a.grid(True, alpha=0.3)
    fig.tight_layout()
    path = Path(path)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def plot_geneva(motion, path) -> Path:
    """Wheel angle, velocity ratio and acceleration ratio against crank angle."""
    plt = _plt()
    fig, axes = plt.subplots(3, 1, sharex=True, figsize=(8, 7))
    d = np.degrees(motion.crank_angle)
    w = motion.omega
    for ax, y, lab in zip(
        axes,
        (np.degrees(motion.wheel_angle), motion.wheel_velocity / w, motion.wheel_acceleration / w**2),
        ("wheel angle [deg]", "ω_wheel / ω", "α_wheel / ω²"),
    ):
        ax.plot(d, y)
        ax.set_ylabel(lab)
        ax.grid(True, alpha=0.3)
    axes[-1].set_xlabel("crank angle from the line of centres [deg]")
    fig.suptitle(f"Geneva, {motion.geometry.slots} slots")
    fig.tight_layout()
    path = Path(path)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


__all__ = ["plot_geneva", "plot_profile", "plot_profile_data", "plot_svaj", "svaj_table"]
