"""Values derived from a Mechanism, cached on the (immutable) instance.

The lowest module of :mod:`kinematica.kinematics` that the solvers share (the classic recognition,
the dyad plan and its compiled form, the sketch mobility): no hashing of the model per call.
"""

from __future__ import annotations

from collections.abc import Hashable


def cached(mech, key: Hashable, make):
    """``make()`` once per mechanism and *key*, then the stored value."""
    cache = mech.__dict__.setdefault("_kinematics_cache", {})
    try:
        return cache[key]
    except KeyError:
        cache[key] = v = make()
        return v
