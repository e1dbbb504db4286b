"""Numbers that summarise a sweep: mobility, branch, output ranges, singular positions."""

from __future__ import annotations

import numpy as np

from .mobility import mobility
from .results import NEAR_SINGULAR, NOT_ASSEMBLED, STATUS_NAMES, KinematicResult

#: a local minimum of the singularity measure below this is reported as a toggle/singular position
TOGGLE_REPORT_TOL = 1e-3


def _rng(x):
    x = x[np.isfinite(x)]
    return (float(x.min()), float(x.max())) if x.size else (float("nan"), float("nan"))


def summarize(res: KinematicResult) -> dict:
    """A JSON-ready summary of a sweep (SI units; angles also in degrees).

    Keys: ``mechanism``, ``mobility``, ``method``, ``assembly``, ``samples``,
    ``assembled``, ``failed_ranges``, ``singular_positions``, ``bodies``,
    ``points``, ``message``.
    """
    mech = res.mechanism
    mob = mobility(mech)
    out = {
        "mechanism": mech.name,
        "mobility": {"gruebler": mob.gruebler, "numerical": mob.numerical, "redundant": mob.redundant,
                     "explanation": mob.explanation},
        "method": res.method,
        "assembly": dict(res.assembly),
        "samples": int(res.n_samples),
        "assembled": int(np.sum(res.status < NOT_ASSEMBLED)),
        "message": res.message,
    }

    def where(k):
        d = {"index": int(k), "t": float(res.t[k])}
        for n, drv in enumerate(mech.drivers):
            v = float(res.inputs[k, n])
            d[drv.name] = v
            if drv.kind == "angle":
                d[drv.name + "_deg"] = float(np.degrees(v))
        return d

    out["failed_ranges"] = [{"from": where(a), "to": where(b), "status": STATUS_NAMES[s]}
                            for a, b, s in res.failed_ranges()]
    # singular (toggle) positions: local minima of the measure that come close to zero, and the
    # last assembled samples before a failed range (the input's limits)
    sing = res.singularity
    found = []
    s = np.where(np.isfinite(sing), sing, np.inf)
    for k in range(len(s)):
        lo = s[k - 1] if k > 0 else np.inf
        hi = s[k + 1] if k + 1 < len(s) else np.inf
        if np.isfinite(s[k]) and s[k] <= lo and s[k] <= hi and s[k] < TOGGLE_REPORT_TOL:
            found.append({**where(k), "measure": float(s[k]), "kind": "near singular"})
    for a, b, _ in res.failed_ranges():
        for k in (a - 1, b + 1):
            if 0 <= k < len(s) and np.isfinite(s[k]):
                found.append({**where(k), "measure": float(s[k]), "kind": "assembly limit"})
    out["singular_positions"] = found
    out["near_singular_samples"] = int(np.sum(res.status == NEAR_SINGULAR))
    k = int(np.argmin(s)) if np.isfinite(s).any() else 0
    out["least_singular_margin"] = {**where(k), "measure": float(s[k]) if np.isfinite(s[k]) else None}

    bodies = {}
    for b in mech.bodies:
        st = res.body_state(b.name)
        bodies[b.name] = {
            "x": _rng(st["x"]), "y": _rng(st["y"]),
            "angle_deg": tuple(np.degrees(_rng(st["angle"]))),
            "omega": _rng(st["omega"]), "alpha": _rng(st["alpha"]),
        }
    out["bodies"] = bodies
    points = {}
    for p in mech.points:
        pos, vel, acc = res.point_state(p.name)
        points[p.name] = {
            "x": _rng(pos[:, 0]), "y": _rng(pos[:, 1]),
            "max_speed": float(np.nanmax(np.hypot(*vel.T))) if np.isfinite(vel).any() else float("nan"),
            "max_acceleration": float(np.nanmax(np.hypot(*acc.T))) if np.isfinite(acc).any() else float("nan"),
        }
    out["points"] = points
    return out
