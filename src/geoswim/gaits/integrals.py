"""Integrals over closed loops in shape space, shared by both families.

The body-velocity integrals of the internally actuated swimmers (thesis Eq. 3.16-3.18) and the
geometric decoupling of the magnetic two-link swimmer (Eq. 4.22) both need, for a gait
``c(t)`` of period ``T`` in ``n`` shape variables,

    line integral     oint_gamma F dc = int_0^T F(c(t)) c'(t) dt,
    surface integral  iint_S K  over the cone S from a base shape c0 to the loop,
    area integral     iint w(x) f(x) dx  (n = 2: w the winding number of gamma about x).

The cone ``sigma(s, t) = c0 + s (c(t) - c0)``, ``s in [0, 1]``, has the gait as its boundary,
so for a 2-form ``K`` (an antisymmetric matrix per component)

    iint_S K = int_0^T int_0^1 (c(t) - c0)^T K(sigma) c'(t) s ds dt;

with two variables a density ``f`` is the 2-form ``[[0, f], [-f, 0]]`` and the cone covers the
loop's region with its winding number whatever ``c0`` (figure-eights: +1 and -1 lobes).  The
``t`` integrals use :func:`geoswim.gaits.period_quadrature` (the periodic trapezoid rule,
spectrally accurate for smooth loops; Gauss-Legendre between the corners of polygons), the
``s`` integral Gauss-Legendre.  The region is never built.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from numpy.typing import ArrayLike, NDArray

from geoswim.core.errors import GeoswimError
from geoswim.core.validate import finite_array, integer
from geoswim.gaits.base import Gait, period_quadrature
from geoswim.gaits.fourier import FourierGait

__all__ = ["area_integral", "line_integral", "loop_mean", "sampled_loop", "surface_integral"]

Array = NDArray[np.float64]


def loop_mean(loop: Gait, n_t: int = 256) -> Array:
    """The time average of the loop's shape, ``(1/T) int_0^T c dt``, shape ``(n,)``."""
    t, w = period_quadrature(loop, n_t)
    return np.einsum("t,ti->i", w, loop.alpha(t)) / loop.period


def line_integral(field: Callable[[Array], ArrayLike], loop: Gait, n_t: int = 256) -> Array:
    """``oint F dc`` for a matrix field ``F(x)`` of shape ``(..., r, n)`` at points
    ``x (..., n)``; shape ``(r,)``.  ``n_t``: quadrature nodes over the period."""
    t, w = period_quadrature(loop, n_t)
    F = np.asarray(field(loop.alpha(t)))
    return np.einsum("tij,tj,t->i", F, loop.alpha_dot(t), w).real


def surface_integral(
    form: Callable[[Array], ArrayLike],
    loop: Gait,
    *,
    n_t: int = 256,
    n_s: int = 24,
    base: ArrayLike | None = None,
) -> Array:
    """``iint_S K`` of a 2-form ``K(x)`` of shape ``(..., r, n, n)`` over the cone from
    ``base`` (default: :func:`loop_mean`) to ``loop``; shape ``(r,)``."""
    c = loop_mean(loop, n_t) if base is None else np.asarray(base, dtype=float)
    t, w_t = period_quadrature(loop, n_t)
    a = np.asarray(loop.alpha(t), dtype=float)
    ad = np.asarray(loop.alpha_dot(t), dtype=float)
    x, w = np.polynomial.legendre.leggauss(n_s)
    s = (x + 1) / 2  # nodes on [0, 1], weights w / 2
    pts = c + (a - c)[:, None, :] * s[None, :, None]
    K = np.asarray(form(pts))  # (t, s, r, n, n)
    integrand = np.einsum("tj,tsajk,tk->tsa", a - c, K, ad)
    return np.einsum("tsa,s,t->a", integrand, s * w / 2, w_t)


def area_integral(
    f: Callable[[Array], ArrayLike],
    loop: Gait,
    *,
    n_t: int = 256,
    n_s: int = 24,
    centre: ArrayLike | None = None,
) -> Array:
    """``iint w f`` of a density ``f(x)`` of shape ``(..., r)`` over the region of a
    two-variable loop, each point weighted by its winding number (positive
    counter-clockwise); shape ``(r,)``.  ``centre``: the cone's apex (default
    :func:`loop_mean`)."""
    if loop.n != 2:
        raise GeoswimError(f"loop {loop.name!r} has {loop.n} variables; an area integral needs 2")

    def two_form(pts: Array) -> Array:
        v = np.asarray(f(pts))
        K = np.zeros((*v.shape, 2, 2), dtype=v.dtype)
        K[..., 0, 1], K[..., 1, 0] = v, -v
        return K

    return surface_integral(two_form, loop, n_t=n_t, n_s=n_s, base=centre)


def sampled_loop(points: ArrayLike, period: float = 1.0, order: int | None = None) -> FourierGait:
    """The trigonometric interpolant of a closed loop sampled at ``M`` equal time steps
    (``points (M, 2)``, endpoint not repeated), as a gait of ``order`` harmonics (default:
    all that ``M`` samples resolve, ``(M - 1) // 2``: an even ``M``'s Nyquist term has no
    phase and is left out)."""
    th = finite_array("points", points, shape=(None, None))
    M = th.shape[0]
    top = (M - 1) // 2
    if top < 1:
        raise GeoswimError(f"a sampled loop needs at least 3 points, got {M}")
    K = top if order is None else integer("order", order, minimum=1)
    if top < K:
        raise GeoswimError(
            f"order {K} is more harmonics than {M} samples resolve: at most {top} (or more samples)"
        )
    Z = np.fft.rfft(th, axis=0) / M
    return FourierGait(
        Z[0].real, (2 * Z[1 : K + 1].real).T, (-2 * Z[1 : K + 1].imag).T, period, "sampled loop"
    )
