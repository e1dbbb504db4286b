"""What the cams package gives the planar cam joint: the pitch curve of a cam program, in polar form.

The model declares the cam joint (:class:`kinematica.model.mechanism.Cam`) and what it needs
(:class:`~kinematica.model.mechanism.CamContact`: a
:class:`~kinematica.model.mechanism.PolarPitchCurve` and the follower); its constraint row is in
:func:`kinematica.kinematics.constraints.element_rows`.  This module provides the geometry from a
cam file or inline cam data; ``kinematica/__init__.py`` plugs :func:`cam_contact` into the model
(:func:`kinematica.model.mechanism.provide_cam_contacts`), because the model layer sits below the
cams package and never imports it (docs/architecture.md, "Layers").
"""

from __future__ import annotations

from ..model.mechanism import CamContact
from .errors import CamError
from .files import resolve_profile
from .profile import PitchCurve


def cam_contact(profile, source: str | None = None) -> tuple[CamContact | None, list[tuple[tuple, str]]]:
    """Resolve a cam joint's ``profile`` into its pitch curve and follower.

    Parameters
    ----------
    profile : str or dict
        A cam file name (relative to the mechanism file) or inline cam data.
    source : str, optional
        The mechanism file.

    Returns
    -------
    contact : CamContact or None
        None when there are problems.
    problems : list of (location, message)
        Locations under the joint, e.g. ``("profile",)``.
    """
    try:
        design = resolve_profile(profile, source)
    except CamError as exc:
        where = f" ({exc.source})" if exc.source and not isinstance(profile, dict) else ""
        return None, [(("profile",), f"the cam{where}: " + p.format()) for p in exc.problems]
    f = design.follower
    if not f.is_point:
        return None, [
            (
                ("profile",),
                f"the cam's follower is a {f.type}; the planar cam joint takes knife-edge "
                "and roller followers (the contact of a point on the pitch curve)",
            )
        ]
    try:
        pitch = PitchCurve(design.program, f)
    except CamError as exc:
        return None, [(("profile",), p.message) for p in exc.problems]
    ftype = "knife_edge" if f.type == "knife_edge" else "roller"
    return CamContact(pitch, ftype, f.roller_radius, design), []
