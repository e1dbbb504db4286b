"""PNG plots of a sweep: link angles, angular velocities and accelerations against the
input, and the paths of the named points with the mechanism drawn in its sketch pose."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..kinematics.results import KinematicResult
from ..model.mechanism import GROUND


def _pyplot():
    import matplotlib

    matplotlib.use("Agg", force=True)
    import matplotlib.pyplot as plt

    return plt


def input_axis(res: KinematicResult):
    """The x axis of the plots: the first driver in deg (angle) or mm (travel), else time."""
    if res.mechanism.drivers:
        d = res.mechanism.drivers[0]
        if d.kind == "angle":
            return np.degrees(res.inputs[:, 0]), f"input {d.name} angle [deg]"
        return res.inputs[:, 0] * 1e3, f"input {d.name} travel [mm]"
    return res.t, "time [s]"


def write_plots(res: KinematicResult, folder: Path, dpi: int = 110) -> list[Path]:
    """Write angles.png, angular_velocities.png, angular_accelerations.png and paths.png."""
    plt = _pyplot()
    folder = Path(folder)
    x, xlabel = input_axis(res)
    mech = res.mechanism
    written = []
    specs = [
        ("angles.png", "angle", np.degrees, "link angle [deg]", "Link angles"),
        ("angular_velocities.png", "omega", lambda v: v, "angular velocity [rad/s]", "Angular velocities"),
        ("angular_accelerations.png", "alpha", lambda v: v, "angular acceleration [rad/s²]",
         "Angular accelerations"),
    ]
    for fname, key, conv, ylabel, title in specs:
        fig, ax = plt.subplots(figsize=(7.5, 4.5))
        for b in mech.bodies:
            ax.plot(x, conv(res.body_state(b.name)[key]), label=b.name)
        ax.set_xlabel(xlabel)
        ax.set_ylabel(ylabel)
        ax.set_title(f"{title} — {mech.name}")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize="small", ncol=2)
        fig.tight_layout()
        fig.savefig(folder / fname, dpi=dpi)
        plt.close(fig)
        written.append(folder / fname)

    fig, ax = plt.subplots(figsize=(7, 6))
    for p in mech.points:
        pos, _, _ = res.point_state(p.name)
        ax.plot(pos[:, 0], pos[:, 1], lw=1.2, label=p.name)
    _draw_sketch(ax, mech)
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title(f"Paths of the named points — {mech.name}")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="small", ncol=2)
    fig.tight_layout()
    fig.savefig(folder / "paths.png", dpi=dpi)
    plt.close(fig)
    written.append(folder / "paths.png")
    return written


def _draw_sketch(ax, mech):
    """The links as lines between their joints, in the sketch pose (grey)."""
    by_body: dict[int, list] = {}
    for j in mech.joints:
        if not hasattr(j, "at"):
            continue
        for b in (j.i, j.j):
            by_body.setdefault(b, []).append(j.at)
    for p in mech.points:  # a coupler point makes the coupler a plate
        if p.body != GROUND:
            by_body.setdefault(p.body, []).append(p.at)
    for b, pts in by_body.items():
        pts = np.unique(np.round(np.array(pts), 12), axis=0)
        c = pts.mean(axis=0)
        pts = pts[np.argsort(np.arctan2(pts[:, 1] - c[1], pts[:, 0] - c[0]))]  # polygon order
        if b == GROUND:
            ax.plot(pts[:, 0], pts[:, 1], "k^", ms=8, alpha=0.6)
            continue
        if len(pts) >= 3:
            poly = np.vstack([pts, pts[:1]])
            ax.fill(poly[:, 0], poly[:, 1], color="0.6", alpha=0.25)
            ax.plot(poly[:, 0], poly[:, 1], color="0.45", lw=1.5)
        elif len(pts) == 2:
            ax.plot(pts[:, 0], pts[:, 1], color="0.45", lw=2.5, solid_capstyle="round")
    allpts = np.array([j.at for j in mech.joints if hasattr(j, "at")])
    ax.plot(allpts[:, 0], allpts[:, 1], "o", mfc="white", mec="0.3", ms=5)
