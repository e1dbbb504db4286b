"""Notebook display: what Jupyter shows for a Mechanism or a KinematicResult.

``kinematica/__init__.py`` attaches these as ``_repr_html_`` / ``_repr_png_``; they import
the drawing code only when called, so the model and kinematics layers never import it.
"""

from __future__ import annotations

import html as _html

from .diagram import diagram_bytes


def mechanism_png(mech) -> bytes:
    """The kinematic diagram of the sketch, PNG bytes."""
    return diagram_bytes(mech, fmt="png", dpi=80)


def mechanism_html(mech) -> str:
    """The diagram (inline SVG) with the mechanism's size."""
    import base64

    svg = base64.b64encode(diagram_bytes(mech, fmt="svg")).decode("ascii")
    return (
        f"<div><b>{_html.escape(mech.name)}</b>: {mech.n_bodies} moving bodies, {len(mech.joints)} joint "
        f'elements, {len(mech.drivers)} driver(s)<br><img style="max-width:560px" '
        f'src="data:image/svg+xml;base64,{svg}"></div>'
    )


def result_png(res) -> bytes:
    """The diagram at the first assembled sample with the points' paths, PNG bytes."""
    return diagram_bytes(res.mechanism, res, fmt="png", dpi=80)


def result_html(res) -> str:
    """A one-line status and the interactive player."""
    from .html import player_fragment

    ok = int((res.status < 2).sum())
    return (
        f"<div><b>{_html.escape(res.mechanism.name)}</b>: {ok}/{res.n_samples} samples assembled, "
        f"solver {res.method} — {_html.escape(res.message)}{player_fragment(res, max_frames=361)}</div>"
    )
