"""Gaits: closed curves in shape space, ``alpha(t)`` with period ``T``.

Every gait here is a truncated Fourier series per shape variable,

    alpha_j(t) = offset_j + sum_k [ a_jk cos(2 pi k t / T) + b_jk sin(2 pi k t / T) ],

which covers circles and ellipses (order 1), the thesis's named gaits (Eq. 3.19-3.20 and
3.23-3.25) and any smooth periodic shape trajectory.  Derivatives are analytic.

Gaits are read from TOML files of the form accepted by the CLI::

    period = 1.0        # seconds per cycle
    [[alpha]]           # one table per shape variable, in joint order
    offset = 4.2
    cos = [0.0]         # a_k, k = 1, 2, ...
    sin = [0.7]         # b_k
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import ArrayLike, NDArray
from pydantic import BaseModel, ConfigDict, Field, ValidationError, field_validator

from .errors import GeoswimError
from .tomlio import describe, read_toml

__all__ = [
    "NAMED_GAITS",
    "FourierGait",
    "circle",
    "ellipse",
    "gait_from_mapping",
    "get_gait",
    "load_gait",
]

Array = NDArray[np.float64]


@dataclass(frozen=True)
class FourierGait:
    """A periodic shape trajectory given by Fourier coefficients.

    ``offset`` has shape (n,), ``cos`` and ``sin`` shape (n, K) (coefficient of harmonic k+1).
    """

    offset: Array
    cos: Array
    sin: Array
    period: float = 1.0
    name: str = "gait"

    def __post_init__(self) -> None:
        off = np.atleast_1d(np.asarray(self.offset, dtype=float))
        c = np.atleast_2d(np.asarray(self.cos, dtype=float)).reshape(off.size, -1)
        s = np.atleast_2d(np.asarray(self.sin, dtype=float)).reshape(off.size, -1)
        K = max(c.shape[1], s.shape[1])
        c = np.pad(c, ((0, 0), (0, K - c.shape[1])))
        s = np.pad(s, ((0, 0), (0, K - s.shape[1])))
        if not (math.isfinite(self.period) and self.period > 0):
            raise GeoswimError(f"gait period must be positive, got {self.period}")
        if not (np.all(np.isfinite(off)) and np.all(np.isfinite(c)) and np.all(np.isfinite(s))):
            raise GeoswimError("gait coefficients must be finite")
        object.__setattr__(self, "offset", off)
        object.__setattr__(self, "cos", c)
        object.__setattr__(self, "sin", s)
        object.__setattr__(self, "period", float(self.period))

    @property
    def n(self) -> int:
        """Number of shape variables."""
        return self.offset.size

    @property
    def order(self) -> int:
        """Highest harmonic."""
        return self.cos.shape[1]

    def _phases(self, t: ArrayLike) -> tuple[Array, Array, Array]:
        t = np.asarray(t, dtype=float)
        k = np.arange(1, self.order + 1)
        w = 2 * np.pi * k / self.period
        ph = t[..., None] * w
        return np.cos(ph), np.sin(ph), w

    def alpha(self, t: ArrayLike) -> Array:
        """Shape at times ``t``: shape (..., n)."""
        c, s, _ = self._phases(t)
        return self.offset + np.einsum("...k,jk->...j", c, self.cos) + np.einsum(
            "...k,jk->...j", s, self.sin
        )

    def alpha_dot(self, t: ArrayLike) -> Array:
        """Shape velocity at times ``t``: shape (..., n)."""
        c, s, w = self._phases(t)
        return np.einsum("...k,jk->...j", c * w, self.sin) - np.einsum(
            "...k,jk->...j", s * w, self.cos
        )

    def scaled(self, factor: float) -> FourierGait:
        """The same gait with every amplitude multiplied by ``factor`` about its offsets
        (a negative factor runs a mirrored loop)."""
        return FourierGait(self.offset, factor * self.cos, factor * self.sin, self.period,
                           f"{self.name}*{factor:g}")

    def with_period(self, period: float) -> FourierGait:
        """The same loop traversed in ``period`` seconds."""
        return FourierGait(self.offset, self.cos, self.sin, period, self.name)

    def reversed(self) -> FourierGait:
        """The loop traversed backwards: ``alpha(-t)``."""
        return FourierGait(self.offset, self.cos, -self.sin, self.period, f"{self.name}-reversed")

    def sample(self, n: int = 200) -> Array:
        """``n`` points of the loop over one period (for plotting), shape (n, n_vars)."""
        return self.alpha(np.linspace(0, self.period, n))


def ellipse(center: Sequence[float], radii: Sequence[float], *, angle: float = 0.0,
            period: float = 1.0, name: str = "ellipse") -> FourierGait:
    """A two-variable ellipse traversed counter-clockwise in the (alpha_1, alpha_2) plane:
    ``alpha = c + Rot(angle) (r1 cos wt, r2 sin wt)``."""
    c, s = math.cos(angle), math.sin(angle)
    r1, r2 = radii
    cos = np.array([[r1 * c], [r1 * s]])
    sin = np.array([[-r2 * s], [r2 * c]])
    return FourierGait(np.asarray(center, float), cos, sin, period, name)


def circle(center: Sequence[float], radius: float, *, period: float = 1.0,
           name: str = "circle") -> FourierGait:
    """A counter-clockwise circle of ``radius`` about ``center`` in shape space."""
    return ellipse(center, (radius, radius), period=period, name=name)


def _two(name: str, off: tuple[float, float], cos: list[list[float]],
         sin: list[list[float]]) -> FourierGait:
    return FourierGait(np.array(off), np.array(cos), np.array(sin), 1.0, name)


#: The thesis's gaits, in the 3D swimmer's angles (straight at alpha = (pi, 0)), period 1 s.
NAMED_GAITS: dict[str, FourierGait] = {
    # Eq. 3.19-3.20: a1 = 0.7 sin(2 pi t) + 4.2, a2 = 0.7 cos(2 pi t) + 1.1
    "translation": _two("translation", (4.2, 1.1), [[0.0], [0.7]], [[0.7], [0.0]]),
    # Eq. 3.23: a1 = -0.707 sin(2 pi t) + pi, a2 = -0.707 sin(4 pi t)
    "rotate-x": _two("rotate-x", (math.pi, 0.0), [[0.0, 0.0], [0.0, 0.0]],
                     [[-0.707, 0.0], [0.0, -0.707]]),
    # Eq. 3.24: a1 = 0.3 sin(2 pi t) + pi, a2 = 0.3 cos(2 pi t)
    "rotate-y": _two("rotate-y", (math.pi, 0.0), [[0.0], [0.3]], [[0.3], [0.0]]),
    # Eq. 3.25: a1 = -0.707 sin(4 pi t) + pi, a2 = 0.707 sin(2 pi t)
    "rotate-z": _two("rotate-z", (math.pi, 0.0), [[0.0, 0.0], [0.0, 0.0]],
                     [[0.0, -0.707], [0.707, 0.0]]),
}


def get_gait(name: str) -> FourierGait:
    """One of :data:`NAMED_GAITS` by name."""
    try:
        return NAMED_GAITS[name]
    except KeyError:
        raise GeoswimError(
            f"unknown gait {name!r}: choose one of {', '.join(NAMED_GAITS)} or give a gait file"
        ) from None


class _AlphaSpec(BaseModel):
    model_config = ConfigDict(extra="forbid")
    offset: float
    cos: list[float] = Field(default_factory=list)
    sin: list[float] = Field(default_factory=list)

    @field_validator("offset", "cos", "sin")
    @classmethod
    def _finite(cls, v):
        vals = v if isinstance(v, list) else [v]
        if not all(math.isfinite(x) for x in vals):
            raise ValueError("must be finite")
        return v


class GaitSpec(BaseModel):
    """Schema of a gait TOML file."""

    model_config = ConfigDict(extra="forbid")
    period: float = Field(gt=0)
    alpha: list[_AlphaSpec] = Field(min_length=1)


def gait_from_mapping(data: dict, *, source: str = "gait", name: str = "gait") -> FourierGait:
    """Build a gait from a parsed TOML mapping, with messages naming source and field.

    An optional ``kind = "gait"`` key (the configuration files' tag) is accepted."""
    data = dict(data)
    kind = data.pop("kind", "gait")
    if kind != "gait":
        raise GeoswimError(f"{source}: field 'kind' = {kind!r}: a gait file has kind = \"gait\"")
    try:
        spec = GaitSpec.model_validate(data)
    except ValidationError as err:
        raise GeoswimError(describe(err, source)) from None
    K = max(max(len(a.cos), len(a.sin)) for a in spec.alpha)
    K = max(K, 1)
    cos = np.array([a.cos + [0.0] * (K - len(a.cos)) for a in spec.alpha])
    sin = np.array([a.sin + [0.0] * (K - len(a.sin)) for a in spec.alpha])
    off = np.array([a.offset for a in spec.alpha])
    return FourierGait(off, cos, sin, spec.period, name)


def load_gait(path: str | Path) -> FourierGait:
    """Read a gait TOML file (see the module docstring for the format)."""
    path = Path(path)
    data = read_toml(path, "gait file")
    return gait_from_mapping(data, source=str(path), name=path.stem)
