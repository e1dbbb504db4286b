"""A fuzzer over every file kind, driving the command line (issue 13).

Each example takes a valid bundled file (mechanism YAML and JSON, cam, gear, arm, URDF, synthesis
motion and path problems, sweep), applies one to three mutations — a deleted key or element, a
value swapped for another type, NaN / inf / huge / negative / zero numbers, text, a unit of the
wrong kind, a renamed key or reference, a truncated file — and runs the command that reads it.
Whatever the input, the command must end with an exit code in {0, 1, 2, 3} (4 is a bug), with no
traceback and no "internal error", and must write nothing outside its ``-o`` folder.

Size: about 1 000 mutants in all (``max_examples`` per file kind, derandomised, no example
database, so a run is reproducible).  ``KINEMATICA_FUZZ_EXAMPLES=N`` sets the total (the kinds
share it by weight); ``KINEMATICA_FUZZ_RECORD=file.jsonl`` records every failing mutant there (and
the counts) and goes on instead of stopping at the first; ``KINEMATICA_FUZZ_SEED=k`` makes a run
random from seed k, so that several long runs see different mutants.
"""

from __future__ import annotations

import contextlib
import copy
import io
import json
import os
import re
import resource
import tempfile
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, seed, settings
from hypothesis import strategies as st

HERE = Path(__file__).resolve().parent
BAD = HERE / "bad_inputs"


def _examples() -> Path:
    import kinematica

    return Path(kinematica.__file__).resolve().parent / "examples_data"


EX = _examples()

#: file kind -> (source file, the command run on the mutant m.<suffix> (with -o out where it writes), weight)
KINDS = {
    "mechanism": (EX / "four_bar.yaml", ["check", "m.yaml"], 120),
    "mechanism-analyze": (
        EX / "dynamics/slider_crank_term2.yaml",
        ["analyze", "m.yaml", "-o", "out", "--steps", "8", "--no-plots", "--no-report", "-q"],
        80,
    ),
    "mechanism-json": (BAD / "four_bar.json", ["check", "m.json"], 50),
    "mechanism-masses": (EX / "dynamics/four_bar_term1.yaml", ["check", "m.yaml"], 50),
    "cam": (EX / "cams/roller_cam.yaml", ["cam", "m.yaml", "-o", "out", "--points", "64", "--no-plots", "-q"], 100),
    "cam-rocker": (
        EX / "cams/rocker_cam.yaml",
        ["cam", "m.yaml", "-o", "out", "--points", "64", "--no-plots", "-q"],
        50,
    ),
    "gears": (EX / "gears/shifted_pair.yaml", ["gears", "m.yaml", "-o", "out", "-q"], 80),
    "gear-trains": (EX / "gears/trains.yaml", ["gears", "m.yaml", "-q"], 80),
    "arm": (EX / "arms/horn_chain.yaml", ["arm", "m.yaml", "-o", "out", "--steps", "5", "--no-plots"], 80),
    "urdf": (EX / "arms/horn_chain.urdf", ["arm", "m.urdf", "-o", "out", "--steps", "5", "--no-plots"], 80),
    "synth-motion": (BAD / "motion3.yaml", ["synth", "motion", "m.yaml", "-o", "out", "-q"], 70),
    "synth-path": (BAD / "path6.yaml", ["synth", "path", "m.yaml", "-o", "out", "-q"], 60),
    "sweep": (BAD / "sweep_small.yaml", ["sweep", "m.yaml", "-o", "out", "-j", "1", "-q"], 60),
}
TOTAL = int(os.environ.get("KINEMATICA_FUZZ_EXAMPLES", "1000"))
RECORD = os.environ.get("KINEMATICA_FUZZ_RECORD")
#: KINEMATICA_FUZZ_SEED=k: a random (not derandomised) run from seed k, for more mutants in several runs
SEED = int(os.environ["KINEMATICA_FUZZ_SEED"]) if os.environ.get("KINEMATICA_FUZZ_SEED") else None
_WEIGHT = sum(w for _, _, w in KINDS.values())


def examples_for(kind: str) -> int:
    return max(1, round(TOTAL * KINDS[kind][2] / _WEIGHT))


#: replacement values: every type and every awkward number
WEIRD = [
    None,
    True,
    False,
    "",
    " ",
    "abc",
    "nan",
    "inf",
    "-inf",
    "1e999",
    "1e308",
    "-1e308",
    float("nan"),
    float("inf"),
    -float("inf"),
    1e308,
    -1e308,
    1e-308,
    0,
    0.0,
    -1,
    -1.5,
    1,
    2,
    3,
    7,
    10**9,
    2**63,
    10**400,
    0.5,
    [],
    {},
    [1, 2],
    [1, 2, 3, 4],
    {"a": 1},
    "5 kg",
    "3 rpm",
    "2 deg",
    "-5 mm",
    "0 mm",
    "1e308 m",
    "nan m",
    "../../x",
    "/etc/passwd",
    "x" * 300,
    "__import__('os').getcwd()",
    "9**9**9",
    "t",
    "sin(t)",
    "1/0",
    "ground",
    "crank",
    "O2",
    "rise",
    "dwell",
]
DOC_EXTRA = ["zzz", "ground", "coupler", "A", "B", "O4"]


