"""Shape-validity constraints of the optimiser's gait family, sampled over the cycle.

Inequalities ``c(p) >= 0`` at ``max(128, 8 (2K + 1))`` sampled times, with Jacobians, that
SLSQP enforces, each sample tightened by a bound of the dip between samples
(:func:`between_samples`) so that the constraints hold for the whole loop:

* every joint within its folding limit, ``|alpha_j - offset_j| <= pi - JOINT_MARGIN``, or
  within the user's ``joint_limits`` (linear in ``p``);
* every pair of non-adjacent links at least ``CLEARANCE`` link lengths apart (the distance
  between their centre-line segments, differentiated at the closest points: the envelope
  theorem, exact where the closest pair is unique; the closest points' tangents those of
  rigid rotations about the joints);
* displacement objectives only, except in the free refinements of the search
  (:attr:`ShapeConstraints.free_shape_constraints`): each loop projected onto a pair of
  neighbouring joints turns about its mean shape in one sense (the start's),
  ``sigma (u_j v_{j+1} - u_{j+1} v_j) >= 0`` with ``u`` the shape minus its mean and ``v``
  its velocity.  Only the sign of the turning is bound, not its rate, so every ellipse and
  every travelling wave is admitted, and a convex loop whatever its timing (its mean shape
  lies inside it).  It keeps SLSQP from sliding into loops run twice, which the once-around
  check rejects; loops that cross themselves are searched by the free refinements, checked
  to wind at most once about every point (:func:`~.winding.max_winding`).

Checked on the result and on every iterate kept (not an SLSQP constraint): every shape valid
(no folding or crossing) on ``DENSE_SAMPLES`` shapes per cycle, and, for displacement
objectives, the loop goes once around -- its projection onto every pair of neighbouring
joints winds at most once about its mean shape (:func:`~.winding.winding_about_mean`; a
small curl where the loop presses into a corner of the joint box is not a second turn).  The
net motion and the path length depend on the loop, not on its timing (``xi dt = -A d
alpha``), so the timing is free; but a loop run twice moves twice as far per "cycle".
Efficiency needs no such check: running a loop without net rotation ``k`` times multiplies
the motion and the path length alike.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from contextlib import contextmanager
from typing import TYPE_CHECKING, Any, cast

import numpy as np
from numpy.typing import NDArray

from geoswim.gaits import FourierGait, Gait
from geoswim.kinematic.bodies import LinkChain, segment_closest_parameters
from geoswim.kinematic.optimize.basis import Basis
from geoswim.kinematic.optimize.winding import max_winding, winding_about_mean

if TYPE_CHECKING:
    from geoswim.gaits import SplineGait

__all__ = [
    "CLEARANCE",
    "DENSE_SAMPLES",
    "JOINT_MARGIN",
    "WINDING_SAMPLES",
    "ShapeConstraints",
    "between_samples",
]

Array = NDArray[np.float64]

#: Joints stay this far [rad] from folding: ``|alpha_j - offset_j| <= pi - JOINT_MARGIN``.
JOINT_MARGIN = 0.2
#: Non-adjacent links stay this many (shortest) link lengths apart.
CLEARANCE = 0.05
#: Shapes sampled per cycle for the final validity check of a gait.
DENSE_SAMPLES = 1024
#: Shapes sampled per cycle (at least) for the once-around check of a gait's projections.
WINDING_SAMPLES = 256

Family = Callable[[Array, int, bool], tuple[Array, Array | None]]


def between_samples(c: Array, J: Array | None = None) -> tuple[float, Array]:
    """How far a periodic constraint sampled at ``c_k`` (equal spacing ``h``) can dip below
    its samples between them: ``M h^2 / 8`` for ``|c''| <= M`` (the interpolation error of
    the chord), ``M h^2`` estimated by the largest periodic second difference
    ``|c_{k+1} - 2 c_k + c_{k-1}|`` and taken 1.25 times (the curvature between samples
    may exceed the sampled one).  Requiring ``c_k >= between_samples(c)`` makes the
    constraint hold for the whole loop, not only at the samples (the optimum is checked on
    ``16`` times as many samples).  With the Jacobian ``J`` of the samples, also the
    margin's gradient (that of the largest second difference), else zeros."""
    d2 = np.roll(c, -1) - 2 * c + np.roll(c, 1)
    k = int(np.argmax(np.abs(d2)))
    b = 1.25 * abs(float(d2[k])) / 8
    if J is None:
        return b, np.zeros(0)
    n = c.size
    dd2 = J[(k + 1) % n] - 2 * J[k] + J[k - 1]
    return b, 1.25 * float(np.sign(d2[k])) * dd2 / 8


