"""The averaged body frame of a translation run (thesis Sec. 3.4.3, Eq. 3.22) and the initial
attitude that points the average motion along a chosen world direction.

Eq. 3.22 stacks the sampled positions ``p_i`` (rows) into ``P`` (M x 3) and takes
``svd(P) = U S V^T``; the columns of ``V`` are the principal directions of the motion, the
first the direction of largest spread.  Two forms:

* ``centred=False`` (the thesis's literal form): ``P`` holds ``p_i - p_0``, the positions
  relative to the start (the thesis starts at the origin, so this is its ``P``); the first
  singular vector is then dominated by the net drift.
* ``centred=True``: ``P`` holds ``p_i - mean(p)``, principal component analysis proper.

Singular vectors have no sign, so ``v_1`` is oriented along the net displacement
``p_M - p_0``, ``v_2`` towards the sample farthest from the start along it, and
``v_3 = v_1 x v_2`` (a proper rotation); all three rules commute with rotations.

Pointing: starting at attitude ``R_0`` instead of the identity, every position (relative to the
start) is rotated by ``R_0`` (left invariance of the reconstruction), so the averaged frame of
the new run is ``R_0 V`` -- the SVD frame is equivariant.  The thesis chooses
``R_des = V^-1 = V^T`` so that ``v_1`` becomes ``X_W``; for a general unit direction ``e``,
``R_des = B V^T`` with ``B`` the shortest rotation taking ``X_W`` to ``e``.

For a long run the averaged direction tends to the axis of the per-cycle screw: one cycle
moves the body by ``M = exp(v, w)``, ``n`` cycles by ``M^n``, a helix about the axis ``w/|w|``
advancing ``(w . v)/|w|`` per cycle (:func:`screw_direction`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from geoswim.core.errors import GeoswimError
from geoswim.core.lie import SE3, SO3

__all__ = ["AveragedFrame", "averaged_frame", "r_des", "rotation_between", "screw_direction"]

Array = NDArray[np.float64]


@dataclass(frozen=True)
class AveragedFrame:
    """``V`` (3x3 rotation, columns the principal directions), the singular values ``S`` and
    whether the positions were centred."""

    V: Array
    S: Array
    centred: bool

    @property
    def direction(self) -> Array:
        """``v_1``, the averaged direction of motion (unit, along the net displacement)."""
        return self.V[:, 0]

    def r_des(self, direction: ArrayLike = (1.0, 0.0, 0.0)) -> Array:
        """Initial attitude that points ``v_1`` along the world ``direction``."""
        return r_des(self.V, direction)


def averaged_frame(positions: ArrayLike, *, centred: bool = False) -> AveragedFrame:
    """SVD frame of sampled positions (M, 3) (Eq. 3.22), literal (``centred=False``) or
    centred form; ``v_1`` oriented along the net displacement."""
    p = np.asarray(positions, dtype=float)
    if p.ndim != 2 or p.shape[1] != 3 or p.shape[0] < 3:
        raise GeoswimError(f"positions must be an (M >= 3, 3) array, got shape {p.shape}")
    if not np.all(np.isfinite(p)):
        raise GeoswimError("positions must be finite")
    P = p - (p.mean(axis=0) if centred else p[0])
    _, S, Vt = np.linalg.svd(P, full_matrices=False)
    V = Vt.T.copy()
    net = p[-1] - p[0]
    if np.linalg.norm(net) == 0:
        raise GeoswimError("the run has no net displacement: the sign of v_1 is undefined")
    if V[:, 0] @ net < 0:
        V[:, 0] *= -1
    proj = (p - p[0]) @ V[:, 1]
    if proj[np.argmax(np.abs(proj))] < 0:
        V[:, 1] *= -1
    V[:, 2] = np.cross(V[:, 0], V[:, 1])
    return AveragedFrame(V=V, S=S, centred=centred)


def rotation_between(a: ArrayLike, b: ArrayLike) -> Array:
    """Shortest rotation taking unit vector ``a`` to unit vector ``b``."""
    ua = np.asarray(a, float) / np.linalg.norm(a)
    ub = np.asarray(b, float) / np.linalg.norm(b)
    c = np.cross(ua, ub)
    s, d = np.linalg.norm(c), float(ua @ ub)
    if s < 1e-12:
        if d > 0:
            return np.eye(3)
        perp = np.cross(ua, np.eye(3)[np.argmin(np.abs(ua))])
        return SO3.exp(np.pi * perp / np.linalg.norm(perp))
    return SO3.exp(c / s * np.arctan2(s, d))


def r_des(V: ArrayLike, direction: ArrayLike = (1.0, 0.0, 0.0)) -> Array:
    """``R_des = B V^T``, ``B`` the shortest rotation from ``X_W`` to ``direction``; for
    ``direction = X_W`` this is the thesis's ``V^-1``."""
    e = np.asarray(direction, dtype=float)
    if e.shape != (3,) or not np.all(np.isfinite(e)) or np.linalg.norm(e) == 0:
        raise GeoswimError(f"direction must be a finite nonzero 3-vector, got {direction!s}")
    return rotation_between((1.0, 0.0, 0.0), e) @ np.asarray(V, float).T


def screw_direction(M: ArrayLike) -> Array:
    """Unit axis of the per-cycle screw ``M``, oriented along its advance ``w . v``: the
    direction the swimmer drifts over many cycles (in the frame where ``M`` is given)."""
    x = SE3.log(np.asarray(M, float))
    v, w = x[:3], x[3:]
    nw = np.linalg.norm(w)
    if nw < 1e-12:
        return v / np.linalg.norm(v)
    u = w / nw
    return u if u @ v >= 0 else -u
