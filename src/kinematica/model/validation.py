"""Validation of file data against the pydantic specs, with every problem located by line.

Shared by every file kind (mechanisms, cams, gears, arms, sweeps): it depends only on the specs and
the error classes, so the compiler (:mod:`.mechanism`) and the file readers (:mod:`.files`) both sit
above it.
"""

from __future__ import annotations

import copy
import difflib

import pydantic

from ..errors import MechanismFileError, ModelError, Problem
from .spec import MechanismSpec


def _locate(data, loc, lines):
    """Map a pydantic error location onto the data path, skipping union tags."""
    node, path = data, []
    for part in loc:
        if isinstance(node, dict) and part in node:
            node = node[part]
            path.append(part)
        elif isinstance(node, list) and isinstance(part, int) and 0 <= part < len(node):
            node = node[part]
            path.append(part)
        # else: a discriminator tag or validator name — not part of the data
    line = None
    for k in range(len(path), -1, -1):
        if tuple(path[:k]) in lines:
            line = lines[tuple(path[:k])]
            break
    return tuple(path), line, node


_FIELD_HINTS = {
    "MechanismSpec": ["name", "description", "units", "bodies", "joints", "points", "drivers", "analysis"],
}


def _problems_from_validation(exc: pydantic.ValidationError, data, lines) -> list[Problem]:
    problems = []
    for err in exc.errors(include_url=False):
        path, line, node = _locate(data, err["loc"], lines)
        typ, msg = err["type"], err["msg"]
        if typ == "extra_forbidden":
            field = err["loc"][-1]
            path, line, _ = _locate(data, err["loc"], lines)
            msg = f"unknown field {field!r}"
            close = difflib.get_close_matches(str(field), [n for n in _all_field_names() if n != field], n=1)
            if close:
                msg += f" (did you mean {close[0]!r}?)"
        elif typ == "missing":
            msg = f"the field {err['loc'][-1]!r} is required here"
            path = path + ((err["loc"][-1],) if path[-1:] != (err["loc"][-1],) else ())
        elif typ == "union_tag_invalid":
            ctx = err.get("ctx", {})
            if isinstance(node, dict) and "type" in node:
                path = path + ("type",)
                line = lines.get(path, line)
            msg = f"unknown type {ctx.get('tag')!r}; expected one of {ctx.get('expected_tags')}"
        elif typ == "union_tag_not_found":
            msg = f"needs a 'type' field, one of {err.get('ctx', {}).get('expected_tags', '')}"
        else:
            found = err.get("input")
            if not isinstance(found, (dict, list)):
                msg = f"{msg}; found {found!r}"
        problems.append(Problem(path, msg, line))
    # one message per location and text; the alternatives of a union in one sentence
    seen, out = set(), []
    for p in problems:
        key = (p.location, p.message)
        if key not in seen:
            seen.add(key)
            out.append(p)
    merged: list[Problem] = []
    for p in out:
        prev = merged[-1] if merged else None
        if (
            prev is not None
            and prev.location == p.location
            and prev.message.startswith("Input should be a valid ")
            and p.message.startswith("Input should be a valid ")
        ):
            a, _, found = prev.message.partition("; found ")
            b = p.message.partition("; found ")[0].replace("Input should be ", "")
            merged[-1] = Problem(p.location, f"{a} or {b}" + (f"; found {found}" if found else ""), prev.line)
        else:
            merged.append(p)
    return merged


def _all_field_names():
    from . import spec as S

    names = set()
    for obj in vars(S).values():
        if isinstance(obj, type) and issubclass(obj, pydantic.BaseModel):
            names.update(obj.model_fields)
    return sorted(names)


def spec_from_data(data, source: str | None = None, lines=None) -> MechanismSpec:
    """Validate plain data (as parsed from a file) into a :class:`MechanismSpec`."""
    lines = lines or {}
    if not isinstance(data, dict):
        raise MechanismFileError(
            [Problem((), f"the file must hold a mapping of fields, found {type(data).__name__}", 1)], source
        )
    try:
        return MechanismSpec.model_validate(data)
    except pydantic.ValidationError as exc:
        raise MechanismFileError(_problems_from_validation(exc, data, lines), source) from None


def locate_problems(problems, data, lines) -> list[Problem]:
    """The same problems with the file line of each one's field."""
    return [Problem(p.location, p.message, _locate(data, p.location, lines)[1]) for p in problems]