class ShapeConstraints:
    """A linear gait family of ``chain`` (:class:`~.basis.Basis`) with its sampled shape
    constraints (module docstring); the base of :class:`~.objective.GaitObjective`, which
    calls :meth:`_init_shapes` once its fields are set."""

    chain: LinkChain
    basis: Basis
    objective: str
    joint_limits: Array | None
    _cons_cache: dict[tuple[Any, ...], Array]
    _seg_cache: tuple[bytes, Any]

    def _init_shapes(self) -> None:
        self._set_samples(max(128, 8 * self.basis.size))
        self.orientation = np.ones(max(self.chain.n_joints - 1, 0))
        self._pairs = [
            (i, k) for i in range(self.chain.n_links) for k in range(i + 2, self.chain.n_links)
        ]
        nj = self.chain.n_joints
        lim = self.joint_limits
        if lim is None:
            off = self.chain.offsets
            lim = np.column_stack([off - np.pi + JOINT_MARGIN, off + np.pi - JOINT_MARGIN])
        self._lim = lim
        families: list[tuple[Family, int]] = [(self._joint_family, j) for j in range(2 * nj)]
        families += [(self._clearance_family, m) for m in range(len(self._pairs))]
        n_free = len(families)
        if self.objective != "efficiency":  # once around: see the module docstring
            families += [(self._turning_family, m) for m in range(nj - 1)]
        self.shape_constraints: list[dict[str, Any]] = [
            {
                "type": "ineq",
                "fun": lambda p, f=f, m=m: self._family(p, f, m, False),
                "jac": lambda p, f=f, m=m: self._family(p, f, m, True),
            }
            for f, m in families
        ]
        #: the shape constraints without the star shape (free loops, :meth:`winds_once`)
        self.free_shape_constraints = self.shape_constraints[:n_free]

    def _set_samples(self, n: int) -> None:
        """Sample the shape constraints at ``n`` equally spaced times per cycle."""
        ts = self.basis.period * np.arange(n) / n
        self._Bs, self._dBs = self.basis(ts)
        self._cons_cache = {}
        self._seg_cache = (b"", None)

    @contextmanager
    def denser(self, factor: int) -> Iterator[None]:
        """The shape constraints sampled ``factor`` times as densely within the block
        (adaptive refinement where a loop dips through a constraint between samples)."""
        if factor == 1:
            yield
            return
        n = self._Bs.shape[0]
        self._set_samples(factor * n)
        try:
            yield
        finally:
            self._set_samples(n)

    def margins(self, p: Array, samples: int) -> dict[str, float]:
        """Smallest value of each kind of shape constraint on ``samples`` shapes per cycle:
        ``joint_limits`` [rad], ``clearance`` (distance over the clearance, minus one) and,
        for displacement objectives, ``star_shape`` (``sigma (u x v) T`` [rad^2])."""
        kept = self._Bs, self._dBs, self._cons_cache, self._seg_cache
        self._set_samples(samples)
        try:
            nj = self.chain.n_joints
            out = {"joint_limits": min(float(self._joint_family(p, m, False)[0].min())
                                       for m in range(2 * nj))}  # fmt: skip
            if self._pairs:
                out["clearance"] = min(
                    float(self._clearance_family(p, m, False)[0].min())
                    for m in range(len(self._pairs))
                )
            if self.objective != "efficiency" and nj > 1:
                out["star_shape"] = min(
                    float(self._turning_family(p, m, False)[0].min()) for m in range(nj - 1)
                )
            return out
        finally:
            self._Bs, self._dBs, self._cons_cache, self._seg_cache = kept

    @property
    def n_params(self) -> int:
        """Number of optimisation parameters: the basis coefficients of every joint."""
        return self.chain.n_joints * self.basis.size

    def _family(self, p: Array, family: Family, m: int, gradient: bool) -> Array:
        """A family's sampled values less their between-sample margin, ``c_k - b(c) >= 0``
        (:func:`between_samples`), or their Jacobian, cached per point."""
        key = (family.__name__, m, p.tobytes(), gradient)
        hit = self._cons_cache.get(key)
        if hit is None:
            c, J = family(p, m, gradient)
            if gradient:
                assert J is not None  # a family gives its Jacobian when asked for it
                hit = J - between_samples(c, J)[1]
            else:
                hit = c - between_samples(c)[0]
            assert hit is not None  # a family gives its Jacobian when asked for it
            if len(self._cons_cache) > 512:
                self._cons_cache.clear()
            self._cons_cache[key] = hit
        return hit

    def _sample_shapes(self, p: Array) -> Array:
        return self._Bs @ p.reshape(self.chain.n_joints, self.basis.size).T

    def _joint_family(self, p: Array, m: int, gradient: bool) -> tuple[Array, Array | None]:
        """Joint ``m // 2`` above its lower limit (even ``m``) or below its upper one [rad]."""
        j, upper = divmod(m, 2)
        nj, nb = self.chain.n_joints, self.basis.size
        a = self._sample_shapes(p)[:, j]
        sign = -1.0 if upper else 1.0
        c = sign * (a - self._lim[j, upper])
        if not gradient:
            return c, None
        J = np.zeros((a.size, nj, nb))
        J[:, j] = sign * self._Bs
        return c, J.reshape(a.size, -1)

    def _segments(self, p: Array) -> tuple[Array, Array, Array, Array]:
        """Link centre lines at the sampled shapes of ``p``, cached per point: ends ``start``,
        ``end`` (S, n_links, 3) in the body frame, and each joint's position ``q`` (the end of
        link j) and axis ``w`` (S, n_joints, 3) there."""
        key = p.tobytes()
        if self._seg_cache[0] != key:
            poses = self.chain.link_poses(self._sample_shapes(p))
            e = np.asarray(self.chain.link_axis, dtype=float)
            half = np.asarray(self.chain.lengths)[:, None] / 2 * (poses[..., :3, :3] @ e)
            start, end = poses[..., :3, 3] - half, poses[..., :3, 3] + half
            axes = np.asarray([j.axis for j in self.chain.joints], dtype=float)
            w = np.einsum("slij,lj->sli", poses[:, :-1, :3, :3], axes)
            self._seg_cache = (key, (start, end, end[:, :-1], w))
        return cast(tuple[Array, Array, Array, Array], self._seg_cache[1])

    def _point_tangent(self, link: int, x: Array, q: Array, w: Array) -> Array:
        """``dx / dalpha_j`` (S, n_joints, 3) of body-frame points ``x`` (S, 3) fixed in
        ``link``: ``+w_j x (x - q_j)`` for the joints ``r <= j < link`` (they turn the links
        beyond them), ``-w_j x (x - q_j)`` for ``link <= j < r`` (those inboard of the
        reference link turn against it), zero for the others."""
        r = self.chain.reference_link
        nj = self.chain.n_joints
        sign = np.zeros(nj)
        sign[r:link] = 1.0
        sign[link:r] = -1.0
        return sign[None, :, None] * np.cross(w, x[:, None, :] - q)

    def _clearance_family(self, p: Array, m: int, gradient: bool) -> tuple[Array, Array | None]:
        """Distance of the ``m``-th pair of non-adjacent links over ``CLEARANCE`` times the
        shortest link, minus one.  The derivative is the distance's at the fixed closest-point
        parameters (envelope theorem): ``d|d| = d . (dx_i - dx_k) / |d|`` with the closest
        points' tangents of :meth:`_point_tangent` (rigid rotations about the joints)."""
        i, k = self._pairs[m]
        scale = CLEARANCE * min(self.chain.lengths)
        start, end, q, w = self._segments(p)
        s, t = segment_closest_parameters(start[:, i], end[:, i], start[:, k], end[:, k])
        xi = start[:, i] + s[:, None] * (end[:, i] - start[:, i])
        xk = start[:, k] + t[:, None] * (end[:, k] - start[:, k])
        diff = xi - xk
        dist = np.sqrt(np.sum(diff * diff, -1))
        c = dist / scale - 1.0
        if not gradient:
            return c, None
        dx = self._point_tangent(i, xi, q, w) - self._point_tangent(k, xk, q, w)
        dd = np.einsum("sc,sjc->sj", diff, dx) / (np.maximum(dist, 1e-300) * scale)[:, None]
        return c, (dd[:, :, None] * self._Bs[:, None, :]).reshape(dist.shape[0], -1)

    def _turning_family(self, p: Array, m: int, gradient: bool) -> tuple[Array, Array | None]:
        """Star-shape constraint of neighbouring joints ``j = m, m + 1`` (displacement
        objectives): the projected loop turns about its mean shape in one sense,
        ``sigma (u_j v_{j+1} - u_{j+1} v_j) T >= 0`` (``u`` the shape minus its mean, ``v`` its
        velocity, ``sigma`` the start's sense, :meth:`orient`).  Only the sign of the turning
        is constrained, not its rate: a re-timed loop stays admitted."""
        j = m
        nj, nb = self.chain.n_joints, self.basis.size
        P = p.reshape(nj, nb)
        Bc = self._Bs - self._Bs.mean(axis=0)
        u, v = Bc @ P[[j, j + 1]].T, self._dBs @ P[[j, j + 1]].T
        sig = self.orientation[j] * self.basis.period
        c = sig * (u[:, 0] * v[:, 1] - u[:, 1] * v[:, 0])
        if not gradient:
            return c, None
        S = Bc.shape[0]
        J = np.zeros((S, nj, nb))
        J[:, j] = sig * (Bc * v[:, 1, None] - self._dBs * u[:, 1, None])
        J[:, j + 1] = sig * (self._dBs * u[:, 0, None] - Bc * v[:, 0, None])
        return c, J.reshape(S, -1)

    def bounds(self) -> list[tuple[float, float]]:
        """Box bounds that keep the search near the valid shapes: each joint's offset
        (Fourier) or points (spline) within its limits, amplitudes below pi."""
        out = []
        for j in range(self.chain.n_joints):
            lo, hi = (float(v) for v in self._lim[j])
            if self.basis.kind == "fourier":
                out += [(lo, hi)] + [(-np.pi, np.pi)] * (self.basis.size - 1)
            else:
                out += [(lo, hi)] * self.basis.size
        return out

    def orient(self, p: Array) -> None:
        """Take the turning sense of each neighbouring-joint pair from the loop ``p``."""
        nj, nb = self.chain.n_joints, self.basis.size
        P = p.reshape(nj, nb)
        u = (self._Bs - self._Bs.mean(axis=0)) @ P.T
        v = self._dBs @ P.T
        cross = (u[:, :-1] * v[:, 1:] - u[:, 1:] * v[:, :-1]).mean(axis=0)
        sense = np.where(cross >= 0, 1.0, -1.0)
        if not np.array_equal(sense, self.orientation):
            self._cons_cache = {}  # the star-shape values depend on the sense
        self.orientation = sense

    def winds_once(self, p: Array, free: bool = False) -> bool:
        """Whether the loop ``p`` goes once around: the projection onto every pair of
        neighbouring joints winds at most once about its mean shape
        (:func:`~.winding.winding_about_mean`; the star-shape constraint makes that the number
        of times around); a ``free`` loop (not star-shaped: it may cross itself, its lobes
        turning against its middle) winds at most once about every point
        (:func:`~.winding.max_winding`), so no part of it is run twice."""
        n = max(WINDING_SAMPLES, 16 * self.basis.size)
        a = self.gait(p).sample(n)
        count = max_winding if free else winding_about_mean
        return all(abs(count(a[:, j : j + 2])) <= 1 for j in range(a.shape[1] - 1))

    def violation(self, p: Array, free: bool = False) -> float:
        """Largest violation of the sampled shape constraints (0 when they hold; ``free``:
        without the star shape)."""
        cons = self.free_shape_constraints if free else self.shape_constraints
        return max(0.0, *(-float(np.min(c["fun"](p))) for c in cons))

    def shapes_valid(self, p: Array) -> bool:
        """Every shape of the loop ``p`` valid (no folding or crossing) and within the joint
        limits and the clearance on ``DENSE_SAMPLES`` and on 16 times the constraints'
        samples per cycle (the whole loop, not only the samples SLSQP saw)."""
        n = max(DENSE_SAMPLES, 16 * self._Bs.shape[0])
        margins = self.margins(p, n)
        return (
            bool(np.all(self.chain.valid_shapes(self.gait(p).sample(n))))
            and margins["joint_limits"] >= -1e-9
            and margins.get("clearance", 0.0) >= -1e-9
        )

    # gaits
    def gait(self, p: Array, name: str = "optimal") -> FourierGait | SplineGait:
        """The gait with parameters ``p``."""
        P = p.reshape(self.chain.n_joints, self.basis.size)
        K = self.basis.order
        if self.basis.kind == "fourier":
            return FourierGait(P[:, 0], P[:, 1 : K + 1], P[:, K + 1 :], self.basis.period, name)
        from geoswim.gaits import SplineGait

        return SplineGait(P.T, self.basis.period, name=name)

    def params_of(self, gait: Gait) -> Array:
        """Least-squares projection of any gait onto the basis (exact for gaits inside it)."""
        m = 8 * self.basis.size
        t = gait.period * np.arange(m) / m
        return self.params_of_samples(t, gait.alpha(t), gait.period)

    def params_of_samples(self, t: Array, alpha: Array, period: float | None = None) -> Array:
        """Least-squares fit of the basis (of ``period``, default the basis's) to the shapes
        ``alpha`` (len(t), n_joints) at times ``t``."""
        T = self.basis.period if period is None else period
        B, _ = Basis(self.basis.kind, self.basis.order, T)(t)
        P = cast(Array, np.linalg.lstsq(B, alpha, rcond=None)[0])
        return P.T.reshape(-1)
