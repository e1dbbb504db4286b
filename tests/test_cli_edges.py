"""The edges of the command line: one exit-code map, one output writer, bounded requests, strict JSON.

Every case asserts the exit code, a message naming the fault, and what is (not) on disk afterwards.
"""

from __future__ import annotations

import ast
import json
import os
import resource
import subprocess
import sys
import tracemalloc
from pathlib import Path

import pytest

from kinematica import budget
from kinematica.cli import main
from kinematica.cli.output import MANIFEST, OutputError, OutputFolder, safe_filename
from kinematica.errors import KinematicaError, ResourceLimitError
from kinematica.report.jsonout import to_strict_json

ROOT = Path(__file__).resolve().parents[1]
EX = ROOT / "examples"
GiB = 2**30


def run(args, capsys):
    code = main([str(a) for a in args])
    out = capsys.readouterr()
    assert "Traceback" not in out.err
    return code, out.out, out.err


def strict_loads(text: str):
    def refuse(name):
        raise AssertionError(f"non-strict JSON constant {name}")

    return json.loads(text, parse_constant=refuse)


def tree(folder: Path) -> dict:
    """Every file under *folder* with its bytes."""
    return {p.relative_to(folder).as_posix(): p.read_bytes() for p in sorted(folder.rglob("*")) if p.is_file()}


def _sweep_file(path: Path, steps: int = 4, params: int = 2, method: str = "grid") -> Path:
    names = ["crank", "coupler", "rocker", "coupler_angle", "ground"][:params]
    lo = {"crank": 15, "coupler": 60, "rocker": 40, "coupler_angle": -90, "ground": 95}
    lines = [
        "name: edge sweep",
        "units: {length: mm, angle: deg}",
        "mechanism: {type: four_bar, ground: 100, crank: 25, coupler: 90, rocker: 70, speed: 120 rpm}",
        "parameters:",
    ]
    lines += [f"  {n}: {{min: {lo[n]}, max: {lo[n] + 20}, steps: {steps}}}" for n in names]
    lines += [
        f"sampling: {{method: {method}}}",
        "angles: 12",
        "metrics: [grashof, transmission_min]",
        "pareto: {maximize: [transmission_min]}",
        "chunk_size: 50",
    ]
    path.write_text("\n".join(lines) + "\n")
    return path


# --------------------------------------------------------------------------------------------------
# the error -> exit-code map
# --------------------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "args, fault",
    [
        (["cam", EX / "cams" / "roller_cam.yaml", "--tolerance", "0.01 kg"], "--tolerance '0.01 kg'"),
        (["cam", EX / "cams" / "roller_cam.yaml", "--tolerance", "-1 mm"], "--tolerance"),
        (["geneva", "--crank-radius", "5 kg"], "--crank-radius '5 kg'"),
        (["geneva", "--crank-radius", "inf"], "--crank-radius"),
        (["geneva", "--speed", "fast"], "--speed 'fast'"),
        (["simulate", EX / "dynamics" / "four_bar_term1.yaml", "--t-end", "inf"], "--t-end must be a finite"),
        (["simulate", EX / "dynamics" / "four_bar_term1.yaml", "--t-end", "nan"], "--t-end"),
        (["simulate", EX / "dynamics" / "four_bar_term1.yaml", "--t-end", "-1"], "--t-end must be greater than 0"),
        (["simulate", EX / "dynamics" / "four_bar_term1.yaml", "--t-end", "0.1", "--rtol", "-1"], "--rtol"),
        (["simulate", EX / "dynamics" / "four_bar_term1.yaml", "--t-end", "0.1", "--rtol", "0"], "--rtol"),
        (["simulate", EX / "dynamics" / "four_bar_term1.yaml", "--t-end", "0.1", "--method", "Euler"], "--method"),
        (["simulate", EX / "dynamics" / "four_bar_term1.yaml", "--t-end", "0.1", "--effort", "crank=1 fast"], "crank"),
        (["sweep", EX / "sweeps" / "crank_rocker.yaml", "-j", "0"], "-j/--workers must be at least 1, got 0"),
        (["sweep", EX / "sweeps" / "crank_rocker.yaml", "-j", "-3"], "got -3"),
        (["sweep", EX / "sweeps" / "crank_rocker.yaml", "--chunk-size", "0"], "--chunk-size must be at least 1"),
        (["sweep", EX / "sweeps" / "crank_rocker.yaml", "--timeout", "inf"], "--timeout"),
        (["analyze", EX / "four_bar.yaml", "--frames", "100000"], "--frames = 100,000 is more than the limit"),
        (["analyze", EX / "four_bar.yaml", "--frames", "0"], "--frames must be a whole number of at least 1"),
        (["analyze", EX / "four_bar.yaml", "--steps", "1"], "--steps must be a whole number of at least 2"),
        (["analyze", EX / "four_bar.yaml", "--method", "magic"], "--method"),
        (["analyze", EX / "four_bar.yaml", "--assembly", "B=upside_down"], "--assembly B"),
        (["arm", "horn", "--duration", "inf"], "--duration"),
        (
            [
                "synth",
                "function",
                "--f",
                "x",
                "--x",
                "1",
                "2",
                "--theta2",
                "0",
                "90",
                "--theta4",
                "0",
                "90",
                "--points",
                "0",
            ],
            "--points",
        ),
        (["synth", "function", "--f", "x", "--x", "1", "inf", "--theta2", "0", "90", "--theta4", "0", "90"], "--x"),
        (
            [
                "synth",
                "function",
                "--f",
                "x",
                "--x",
                "1",
                "2",
                "--theta2",
                "0",
                "90",
                "--theta4",
                "0",
                "90",
                "--ground",
                "-1",
            ],
            "--ground",
        ),
    ],
)
def test_bad_options_exit_2_naming_the_option_and_write_nothing(args, fault, tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    code, out, err = run([*args, "-o", tmp_path / "o"], capsys)
    assert code == 2, err
    assert fault in err
    assert "internal error" not in err
    assert not (tmp_path / "o").exists()
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".")]  # no temporary folder left


