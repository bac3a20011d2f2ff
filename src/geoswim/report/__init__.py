"""Reproduction of the thesis's figures and tables into a report directory.

Each item is registered in three parts with :func:`staged_item`: a computation returning an
xarray Dataset (written as the item's ``.nc`` file), figures drawn from that Dataset, and a
verdict that reads it and returns an :class:`ItemResult` with the thesis's statement,
geoswim's value, the verdict ("reproduced", "differs" or "unchecked") against a stated check,
the difference and its explanation.  Items whose capability is not built yet are listed as
missing, never faked.
"""

from __future__ import annotations

from geoswim.report.core import ITEMS, MISSING, ItemResult, reproduce
from geoswim.report.stages import staged_item

__all__ = ["ITEMS", "MISSING", "ItemResult", "reproduce", "staged_item"]
