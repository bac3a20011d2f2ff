"""The report page in a real browser, from a small report of synthetic items run through
:func:`geoswim.report.reproduce`: no sideways scrolling at 1280 px and at a 390 px phone,
every image loads and links to its full size, the summary counts the verdicts."""

from __future__ import annotations

import os
import shutil
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from browser_support import launch_browser
from geoswim.report import ITEMS, MISSING, ItemResult, item, reproduce

SHOTS = os.environ.get("GEOSWIM_SCREENSHOTS")
WIDE = "x" * 300  # an unbreakable word: must wrap, not widen the page


def _png(path: Path, w: int, h: int) -> None:
    y, x = np.mgrid[0:h, 0:w]
    rgb = np.stack([x * 255 // w, y * 255 // h, np.full_like(x, 128)], -1).astype(np.uint8)
    Image.fromarray(rgb).save(path)


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    out = tmp_path_factory.mktemp("page")
    names = ["test-agree", "test-differ", "test-verdict"]

    @item(names[0], "Fig. T.1: an item geoswim reproduces")
    def agree(out_dir: Path, quick: bool) -> ItemResult:
        _png(out_dir / "t1.png", 1800, 700)  # wider than any screen
        (out_dir / "t1.csv").write_text("a,b\n1,2\n")
        return ItemResult(thesis="1.0", geoswim="1.0", files=["t1.png", "t1.csv"])

    @item(names[1], "Fig. T.2: an item that differs, with a wide table")
    def differ(out_dir: Path, quick: bool) -> ItemResult:
        _png(out_dir / "t2a.png", 900, 500)
        _png(out_dir / "t2b.png", 400, 400)
        cells = "".join(f"<td>{k * 1.2345678:.6f}</td>" for k in range(40))
        (out_dir / "t2.html").write_text(f"<table><tr>{cells}</tr></table>")
        return ItemResult(
            thesis="13 BL",
            geoswim=f"3.2 BL {WIDE}",
            difference="a quarter of it",
            explanation="a drag matrix without coupling",
            files=["t2a.png", "t2b.png", "t2.html"],
        )

    @item(names[2], "Fig. T.3: an item with a stated verdict")
    def stated(out_dir: Path, quick: bool) -> ItemResult:
        return ItemResult(
            thesis="robot data",
            geoswim="simulated side only",
            difference="the experiment is not available",
            verdict="unchecked",
            check="the robot's measurements are not published",
        )

    try:
        summary = reproduce(out, quick=True, only=names, progress=lambda s: None)
    finally:
        for n in names:
            ITEMS.pop(n, None)
    return out, summary


@pytest.fixture(scope="module")
def browser():
    pw, browser = launch_browser()
    yield browser
    browser.close()
    pw.stop()


def check_page(browser, index: Path, width: int, shot: Path | None = None) -> dict:
    """Open ``index`` at ``width``; assert no horizontal overflow and that every image loads
    (scrolled into view, as a reader would) and links to its file; return the counts."""
    ctx = browser.new_context(viewport={"width": width, "height": 900})
    pg = ctx.new_page()
    pg.goto(index.as_uri())
    imgs = pg.query_selector_all("img")
    for img in imgs:
        img.scroll_into_view_if_needed()
        pg.wait_for_function("(el) => el.complete && el.naturalWidth > 0", arg=img, timeout=30_000)
        box = img.bounding_box()
        assert box["width"] <= width
        link = img.evaluate("(el) => el.parentElement.getAttribute('href')")
        assert link == img.get_attribute("src")
    over = pg.evaluate(
        "() => [document.documentElement.scrollWidth, document.documentElement.clientWidth]"
    )
    assert over[0] <= over[1], f"page is {over[0]} px wide in a {over[1]} px window"
    counts = {
        el.get_attribute("data-verdict"): int(el.query_selector("b").inner_text())
        for el in pg.query_selector_all(".summary .count")
    }
    if shot is not None:
        pg.screenshot(path=str(shot), full_page=True)
        if SHOTS:
            Path(SHOTS).mkdir(parents=True, exist_ok=True)
            shutil.copy(shot, Path(SHOTS) / shot.name)
    ctx.close()
    return {"counts": counts, "images": len(imgs)}


@pytest.mark.parametrize("width", [1280, 390])
def test_report_page_fits_and_loads(report, browser, width, tmp_path):
    out, summary = report
    res = check_page(browser, out / "index.html", width, tmp_path / f"report-{width}.png")
    assert res["images"] == 3
    assert res["counts"] == {
        "reproduced": 1,
        "differs": 1,
        "unchecked": 1 + len(summary["missing"]),
    }
    assert len(summary["missing"]) == len(MISSING)


def test_report_sections_carry_claim_value_difference_explanation(report):
    out, _ = report
    html = (out / "index.html").read_text()
    section = html[html.index('id="test-differ"') :].split("</section>")[0]
    for label, text in [
        ("thesis", "13 BL"),
        ("geoswim", "3.2 BL"),
        ("difference", "a quarter of it"),
        ("explanation", "a drag matrix without coupling"),
    ]:
        assert f"<dt>{label}</dt><dd>{text}" in section
    assert '<div class="table-wrap"><table>' in section
    assert '<a href="t2.html">t2.html</a>' in section
    assert 'data-verdict="unchecked"' in html[html.index('id="test-verdict"') - 80 :]
