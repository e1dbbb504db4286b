"""Animations of a sweep: GIF (Pillow, which ships with matplotlib) and MP4 (when ffmpeg is
on PATH; otherwise a GIF is written with a note). The interactive HTML player is in
:mod:`kinematica.report.html`."""

from __future__ import annotations

import shutil
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .diagram import _pyplot, draw_pose, draw_static, mechanism_geometry


def frame_samples(res, frames: int) -> np.ndarray:
    """Sample indices of *frames* evenly spaced frames over the sweep, shape (frames,)."""
    frames = int(frames)
    if frames < 1:
        raise ValueError(f"frames must be at least 1, got {frames}")
    return np.linspace(0, res.n_samples - 1, frames).round().astype(int)


@dataclass(frozen=True)
class Animation:
    """What :func:`write_animation` wrote.

    Attributes
    ----------
    path : Path
        The file written (a GIF when MP4 was asked for without ffmpeg).
    frames : int
    samples : ndarray of int, shape (frames,)
        The sweep sample drawn in each frame.
    drawn : list of dict
        Per frame, the positions drawn (see :func:`~kinematica.report.diagram.draw_pose`), m.
    note : str
        Empty, or why the format differs from the one asked for.
    """

    path: Path
    frames: int
    samples: np.ndarray
    drawn: list
    note: str = ""


def write_animation(res, path, frames: int = 48, fps: int = 12, dpi: int = 80, figsize=(6, 4.5)) -> Animation:
    """Animate the mechanism over the sweep into *path* (``.gif`` or ``.mp4``).

    Every frame draws the diagram at one sample, with the points of interest's paths
    traced so far; failed samples show the ground and a caption only.

    Parameters
    ----------
    res : KinematicResult
    path : str or Path
        ``.gif`` or ``.mp4``; an ``.mp4`` becomes ``.gif`` (with a note) when ffmpeg is missing.
    frames : int
        Frames written (evenly spaced samples of the sweep).
    fps : int
        Frames per second.
    """
    from matplotlib.animation import FFMpegWriter, PillowWriter

    plt = _pyplot()
    path = Path(path)
    note = ""
    fmt = path.suffix.lower().lstrip(".") or "gif"
    if fmt not in ("gif", "mp4"):
        raise ValueError(f"animations are .gif or .mp4, got {path.name!r}")
    if fmt == "mp4" and shutil.which("ffmpeg") is None:
        path = path.with_suffix(".gif")
        fmt = "gif"
        note = "ffmpeg is not on PATH: wrote a GIF instead of an MP4"
    mech = res.mechanism
    idx = frame_samples(res, frames)
    full = mechanism_geometry(mech, res)
    geo = mechanism_geometry(mech, res, idx)
    xmin, ymin, xmax, ymax = full.bounds()
    fig, ax = plt.subplots(figsize=figsize)
    ax.set_xlim(xmin, xmax)
    ax.set_ylim(ymin, ymax)
    ax.set_aspect("equal", adjustable="box")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.grid(True, alpha=0.15)
    draw_static(ax, geo, 0)
    for p in full.points.values():
        ax.plot(p[:, 0], p[:, 1], lw=0.8, ls=":", color="0.7", zorder=1)
    ax.set_title(f"{mech.name} — {geo.labels['input'][0]}", fontsize=9)
    fig.tight_layout()
    writer = PillowWriter(fps=fps) if fmt == "gif" else FFMpegWriter(fps=fps)
    drawn = []
    with writer.saving(fig, str(path), dpi):
        for f, k in enumerate(idx):
            before = set(ax.lines) | set(ax.patches) | set(ax.texts) | set(ax.collections)
            traces = []
            for name, p in full.points.items():  # the path so far
                traces += ax.plot(p[: k + 1, 0], p[: k + 1, 1], lw=1.4, color="#444444", zorder=2)
            drawn.append(draw_pose(ax, geo, f, labels=True))
            ax.set_title(f"{mech.name} — {geo.labels['input'][f]}", fontsize=9)
            writer.grab_frame()
            for a in (set(ax.lines) | set(ax.patches) | set(ax.texts) | set(ax.collections)) - before:
                a.remove()
    plt.close(fig)
    return Animation(path=path, frames=len(idx), samples=idx, drawn=drawn, note=note)
