"""The command line: parses files and arguments, calls the library, prints and writes.

Exit codes: 0 success; 1 results written but some samples could not be
assembled; 2 bad input (file, model, drivers, options); 3 numerical failure
with nothing written; 4 internal error.
"""

from __future__ import annotations

import json
import shutil
import sys
import tempfile
from pathlib import Path
from typing import List, Optional

import numpy as np
import typer
from rich.console import Console
from rich.table import Table

from .errors import AssemblyError, KinematicaError, MechanismFileError, MobilityError, ModelError
from .report.text import design_lines as _design_lines  # shared with the HTML report
from .report.text import force_lines as _force_lines
from .report.text import summary_text as _summary_text

app = typer.Typer(add_completion=False, no_args_is_help=True, pretty_exceptions_enable=False,
                  help="kinematica: kinematic analysis of planar mechanisms.")
out_console = Console()
err_console = Console(stderr=True)

EXIT_PARTIAL, EXIT_INPUT, EXIT_NUMERIC, EXIT_INTERNAL = 1, 2, 3, 4


class _Exit(Exception):
    def __init__(self, code, message):
        self.code, self.message = code, message


def _fail(exc: Exception):
    if isinstance(exc, (MechanismFileError, ModelError, MobilityError)):
        raise _Exit(EXIT_INPUT, str(exc))
    if isinstance(exc, AssemblyError):
        raise _Exit(EXIT_NUMERIC, str(exc))
    if isinstance(exc, KinematicaError):
        raise _Exit(EXIT_INPUT, str(exc))
    raise exc


def _parse_assembly(items: list[str]) -> dict:
    out = {}
    for it in items or []:
        if "=" not in it:
            raise _Exit(EXIT_INPUT, f"--assembly expects JOINT=as_sketched|mirrored, got {it!r}")
        k, v = it.split("=", 1)
        if v not in ("as_sketched", "mirrored"):
            raise _Exit(EXIT_INPUT, f"--assembly {k}: choose as_sketched or mirrored, got {v!r}")
        out[k] = v
    return out


@app.command()
def analyze(
    file: Path = typer.Argument(..., help="mechanism file (YAML or JSON)"),
    out: Path = typer.Option(Path("out"), "-o", "--out", help="results folder (created or updated)"),
    steps: Optional[int] = typer.Option(None, "--steps", min=2, help="samples over the sweep"),
    method: str = typer.Option("auto", "--method", help="auto, dyads or newton"),
    assembly: List[str] = typer.Option([], "--assembly", help="JOINT=mirrored to flip a dyad's assembly mode"),
    plots: bool = typer.Option(True, "--plots/--no-plots", help="write PNG plots"),
    html_report: bool = typer.Option(True, "--report/--no-report",
                                help="write report.html, diagram.png/svg and animation.gif"),
    frames: int = typer.Option(36, "--frames", min=1, help="frames of animation.gif"),
    quiet: bool = typer.Option(False, "--quiet", "-q", help="print nothing but errors"),
    as_json: bool = typer.Option(False, "--json", help="print the summary as JSON on stdout"),
):
    """Solve a mechanism over a full input cycle; write a table, a summary, plots and an HTML report."""
    from .kinematics import solve_sweep
    from .kinematics.summary import summarize
    from .model import load_mechanism

    try:
        mech = load_mechanism(file)
        with _progress(quiet or as_json) as report:
            res = solve_sweep(mech, steps=steps, method=method, assembly=_parse_assembly(assembly),
                              progress=report)
    except Exception as exc:  # noqa: BLE001 - every library error becomes a message
        _fail(exc)
    if not np.any(res.status < 2):
        raise _Exit(EXIT_NUMERIC, f"{file}: nothing could be assembled: {res.message}")
    summary = summarize(res)
    summary["file"] = str(file)
    forces = None
    from .dynamics import force_summary, has_mass_properties, inverse_dynamics

    if has_mass_properties(mech):  # masses given: forces and the input torque too
        try:
            forces = inverse_dynamics(res)
        except Exception as exc:  # noqa: BLE001
            _fail(exc)
        summary["forces"] = force_summary(forces)
    _write_outputs(out, res, summary, plots, forces, report=html_report, frames=frames)
    if as_json:
        print(json.dumps(summary, indent=2, default=float))
    elif not quiet:
        _print_summary(summary, out)
    if not res.success:
        _error(res.message, "warning")
        raise _Exit(EXIT_PARTIAL, "")


