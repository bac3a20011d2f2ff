"""Fixtures shared by the test modules."""

from __future__ import annotations

import pytest


@pytest.fixture(scope="module")
def browser():
    """Headless Chromium (Debian's package) through Playwright, one per module; the tests
    that use it fail, not skip, where it is missing (see ``browser_support``)."""
    from browser_support import launch_browser

    pw, browser = launch_browser()
    yield browser
    browser.close()
    pw.stop()
