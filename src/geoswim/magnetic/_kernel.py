"""Compiled, allocation-free right-hand side for uniform fields (numba, cached).

Same equations as :mod:`.dynamics` (``A(theta) q' = Q_mag - dU/dq``), written as loops over
preallocated work arrays.  Packed parameters ``P`` (see ``NondimChain.packed``):
``ell, ct, cn, mt, mn, alpha, rest`` (``N`` each) then ``cargo_end, zeta_t, zeta_r, a``.

Field segments ``seg[k] = (t_start, ax, ay, bx, by, omega, phx, phy, phi0, w_rot)`` encode
``B(t) = R(phi0 + w_rot t) (a + b * sin(omega t + ph))`` componentwise (Eq. 4.9-4.10).
"""

from __future__ import annotations

import math

from numba import njit

SEG_COLS = 10


@njit(cache=True)
def field_at(t, seg, k):
    """``(Bx, By)`` of segment ``k`` at time ``t``."""
    ang = seg[k, 8] + seg[k, 9] * t
    ux = seg[k, 1] + seg[k, 3] * math.sin(seg[k, 5] * t + seg[k, 6])
    uy = seg[k, 2] + seg[k, 4] * math.sin(seg[k, 5] * t + seg[k, 7])
    c = math.cos(ang)
    s = math.sin(ang)
    return c * ux - s * uy, s * ux + c * uy


@njit(cache=True)
def _add_jkj(A, ja, jb, K, wa, wb):
    """``A[wa, wb] += ja^T K jb`` for 3-vectors ``ja, jb``."""
    acc = 0.0
    for r in range(3):
        tmp = 0.0
        for c in range(3):
            tmp += K[r, c] * jb[c]
        acc += ja[r] * tmp
    A[wa, wb] += acc


@njit(cache=True)
def rates_uniform(q, bx, by, P, N, A, Q, W, out):
    """``out = q'`` for the uniform field ``(bx, by)``; ``A (n, n)``, ``Q (n)``, ``W (N+5, 3)``.

    ``W`` rows ``0..N-1`` hold ``l_j n_j``; rows ``N..N+2`` the link resistance ``K`` and rows
    ``N+3, N+4`` two Jacobian columns (views, no allocation).  Solves the SPD system by an
    in-place Cholesky factorisation.
    """
    n = N + 2
    for i in range(n):
        Q[i] = 0.0
        for j in range(n):
            A[i, j] = 0.0
    for j in range(N):
        th = q[2 + j]
        W[j, 0] = -P[j] * math.sin(th)
        W[j, 1] = P[j] * math.cos(th)
    K = W[N : N + 3]
    ja = W[N + 3]
    jb = W[N + 4]
    for i in range(N):
        th = q[2 + i]
        c = math.cos(th)
        s = math.sin(th)
        ell = P[i]
        ct = P[N + i]
        cn = P[2 * N + i]
        K[0, 0] = ell * (ct * c * c + cn * s * s)
        K[1, 1] = ell * (ct * s * s + cn * c * c)
        K[0, 1] = ell * (ct - cn) * c * s
        K[1, 0] = K[0, 1]
        K[0, 2] = -cn * ell * ell / 2 * s
        K[2, 0] = K[0, 2]
        K[1, 2] = cn * ell * ell / 2 * c
        K[2, 1] = K[1, 2]
        K[2, 2] = cn * ell * ell * ell / 3
        # columns of J_i that are non-zero: 0, 1, 2..2+i
        for a in range(i + 3):
            if a == 0:
                ja[0], ja[1], ja[2] = 1.0, 0.0, 0.0
            elif a == 1:
                ja[0], ja[1], ja[2] = 0.0, 1.0, 0.0
            elif a < 2 + i:
                ja[0], ja[1], ja[2] = W[a - 2, 0], W[a - 2, 1], 0.0
            else:
                ja[0], ja[1], ja[2] = 0.0, 0.0, 1.0
            for b in range(i + 3):
                if b == 0:
                    jb[0], jb[1], jb[2] = 1.0, 0.0, 0.0
                elif b == 1:
                    jb[0], jb[1], jb[2] = 0.0, 1.0, 0.0
                elif b < 2 + i:
                    jb[0], jb[1], jb[2] = W[b - 2, 0], W[b - 2, 1], 0.0
                else:
                    jb[0], jb[1], jb[2] = 0.0, 0.0, 1.0
                _add_jkj(A, ja, jb, K, a, b)
        mx = P[3 * N + i] * c - P[4 * N + i] * s
        my = P[3 * N + i] * s + P[4 * N + i] * c
        Q[2 + i] += mx * by - my * bx
    for k in range(1, N):
        tau = P[5 * N + k] * (q[2 + k] - q[1 + k] - P[6 * N + k])
        Q[2 + k] -= tau
        Q[1 + k] += tau
    end = int(P[7 * N])
    if end != 0:
        zt = P[7 * N + 1]
        zr = P[7 * N + 2]
        rad = P[7 * N + 3]
        # cargo-centre Jacobian columns (x, y): reuse ja/jb as 2-vectors
        last = 0 if end == 1 else N - 1
        for a in range(last + 3):
            if a == 0:
                ax_, ay_ = 1.0, 0.0
            elif a == 1:
                ax_, ay_ = 0.0, 1.0
            elif end == 1:
                ax_, ay_ = rad * math.sin(q[2]), -rad * math.cos(q[2])
            elif a < 2 + last:
                ax_, ay_ = W[a - 2, 0], W[a - 2, 1]
            else:
                f = (P[N - 1] + rad) / P[N - 1]
                ax_, ay_ = W[N - 1, 0] * f, W[N - 1, 1] * f
            for b in range(last + 3):
                if b == 0:
                    bx_, by_ = 1.0, 0.0
                elif b == 1:
                    bx_, by_ = 0.0, 1.0
                elif end == 1:
                    bx_, by_ = rad * math.sin(q[2]), -rad * math.cos(q[2])
                elif b < 2 + last:
                    bx_, by_ = W[b - 2, 0], W[b - 2, 1]
                else:
                    f = (P[N - 1] + rad) / P[N - 1]
                    bx_, by_ = W[N - 1, 0] * f, W[N - 1, 1] * f
                A[a, b] += zt * (ax_ * bx_ + ay_ * by_)
        A[2 + last, 2 + last] += zr
    # Cholesky A = L L^T in place (lower triangle), then solve
    for j in range(n):
        d = A[j, j]
        for k in range(j):
            d -= A[j, k] * A[j, k]
        d = math.sqrt(d)
        A[j, j] = d
        for i in range(j + 1, n):
            v = A[i, j]
            for k in range(j):
                v -= A[i, k] * A[j, k]
            A[i, j] = v / d
    for i in range(n):
        v = Q[i]
        for k in range(i):
            v -= A[i, k] * out[k]
        out[i] = v / A[i, i]
    for i in range(n - 1, -1, -1):
        v = out[i]
        for k in range(i + 1, n):
            v -= A[k, i] * out[k]
        out[i] = v / A[i, i]