class _progress:
    """A rich progress bar on stderr for sweeps that report their progress (Newton sweeps)."""

    def __init__(self, quiet: bool, label: str = "solving"):
        self.quiet, self.label, self.bar, self.task = quiet, label, None, None

    def __enter__(self):
        return self.update

    def update(self, done, total):
        if self.quiet:
            return
        if self.bar is None:
            from rich.progress import BarColumn, Progress, TextColumn, TimeRemainingColumn

            self.bar = Progress(TextColumn(self.label), BarColumn(), TextColumn("{task.completed}/{task.total}"),
                                TimeRemainingColumn(), console=err_console, transient=True)
            self.bar.start()
            self.task = self.bar.add_task("sweep", total=total)
        self.bar.update(self.task, completed=done)

    def __exit__(self, *exc):
        if self.bar is not None:
            self.bar.stop()
        return False


def _write_outputs(out: Path, res, summary, plots: bool, forces=None, report: bool = False, frames: int = 36):
    """Write everything into a temporary folder first, then move the files into *out*.

    A failure on the way leaves *out* exactly as it was.
    """
    from .report import write_animation, write_diagram, write_force_plots, write_plots, write_report, write_table

    out = Path(out)
    parent = out.resolve().parent
    parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=f".{out.name}.", dir=parent))
    try:
        files = write_table(res, tmp, forces.columns() if forces is not None else None)
        (tmp / "summary.json").write_text(json.dumps(summary, indent=2, default=float) + "\n", encoding="utf-8")
        (tmp / "summary.txt").write_text(_summary_text(summary) + "\n", encoding="utf-8")
        files += [tmp / "summary.json", tmp / "summary.txt"]
        if plots:
            files += write_plots(res, tmp)
            if forces is not None:
                files += write_force_plots(forces, tmp)
        if report:
            mech = res.mechanism
            for name in ("diagram.png", "diagram.svg"):
                write_diagram(mech, tmp / name, res)
                files.append(tmp / name)
            anim = write_animation(res, tmp / "animation.gif", frames=frames)
            files.append(anim.path)
            pngs = {f.name: f.read_bytes() for f in files if f.suffix == ".png" and f.name != "diagram.png"} or None
            files.append(write_report(res, tmp / "report.html", summary, forces, plot_pngs=pngs))
        out.mkdir(parents=True, exist_ok=True)
        for f in files:
            f.replace(out / f.name)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def _print_summary(s: dict, out: Path):
    m = s["mobility"]
    out_console.print(f"[bold]{s['mechanism']}[/]  mobility {m['numerical']} (Gruebler {m['gruebler']})"
                      + (f" — {m['explanation']}" if m["explanation"] else ""))
    out_console.print(f"solver {s['method']}, assembly "
                      + (", ".join(f"{k}: {v}" for k, v in s["assembly"].items()) or "as sketched")
                      + f"; {s['assembled']}/{s['samples']} samples assembled")
    for p in s["singular_positions"]:
        ins = ", ".join(f"{k[:-4]} = {v:.4g}°" for k, v in p.items() if k.endswith("_deg"))
        out_console.print(f"  [yellow]{p['kind']}[/] at t = {p['t']:.4g} s ({ins})")
    for line in _design_lines(s) + _force_lines(s):
        out_console.print("  " + line, highlight=False)
    tab = Table(title="ranges over the sweep", show_lines=False)
    for col in ("body", "angle [deg]", "ω [rad/s]", "α [rad/s²]"):
        tab.add_column(col, justify="right" if col != "body" else "left")
    for name, b in s["bodies"].items():
        tab.add_row(name, f"{b['angle_deg'][0]:.2f} … {b['angle_deg'][1]:.2f}",
                    f"{b['omega'][0]:.4g} … {b['omega'][1]:.4g}", f"{b['alpha'][0]:.4g} … {b['alpha'][1]:.4g}")
    out_console.print(tab)
    tab = Table(title="named points")
    for col in ("point", "x [m]", "y [m]", "|v| max [m/s]", "|a| max [m/s²]"):
        tab.add_column(col, justify="right" if col != "point" else "left")
    for name, p in s["points"].items():
        tab.add_row(name, f"{p['x'][0]:.4g} … {p['x'][1]:.4g}", f"{p['y'][0]:.4g} … {p['y'][1]:.4g}",
                    f"{p['max_speed']:.4g}", f"{p['max_acceleration']:.4g}")
    out_console.print(tab)
    out_console.print(f"results written to [bold]{out}/[/]")


