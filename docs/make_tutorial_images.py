"""Regenerate the pictures of docs/tutorial.md into docs/img/.

    python docs/make_tutorial_images.py
"""

from __future__ import annotations

from pathlib import Path

from kinematica import load_mechanism, solve_sweep
from kinematica.report import write_animation, write_diagram

ROOT = Path(__file__).resolve().parents[1]
IMG = ROOT / "docs" / "img"

#: picture stem -> example file
EXAMPLES = {
    "term1": "examples/four_bar.yaml",
    "term2": "examples/slider_crank.yaml",
    "matlab": "examples/matlab_four_bar.yaml",
    "quick_return": "examples/crank_shaper.yaml",
}


def main():
    IMG.mkdir(parents=True, exist_ok=True)
    for stem, file in EXAMPLES.items():
        mech = load_mechanism(ROOT / file)
        res = solve_sweep(mech, steps=121)
        write_diagram(mech, IMG / f"{stem}_diagram.svg", res)
        write_animation(res, IMG / f"{stem}.gif", frames=24, dpi=60)
        print("wrote", IMG / f"{stem}_diagram.svg", IMG / f"{stem}.gif")


if __name__ == "__main__":
    main()
