"""Compiled (numba) counterparts of :mod:`geoswim.core.lie` for kernels that loop over small
fixed-size arrays: the same formulas, written out so that a call allocates nothing.

* :func:`rotation_about`: Rodrigues' rotation ``I + sin(phi) K + (1 - cos(phi)) K^2`` about a
  unit axis (:func:`geoswim.core.lie.rotation_about`);
* :func:`se3_exp`: the SE(3) exponential ``R = I + a W + b W^2``, ``p = (I + b W + c W^2) v``
  with ``a = sin t/t``, ``b = (1-cos t)/t^2``, ``c = (t - sin t)/t^3`` and their Taylor series
  for ``t < 1e-4`` (:meth:`geoswim.core.lie.SE3.exp`).

Both are leaves of the kernels' calling convention (see "Compiled kernels" in the architecture
notes): inputs first, then the caller-provided output array they fill; they allocate nothing.
Importing this module imports numba; every function is cached on disk (``cache=True``).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from geoswim.core.jit import njit

__all__ = ["rotation_about", "se3_exp"]

#: Below this rotation angle the exponential's coefficients use their Taylor series (as in
#: :mod:`geoswim.core.lie`).
SERIES_BELOW = 1e-4


@njit(cache=True)
def rotation_about(ax: Any, phi: float, Rm: Any) -> None:
    """``Rm = I + sin(phi) K + (1 - cos(phi)) K^2`` for the unit axis ``ax`` (``K = [ax]_x``);
    complex ``phi`` (and ``Rm``) for the complex step."""
    s = np.sin(phi)
    c1 = 1.0 - np.cos(phi)
    x, y, z = ax[0], ax[1], ax[2]
    Rm[0, 0] = 1.0 - c1 * (y * y + z * z)
    Rm[1, 1] = 1.0 - c1 * (x * x + z * z)
    Rm[2, 2] = 1.0 - c1 * (x * x + y * y)
    Rm[0, 1] = -s * z + c1 * x * y
    Rm[1, 0] = s * z + c1 * x * y
    Rm[0, 2] = s * y + c1 * x * z
    Rm[2, 0] = -s * y + c1 * x * z
    Rm[1, 2] = -s * x + c1 * y * z
    Rm[2, 1] = s * x + c1 * y * z


@njit(cache=True)
def se3_exp(x: Any, G: Any) -> None:
    """``G = exp(hat(x))`` (4x4) for the 6-twist ``x = (v, w)``."""
    wx, wy, wz = x[3], x[4], x[5]
    t2 = wx * wx + wy * wy + wz * wz
    th = math.sqrt(t2)
    if th < SERIES_BELOW:
        a = 1.0 - t2 / 6.0 + t2 * t2 / 120.0
        b = 0.5 - t2 / 24.0 + t2 * t2 / 720.0
        c = 1.0 / 6.0 - t2 / 120.0 + t2 * t2 / 5040.0
    else:
        a = math.sin(th) / th
        b = (1.0 - math.cos(th)) / t2
        c = (th - math.sin(th)) / (t2 * th)
    # W^2 = w w^T - t2 I
    ww = ((wx * wx, wx * wy, wx * wz), (wy * wx, wy * wy, wy * wz), (wz * wx, wz * wy, wz * wz))
    Wm = ((0.0, -wz, wy), (wz, 0.0, -wx), (-wy, wx, 0.0))
    for i in range(3):
        p = 0.0
        for j in range(3):
            W2 = ww[i][j] - (t2 if i == j else 0.0)
            eye = 1.0 if i == j else 0.0
            G[i, j] = eye + a * Wm[i][j] + b * W2
            p += (eye + b * Wm[i][j] + c * W2) * x[j]
        G[i, 3] = p
        G[3, i] = 0.0
    G[3, 3] = 1.0
