"""The summary of a sweep as plain lines (for summary.txt, the terminal and the HTML report)."""

from __future__ import annotations


def design_lines(s: dict) -> list[str]:
    """The design numbers of a summary, as plain lines."""
    d = s.get("design", {})
    lines = []
    c = d.get("classic")
    if c:
        kind = c["kind"].replace("_", "-")
        lines.append(
            f"{kind}, {c['branch']} branch; lengths " + ", ".join(f"{k} {v:.6g} m" for k, v in c["lengths"].items())
        )
        g = c.get("grashof")
        if g:
            turn = (
                "the crank turns fully"
                if g["crank_turns_fully"]
                else (
                    "the crank cannot turn fully: it assembles for "
                    + ", ".join(f"{lo:.4f}° … {hi:.4f}°" for lo, hi in g["crank_ranges_deg"])
                )
            )
            lines.append(f"Grashof: {g['kind']} ({g['barker']}); {turn}")
        lp = c.get("limit_positions") or {}
        if "note" in lp:
            lines.append(f"limit positions: {lp['note']}")
        elif lp:
            parts = []
            if "rocker_deg" in lp:
                parts.append(
                    "rocker " + " / ".join(f"{a:.4f}°" for a in lp["rocker_deg"]) + f" (swing {lp['swing_deg']:.4f}°)"
                )
            if "slider_x" in lp:
                parts.append(
                    "slider " + " / ".join(f"{x:.6g} m" for x in lp["slider_x"]) + f" (stroke {lp['stroke']:.6g} m)"
                )
            if "lever_deg" in lp:
                parts.append("lever " + " / ".join(f"{a:.4f}°" for a in lp["lever_deg"]))
                if lp.get("stroke") is not None:
                    parts.append(f"ram stroke {lp['stroke']:.6g} m")
            parts.append("at crank " + " / ".join(f"{a:.4f}°" for a in lp["crank_deg"]))
            parts.append(f"time ratio {lp['time_ratio']:.5f}, imbalance {lp['imbalance_deg']:.4f}°")
            lines.append("limit positions: " + "; ".join(parts))
    for key, ta in d.get("transmission_angles", {}).items():
        flag = " — leaves 40°–140°" if ta["outside_40_140"] else ""
        lines.append(f"transmission angle at {key} ({ta['kind']}): {ta['min_deg']:.3f}° … {ta['max_deg']:.3f}°{flag}")
    return lines


def force_lines(s: dict) -> list[str]:
    f = s.get("forces")
    if not f:
        return []
    lines = []
    for name, e in f["driver_efforts"].items():
        if e.get("max_abs") is not None:
            lines.append(
                f"driving effort {name}: {e['min']:.5g} … {e['max']:.5g} (peak |{e['max_abs']:.5g}| "
                f"at t = {e['at_t']:.4g} s)"
            )
    worst = max(f["joint_forces"].items(), key=lambda kv: kv[1].get("max_abs") or 0.0)
    lines.append(f"largest joint force: {worst[1]['max_abs']:.5g} N at {worst[0]}")
    lines.append(
        f"shaking force: peak {f['shaking_force']['max_abs']:.5g} N; shaking moment about "
        f"({f['shaking_moment']['about'][0]:.4g}, {f['shaking_moment']['about'][1]:.4g}) m: "
        f"peak {f['shaking_moment']['max_abs']:.5g} N·m"
    )
    if "mean_input_power" in f:
        lines.append(f"input power: mean {f['mean_input_power']:.5g} W, peak {f['input_power']['max_abs']:.5g} W")
    return lines


def summary_text(s: dict) -> str:
    lines = [f"mechanism: {s['mechanism']}"]
    m = s["mobility"]
    lines.append(
        f"mobility: {m['numerical']} (Gruebler count {m['gruebler']})"
        + (f" — {m['explanation']}" if m["explanation"] else "")
    )
    lines.append(
        f"solver: {s['method']}; assembly: "
        + (", ".join(f"{k} {v}" for k, v in s["assembly"].items()) or "as sketched")
    )
    lines.append(f"samples: {s['samples']}, assembled: {s['assembled']} — {s['message']}")
    for r in s["failed_ranges"]:
        lines.append(f"  cannot assemble from t = {r['from']['t']:.6g} s to t = {r['to']['t']:.6g} s")
    for p in s["singular_positions"]:
        ins = ", ".join(f"{k} = {v:.6g}" for k, v in p.items() if k.endswith("_deg"))
        lines.append(f"  {p['kind']} at t = {p['t']:.9g} s ({ins})" + (f", dyad {p['dyad']}" if p.get("dyad") else ""))
    lines += design_lines(s)
    lines += force_lines(s)
    lines.append("body ranges (angle deg, omega rad/s, alpha rad/s²):")
    for name, b in s["bodies"].items():
        lines.append(
            f"  {name:14s} angle {b['angle_deg'][0]:9.3f} … {b['angle_deg'][1]:9.3f}   "
            f"omega {b['omega'][0]:10.4g} … {b['omega'][1]:10.4g}   "
            f"alpha {b['alpha'][0]:10.4g} … {b['alpha'][1]:10.4g}"
        )
    lines.append("point ranges (m, m/s, m/s²):")
    for name, p in s["points"].items():
        lines.append(
            f"  {name:14s} x {p['x'][0]:9.4g} … {p['x'][1]:9.4g}   y {p['y'][0]:9.4g} … {p['y'][1]:9.4g}"
            f"   |v| max {p['max_speed']:9.4g}   |a| max {p['max_acceleration']:9.4g}"
        )
    return "\n".join(lines)