def _simulation_plots(res, cols: dict, folder: Path) -> list:
    """Draw the body angles and the energy against time into *folder* (PNG, matplotlib Agg)."""
    from .report.diagram import _pyplot

    plt = _pyplot()
    t = np.asarray(res.t, dtype=float)
    fig, ax = plt.subplots(figsize=(7, 4))
    for name, v in cols.items():
        if name.endswith(".angle [rad]"):
            ax.plot(t, np.degrees(np.asarray(v, dtype=float)), label=name[:-len(".angle [rad]")])
    ax.set_xlabel("t [s]")
    ax.set_ylabel("body angle [deg]")
    ax.set_title("body angles")
    ax.grid(alpha=0.3)
    if ax.lines:
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(folder / "angles.png", dpi=100)
    plt.close(fig)
    fig, ax = plt.subplots(figsize=(7, 4))
    ax.plot(t, res.kinetic_energy, label="kinetic T")
    ax.plot(t, res.potential_energy, label="potential V")
    ax.plot(t, res.energy, label="total T + V", lw=2)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("energy [J]")
    ax.set_title("energy")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(folder / "energy.png", dpi=100)
    plt.close(fig)
    return [folder / "angles.png", folder / "energy.png"]


@app.command()
def simulate(
    file: Path = typer.Argument(..., help="mechanism file with masses (YAML or JSON)"),
    t_end: float = typer.Option(..., "--t-end", help="final time, s"),
    out: Path = typer.Option(Path("out"), "-o", "--out", help="results folder (created or updated)"),
    effort: List[str] = typer.Option([], "--effort", help="DRIVER=VALUE: a constant torque (N·m) or force (N)"),
    method: str = typer.Option("DOP853", "--method", help="DOP853, RK45, Radau, BDF or LSODA"),
    rtol: float = typer.Option(1e-10, "--rtol"),
    atol: float = typer.Option(1e-12, "--atol"),
    samples: int = typer.Option(401, "--samples", min=2, help="output samples"),
    quiet: bool = typer.Option(False, "--quiet", "-q"),
):
    """Simulate the motion under given efforts (drivers become actuators) from the sketch at rest."""
    from .dynamics import simulate as run
    from .model import load_mechanism
    from .units import UnitError, parse_quantity

    efforts = {}
    for item in effort:
        if "=" not in item:
            raise _Exit(EXIT_INPUT, f"--effort expects DRIVER=VALUE, got {item!r}")
        k, v = item.split("=", 1)
        try:
            efforts[k] = float(v)
        except ValueError:
            try:
                efforts[k] = parse_quantity(v, "torque")
            except UnitError:
                try:
                    efforts[k] = parse_quantity(v, "force")
                except UnitError as exc:
                    raise _Exit(EXIT_INPUT, f"--effort {k}: {exc}") from None
    if not t_end > 0:
        raise _Exit(EXIT_INPUT, f"--t-end must be positive, got {t_end}")
    try:
        mech = load_mechanism(file)
        unknown = set(efforts) - {d.name for d in mech.drivers}
        if unknown:
            raise _Exit(EXIT_INPUT, f"--effort names no driver: {', '.join(sorted(unknown))} (drivers: "
                                    f"{', '.join(d.name for d in mech.drivers) or 'none'})")
        with _progress(quiet, "simulating") as report:
            res = run(mech, t_end, efforts=efforts, method=method, rtol=rtol, atol=atol,
                      t_eval=np.linspace(0.0, t_end, samples),
                      progress=lambda t, T: report(round(1000 * t / T), 1000))
    except _Exit:
        raise
    except Exception as exc:  # noqa: BLE001
        _fail(exc)
    out = Path(out)
    parent = out.resolve().parent
    parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=f".{out.name}.", dir=parent))
    try:
        cols = res.columns()
        names = list(cols)
        import csv

        with open(tmp / "simulation.csv", "w", newline="", encoding="utf-8") as fh:
            w = csv.writer(fh)
            w.writerow(names)
            for row in np.column_stack([np.asarray(cols[n], dtype=float) for n in names]):
                w.writerow(["" if not np.isfinite(v) else repr(float(v)) for v in row])
        summary = {"file": str(file), "t_end": t_end, "success": bool(res.success), "message": res.message,
                   "steps": int(res.n_steps), "max_constraint_violation": float(np.nanmax(res.constraint_violation)),
                   "energy": {"initial": float(res.energy[0]), "final": float(res.energy[-1])},
                   "singular_passages": [float(x) for x in res.singular_passages]}
        (tmp / "summary.json").write_text(json.dumps(summary, indent=2) + "\n", encoding="utf-8")
        images = _simulation_plots(res, cols, tmp)
        from .report.document import write_simple_report

        rsum = {"mechanism": mech.name, **summary,
                "efforts": ", ".join(f"{k} = {v:.6g}" for k, v in efforts.items()) or "none", "method": method}
        write_simple_report(tmp / "report.html", f"Simulation: {mech.name}", rsum, images,
                            [f"{len(res.t)} samples from t = 0 to {t_end:g} s, starting from the sketch at rest"])
        out.mkdir(parents=True, exist_ok=True)
        for f in (tmp / "simulation.csv", tmp / "summary.json", *images, tmp / "report.html"):
            f.replace(out / f.name)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    if not quiet:
        out_console.print(f"{mech.name}: {res.message}; {res.n_steps} steps, constraint violation ≤ "
                          f"{summary['max_constraint_violation']:.2g}; results written to {out}/", highlight=False)
    if not res.success:
        raise _Exit(EXIT_NUMERIC if res.status < 0 else 0, "" if res.status >= 0 else res.message)


