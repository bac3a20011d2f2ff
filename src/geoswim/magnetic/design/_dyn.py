"""Complex-safe evaluation of the magneto-elastic dynamics, for exact (complex-step) derivatives.

The equations are those of :mod:`geoswim.magnetic.dynamics` (virtual power,
``A(theta) q' = Q_mag(theta, u) - dU/dq``), rewritten so that complex angles stay complex:
``F(theta + i h e_k)`` then gives ``dF/dtheta_k = Im F / h`` to machine precision
(Squire & Trapp 1998) for ``h = 1e-30``.  Positions do not enter (the field is uniform), so
everything is a function of the link angles ``theta`` only.  ``tests/test_magdesign_*``
check this module against :func:`geoswim.magnetic.dynamics.control_affine`.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..model import NondimChain

__all__ = ["STEP", "affine", "jacobian", "resistance", "state_rates"]

STEP = 1e-30


def resistance(nd: NondimChain, theta: ArrayLike) -> NDArray:
    """Generalised resistance ``A(theta) = sum_i J_i^T K_i J_i`` (+ cargo), ``(..., N+2, N+2)``."""
    th = np.asarray(theta)
    N = nd.n_links
    c, s = np.cos(th), np.sin(th)
    ell, ct, cn = nd.ell, nd.ct, nd.cn
    lead = th.shape[:-1]
    A = np.zeros((*lead, N + 2, N + 2), dtype=np.result_type(th, float))
    nvec = np.stack([-s, c], axis=-1) * ell[:, None]
    for i in range(N):
        K = np.zeros((*lead, 3, 3), dtype=A.dtype)
        ci, si = c[..., i], s[..., i]
        K[..., 0, 0] = ell[i] * (ct[i] * ci * ci + cn[i] * si * si)
        K[..., 1, 1] = ell[i] * (ct[i] * si * si + cn[i] * ci * ci)
        K[..., 0, 1] = K[..., 1, 0] = ell[i] * (ct[i] - cn[i]) * ci * si
        K[..., 0, 2] = K[..., 2, 0] = -cn[i] * ell[i] ** 2 / 2 * si
        K[..., 1, 2] = K[..., 2, 1] = cn[i] * ell[i] ** 2 / 2 * ci
        K[..., 2, 2] = cn[i] * ell[i] ** 3 / 3
        J = np.zeros((*lead, 3, N + 2), dtype=A.dtype)
        J[..., 0, 0] = J[..., 1, 1] = 1.0
        for j in range(i):
            J[..., :2, 2 + j] = nvec[..., j, :]
        J[..., 2, 2 + i] = 1.0
        A = A + np.einsum("...ba,...bc,...cd->...ad", J, K, J)
    if nd.cargo_end:
        a = nd.cargo_drag[2]
        n = np.stack([-s, c], axis=-1)
        Jc = np.zeros((*lead, 2, N + 2), dtype=A.dtype)
        Jc[..., 0, 0] = Jc[..., 1, 1] = 1.0
        if nd.cargo_end == 1:
            Jc[..., :, 2] = -a * n[..., 0, :]
            k = 0
        else:
            for j in range(N - 1):
                Jc[..., :, 2 + j] = ell[j] * n[..., j, :]
            Jc[..., :, 2 + N - 1] = (ell[-1] + a) * n[..., -1, :]
            k = N - 1
        A = A + nd.cargo_drag[0] * np.einsum("...ba,...bc->...ac", Jc, Jc)
        A[..., 2 + k, 2 + k] += nd.cargo_drag[1]
    return A


def _forces(nd: NondimChain, theta: NDArray) -> NDArray:
    """Columns ``[-dU/dq, Q_Bx, Q_By]`` of the generalised forces, ``(..., N+2, 3)``."""
    th = theta
    N = nd.n_links
    c, s = np.cos(th), np.sin(th)
    Mx = nd.mt * c - nd.mn * s
    My = nd.mt * s + nd.mn * c
    Q = np.zeros((*th.shape[:-1], N + 2, 3), dtype=np.result_type(th, float))
    if N > 1:
        tau = nd.alpha[1:] * (np.diff(th, axis=-1) - nd.rest[1:])
        Q[..., 3:, 0] -= tau
        Q[..., 2:-1, 0] += tau
    Q[..., 2:, 1] = -My
    Q[..., 2:, 2] = Mx
    return Q


def affine(nd: NondimChain, theta: ArrayLike) -> tuple[NDArray, NDArray]:
    """Drift ``f(theta)`` ``(..., N+2)`` and input matrix ``G(theta)`` ``(..., N+2, 2)``
    (Eq. 4.3), complex-safe."""
    th = np.asarray(theta)
    sol = np.linalg.solve(resistance(nd, th), _forces(nd, th))
    return sol[..., 0], sol[..., 1:]


def state_rates(nd: NondimChain, theta: ArrayLike, u: ArrayLike) -> NDArray:
    """``q' = f(theta) + G(theta) u`` (complex-safe), ``(..., N+2)``."""
    f, G = affine(nd, theta)
    return f + np.einsum("...ab,...b->...a", G, np.asarray(u))


def jacobian(fun, theta: ArrayLike) -> NDArray:
    """Exact ``d fun / d theta`` by complex step: shape ``fun(theta).shape + (N,)``.

    ``fun`` must be batched over leading axes of ``theta``: all ``N`` steps go in one call.
    """
    th = np.asarray(theta, dtype=float)
    N = th.shape[-1]
    out = np.imag(fun(th + 1j * STEP * np.eye(N))) / STEP  # (N, ...)
    return np.moveaxis(out, 0, -1)
