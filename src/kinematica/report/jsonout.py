"""Strict JSON for every summary and every ``--json``: no NaN or Infinity, which JSON does not have.

A value that is not finite is written as ``null``; the paths of those values and what they were
(``"inf"``, ``"-inf"``, ``"nan"``) are listed under ``"non_finite"`` at the top level, so a reader
can tell an unbounded radius of curvature from a missing value.
"""

from __future__ import annotations

import dataclasses
import enum
import json
import math
from pathlib import PurePath

import numpy as np

__all__ = ["strict_data", "to_strict_json"]


def _kind(x: float) -> str:
    return "nan" if math.isnan(x) else ("inf" if x > 0 else "-inf")


def strict_data(obj):
    """``(data, non_finite)``: *obj* as plain JSON types and ``{path: "inf" | "-inf" | "nan"}`` of the nulls.

    Dicts, lists, tuples, sets, NumPy arrays and scalars, dataclasses, enums and paths are converted;
    anything else becomes its ``str``.
    """
    bad: dict[str, str] = {}

    def conv(x, path):
        if x is None or isinstance(x, (bool, str)):
            return x
        if isinstance(x, np.bool_):
            return bool(x)
        if isinstance(x, (int, np.integer)):
            return int(x)
        if isinstance(x, (float, np.floating)):
            v = float(x)
            if math.isfinite(v):
                return v
            bad[path or "(top level)"] = _kind(v)
            return None
        if isinstance(x, (complex, np.complexfloating)):
            return conv({"re": float(np.real(x)), "im": float(np.imag(x))}, path)
        if isinstance(x, dict):
            return {str(k): conv(v, f"{path}.{k}" if path else str(k)) for k, v in x.items()}
        if isinstance(x, np.ndarray):
            x = x.tolist()
        if isinstance(x, (list, tuple, set, frozenset)):
            items = sorted(x, key=repr) if isinstance(x, (set, frozenset)) else x
            return [conv(v, f"{path}[{i}]") for i, v in enumerate(items)]
        if dataclasses.is_dataclass(x) and not isinstance(x, type):
            return conv(dataclasses.asdict(x), path)
        if isinstance(x, enum.Enum):
            return conv(x.value, path)
        if isinstance(x, PurePath):
            return str(x)
        return str(x)

    return conv(obj, ""), bad


def to_strict_json(obj, indent: int | None = 2) -> str:
    """*obj* as strict JSON text (``json.loads`` of it never meets NaN or Infinity).

    When *obj* is a dict and some values were not finite, ``"non_finite"`` lists them (see the
    module docstring).
    """
    data, bad = strict_data(obj)
    if bad and isinstance(data, dict):
        data["non_finite"] = bad
    return json.dumps(data, indent=indent, allow_nan=False, ensure_ascii=False)
