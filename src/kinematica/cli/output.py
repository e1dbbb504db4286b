"""The one output-folder writer of every command, and the one file-name sanitiser.

:class:`OutputFolder` writes a command's results into a temporary folder beside ``-o`` and
moves them into place only when everything has been written:

* an interrupted or failed run leaves the old folder exactly as it was, and nothing half-written;
* the folder lists what it wrote in ``.kinematica-outputs.json``; the next run into the same
  folder removes the files of the earlier run it does not write again (no stale ``report.html``
  after ``--no-report``), and never touches files that kinematica did not write;
* every path is checked before anything is computed (:func:`check_output_folder`): a file in the
  way, a parent that is a file, a folder that cannot be written are bad input (exit 2).

Names that come from the user (gears, links, mechanisms) become file names only through
:func:`safe_filename`; nothing is ever written outside ``-o``.

Design sweeps are resumable: their folder is their state (chunks appear as they are computed),
so :mod:`kinematica.cli.sweep` checks the path here and leaves the folder to
:func:`kinematica.synthesis.sweep.run_sweep`, which validates everything before it writes.
"""

from __future__ import annotations

import json
import os
import re
import shutil
import tempfile
import unicodedata
from pathlib import Path

from ..errors import KinematicaError

__all__ = ["MANIFEST", "OutputError", "OutputFolder", "check_output_file", "check_output_folder", "safe_filename"]

#: the list of files the last run wrote into a folder
MANIFEST = ".kinematica-outputs.json"
#: longest file name written (characters, suffix included); file systems allow 255 bytes
MAX_NAME = 120

_RESERVED = {"con", "prn", "aux", "nul", *(f"com{i}" for i in range(1, 10)), *(f"lpt{i}" for i in range(1, 10))}


class OutputError(KinematicaError, ValueError):
    """An output path that cannot be written: a file in the way, a parent that is a file, no permission."""


def safe_filename(name, suffix: str = "", taken: set | None = None, max_len: int = MAX_NAME) -> str:
    """A file name made from user text: one path component, printable, bounded, unique in *taken*.

    Path separators, ``..``, control and format characters and characters that Windows refuses
    become ``_``; leading dots and spaces are dropped (no hidden or relative names); reserved
    device names get a ``_`` prefix; the name is cut to *max_len* characters; when *taken* is given
    (names already used, compared case-insensitively) ``-2``, ``-3``, ... resolve collisions and the
    result is added to it.

    >>> safe_filename("../../etc/passwd", ".svg")
    'etc_passwd.svg'
    """
    text = unicodedata.normalize("NFC", str(name))
    text = "".join("_" if unicodedata.category(ch) in ("Cc", "Cf", "Zl", "Zp") else ch for ch in text)
    text = re.sub(r'[/\\:*?"<>|]', "_", text)
    text = re.sub(r"\.{2,}", "_", text)
    text = re.sub(r"_+", "_", text).strip(" ._") or "unnamed"
    if text.split(".")[0].lower() in _RESERVED:
        text = "_" + text
    room = max(1, max_len - len(suffix) - 4)  # 4: room for a collision counter
    text = text[:room].rstrip(" .") or "unnamed"
    candidate = text + suffix
    if taken is not None:
        lower = {t.lower() for t in taken}
        k = 2
        while candidate.lower() in lower:
            candidate = f"{text}-{k}{suffix}"
            k += 1
        taken.add(candidate)
    return candidate


def _absolute(path) -> Path:
    return Path(os.path.abspath(os.fspath(path)))


def _nearest_existing(path: Path) -> Path:
    p = path
    while not p.exists() and p != p.parent:
        p = p.parent
    return p


def check_output_folder(out, option: str = "-o") -> Path:
    """Check that *out* is, or can become, a writable folder; nothing is created.  Returns it absolute.

    Raises
    ------
    OutputError
    """
    shown = os.fspath(out)
    out = _absolute(out)
    if out.exists() and not out.is_dir():
        raise OutputError(f"{option} {shown}: exists and is not a folder; give a folder for the results")
    anc = _nearest_existing(out if out.exists() else out.parent)
    if not anc.is_dir():
        raise OutputError(f"{option} {shown}: {anc} is a file, so no folder can be made below it")
    target = out if out.exists() else anc
    if not os.access(target, os.W_OK | os.X_OK):
        raise OutputError(f"{option} {shown}: {target} is not writable")
    return out


def check_output_file(path, option: str = "-o") -> Path:
    """Check that the file *path* can be written (its folder exists or can be made; it is not a folder)."""
    shown = os.fspath(path)
    p = _absolute(path)
    if p.is_dir():
        raise OutputError(f"{option} {shown}: is a folder; give a file name")
    check_output_folder(p.parent, option)
    return p


