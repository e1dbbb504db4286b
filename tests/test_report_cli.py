"""The command line's report outputs and the bundled examples."""

from __future__ import annotations

import json
from pathlib import Path

from PIL import Image

from kinematica.cli import main
from kinematica.cli.linkage import examples_folder as _examples_folder

EX = Path(__file__).resolve().parents[1] / "examples"


def run(args, capsys):
    code = main([str(a) for a in args])
    out = capsys.readouterr()
    return code, out.out, out.err


def test_analyze_writes_the_report_by_default(tmp_path, capsys):
    out = tmp_path / "out"
    code, _, err = run(
        ["analyze", EX / "dynamics" / "four_bar_term1.yaml", "-o", out, "--steps", "73", "--frames", "4", "-q"], capsys
    )
    assert code == 0, err
    for name in ("report.html", "diagram.png", "diagram.svg", "animation.gif"):
        assert (out / name).stat().st_size > 5_000, name
    with Image.open(out / "animation.gif") as im:
        assert im.n_frames == 4
    text = (out / "report.html").read_text()
    assert "forces.png" in text and "shaking.png" in text and "kinematicaPlayer" in text
    assert not list(tmp_path.glob(".out.*"))  # the temporary folder is gone


def test_no_report_skips_it(tmp_path, capsys):
    out = tmp_path / "out"
    code, stdout, _ = run(
        ["analyze", EX / "slider_crank.yaml", "-o", out, "--no-report", "--no-plots", "--json"], capsys
    )
    assert code == 0 and json.loads(stdout)["mechanism"]
    assert not (out / "report.html").exists() and not (out / "animation.gif").exists()


def test_examples_lists_and_copies(tmp_path, capsys):
    code, stdout, _ = run(["examples"], capsys)
    assert code == 0
    listed = [line.split()[0] for line in stdout.splitlines()]
    assert "four_bar.yaml" in listed and "dynamics/slider_crank_term2.yaml" in listed
    code, _, err = run(["examples", "four_bar", "dynamics/slider_crank_term2.yaml", "-o", tmp_path / "ex"], capsys)
    assert code == 0, err
    assert (tmp_path / "ex" / "four_bar.yaml").read_text() == (EX / "four_bar.yaml").read_text()
    assert (tmp_path / "ex" / "dynamics" / "slider_crank_term2.yaml").exists()
    code, _, err = run(["examples", "no_such", "-o", tmp_path / "ex"], capsys)
    assert code == 2 and "no bundled example" in err
    # a copied example analyses as it is
    code, _, err = run(["check", tmp_path / "ex" / "four_bar.yaml"], capsys)
    assert code == 0, err


def test_examples_folder_is_the_repository_examples():
    folder = _examples_folder()
    assert sorted(p.name for p in folder.glob("*.yaml")) == sorted(p.name for p in EX.glob("*.yaml"))
