"""Kinematic diagrams: a mechanism drawn with the standard symbols, at its sketch or at any
sample of a sweep.

Symbols: the ground is hatched (a support under each fixed pivot, a hatched guide under
each fixed slider), pins are open circles, sliders are blocks on their guides (a guide on
a moving link is drawn along that link over the travel the sweep uses), a pin in a slot is
a pin between two slot lines, links are bars (binary) or shaded plates (ternary and more)
numbered from the ground (1) in body order (2, 3, ...), joints carry their names, points
of interest are filled dots with their names.

:func:`mechanism_geometry` computes every position the drawing uses, batched over the
samples, so the picture, the animations and the HTML player draw exactly the solved
positions (the tests compare them with :meth:`KinematicResult.point_state`).
"""

from __future__ import annotations

import io
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..model.mechanism import GROUND, Mechanism, PinInSlot, Prismatic, Revolute

#: colours of the drawing (display only; never stored in the model)
INK = "#1f2d3d"
LINK_COLOURS = (
    "#1f77b4",
    "#d62728",
    "#2ca02c",
    "#9467bd",
    "#ff7f0e",
    "#8c564b",
    "#e377c2",
    "#17becf",
    "#bcbd22",
    "#7f7f7f",
)


def _pyplot():
    import matplotlib

    matplotlib.use("Agg", force=True)
    import matplotlib.pyplot as plt

    return plt


@dataclass
class Geometry:
    """Every position a diagram draws, for n samples (n = 1 for the sketch).

    Attributes
    ----------
    joints : dict
        Joint name -> dict with ``kind`` ("revolute", "prismatic", "slot"), ``bodies``
        (names of the links it connects), ``xy`` (ndarray (n, 2), m, the joint on its second
        link) and, for prismatic joints and slots, ``axis`` (ndarray (n, 2), unit, global)
        and ``guide`` (ndarray (n, 2, 2), m: the ends of the guide the sweep uses).
        ``ground`` is True when one of its links is the ground.
    links : dict
        Body name -> dict with ``number`` (ground 1, then 2, 3, ... in body order),
        ``xy`` (ndarray (n, m, 2), m: its joints and points in outline order).
    points : dict
        Point of interest name (named points that are not joints) -> ndarray (n, 2), m.
    ok : ndarray of bool, shape (n,)
        Samples that assembled.
    size : float
        Characteristic length of the drawing, m (sizes the symbols).
    """

    joints: dict
    links: dict
    points: dict
    ok: np.ndarray
    size: float
    labels: dict = field(default_factory=dict)

    def bounds(self, margin: float = 0.12) -> tuple[float, float, float, float]:
        """(xmin, ymin, xmax, ymax) of everything drawn over all samples, m, with a margin."""
        arrs = [j["xy"] for j in self.joints.values()] + [p for p in self.points.values()]
        arrs += [L["xy"].reshape(-1, 2) for L in self.links.values()]
        arrs += [j["guide"].reshape(-1, 2) for j in self.joints.values() if "guide" in j]
        pts = np.concatenate([a.reshape(-1, 2) for a in arrs])
        pts = pts[np.all(np.isfinite(pts), axis=1)]
        lo, hi = pts.min(axis=0), pts.max(axis=0)
        pad = margin * max(float(np.max(hi - lo)), self.size) + 0.04 * self.size
        return float(lo[0] - pad), float(lo[1] - pad), float(hi[0] + pad), float(hi[1] + pad)


def _rot(phi, s):
    """R(phi) s for phi (n,) and s (2,): ndarray (n, 2)."""
    c, si = np.cos(phi), np.sin(phi)
    return np.stack([c * s[0] - si * s[1], si * s[0] + c * s[1]], axis=-1)


