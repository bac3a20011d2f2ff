"""The one interface every gait implements, and quadrature over a gait's period.

A gait is a closed curve in shape space traversed in time, ``alpha(t) = alpha(t + T)``.
Everything downstream (simulation, body-velocity integrals, the power metric, planning,
animation, the report) needs only :class:`Gait`: ``alpha(t)``, ``alpha_dot(t)``, the period,
the number of shape variables, ``sample(n)`` for plots and shape checks, and ``breaks``, the
times in ``[0, T)`` where ``alpha_dot`` may jump (the corners of a polygon), so that
quadrature and shape checks can respect them.
"""

from __future__ import annotations

import itertools
import math
from typing import Protocol, runtime_checkable

import numpy as np
from numpy.typing import ArrayLike, NDArray

from geoswim.core.errors import GeoswimError

__all__ = ["Gait", "check_gait", "period_quadrature", "sample_times"]

Array = NDArray[np.float64]

_GAUSS = 8  # Gauss-Legendre nodes per sub-interval of a smooth piece


@runtime_checkable
class Gait(Protocol):
    """A periodic shape trajectory ``alpha(t)`` with period ``T``."""

    @property
    def name(self) -> str:
        """The gait's name, for messages and labels."""
        ...

    @property
    def period(self) -> float:
        """The period ``T`` of the loop [s]."""
        ...

    @property
    def n(self) -> int:
        """Number of shape variables."""
        ...

    @property
    def breaks(self) -> Array:
        """Times in ``[0, period)`` where ``alpha_dot`` may be discontinuous (sorted)."""
        ...

    @property
    def resolution(self) -> int:
        """Samples per period that resolve the curve's features (for shape checks and
        quadrature defaults)."""
        ...

    def alpha(self, t: ArrayLike) -> Array:
        """Shapes at times ``t``: shape (..., n)."""
        ...

    def alpha_dot(self, t: ArrayLike) -> Array:
        """Shape velocities at times ``t``: shape (..., n)."""
        ...

    def sample(self, n: int = 200) -> Array:
        """``n`` points of the loop over one closed period (first = last), shape (n, n_vars);
        every break is among them."""
        ...

    def with_period(self, period: float) -> Gait:
        """The same loop traversed in ``period`` seconds: ``alpha_T'(t) = alpha(t T / T')``."""
        ...


def check_gait(gait: object) -> Gait:
    """``gait`` if it implements :class:`Gait`, else a one-line error."""
    if not isinstance(gait, Gait):
        raise GeoswimError(
            f"{type(gait).__name__} is not a gait: expected a FourierGait, PolygonGait, "
            "SplineGait, SampledGait or another object with alpha, alpha_dot, period, n, "
            "breaks, resolution, sample and with_period"
        )
    return gait


def sample_times(period: float, breaks: ArrayLike, n: int) -> Array:
    """``n`` times over the closed period ``[0, T]`` (both ends included) that contain every
    break: each smooth piece gets points in proportion to its duration."""
    b = np.asarray(breaks, dtype=float)
    edges = np.unique(np.concatenate([[0.0], b, [period]]))
    pieces = edges.size - 1
    if n < pieces + 1:
        raise GeoswimError(f"sampling this gait needs at least {pieces + 1} points, got {n}")
    dur = np.diff(edges)
    counts = np.maximum(1, np.floor(dur / period * (n - 1)).astype(int))
    while counts.sum() > n - 1:  # many short pieces: take points from the longest ones
        counts[np.argmax(counts)] -= 1
    counts[np.argmax(dur)] += n - 1 - counts.sum()
    t = [
        e0 + (e1 - e0) * np.arange(c) / c
        for e0, e1, c in zip(edges[:-1], edges[1:], counts, strict=True)
    ]
    return np.concatenate([*t, [period]])


def period_quadrature(gait: Gait, n: int) -> tuple[Array, Array]:
    """Nodes and weights ``(t, w)`` with ``sum w f(t) ~ int_0^T f dt`` for functions that are
    smooth between the gait's breaks: the periodic trapezoid rule (spectrally accurate for
    smooth periodic integrands) when there are none, else composite Gauss-Legendre (8 nodes per
    sub-interval) with about ``n`` nodes in all, spread over the smooth pieces by duration."""
    T = gait.period
    b = np.asarray(gait.breaks, dtype=float)
    if b.size == 0:
        return T * np.arange(n) / n, np.full(n, T / n)
    edges = np.concatenate([b, [b[0] + T]])
    x, w = np.polynomial.legendre.leggauss(_GAUSS)
    nodes, weights = [], []
    for e0, e1 in itertools.pairwise(edges):
        m = max(1, math.ceil(n * (e1 - e0) / T / _GAUSS))  # sub-intervals of this piece
        sub = np.linspace(e0, e1, m + 1)
        h = np.diff(sub)[:, None]
        nodes.append((sub[:-1, None] + h * (x + 1) / 2).ravel())
        weights.append((h * w / 2).ravel())
    return np.concatenate(nodes), np.concatenate(weights)
