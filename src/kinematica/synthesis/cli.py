"""``kinematica synth``: function, motion and path generation from the command line.

Thin: it reads the options or a small YAML/JSON problem file, calls
:mod:`kinematica.synthesis`, prints the design and writes ``mechanism.yaml`` (the best
design, :func:`kinematica.save_mechanism`), ``summary.json`` and a PNG picture into
``-o OUT``.  Errors are :class:`~kinematica.errors.KinematicaError` subclasses; the main
CLI turns them into a message and exit code 2.

Problem files (lengths in m and angles in deg unless a unit is given, e.g. ``"30 mm"``)::

    # motion: 2 poses + circle_points + centres_near; 3 poses + circle_points or centre_points;
    #         4 poses + beta2: [b_crank, b_rocker] (deg) [+ solution: [0, 1]]; 5 poses [+ burmester: [i, j]]
    poses: [[0, 0, 0], [0.4, 0.1, 20], [0.7, 0.35, 45]]
    circle_points: [[-0.1, -0.2], [0.3, -0.15]]

    # path
    targets: [[0, 0], [0.2, 0.1], ...]
    timing: [0, 30, 60, ...]          # optional crank rotations, deg
    pivot_regions: {O2: [[-1, 0], [-1, 0]], O4: [[0, 1], [-1, 0]]}
    grashof: crank-rocker              # optional, see kinematica.synthesis.path.GRASHOF_TYPES
    min_transmission: 30               # deg, optional
    max_length_ratio: 6                # optional
    popsize: 15
    maxiter: 600
    seed: 0
    tol: 0.001                         # m
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import typer

from .design import SynthesisError


def _L(v, what):
    from ..units import parse_quantity

    try:
        return parse_quantity(v, "length")
    except Exception as exc:  # noqa: BLE001
        raise SynthesisError(f"{what}: {exc}") from None


def _A(v, what):
    from ..units import parse_quantity

    try:
        return parse_quantity(v, "angle", "deg")
    except Exception as exc:  # noqa: BLE001
        raise SynthesisError(f"{what}: {exc}") from None


def _read(file: Path) -> dict:
    from ruamel.yaml import YAML

    if not file.exists():
        raise SynthesisError(f"{file}: no such file")
    try:
        data = YAML(typ="safe").load(file.read_text())
    except Exception as exc:  # noqa: BLE001
        raise SynthesisError(f"{file}: cannot be read as YAML or JSON: {exc}") from None
    if not isinstance(data, dict):
        raise SynthesisError(f"{file}: expected a mapping of problem fields at the top level")
    return data


def _points(data, key, file, n=None):
    v = data.get(key)
    if v is None:
        return None
    try:
        pts = [[_L(p[0], f"{file}: {key}[{i}]"), _L(p[1], f"{file}: {key}[{i}]")] for i, p in enumerate(v)]
    except (TypeError, IndexError, KeyError):
        raise SynthesisError(f"{file}: {key} must be a list of [x, y] points") from None
    if n is not None and len(pts) != n:
        raise SynthesisError(f"{file}: {key} must give {n} points, got {len(pts)}")
    return pts


def _write(out: Path, design, summary: dict, picture):
    from ..model import save_mechanism

    out.mkdir(parents=True, exist_ok=True)
    save_mechanism(design.mechanism(summary.get("name", "synthesised design")), out / "mechanism.yaml")
    (out / "summary.json").write_text(json.dumps(summary, indent=2, default=float))
    picture(out)


def _print(con, title, rows):
    from rich.table import Table

    t = Table(title=title)
    t.add_column("quantity")
    t.add_column("value", justify="right")
    for k, v in rows:
        t.add_row(k, v if isinstance(v, str) else f"{v:.6g}")
    con.print(t)


def _design_rows(d):
    return [("ground |O2O4|, m", d.ground), ("crank, m", d.crank), ("coupler, m", d.coupler),
            ("rocker, m", d.rocker), ("O2, m", f"({d.O2[0]:.6g}, {d.O2[1]:.6g})"),
            ("O4, m", f"({d.O4[0]:.6g}, {d.O4[1]:.6g})"), ("branch", d.branch), ("Grashof", d.classify().kind)]


def register(app: typer.Typer):
    """Add the ``synth`` command group (function, motion, path) to the kinematica app."""
    from rich.console import Console

    synth = typer.Typer(no_args_is_help=True, help="Synthesis: function, motion and path generation.")
    app.add_typer(synth, name="synth")

    @synth.command("function")
    def function(
        f: str = typer.Option(..., "--f", help="y = f(x), e.g. 'log10(x)'"),
        x: tuple[float, float] = typer.Option(..., "--x", help="range of x: start end"),
        theta2: tuple[float, float] = typer.Option(..., "--theta2", help="crank angles at start and end, deg"),
        theta4: tuple[float, float] | None = typer.Option(None, "--theta4",
                                                             help="rocker angles at start and end, deg (four-bar)"),
        slider: tuple[float, float] | None = typer.Option(None, "--slider",
                                                             help="slider positions at start and end, m (slider-crank)"),
        points: int = typer.Option(3, "--points", "-n", help="Chebyshev precision points (3: exact)"),
        ground: float = typer.Option(1.0, "--ground", help="ground length |O2O4|, m (four-bar)"),
        out: Path = typer.Option(Path("synth-out"), "-o", "--out", help="folder for mechanism.yaml and PNG"),
        quiet: bool = typer.Option(False, "--quiet", "-q"),
    ):
        """Function generation (Freudenstein): a four-bar (--theta4) or slider-crank (--slider)."""
        from .function import four_bar_function, slider_crank_function
        from .plots import plot_structural_error

        r = math.radians
        if (theta4 is None) == (slider is None):
            raise SynthesisError("give --theta4 (four-bar) or --slider (slider-crank), one of the two")
        if theta4 is not None:
            fs = four_bar_function(f, x, (r(theta2[0]), r(theta2[1])), (r(theta4[0]), r(theta4[1])),
                                   n_points=points, ground=ground)
        else:
            fs = slider_crank_function(f, x, (r(theta2[0]), r(theta2[1])), slider, n_points=points)
        summary = {"name": f"function generator for {f}", **fs.summary()}
        _write(out, fs.design, summary, lambda o: plot_structural_error(fs, o / "structural_error.png"))
        con = Console(quiet=quiet)
        d = fs.design
        rows = [("K1, K2, K3", ", ".join(f"{k:.6g}" for k in fs.K)),
                ("precision points x", ", ".join(f"{v:.6g}" for v in fs.x_points))]
        rows += _design_rows(d) if fs.kind == "four_bar" else [("crank, m", d.crank), ("rod, m", d.rod),
                                                                 ("offset, m", d.offset), ("branch", d.branch)]
        rows.append(("max |structural error| (y)", summary["max_structural_error"]))
        if fs.defects is not None:
            rows.append(("defects", fs.defects.summary()))
        _print(con, f"function generator, y = {f}", rows)
        con.print(f"wrote {out / 'mechanism.yaml'}, {out / 'structural_error.png'}")

    @synth.command("motion")
    def motion(
        file: Path = typer.Argument(..., help="problem file: poses and free choices"),
        out: Path = typer.Option(Path("synth-out"), "-o", "--out"),
        quiet: bool = typer.Option(False, "--quiet", "-q"),
    ):
        """Motion generation through 2 to 5 coupler poses."""
        import numpy as np

        from . import motion as M
        from .plots import plot_burmester, plot_coupler_curve

        data = _read(file)
        raw = data.get("poses")
        if not isinstance(raw, list):
            raise SynthesisError(f"{file}: 'poses' must be a list of [x, y, angle] rows")
        try:
            poses = np.array([[_L(p[0], f"{file}: poses[{i}]"), _L(p[1], f"{file}: poses[{i}]"),
                               _A(p[2], f"{file}: poses[{i}]")] for i, p in enumerate(raw)])
        except (TypeError, IndexError, KeyError):
            raise SynthesisError(f"{file}: each pose must be [x, y, angle]") from None
        n = len(poses)
        _extra, curves, bp = None, None, None
        if n == 2:
            cp, cn = _points(data, "circle_points", file, 2), _points(data, "centres_near", file, 2)
            if cp is None or cn is None:
                raise SynthesisError(f"{file}: two poses need circle_points and centres_near (two points each)")
            ms = M.two_position(poses, cp, cn)
        elif n == 3:
            ms = M.three_position(poses, circle_points=_points(data, "circle_points", file, 2),
                                  centre_points=_points(data, "centre_points", file, 2))
        elif n == 4:
            b = data.get("beta2")
            if not isinstance(b, list) or len(b) != 2:
                raise SynthesisError(f"{file}: four poses need beta2: [crank dyad, rocker dyad] (deg), the "
                                     "parameters on the Burmester curves")
            sol = data.get("solution", [0, 0])
            curves = M.burmester_curves(poses)
            d1 = curves.dyad(_A(b[0], f"{file}: beta2[0]"), int(sol[0]))
            d2 = curves.dyad(_A(b[1], f"{file}: beta2[1]"), int(sol[1]))
            ms = M.motion_four_bar(poses, d1, d2)
        elif n == 5:
            bp = M.burmester_points(poses)
            if len(bp) < 2:
                raise SynthesisError(f"{file}: these five poses have {len(bp)} Burmester point(s); a four-bar needs 2")
            i, j = data.get("burmester", [0, 1])
            ms = M.motion_four_bar(poses, bp[int(i)], bp[int(j)])
        else:
            raise SynthesisError(f"{file}: motion generation takes 2 to 5 poses, got {n}")

        def picture(o):
            plot_coupler_curve(ms.design, o / "coupler_curve.png", poses=poses, theta=ms.input_angles,
                               title=f"motion generation, {n} poses: {ms.defects.summary()}")
            if curves is not None:
                plot_burmester(curves, o / "burmester.png")

        summary = {"name": f"motion generator ({n} poses)", "lengths": ms.design.lengths, "O2": ms.design.O2,
                   "O4": ms.design.O4, "branch": ms.design.branch, "defects": ms.defects.to_dict(),
                   "input_angles_deg": [math.degrees(v) for v in ms.input_angles]}
        _write(out, ms.design, summary, picture)
        con = Console(quiet=quiet)
        _print(con, f"motion generator, {n} poses", _design_rows(ms.design) + [("defects", ms.defects.summary())])
        con.print(f"wrote {out / 'mechanism.yaml'}, {out / 'coupler_curve.png'}")

    @synth.command("path")
    def path(
        file: Path = typer.Argument(..., help="problem file: targets, timing, constraints"),
        out: Path = typer.Option(Path("synth-out"), "-o", "--out"),
        quiet: bool = typer.Option(False, "--quiet", "-q"),
    ):
        """Path generation by differential evolution over the batched closed form."""
        from .path import path_four_bar
        from .plots import plot_coupler_curve

        data = _read(file)
        T = _points(data, "targets", file)
        if T is None:
            raise SynthesisError(f"{file}: 'targets' (a list of [x, y] points) is required")
        tm = data.get("timing")
        timing = None if tm is None else [_A(v, f"{file}: timing") for v in tm]
        regs = {}
        for k, v in (data.get("pivot_regions") or {}).items():
            try:
                regs[k] = tuple((_L(r[0], f"{file}: pivot_regions.{k}"), _L(r[1], f"{file}: pivot_regions.{k}"))
                                for r in v)
            except (TypeError, IndexError):
                raise SynthesisError(f"{file}: pivot_regions.{k} must be [[x_min, x_max], [y_min, y_max]]") from None
        mt = data.get("min_transmission")
        known = {"targets", "timing", "pivot_regions", "grashof", "min_transmission", "max_length_ratio", "popsize",
                 "maxiter", "seed", "samples", "tol", "length_bounds", "ordered"}
        unknown = set(data) - known
        if unknown:
            raise SynthesisError(f"{file}: unknown fields {', '.join(sorted(unknown))}; known: {', '.join(sorted(known))}")
        lbv = data.get("length_bounds")
        res = path_four_bar(T, timing=timing, pivot_regions=regs or None, grashof=data.get("grashof"),
                            min_transmission=None if mt is None else _A(mt, f"{file}: min_transmission"),
                            max_length_ratio=data.get("max_length_ratio"), popsize=int(data.get("popsize", 15)),
                            maxiter=int(data.get("maxiter", 600)), seed=data.get("seed", 0),
                            samples=int(data.get("samples", 40 if timing is None else 20)),
                            tol=float(data.get("tol", 1e-3)), ordered=bool(data.get("ordered", True)),
                            length_bounds=None if lbv is None else [_L(v, f"{file}: length_bounds") for v in lbv])
        summary = {"name": "path generator", "lengths": res.design.lengths, "O2": res.design.O2, "O4": res.design.O4,
                   "coupler_point": res.design.coupler_point, "branch": res.design.branch,
                   "errors": res.errors.tolist(), "max_error": res.max_error, "success": res.success,
                   "message": res.message, "constraints": res.constraints, "defects": res.defects.to_dict()}
        _write(out, res.design, summary,
               lambda o: plot_coupler_curve(res.design, o / "coupler_curve.png", targets=res.targets,
                                            theta=res.input_angles,
                                            title=f"path generation: max error {res.max_error:.3g} m"))
        con = Console(quiet=quiet)
        _print(con, "path generator", _design_rows(res.design) + [("max error, m", res.max_error),
                                                                   ("defects", res.defects.summary())])
        con.print(f"wrote {out / 'mechanism.yaml'}, {out / 'coupler_curve.png'}")
        if not res.success:
            Console(stderr=True).print(f"warning: {res.message}", highlight=False, markup=False)
            raise typer.Exit(code=1)
