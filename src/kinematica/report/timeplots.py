"""Plots against time for the simulation and serial-arm commands (matplotlib Agg, PNG)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .diagram import _pyplot

__all__ = ["write_simulation_plots", "write_torque_plots"]


def write_simulation_plots(res, columns: dict, folder) -> list[Path]:
    """``angles.png`` (body angles, deg) and ``energy.png`` (T, V, T + V) of a simulation into *folder*."""
    plt = _pyplot()
    folder = Path(folder)
    t = np.asarray(res.t, dtype=float)
    fig, ax = plt.subplots(figsize=(7, 4))
    for name, v in columns.items():
        if name.endswith(".angle [rad]"):
            ax.plot(t, np.degrees(np.asarray(v, dtype=float)), label=name[: -len(".angle [rad]")])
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


def write_torque_plots(t, components, joint_names, title: str, folder) -> list[Path]:
    """``torques.png`` (total torque of each joint) and ``torque_components.png`` (total, inertial,
    Coriolis–centrifugal and gravity parts, one axis per joint) into *folder*."""
    plt = _pyplot()
    folder = Path(folder)
    n = len(joint_names)
    fig, ax = plt.subplots(figsize=(7, 4))
    for k, nm in enumerate(joint_names):
        ax.plot(t, components.total[:, k], label=nm)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("torque [N m or N]")
    ax.set_title(title)
    ax.legend()
    fig.tight_layout()
    fig.savefig(folder / "torques.png", dpi=100)
    plt.close(fig)
    fig, axs = plt.subplots(n, 1, figsize=(7, 2.2 * n), sharex=True, squeeze=False)
    for k, nm in enumerate(joint_names):
        a = axs[k, 0]
        for part in ("total", "inertial", "coriolis", "gravity"):
            a.plot(t, getattr(components, part)[:, k], label=part, lw=2 if part == "total" else 1)
        a.set_ylabel(nm)
    axs[0, 0].legend(fontsize=7, ncol=4)
    axs[-1, 0].set_xlabel("t [s]")
    fig.tight_layout()
    fig.savefig(folder / "torque_components.png", dpi=100)
    plt.close(fig)
    return [folder / "torques.png", folder / "torque_components.png"]
