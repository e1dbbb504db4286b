"""The numbers designers judge a mechanism by, gathered for one sweep (JSON-ready).

Which numbers appear depends on what the mechanism is: a recognised four-bar gets its
Grashof class and rocker limit positions, a slider-crank its stroke and dead centres, a
quick-return its time ratio; every dyad its transmission angle; every sweep its toggle
positions and, at its first assembled sample, the instant centres.
"""

from __future__ import annotations

import math

import numpy as np

from .classic import recognize
from .grashof import classify_four_bar
from .instant_centres import instant_centres
from .limits import (
    crank_shaper_limit_positions,
    find_toggle_positions,
    four_bar_limit_positions,
    slider_crank_limit_positions,
    transmission_angles,
)
from .results import NOT_ASSEMBLED, KinematicResult


def _deg(x):
    return None if x is None else float(np.degrees(x))


def _wrap_deg(x):
    """An angle in degrees in [0, 360)."""
    return float(np.degrees(float(x) % (2 * math.pi)))


def classic_numbers(res: KinematicResult) -> dict | None:
    """Grashof class, limit positions, stroke and time ratio of a recognised classic mechanism."""
    desc = recognize(res.mechanism)
    if desc is None:
        return None
    L = desc.lengths
    out = {"kind": desc.kind, "branch": desc.branch, "lengths": {k: float(v) for k, v in L.items()},
           "ground_angle_deg": _deg(desc.ground_angle)}
    ga = desc.ground_angle
    if desc.kind == "four_bar":
        cls = classify_four_bar(L["ground"], L["crank"], L["coupler"], L["rocker"])
        out["grashof"] = {
            "grashof": cls.grashof, "kind": cls.kind, "barker": cls.barker,
            "crank_turns_fully": cls.input_turns_fully, "rocker_turns_fully": cls.output_turns_fully,
            "crank_ranges_deg": [[math.degrees(math.remainder(lo + ga, 2 * math.pi)),
                                  math.degrees(math.remainder(lo + ga, 2 * math.pi) + hi - lo)]
                                 for lo, hi in cls.input_ranges] if not cls.input_turns_fully else [],
            "crank_limit_kinds": list(cls.input_limit_kinds),
        }
        if cls.kind == "crank-rocker":
            lim = four_bar_limit_positions(L["ground"], L["crank"], L["coupler"], L["rocker"], ga,
                                           branch=desc.branch if desc.branch in ("open", "crossed") else "open")
            out["limit_positions"] = {
                "crank_deg": [_wrap_deg(a) for a in lim.crank_angles],
                "rocker_deg": [_wrap_deg(a) for a in lim.rocker_angles],
                "swing_deg": _deg(lim.swing), "time_ratio": lim.time_ratio, "imbalance_deg": _deg(lim.imbalance),
            }
    elif desc.kind == "slider_crank":
        try:
            lim = slider_crank_limit_positions(L["crank"], L["rod"], L["offset"],
                                               branch=desc.branch if desc.branch in ("right", "left") else "right")
        except ValueError as exc:  # the crank cannot turn fully
            out["limit_positions"] = {"note": str(exc)}
        else:
            out["limit_positions"] = {
                "slider_x": [float(v) for v in lim.x], "stroke": lim.stroke,
                "crank_deg": [_wrap_deg(a + ga) for a in lim.crank_angles],
                "time_ratio": lim.time_ratio, "imbalance_deg": _deg(lim.imbalance),
            }
    elif desc.kind == "crank_shaper":
        lim = crank_shaper_limit_positions(L["crank"], L["pivot_distance"], L.get("lever"), L.get("link"),
                                           L.get("ram_height"))
        out["limit_positions"] = {
            "crank_deg": [_wrap_deg(a) for a in lim.crank_angles], "lever_deg": [_deg(a) for a in lim.lever_angles],
            "time_ratio": lim.time_ratio, "imbalance_deg": _deg(lim.imbalance), "stroke": lim.stroke,
        }
    return out


def _inputs_deg(mech, inputs):
    return {d.name + ("_deg" if d.kind == "angle" else ""): (float(np.degrees(v)) if d.kind == "angle" else float(v))
            for d, v in zip(mech.drivers, np.atleast_1d(inputs))}


def design_summary(res: KinematicResult) -> dict:
    """Every design number that applies to this sweep, as plain JSON-ready data."""
    mech = res.mechanism
    out: dict = {}
    classic = classic_numbers(res)
    if classic is not None:
        out["classic"] = classic
    tas = {}
    from .sweep import dyad_plan

    groups = transmission_angles(res).items() if dyad_plan(mech) is not None else ()
    for key, ta in groups:
        tas[key] = {
            "kind": ta.kind, "bodies": list(ta.bodies),
            "min_deg": _deg(ta.min), "max_deg": _deg(ta.max),
            "at_min": {"t": float(res.t[ta.argmin]), **_inputs_deg(mech, ta.input_at_min)},
            "at_max": {"t": float(res.t[ta.argmax]), **_inputs_deg(mech, ta.input_at_max)},
            "outside_40_140": bool(ta.outside),
            "outside_ranges": [{"t": [float(x) for x in r["t"]], "worst_deg": _deg(r["worst"])}
                               for r in ta.outside_ranges],
        }
    out["transmission_angles"] = tas
    out["toggle_positions"] = [{"t": float(p.t), **_inputs_deg(mech, p.inputs), "kind": p.kind, "dyad": p.key,
                                "margin": float(p.margin)} for p in find_toggle_positions(res)]
    ok = np.nonzero(res.status < NOT_ASSEMBLED)[0]
    from ..model.mechanism import Cam, Gear

    higher_pairs = any(isinstance(e, (Cam, Gear)) for e in mech.joints)  # Kennedy handles R, P, slot joints
    if len(ok) and mech.n_bodies >= 2 and not higher_pairs:
        k = int(ok[0])
        ics = instant_centres(mech, res.q[k], res.qd[k])
        out["instant_centres"] = {
            "t": float(res.t[k]),
            "centres": [{"bodies": list(c.bodies), "method": c.method,
                         **({"direction": [float(v) for v in c.direction]} if c.at_infinity
                            else {"point": [float(v) for v in c.point]})}
                        for c in ics.values() if c.method != "undetermined"],
        }
    return out