def _paths(node, prefix=()):
    """Every path (tuple of keys and indices) into *node*, the root excluded."""
    out = []
    if isinstance(node, dict):
        items = list(node.items())
    elif isinstance(node, list):
        items = list(enumerate(node))
    else:
        return out
    for k, v in items:
        out.append((*prefix, k))
        out.extend(_paths(v, (*prefix, k)))
    return out


def _get(node, path):
    for k in path:
        node = node[k]
    return node


def _strings(node):
    if isinstance(node, str):
        yield node
    elif isinstance(node, dict):
        for k, v in node.items():
            yield str(k)
            yield from _strings(v)
    elif isinstance(node, list):
        for v in node:
            yield from _strings(v)


def mutate_data(data, draw):
    """Apply one mutation drawn with *draw* to *data* (in place); return its description."""
    paths = _paths(data)
    if not paths:
        return "no paths"
    path = draw(st.sampled_from(paths))
    parent = _get(data, path[:-1])
    key = path[-1]
    op = draw(
        st.sampled_from(
            ["delete", "replace", "replace", "replace", "rename-key", "reference", "swap-type", "scale", "duplicate"]
        )
    )
    value = parent[key]
    if op == "delete":
        del parent[key]
    elif op == "replace":
        parent[key] = copy.deepcopy(draw(st.sampled_from(WEIRD)))
    elif op == "rename-key" and isinstance(parent, dict):
        new = draw(
            st.sampled_from([str(key) + "x", str(key)[:-1] or "k", str(key).upper(), "", "../" + str(key), "a" * 200])
        )
        parent[new] = parent.pop(key)
        return f"rename {path} -> {new!r}"
    elif op == "reference":
        names = sorted(set(_strings(data)) | set(DOC_EXTRA))
        parent[key] = draw(st.sampled_from(names))
    elif op == "swap-type":
        parent[key] = (
            ([value] if not isinstance(value, list) else (value[0] if value else {}))
            if draw(st.booleans())
            else str(value)
        )
    elif op == "scale" and isinstance(value, (int, float)) and not isinstance(value, bool):
        f = draw(st.sampled_from([-1, 0, 1e-12, 1e12, 1e300, 1.5]))
        parent[key] = value * f
    elif op == "duplicate" and isinstance(parent, list):
        parent.insert(key, copy.deepcopy(value))
    else:
        parent[key] = copy.deepcopy(draw(st.sampled_from(WEIRD)))
        op = "replace"
    shown = op in ("replace", "reference", "swap-type", "scale") and (
        key in parent if isinstance(parent, dict) else key < len(parent)
    )
    return f"{op} {path}" + (f" = {parent[key]!r}"[:120] if shown else "")


def dump(data, suffix: str) -> str:
    if suffix == ".json":
        return json.dumps(data, indent=1, default=str)
    from ruamel.yaml import YAML

    y = YAML(typ="safe")
    y.default_flow_style = None
    buf = io.StringIO()
    y.dump(data, buf)
    return buf.getvalue()


_ATTR = re.compile(r'(\w+)="([^"]*)"')


def mutate_xml(text: str, draw) -> tuple[str, str]:
    """A text-level mutation of a URDF: an attribute value, a deleted element, a renamed reference."""
    op = draw(st.sampled_from(["attr", "attr", "attr", "delete-line", "reference", "duplicate-line"]))
    lines = text.splitlines(keepends=True)
    if op in ("delete-line", "duplicate-line"):
        i = draw(st.integers(0, len(lines) - 1))
        if op == "delete-line":
            return "".join(lines[:i] + lines[i + 1 :]), f"delete line {i + 1}: {lines[i].strip()[:80]}"
        return "".join(lines[: i + 1] + lines[i:]), f"duplicate line {i + 1}: {lines[i].strip()[:80]}"
    attrs = list(_ATTR.finditer(text))
    m = draw(st.sampled_from(attrs))
    if op == "reference":
        names = sorted({a.group(2) for a in attrs if a.group(1) in ("link", "name")} | {"nowhere"})
        new = draw(st.sampled_from(names))
    else:
        new = draw(
            st.sampled_from(
                [
                    "",
                    "nan",
                    "inf",
                    "-1",
                    "0",
                    "1e308",
                    "-1e308",
                    "abc",
                    "1 2",
                    "1 2 3 4",
                    "nan nan nan",
                    "1e308 0 0",
                    "0 0 0",
                    "&amp;",
                    "x" * 300,
                    "1e999",
                ]
            )
        )
    return text[: m.start(2)] + new + text[m.end(2) :], f"{m.group(1)}={m.group(2)!r} -> {new!r}"


