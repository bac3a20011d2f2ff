"""Answers encoded once: compact JSON of the designer's results, and a disk cache of the
curvature maps (the slowest answer, the same every time for a swimmer).

A map is stored as the JSON text the page receives, under the SHA-256 of the swimmer's TOML
text, the map's joints and grid, and a fingerprint of the source of every module that
computes it (``geoswim.core``, ``geoswim.gaits``, ``geoswim.kinematic`` and the designer's
``compute``): a change to any of them, or to the swimmer, is a different key, so a cached map
is always the one the current library computes.  The folder is
``$XDG_CACHE_HOME/geoswim/designer`` (default ``~/.cache/geoswim/designer``); a folder that
cannot be written, or a damaged file, only means the map is computed again.
"""

from __future__ import annotations

import functools
import hashlib
import json
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from geoswim.core.files import write_bytes_atomic
from geoswim.core.jsonio import to_jsonable

__all__ = ["Encoded", "cache_dir", "fingerprint", "load", "store", "to_json"]


@dataclass(frozen=True)
class Encoded:
    """An answer already encoded as JSON text."""

    body: bytes


def _plain(obj: Any) -> Any:
    """:func:`~geoswim.core.jsonio.to_jsonable` (NaN and infinities to ``None``), with arrays
    of finite numbers converted in one step rather than element by element."""
    if isinstance(obj, dict):
        return {str(k): _plain(v) for k, v in obj.items()}
    if isinstance(obj, np.ndarray):
        if obj.dtype.kind in "biu" or (obj.dtype.kind == "f" and np.isfinite(obj).all()):
            return obj.tolist()
        return [_plain(v) for v in obj]
    if isinstance(obj, list | tuple):
        return [_plain(v) for v in obj]
    return to_jsonable(obj)


def to_json(obj: Any) -> bytes:
    """Compact JSON text of an answer (NaN and infinities as ``null``); an :class:`Encoded`
    answer is its text."""
    if isinstance(obj, Encoded):
        return obj.body
    return json.dumps(_plain(obj), allow_nan=False, separators=(",", ":")).encode()


def cache_dir() -> Path:
    """The folder of the cached maps."""
    root = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(root) / "geoswim" / "designer"


@functools.cache
def fingerprint() -> str:
    """SHA-256 of the source of the modules the maps are computed by."""
    import geoswim

    pkg = Path(geoswim.__file__).parent
    files = sorted(
        [
            *pkg.joinpath("core").rglob("*.py"),
            *pkg.joinpath("gaits").rglob("*.py"),
            *pkg.joinpath("kinematic").rglob("*.py"),
            pkg / "designer" / "compute.py",
        ]
    )
    h = hashlib.sha256(geoswim.__version__.encode())
    for f in files:
        h.update(str(f.relative_to(pkg)).encode())
        h.update(f.read_bytes())
    return h.hexdigest()


def _path(key: str) -> Path:
    digest = hashlib.sha256((fingerprint() + "\0" + key).encode()).hexdigest()
    return cache_dir() / f"map-{digest[:40]}.json"


def load(key: str) -> Encoded | None:
    """The cached answer of ``key``, or ``None`` (not cached, unreadable or damaged)."""
    try:
        body = _path(key).read_bytes()
        json.loads(body)
    except (OSError, ValueError):
        return None
    return Encoded(body)


def store(key: str, answer: Encoded) -> None:
    """Cache ``answer`` under ``key`` (atomically; a folder that cannot be written is
    skipped)."""
    path = _path(key)
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        write_bytes_atomic(path, answer.body)
    except OSError:
        pass
