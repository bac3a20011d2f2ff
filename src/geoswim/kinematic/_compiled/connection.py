"""The local connection ``A(alpha)`` of a link chain, compiled with numba.

The same mathematics as :mod:`geoswim.kinematic.connection`, written as loops over small
fixed-size arrays so that one evaluation allocates nothing.  With ``P_i = g_{r,i}`` the pose
of link i in the body frame and ``Ad_i = Ad_{P_i^-1}``, the per-link resistance pulled back to
the body frame is ``M_i = Ad_i^T R_i Ad_i``.  Joint k's twist in the body frame is ``zeta_k =
Ad_{P_{k+1}} eta_k`` (``eta_k`` from :meth:`~geoswim.kinematic.bodies.LinkChain.joint_twists`),
and link i's Jacobian column k is ``J_ik = +-Ad_i zeta_k`` (``+`` for ``r <= k < i``, ``-`` for
``i <= k < r``).  Hence

    omega_xi = sum_i M_i,
    omega_alpha[:, k] = +(sum_{i > k} M_i) zeta_k   (k >= r),
                        -(sum_{i <= k} M_i) zeta_k  (k < r),
    A = omega_xi^-1 omega_alpha,

restricted to the rows/columns (x, y, theta) for planar chains; ``xi = -A alpha_dot``.
Joint rotations use :func:`geoswim.core.lie_kernels.rotation_about`.
"""

from __future__ import annotations

import numpy as np
from numba import prange
from numpy.typing import ArrayLike, NDArray

from geoswim.core.errors import GeoswimError
from geoswim.core.jit import njit
from geoswim.core.lie_kernels import rotation_about
from geoswim.kinematic._compiled.chains import PLANAR, ChainArrays, PackableChain, check_chains

__all__ = ["chain_connection", "chain_fields", "local_connection", "work_size"]

Array = NDArray[np.float64]


@njit(cache=True)
def _ad_of(Rm, p, Ad):
    """``Ad_g = [[R, [p]_x R], [0, R]]`` for ``g = (R, p)``."""
    for i in range(6):
        for j in range(6):
            Ad[i, j] = 0.0
    for i in range(3):
        for j in range(3):
            Ad[i, j] = Rm[i, j]
            Ad[3 + i, 3 + j] = Rm[i, j]
    for j in range(3):
        # ([p]_x R)[:, j] = p x R[:, j]
        Ad[0, 3 + j] = p[1] * Rm[2, j] - p[2] * Rm[1, j]
        Ad[1, 3 + j] = p[2] * Rm[0, j] - p[0] * Rm[2, j]
        Ad[2, 3 + j] = p[0] * Rm[1, j] - p[1] * Rm[0, j]


@njit(cache=True)
def _solve(M, B, d, m, X):
    """``X = M^-1 B`` for ``M (d, d)``, ``B (d, m)`` by Gaussian elimination with partial
    pivoting (``M`` and ``B`` are overwritten)."""
    for col in range(d):
        piv = col
        big = abs(M[col, col])
        for r in range(col + 1, d):
            if abs(M[r, col]) > big:
                big = abs(M[r, col])
                piv = r
        if piv != col:
            for c in range(d):
                M[col, c], M[piv, c] = M[piv, c], M[col, c]
            for c in range(m):
                B[col, c], B[piv, c] = B[piv, c], B[col, c]
        for r in range(col + 1, d):
            f = M[r, col] / M[col, col]
            for c in range(col, d):
                M[r, c] -= f * M[col, c]
            for c in range(m):
                B[r, c] -= f * B[col, c]
    for r in range(d - 1, -1, -1):
        for c in range(m):
            acc = B[r, c]
            for k in range(r + 1, d):
                acc -= M[r, k] * X[k, c]
            X[r, c] = acc / M[r, r]


