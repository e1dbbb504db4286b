"""``arm FILE``: joint torques of a serial chain along a trajectory, with their parts.

FILE is an arm file (YAML/JSON), a URDF (``.urdf``), or a catalogue name (horn, scheinman,
puma560).  Thin: it loads, calls the library, writes a CSV, PNG plots and ``report.html``.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import typer

from ..report.document import write_simple_report
from ..report.timeplots import write_torque_plots
from ..spatial.catalogue import CATALOGUE
from ..spatial.dynamics import torque_components
from ..spatial.files import load_arm
from ..spatial.simulation import quintic_trajectory
from ..spatial.urdf import load_urdf
from .common import MAX_SAMPLES, count, emit_json, json_text, memory, out_console, positive
from .errors import bad_input
from .output import OutputFolder

ARM_FILES = ("torques.csv", "torques.png", "torque_components.png", "summary.json", "report.html")


def load_chain(file: str):
    """A chain from an arm file, a URDF file or a catalogue name."""
    p = Path(file)
    if not p.exists() and file in CATALOGUE:
        return CATALOGUE[file]()
    if p.suffix.lower() == ".urdf":
        return load_urdf(p)
    return load_arm(p)


def read_trajectory_csv(path: Path, n: int):
    """Read ``t, q1..qn, qd1..qdn, qdd1..qddn`` (t optional; header row) -> (t, q, qd, qdd)."""
    try:
        size = Path(path).stat().st_size
    except OSError as exc:
        raise bad_input(f"{path}: cannot read the trajectory: {exc.strerror or exc}") from None
    memory(40.0 * size, f"the trajectory table {path} ({size:,} bytes)", "give a shorter table")
    try:
        text = Path(path).read_text(encoding="utf-8").splitlines()
    except (OSError, UnicodeDecodeError) as exc:
        raise bad_input(f"{path}: cannot read the trajectory: {exc}") from None
    if not text:
        raise bad_input(f"{path}: the trajectory table is empty")
    header = [h.strip() for h in text[0].split(",")]
    try:
        data = np.array([[float(x) for x in row.split(",")] for row in text[1:] if row.strip()], ndmin=2)
    except ValueError as exc:
        raise bad_input(f"{path}: every row after the header must hold numbers: {exc}") from None
    has_t = header[0].lower() in ("t", "time")
    want = (1 if has_t else 0) + 3 * n
    if data.size == 0 or data.ndim != 2 or data.shape[1] != want:
        raise bad_input(
            f"{path}: expected {want} columns ({'t, ' if has_t else ''}q1..q{n}, qd1..qd{n}, "
            f"qdd1..qdd{n}), got {data.shape[1] if data.size and data.ndim == 2 else 0}"
        )
    if not np.isfinite(data).all():
        row = int(np.argwhere(~np.isfinite(data))[0][0]) + 2
        raise bad_input(f"{path}:{row}: the trajectory holds a value that is not finite")
    t = data[:, 0] if has_t else np.arange(len(data), dtype=float)
    d = data[:, 1:] if has_t else data
    return t, d[:, :n], d[:, n : 2 * n], d[:, 2 * n :]


def arm(
    file: str = typer.Argument(..., help="arm file (YAML/JSON), URDF, or catalogue name (horn, scheinman, puma560)"),
    out: Path = typer.Option(Path("out"), "-o", "--out", help="results folder (created or replaced)"),
    trajectory: Path | None = typer.Option(
        None, "--trajectory", "-t", help="CSV of t, q1..qn, qd1..qdn, qdd1..qddn (SI)"
    ),
    duration: float = typer.Option(2.0, "--duration", help="built-in trajectory duration, s (finite, > 0)"),
    steps: int = typer.Option(201, "--steps", help=f"samples of the built-in trajectory (2 … {MAX_SAMPLES:,})"),
    plots: bool = typer.Option(True, "--plots/--no-plots", help="write PNG plots"),
    symbolic: bool = typer.Option(False, "--symbolic", help="print the symbolic equations of motion"),
    as_json: bool = typer.Option(False, "--json", help="print the summary as JSON on stdout"),
):
    """Joint torques of a serial arm along a trajectory: total, inertial, Coriolis–centrifugal, gravity."""
    duration = positive("--duration", duration)
    count("--steps", steps, 2)
    writer = None if symbolic else OutputFolder(out, owns=ARM_FILES)
    chain = load_chain(file)
    if symbolic:
        try:  # sympy is slow to import: only for --symbolic
            from ..spatial.symbolic import print_equations
        except ImportError:
            raise bad_input(
                "--symbolic needs kinematica.spatial.symbolic.print_equations(chain), "
                "which is not available in this installation"
            ) from None
        text = print_equations(chain)
        if as_json:
            emit_json({"arm": chain.name, "equations": text})
        else:
            print(text)
        return
    if trajectory is not None:
        t, q, qd, qdd = read_trajectory_csv(trajectory, chain.n)
    else:
        memory(
            8.0 * 20 * steps * chain.n, f"a trajectory of {steps:,} samples of {chain.n} joints", "use fewer --steps"
        )
        t = np.linspace(0.0, duration, steps)
        q, qd, qdd = quintic_trajectory(np.zeros(chain.n), np.full(chain.n, np.pi / 4), duration)(t)
    comp = torque_components(chain, q, qd, qdd)
    names = chain.joint_names
    cols = {"t": t}
    for k, nm in enumerate(names):
        cols[f"q_{nm}"], cols[f"qd_{nm}"], cols[f"qdd_{nm}"] = q[:, k], qd[:, k], qdd[:, k]
    for part in ("total", "inertial", "coriolis", "gravity"):
        for k, nm in enumerate(names):
            cols[f"tau_{part}_{nm}"] = getattr(comp, part)[:, k]
    peak = np.abs(comp.total).max(axis=0)
    rsum = {
        "arm": chain.name,
        "file": str(file),
        "joints": chain.n,
        "samples": len(t),
        "duration [s]": float(t[-1] - t[0]),
        "trajectory": str(trajectory) if trajectory is not None else "built-in quintic, 0 → π/4 per joint",
    }
    peaks = {}
    for part in ("total", "inertial", "coriolis", "gravity"):
        pk = np.abs(getattr(comp, part)).max(axis=0)
        peaks[part] = {nm: float(p) for nm, p in zip(names, pk)}
        for nm, p in zip(names, pk):
            rsum[f"peak |τ {part}| {nm} [N m or N]"] = float(p)
    summary = {
        "arm": chain.name,
        "file": str(file),
        "joints": list(names),
        "samples": len(t),
        "duration_s": float(t[-1] - t[0]),
        "peak_abs_torque": peaks,
    }
    with writer as w:
        np.savetxt(
            w.file("torques.csv"),
            np.column_stack(list(cols.values())),
            delimiter=",",
            header=",".join(cols),
            comments="",
            fmt="%.12g",
        )
        w.file("summary.json").write_text(json_text(summary) + "\n", encoding="utf-8")
        images = write_torque_plots(t, comp, names, chain.name, w.tmp) if plots else []
        notes = [] if plots else ["plots were not drawn (--no-plots)"]
        write_simple_report(w.file("report.html"), f"Arm: {chain.name}", rsum, images, notes)
    if as_json:
        emit_json(summary)
        return
    out_console.print(
        f"{chain.name}: {len(t)} samples; peak |torque| " + ", ".join(f"{nm} {p:.4g}" for nm, p in zip(names, peak)),
        highlight=False,
        markup=False,
    )
    out_console.print(
        "wrote " + ", ".join(str(f) for f in w.written if f.name != "summary.json"), highlight=False, markup=False
    )
