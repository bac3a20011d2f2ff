"""Minimum-perturbation ("optimal") body coordinates for planar swimmers.

Hatton, Choset and co-workers (Hatton & Choset 2011; Hatton, Eldering & Choset 2013) choose
the body frame ``h = g beta(alpha)``, a shape-dependent offset ``beta = Trans(b_x, b_y)
Rot(b_theta)`` of the reference-link frame, that makes the connection as small as possible,
so that the body-velocity integral ``-oint A^beta dalpha`` predicts the net displacement of
``h`` well even for large gaits.  Differentiating ``h = g beta``,

    xi_h = Ad_{beta^-1} xi + (beta^-1 d beta)^vee   =>
    A^beta_i = Ad_{beta^-1} A_i - (beta^-1 d beta / d alpha_i)^vee,
    (beta^-1 d beta / d alpha_i)^vee = (R(b_theta)^T d p / d alpha_i,  d b_theta / d alpha_i).

To first order in ``b`` this is ``A^beta = A - grad b`` per component, and minimising
``iint |A - grad b|^2`` over the shape domain ``Omega`` gives the Poisson problem

    lap b = div A  in Omega,     d b / d n = A . n  on its boundary

(the curl-free part of ``A`` is removed: the Helmholtz-Hodge decomposition).  geoswim solves
its discrete counterpart exactly: ``b`` on the nodes of a grid, ``A`` at edge midpoints,
``sum_edges (Delta b / h - A_edge)^2`` minimised by sparse least squares (which carries the
natural Neumann condition), gauge ``b = 0`` at the domain centre (the new frame coincides with
the reference link there).  ``b`` is then interpolated by bicubic splines and ``A^beta`` is
evaluated with the exact (nonlinear) frame change above.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
from numpy.typing import ArrayLike, NDArray
from scipy.interpolate import RectBivariateSpline
from scipy.sparse.linalg import spsolve

from geoswim.core.errors import GeoswimError
from geoswim.core.lie import SE2
from geoswim.gaits import FourierGait
from geoswim.kinematic.bodies import LinkChain
from geoswim.kinematic.connection import local_connection
from geoswim.kinematic.geometry.curvature import Domain
from geoswim.kinematic.simulate import simulate_gait

__all__ = ["OptimalCoordinates", "optimal_coordinates"]

Array = NDArray[np.float64]


def _gradient_ops(n: int, h1: float, h2: float) -> tuple[sp.csr_matrix, sp.csr_matrix]:
    """Forward differences along alpha_1 and alpha_2 on an n x n node grid (C order)."""
    D = sp.diags([-np.ones(n - 1), np.ones(n - 1)], [0, 1], shape=(n - 1, n))
    eye = sp.identity(n)
    return (sp.kron(D, eye) / h1).tocsr(), (sp.kron(eye, D) / h2).tocsr()


@dataclass
class OptimalCoordinates:
    """The frame offset ``beta(alpha)`` of the minimum-perturbation coordinates of a planar
    chain, on the box ``domain``.  ``b`` holds ``(b_x, b_y, b_theta)`` on the grid nodes."""

    chain: LinkChain
    alpha1: Array
    alpha2: Array
    b: Array
    domain: tuple[tuple[float, float], tuple[float, float]]

    def __post_init__(self) -> None:
        self._splines = [
            RectBivariateSpline(self.alpha1, self.alpha2, self.b[..., k]) for k in range(3)
        ]

    def _inside(self, alpha: Array) -> None:
        (l1, h1), (l2, h2) = self.domain
        if (
            np.any(alpha[..., 0] < l1)
            or np.any(alpha[..., 0] > h1)
            or np.any(alpha[..., 1] < l2)
            or np.any(alpha[..., 1] > h2)
        ):
            raise GeoswimError(
                f"shapes leave the optimal-coordinates domain {self.domain}: solve on a "
                "larger domain or use a smaller gait"
            )

    def offset(self, alpha: ArrayLike, dx: int = 0, dy: int = 0) -> Array:
        """``b(alpha)`` or its partial derivative of order ``(dx, dy)``; shape (..., 3)."""
        a = np.asarray(alpha, dtype=float)
        self._inside(a)
        return np.stack([s.ev(a[..., 0], a[..., 1], dx=dx, dy=dy) for s in self._splines], -1)

    def frame(self, alpha: ArrayLike) -> Array:
        """``beta(alpha) = Trans(b_x, b_y) Rot(b_theta)`` as 3x3 matrices."""
        b = self.offset(alpha)
        return SE2.from_xytheta(b[..., 0], b[..., 1], b[..., 2])

    def connection(self, alpha: ArrayLike) -> Array:
        """``A^beta(alpha)``, shape (..., 3, 2) (exact frame change, module docstring)."""
        a = np.asarray(alpha, dtype=float)
        A = local_connection(self.chain, a, check=False)
        beta = self.frame(a)
        Ad = SE2.Ad(SE2.inverse(beta))
        Rt = np.swapaxes(beta[..., :2, :2], -1, -2)
        cols = []
        for i, (dx, dy) in enumerate(((1, 0), (0, 1))):
            db = self.offset(a, dx, dy)
            corr = np.concatenate([np.einsum("...ij,...j->...i", Rt, db[..., :2]), db[..., 2:]], -1)
            cols.append(np.einsum("...ij,...j->...i", Ad, A[..., i]) - corr)
        return np.stack(cols, -1)

    def bvi(self, gait: FourierGait, n_t: int = 512) -> Array:
        """``-oint A^beta dalpha`` (= ``-iint curl A^beta`` by Stokes): the first-order
        prediction of the net motion of the optimal frame per cycle."""
        t = gait.period * np.arange(n_t) / n_t
        A = self.connection(gait.alpha(t))
        return -np.einsum("tij,tj->i", A, gait.alpha_dot(t)) * gait.period / n_t

    def simulated(self, gait: FourierGait, steps_per_cycle: int = 400) -> Array:
        """Net motion of the optimal frame over one cycle, ``beta_0^-1 g(T) beta_0`` as
        ``(x, y, theta)``, ``beta_0 = beta(alpha(0))``, from a simulation of the chain."""
        traj = simulate_gait(self.chain, gait, cycles=1, steps_per_cycle=steps_per_cycle)
        b0 = self.frame(gait.alpha(0.0))
        return SE2.to_xytheta(SE2.inverse(b0) @ traj.g[-1] @ b0)


def optimal_coordinates(
    chain: LinkChain, n: int = 81, *, domain: Domain = ((-2.5, 2.5), (-2.5, 2.5))
) -> OptimalCoordinates:
    """Minimum-perturbation coordinates of a planar two-joint chain on the box ``domain``
    (node grid ``n`` x ``n``, ``n`` odd so that the centre is a node)."""
    if not chain.planar or chain.n_joints != 2:
        raise GeoswimError("optimal coordinates are implemented for planar two-joint chains")
    if n < 5 or n % 2 == 0:
        raise GeoswimError(f"use an odd grid of at least 5 nodes per axis, got {n}")
    (l1, u1), (l2, u2) = domain
    if not (u1 > l1 and u2 > l2):
        raise GeoswimError(f"domain bounds must satisfy lo < hi, got {domain}")
    a1 = np.linspace(l1, u1, n)
    a2 = np.linspace(l2, u2, n)
    h1, h2 = a1[1] - a1[0], a2[1] - a2[0]
    # A_1 at the midpoints of alpha_1 edges, A_2 at those of alpha_2 edges.
    m1 = np.stack(np.meshgrid((a1[:-1] + a1[1:]) / 2, a2, indexing="ij"), -1)
    m2 = np.stack(np.meshgrid(a1, (a2[:-1] + a2[1:]) / 2, indexing="ij"), -1)
    e1 = local_connection(chain, m1, check=False)[..., 0].reshape(-1, 3)
    e2 = local_connection(chain, m2, check=False)[..., 1].reshape(-1, 3)
    G1, G2 = _gradient_ops(n, h1, h2)
    G = sp.vstack([G1, G2]).tocsr()
    keep = np.ones(n * n, dtype=bool)
    keep[(n // 2) * n + n // 2] = False  # gauge: b = 0 at the centre node
    Gk = G[:, keep]
    N = (Gk.T @ Gk).tocsc()
    b = np.zeros((n * n, 3))
    for k in range(3):
        b[keep, k] = spsolve(N, Gk.T @ np.concatenate([e1[:, k], e2[:, k]]))
    return OptimalCoordinates(chain, a1, a2, b.reshape(n, n, 3), ((l1, u1), (l2, u2)))
