"""Re-timed gaits: the same loop traversed with a different speed profile.

A re-timed gait runs a base gait through a monotone phase map ``u(t)``,

    alpha(t) = base.alpha(u(t)),   alpha_dot(t) = base.alpha_dot(u(t)) u'(t),

with ``u(0) = 0`` and ``u(T) = T_base``.  The map is a piecewise cubic Hermite interpolant
through knots ``(t_j, u_j)`` with the rates ``u'`` given at both ends of every interval, so
it can follow a base gait's corners (a rate that jumps at a knot); a map that would run
backwards inside an interval (end rates much larger than the phase step) is refused.  Knots
whose ``u_j`` is a break of the base gait are the re-timed gait's breaks.  The metric module
builds the map that makes the metric speed constant
(:func:`geoswim.kinematic.metric.constant_speed`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from geoswim.core.errors import GeoswimError
from geoswim.core.validate import positive
from geoswim.gaits.base import Gait, check_gait, sample_times

__all__ = ["RetimedGait", "hermite_min_rate"]

Array = NDArray[np.float64]


def hermite_min_rate(h: Array, du: Array, r0: Array, r1: Array) -> Array:
    """The smallest ``u'(t)`` of each cubic Hermite piece (width ``h``, rise ``du``, end rates
    ``r0``, ``r1``): ``h u'(x) = (3 m0 + 3 m1 - 6 du) x^2 + (6 du - 4 m0 - 2 m1) x + m0`` with
    ``m = r h`` and ``x`` in ``[0, 1]``, a quadratic whose minimum is at an end or its
    vertex.  A positive minimum is what a monotone (never backwards) map needs."""
    m0, m1 = r0 * h, r1 * h
    a, b = 3 * m0 + 3 * m1 - 6 * du, 6 * du - 4 * m0 - 2 * m1
    lowest = np.minimum(m0, m1)
    with np.errstate(divide="ignore", invalid="ignore"):
        x = -b / (2 * a)
        inside = (a > 0) & (x > 0) & (x < 1)
        vertex = np.where(inside, m0 - b**2 / (4 * a), np.inf)
    return np.minimum(lowest, vertex) / h


@dataclass(frozen=True)
class RetimedGait:
    """``base`` traversed through the phase map of ``knots`` (J+1,) from 0 to ``period``,
    ``phase`` (J+1,) from 0 to ``base.period``, and per-interval end rates ``rate_start`` and
    ``rate_end`` (J,), all positive."""

    base: Gait
    knots: Array
    phase: Array
    rate_start: Array
    rate_end: Array
    name: str = "retimed"

    def __post_init__(self) -> None:
        check_gait(self.base)
        t, u, d0, d1 = (
            np.asarray(v, dtype=float)
            for v in (self.knots, self.phase, self.rate_start, self.rate_end)
        )
        J = t.size - 1
        if J < 1 or u.shape != t.shape or d0.shape != (J,) or d1.shape != (J,):
            raise GeoswimError(
                "a re-timed gait needs J+1 knots and phases and J start and end rates"
            )
        arrays = np.concatenate([t, u, d0, d1])
        if not np.all(np.isfinite(arrays)):
            raise GeoswimError("re-timing knots, phases and rates must be finite")
        if t[0] != 0 or np.any(np.diff(t) <= 0) or u[0] != 0 or np.any(np.diff(u) <= 0):
            raise GeoswimError("re-timing knots and phases must start at 0 and increase")
        if not np.isclose(u[-1], self.base.period, rtol=1e-12, atol=0):
            raise GeoswimError(
                f"the phase must end at the base gait's period {self.base.period:g}, got {u[-1]:g}"
            )
        if np.any(d0 <= 0) or np.any(d1 <= 0):
            raise GeoswimError("re-timing rates must be positive (the loop never stops)")
        k = np.flatnonzero(hermite_min_rate(np.diff(t), np.diff(u), d0, d1) <= 0)
        if k.size:
            raise GeoswimError(
                f"the re-timing map runs backwards between knots {k[0]} and {k[0] + 1}: its "
                "end rates are too large for the phase step (add knots there)"
            )
        for name, v in (("knots", t), ("phase", u), ("rate_start", d0), ("rate_end", d1)):
            object.__setattr__(self, name, v)

    @property
    def period(self) -> float:
        return float(self.knots[-1])

    @property
    def n(self) -> int:
        return self.base.n

    @property
    def breaks(self) -> Array:
        b = np.mod(np.asarray(self.base.breaks, dtype=float), self.base.period)
        hit = np.isclose(self.phase[:-1, None], b[None, :], rtol=0, atol=1e-12 * self.period)
        return self.knots[:-1][hit.any(axis=1)]

    @property
    def resolution(self) -> int:
        return max(self.base.resolution, 4 * (self.knots.size - 1))

    def _map(self, t: ArrayLike) -> tuple[Array, Array]:
        """``u(t)`` and ``u'(t)`` by cubic Hermite interpolation, periodic in t."""
        T, Tb = self.period, self.base.period
        t = np.asarray(t, dtype=float)
        cycles = np.floor(t / T)
        tm = t - cycles * T
        k = np.clip(np.searchsorted(self.knots, tm, side="right") - 1, 0, self.knots.size - 2)
        h = self.knots[k + 1] - self.knots[k]
        x = (tm - self.knots[k]) / h
        u0, u1 = self.phase[k], self.phase[k + 1]
        m0, m1 = self.rate_start[k] * h, self.rate_end[k] * h
        h00, h10, h01, h11 = (
            2 * x**3 - 3 * x**2 + 1,
            x**3 - 2 * x**2 + x,
            -2 * x**3 + 3 * x**2,
            (x**3 - x**2),
        )
        u = h00 * u0 + h10 * m0 + h01 * u1 + h11 * m1
        d = (
            (6 * x**2 - 6 * x) * (u0 - u1) + (3 * x**2 - 4 * x + 1) * m0 + (3 * x**2 - 2 * x) * m1
        ) / h
        return u + cycles * Tb, d

    def alpha(self, t: ArrayLike) -> Array:
        u, _ = self._map(t)
        return self.base.alpha(u)

    def alpha_dot(self, t: ArrayLike) -> Array:
        u, d = self._map(t)
        return self.base.alpha_dot(u) * d[..., None]

    def sample(self, n: int = 200) -> Array:
        return self.alpha(sample_times(self.period, self.breaks, n))

    def with_period(self, period: float) -> RetimedGait:
        """The same loop and speed profile in ``period`` seconds: with ``s = period / T``,
        ``u_s(t) = u(t / s)``, so the knots scale by ``s`` and the rates by ``1 / s``."""
        s = positive("period", period) / self.period
        return RetimedGait(
            self.base,
            self.knots * s,
            self.phase,
            self.rate_start / s,
            self.rate_end / s,
            self.name,
        )
