"""Geometric decoupling of the spring-free two-link swimmer (thesis Sec. 4.5.1, Eq. 4.19-4.22).

Without springs ``q' = G(theta) u`` (Eq. 4.18) splits into ``p' = P(theta) u`` (the rows
``x, y`` of ``G``; ``p`` is the free end of link 1) and ``theta' = H(theta) u`` (the angle
rows).  Where ``H`` is invertible, ``u = H^-1 theta'`` and ``p' = J(theta) theta'`` with
``J = P H^-1`` (Eq. 4.21).  For a closed loop ``c`` in the ``(theta1, theta2)`` plane,
Green's theorem gives, row by row (corrected Eq. 4.22)::

    Delta p = integral_0^T p' dt = oint_c J dtheta = + iint_S curl J dtheta1 dtheta2,
    curl J_r = d J_r2 / d theta1 - d J_r1 / d theta2,

``S`` the region the loop encloses *counter-clockwise* (signed by the winding number).  The
thesis prints ``p(T) = int p(t) dt`` (the integrand should be ``p'``) and a minus sign that
belongs only to clockwise loops.  Since ``p`` is a world-frame position (the group is
abelian), the formula is exact, not a small-loop approximation, as long as ``S`` avoids the
singular set.

Singular set.  ``H`` is the angle block of ``A^-1 Q_mag``; ``Q_mag`` has zero ``x, y`` rows,
so ``H = (A^-1)_{theta theta} Q_theta`` with ``Q_theta`` the rows ``(-M_iy, M_ix)`` of the
torques ``M_i x u``.  ``(A^-1)_{theta theta}`` is a principal block of a positive definite
matrix, hence invertible, and with ``M_i = |m_i| (cos phi_i, sin phi_i)``,
``phi_i = theta_i + delta_i``, ``delta_i = atan2(m_n_i, m_t_i)``::

    det H = det (A^-1)_{theta theta} * |m_1| |m_2| sin(phi_2 - phi_1),

so ``H`` is singular exactly where the *moments* are parallel,
``(theta1 + delta1) - (theta2 + delta2) = k pi`` (:func:`singular_distance`), and everywhere
if a moment is zero.  For tangential magnetisations (``delta = 0``) that is
``theta1 - theta2 = k pi``: the links are parallel and both torques are the same function of
one field component.
On ``theta1 = theta2`` ``J`` itself stays bounded (``P`` loses rank with ``H``; checked
numerically), so ``curl J`` is integrable across it and loops such as the ``u_trans`` limit
cycle, which crosses it, still obey Green's theorem.

The loop integrals are those of :mod:`geoswim.gaits.integrals`: the area integral uses the
cone ``(s, t) -> c0 + s (c(t) - c0)``, whose pull-back of ``curl J dtheta1 dtheta2`` is
``curl J * s (c - c0) x c'``: it equals the line integral for any loop (Stokes on the cone)
whenever the cone stays away from the singular set.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import xarray as xr
from numpy.typing import ArrayLike, NDArray

from geoswim.core.calculus import complex_step_jacobian
from geoswim.core.errors import GeoswimError
from geoswim.gaits import integrals as loops
from geoswim.gaits.base import Gait
from geoswim.magnetic import dynamics as dyn
from geoswim.magnetic.model import MagneticChain, NondimChain

__all__ = [
    "area_integral",
    "curl_J",
    "curl_map",
    "det_H",
    "line_integral",
    "moment_phases",
    "singular_distance",
    "split",
    "two_link",
]

Array = NDArray[np.float64]


def two_link(m1: float = 0.5, m2: float = 1.0) -> NondimChain:
    """The spring-free two-link chain of Sec. 4.3.1 (default ``m_t = (0.5, 1)``)."""
    nd = MagneticChain(m_t=(m1, m2), kappa=0.0).nondim()
    return nd


def _check_two_link(nd: NondimChain) -> None:
    if nd.n_links != 2 or np.any(nd.spring_ratio != 0):
        raise GeoswimError(
            "the decoupling J = P H^-1 is for the spring-free two-link "
            "swimmer (two links, kappa = 0)"
        )


def moment_phases(nd: NondimChain) -> Array:
    """``delta_i = atan2(m_n_i, m_t_i)``: link ``i``'s moment points along
    ``theta_i + delta_i``.  Refuses a zero moment (``H`` is then singular everywhere)."""
    _check_two_link(nd)
    if np.any(np.hypot(nd.mt, nd.mn) == 0):
        raise GeoswimError(
            f"every link needs a nonzero magnetic moment for the decoupling "
            f"J = P H^-1 (H is singular everywhere otherwise), got m_t = "
            f"{nd.mt.tolist()}, m_n = {nd.mn.tolist()}"
        )
    return np.arctan2(nd.mn, nd.mt)


def singular_distance(nd: NondimChain, theta: ArrayLike) -> Array:
    """Distance (rad) of ``(theta1 + delta1) - (theta2 + delta2)`` from the nearest multiple
    of ``pi``: the distance to the singular set of ``H``."""
    th = np.asarray(theta, dtype=float)
    dl = moment_phases(nd)
    d = np.mod(th[..., 0] + dl[0] - th[..., 1] - dl[1], math.pi)
    return np.minimum(d, math.pi - d)


def split(nd: NondimChain, theta: ArrayLike) -> tuple[NDArray[Any], NDArray[Any]]:
    """``P(theta)`` and ``H(theta)`` (each ``(..., 2, 2)``, Eq. 4.19-4.20), complex-safe."""
    _check_two_link(nd)
    G = dyn.angle_affine(nd, np.asarray(theta))[1]
    return G[..., :2, :], G[..., 2:, :]


def det_H(nd: NondimChain, theta: ArrayLike) -> Array:
    """``det H(theta)``; zero on the singular set."""
    return np.linalg.det(split(nd, np.asarray(theta, dtype=float))[1])


def J_matrix(nd: NondimChain, theta: ArrayLike) -> NDArray[Any]:
    """``J = P H^-1`` (Eq. 4.21c), ``(..., 2, 2)``: rows ``x, y``, columns ``theta1, theta2``."""
    P, H = split(nd, theta)
    try:
        Ht_inv_Pt = np.linalg.solve(np.swapaxes(H, -1, -2), np.swapaxes(P, -1, -2))
    except np.linalg.LinAlgError:
        raise GeoswimError(
            "J = P H^-1 is undefined on the singular set of H, where theta1 + delta1 - "
            "(theta2 + delta2) is a multiple of pi: keep the shapes off it"
        ) from None
    return np.swapaxes(Ht_inv_Pt, -1, -2)


def curl_J(nd: NondimChain, theta: ArrayLike) -> Array:
    """``curl J_r = dJ_r2/dtheta1 - dJ_r1/dtheta2`` for ``r = x, y`` (exact complex step),
    shape ``(..., 2)``."""
    dJ = complex_step_jacobian(lambda t: J_matrix(nd, t), theta)  # (..., r, column, variable)
    return dJ[..., :, 1, 0] - dJ[..., :, 0, 1]


def curl_map(nd: NondimChain, n: int = 181, lim: float = math.pi) -> xr.Dataset:
    """``curl J`` and ``det H`` on an ``n x n`` grid over ``[-lim, lim]^2`` (Fig. 4.8).

    Grid points closer than ``1e-9`` to the singular set are NaN.
    """
    g = np.linspace(-lim, lim, n)
    T1, T2 = np.meshgrid(g, g, indexing="ij")
    th = np.stack([T1, T2], axis=-1)
    sing = singular_distance(nd, th) < 1e-9
    th_safe = np.where(sing[..., None], th + 1e-3, th)
    c = curl_J(nd, th_safe)
    c[sing] = np.nan
    return xr.Dataset(
        {
            "curl_J": (
                ("theta1", "theta2", "component"),
                c,
                {"long_name": "curl J = dJ_r2/dtheta1 - dJ_r1/dtheta2", "units": "L/rad^2"},
            ),
            "det_H": (("theta1", "theta2"), det_H(nd, th_safe)),
        },
        coords={"theta1": g, "theta2": g, "component": ["x", "y"]},
        attrs={"m_t": nd.mt.tolist()},
    )


def line_integral(nd: NondimChain, theta: ArrayLike) -> Array:
    """``oint J dtheta`` along a closed loop sampled at ``M`` equal time steps ``theta (M, 2)``
    (endpoint not repeated), by :func:`geoswim.gaits.integrals.line_integral` on the loop's
    trigonometric interpolant.  The samples are unwrapped first, so a loop sampled with angles
    wrapped to one period (it crosses ``+-pi``) gives the same integral as the unwrapped loop
    (``J`` is ``2 pi``-periodic in both angles)."""
    th = np.unwrap(np.asarray(theta, dtype=float), axis=0)
    if np.any(np.abs(th[0] - th[-1]) > math.pi):
        raise GeoswimError("the sampled loop does not close: it winds around the torus")
    loop = loops.sampled_loop(th)
    return loops.line_integral(lambda x: J_matrix(nd, x).real, loop, n_t=th.shape[0])


def area_integral(
    nd: NondimChain,
    loop: Gait,
    n_s: int = 24,
    n_t: int = 256,
    centre: ArrayLike | None = None,
) -> Array:
    """``iint_S curl J`` over the region a loop (a gait in ``(theta1, theta2)``) encloses,
    signed by its winding number (positive counter-clockwise), by
    :func:`geoswim.gaits.integrals.area_integral` (Gauss-Legendre in the cone coordinate,
    periodic trapezoid in time); points on the singular set are nudged off it."""

    def curl(pts: Array) -> Array:
        pts = np.where(singular_distance(nd, pts)[..., None] < 1e-9, pts + 1e-7, pts)
        return curl_J(nd, pts)

    return loops.area_integral(curl, loop, n_t=n_t, n_s=n_s, centre=centre)
