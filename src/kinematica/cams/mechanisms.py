"""Cam-driven mechanisms for the planar solver, built from a cam design.

:func:`cam_follower_mechanism` gives a mechanism file (as data) whose cam
joint uses an inline cam description, so it round-trips like any mechanism.
"""

from __future__ import annotations

import math

import numpy as np

from .files import CamDesign
from .profile import _arm_start, follower_path


def cam_follower_mechanism(
    cam_data: dict, design: CamDesign, *, output_arm: float | None = None, coupler: float | None = None
) -> dict:
    """A mechanism description: the cam turning at its speed and its follower.

    Parameters
    ----------
    cam_data : dict
        The cam description (the fields of a cam file), inlined as the cam joint's profile.
    design : CamDesign
        The same description compiled (for the sketch geometry).
    output_arm, coupler : float, optional
        Oscillating roller only: add an output pin on the rocker *output_arm* m
        behind the pivot, and a coupler of length *coupler* m to a slider on the
        horizontal line through the pivot (a cam-driven rocker–slider linkage).

    Returns
    -------
    dict
        Mechanism file data (SI; lengths in m, angles in rad).
    """
    f = design.follower
    G = follower_path(design.program, f, np.array([0.0]))[0][0]
    pt = [float(G[0]), float(G[1])]
    joints = {"O": {"type": "revolute", "links": ["ground", "cam"], "at": [0.0, 0.0]}}
    bodies = {"cam": None, "follower": None}
    if f.type in ("knife_edge", "roller"):
        joints["guide"] = {"type": "prismatic", "links": ["ground", "follower"], "at": pt, "axis": math.pi / 2}
    elif f.type == "oscillating_roller":
        joints["pivot"] = {"type": "revolute", "links": ["ground", "follower"], "at": [f.pivot_distance, 0.0]}
        if output_arm is not None:
            g0 = _arm_start(f)
            b = [f.pivot_distance - output_arm * math.cos(g0), -output_arm * math.sin(g0)]
            h = b[1] - 0.0
            if coupler is None or coupler <= abs(h):
                raise ValueError("the coupler must be longer than the output pin's height above the slider line")
            c = [b[0] + math.sqrt(coupler**2 - h**2), 0.0]
            bodies.update({"coupler": None, "slider": None})
            joints["B"] = {"type": "revolute", "links": ["follower", "coupler"], "at": b}
            joints["C"] = {"type": "revolute", "links": ["coupler", "slider"], "at": c}
            joints["way"] = {"type": "prismatic", "links": ["ground", "slider"], "at": c, "axis": 0.0}
    else:
        raise ValueError(f"the planar cam joint takes knife-edge and roller followers, not {f.type}")
    joints["contact"] = {
        "type": "cam",
        "links": ["cam", "follower"],
        "profile": cam_data,
        "centre": [0.0, 0.0],
        "follower_point": pt,
    }
    return {
        "name": f"{design.name} (cam-driven)",
        "bodies": bodies,
        "joints": joints,
        "drivers": {
            "cam": {
                "type": "angle",
                "joint": "O",
                "motion": {"type": "constant_speed", "speed": f.sigma * design.speed, "start": 0.0},
            }
        },
    }
