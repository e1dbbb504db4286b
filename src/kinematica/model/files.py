"""Mechanism files: YAML or JSON, with units, read with line numbers.

Errors name the file, the line, the field, what was expected and what was
found, and list every problem at once (:class:`~kinematica.errors.MechanismFileError`).
"""

from __future__ import annotations

import copy
import difflib
import io
import json
import os
import tempfile
from pathlib import Path

import pydantic
from ruamel.yaml import YAML
from ruamel.yaml.comments import CommentedMap, CommentedSeq
from ruamel.yaml.error import MarkedYAMLError, YAMLError

from ..errors import MechanismFileError, ModelError, Problem
from .mechanism import Mechanism, compile_mechanism
from .spec import MechanismSpec


def _plain(node, path=(), lines=None):
    """Convert ruamel's round-trip nodes to plain data, recording path -> line."""
    if isinstance(node, CommentedMap):
        out = {}
        for k, v in node.items():
            try:
                lines[(*path, k)] = node.lc.key(k)[0] + 1
            except (KeyError, TypeError, AttributeError):
                pass
            out[k] = _plain(v, (*path, k), lines)
        return out
    if isinstance(node, CommentedSeq):
        out = []
        for n, v in enumerate(node):
            try:
                lines[(*path, n)] = node.lc.item(n)[0] + 1
            except (KeyError, TypeError, AttributeError, IndexError):
                pass
            out.append(_plain(v, (*path, n), lines))
        return out
    if isinstance(node, str):
        return str(node)
    if isinstance(node, bool):
        return bool(node)
    if isinstance(node, int):
        return int(node)
    if isinstance(node, float):
        return float(node)
    return node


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
        if (prev is not None and prev.location == p.location and prev.message.startswith("Input should be a valid ")
                and p.message.startswith("Input should be a valid ")):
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
        raise MechanismFileError([Problem((), f"the file must hold a mapping of fields, found {type(data).__name__}",
                                          1)], source)
    try:
        return MechanismSpec.model_validate(data)
    except pydantic.ValidationError as exc:
        raise MechanismFileError(_problems_from_validation(exc, data, lines), source) from None


def locate_problems(problems, data, lines) -> list[Problem]:
    """The same problems with the file line of each one's field."""
    return [Problem(p.location, p.message, _locate(data, p.location, lines)[1]) for p in problems]


def validate_and_compile(data, spec_class, compile_fn, error_class, source=None, lines=None,
                         compile_errors=(ModelError,), what="the file"):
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
        raise error_class([Problem((), f"{what} must hold a mapping of fields, found {type(data).__name__}", 1)],
                          source)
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
        if "nan" in p.message and any(q is not p and tuple(q.location[:len(p.location)]) == tuple(p.location)
                                      and "nan" not in q.message for q in problems):
            return True
        # a range check of the placeholder put in for a value already reported as unreadable
        return p.message.startswith(("must be", "must not")) and any(
            tuple(q.location) == tuple(p.location) for q in problems[:k])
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
        if any(loc[:len(r)] == r or r[:len(loc)] == loc for r in removed):
            return True
        if any(repr(name) in p.message for name in entries):
            return True
        return bool(entries) and ("connected" in p.message or "exist" in p.message)

    return [p for p in found if not consequence(p)]


def read_file_data(path, error_class):
    """:func:`read_mechanism_data`, raising *error_class* instead (same problems)."""
    try:
        return read_mechanism_data(path)
    except MechanismFileError as exc:
        if error_class is MechanismFileError:
            raise
        raise error_class(exc.problems, str(path)) from None


def read_mechanism_data(path: str | os.PathLike):
    """Parse a YAML or JSON file into plain data and a map of path -> line."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise MechanismFileError([Problem((), "no such file")], str(path)) from None
    except (OSError, UnicodeDecodeError) as exc:
        raise MechanismFileError([Problem((), f"cannot read the file: {exc}")], str(path)) from None
    yaml = YAML(typ="rt")
    yaml.allow_duplicate_keys = False
    try:
        node = yaml.load(text)
    except MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        line = mark.line + 1 if mark is not None else None
        what = (exc.problem or str(exc)).strip()
        if "duplicate key" in str(exc):
            what = "a key appears twice: " + (exc.problem or "").strip()
        raise MechanismFileError([Problem((), f"the file does not parse: {what}", line)], str(path)) from None
    except YAMLError as exc:
        raise MechanismFileError([Problem((), f"the file does not parse: {exc}")], str(path)) from None
    if node is None:
        raise MechanismFileError([Problem((), "the file is empty", 1)], str(path))
    lines: dict = {}
    return _plain(node, (), lines), lines


def load_mechanism(path: str | os.PathLike) -> Mechanism:
    """Read, validate and compile a mechanism file (YAML or JSON).

    Parameters
    ----------
    path : str or path-like
        A ``.yaml``/``.yml`` or ``.json`` file.

    Returns
    -------
    Mechanism

    Raises
    ------
    MechanismFileError
        Naming the file, line, field, what was expected and what was found,
        for every problem at once.
    """
    source = str(path)
    data, lines = read_mechanism_data(path)
    return validate_and_compile(data, MechanismSpec, lambda spec: compile_mechanism(spec, source),
                                MechanismFileError, source, lines)


def spec_to_data(spec: MechanismSpec) -> dict:
    """The description as plain data, leaving out fields at their defaults."""
    return spec.model_dump(mode="json", exclude_defaults=True)


def dumps_mechanism(mech: Mechanism | MechanismSpec, fmt: str = "yaml") -> str:
    """The mechanism file text (``fmt`` is ``"yaml"`` or ``"json"``)."""
    spec = mech.spec if isinstance(mech, Mechanism) else mech
    data = spec_to_data(spec)
    # a type tag reads best first
    if fmt == "json":
        return json.dumps(data, indent=2) + "\n"
    yaml = YAML()
    yaml.default_flow_style = None
    yaml.width = 100
    buf = io.StringIO()
    yaml.dump(data, buf)
    return buf.getvalue()


def save_mechanism(mech: Mechanism | MechanismSpec, path: str | os.PathLike) -> None:
    """Write a mechanism file, YAML or JSON by the extension, atomically.

    The file is written next to *path* and renamed over it, so an existing
    file is never left half-written.
    """
    path = Path(path)
    fmt = "json" if path.suffix.lower() == ".json" else "yaml"
    write_text_atomic(path, dumps_mechanism(mech, fmt))


def write_text_atomic(path: Path, text: str) -> None:
    """Write *text* to *path* through a temporary file and an atomic rename."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", dir=path.parent)
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            fh.write(text)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise
