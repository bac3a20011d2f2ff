"""Gait TOML files: reading and writing every gait type.

A gait file has an optional ``type`` (``"fourier"`` when absent, so older files keep working)
and an optional ``kind = "gait"`` tag (the configuration files').  Times in seconds, shapes in
radians::

    # type = "fourier" (the default)
    period = 1.0
    [[alpha]]           # one table per shape variable, in joint order
    offset = 4.2
    cos = [0.0]         # a_k, k = 1, 2, ...
    sin = [0.7]         # b_k

    type = "polygon"    # closed polygon; corners sampled exactly
    period = 1.0
    corners = [[0.5, -0.5], [0.5, 0.5], [-0.5, 0.5], [-0.5, -0.5]]
    timing = "length"   # or "uniform"

    type = "spline"     # periodic cubic spline through the points
    period = 1.0
    points = [[1.0, 0.0], [0.0, 1.0], [-1.0, 0.0], [0.0, -1.0]]
    times = [0.0, 0.25, 0.5, 0.75]   # optional; else from timing ("uniform" or "length")

    type = "sampled"    # samples joined by a periodic cubic spline or straight lines
    period = 1.0
    file = "stroke.csv" # relative to this file (see geoswim.gaits.spline.read_gait_csv), or
    values = [[...]]    # inline samples, with optional times = [...]
    interpolation = "cubic"          # or "linear"

    type = "retimed"    # a base gait through a phase map (see geoswim.gaits.retime)
    knots = [...]
    phase = [...]
    rate_start = [...]
    rate_end = [...]
    [base]              # the base gait, any type
    ...

A ``.csv`` path given to :func:`load_gait` is read as a sampled gait
(:func:`geoswim.gaits.spline.read_gait_csv`: the period from a timed, closed file, else 1 s).
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any, Literal

import numpy as np
from numpy.typing import ArrayLike
from pydantic import BaseModel, ConfigDict, Field, field_validator

from geoswim.core.errors import GeoswimError
from geoswim.core.files import write_text_atomic
from geoswim.core.messages import Real, field_path, validate
from geoswim.core.tomlio import read_toml
from geoswim.core.validate import suggest
from geoswim.gaits.base import Gait
from geoswim.gaits.fourier import FourierGait
from geoswim.gaits.polygon import PolygonGait
from geoswim.gaits.retime import RetimedGait
from geoswim.gaits.spline import SampledGait, SplineGait

__all__ = ["GAIT_TYPES", "GaitSpec", "gait_from_mapping", "gait_to_toml", "load_gait", "save_gait"]

GAIT_TYPES = ("fourier", "polygon", "spline", "sampled", "retimed")


def _all_finite(v: Any) -> bool:
    if isinstance(v, list):
        return all(_all_finite(x) for x in v)
    return not isinstance(v, float) or math.isfinite(v)


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid")

    @field_validator("*")
    @classmethod
    def _finite(cls, v: Any) -> Any:
        if isinstance(v, float | list) and not _all_finite(v):
            raise ValueError("must be finite")
        return v


class _AlphaSpec(_Strict):
    offset: Real
    cos: list[Real] = Field(default_factory=list)
    sin: list[Real] = Field(default_factory=list)


class GaitSpec(_Strict):
    """Schema of a Fourier gait file (``type = "fourier"`` or no ``type``)."""

    period: Real = Field(gt=0)
    alpha: list[_AlphaSpec] = Field(min_length=1)


class _PolygonSpec(_Strict):
    period: Real = Field(1.0, gt=0)
    corners: list[list[Real]] = Field(min_length=2)
    timing: Literal["length", "uniform"] = "length"


class _SplineSpec(_Strict):
    period: Real = Field(1.0, gt=0)
    points: list[list[Real]] = Field(min_length=3)
    times: list[Real] | None = None
    timing: Literal["length", "uniform"] = "uniform"


class _SampledSpec(_Strict):
    period: Real | None = Field(None, gt=0)
    file: str | None = None
    values: list[list[Real]] | None = None
    times: list[Real] | None = None
    interpolation: Literal["cubic", "linear"] = "cubic"


class _RetimedSpec(_Strict):
    knots: list[Real] = Field(min_length=2)
    phase: list[Real] = Field(min_length=2)
    rate_start: list[Real] = Field(min_length=1)
    rate_end: list[Real] = Field(min_length=1)
    base: dict[str, Any]


_SPECS: dict[str, type[BaseModel]] = {
    "fourier": GaitSpec,
    "polygon": _PolygonSpec,
    "spline": _SplineSpec,
    "sampled": _SampledSpec,
    "retimed": _RetimedSpec,
}


def _rectangular(rows: list[list[float]], source: str, key: str) -> np.ndarray:
    if len({len(r) for r in rows}) != 1 or not rows[0]:
        raise GeoswimError(f"{source}: field '{key}': every row needs the same number of shapes")
    return np.array(rows, dtype=float)


def gait_from_mapping(
    data: dict[str, Any],
    *,
    source: str = "gait",
    name: str = "gait",
    base: Path | None = None,
    prefix: tuple[Any, ...] = (),
) -> Gait:
    """Build a gait from a parsed TOML mapping (module docstring), with messages naming
    ``source`` and the field (``prefix``: where the mapping sits in ``source``, e.g.
    ``("gait",)`` in a run file; messages are worded by :mod:`geoswim.core.messages`).
    ``base`` is the folder that relative ``file`` paths of sampled gaits are read from (the
    current folder by default).  Configuration files reach this through
    :func:`geoswim.config.load_config`, which dispatches ``kind = "gait"`` tables here."""
    data = dict(data)
    kind = data.pop("kind", "gait")
    if kind != "gait":
        raise GeoswimError(f"{source}: field 'kind' = {kind!r}: a gait file has kind = \"gait\"")
    gtype = data.pop("type", "fourier")
    if gtype not in _SPECS:
        raise GeoswimError(
            f"{source}: field '{field_path((*prefix, 'type'))}' = {gtype!r}: choose one of "
            f"{', '.join(GAIT_TYPES)}{suggest(str(gtype), GAIT_TYPES)}"
        )
    spec = validate(_SPECS[gtype], data, source, prefix)
    try:
        return _build(spec, source, name, base, prefix)
    except GeoswimError as exc:
        msg = str(exc)
        raise GeoswimError(msg if msg.startswith(source) else f"{source}: {msg}") from None


def _build(
    spec: BaseModel, source: str, name: str, base: Path | None, prefix: tuple[str | int, ...]
) -> Gait:
    if isinstance(spec, GaitSpec):
        K = max(1, *(max(len(a.cos), len(a.sin)) for a in spec.alpha))
        cos = np.array([a.cos + [0.0] * (K - len(a.cos)) for a in spec.alpha])
        sin = np.array([a.sin + [0.0] * (K - len(a.sin)) for a in spec.alpha])
        off = np.array([a.offset for a in spec.alpha])
        return FourierGait(off, cos, sin, spec.period, name)
    if isinstance(spec, _PolygonSpec):
        corners = _rectangular(spec.corners, source, "corners")
        return PolygonGait(corners, spec.period, spec.timing, name)
    if isinstance(spec, _SplineSpec):
        points = _rectangular(spec.points, source, "points")
        knots = None if spec.times is None else np.asarray(spec.times, dtype=float)
        return SplineGait(points, spec.period, knots, spec.timing, name)
    if isinstance(spec, _SampledSpec):
        if (spec.file is None) == (spec.values is None):
            raise GeoswimError(f"{source}: a sampled gait needs exactly one of file or values")
        if spec.file is not None:
            path = Path(spec.file)
            path = path if path.is_absolute() or base is None else base / path
            return SampledGait.from_csv(
                path, period=spec.period, interpolation=spec.interpolation, name=name
            )
        values = _rectangular(spec.values or [], source, "values")
        per = 1.0 if spec.period is None else spec.period
        times = per * np.arange(len(values)) / len(values) if spec.times is None else spec.times
        return SampledGait(np.asarray(times, float), values, per, spec.interpolation, name)
    assert isinstance(spec, _RetimedSpec)
    inner = gait_from_mapping(
        spec.base, source=source, name=name, base=base, prefix=(*prefix, "base")
    )
    return RetimedGait(
        inner,
        np.array(spec.knots),
        np.array(spec.phase),
        np.array(spec.rate_start),
        np.array(spec.rate_end),
        name,
    )


def load_gait(path: str | Path) -> Gait:
    """Read a gait TOML file (module docstring), or a CSV file of samples (period 1 s)."""
    path = Path(path)
    if path.suffix.lower() == ".csv":
        return SampledGait.from_csv(path)
    data = read_toml(path, "gait file")
    return gait_from_mapping(data, source=str(path), name=path.stem, base=path.parent)


# -- writing ---------------------------------------------------------------------------------


def _num(x: float) -> str:
    return repr(float(x))  # shortest round-trip form: reading it back gives the same float


def _vec(v: ArrayLike) -> str:
    return "[" + ", ".join(_num(x) for x in np.asarray(v, dtype=float).ravel()) + "]"


def _mat(m: ArrayLike) -> str:
    rows = np.atleast_2d(np.asarray(m, dtype=float))
    return "[\n" + "".join(f"    {_vec(r)},\n" for r in rows) + "]"


def _body(gait: Gait, prefix: str) -> list[str]:
    """Lines of ``gait``'s table; nested tables are named under ``prefix``."""
    if isinstance(gait, FourierGait):
        lines = ['type = "fourier"', f"period = {_num(gait.period)}"]
        for j in range(gait.n):
            lines += [
                f"[[{prefix}alpha]]",
                f"offset = {_num(gait.offset[j])}",
                f"cos = {_vec(gait.cos[j])}",
                f"sin = {_vec(gait.sin[j])}",
            ]
        return lines
    if isinstance(gait, PolygonGait):
        return [
            'type = "polygon"',
            f"period = {_num(gait.period)}",
            f'timing = "{gait.timing}"',
            f"corners = {_mat(gait.corners)}",
        ]
    if isinstance(gait, SplineGait):
        return [
            'type = "spline"',
            f"period = {_num(gait.period)}",
            f"times = {_vec(np.asarray(gait.times))}",  # set by the constructor
            f"points = {_mat(gait.points.real)}",
        ]
    if isinstance(gait, SampledGait):
        return [
            'type = "sampled"',
            f"period = {_num(gait.period)}",
            f'interpolation = "{gait.interpolation}"',
            f"times = {_vec(gait.times)}",
            f"values = {_mat(gait.values)}",
        ]
    if isinstance(gait, RetimedGait):
        return [
            'type = "retimed"',
            f"knots = {_vec(gait.knots)}",
            f"phase = {_vec(gait.phase)}",
            f"rate_start = {_vec(gait.rate_start)}",
            f"rate_end = {_vec(gait.rate_end)}",
            f"[{prefix}base]",
            *_body(gait.base, f"{prefix}base."),
        ]
    raise GeoswimError(
        f"cannot write a {type(gait).__name__}: gait files hold the types {', '.join(GAIT_TYPES)}"
    )


def gait_to_toml(gait: Gait) -> str:
    """The gait file of ``gait`` (any of :data:`GAIT_TYPES`); reading it back with
    :func:`load_gait` gives the same gait to the last bit."""
    head = f'# gait "{gait.name}" written by geoswim; shapes in rad, times in s\nkind = "gait"\n'
    return head + "\n".join(_body(gait, "")) + "\n"


def save_gait(gait: Gait, path: str | Path) -> Path:
    """Write :func:`gait_to_toml` to ``path`` atomically; returns the path."""
    path = Path(path)
    if path.suffix.lower() != ".toml":
        raise GeoswimError(f"gait file {path}: expected a file ending in .toml")
    return write_text_atomic(path, gait_to_toml(gait))
