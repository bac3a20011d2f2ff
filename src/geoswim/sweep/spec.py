"""Declarative sweep specifications (TOML or Python), validated by pydantic.

A spec names a model, the parameters held fixed and the axes of the grid::

    model = "magnetic"          # see geoswim.sweep.models.MODELS
    chunk_size = 500            # points computed and written together

    [fixed]
    kappa = 0.01
    input = "trans"

    [axes.frequency]            # axes in order: the dims of the result
    start = 1.0
    stop = 100.0
    num = 100                   # scale = "linear" (default) or "log"

    [axes.ratio]
    values = [0.5, 1.0, 2.0]

The grid is the Cartesian product of the axes, in the order written.  Validation happens
here, before any store exists: names, types, choices, and the admissible range of every
axis value and fixed value (``frequency > 0``, ``kappa >= 0``, ``cycles`` a whole number
``>= 1``, ... see each model's :class:`~.models.Param` bounds).  Size cap: a sweep has at most
:data:`MAX_POINTS` points and :data:`MAX_CHUNKS` blocks (``ceil(points / chunk_size)`` or
more; each block is a task and a ``chunk_done`` file); larger specs are refused with the
numbers, so that a typo in ``num`` cannot hang the driver.
"""

from __future__ import annotations

import hashlib
import json
import math
from pathlib import Path
from typing import Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, model_validator

from geoswim.core.errors import GeoswimError
from geoswim.core.messages import Integer, Real, field_error, short, validate
from geoswim.core.tomlio import read_toml
from geoswim.core.validate import suggest
from geoswim.sweep.models import MODELS

__all__ = [
    "MAX_CHUNKS",
    "MAX_POINTS",
    "Axis",
    "SweepSpec",
    "block_shape",
    "load_spec",
    "spec_differences",
    "spec_from_mapping",
]

#: Most grid points a sweep may have.
MAX_POINTS = 10**8
#: Most blocks (chunks) a sweep may have.
MAX_CHUNKS = 10**6


def block_shape(shape: tuple[int, ...], chunk_size: int) -> tuple[int, ...]:
    """Largest C-ordered block with at most ``chunk_size`` points: trailing dims whole first."""
    out = [1] * len(shape)
    room = chunk_size
    for i in range(len(shape) - 1, -1, -1):
        out[i] = max(1, min(shape[i], room))
        room = max(1, room // out[i])
        if out[i] < shape[i]:
            break
    return tuple(out)


def _no_booleans(data: object, where: str) -> None:
    """TOML ``true``/``false`` are not numbers: refuse them wherever a number may stand."""
    if isinstance(data, bool):
        raise ValueError(f"{where} must be a number, not the boolean {str(data).lower()}")
    if isinstance(data, dict):
        for k, v in data.items():
            _no_booleans(v, f"{where}.{k}" if where else str(k))
    elif isinstance(data, list | tuple):
        for i, v in enumerate(data):
            _no_booleans(v, f"{where}[{i}]")


class Axis(BaseModel):
    """One grid axis: explicit ``values``, or ``num`` points from ``start`` to ``stop``."""

    model_config = ConfigDict(extra="forbid")

    @model_validator(mode="before")
    @classmethod
    def _numbers_only(cls, data: object) -> object:
        _no_booleans(data, "")
        return data

    values: list[Real] | None = None
    start: Real | None = None
    stop: Real | None = None
    num: Integer | None = None
    scale: Literal["linear", "log"] = "linear"

    @model_validator(mode="after")
    def _one_form(self) -> Axis:
        ranged = (self.start, self.stop, self.num)
        if self.values is not None:
            if any(v is not None for v in ranged):
                raise ValueError("give either 'values' or 'start', 'stop', 'num', not both")
            if len(self.values) == 0:
                raise ValueError("empty range: 'values' has no entries")
            if not all(math.isfinite(v) for v in self.values):
                raise ValueError("values must be finite")
            return self
        if self.start is None or self.stop is None or self.num is None:
            raise ValueError("give 'values', or all of 'start', 'stop' and 'num'")
        start, stop, num = self.start, self.stop, self.num
        if num < 1:
            raise ValueError(f"empty range: num = {num}; give num >= 1")
        if not (math.isfinite(start) and math.isfinite(stop)):
            raise ValueError("start and stop must be finite")
        if num > 1 and start == stop:
            raise ValueError("empty range: start == stop with num > 1")
        if self.scale == "log" and (start <= 0 or stop <= 0):
            raise ValueError("a log axis needs positive start and stop")
        return self

    def _range(self) -> tuple[float, float, int]:
        """``(start, stop, num)`` of a ranged axis (validated: all given)."""
        if self.start is None or self.stop is None or self.num is None:  # built unvalidated
            raise GeoswimError("a sweep axis needs 'values', or 'start', 'stop' and 'num'")
        return self.start, self.stop, self.num

    @property
    def size(self) -> int:
        """Number of values (without building the grid)."""
        return len(self.values) if self.values is not None else self._range()[2]

    def grid(self) -> np.ndarray:
        """The axis's values as a float array."""
        if self.values is not None:
            return np.asarray(self.values, dtype=float)
        start, stop, num = self._range()
        if self.scale == "log":
            return np.geomspace(start, stop, num)
        return np.linspace(start, stop, num)


class SweepSpec(BaseModel):
    """A sweep: ``model``, grid ``axes`` (ordered), ``fixed`` parameters, ``chunk_size``."""

    model_config = ConfigDict(extra="forbid")
    model: str
    axes: dict[str, Axis] = Field(min_length=1)
    fixed: dict[str, float | int | str] = Field(default_factory=dict)
    chunk_size: Integer = Field(default=1000, gt=0)

    @model_validator(mode="before")
    @classmethod
    def _numbers_only(cls, data: object) -> object:
        if isinstance(data, dict):
            _no_booleans(data.get("fixed"), "fixed")
            _no_booleans(data.get("chunk_size"), "chunk_size")
        return data

    @model_validator(mode="after")
    def _known_parameters(self) -> SweepSpec:
        if self.model not in MODELS:
            raise ValueError(
                f"unknown model {self.model!r}{suggest(self.model, MODELS)}: "
                f"choose one of {', '.join(sorted(MODELS))}"
            )
        m = MODELS[self.model]
        for name in [*self.axes, *self.fixed]:
            if name not in m.params:
                raise ValueError(
                    f"unknown parameter {name!r}{suggest(name, m.params)} for model "
                    f"{self.model!r}: "
                    f"known parameters are {', '.join(m.params)}"
                )
        both = set(self.axes) & set(self.fixed)
        if both:
            raise ValueError(f"parameters {sorted(both)} are both fixed and swept")
        m.check_axes(list(self.axes))
        m.check_fixed(self.fixed)
        # one spelling per value: 50.0 and 50 are the same whole number, 1 and 1.0 the same
        # float, so that equal sweeps have equal canonical forms and fingerprints
        self.fixed = {n: m.params[n].normalise(v) for n, v in self.fixed.items()}
        sizes = [a.size for a in self.axes.values()]
        points = math.prod(sizes)
        if points > MAX_POINTS:
            raise ValueError(
                f"the grid has {points:.4g} points ({' x '.join(map(str, sizes))})"
                f", more than the cap of {MAX_POINTS:.0e}: use fewer values per "
                "axis or split the sweep"
            )
        chunks = math.prod(
            math.ceil(n / b)
            for n, b in zip(sizes, block_shape(tuple(sizes), self.chunk_size), strict=True)
        )
        if chunks > MAX_CHUNKS:
            raise ValueError(
                f"the grid needs {chunks:.4g} chunks, more than the cap of "
                f"{MAX_CHUNKS:.0e}: raise chunk_size (now {self.chunk_size})"
            )
        for name, ax in self.axes.items():
            m.check_values(name, ax.grid(), f"axes.{name}")
        return self

    # -- derived -----------------------------------------------------------------------------
    @property
    def shape(self) -> tuple[int, ...]:
        """The grid's shape: each axis's number of values."""
        return tuple(a.size for a in self.axes.values())

    @property
    def size(self) -> int:
        """Number of grid points."""
        return math.prod(self.shape)

    def normalised(self) -> dict:
        """The spec as plain data after normalisation: every parameter not swept appears in
        ``fixed`` (omitted ones with their default), each number in its parameter's type
        (``cycles = 50.0`` reads ``50``), axes as an ordered list of ``[name, axis]`` pairs
        since their order makes the dims."""
        m = MODELS[self.model]
        d = self.model_dump(mode="json")
        d["axes"] = [[k, v] for k, v in d["axes"].items()]
        d["fixed"] = {
            n: p.normalise(self.fixed.get(n, p.default))
            for n, p in m.params.items()
            if n not in self.axes
        }
        return d

    def canonical(self) -> str:
        """Canonical JSON of :meth:`normalised` (sorted keys): equivalent specs (types,
        defaults, formatting) give equal text."""
        return json.dumps(self.normalised(), sort_keys=True, separators=(",", ":"))

    def to_json(self) -> str:
        """JSON that :func:`spec_from_mapping` reads back into an equal spec (axis order
        kept)."""
        return self.model_dump_json()

    def fingerprint(self) -> str:
        """SHA-256 of :meth:`canonical`, stored with the results."""
        return hashlib.sha256(self.canonical().encode()).hexdigest()


def spec_differences(old: dict, new: dict, limit: int = 4) -> list[str]:
    """The fields in which two :meth:`SweepSpec.normalised` forms differ, as
    ``"PATH: OLD -> NEW"`` (at most ``limit``, then a count); types count (``50`` is not
    ``50.5``, but two normalised forms never differ by spelling alone)."""

    def flat(d: object, prefix: str, out: dict) -> dict:
        if isinstance(d, dict):
            for k, v in d.items():
                flat(v, f"{prefix}.{k}" if prefix else str(k), out)
        elif (
            isinstance(d, list)
            and d
            and all(isinstance(p, list) and len(p) == 2 and isinstance(p[0], str) for p in d)
        ):  # the ordered axes: [[name, axis], ...]
            out[f"{prefix}.order"] = [p[0] for p in d]
            for name, v in d:
                flat(v, f"{prefix}.{name}", out)
        else:
            out[prefix] = d
        return out

    a, b = flat(old, "", {}), flat(new, "", {})
    missing = object()
    diffs = []
    for k in sorted({*a, *b}):
        va, vb = a.get(k, missing), b.get(k, missing)
        if va is missing or vb is missing or va != vb or type(va) is not type(vb):

            def show(v: object) -> str:
                text = "(absent)" if v is missing else json.dumps(v)
                return text if len(text) <= 40 else text[:37] + "..."

            diffs.append(f"{k}: {show(va)} -> {show(vb)}")
    if len(diffs) > limit:
        diffs = [*diffs[:limit], f"and {len(diffs) - limit} more"]
    return diffs


def spec_from_mapping(data: dict, *, source: str = "sweep spec") -> SweepSpec:
    """Validate a parsed mapping; errors name the source and the field.  An optional
    ``kind = "sweep"`` (the key every other configuration file starts with) is accepted and
    dropped, so it changes neither the spec nor its fingerprint."""
    if not isinstance(data, dict):
        raise GeoswimError(f"{source}: expected a table of sweep settings, got {short(data)}")
    if "kind" in data:
        if data["kind"] != "sweep":
            raise field_error(
                source,
                "kind",
                data["kind"],
                "a sweep file has kind = 'sweep' or no kind (other kinds are read by geoswim run)",
            )
        data = {k: v for k, v in data.items() if k != "kind"}
    return validate(SweepSpec, data, source)


def load_spec(path: str | Path) -> SweepSpec:
    """Read and validate a sweep TOML file."""
    path = Path(path)
    return spec_from_mapping(read_toml(path, "sweep spec"), source=str(path))
