"""``cam FILE`` and ``geneva``: thin commands over the cams library."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import typer

from ..cams import export
from ..cams.files import load_cam
from ..cams.geneva import geneva_geometry, geneva_motion, geneva_peaks
from ..cams.profile import cam_profile
from ..report import cams as P
from ..report.document import write_simple_report
from .common import (
    MAX_POINTS,
    MAX_SAMPLES,
    count,
    emit_json,
    json_text,
    memory,
    out_console,
    positive,
    print_error,
    quantity,
)
from .output import OutputFolder

CAM_FILES = (
    "svaj.csv",
    "profile_data.csv",
    "profile.csv",
    "profile.dxf",
    "profile.svg",
    "summary.json",
    "*.png",
    "report.html",
)


def write_csv_table(path: Path, cols: dict) -> Path:
    keys = list(cols)
    np.savetxt(
        path, np.column_stack([cols[k] for k in keys]), delimiter=",", header=",".join(keys), comments="", fmt="%.12g"
    )
    return path


def cam(
    file: Path = typer.Argument(..., help="cam file (YAML or JSON)"),
    out: Path = typer.Option(Path("out"), "-o", "--out", help="results folder (created or replaced)"),
    points: int | None = typer.Option(None, "--points", help=f"points of the exported profile (8 … {MAX_POINTS:,})"),
    tolerance: str | None = typer.Option(None, "--tolerance", help="chord tolerance of the export, e.g. '0.01 mm'"),
    plots: bool = typer.Option(True, "--plots/--no-plots", help="write PNG plots"),
    quiet: bool = typer.Option(False, "--quiet", "-q"),
    as_json: bool = typer.Option(False, "--json", help="print the summary as JSON on stdout"),
):
    """Synthesise a disk cam: SVAJ table and plots, profile, pressure angle, curvature, exports."""
    if points is not None:
        count("--points", points, 8, MAX_POINTS)
    writer = OutputFolder(out, owns=CAM_FILES)
    design = load_cam(file)
    lunit = design.units["length"]
    tol = design.export_tolerance
    if tolerance is not None:
        tol = positive("--tolerance", quantity("--tolerance", tolerance, "length", lunit))
    npts = points or design.export_points
    n = count("steps", design.steps, 8, MAX_SAMPLES)
    memory(8.0 * 40 * (n + (npts or 0)), f"a cam profile of {n:,} steps", "use fewer steps")
    prof = cam_profile(design.program, design.follower, design.steps, source=str(file))
    th_exp = export.export_angles(prof, tolerance=tol, points=npts)
    count("exported profile points", len(th_exp), 1, MAX_POINTS)
    exp = cam_profile(design.program, design.follower, theta=th_exp, check=False)
    prog = design.program
    summary = {
        "file": str(file),
        "name": design.name,
        "speed_rad_s": design.speed,
        "junctions": [
            {
                "angle_deg": math.degrees(j.angle),
                "before": j.before,
                "after": j.after,
                "jumps": j.jumps,
                "discontinuous": list(j.discontinuous),
            }
            for j in prog.continuity()
        ],
        "warnings": list(prog.warnings),
        "peaks_per_rad": prog.peaks(),
        "peaks_per_s": prog.peaks(design.speed),
        "segments": [
            {
                "name": s.name,
                "law": s.law,
                "start_deg": math.degrees(s.start),
                "duration_deg": math.degrees(s.duration),
                "rise": s.rise,
                "peaks_per_rad": s.peaks(),
            }
            for s in prog.segments
        ],
        "profile": prof.summary(),
        "export_points": int(len(th_exp)),
    }
    with writer as w:
        files = [write_csv_table(w.file("svaj.csv"), P.svaj_table(prog, prof.theta, design.speed))]
        files.append(
            write_csv_table(
                w.file("profile_data.csv"),
                {
                    "theta_deg": np.degrees(prof.theta),
                    "x": prof.surface[:, 0],
                    "y": prof.surface[:, 1],
                    "pressure_angle_deg": np.degrees(prof.pressure_angle),
                    "radius_of_curvature": prof.radius_of_curvature,
                },
            )
        )
        if "csv" in design.formats:
            files.append(export.write_csv(exp, w.file("profile.csv"), lunit))
        if "dxf" in design.formats:
            files.append(export.write_dxf(exp, w.file("profile.dxf"), lunit))
        if "svg" in design.formats:
            files.append(export.write_svg(exp, w.file("profile.svg"), lunit))
        w.file("summary.json").write_text(json_text(summary) + "\n", encoding="utf-8")
        if plots:
            files.append(P.plot_svaj(prog, w.file("svaj.png")))
            files.append(P.plot_svaj(prog, w.file("svaj_time.png"), omega=design.speed))
            files.append(P.plot_profile(prof, w.file("profile.png"), max(design.positions, 1)))
            files.append(P.plot_profile_data(prof, w.file("pressure_curvature.png")))
        images = [f for f in files if Path(f).suffix.lower() in (".png", ".svg")]
        write_simple_report(
            w.file("report.html"),
            f"Cam: {design.name}",
            report_summary(design, prof, summary),
            images,
            list(prog.warnings),
        )
    for warning in prog.warnings:
        print_error(warning, "warning")
    if as_json:
        emit_json(summary)
        return
    if not quiet:
        s = prof.summary()
        out_console.print(
            f"{design.name}: {design.follower.type}, base radius {design.follower.base_radius:.6g} m",
            highlight=False,
            markup=False,
        )
        out_console.print(
            f"  max pressure angle {s['max_pressure_angle_deg']:.3f}° at "
            f"{s['max_pressure_angle_at_deg']:.2f}°; min convex radius {s['min_convex_radius']:.6g} m "
            f"at {s['min_convex_radius_at_deg']:.2f}°",
            highlight=False,
            markup=False,
        )
        pk = summary["peaks_per_s"]
        out_console.print(
            f"  peaks at {design.speed:.6g} rad/s: V {pk['velocity']['value']:.6g}, "
            f"A {pk['acceleration']['value']:.6g}, J {pk['jerk']['value']:.6g} (SI)",
            highlight=False,
            markup=False,
        )
        out_console.print(f"results written to {out}/", highlight=False, markup=False)


def report_summary(design, prof, summary: dict) -> dict:
    """The short table of the cam report: what the command prints, plus the segments."""
    s = prof.summary()
    pk = summary["peaks_per_s"]
    out = {
        "file": summary["file"],
        "follower": design.follower.type,
        "base radius [m]": design.follower.base_radius,
        "speed [rad/s]": design.speed,
        "max pressure angle [deg]": s["max_pressure_angle_deg"],
        "max pressure angle at [deg]": s["max_pressure_angle_at_deg"],
        "min convex radius [m]": s["min_convex_radius"],
        "min convex radius at [deg]": s["min_convex_radius_at_deg"],
    }
    for k in ("velocity", "acceleration", "jerk"):
        try:
            out[f"peak {k} (SI)"] = pk[k]["value"]
        except (KeyError, TypeError):
            pass
    for seg in summary["segments"]:
        out[f"segment {seg['name']}"] = (
            f"{seg['law']}, {seg['start_deg']:.6g}° + {seg['duration_deg']:.6g}°, rise {seg['rise']:.6g}"
        )
    out["export points"] = summary["export_points"]
    return out


def geneva(
    slots: int = typer.Option(4, "--slots", help="number of slots (at least 3)"),
    crank_radius: str = typer.Option("1", "--crank-radius", help="drive-pin radius, e.g. '50 mm' (m if bare)"),
    speed: str = typer.Option("1", "--speed", help="crank speed, e.g. '60 rpm' (rad/s if bare)"),
    steps: int = typer.Option(721, "--steps", help=f"samples of the crank turn (8 … {MAX_SAMPLES:,})"),
    out: Path | None = typer.Option(None, "-o", "--out", help="results folder (table, plot, summary)"),
    as_json: bool = typer.Option(False, "--json", help="print the summary as JSON"),
):
    """An external Geneva drive: pin geometry, index/dwell angles, wheel motion and its peaks."""
    a = positive("--crank-radius", quantity("--crank-radius", crank_radius, "length"))
    w = quantity("--speed", speed, "angular_velocity")
    count("--steps", steps, 8)
    memory(8.0 * 12 * steps, f"a Geneva motion of {steps:,} steps", "use fewer --steps")
    writer = OutputFolder(out) if out is not None else None
    g = geneva_geometry(slots, a)
    pk = geneva_peaks(g)
    th = np.linspace(-np.pi, np.pi, steps)
    m = geneva_motion(g, th, w)
    summary = {
        "slots": g.slots,
        "crank_radius": g.crank_radius,
        "centre_distance": g.centre_distance,
        "wheel_radius": g.wheel_radius,
        "slot_depth": g.slot_depth,
        "index_angle_deg": math.degrees(g.index_angle),
        "dwell_angle_deg": math.degrees(g.dwell_angle),
        "peak_velocity_ratio": pk["velocity_ratio"],
        "peak_velocity": pk["velocity_ratio"] * w,
        "peak_velocity_at_deg": 0.0,
        "peak_acceleration_ratio": pk["acceleration"],
        "peak_acceleration": pk["acceleration"] * w * w,
        "peak_acceleration_at_deg": [-math.degrees(pk["acceleration_at"]), math.degrees(pk["acceleration_at"])],
        "entry_acceleration_ratio": pk["entry_acceleration"],
        "crank_speed": w,
    }
    if writer is not None:
        with writer as wr:
            write_csv_table(
                wr.file("geneva.csv"),
                {
                    "crank_deg": np.degrees(th),
                    "engaged": m.engaged.astype(int),
                    "wheel_deg": np.degrees(m.wheel_angle),
                    "wheel_omega": m.wheel_velocity,
                    "wheel_alpha": m.wheel_acceleration,
                },
            )
            P.plot_geneva(m, wr.file("geneva.png"))
            wr.file("summary.json").write_text(json_text(summary) + "\n", encoding="utf-8")
    if as_json:
        emit_json(summary)
        return
    out_console.print(
        f"Geneva, {g.slots} slots: crank radius {g.crank_radius:.6g} m, centre distance "
        f"{g.centre_distance:.6g} m, wheel radius {g.wheel_radius:.6g} m, slot depth "
        f"{g.slot_depth:.6g} m",
        highlight=False,
    )
    out_console.print(
        f"  index {summary['index_angle_deg']:.4g}° of crank, dwell {summary['dwell_angle_deg']:.4g}°; "
        f"peak ω_w/ω {pk['velocity_ratio']:.5g} at 0°, peak |α_w|/ω² {pk['acceleration']:.5g} at "
        f"±{math.degrees(pk['acceleration_at']):.4g}°",
        highlight=False,
    )