@app.command()
def check(file: Path = typer.Argument(..., help="mechanism file (YAML or JSON)")):
    """Validate a mechanism file and report every problem at once, with its mobility."""
    from .kinematics import check_drivers, dyad_plan, mobility
    from .model import load_mechanism

    try:
        mech = load_mechanism(file)
        mob = mobility(mech)
        check_drivers(mech)
    except Exception as exc:  # noqa: BLE001
        _fail(exc)
    from .kinematics.sweep import classic_description

    plan = dyad_plan(mech)
    classic = classic_description(mech)
    out_console.print(f"{file}: OK — {mech.name!r}: {mech.n_bodies} bodies, {len(mech.joints)} joint "
                      f"elements, {len(mech.drivers)} driver(s); mobility {mob.numerical} "
                      f"(Gruebler {mob.gruebler})"
                      + (f" — {mob.explanation}" if mob.explanation else ""))
    if classic is not None:
        solver = f"the closed form of the {classic.kind.replace('_', '-')} ({classic.branch} branch)"
    elif plan is not None:
        solver = "closed-form dyads (" + ", ".join(g.kind for g in plan.groups) + ")"
    else:
        solver = "Newton–Raphson (the topology does not decompose into dyads)"
    out_console.print("solver: " + solver)


@app.command()
def schema():
    """Print the JSON Schema of mechanism files."""
    from .model.spec import MechanismSpec

    print(json.dumps(MechanismSpec.model_json_schema(), indent=2))


@app.command()
def catalogue(
    name: Optional[str] = typer.Argument(None, help="a catalogue mechanism to write out"),
    out: Optional[Path] = typer.Option(None, "-o", "--out", help="file to write (YAML or JSON)"),
):
    """List the catalogue of classic mechanisms, or write one as a mechanism file."""
    from .model import catalogue as cat
    from .model import dumps_mechanism, save_mechanism

    if name is None:
        for k, f in cat.CATALOGUE.items():
            out_console.print(f"{k:24s} {(f.__doc__ or '').strip().splitlines()[0]}")
        return
    if name not in cat.CATALOGUE:
        raise _Exit(EXIT_INPUT, f"no catalogue mechanism {name!r}; choose one of {', '.join(cat.CATALOGUE)}")
    mech = cat.CATALOGUE[name]()
    if out is None:
        print(dumps_mechanism(mech), end="")
    else:
        save_mechanism(mech, out)
        out_console.print(f"wrote {out}")


