"""``gears FILE``: geometry and train tables, pictures and exports of a gear file.

Thin: it loads the file, calls the library, prints rich tables and writes SVG/DXF/PNG and
``report.html`` into ``-o OUT`` through the output writer.  Gear and pair names become file names
only through :func:`~.output.safe_filename`.
"""

from __future__ import annotations

import math
from pathlib import Path

import typer
from rich.console import Console
from rich.table import Table

from ..gears.design import design as design_train
from ..gears.files import load_gear_file
from ..gears.profile import plot_mesh, tooth_outline, write_dxf, write_svg
from ..gears.trains import bicycle_ratios
from ..report.document import write_simple_report
from .common import emit_json
from .output import OutputFolder

RPM = 60 / (2 * math.pi)
GEAR_FILES = ("*.svg", "*.dxf", "*.png", "report.html")


def _mm(v):
    return f"{v * 1e3:.4f}"


def gear_table(gears: dict) -> Table:
    t = Table(title="gear geometry (mm, deg)")
    cols = ["gear", "z", "m", "x", "α_t", "β", "r", "r_b", "r_a", "r_f", "p", "p_b", "s", "s_a"]
    for c in cols:
        t.add_column(c, justify="right")
    for n, g in gears.items():
        t.add_row(
            n + (" (int)" if g.internal else ""),
            str(g.teeth),
            f"{g.module * 1e3:g}",
            f"{g.shift:g}",
            f"{math.degrees(g.pressure_angle):.4f}",
            f"{math.degrees(g.helix_angle):g}",
            *(
                _mm(v)
                for v in (
                    g.pitch_radius,
                    g.base_radius,
                    g.tip_radius,
                    g.root_radius,
                    g.circular_pitch,
                    g.base_pitch,
                    g.tooth_thickness,
                    g.tip_thickness,
                )
            ),
        )
    return t


def pair_table(pairs: dict) -> Table:
    t = Table(title="gear pairs (mm, deg)")
    for c in ("pair", "ratio", "a", "a_w", "α_w", "r_a1", "r_a2", "ε_α", "ε_β", "backlash", "problems"):
        t.add_column(c, justify="right")
    for n, p in pairs.items():
        s = p.summary()
        t.add_row(
            n,
            f"{p.ratio:+.5f}",
            _mm(s["standard_centre_distance"]),
            _mm(s["working_centre_distance"]),
            f"{math.degrees(s['working_pressure_angle']):.4f}",
            _mm(s["tip_radius_1"]),
            _mm(s["tip_radius_2"]),
            f"{s['contact_ratio']:.4f}",
            f"{s['overlap_ratio']:.4f}",
            _mm(s["backlash"]),
            str(len(p.problems())),
        )
    return t


def gears(
    file: Path = typer.Argument(..., help="gear file (YAML or JSON): gears, pairs, trains, planetary, bicycles"),
    out: Path | None = typer.Option(None, "-o", "--out", help="folder for SVG, DXF and PNG files"),
    quiet: bool = typer.Option(False, "--quiet", "-q", help="print nothing but errors"),
    as_json: bool = typer.Option(False, "--json", help="print the numbers as JSON on stdout"),
):
    """Gear geometry, trains, planetary sets, bicycle tables and design searches from a gear file."""
    writer = OutputFolder(out, owns=GEAR_FILES) if out is not None else None
    gs = load_gear_file(file)
    con = Console(quiet=quiet or as_json)
    if not con.is_terminal:
        con = Console(quiet=quiet or as_json, width=160)
    data: dict = {"file": str(file), "name": gs.name, "trains": {}, "planetary": {}, "bicycles": {}, "design": {}}
    con.print(gs.name, style="bold", highlight=False, markup=False)
    if gs.gears:
        con.print(gear_table(gs.gears))
    if gs.pairs:
        con.print(pair_table(gs.pairs))
    for n, (tr, w) in gs.trains.items():
        res = tr.solve(w)
        t = Table(title=f"train {n}: ratio ω_out/ω_in = {res.ratio:+.6g}" if res.ratio is not None else f"train {n}")
        for c in ("shaft", "speed, rpm", "direction"):
            t.add_column(c, justify="right")
        for s, v in res.shaft_speeds.items():
            t.add_row(s, f"{v * RPM:+.6g}", res.direction(s))
        con.print(t)
        data["trains"][n] = {"ratio": res.ratio, "shaft_speeds_rad_s": dict(res.shaft_speeds)}
    for n, (pt, known) in gs.planetary.items():
        tab = pt.table(**known)
        t = Table(title=f"planetary {n}: train value e = {pt.train_value:+.6g} (tabular method, rpm)")
        t.add_column("row")
        for mbr in ("sun", "planet", "ring", "arm"):
            t.add_column(mbr, justify="right")
        for row, vals in (*tab["rows"].items(), ("total", tab["total"])):
            t.add_row(row, *(f"{vals[mb] * RPM:+.6g}" for mb in ("sun", "planet", "ring", "arm")))
        con.print(t)
        data["planetary"][n] = {"train_value": pt.train_value, "speeds_rad_s": dict(tab["total"])}
    for n, b in gs.bicycles.items():
        data["bicycles"][n] = {}
        for hub in b.hubs:
            table = bicycle_ratios(b.chainrings, b.sprockets, hub)
            t = Table(title=f"bicycle {n}: n = N_rear / (N_front · hub), hub {hub:g}")
            t.add_column("front \\ rear")
            for s in b.sprockets:
                t.add_column(str(s), justify="right")
            for f, row in zip(b.chainrings, table):
                t.add_row(str(f), *(f"{v:.2f}" for v in row))
            con.print(t)
            data["bicycles"][n][f"{hub:g}"] = table
    for n, d in gs.design.items():
        kw = {"teeth": tuple(d.teeth), "min_teeth": d.min_teeth, "n": d.count}
        if d.kind == "compound":
            kw["stages"] = d.stages
        if d.kind == "planetary":
            kw["n_planets"] = d.n_planets
        cands = design_train(d.kind, d.target, **kw)
        t = Table(title=f"design {n}: {d.kind} train for {d.target:g}")
        for c in ("rank", "teeth", "ratio", "error"):
            t.add_column(c, justify="right")
        for k, c in enumerate(cands, 1):
            t.add_row(str(k), " ".join(map(str, c.teeth)), f"{c.ratio:.6g}", f"{c.error:+.3e}")
        con.print(t)
        data["design"][n] = [{"teeth": list(c.teeth), "ratio": c.ratio, "error": c.error} for c in cands]
    data["gears"] = {n: v for n, v in gear_report_summary(gs).items() if n != "name"}
    if writer is not None:
        with writer as w:
            images = write_outputs(gs, w)
            notes = [] if images else ["no pictures were written (output: svg and picture are off)"]
            write_simple_report(
                w.file("report.html"),
                f"Gears: {gs.name}",
                gear_report_summary(gs),
                [p for p in images if p.suffix.lower() in (".png", ".svg")],
                notes,
            )
        data["written"] = [str(p) for p in w.written]
        for p in w.written:
            con.print(f"wrote {p}", highlight=False, markup=False)
    if as_json:
        emit_json(data)
    return None


