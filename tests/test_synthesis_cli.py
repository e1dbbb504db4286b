"""``kinematica synth``: function, motion and path generation write a mechanism file and a picture."""

import numpy as np

from kinematica import load_mechanism, solve_sweep
from kinematica.cli import main
from kinematica.synthesis import FourBarDesign


def test_function(tmp_path, capsys):
    out = tmp_path / "f"
    rc = main(
        [
            "synth",
            "function",
            "--f",
            "log10(x)",
            "--x",
            "1",
            "2",
            "--theta2",
            "45",
            "105",
            "--theta4",
            "135",
            "225",
            "-o",
            str(out),
            "-q",
        ]
    )
    assert rc == 0
    mech = load_mechanism(out / "mechanism.yaml")
    assert solve_sweep(mech, np.linspace(0, 1 / 6, 5)).success
    assert (out / "structural_error.png").stat().st_size > 1000


def test_function_slider(tmp_path):
    rc = main(
        [
            "synth",
            "function",
            "--f",
            "x**2",
            "--x",
            "0",
            "1",
            "--theta2",
            "30",
            "120",
            "--slider",
            "2",
            "1.2",
            "-o",
            str(tmp_path),
            "-q",
        ]
    )
    assert rc == 0 and (tmp_path / "mechanism.yaml").exists()


def test_function_bad_range(tmp_path, capsys):
    rc = main(
        [
            "synth",
            "function",
            "--f",
            "log10(x)",
            "--x",
            "1",
            "1",
            "--theta2",
            "45",
            "105",
            "--theta4",
            "135",
            "225",
            "-o",
            str(tmp_path / "x"),
        ]
    )
    assert rc == 2
    assert "input range is empty" in capsys.readouterr().err
    assert not (tmp_path / "x").exists()


def _poses():
    d = FourBarDesign((0.0, 0.0), (3.0, 0.2), 1.0, 3.2, 2.5, 0.3, "open", (1.5, 0.5))
    s = d.solve(np.array([0.3, 1.2, 2.0]))
    return d, s, np.column_stack([s["C"], np.degrees(s["theta3"])])


def test_motion_three_poses(tmp_path):
    _d, _s, P = _poses()
    f = tmp_path / "m.yaml"
    f.write_text(
        "poses:\n"
        + "".join(f"  - [{float(p[0])!r}, {float(p[1])!r}, {float(p[2])!r}]\n" for p in P)
        + "centre_points: [[0, 0], [3.0, 0.2]]\n"
    )
    rc = main(["synth", "motion", str(f), "-o", str(tmp_path / "o"), "-q"])
    assert rc == 0
    mech = load_mechanism(tmp_path / "o" / "mechanism.yaml")
    t = (np.array([0.3, 1.2, 2.0]) - 0.3) / (2 * np.pi)
    C = solve_sweep(mech, t).point_state("C")[0]
    assert np.max(np.abs(C - P[:, :2])) < 1e-9
    assert (tmp_path / "o" / "coupler_curve.png").exists()


def test_motion_bad_file(tmp_path, capsys):
    f = tmp_path / "m.yaml"
    f.write_text("poses: [[0, 0, 0], [1, 0, 10], [2, 1, 20]]\n")
    assert main(["synth", "motion", str(f), "-o", str(tmp_path / "o")]) == 2
    assert "exactly one of" in capsys.readouterr().err


def test_path(tmp_path):
    d = FourBarDesign((0.0, 0.0), (1.0, 0.1), 0.3, 0.9, 0.8, 0.0, "open", (0.5, 0.6))
    th = np.linspace(0, 2 * np.pi, 6, endpoint=False)
    T = d.solve(th)["C"]
    f = tmp_path / "p.yaml"
    f.write_text(
        "targets:\n"
        + "".join(f"  - [{float(p[0])!r}, {float(p[1])!r}]\n" for p in T)
        + "timing: ["
        + ", ".join(f"{float(v)!r}" for v in np.degrees(th))
        + "]\n"
        + "pivot_regions: {O2: [[-0.3, 0.3], [-0.3, 0.3]], O4: [[0.7, 1.3], [-0.2, 0.4]]}\n"
        + "popsize: 12\nmaxiter: 400\nseed: 0\n"
    )
    rc = main(["synth", "path", str(f), "-o", str(tmp_path / "o"), "-q"])
    assert rc in (0, 1)
    assert (tmp_path / "o" / "mechanism.yaml").exists() and (tmp_path / "o" / "coupler_curve.png").exists()


def test_path_unknown_field(tmp_path, capsys):
    f = tmp_path / "p.yaml"
    f.write_text("targets: [[0, 0], [1, 0], [1, 1]]\ncolour: red\n")
    assert main(["synth", "path", str(f), "-o", str(tmp_path / "o")]) == 2
    assert "unknown fields colour" in capsys.readouterr().err