def mechanism_geometry(mech: Mechanism, res=None, samples=None) -> Geometry:
    """Positions of every joint, link outline and point of interest.

    Parameters
    ----------
    mech : Mechanism
    res : KinematicResult, optional
        A sweep; without one, the sketch.
    samples : array_like of int, optional
        Sample indices of *res* (default: all).

    Returns
    -------
    Geometry
    """
    if res is None:
        q = mech.sketch_q()[None, :]
        ok = np.array([True])
    else:
        idx = np.arange(res.n_samples) if samples is None else np.asarray(samples, dtype=int)
        q = res.q[idx]
        ok = res.status[idx] < 2
    n = len(q)

    def glob(body, s):
        s = np.asarray(s, dtype=float)
        if body == GROUND:
            return np.broadcast_to(s, (n, 2)).copy()
        return q[:, 3 * body : 3 * body + 2] + _rot(q[:, 3 * body + 2], s)

    def turn(body, axis):
        axis = np.asarray(axis, dtype=float)
        if body == GROUND:
            return np.broadcast_to(axis, (n, 2)).copy()
        return _rot(q[:, 3 * body + 2], axis)

    size = mech.characteristic_length
    joints: dict = {}
    attach: dict[int, list] = {}
    for e in mech.joints:
        if not isinstance(e, (Revolute, Prismatic, PinInSlot)):
            continue  # gear and cam contacts are drawn by their own modules
        kind = {Revolute: "revolute", Prismatic: "prismatic", PinInSlot: "slot"}[type(e)]
        d = joints.setdefault(e.name, {"kind": kind, "bodies": [], "xy": glob(e.j, e.s_j), "ground": False})
        for b in (e.i, e.j):
            if mech.body_name(b) not in d["bodies"]:
                d["bodies"].append(mech.body_name(b))
        d["ground"] = d["ground"] or GROUND in (e.i, e.j)
        attach.setdefault(e.j, []).append(e.s_j)
        if kind == "revolute":
            attach.setdefault(e.i, []).append(e.s_i)
            continue
        # a guide: the line through s_i along the axis of body i, over the travel the sweep uses
        base, ax = glob(e.i, e.s_i), turn(e.i, e.axis)
        u = np.einsum("nk,nk->n", d["xy"] - base, ax)
        uu = u[np.isfinite(u)]
        lo, hi = (float(uu.min()), float(uu.max())) if uu.size else (0.0, 0.0)
        if res is not None and samples is not None:  # the guide spans the whole sweep, not just these samples
            full = mechanism_geometry(mech, res).joints[e.name]["guide_range"]
            lo, hi = full
        ext = 0.12 * size
        d.update(
            axis=ax, guide_range=(lo, hi), guide=np.stack([base + (lo - ext) * ax, base + (hi + ext) * ax], axis=1)
        )
    joint_names = set(joints)
    points = {}
    for p in mech.points:
        if p.name in joint_names:
            continue
        points[p.name] = glob(p.body, p.local)
        attach.setdefault(p.body, []).append(p.local)
    links = {}
    for b in mech.bodies:
        loc = np.unique(np.round(np.array(attach.get(b.index, []), dtype=float).reshape(-1, 2), 12), axis=0)
        if len(loc) > 2:
            c = loc.mean(axis=0)
            loc = loc[np.argsort(np.arctan2(loc[:, 1] - c[1], loc[:, 0] - c[0]))]
        xy = np.stack([glob(b.index, s) for s in loc], axis=1) if len(loc) else np.zeros((n, 0, 2))
        links[b.name] = {"number": b.index + 2, "xy": xy}
    geo = Geometry(joints=joints, links=links, points=points, ok=ok, size=size)
    if res is not None:
        geo.labels = {"input": _input_labels(res, samples)}
    return geo


def _input_labels(res, samples=None):
    """One caption per sample: the first driver's value (deg or mm), and the time."""
    idx = np.arange(res.n_samples) if samples is None else np.asarray(samples, dtype=int)
    mech = res.mechanism
    out = []
    for k in idx:
        s = f"t = {res.t[k]:.4g} s"
        if mech.drivers:
            d = mech.drivers[0]
            v = res.inputs[k, 0]
            s = (f"{d.name} = {np.degrees(v):.1f}°" if d.kind == "angle" else f"{d.name} = {v * 1e3:.2f} mm") + ", " + s
        if res.status[k] >= 2:
            s += " — cannot assemble"
        out.append(s)
    return out


# ------------------------------------------------------------------ drawing


