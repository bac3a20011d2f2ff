"""The Python blocks of ``docs/tour.md`` run as written, in order, in one namespace (as a reader
pasting them into one session would), so a stale name in the tour fails the suite."""

from __future__ import annotations

import re
from pathlib import Path

import matplotlib
import matplotlib.pyplot as plt
import pytest

ROOT = Path(__file__).resolve().parent.parent
TOUR = ROOT / "docs" / "tour.md"
BLOCKS = re.findall(r"^```python\n(.*?)^```", TOUR.read_text(encoding="utf-8"), re.S | re.M)
# Files the tour's blocks say they write.
WRITTEN = re.findall(r"[\"']([\w.-]+\.(?:png|gif))[\"']", "\n".join(BLOCKS))


def test_tour_has_python_blocks():
    assert len(BLOCKS) >= 5
    assert WRITTEN


def test_tour_python_blocks_run(tmp_path, monkeypatch):
    # The tour runs from the repository root; the examples it names are reached from there.
    (tmp_path / "examples").symlink_to(ROOT / "examples", target_is_directory=True)
    monkeypatch.chdir(tmp_path)
    matplotlib.use("Agg")
    namespace: dict[str, object] = {"__name__": "__tour__"}
    try:
        for i, block in enumerate(BLOCKS):
            try:
                exec(compile(block, f"docs/tour.md (python block {i + 1})", "exec"), namespace)
            except Exception as exc:  # name the block in the failure
                pytest.fail(f"docs/tour.md python block {i + 1} failed: {exc!r}")
    finally:
        plt.close("all")
    for name in WRITTEN:
        assert (tmp_path / name).stat().st_size > 0, name