def make_mutant(kind: str, draw) -> tuple[str, list]:
    """A mutant of *kind*'s source file: (text, the mutations applied)."""
    src = KINDS[kind][0]
    text = src.read_text(encoding="utf-8")
    ops = []
    n = draw(st.integers(1, 3))
    if src.suffix == ".urdf":
        for _ in range(n):
            text, d = mutate_xml(text, draw)
            ops.append(d)
    else:
        from ruamel.yaml import YAML

        data = YAML(typ="safe").load(text)
        for _ in range(n):
            ops.append(mutate_data(data, draw))
        text = dump(data, src.suffix)
    if draw(st.integers(0, 9)) == 0:  # one mutant in ten is also truncated
        cut = draw(st.integers(0, max(0, len(text) - 1)))
        text = text[:cut]
        ops.append(f"truncate at {cut}")
    return text, ops


@contextlib.contextmanager
def memory_ceiling(extra: int = 6 << 30):
    """A soft address-space limit (the current size + *extra*) while fuzzing: a mutant that asks for
    all the memory ends in MemoryError (exit 4, a finding) instead of taking the machine down."""
    soft, hard = resource.getrlimit(resource.RLIMIT_AS)
    with open("/proc/self/status") as fh:
        vm = next(int(ln.split()[1]) * 1024 for ln in fh if ln.startswith("VmSize:"))
    limit = vm + extra if hard == resource.RLIM_INFINITY else min(hard, vm + extra)
    resource.setrlimit(resource.RLIMIT_AS, (limit, hard))
    try:
        yield
    finally:
        resource.setrlimit(resource.RLIMIT_AS, (soft, hard))


def snapshot(root: Path) -> dict:
    snap = {}
    for p in root.rglob("*"):
        if p.is_file():
            with contextlib.suppress(OSError):
                snap[p.relative_to(root).as_posix()] = p.stat().st_mtime_ns, p.stat().st_size
    return snap


def run_mutant(kind: str, text: str, ops: list) -> str | None:
    """Run *kind*'s command on *text*; return None if the contract holds, else what went wrong."""
    from test_bad_input import invoke

    src, args, _ = KINDS[kind]
    with tempfile.TemporaryDirectory(prefix="kinfuzz") as d:
        w = Path(d) / "w"
        w.mkdir()
        (w / f"m{src.suffix}").write_text(text, encoding="utf-8")
        before = snapshot(Path(d))
        code, out, err = invoke(args, w, timeout=30)
        after = snapshot(Path(d))
    problems = []
    if code not in (0, 1, 2, 3):
        problems.append(f"exit {code}")
    if "Traceback (most recent call last)" in out + err:
        problems.append("traceback")
    if "internal error" in err.lower():
        problems.append("internal error")
    outside = sorted(
        p
        for p in set(before) | set(after)
        if before.get(p) != after.get(p) and not p.startswith("w/out/") and p != "w/out"
    )
    if outside:
        problems.append(f"written outside -o: {outside}")
    if not problems:
        return None
    first = next((ln for ln in err.splitlines() if ln.strip()), "")
    return f"{kind}: {'; '.join(problems)}: {first[:300]}\n  mutations: {ops}"


def _record(kind, text, ops, why):
    with open(RECORD, "a", encoding="utf-8") as fh:
        fh.write(json.dumps({"kind": kind, "ops": ops, "why": why, "text": text}) + "\n")


def fuzz_kind(kind: str):
    """The hypothesis test body for one file kind."""

    @settings(
        max_examples=examples_for(kind),
        deadline=None,
        derandomize=SEED is None,
        database=None,
        suppress_health_check=list(HealthCheck),
        print_blob=False,
    )
    @given(st.data())
    def run(data):
        text, ops = make_mutant(kind, data.draw)
        why = run_mutant(kind, text, ops)
        if why is not None and RECORD:
            _record(kind, text, ops, why)
            return
        assert why is None, why + "\n--- the mutant:\n" + text[:2000]

    count = [0]
    inner = run.hypothesis.inner_test

    def counted(data):
        count[0] += 1
        if RECORD and count[0] % 100 == 0:
            with open(RECORD, "a", encoding="utf-8") as fh:
                fh.write(json.dumps({"kind": kind, "seed": SEED, "progress": count[0]}) + "\n")
        inner(data)

    run.hypothesis.inner_test = counted
    if SEED is not None:
        run = seed(SEED)(run)
    try:
        with memory_ceiling():
            run()
    finally:
        if RECORD:
            with open(RECORD, "a", encoding="utf-8") as fh:
                fh.write(json.dumps({"kind": kind, "seed": SEED, "count": count[0]}) + "\n")


def _pending_kinds() -> dict:
    if str(HERE) not in __import__("sys").path:
        __import__("sys").path.insert(0, str(HERE))
    from pending_bad_input import PENDING_FUZZ

    return PENDING_FUZZ


ACTIVE_KINDS = [k for k in KINDS if k not in _pending_kinds()]


@pytest.mark.parametrize("kind", ACTIVE_KINDS)
def test_fuzz_cli(kind):
    fuzz_kind(kind)