def _hatch(ax, a, b, side, size, z=1):
    """A hatched ground line from a to b, hatches on the side of unit normal *side*."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    ax.plot([a[0], b[0]], [a[1], b[1]], color=INK, lw=1.6, zorder=z, solid_capstyle="butt")
    L = float(np.hypot(*(b - a)))
    t = (b - a) / L if L > 0 else np.array([1.0, 0.0])
    h = 0.035 * size
    for s in np.arange(0.0, L + 1e-12, 0.03 * size):
        p = a + s * t
        q = p + h * (np.asarray(side) - 0.7 * t)
        ax.plot([p[0], q[0]], [p[1], q[1]], color=INK, lw=0.8, zorder=z)


def _ground_pivot(ax, xy, size):
    """A fixed pivot: a triangle support on a hatched base."""
    r = 0.07 * size
    x, y = xy
    tri = np.array([[x, y], [x - 0.6 * r, y - r], [x + 0.6 * r, y - r], [x, y]])
    ax.fill(tri[:, 0], tri[:, 1], color="#dde3ea", zorder=2)
    ax.plot(tri[:, 0], tri[:, 1], color=INK, lw=1.2, zorder=2)
    _hatch(ax, (x - 0.9 * r, y - r), (x + 0.9 * r, y - r), (0.0, -1.0), size, z=2)


def _block(ax, xy, axis, size, colour, z=5):
    """A slider block centred at xy, its long side along *axis*."""
    t = np.asarray(axis, float)
    nrm = np.array([-t[1], t[0]])
    a, b = 0.09 * size, 0.05 * size
    c = np.asarray(xy, float)
    corners = np.array([c + sa * a * t + sb * b * nrm for sa, sb in ((-1, -1), (1, -1), (1, 1), (-1, 1), (-1, -1))])
    ax.fill(corners[:, 0], corners[:, 1], color=colour, alpha=0.35, zorder=z)
    ax.plot(corners[:, 0], corners[:, 1], color=INK, lw=1.2, zorder=z)
    return corners


def draw_static(ax, geo: Geometry, k: int = 0):
    """The ground: fixed pivots, hatched fixed guides and the ground's link number."""
    size = geo.size
    first = None
    for name, j in geo.joints.items():
        if not j["ground"]:
            continue
        xy = j["xy"][k]
        if j["kind"] == "revolute" and np.all(np.isfinite(xy)):
            _ground_pivot(ax, xy, size)
            first = first if first is not None else xy + np.array([-0.16, -0.09]) * size
        elif j["kind"] in ("prismatic", "slot") and j["bodies"][0] == "ground":
            g = j["guide"][k]
            nrm = np.array([j["axis"][k][1], -j["axis"][k][0]])  # below the guide for a guide along +x
            off = 0.055 * size * nrm
            _hatch(ax, g[0] + off, g[1] + off, nrm, size, z=1)
            first = first if first is not None else g[0] + 2.6 * off
    if first is not None:
        _number(ax, first, 1, size)


def _number(ax, xy, n, size, colour=INK):
    ax.text(
        xy[0],
        xy[1],
        str(n),
        ha="center",
        va="center",
        fontsize=7,
        color=colour,
        zorder=9,
        bbox=dict(boxstyle="circle,pad=0.2", fc="white", ec=colour, lw=0.8),
    )


def draw_pose(ax, geo: Geometry, k: int = 0, labels: bool = True) -> dict:
    """The moving links, pins, sliders and points at sample *k* of *geo*.

    Returns
    -------
    dict
        ``{"joints": {name: (x, y)}, "points": {name: (x, y)}}``: the positions drawn, m.
    """
    size = geo.size
    drawn = {"joints": {}, "points": {}}
    if not geo.ok[k]:
        return drawn
    for n, (name, L) in enumerate(geo.links.items()):
        colour = LINK_COLOURS[n % len(LINK_COLOURS)]
        pts = L["xy"][k]
        if len(pts) >= 3:
            poly = np.vstack([pts, pts[:1]])
            ax.fill(poly[:, 0], poly[:, 1], color=colour, alpha=0.18, zorder=3)
            ax.plot(poly[:, 0], poly[:, 1], color=colour, lw=2.2, zorder=3, solid_joinstyle="round")
            at = pts.mean(axis=0)
        elif len(pts) == 2:
            ax.plot(pts[:, 0], pts[:, 1], color=colour, lw=3.0, zorder=3, solid_capstyle="round")
            d = pts[1] - pts[0]
            nrm = np.array([-d[1], d[0]]) / (np.hypot(*d) or 1.0)
            at = pts.mean(axis=0) + 0.06 * size * nrm
        else:
            at = None
        L["_colour"] = colour
        if labels and at is not None:
            _number(ax, at, L["number"], size, colour)
    names: dict = {}
    for name, j in geo.joints.items():
        xy = j["xy"][k]
        drawn["joints"][name] = (float(xy[0]), float(xy[1]))
        if j["kind"] in ("prismatic", "slot"):
            g = j["guide"][k]
            slider = geo.links.get(j["bodies"][-1], {})
            colour = slider.get("_colour", "0.5")
            if j["bodies"][0] != "ground":  # a guide on a moving link: drawn in that link's colour
                gcol = geo.links.get(j["bodies"][0], {}).get("_colour", INK)
                ax.plot(g[:, 0], g[:, 1], color=gcol, lw=2.0 if j["kind"] == "prismatic" else 1.0, zorder=3)
            if j["kind"] == "prismatic":
                ax.plot(g[:, 0], g[:, 1], color=INK, lw=0.8, zorder=2)
                _block(ax, xy, j["axis"][k], size, colour)
                if len(slider.get("xy", np.zeros((1, 0, 2)))[k]) <= 1 and labels:
                    at = xy + np.array([-j["axis"][k][1], j["axis"][k][0]]) * 0.1 * size
                    _number(ax, at, slider["number"], size, colour) if slider else None
            else:  # a slot: two lines either side of the guide
                nrm = np.array([-j["axis"][k][1], j["axis"][k][0]]) * 0.025 * size
                for s in (1, -1):
                    ax.plot(g[:, 0] + s * nrm[0], g[:, 1] + s * nrm[1], color=INK, lw=1.0, zorder=3)
        if j["kind"] != "prismatic":  # pins (a pin in a slot too) are open circles
            ax.plot(*xy, "o", ms=6.5, mfc="white", mec=INK, mew=1.4, zorder=6)
        if labels and np.all(np.isfinite(xy)):
            key = (round(float(xy[0]) / size, 4), round(float(xy[1]) / size, 4))
            names.setdefault(key, (xy, []))[1].append(name)
    for xy, group in names.values():  # joints at one place share one label
        ax.annotate(", ".join(group), xy, xytext=(5, 5), textcoords="offset points", fontsize=8, color=INK, zorder=8)
    for name, p in geo.points.items():
        xy = p[k]
        drawn["points"][name] = (float(xy[0]), float(xy[1]))
        ax.plot(*xy, "o", ms=5, color="#111111", zorder=7)
        if labels:
            ax.annotate(
                name,
                xy,
                xytext=(5, -10),
                textcoords="offset points",
                fontsize=8,
                style="italic",
                color="#111111",
                zorder=8,
            )
    return drawn


