"""Memory and size budgets: refuse a request before allocating it, saying the estimate and the remedy.

Usable from every layer (imports only the standard library, NumPy and :mod:`kinematica.errors`).

* :func:`memory_budget` -- bytes one request may allocate: a quarter of the machine's memory by
  default, or the ``KINEMATICA_MEMORY_BUDGET`` environment variable (``"2 GiB"``, ``"500 MB"``,
  ``"1e9"`` bytes).
* :func:`check_allocation` -- raise :class:`~kinematica.errors.ResourceLimitError` when an estimate
  exceeds the budget.
* :func:`check_count` -- raise it when a count (samples, frames, designs) exceeds a fixed limit.
"""

from __future__ import annotations

import math
import os
import re

from .errors import ResourceLimitError

__all__ = [
    "ENV_VAR",
    "DEFAULT_FRACTION",
    "ResourceLimitError",
    "check_allocation",
    "check_count",
    "format_bytes",
    "machine_memory",
    "memory_budget",
    "parse_bytes",
]

#: environment variable overriding the budget, e.g. ``KINEMATICA_MEMORY_BUDGET="2 GiB"``
ENV_VAR = "KINEMATICA_MEMORY_BUDGET"
#: fraction of the machine's memory one request may use by default
DEFAULT_FRACTION = 0.25

_UNITS = {
    "": 1,
    "b": 1,
    "k": 10**3,
    "kb": 10**3,
    "m": 10**6,
    "mb": 10**6,
    "g": 10**9,
    "gb": 10**9,
    "t": 10**12,
    "tb": 10**12,
    "kib": 2**10,
    "mib": 2**20,
    "gib": 2**30,
    "tib": 2**40,
}


def parse_bytes(text: str) -> int:
    """``"2 GiB"`` -> 2147483648; ``"500MB"``, ``"1e9"`` (bytes) are accepted too.

    Raises
    ------
    ResourceLimitError
        When the text is not a positive, finite size.
    """
    m = re.fullmatch(r"\s*([0-9]*\.?[0-9]+(?:[eE][+-]?[0-9]+)?)\s*([A-Za-z]*)\s*", str(text))
    unit = m.group(2).lower() if m else None
    if m is None or unit not in _UNITS:
        raise ResourceLimitError(f"{ENV_VAR}={text!r}: expected a size such as '2 GiB', '500 MB' or '1e9' (bytes)")
    value = float(m.group(1)) * _UNITS[unit]
    if not math.isfinite(value) or value < 1:
        raise ResourceLimitError(f"{ENV_VAR}={text!r}: the budget must be a positive, finite size")
    return int(value)


def format_bytes(n: float) -> str:
    """A size for people: ``format_bytes(3.2e10)`` -> ``'29.8 GiB'``."""
    n = float(n)
    for unit, size in (("TiB", 2**40), ("GiB", 2**30), ("MiB", 2**20), ("KiB", 2**10)):
        if abs(n) >= size:
            return f"{n / size:.3g} {unit}"
    return f"{n:.0f} B"


def machine_memory() -> int:
    """Physical memory of this machine, bytes (8 GiB when it cannot be read)."""
    try:
        return int(os.sysconf("SC_PAGE_SIZE")) * int(os.sysconf("SC_PHYS_PAGES"))
    except (AttributeError, OSError, ValueError):  # pragma: no cover - not POSIX
        return 8 * 2**30


def memory_budget() -> int:
    """Bytes one request may allocate: ``KINEMATICA_MEMORY_BUDGET`` or a quarter of the machine's memory."""
    text = os.environ.get(ENV_VAR, "").strip()
    if text:
        return parse_bytes(text)
    return int(machine_memory() * DEFAULT_FRACTION)


def check_allocation(n_bytes: float, what: str, remedy: str) -> None:
    """Refuse *what* when its estimated size *n_bytes* exceeds :func:`memory_budget`.

    Parameters
    ----------
    n_bytes : float
        Estimated peak allocation, bytes (a float so that products of large counts do not overflow).
    what : str
        What would be allocated, e.g. ``"--steps 1000000000 (4 bodies)"``.
    remedy : str
        What the user can do, e.g. ``"use fewer --steps"``.

    Raises
    ------
    ResourceLimitError
    """
    budget = memory_budget()
    if not math.isfinite(float(n_bytes)) or float(n_bytes) > budget:
        raise ResourceLimitError(
            f"{what} needs about {format_bytes(n_bytes)} of memory, more than the budget of "
            f"{format_bytes(budget)} ({ENV_VAR} overrides it); {remedy}"
        )


def check_count(n: float, limit: int, what: str) -> None:
    """Refuse a count *n* (samples, frames, designs, ...) above *limit*, or one that is not a whole number >= 1.

    Raises
    ------
    ResourceLimitError
    """
    try:
        ok = math.isfinite(float(n)) and float(n) >= 1 and float(n) == int(n)
    except (TypeError, ValueError, OverflowError):
        ok = False
    if not ok:
        raise ResourceLimitError(f"{what} must be a whole number of at least 1, got {n!r}")
    if int(n) > limit:
        raise ResourceLimitError(f"{what} = {int(n):,} is more than the limit of {limit:,}")