@pytest.mark.parametrize("make", ["file", "parent_file", "unwritable"])
@pytest.mark.parametrize(
    "command",
    [
        ["analyze", EX / "four_bar.yaml", "--no-plots", "--no-report", "-q"],
        ["simulate", EX / "dynamics" / "four_bar_term1.yaml", "--t-end", "0.01", "--samples", "3", "-q"],
        ["cam", EX / "cams" / "roller_cam.yaml", "--no-plots", "-q"],
        ["geneva"],
        ["gears", EX / "gears" / "shifted_pair.yaml", "-q"],
        ["arm", "horn", "--steps", "3", "--no-plots"],
        ["synth", "motion", "{motion}", "-q"],
        ["sweep", EX / "sweeps" / "crank_rocker.yaml", "-q", "-j", "1"],
        ["examples", "four_bar"],
    ],
    ids=lambda c: c[0] if isinstance(c, list) else c,
)
def test_output_paths_that_cannot_be_folders_are_bad_input(command, make, tmp_path, capsys, monkeypatch):
    command = [str(_motion3(tmp_path.parent)) if c == "{motion}" else c for c in command]
    blocker = tmp_path / "blocker"
    blocker.write_text("keep me")
    if make == "file":
        out = blocker
    elif make == "parent_file":
        out = blocker / "sub" / "out"
    else:
        out = tmp_path / "locked" / "out"
        (tmp_path / "locked").mkdir()
        real = os.access
        monkeypatch.setattr(
            os, "access", lambda p, mode, **kw: False if Path(p) == tmp_path / "locked" else real(p, mode, **kw)
        )
    code, _, err = run([*command, "-o", out], capsys)
    assert code == 2, err
    assert "-o" in err and ("not a folder" in err or "is a file" in err or "not writable" in err)
    assert blocker.read_text() == "keep me"
    assert sorted(p.name for p in tmp_path.iterdir()) == (
        ["blocker", "locked"] if make == "unwritable" else ["blocker"]
    )
    assert not (tmp_path / "locked" / "out").exists()


