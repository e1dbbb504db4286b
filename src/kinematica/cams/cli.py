"""``kinematica cam FILE`` and ``kinematica geneva``: thin commands over the cams library."""

from __future__ import annotations

import json
import math
import shutil
import tempfile
from pathlib import Path
from typing import Optional

import numpy as np
import typer


def _write_into(out: Path, writer):
    """Run ``writer(tmp)`` in a temporary folder next to *out*, then move its files into *out*."""
    out = Path(out)
    parent = out.resolve().parent
    parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=f".{out.name}.", dir=parent))
    try:
        files = writer(tmp)
        out.mkdir(parents=True, exist_ok=True)
        for f in files:
            Path(f).replace(out / Path(f).name)
        return [out / Path(f).name for f in files]
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def _table(path: Path, cols: dict):
    keys = list(cols)
    np.savetxt(path, np.column_stack([cols[k] for k in keys]), delimiter=",", header=",".join(keys),
               comments="", fmt="%.12g")
    return path


def register(app: typer.Typer) -> None:
    """Add the ``cam`` and ``geneva`` commands to the kinematica CLI."""
    from ..cli import _error, _fail, out_console

    @app.command("cam")
    def cam_command(
        file: Path = typer.Argument(..., help="cam file (YAML or JSON)"),
        out: Path = typer.Option(Path("out"), "-o", "--out", help="results folder"),
        points: Optional[int] = typer.Option(None, "--points", min=8, help="points of the exported profile"),
        tolerance: Optional[str] = typer.Option(None, "--tolerance", help="chord tolerance of the export, e.g. '0.01 mm'"),
        plots: bool = typer.Option(True, "--plots/--no-plots", help="write PNG plots"),
        quiet: bool = typer.Option(False, "--quiet", "-q"),
    ):
        """Synthesise a disk cam: SVAJ table and plots, profile, pressure angle, curvature, exports."""
        from ..units import parse_quantity
        from . import export, plots as P
        from .files import load_cam
        from .profile import cam_profile

        try:
            design = load_cam(file)
            lunit = design.units["length"]
            tol = design.export_tolerance
            if tolerance is not None:
                tol = parse_quantity(tolerance, "length", lunit)
            npts = points or design.export_points
            prof = cam_profile(design.program, design.follower, design.steps, source=str(file))
            th_exp = export.export_angles(prof, tolerance=tol, points=npts)
            exp = cam_profile(design.program, design.follower, theta=th_exp, check=False)
        except Exception as exc:  # noqa: BLE001
            _fail(exc)
        prog = design.program
        summary = {
            "file": str(file), "name": design.name, "speed_rad_s": design.speed,
            "junctions": [{"angle_deg": math.degrees(j.angle), "before": j.before, "after": j.after,
                           "jumps": j.jumps, "discontinuous": list(j.discontinuous)} for j in prog.continuity()],
            "warnings": list(prog.warnings),
            "peaks_per_rad": prog.peaks(), "peaks_per_s": prog.peaks(design.speed),
            "segments": [{"name": s.name, "law": s.law, "start_deg": math.degrees(s.start),
                          "duration_deg": math.degrees(s.duration), "rise": s.rise, "peaks_per_rad": s.peaks()}
                         for s in prog.segments],
            "profile": prof.summary(), "export_points": int(len(th_exp)),
        }

        def write(tmp: Path):
            files = [_table(tmp / "svaj.csv", P.svaj_table(prog, prof.theta, design.speed))]
            files.append(_table(tmp / "profile_data.csv", {
                "theta_deg": np.degrees(prof.theta), "x": prof.surface[:, 0], "y": prof.surface[:, 1],
                "pressure_angle_deg": np.degrees(prof.pressure_angle),
                "radius_of_curvature": prof.radius_of_curvature}))
            if "csv" in design.formats:
                files.append(export.write_csv(exp, tmp / "profile.csv", lunit))
            if "dxf" in design.formats:
                files.append(export.write_dxf(exp, tmp / "profile.dxf", lunit))
            if "svg" in design.formats:
                files.append(export.write_svg(exp, tmp / "profile.svg", lunit))
            (tmp / "summary.json").write_text(json.dumps(summary, indent=2, default=float) + "\n", encoding="utf-8")
            files.append(tmp / "summary.json")
            if plots:
                files.append(P.plot_svaj(prog, tmp / "svaj.png"))
                files.append(P.plot_svaj(prog, tmp / "svaj_time.png", omega=design.speed))
                files.append(P.plot_profile(prof, tmp / "profile.png", max(design.positions, 1)))
                files.append(P.plot_profile_data(prof, tmp / "pressure_curvature.png"))
            from ..report.document import write_simple_report

            images = [f for f in files if Path(f).suffix.lower() in (".png", ".svg")]
            files.append(write_simple_report(
                tmp / "report.html", f"Cam: {design.name}", _report_summary(design, prof, summary), images,
                list(prog.warnings)))
            return files

        _write_into(out, write)
        for w in prog.warnings:
            _error(w, "warning")
        if not quiet:
            s = prof.summary()
            out_console.print(f"[bold]{design.name}[/]: {design.follower.type}, base radius "
                              f"{design.follower.base_radius:.6g} m", highlight=False)
            out_console.print(f"  max pressure angle {s['max_pressure_angle_deg']:.3f}° at "
                              f"{s['max_pressure_angle_at_deg']:.2f}°; min convex radius {s['min_convex_radius']:.6g} m "
                              f"at {s['min_convex_radius_at_deg']:.2f}°", highlight=False)
            pk = summary["peaks_per_s"]
            out_console.print(f"  peaks at {design.speed:.6g} rad/s: V {pk['velocity']['value']:.6g}, "
                              f"A {pk['acceleration']['value']:.6g}, J {pk['jerk']['value']:.6g} (SI)", highlight=False)
            out_console.print(f"results written to [bold]{out}/[/]")

    @app.command("geneva")
    def geneva_command(
        slots: int = typer.Option(4, "--slots", help="number of slots"),
        crank_radius: str = typer.Option("1", "--crank-radius", help="drive-pin radius, e.g. '50 mm' (m if bare)"),
        speed: str = typer.Option("1", "--speed", help="crank speed, e.g. '60 rpm' (rad/s if bare)"),
        steps: int = typer.Option(721, "--steps", min=8),
        out: Optional[Path] = typer.Option(None, "-o", "--out", help="results folder (table, plot, summary)"),
        as_json: bool = typer.Option(False, "--json", help="print the summary as JSON"),
    ):
        """An external Geneva drive: pin geometry, index/dwell angles, wheel motion and its peaks."""
        from ..units import parse_quantity
        from .geneva import geneva_geometry, geneva_motion, geneva_peaks

        try:
            a = parse_quantity(crank_radius, "length")
            w = parse_quantity(speed, "angular_velocity")
            g = geneva_geometry(slots, a)
        except Exception as exc:  # noqa: BLE001
            _fail(exc)
        pk = geneva_peaks(g)
        th = np.linspace(-np.pi, np.pi, steps)
        m = geneva_motion(g, th, w)
        summary = {"slots": g.slots, "crank_radius": g.crank_radius, "centre_distance": g.centre_distance,
                   "wheel_radius": g.wheel_radius, "slot_depth": g.slot_depth,
                   "index_angle_deg": math.degrees(g.index_angle), "dwell_angle_deg": math.degrees(g.dwell_angle),
                   "peak_velocity_ratio": pk["velocity_ratio"], "peak_velocity": pk["velocity_ratio"] * w,
                   "peak_velocity_at_deg": 0.0,
                   "peak_acceleration_ratio": pk["acceleration"], "peak_acceleration": pk["acceleration"] * w * w,
                   "peak_acceleration_at_deg": [-math.degrees(pk["acceleration_at"]), math.degrees(pk["acceleration_at"])],
                   "entry_acceleration_ratio": pk["entry_acceleration"], "crank_speed": w}
        if out is not None:
            from .plots import plot_geneva

            def write(tmp):
                return [_table(tmp / "geneva.csv", {"crank_deg": np.degrees(th), "engaged": m.engaged.astype(int),
                                                    "wheel_deg": np.degrees(m.wheel_angle),
                                                    "wheel_omega": m.wheel_velocity, "wheel_alpha": m.wheel_acceleration}),
                        plot_geneva(m, tmp / "geneva.png")] + [_dump(tmp / "summary.json", summary)]

            _write_into(out, write)
        if as_json:
            print(json.dumps(summary, indent=2))
            return
        out_console.print(f"Geneva, {g.slots} slots: crank radius {g.crank_radius:.6g} m, centre distance "
                          f"{g.centre_distance:.6g} m, wheel radius {g.wheel_radius:.6g} m, slot depth "
                          f"{g.slot_depth:.6g} m", highlight=False)
        out_console.print(f"  index {summary['index_angle_deg']:.4g}° of crank, dwell {summary['dwell_angle_deg']:.4g}°; "
                          f"peak ω_w/ω {pk['velocity_ratio']:.5g} at 0°, peak |α_w|/ω² {pk['acceleration']:.5g} at "
                          f"±{math.degrees(pk['acceleration_at']):.4g}°", highlight=False)


def _report_summary(design, prof, summary: dict) -> dict:
    """The short table of the cam report: what the command prints, plus the segments."""
    s = prof.summary()
    pk = summary["peaks_per_s"]
    out = {"file": summary["file"], "follower": design.follower.type,
           "base radius [m]": design.follower.base_radius, "speed [rad/s]": design.speed,
           "max pressure angle [deg]": s["max_pressure_angle_deg"],
           "max pressure angle at [deg]": s["max_pressure_angle_at_deg"],
           "min convex radius [m]": s["min_convex_radius"],
           "min convex radius at [deg]": s["min_convex_radius_at_deg"]}
    for k in ("velocity", "acceleration", "jerk"):
        try:
            out[f"peak {k} (SI)"] = pk[k]["value"]
        except (KeyError, TypeError):
            pass
    for seg in summary["segments"]:
        out[f"segment {seg['name']}"] = (f"{seg['law']}, {seg['start_deg']:.6g}° + {seg['duration_deg']:.6g}°, "
                                         f"rise {seg['rise']:.6g}")
    out["export points"] = summary["export_points"]
    return out


def _dump(path, data):
    Path(path).write_text(json.dumps(data, indent=2) + "\n", encoding="utf-8")
    return path
