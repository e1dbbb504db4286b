"""Serial chains from URDF files (parsed with yourdfpy).

Revolute, continuous and prismatic joints become chain joints; fixed joints are merged into
the link before them (their frames and inertias are folded in).  The file must describe one
unbranched chain.  Link frames are the URDF link frames.
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from ..errors import MechanismFileError, Problem
from .model import Joint, SerialChain, _ro, build_chain, link, rigid_body

__all__ = ["load_urdf"]


def _origin(x):
    return np.eye(4) if x is None else np.asarray(x, dtype=float)


def load_urdf(path: str | os.PathLike, *, gravity=(0.0, 0.0, -9.81)) -> SerialChain:
    """Read a URDF file into a :class:`SerialChain`.

    Parameters
    ----------
    path : str or path-like
    gravity : array_like, shape (3,)
        m/s², world (URDF has no gravity).

    Raises
    ------
    MechanismFileError
        The file cannot be read or parsed, is not one unbranched chain, or has a joint type
        other than revolute, continuous, prismatic and fixed (naming the joint).
    """
    import yourdfpy

    path = Path(path)
    source = str(path)
    if not path.exists():
        raise MechanismFileError([Problem((), "no such file")], source)
    try:
        robot = yourdfpy.URDF.load(str(path), load_meshes=False, build_scene_graph=False,
                                   build_collision_scene_graph=False).robot
    except Exception as exc:  # noqa: BLE001 - lxml/yourdfpy raise many kinds
        raise MechanismFileError([Problem((), f"the URDF does not parse: {exc}")], source) from None
    links = {lk.name: lk for lk in robot.links}
    children: dict[str, list] = {}
    child_names = set()
    problems = []
    for j in robot.joints:
        children.setdefault(j.parent, []).append(j)
        child_names.add(j.child)
        if j.type not in ("revolute", "continuous", "prismatic", "fixed"):
            problems.append(Problem(("joint", j.name, "type"),
                                    f"joint type {j.type!r} is not supported; use revolute, continuous, "
                                    f"prismatic or fixed"))
    roots = [n for n in links if n not in child_names]
    if len(roots) != 1:
        problems.append(Problem(("link",), f"expected one root link, found {roots}"))
    for parent, js in children.items():
        if len(js) > 1:
            problems.append(Problem(("link", parent), "the chain branches here (children: "
                                    + ", ".join(j.name for j in js) + "); only serial chains are supported"))
    if problems:
        raise MechanismFileError(problems, source)

    def parts_of(lk, T):
        inr = lk.inertial
        if inr is None or inr.mass is None:
            return []
        O = T @ _origin(inr.origin)
        Iloc = np.zeros((3, 3)) if inr.inertia is None else np.asarray(inr.inertia, float)
        return [rigid_body(float(inr.mass), O[:3, 3], O[:3, :3] @ Iloc @ O[:3, :3].T)]

    joints, chain_links = [], []
    base = np.eye(4)
    name = roots[0]
    pending = np.eye(4)  # fixed transforms since the last moving joint's link frame
    cur_parts = parts_of(links[name], np.eye(4))
    cur_name = name
    base_parts = cur_parts
    while children.get(name):
        j = children[name][0]
        O = _origin(j.origin)
        if j.type == "fixed":
            pending = pending @ O
            cur_parts = cur_parts + parts_of(links[j.child], pending)
            if not joints:
                base_parts = cur_parts
        else:
            if joints:
                chain_links.append(link(cur_name, cur_parts))
            else:
                pass  # mass of the base and fixed links on it does not move
            axis = np.asarray(j.axis if j.axis is not None else (1.0, 0.0, 0.0), float)
            nrm = np.linalg.norm(axis)
            if nrm == 0:
                raise MechanismFileError([Problem(("joint", j.name, "axis"), "the axis is zero")], source)
            lim = None
            if j.limit is not None and j.type != "continuous" and j.limit.lower is not None:
                lim = (float(j.limit.lower), float(j.limit.upper))
            joints.append(Joint(j.name, "prismatic" if j.type == "prismatic" else "revolute",
                                _ro(pending @ O), _ro(axis / nrm), _ro(np.eye(4)), 0.0, None, lim))
            pending = np.eye(4)
            cur_name = j.child
            cur_parts = parts_of(links[j.child], np.eye(4))
        name = j.child
    del base_parts
    if not joints:
        raise MechanismFileError([Problem(("joint",), "the URDF has no revolute or prismatic joint")], source)
    chain_links.append(link(cur_name, cur_parts))
    try:
        return build_chain(joints, chain_links, gravity=gravity, base=base, name=robot.name or path.stem,
                           source=source)
    except MechanismFileError:
        raise
    except Exception as exc:  # ArmModelError: re-raise with the file named
        raise MechanismFileError(getattr(exc, "problems", [Problem((), str(exc))]), source) from None