def test_errors_the_user_made_are_2_bugs_are_4_and_no_traceback(tmp_path, capsys, monkeypatch):
    import kinematica.cli.cams as cams_cli

    code, _, err = run(["analyze", tmp_path / "missing.yaml", "-o", tmp_path / "o"], capsys)
    assert code == 2 and "missing.yaml" in err
    # a genuine bug: the message asks for a report, exit 4, still no traceback
    monkeypatch.setattr(cams_cli, "geneva_geometry", lambda *a: (_ for _ in ()).throw(TypeError("a bug")))
    code, _, err = run(["geneva"], capsys)
    assert code == 4 and "internal error" in err and "please report" in err and "a bug" in err
    # a KinematicaError from the library is bad input
    monkeypatch.setattr(cams_cli, "geneva_geometry", lambda *a: (_ for _ in ()).throw(KinematicaError("named fault")))
    code, _, err = run(["geneva"], capsys)
    assert code == 2 and "named fault" in err and "internal error" not in err


def test_unit_error_maps_to_2_by_class():
    from kinematica.cli.errors import EXIT_INPUT, EXIT_INTERNAL, EXIT_NOTHING, exit_code_for
    from kinematica.errors import AssemblyError
    from kinematica.units import UnitError

    assert exit_code_for(UnitError("x")) == EXIT_INPUT
    assert exit_code_for(ResourceLimitError("x")) == EXIT_INPUT
    assert exit_code_for(OutputError("x")) == EXIT_INPUT
    assert exit_code_for(AssemblyError("x")) == EXIT_NOTHING
    assert exit_code_for(ValueError("x")) == EXIT_INTERNAL  # not a user error on purpose: a bug
    assert exit_code_for(ZeroDivisionError()) == EXIT_INTERNAL


def test_unreachable_scheduler_is_2_without_any_traceback_at_exit(tmp_path):
    f = _sweep_file(tmp_path / "s.yaml")
    for address in ("tcp://127.0.0.1:1", "nonsense:xx"):
        r = subprocess.run(
            [
                sys.executable,
                "-m",
                "kinematica",
                "sweep",
                str(f),
                "-o",
                str(tmp_path / "o"),
                "--scheduler",
                address,
                "--timeout",
                "1",
                "-q",
            ],
            capture_output=True,
            text=True,
            timeout=120,
        )
        assert r.returncode == 2, r.stderr
        assert "cannot reach the Dask scheduler" in r.stderr
        assert "Traceback" not in r.stderr and "Exception ignored" not in r.stderr
        assert not (tmp_path / "o").exists()


# --------------------------------------------------------------------------------------------------
# bounded requests: refused before anything is allocated
# --------------------------------------------------------------------------------------------------

BILLION = "1000000000"


@pytest.mark.parametrize(
    "args",
    [
        ["analyze", EX / "four_bar.yaml", "--steps", BILLION],
        ["simulate", EX / "dynamics" / "four_bar_term1.yaml", "--t-end", "1", "--samples", BILLION],
        ["cam", EX / "cams" / "roller_cam.yaml", "--points", BILLION],
        ["geneva", "--steps", BILLION],
        ["arm", "horn", "--steps", BILLION],
        [
            "synth",
            "function",
            "--f",
            "x",
            "--x",
            "1",
            "2",
            "--theta2",
            "0",
            "90",
            "--theta4",
            "0",
            "90",
            "--points",
            BILLION,
        ],
    ],
    ids=lambda a: a[0],
)
def test_a_billion_samples_is_refused_before_allocating(args, tmp_path, capsys):
    tracemalloc.start()
    try:
        code, _, err = run([*args, "-o", tmp_path / "o"], capsys)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert code == 2, err
    assert "1,000,000,000" in err and "limit" in err
    assert peak < 0.25 * GiB
    assert not (tmp_path / "o").exists()


