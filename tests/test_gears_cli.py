"""`kinematica gears FILE`: tables, exports, and file errors with file, line and field."""

from kinematica.cli import main


def test_gears_command_prints_and_writes(tmp_path, capsys):
    assert main(["gears", "examples/gears/shifted_pair.yaml", "-o", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "26.0886" in out and "56.4999" in out and "1.2021" in out
    assert (tmp_path / "pinion.svg").exists() and (tmp_path / "pinion.dxf").exists()
    assert (tmp_path / "shifted.png").exists()


def test_gears_command_trains(capsys):
    assert main(["gears", "examples/gears/trains.yaml"]) == 0
    out = capsys.readouterr().out
    assert "+58.5" in out and "-46.8" in out and "0.29" in out


def test_bad_gear_file_names_line_and_field(tmp_path, capsys):
    f = tmp_path / "bad.yaml"
    f.write_text(
        "name: bad\nunits: {length: mm}\ngears:\n  p: {teeth: 12, module: 1, shift: 0}\n"
        "  g: {teeth: 60, module: 1, shfit: 0}\n"
        "planetary:\n  s: {sun: 30, planet: 20, ring: 72, speeds: {ring: 0, arm: 1}}\n"
    )
    assert main(["gears", str(f)]) == 2
    err = capsys.readouterr().err
    assert "bad.yaml:5" in err and "shfit" in err and "did you mean 'shift'" in err
    f.write_text(
        "name: bad\nunits: {length: mm}\ngears:\n  p: {teeth: 12, module: 1}\n  g: {teeth: 60, module: 1}\n"
        "pairs:\n  m: {gears: [p, g], tips: as_cut}\n"
        "planetary:\n  s: {sun: 30, planet: 20, ring: 72, speeds: {ring: 0, arm: 1}}\n"
        "trains:\n  t:\n    gears: {a: {teeth: 20, shaft: x}, b: {teeth: 30, shaft: y}}\n"
        "    meshes: []\n    input: x\n    output: y\n"
    )
    assert main(["gears", str(f)]) == 2
    err = capsys.readouterr().err
    assert "bad.yaml:7" in err and "undercut" in err and "interference" in err
    assert "bad.yaml:9" in err and "not coaxial" in err
    assert "does not close" in err
