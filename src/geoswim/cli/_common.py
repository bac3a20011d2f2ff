"""Helpers shared by the CLI modules: JSON output and input checks."""

from __future__ import annotations

import json
import math
from typing import Any

from ..errors import GeoswimError
from ..jsonio import to_jsonable

__all__ = ["emit_json", "finite", "to_jsonable"]


def emit_json(obj: Any) -> None:
    """Print ``obj`` as JSON on stdout."""
    print(json.dumps(to_jsonable(obj), indent=2))


def finite(name: str, *values: float) -> None:
    """Refuse NaN or infinite numbers with a message naming the option."""
    for v in values:
        if not math.isfinite(v):
            raise GeoswimError(f"{name} must be finite, got {v}")
