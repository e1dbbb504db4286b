"""``kinematica sweep FILE -o OUT``: a design sweep in local processes or on a Dask cluster.

Thin: it loads the sweep file (:func:`~.sweep.load_sweep`), calls :func:`~.sweep.run_sweep` with a
rich progress bar and prints the Pareto front.  Errors are :class:`~kinematica.errors.KinematicaError`
subclasses; the main CLI turns them into a message and exit code 2.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Optional

import typer
from rich.console import Console
from rich.table import Table


def _fmt(v, unit):
    if isinstance(v, float):
        if unit == "rad":
            return f"{math.degrees(v):.3f}°"
        return f"{v:.5g}" + (f" {unit}" if unit else "")
    return str(v)


def register(app: typer.Typer):
    """Add the ``sweep`` command to the kinematica app."""

    @app.command("sweep")
    def sweep(
        file: Path = typer.Argument(..., help="sweep file (YAML or JSON): mechanism template, parameters, metrics"),
        out: Optional[Path] = typer.Option(None, "-o", "--out", help="results folder (default: FILE without suffix + '.sweep')"),
        scheduler: Optional[str] = typer.Option(None, "--scheduler", help="Dask scheduler address, e.g. tcp://host:8786"),
        workers: Optional[int] = typer.Option(None, "--workers", "-j", help="local processes (default: all CPUs)"),
        chunk_size: Optional[int] = typer.Option(None, "--chunk-size", help="designs per task (default: the file's)"),
        timeout: float = typer.Option(10.0, "--timeout", help="seconds to wait for the scheduler"),
        overwrite: bool = typer.Option(False, "--overwrite", help="start afresh in a folder holding other results"),
        top: int = typer.Option(10, "--top", help="rows of the Pareto front to print"),
        quiet: bool = typer.Option(False, "--quiet", "-q", help="no progress bar, print nothing but errors"),
    ):
        """Evaluate a design sweep to Parquet (resumes an interrupted run in the same folder)."""
        from .sweep import load_sweep, run_sweep

        plan = load_sweep(file)
        target = out if out is not None else file.with_suffix(".sweep")
        res = run_sweep(plan, target, workers=workers, scheduler=scheduler, chunk_size=chunk_size,
                        progress=not quiet, overwrite=overwrite, timeout=timeout)
        con = Console(quiet=quiet)
        if not con.is_terminal:
            con = Console(quiet=quiet, width=160)
        con.print(f"[bold]{plan.name}[/bold]: {res.n_designs:,} designs in {res.n_chunks} chunks "
                  f"({res.computed_chunks} computed, {res.resumed_chunks} resumed) on {res.executor}, "
                  f"{res.elapsed:.2f} s" + (f", {res.designs_per_second:,.0f} designs/s" if res.computed_chunks else ""))
        con.print(f"{res.passing:,} designs pass the filters")
        if res.front is not None:
            t = res.front
            names = ["design"] + [p.name for p in plan.parameters] + [n for n, _ in plan.objectives]
            tab = Table(title=f"Pareto front: {t.num_rows} designs"
                              + (f" (first {top})" if t.num_rows > top else ""))
            for n in names:
                tab.add_column(n, justify="right")
            for row in t.slice(0, top).to_pylist():
                tab.add_row(*(_fmt(row[n], plan.units_of(n)) for n in names))
            con.print(tab)
        con.print(f"results in [bold]{target}/[/bold] (chunks/*.parquet, pareto.parquet, summary.json)")