@njit(cache=True)
def chain_connection(alpha, L, e, axes, offs, res, eta, ref, planar, A, W):
    """``A(alpha)`` of one chain into ``A (d, n_joints)``; ``W`` is scratch of
    ``work_size(n_links)`` floats."""
    nl = L.size
    nj = nl - 1
    o = 0
    PR = W[o : o + nl * 9].reshape((nl, 3, 3))  # link rotations in the body frame
    o += nl * 9
    Pp = W[o : o + nl * 3].reshape((nl, 3))  # link positions
    o += nl * 3
    M = W[o : o + nl * 36].reshape((nl, 6, 6))  # Ad_i^T R_i Ad_i
    o += nl * 36
    Rm = W[o : o + 9].reshape((3, 3))
    o += 9
    tmp = W[o : o + 3]
    o += 3
    Ad = W[o : o + 36].reshape((6, 6))
    o += 36
    T6 = W[o : o + 36].reshape((6, 6))
    o += 36
    S = W[o : o + 36].reshape((6, 6))
    o += 36
    OX = W[o : o + 36].reshape((6, 6))
    o += 36
    OA = W[o : o + 6 * nj].reshape((6, nj))
    o += 6 * nj
    zeta = W[o : o + 6]
    o += 6
    Pk = W[o : o + 9].reshape((3, 3))
    # poses: P_r = I; outward  P_i = P_{i-1} g_{i-1,i};  inward  P_i = P_{i+1} g_{i,i+1}^-1
    for a in range(3):
        for b in range(3):
            PR[ref, a, b] = 1.0 if a == b else 0.0
        Pp[ref, a] = 0.0
    for i in range(ref + 1, nl):
        j = i - 1
        rotation_about(axes[j], alpha[j] - offs[j], Rm)
        # g_{j,j+1} = (Rm, L_j/2 e + Rm L_{j+1}/2 e)
        for a in range(3):
            acc = 0.5 * L[j] * e[a]
            for b in range(3):
                acc += Rm[a, b] * 0.5 * L[j + 1] * e[b]
            tmp[a] = acc
        for a in range(3):
            acc = Pp[j, a]
            for b in range(3):
                acc += PR[j, a, b] * tmp[b]
                s = 0.0
                for c in range(3):
                    s += PR[j, a, c] * Rm[c, b]
                PR[i, a, b] = s
            Pp[i, a] = acc
    for i in range(ref - 1, -1, -1):
        j = i
        rotation_about(axes[j], alpha[j] - offs[j], Rm)
        # g^-1 = (Rm^T, -Rm^T t) with t = L_j/2 e + Rm L_{j+1}/2 e,
        # so -Rm^T t = -Rm^T L_j/2 e - L_{j+1}/2 e
        for a in range(3):
            acc = -0.5 * L[j + 1] * e[a]
            for b in range(3):
                acc -= Rm[b, a] * 0.5 * L[j] * e[b]
            tmp[a] = acc
        for a in range(3):
            acc = Pp[i + 1, a]
            for b in range(3):
                acc += PR[i + 1, a, b] * tmp[b]
                s = 0.0
                for c in range(3):
                    s += PR[i + 1, a, c] * Rm[b, c]
                PR[i, a, b] = s
            Pp[i, a] = acc
    # M_i = Ad_i^T R_i Ad_i with Ad_i = Ad_{P_i^-1}, P_i^-1 = (P^T, -P^T p)
    for i in range(nl):
        for a in range(3):
            acc = 0.0
            for b in range(3):
                Rm[a, b] = PR[i, b, a]
                acc -= PR[i, b, a] * Pp[i, b]
            tmp[a] = acc
        _ad_of(Rm, tmp, Ad)
        for a in range(6):
            for b in range(6):
                acc = 0.0
                for c in range(6):
                    acc += res[i, a, c] * Ad[c, b]
                T6[a, b] = acc
        for a in range(6):
            for b in range(6):
                acc = 0.0
                for c in range(6):
                    acc += Ad[c, a] * T6[c, b]
                M[i, a, b] = acc
    for a in range(6):
        for b in range(6):
            acc = 0.0
            for i in range(nl):
                acc += M[i, a, b]
            OX[a, b] = acc
    for k in range(nj):
        # zeta_k = Ad_{P_{k+1}} eta_k
        for a in range(3):
            for b in range(3):
                Pk[a, b] = PR[k + 1, a, b]
        _ad_of(Pk, Pp[k + 1], Ad)
        for a in range(6):
            acc = 0.0
            for b in range(6):
                acc += Ad[a, b] * eta[k, b]
            zeta[a] = acc
        for a in range(6):
            for b in range(6):
                S[a, b] = 0.0
        if k >= ref:
            sign = 1.0
            lo, hi = k + 1, nl
        else:
            sign = -1.0
            lo, hi = 0, k + 1
        for i in range(lo, hi):
            for a in range(6):
                for b in range(6):
                    S[a, b] += M[i, a, b]
        for a in range(6):
            acc = 0.0
            for b in range(6):
                acc += S[a, b] * zeta[b]
            OA[a, k] = sign * acc
    if planar:
        for a in range(3):
            for b in range(3):
                T6[a, b] = OX[PLANAR[a], PLANAR[b]]
            for k in range(nj):
                S[a, k] = OA[PLANAR[a], k]
        _solve(T6, S, 3, nj, A)
    else:
        _solve(OX, OA, 6, nj, A)


