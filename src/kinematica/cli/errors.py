"""The one map from what went wrong to the exit code, and how it is shown (never a traceback).

======  ===================================================================================
code    meaning
======  ===================================================================================
0       success
1       partial result: written, but some samples could not be assembled / did not converge
2       bad input: a file, the model, units, option values, output paths, a request above the
        memory budget -- every user mistake
3       nothing could be computed (no sample assembles, the integration failed at once)
4       a genuine bug: "internal error ... please report"
======  ===================================================================================
"""

from __future__ import annotations

import sys
from contextlib import contextmanager

from rich.console import Console
from rich.text import Text

from ..errors import AssemblyError, KinematicaError
from ..units import UnitError

__all__ = [
    "EXIT_OK",
    "EXIT_PARTIAL",
    "EXIT_INPUT",
    "EXIT_NOTHING",
    "EXIT_INTERNAL",
    "CommandExit",
    "bad_input",
    "exit_code_for",
    "message_for",
    "print_error",
    "quiet_unraisable",
    "err_console",
]

EXIT_OK, EXIT_PARTIAL, EXIT_INPUT, EXIT_NOTHING, EXIT_INTERNAL = 0, 1, 2, 3, 4

err_console = Console(stderr=True)


class CommandExit(Exception):
    """End a command with *code*, printing *message* (when not empty) on stderr."""

    def __init__(self, code: int, message: str = "", label: str = "error"):
        super().__init__(message)
        self.code, self.message, self.label = code, message, label


def bad_input(message: str) -> CommandExit:
    """A user mistake found by the command line itself (an option value, a path): exit 2."""
    return CommandExit(EXIT_INPUT, message)


def _is_pint_error(exc: BaseException) -> bool:
    pint = sys.modules.get("pint")
    errors = getattr(pint, "errors", None)
    base = getattr(errors, "PintError", None)
    return base is not None and isinstance(exc, base)


def exit_code_for(exc: BaseException) -> int:
    """The exit code of an exception that ended a command (see the module docstring)."""
    if isinstance(exc, CommandExit):
        return exc.code
    if isinstance(exc, AssemblyError):
        return EXIT_NOTHING
    if isinstance(exc, (KinematicaError, UnitError)) or _is_pint_error(exc):
        return EXIT_INPUT
    if isinstance(exc, MemoryError):  # a request the budget estimate let through
        return EXIT_INPUT
    if isinstance(exc, OSError):  # a file that cannot be read or written: the environment, not a bug
        return EXIT_INPUT
    return EXIT_INTERNAL


def message_for(exc: BaseException) -> str:
    """What the user reads for an exception (no traceback)."""
    if isinstance(exc, CommandExit):
        return exc.message
    if isinstance(exc, MemoryError):
        return (
            "not enough memory for this request; ask for fewer samples, points or designs "
            "(or lower KINEMATICA_MEMORY_BUDGET so that it is refused before it starts)"
        )
    if isinstance(exc, OSError) and exc.filename is not None:
        return f"{exc.filename}: {exc.strerror or exc}"
    if exit_code_for(exc) == EXIT_INTERNAL:
        return f"{type(exc).__name__}: {exc}\nplease report this with the command line and the input file(s)"
    return str(exc)


def print_error(message: str, label: str = "error") -> None:
    """Print a message on stderr; its text is never read as rich markup."""
    style = "bold red" if label in ("error", "internal error") else "bold yellow"
    err_console.print(Text.assemble((f"{label}: ", style), message), highlight=False, soft_wrap=True)


def _silent_hook(unraisable) -> None:
    """Exceptions in destructors (a Dask client that never connected) are not the user's business."""
    obj = getattr(unraisable, "object", None)
    mod = getattr(obj, "__module__", "") or getattr(type(obj), "__module__", "") or ""
    if mod.split(".")[0] in ("distributed", "tornado", "asyncio", "dask"):
        return
    exc = getattr(unraisable, "exc_value", None)
    print_error(f"ignored {type(exc).__name__} in {obj!r}: {exc}", "warning")


@contextmanager
def quiet_unraisable():
    """While inside, an exception raised in a destructor prints one line, not a traceback."""
    previous = sys.unraisablehook
    sys.unraisablehook = _silent_hook
    try:
        yield
    finally:
        import gc

        gc.collect()  # run the destructors of what the command left behind while the hook is ours
        sys.unraisablehook = previous