def write_outputs(gs, w: OutputFolder) -> list[Path]:
    """Write SVG/DXF outlines of every gear and a PNG of every pair into the writer's folder.

    File names come from the gear and pair names through :meth:`OutputFolder.name` (sanitised,
    unique); returns the temporary paths.
    """
    written = []
    for n, g in gs.gears.items():
        o = tooth_outline(g)
        circles = [((0.0, 0.0), g.pitch_radius), ((0.0, 0.0), g.base_radius)]
        if gs.output.svg:
            p = w.file(w.name(n, ".svg"))
            write_svg(p, [o], circles=circles)
            written.append(p)
        if gs.output.dxf:
            p = w.file(w.name(n, ".dxf"))
            write_dxf(p, [o], circles=circles)
            written.append(p)
    if gs.output.picture:
        for n, pair in gs.pairs.items():
            p = w.file(w.name(n, ".png"))
            plot_mesh(pair, p)
            written.append(p)
    return written


def gear_report_summary(gs) -> dict:
    """The numbers the ``gears`` tables print, as plain data for the HTML report."""
    out = {"name": gs.name}
    for n, g in gs.gears.items():
        out[f"gear {n}"] = (
            f"z {g.teeth}{' (internal)' if g.internal else ''}, m {g.module * 1e3:g} mm, "
            f"x {g.shift:g}, r {g.pitch_radius * 1e3:.4f} mm, r_b {g.base_radius * 1e3:.4f} mm, "
            f"r_a {g.tip_radius * 1e3:.4f} mm, r_f {g.root_radius * 1e3:.4f} mm"
        )
    for n, p in gs.pairs.items():
        s = p.summary()
        out[f"pair {n}"] = (
            f"ratio {p.ratio:+.5f}, a_w {s['working_centre_distance'] * 1e3:.4f} mm, "
            f"α_w {math.degrees(s['working_pressure_angle']):.4f}°, ε_α {s['contact_ratio']:.4f}, "
            f"ε_β {s['overlap_ratio']:.4f}, backlash {s['backlash'] * 1e3:.4f} mm, "
            f"{len(p.problems())} problem(s)"
        )
    for n, (tr, w) in gs.trains.items():
        res = tr.solve(w)
        out[f"train {n}"] = (f"ratio {res.ratio:+.6g}; " if res.ratio is not None else "") + ", ".join(
            f"{s} {v * RPM:+.6g} rpm" for s, v in res.shaft_speeds.items()
        )
    for n, (pt, known) in gs.planetary.items():
        tot = pt.table(**known)["total"]
        out[f"planetary {n}"] = f"e {pt.train_value:+.6g}; " + ", ".join(
            f"{m} {tot[m] * RPM:+.6g} rpm" for m in ("sun", "planet", "ring", "arm")
        )
    for n, b in gs.bicycles.items():
        out[f"bicycle {n}"] = (
            f"chainrings {' '.join(map(str, b.chainrings))}, sprockets "
            f"{' '.join(map(str, b.sprockets))}, hubs {' '.join(f'{h:g}' for h in b.hubs)}"
        )
    return out


__all__ = ["gear_report_summary", "gear_table", "gears", "pair_table", "write_outputs"]
