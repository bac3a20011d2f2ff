"""Report machinery: the item registry and the run loop (the page: :mod:`geoswim.report.page`;
items are registered in three parts by :func:`geoswim.report.stages.staged_item`)."""

from __future__ import annotations

import json
import time
from collections.abc import Callable
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

from geoswim import __version__
from geoswim.core.errors import GeoswimError
from geoswim.core.files import staged_files, write_text_atomic
from geoswim.core.jsonio import to_jsonable
from geoswim.core.validate import choice
from geoswim.report.page import VERDICTS, render_page
from geoswim.report.titles import THESIS_TITLES

__all__ = ["ITEMS", "MISSING", "ItemResult", "register", "reproduce"]


@dataclass(kw_only=True)
class ItemResult:
    """What one reproduced item shows beside the thesis.

    ``verdict`` is one of :data:`geoswim.report.page.VERDICTS`: ``"reproduced"`` (geoswim's
    value meets the thesis's within the tolerance that ``check`` states), ``"differs"`` (it
    does not; ``explanation`` says why) or ``"unchecked"`` (the thesis gives nothing geoswim
    can compare with; ``check`` says why).  Anything else is refused.
    """

    thesis: str
    geoswim: str
    verdict: str
    check: str
    difference: str = ""
    explanation: str = ""
    files: list[str] = field(default_factory=list)
    data: dict[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        if self.verdict not in VERDICTS:
            raise GeoswimError(
                f"report verdict {self.verdict!r} is not one of {', '.join(VERDICTS)}"
            )
        if not self.check.strip():
            raise GeoswimError("a report verdict needs its check (the tolerance, or why none)")
        if self.verdict == "differs" and not self.explanation.strip():
            raise GeoswimError("a report item that differs from the thesis needs an explanation")


#: name -> (title, run(out_dir, quick) -> ItemResult)
ITEMS: dict[str, tuple[str, Callable[[Path, bool], ItemResult]]] = {}

#: Thesis items not reproduced yet: name -> (title, reason).
MISSING: dict[str, tuple[str, str]] = {}


def register(name: str, run: Callable[[Path, bool], ItemResult], title: str | None = None) -> None:
    """Register the report item ``name`` run as ``run(out_dir, quick)``; a thesis item takes
    its title from :data:`geoswim.report.titles.THESIS_ITEMS` (give ``title`` for others)."""
    if title is None:
        if name not in THESIS_TITLES:
            raise GeoswimError(f"report item {name!r} is not a thesis item: give its title")
        title = THESIS_TITLES[name]
    ITEMS[name] = (title, run)
    MISSING.pop(name, None)


def reproduce(
    out: Path,
    *,
    quick: bool = False,
    only: list[str] | None = None,
    progress: Callable[[str], None] = print,
) -> dict[str, Any]:
    """Run every registered item into ``out`` and write ``index.html`` and ``summary.json``."""
    import matplotlib

    matplotlib.use("Agg")  # the report draws to files; items import pyplot after this
    from geoswim.report import items as _items  # registers the items

    if only is not None:
        for n in only:
            choice("report item (--only)", n, sorted(ITEMS))
    out = Path(out)
    if out.exists() and not out.is_dir():
        raise GeoswimError(f"--out {out} is a file, not a folder for the report")
    out.mkdir(parents=True, exist_ok=True)
    results: dict[str, dict[str, Any]] = {}
    order = {n: k for k, (n, _) in enumerate(_items.THESIS_ITEMS)}
    names = sorted(
        (n for n in ITEMS if only is None or n in only),
        key=lambda n: order.get(n, len(order)),
    )
    for k, name in enumerate(names, 1):
        title, fn = ITEMS[name]
        progress(f"[{k}/{len(names)}] {title}")
        t0 = time.perf_counter()
        with staged_files(out) as stage:  # a failed or killed item leaves the old files
            res = fn(stage, quick)
        results[name] = {
            "title": title,
            "seconds": time.perf_counter() - t0,
            **asdict(res),
        }
    summary = {
        "quick": quick,
        "geoswim_version": __version__,
        "created": time.strftime("%Y-%m-%d %H:%M:%S %Z"),
        "items": results,
        "missing": {n: {"title": t, "reason": r} for n, (t, r) in MISSING.items()},
    }
    write_text_atomic(out / "summary.json", json.dumps(to_jsonable(summary), indent=2))
    write_text_atomic(out / "index.html", render_page(summary, out))
    return summary