class OutputFolder:
    """Write results into a temporary folder beside *out*; move them into place on success.

    Use as a context manager::

        with OutputFolder(out) as w:
            write_table(res, w.tmp)              # anything written into w.tmp
            w.file("summary.json").write_text(...)
            w.file(w.name("user name", ".svg"))  # sanitised, unique
        # here every file is in *out*, the files of an earlier run not written again are gone

    An exception inside the block removes the temporary folder and leaves *out* as it was.
    *owns* names the files this command may write (``"report.html"``, ``"*.png"``): in a folder that
    an older version wrote without a manifest, those not written again are removed too.
    ``replace=False`` only adds files (``examples``): nothing of an earlier run is removed.
    """

    def __init__(self, out, option: str = "-o", owns=(), replace: bool = True):
        self.owns = tuple(owns)
        self.replace = replace
        self.shown = os.fspath(out)
        self.out = check_output_folder(out, option)
        self.option = option
        self.tmp: Path | None = None
        self.names: set[str] = set()
        self.written: list[Path] = []

    # -- inside the block ---------------------------------------------------------------------------
    def name(self, user_name, suffix: str = "") -> str:
        """A safe, unique file name for *user_name* (see :func:`safe_filename`)."""
        return safe_filename(user_name, suffix, self.names)

    def file(self, relative: str) -> Path:
        """The temporary path of the result *relative* (a name from the program, or from :meth:`name`)."""
        rel = Path(relative)
        if rel.is_absolute() or any(part in ("", ".", "..") for part in rel.parts):
            raise OutputError(f"refusing to write {relative!r}: not a plain name inside {self.shown}")
        self.names.add(rel.as_posix())
        p = self.tmp / rel
        p.parent.mkdir(parents=True, exist_ok=True)
        return p

    def final(self, tmp_path) -> Path:
        """Where a file written into the temporary folder will be once the run succeeds."""
        return self.out / Path(tmp_path).resolve().relative_to(self.tmp.resolve())

    # -- the context ----------------------------------------------------------------------------------
    def __enter__(self) -> OutputFolder:
        parent = self.out.parent
        try:
            parent.mkdir(parents=True, exist_ok=True)
            here = parent if os.access(parent, os.W_OK | os.X_OK) or not self.out.exists() else self.out
            self.tmp = Path(tempfile.mkdtemp(prefix=f".{self.out.name or 'out'}.tmp-", dir=here))
        except OSError as exc:
            raise OutputError(
                f"{self.option} {self.shown}: cannot create the results folder: {exc.strerror or exc}"
            ) from None
        return self

    def __exit__(self, exc_type, exc, tb) -> bool:
        try:
            if exc_type is None:
                self._commit()
        finally:
            if self.tmp is not None and self.tmp.exists():
                shutil.rmtree(self.tmp, ignore_errors=True)
        return False

    def _commit(self) -> None:
        rels = sorted(
            p.relative_to(self.tmp).as_posix() for p in self.tmp.rglob("*") if p.is_file() and p.name != MANIFEST
        )
        if self.replace:
            self._write_manifest(rels)
        try:
            if not self.out.exists():
                os.rename(self.tmp, self.out)  # one atomic step
                self.tmp = None
            else:
                self._move(rels)
        except OSError as exc:
            raise OutputError(
                f"{self.option} {self.shown}: cannot move the results into place: {exc.strerror or exc}"
            ) from None
        self.written = [self.out / rel for rel in rels]

    def _write_manifest(self, rels):
        (self.tmp / MANIFEST).write_text(
            json.dumps({"written_by": "kinematica", "files": rels}, indent=1) + "\n", encoding="utf-8"
        )

    def _move(self, rels):
        root = self.out.resolve()
        for rel in rels:  # check first: a folder in the way must not leave half the files moved
            dest = self.out / rel
            if dest.is_dir():
                raise OutputError(f"{self.option} {self.shown}: {dest} is a folder; cannot write {rel}")
            if dest.parent.exists() and root != dest.parent.resolve() and root not in dest.parent.resolve().parents:
                raise OutputError(
                    f"{self.option} {self.shown}: {dest.parent} leads outside the folder; cannot write {rel}"
                )
        old = set()
        if self.replace:
            old = set(self._old_manifest())
            for pattern in self.owns:
                old.update(p.name for p in self.out.glob(pattern) if p.is_file())
        for rel in rels:
            dest = self.out / rel
            dest.parent.mkdir(parents=True, exist_ok=True)
            os.replace(self.tmp / rel, dest)
        for rel in sorted(old - set(rels)):  # stale results of an earlier run
            p = self.out / rel
            if p.is_file() and root in p.resolve().parents:
                p.unlink()
        if self.replace:
            os.replace(self.tmp / MANIFEST, self.out / MANIFEST)

    def _old_manifest(self) -> list[str]:
        try:
            data = json.loads((self.out / MANIFEST).read_text(encoding="utf-8"))
            files = data.get("files", [])
            return [f for f in files if isinstance(f, str) and ".." not in Path(f).parts and not Path(f).is_absolute()]
        except (OSError, ValueError, AttributeError):
            return []
