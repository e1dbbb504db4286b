"""``kinematica arm FILE``: joint torques of a serial chain along a trajectory, with their parts.

FILE is an arm file (YAML/JSON), a URDF (``.urdf``), or a catalogue name (horn, scheinman,
puma560).  Thin: it loads, calls the library, writes a CSV and PNG plots.
"""

from __future__ import annotations

import importlib
from pathlib import Path
from typing import Optional

import numpy as np
import typer

from ..errors import KinematicaError

__all__ = ["register", "load_chain", "ArmCommandError"]


class ArmCommandError(KinematicaError, ValueError):
    """Bad options or tables for ``kinematica arm``."""


def load_chain(file: str):
    """A chain from an arm file, a URDF file or a catalogue name."""
    from .catalogue import CATALOGUE

    p = Path(file)
    if not p.exists() and file in CATALOGUE:
        return CATALOGUE[file]()
    if p.suffix.lower() == ".urdf":
        from .urdf import load_urdf

        return load_urdf(p)
    from .files import load_arm

    return load_arm(p)


def read_trajectory_csv(path: Path, n: int):
    """Read ``t, q1..qn, qd1..qdn, qdd1..qddn`` (t optional; header row) -> (t, q, qd, qdd)."""
    try:
        text = Path(path).read_text(encoding="utf-8").splitlines()
    except OSError as exc:
        raise ArmCommandError(f"{path}: cannot read the trajectory: {exc}") from None
    if not text:
        raise ArmCommandError(f"{path}: the trajectory table is empty")
    header = [h.strip() for h in text[0].split(",")]
    try:
        data = np.array([[float(x) for x in row.split(",")] for row in text[1:] if row.strip()], ndmin=2)
    except ValueError as exc:
        raise ArmCommandError(f"{path}: every row after the header must hold numbers: {exc}") from None
    has_t = header[0].lower() in ("t", "time")
    want = (1 if has_t else 0) + 3 * n
    if data.size == 0 or data.shape[1] != want:
        raise ArmCommandError(f"{path}: expected {want} columns ({'t, ' if has_t else ''}q1..q{n}, qd1..qd{n}, "
                              f"qdd1..qdd{n}), got {data.shape[1] if data.size else 0}")
    t = data[:, 0] if has_t else np.arange(len(data), dtype=float)
    d = data[:, 1:] if has_t else data
    return t, d[:, :n], d[:, n:2 * n], d[:, 2 * n:]


def register(app: typer.Typer) -> None:
    """Add the ``arm`` command to kinematica's typer app."""

    @app.command()
    def arm(
        file: str = typer.Argument(..., help="arm file (YAML/JSON), URDF, or catalogue name (horn, scheinman, puma560)"),
        out: Path = typer.Option(Path("out"), "-o", "--out", help="results folder"),
        trajectory: Optional[Path] = typer.Option(None, "--trajectory", "-t",
                                                  help="CSV of t, q1..qn, qd1..qdn, qdd1..qddn (SI)"),
        duration: float = typer.Option(2.0, "--duration", help="built-in trajectory duration, s"),
        steps: int = typer.Option(201, "--steps", min=2, help="samples of the built-in trajectory"),
        plots: bool = typer.Option(True, "--plots/--no-plots", help="write PNG plots"),
        symbolic: bool = typer.Option(False, "--symbolic", help="print the symbolic equations of motion"),
    ):
        """Joint torques of a serial arm along a trajectory: total, inertial, Coriolis–centrifugal, gravity."""
        from ..cli import _Exit, _fail, out_console

        try:
            chain = load_chain(file)
        except Exception as exc:  # noqa: BLE001
            _fail(exc)
        if symbolic:
            try:
                sym = importlib.import_module("kinematica.spatial.symbolic")
            except ImportError:
                sym = None
            fn = getattr(sym, "print_equations", None)
            if fn is None:
                raise _Exit(2, "--symbolic needs kinematica.spatial.symbolic.print_equations(chain), "
                               "which is not available in this installation")
            try:
                text = fn(chain)
            except Exception as exc:  # noqa: BLE001
                _fail(exc)
            if isinstance(text, str):
                print(text)
            return
        try:
            if trajectory is not None:
                t, q, qd, qdd = read_trajectory_csv(trajectory, chain.n)
            else:
                from .simulation import quintic_trajectory

                t = np.linspace(0.0, duration, steps)
                q, qd, qdd = quintic_trajectory(np.zeros(chain.n), np.full(chain.n, np.pi / 4), duration)(t)
            from .dynamics import torque_components

            comp = torque_components(chain, q, qd, qdd)
        except Exception as exc:  # noqa: BLE001
            _fail(exc)
        out.mkdir(parents=True, exist_ok=True)
        names = chain.joint_names
        cols = {"t": t}
        for k, nm in enumerate(names):
            cols[f"q_{nm}"], cols[f"qd_{nm}"], cols[f"qdd_{nm}"] = q[:, k], qd[:, k], qdd[:, k]
        for part in ("total", "inertial", "coriolis", "gravity"):
            for k, nm in enumerate(names):
                cols[f"tau_{part}_{nm}"] = getattr(comp, part)[:, k]
        table = np.column_stack(list(cols.values()))
        np.savetxt(out / "torques.csv", table, delimiter=",", header=",".join(cols), comments="", fmt="%.12g")
        files = [out / "torques.csv"]
        if plots:
            import matplotlib

            matplotlib.use("Agg")
            import matplotlib.pyplot as plt

            fig, ax = plt.subplots(figsize=(7, 4))
            for k, nm in enumerate(names):
                ax.plot(t, comp.total[:, k], label=nm)
            ax.set_xlabel("t [s]")
            ax.set_ylabel("torque [N m or N]")
            ax.set_title(chain.name)
            ax.legend()
            fig.tight_layout()
            fig.savefig(out / "torques.png", dpi=100)
            plt.close(fig)
            fig, axs = plt.subplots(chain.n, 1, figsize=(7, 2.2 * chain.n), sharex=True, squeeze=False)
            for k, nm in enumerate(names):
                a = axs[k, 0]
                for part in ("total", "inertial", "coriolis", "gravity"):
                    a.plot(t, getattr(comp, part)[:, k], label=part, lw=2 if part == "total" else 1)
                a.set_ylabel(nm)
            axs[0, 0].legend(fontsize=7, ncol=4)
            axs[-1, 0].set_xlabel("t [s]")
            fig.tight_layout()
            fig.savefig(out / "torque_components.png", dpi=100)
            plt.close(fig)
            files += [out / "torques.png", out / "torque_components.png"]
        peak = np.abs(comp.total).max(axis=0)
        from ..report.document import write_simple_report

        rsum = {"arm": chain.name, "file": str(file), "joints": chain.n, "samples": len(t),
                "duration [s]": float(t[-1] - t[0]),
                "trajectory": str(trajectory) if trajectory is not None else "built-in quintic, 0 → π/4 per joint"}
        for part in ("total", "inertial", "coriolis", "gravity"):
            pk = np.abs(getattr(comp, part)).max(axis=0)
            for nm, p in zip(names, pk):
                rsum[f"peak |τ {part}| {nm} [N m or N]"] = float(p)
        notes = [] if plots else ["plots were not drawn (--no-plots)"]
        files.append(write_simple_report(out / "report.html", f"Arm: {chain.name}", rsum,
                                         [f for f in files if f.suffix == ".png"], notes))
        out_console.print(f"{chain.name}: {len(t)} samples; peak |torque| "
                          + ", ".join(f"{nm} {p:.4g}" for nm, p in zip(names, peak)), highlight=False)
        out_console.print("wrote " + ", ".join(str(f) for f in files), highlight=False)