def draw_diagram(ax, mech: Mechanism, res=None, k: int | None = None, paths: bool = True, labels: bool = True) -> dict:
    """Draw the kinematic diagram on *ax*: at the sketch, or at sample *k* of *res*.

    With *res* and *paths*, the paths of the points of interest over the sweep are traced.

    Returns
    -------
    dict
        The positions drawn (see :func:`draw_pose`), m.
    """
    if res is None:
        geo, kk = mechanism_geometry(mech), 0
    else:
        if k is None:
            ok = np.nonzero(res.status < 2)[0]
            k = int(ok[0]) if len(ok) else 0
        geo, kk = mechanism_geometry(mech, res), int(k)
        if paths:
            for name, p in geo.points.items():
                ax.plot(p[:, 0], p[:, 1], lw=1.0, ls="--", color="0.45", zorder=1)
    draw_static(ax, geo, kk)
    drawn = draw_pose(ax, geo, kk, labels=labels)
    xmin, ymin, xmax, ymax = geo.bounds()
    ax.set_xlim(xmin, xmax)
    ax.set_ylim(ymin, ymax)
    ax.set_aspect("equal", adjustable="box")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.grid(True, alpha=0.15)
    return drawn


def diagram_figure(mech: Mechanism, res=None, k: int | None = None, paths: bool = True, figsize=(7, 5.5)):
    """A matplotlib Figure holding the kinematic diagram, and the positions drawn."""
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=figsize)
    drawn = draw_diagram(ax, mech, res, k, paths)
    where = (
        "sketch"
        if res is None
        else (
            mechanism_geometry(mech, res, [k if k is not None else int(np.argmax(res.status < 2))]).labels["input"][0]
        )
    )
    ax.set_title(f"Kinematic diagram — {mech.name}\n({where})", fontsize=10)
    fig.tight_layout()
    return fig, drawn


def write_diagram(mech: Mechanism, path, res=None, k: int | None = None, dpi: int = 110) -> dict:
    """Write the kinematic diagram to *path*; PNG or SVG by its suffix.

    Returns
    -------
    dict
        The positions drawn, m (see :func:`draw_pose`).
    """
    plt = _pyplot()
    fig, drawn = diagram_figure(mech, res, k)
    path = Path(path)
    fig.savefig(path, dpi=dpi, format=path.suffix.lstrip(".").lower() or "png")
    plt.close(fig)
    return drawn


def diagram_bytes(mech: Mechanism, res=None, k: int | None = None, fmt: str = "png", dpi: int = 100) -> bytes:
    """The kinematic diagram as PNG or SVG bytes."""
    plt = _pyplot()
    fig, _ = diagram_figure(mech, res, k)
    buf = io.BytesIO()
    fig.savefig(buf, format=fmt, dpi=dpi)
    plt.close(fig)
    return buf.getvalue()
