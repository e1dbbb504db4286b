"""Bad-input cases whose fix has not landed yet (issue 13): not collected by a plain ``pytest``.

The cases themselves are the contract and live in ``tests/test_bad_input.py`` (``CASES`` and
``STALE_CASES``); this file names those that fail on the current tree, each with what it got
(exit code and the first line of the message), so that ``test_bad_input.py`` leaves them out.
Run them with ``pytest tests/pending_bad_input.py``; when one passes, delete its line here and it
becomes part of the collected suite.
"""

from __future__ import annotations

PENDING: dict[str, str] = {}

#: file kinds of tests/test_fuzz_cli.py whose fuzzing still finds failures: kind -> the first finding
PENDING_FUZZ: dict[str, str] = {}


def pytest_generate_tests(metafunc):
    import test_bad_input as T

    if metafunc.function.__name__ == "test_pending":
        metafunc.parametrize("case", T.WAITING, ids=str)
    elif metafunc.function.__name__ == "test_pending_fuzz":
        metafunc.parametrize("kind", list(PENDING_FUZZ))
    elif metafunc.function.__name__ == "test_pending_stale":
        metafunc.parametrize("case", T.WAITING_STALE, ids=str)


def test_pending(case, tmp_path):
    import test_bad_input as T

    T.run_case(case, tmp_path)


def test_pending_stale(case, tmp_path):
    import test_bad_input as T

    T.stale_case(tmp_path, case.first, case.second, case.files)


def test_pending_fuzz(kind):
    import test_fuzz_cli as F

    F.fuzz_kind(kind)


def _status():
    """Print what every pending case gets now: ``python tests/pending_bad_input.py``."""
    import tempfile
    from pathlib import Path

    import test_bad_input as T

    for case in T.WAITING:
        with tempfile.TemporaryDirectory() as d:
            try:
                T.run_case(case, Path(d))
                print(f"{case.id}: PASSES now (remove it from PENDING)")
            except AssertionError as exc:
                print(f"{case.id}: {str(exc).splitlines()[0][:200]}")
                print(
                    "    " + next((ln for ln in str(exc).split("--- stderr")[-1].splitlines() if ln.strip()), "")[:200]
                )


def test_pending_ids_name_cases():
    import test_bad_input as T

    known = {c.id for c in T.CASES} | {c.id for c in T.STALE_CASES}
    assert set(PENDING) <= known, sorted(set(PENDING) - known)


if __name__ == "__main__":
    import sys
    from pathlib import Path

    sys.path.insert(0, str(Path(__file__).resolve().parent))
    import pending_bad_input  # noqa: F401 - the module under its own name, for test_bad_input's import

    pending_bad_input._status()