def test_a_billion_samples_peak_memory_of_the_process(tmp_path):
    r = subprocess.run(
        [
            sys.executable,
            "-m",
            "kinematica",
            "analyze",
            str(EX / "four_bar.yaml"),
            "--steps",
            BILLION,
            "-o",
            str(tmp_path / "o"),
        ],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert r.returncode == 2 and "--steps" in r.stderr
    peak_kib = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss  # KiB on Linux
    assert peak_kib * 1024 < 1 * GiB


def test_the_memory_budget_refuses_with_the_estimate_and_the_remedy(tmp_path, capsys, monkeypatch):
    monkeypatch.setenv("KINEMATICA_MEMORY_BUDGET", "1 MiB")
    code, _, err = run(["analyze", EX / "four_bar.yaml", "--steps", "100000", "-o", tmp_path / "o"], capsys)
    assert code == 2
    assert "100,000 samples" in err and "needs about" in err and "1 MiB" in err and "use fewer --steps" in err
    assert "KINEMATICA_MEMORY_BUDGET" in err
    monkeypatch.setenv("KINEMATICA_MEMORY_BUDGET", "lots")
    code, _, err = run(["geneva", "--steps", "100"], capsys)
    assert code == 2 and "KINEMATICA_MEMORY_BUDGET='lots'" in err
    assert not (tmp_path / "o").exists()


def test_budget_functions():
    assert budget.parse_bytes("2 GiB") == 2 * GiB
    assert budget.parse_bytes("500MB") == 500_000_000
    assert budget.parse_bytes("1e9") == 10**9
    for bad in ("", "-1 GiB", "2 parsecs", "inf"):
        with pytest.raises(ResourceLimitError):
            budget.parse_bytes(bad)
    os.environ.pop(budget.ENV_VAR, None)
    assert budget.memory_budget() == int(budget.machine_memory() * budget.DEFAULT_FRACTION)
    with pytest.raises(ResourceLimitError, match=r"the grid needs about 9.09 TiB .* use fewer points"):
        budget.check_allocation(1e13, "the grid", "use fewer points")
    budget.check_allocation(1024, "a little", "nothing")
    with pytest.raises(ResourceLimitError, match="frames = 100,001 is more than the limit of 100,000"):
        budget.check_count(100_001, 100_000, "frames")
    with pytest.raises(ResourceLimitError, match="whole number"):
        budget.check_count(float("inf"), 10, "frames")
    budget.check_count(10, 10, "frames")
    assert issubclass(ResourceLimitError, KinematicaError)


def test_a_ten_billion_design_grid_states_its_size_and_is_refused(tmp_path, capsys):
    f = _sweep_file(tmp_path / "huge.yaml", steps=100, params=5)  # 100^5 = 10^10 designs
    code, _, err = run(["sweep", f, "-o", tmp_path / "o", "-q"], capsys)
    assert code == 2
    assert "10,000,000,000 designs" in err and "limit" in err
    assert not (tmp_path / "o").exists()
    f = _sweep_file(tmp_path / "big.yaml", steps=100, params=4)  # 10^8 designs: over a 1 GiB budget
    os.environ["KINEMATICA_MEMORY_BUDGET"] = "1 GiB"
    try:
        code, _, err = run(["sweep", f, "-o", tmp_path / "o", "-q"], capsys)
    finally:
        del os.environ["KINEMATICA_MEMORY_BUDGET"]
    assert code == 2 and "100,000,000 designs" in err and "needs about" in err and "fewer" in err
    assert not (tmp_path / "o").exists()


def test_a_sweep_states_its_size_and_time_before_it_starts(tmp_path, capsys):
    f = _sweep_file(tmp_path / "s.yaml", steps=5)
    code, _, err = run(["sweep", f, "-o", tmp_path / "o", "-j", "1"], capsys)
    assert code == 0, err
    assert "25 designs (grid) in 1 chunks of 50" in err and "estimated" in err and "of results" in err


# --------------------------------------------------------------------------------------------------
# the output writer: nothing half-written, no stale results, nothing outside -o
# --------------------------------------------------------------------------------------------------


def test_a_failed_run_leaves_the_old_folder_intact(tmp_path, capsys, monkeypatch):
    out = tmp_path / "o"
    code, _, err = run(
        ["analyze", EX / "four_bar.yaml", "-o", out, "--steps", "19", "--no-plots", "-q", "--frames", "2"], capsys
    )
    assert code == 0, err
    before = tree(out)
    assert "report.html" in before and MANIFEST in before
    import kinematica.cli.linkage as linkage

    def broken(*a, **k):
        raise KinematicaError("the report could not be drawn")

    monkeypatch.setattr(linkage, "write_report", broken)
    code, _, err = run(["analyze", EX / "slider_crank.yaml", "-o", out, "--steps", "23", "-q", "--frames", "2"], capsys)
    assert code == 2 and "the report could not be drawn" in err
    assert tree(out) == before  # nothing half-written, nothing replaced
    assert sorted(p.name for p in tmp_path.iterdir()) == ["o"]  # the temporary folder is gone


def test_rerun_with_no_report_leaves_no_stale_results_and_keeps_foreign_files(tmp_path, capsys):
    out = tmp_path / "o"
    out.mkdir()
    (out / "notes.txt").write_text("mine")
    code, _, _ = run(["analyze", EX / "four_bar.yaml", "-o", out, "--steps", "19", "-q", "--frames", "2"], capsys)
    assert code == 0
    assert {"report.html", "animation.gif", "diagram.svg", "angles.png"} <= set(tree(out))
    code, _, _ = run(
        ["analyze", EX / "four_bar.yaml", "-o", out, "--steps", "19", "-q", "--no-report", "--no-plots"], capsys
    )
    assert code == 0
    names = set(tree(out))
    assert names == {"results.csv", "results.parquet", "summary.json", "summary.txt", MANIFEST, "notes.txt"}
    assert (out / "notes.txt").read_text() == "mine"
    assert strict_loads((out / MANIFEST).read_text())["files"] == sorted(names - {MANIFEST, "notes.txt"})


def test_a_folder_of_an_older_version_without_manifest_is_cleaned_of_what_the_command_owns(tmp_path, capsys):
    out = tmp_path / "o"
    out.mkdir()
    for name in ("report.html", "angles.png", "animation.gif", "keep.txt"):
        (out / name).write_text("old")
    code, _, _ = run(
        ["analyze", EX / "four_bar.yaml", "-o", out, "--steps", "19", "-q", "--no-report", "--no-plots"], capsys
    )
    assert code == 0
    assert not (out / "report.html").exists() and not (out / "angles.png").exists()
    assert (out / "keep.txt").read_text() == "old"


HOSTILE = [
    "../escape",
    "../../etc/passwd",
    "/tmp/absolute",
    "a/b",
    "a_b",
    "A_B",
    "..",
    ".",
    "con",
    "x" * 300,
    "tab\tnew\nline",
    "semi;colon",
    "ünïcödé",
]


def test_safe_filename():
    taken: set = set()
    names = [safe_filename(n, ".svg", taken) for n in HOSTILE]
    assert len(set(n.lower() for n in names)) == len(names)  # collisions resolved
    for n in names:
        assert "/" not in n and "\\" not in n and ".." not in n and not n.startswith(".")
        assert len(n) <= 120 and n.endswith(".svg")
        assert all(ch.isprintable() for ch in n)
    assert safe_filename("../../etc/passwd", ".svg") == "etc_passwd.svg"
    assert safe_filename("con") == "_con"
    assert safe_filename("") == "unnamed"
    assert safe_filename("ünïcödé") == "ünïcödé"


def test_gear_names_never_leave_the_output_folder(tmp_path, capsys):
    lines = ["name: hostile names", "units: {length: mm, angle: deg}", "gears:"]
    for k, n in enumerate(["../escape", "/tmp/kinematica-absolute", "a/b", "a_b", "x" * 300]):
        lines.append(f"  {json.dumps(n)}: {{teeth: {20 + 3 * k}, module: 3}}")
    lines += ["pairs:", '  "../../pair": {gears: ["../escape", "a/b"]}']
    f = tmp_path / "g.yaml"
    f.write_text("\n".join(lines) + "\n")
    work = tmp_path / "work"
    work.mkdir()
    out = work / "out"
    code, _, err = run(["gears", f, "-o", out, "-q"], capsys)
    assert code == 0, err
    assert sorted(p.name for p in work.iterdir()) == ["out"]  # nothing beside -o
    assert sorted(p.name for p in tmp_path.iterdir()) == ["g.yaml", "work"]
    assert not Path("/tmp/kinematica-absolute.svg").exists()
    files = [p for p in out.rglob("*") if p.is_file()]
    assert all(p.parent == out for p in files)
    svgs = sorted(p.name for p in files if p.suffix == ".svg")
    assert len(svgs) == 5 and "escape.svg" in svgs and "a_b.svg" in svgs and "a_b-2.svg" in svgs
    assert "pair.png" in {p.name for p in files}
    assert all(len(p.name) <= 120 for p in files)


def test_the_writer_refuses_names_outside_and_commits_atomically(tmp_path):
    with OutputFolder(tmp_path / "o") as w:
        w.file("a.txt").write_text("1")
        for bad in ("../x", "/etc/x", "sub/../../x"):
            with pytest.raises(OutputError):
                w.file(bad)
        assert not (tmp_path / "o").exists()  # nothing visible until the end
    assert (tmp_path / "o" / "a.txt").read_text() == "1"
    with pytest.raises(RuntimeError):
        with OutputFolder(tmp_path / "o") as w:
            w.file("a.txt").write_text("2")
            raise RuntimeError("interrupted")
    assert (tmp_path / "o" / "a.txt").read_text() == "1"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["o"]


def test_examples_add_files_and_keep_the_users_edits(tmp_path, capsys):
    out = tmp_path / "ex"
    assert run(["examples", "four_bar", "-o", out], capsys)[0] == 0
    (out / "four_bar.yaml").write_text("# edited")
    assert run(["examples", "slider_crank", "-o", out], capsys)[0] == 0
    assert (out / "four_bar.yaml").read_text() == "# edited" and (out / "slider_crank.yaml").exists()


def test_gears_arm_and_synth_write_through_the_writer(tmp_path, capsys):
    for args in (["gears", EX / "gears" / "shifted_pair.yaml", "-q"], ["arm", "horn", "--steps", "5", "--no-plots"]):
        out = tmp_path / args[0]
        out.mkdir()
        (out / "report.html").write_text("stale")
        (out / "pinion.svg").write_text("stale")
        code, _, err = run([*args, "-o", out], capsys)
        assert code == 0, err
        assert (out / "report.html").read_text().startswith("<!")
        assert (out / MANIFEST).exists()
        # gears writes pinion.svg anew; arm does not own it and leaves the file alone
        assert ((out / "pinion.svg").read_text() == "stale") == (args[0] == "arm")


# --------------------------------------------------------------------------------------------------
# strict JSON on every command
# --------------------------------------------------------------------------------------------------


def test_to_strict_json_writes_null_and_lists_the_non_finite_values():
    import numpy as np

    text = to_strict_json(
        {
            "a": float("inf"),
            "b": [1.0, float("nan")],
            "c": np.float64(-np.inf),
            "d": np.arange(2),
            "e": {"f": np.float32(2.5)},
            "g": (1, 2),
            "h": np.bool_(True),
        }
    )
    data = strict_loads(text)
    assert data["a"] is None and data["b"] == [1.0, None] and data["c"] is None and data["d"] == [0, 1]
    assert data["e"]["f"] == 2.5 and data["g"] == [1, 2] and data["h"] is True
    assert data["non_finite"] == {"a": "inf", "b[1]": "nan", "c": "-inf"}


def _motion3(folder: Path) -> Path:
    """Three coupler poses of a known four-bar with the fixed pivots given (as in test_synthesis_cli)."""
    m = folder / "motion3.yaml"
    m.write_text(
        "poses:\n  - [1.2842204448624495, 1.7590212635994227, 48.68677391193957]\n"
        "  - [1.0623558559628319, 2.2586900038487068, 33.53405295239501]\n"
        "  - [0.32145241920754514, 2.2154166166051334, 31.897570544890744]\n"
        "centre_points: [[0, 0], [3.0, 0.2]]\n"
    )
    return m


JSON_COMMANDS = [
    ["analyze", EX / "four_bar.yaml", "--steps", "13", "--no-plots", "--no-report", "-o", "{o}"],
    ["check", EX / "four_bar.yaml"],
    ["schema"],
    ["catalogue"],
    ["catalogue", "four_bar"],
    ["examples"],
    ["simulate", EX / "dynamics" / "four_bar_term1.yaml", "--t-end", "0.02", "--samples", "5", "-o", "{o}"],
    ["cam", EX / "cams" / "roller_cam.yaml", "--no-plots", "-o", "{o}"],
    ["geneva", "-o", "{o}"],
    ["gears", EX / "gears" / "shifted_pair.yaml", "-o", "{o}"],
    ["gears", EX / "gears" / "trains.yaml"],
    ["arm", "horn", "--steps", "5", "--no-plots", "-o", "{o}"],
    [
        "synth",
        "function",
        "--f",
        "log10(x)",
        "--x",
        "1",
        "10",
        "--theta2",
        "30",
        "120",
        "--theta4",
        "60",
        "150",
        "-o",
        "{o}",
    ],
    ["sweep", "{sweep}", "-j", "1", "-o", "{o}"],
]


@pytest.mark.parametrize("args", JSON_COMMANDS, ids=lambda a: "-".join(str(x) for x in a[:2] if "/" not in str(x)))
def test_json_on_every_command_is_strict(args, tmp_path, capsys):
    sweep_file = _sweep_file(tmp_path / "s.yaml", steps=3)
    argv = [str(a).replace("{o}", str(tmp_path / "o")).replace("{sweep}", str(sweep_file)) for a in args]
    code, out, err = run([*argv, "--json"], capsys)
    assert code == 0, err
    data = strict_loads(out)
    assert isinstance(data, dict)
    if argv[0] != "schema":
        assert data["status"] == "ok"
    for summary in (tmp_path / "o").rglob("summary.json") if (tmp_path / "o").exists() else ():
        strict_loads(summary.read_text())


def test_synth_motion_and_path_json(tmp_path, capsys):
    m = _motion3(tmp_path)
    code, out, err = run(["synth", "motion", m, "-o", tmp_path / "m", "--json"], capsys)
    assert code == 0, err
    assert strict_loads(out)["status"] == "ok"
    p = tmp_path / "p.yaml"
    p.write_text(
        "targets: [[0.2, 0.5], [0.26, 0.75], [0.02, 0.73], [-0.18, 0.49], [-0.18, 0.24]]\n"
        "popsize: 5\nmaxiter: 2\nseed: 0\nsamples: 12\n"
    )
    code, out, err = run(["synth", "path", p, "-o", tmp_path / "p", "--json"], capsys)
    assert code in (0, 1), err
    assert strict_loads(out)["status"] == ("ok" if code == 0 else "partial")


def test_cam_summary_json_is_strict_with_nulls_for_unbounded_radii(tmp_path, capsys):
    out = tmp_path / "o"
    code, _, err = run(["cam", EX / "cams" / "flat_face_cam.yaml", "-o", out, "--no-plots", "-q"], capsys)
    assert code == 0, err
    text = (out / "summary.json").read_text()
    assert "Infinity" not in text and "NaN" not in text
    data = strict_loads(text)
    assert data["status"] == "ok"
    for path, kind in data.get("non_finite", {}).items():
        assert kind in ("inf", "-inf", "nan") and path


@pytest.mark.parametrize(
    "field, value, fault",
    [
        ("popsize", "'many'", "popsize must be a whole number"),
        ("seed", "'x'", "seed must be a whole number"),
        ("maxiter", "10000000", "maxiter must lie in"),
        ("popsiz", "5", "did you mean 'popsize'"),
    ],
)
def test_synth_path_numbers_are_checked(field, value, fault, tmp_path, capsys):
    p = tmp_path / "p.yaml"
    p.write_text(f"targets: [[0, 0], [1, 0], [1, 1]]\n{field}: {value}\n")
    code, _, err = run(["synth", "path", p, "-o", tmp_path / "o"], capsys)
    assert code == 2 and fault in err and "internal error" not in err
    assert not (tmp_path / "o").exists()


# --------------------------------------------------------------------------------------------------
# layers: the library never imports a face
# --------------------------------------------------------------------------------------------------


def test_domain_packages_import_no_face():
    src = ROOT / "src" / "kinematica"
    bad = []
    for pkg in ("model", "kinematics", "dynamics", "cams", "gears", "spatial", "synthesis"):
        for f in (src / pkg).rglob("*.py"):
            for node in ast.walk(ast.parse(f.read_text(encoding="utf-8"))):
                names = []
                if isinstance(node, ast.ImportFrom):
                    mod = node.module or ""
                    names = [mod] if node.level == 0 else ["." * node.level + mod]
                elif isinstance(node, ast.Import):
                    names = [a.name for a in node.names]
                for n in names:
                    if any(part in ("cli", "report", "studio") for part in n.lstrip(".").split(".")[:2]) and (
                        n.startswith("kinematica.") or n.startswith("..")
                    ):
                        bad.append(f"{f.relative_to(src)}: {n}")
    assert bad == []
