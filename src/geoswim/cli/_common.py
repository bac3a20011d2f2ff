"""Helpers shared by the CLI modules: JSON output and input checks."""

from __future__ import annotations

import json
import math
from typing import Any

import numpy as np

from ..errors import GeoswimError

__all__ = ["emit_json", "finite", "to_jsonable"]


def to_jsonable(obj: Any) -> Any:
    """Numpy arrays and scalars to plain lists and floats, recursively."""
    if isinstance(obj, dict):
        return {str(k): to_jsonable(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [to_jsonable(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return to_jsonable(obj.tolist())
    if isinstance(obj, np.generic):
        return obj.item()
    if isinstance(obj, float) and not math.isfinite(obj):
        return None
    return obj


def emit_json(obj: Any) -> None:
    """Print ``obj`` as JSON on stdout."""
    print(json.dumps(to_jsonable(obj), indent=2))


def finite(name: str, *values: float) -> None:
    """Refuse NaN or infinite numbers with a message naming the option."""
    for v in values:
        if not math.isfinite(v):
            raise GeoswimError(f"{name} must be finite, got {v}")
