"""The interactive player in a real headless browser (Debian's chromium driven by Playwright).

Skipped when chromium or playwright is missing, unless KINEMATICA_REQUIRE_BROWSER=1
(.ci/run sets it, so CI fails instead). Screenshots go to $KINEMATICA_SCREENSHOTS (.ci/run:
out/screenshots) or pytest's temporary folder; their paths are printed in the test output.
"""

from __future__ import annotations

import os
import shutil
from pathlib import Path

import numpy as np
import pytest

from kinematica import solve_sweep
from kinematica.model.catalogue import CATALOGUE
from kinematica.report import write_player, write_report

CHROMIUM = shutil.which("chromium") or ("/usr/bin/chromium" if Path("/usr/bin/chromium").exists() else None)
ARGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
]


@pytest.fixture(scope="module")
def shots(tmp_path_factory):
    folder = Path(os.environ.get("KINEMATICA_SCREENSHOTS") or tmp_path_factory.mktemp("screenshots"))
    folder.mkdir(parents=True, exist_ok=True)
    return folder


@pytest.fixture(scope="module")
def browser():
    try:
        from playwright.sync_api import sync_playwright
    except ImportError:
        sync_playwright = None
    if sync_playwright is None or CHROMIUM is None:
        if os.environ.get("KINEMATICA_REQUIRE_BROWSER") == "1":
            pytest.fail("the browser test needs chromium and playwright (.ci/run installs them)")
        pytest.skip("chromium or playwright is not installed")
    with sync_playwright() as p:
        b = p.chromium.launch(executable_path=CHROMIUM, args=ARGS)
        yield b
        b.close()


def _open(browser, path):
    page = browser.new_page(viewport={"width": 900, "height": 800})
    errors = []
    page.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
    page.on("pageerror", lambda e: errors.append(str(e)))
    page.goto(path.resolve().as_uri())
    page.wait_for_function("window.kinematicaPlayers && window.kinematicaPlayers.player")
    return page, errors


def _drawn(page, name):
    """A pin's drawn position in the page, in world coordinates (m)."""
    cx, cy = page.evaluate(f"""() => {{ const c = document.querySelector('#player [data-joint="{name}"]');
        return [+c.getAttribute('cx'), +c.getAttribute('cy')]; }}""")
    return np.array([cx, -cy])


@pytest.mark.parametrize("name", ["four_bar", "crank_shaper", "jansen_leg"])
def test_player_scrubs_and_plays(browser, shots, name, tmp_path):
    res = solve_sweep(CATALOGUE[name](), steps=121)
    page, errors = _open(browser, write_player(res, tmp_path / "p.html"))
    assert errors == []
    pins = [e for e in res.mechanism.joints if type(e).__name__ == "Revolute" and e.j >= 0]
    for k in (0, 40, 97):  # scrub: drag the slider to frame k
        page.eval_on_selector("#player input", f"(s) => {{ s.value = {k}; s.dispatchEvent(new Event('input')); }}")
        assert page.evaluate("window.kinematicaPlayers.player.frame()") == k
        for e in pins:
            truth = res.point_at(res.mechanism.body_name(e.j), e.at)[0][k]
            np.testing.assert_allclose(
                _drawn(page, e.name), truth, rtol=1e-6, atol=1e-6 * res.mechanism.characteristic_length
            )
    shot = shots / f"player_{name}.png"
    page.screenshot(path=str(shot))
    print(f"screenshot: {shot}")
    before = _drawn(page, pins[-1].name)
    page.click("#player button")  # play
    page.wait_for_timeout(400)
    assert page.evaluate("window.kinematicaPlayers.player.playing()")
    page.click("#player button")  # pause
    k = page.evaluate("window.kinematicaPlayers.player.frame()")
    assert k != 97 and not page.evaluate("window.kinematicaPlayers.player.playing()")
    assert not np.allclose(_drawn(page, pins[-1].name), before)
    assert errors == []
    page.close()


def test_report_loads_without_errors(browser, shots, tmp_path):
    res = solve_sweep(CATALOGUE["slider_crank"](), steps=91)
    page, errors = _open(browser, write_report(res, tmp_path / "report.html"))
    assert page.evaluate("Array.from(document.images).every(i => i.complete && i.naturalWidth > 0)")
    page.screenshot(path=str(shots / "report_slider_crank.png"), full_page=True)
    print(f"screenshot: {shots / 'report_slider_crank.png'}")
    assert errors == []
    page.close()