@njit(cache=True)
def work_size(n_links: int) -> int:
    """Floats of scratch :func:`chain_connection` needs for a chain of ``n_links`` links."""
    nj = n_links - 1
    return n_links * 48 + 9 + 3 + 4 * 36 + 6 * nj + 6 + 9


@njit(cache=True)
def chain_fields(chains):
    """The packed chains' fields in :func:`chain_connection`'s order, unpacked once by each
    batch kernel: ``(L, e, axes, offs, res, eta, ref, planar)``."""
    return (
        chains.lengths,
        chains.link_axis,
        chains.axes,
        chains.offsets,
        chains.res,
        chains.eta,
        chains.reference,
        chains.planar,
    )


@njit(cache=True, parallel=True)
def _connection_many(chains, alpha, ci, wsize, out):
    """``out[b] = A(alpha[b])`` of chain ``ci[b]``, in parallel (complex ``alpha`` and
    ``out`` for the complex step)."""
    L, e, axes, offs, res, eta, ref, planar = chain_fields(chains)
    for b in prange(alpha.shape[0]):
        c = ci[b]
        W = np.empty(wsize, dtype=out.dtype)
        chain_connection(
            alpha[b], L[c], e[c], axes[c], offs[c], res[c], eta[c], ref, planar, out[b], W
        )


def local_connection(chain: PackableChain | ChainArrays, alpha: ArrayLike) -> Array:
    """``A(alpha)`` compiled; same shape and meaning as :func:`geoswim.kinematic.connection.
    local_connection`: ``(..., group_dim, n_joints)`` with ``xi = -A alpha_dot``.  Complex
    ``alpha`` gives complex ``A``, analytic in it: the complex step
    (:mod:`geoswim.core.calculus`) differentiates it exactly."""
    ca = check_chains(chain) if isinstance(chain, tuple) else ChainArrays.pack(chain)
    a = np.asarray(alpha, dtype=complex if np.iscomplexobj(alpha) else float)
    nj = ca.offsets.shape[1]
    if a.shape[-1:] != (nj,):
        raise GeoswimError(f"the chain has {nj} shape variables, got shape {a.shape}")
    flat = np.ascontiguousarray(a.reshape(-1, nj))
    d = ca.group_dim
    out = np.empty((flat.shape[0], d, nj), dtype=a.dtype)
    ci = np.zeros(flat.shape[0], dtype=np.int64)
    _connection_many(ca, flat, ci, work_size(ca.lengths.shape[1]), out)
    return out.reshape(*a.shape[:-1], d, nj)


# -- Magnus reconstruction -------------------------------------------------------------------