EXAMPLE_SUFFIXES = (".yaml", ".yml", ".json", ".urdf")


def _examples_folder() -> Path:
    """The bundled examples: ``kinematica/examples_data`` (a link to the repository's
    ``examples/`` in a checkout, a copy in a wheel), else the repository's ``examples/``."""
    here = Path(__file__).resolve().parent
    for folder in (here / "examples_data", here.parents[1] / "examples"):
        if folder.is_dir():
            return folder
    raise _Exit(EXIT_INTERNAL, f"the bundled examples are missing (looked in {here / 'examples_data'})")


def _example_files(folder: Path) -> list[Path]:
    return sorted(p for p in folder.rglob("*") if p.is_file() and p.suffix in EXAMPLE_SUFFIXES)


def _example_title(path: Path) -> str:
    """The first comment line of an example file, else its name field."""
    for line in path.read_text(encoding="utf-8").splitlines()[:5]:
        if line.startswith("#"):
            return line.lstrip("# ").strip()
        if line.startswith("name:"):
            return line[5:].strip()
    return ""


@app.command()
def examples(
    names: List[str] = typer.Argument(None, help="examples to copy (as listed); all when none is given"),
    out: Optional[Path] = typer.Option(None, "-o", "--out", help="folder to copy them into"),
):
    """List the bundled example files, or copy them (keeping their folders) into a folder."""
    folder = _examples_folder()
    files = {p.relative_to(folder).as_posix(): p for p in _example_files(folder)}
    if out is None and not names:
        for rel, p in files.items():
            print(f"{rel:36s} {_example_title(p)}")
        return
    if out is None:
        raise _Exit(EXIT_INPUT, "give -o FOLDER to copy examples into")
    chosen = []
    for n in names or list(files):
        key = n if n in files else next((k for k in files if Path(k).stem == n or Path(k).name == n), None)
        if key is None:
            raise _Exit(EXIT_INPUT, f"no bundled example {n!r}; `kinematica examples` lists them")
        chosen.append(key)
    for key in chosen:
        dest = Path(out) / key
        dest.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(files[key], dest)
    out_console.print(f"copied {len(chosen)} example(s) into {out}/", highlight=False)


#: domain packages whose ``cli.register(app)`` adds their commands (cams, gears, spatial arms, ...)
_DOMAIN_COMMANDS: tuple[str, ...] = ("kinematica.cams.cli", "kinematica.spatial.cli", "kinematica.gears.cli",
                                     "kinematica.synthesis.sweep_cli", "kinematica.synthesis.cli")


def _register_domain_commands():
    import importlib

    for name in _DOMAIN_COMMANDS:
        importlib.import_module(name).register(app)


def _error(message: str, label: str = "error"):
    """Print a message on stderr; its text is never read as rich markup."""
    from rich.text import Text

    err_console.print(Text.assemble((f"{label}: ", "bold red"), message), highlight=False, soft_wrap=True)


def main(argv=None) -> int:
    """Entry point of the ``kinematica`` console script; returns the exit code."""
    try:
        app(args=argv, standalone_mode=True, prog_name="kinematica")
    except SystemExit as e:  # typer's own exit: --help, usage errors (code 2)
        return e.code if isinstance(e.code, int) else (0 if e.code is None else EXIT_INPUT)
    except _Exit as e:
        if e.message:
            _error(e.message)
        return e.code
    except KinematicaError as e:  # raised outside a command's own handling
        _error(str(e))
        return EXIT_INPUT
    except KeyboardInterrupt:
        return 130
    except Exception as e:  # noqa: BLE001 - the user gets a message, not a traceback
        _error(f"{type(e).__name__}: {e}\nplease report this with the mechanism file", "internal error")
        return EXIT_INTERNAL
    return 0


# after every definition above, so that domain packages can import the helpers they share
_register_domain_commands()


if __name__ == "__main__":
    sys.exit(main())


def entry():
    """Console-script wrapper: exits with :func:`main`'s code."""
    sys.exit(main())