def validate_and_compile(
    data, spec_class, compile_fn, error_class, source=None, lines=None, compile_errors=(ModelError,), what="the file"
):
    """Validate file data with a pydantic spec class and compile it, reporting every problem by line.

    Shared by every file kind (mechanisms, cams, arms, ...).

    Parameters
    ----------
    data : object
        Plain data from :func:`read_mechanism_data`.
    spec_class : type of pydantic.BaseModel
    compile_fn : callable
        ``compile_fn(spec) -> object``; raises one of *compile_errors* (with ``.problems``).
    error_class : type
        A :class:`~kinematica.errors.ModelError` subclass, raised as ``error_class(problems, source)``.
    """
    lines = lines or {}
    if not isinstance(data, dict):
        raise error_class(
            [Problem((), f"{what} must hold a mapping of fields, found {type(data).__name__}", 1)], source
        )
    try:
        spec = spec_class.model_validate(data)
    except pydantic.ValidationError as exc:
        problems = _problems_from_validation(exc, data, lines)
        later = _later_stage_problems(data, exc, spec_class, compile_fn, compile_errors)
        seen = {(p.location, p.message) for p in problems}
        problems += [p for p in locate_problems(later, data, lines) if (p.location, p.message) not in seen]
        raise error_class(drop_echoes(problems), source) from None
    try:
        return compile_fn(spec)
    except compile_errors as exc:
        raise error_class(drop_echoes(locate_problems(exc.problems, data, lines)), source) from None


def drop_echoes(problems: list[Problem]) -> list[Problem]:
    """Leave out the problems that only echo an unreadable value reported at (or below) their field."""

    def echo(k, p):
        if "nan" in p.message and any(
            q is not p and tuple(q.location[: len(p.location)]) == tuple(p.location) and "nan" not in q.message
            for q in problems
        ):
            return True
        # a range check of the placeholder put in for a value already reported as unreadable
        return p.message.startswith(("must be", "must not")) and any(
            tuple(q.location) == tuple(p.location) for q in problems[:k]
        )

    return [p for k, p in enumerate(problems) if not echo(k, p)]


def _delete(node, path):
    for part in path[:-1]:
        node = node[part]
    del node[path[-1]]


def _later_stage_problems(data, exc, spec_class, compile_fn, compile_errors, rounds=4) -> list[Problem]:
    """The problems of the later stages (references, units, ranges, geometry) despite schema errors.

    The schema's refused fields are taken out of a copy of the data (a field, or the named entry
    that needs it when it is required) and the rest is validated and compiled; problems that could
    follow from a removal (under a removed path, naming a removed entry, connectivity) are left
    out.  Returns an empty list where nothing sound can be said.
    """
    work = copy.deepcopy(data)
    removed: list[tuple] = []
    for _ in range(rounds):
        before = list(removed)
        located = [(err, _locate(work, err["loc"], {})[0]) for err in exc.errors(include_url=False)]
        for err, path in located:
            if any(path[:k] in removed for k in range(len(path) + 1)) and path not in before:
                continue  # already taken out in this round
            if err["type"] == "missing" or path in before:
                path = path[:2]  # the entry of a named collection, e.g. ("joints", "A")
            if len(path) < 2 or not isinstance(path[-1], str) or any(not isinstance(x, str) for x in path[:2]):
                return []  # a top-level field or an element of a list: removing it would shift the rest
            try:
                _delete(work, path)
            except (KeyError, IndexError, TypeError):
                pass
            removed.append(path)
        try:
            spec = spec_class.model_validate(work)
            break
        except pydantic.ValidationError as again:
            exc = again
    else:
        return []
    try:
        compile_fn(spec)
        return []
    except compile_errors as cexc:
        found = list(getattr(cexc, "problems", []))
    except Exception:  # noqa: BLE001 - a partial description may trip what a full one would not
        return []
    entries = {p[1] for p in removed if len(p) == 2}

    def consequence(p: Problem) -> bool:
        loc = tuple(p.location)
        if any(loc[: len(r)] == r or r[: len(loc)] == loc for r in removed):
            return True
        if any(repr(name) in p.message for name in entries):
            return True
        return bool(entries) and ("connected" in p.message or "exist" in p.message)

    return [p for p in found if not consequence(p)]
