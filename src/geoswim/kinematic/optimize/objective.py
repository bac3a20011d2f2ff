"""The optimiser's objective: net motion per cycle of a linear gait family, with exact
gradients.

The objective's frame is the *mean body frame* ``Q``, the rotation nearest to the mean
attitude over the cycle, ``Q = polar(mean_n R(t_n))`` (periodic rectangle rule on the step
ends, :func:`geoswim.core.lie.nearest_rotation`).  Starting the same loop at another phase
``t0`` conjugates the net motion, ``g(t0)^-1 g(T) g(t0)``: for a gait without net rotation
``p`` turns by ``R(t0)^T`` (the heading of the reference link inside the cycle), and so does
``Q``, so the components of ``Q^T p`` do not depend on the start phase, where those of ``p``
do.  The components -- position ``Q^T p`` in the chosen length unit and the rotation
(planar: heading ``theta``; spatial: ``Q^T w`` with ``w`` the rotation vector of ``R``) --
give the objective

* ``"displacement"``: the component along ``direction``;
* ``"efficiency"``: that component over the metric path length
  ``s = int_0^T sqrt(alpha_dot^T M(alpha) alpha_dot) dt`` (the power metric of
  :mod:`geoswim.kinematic.metric`; the definition of the Geometric System Plotter).

Rotations per cycle are accumulated along the cycle
(:func:`~geoswim.kinematic.netmotion.accumulated_rotation`), so they never wrap at pi.

Gradients (exact, no finite differences of simulations): by the chain rule at the Magnus
nodes,

    d xi / d p = -(dA/dalpha . B p') alpha_dot - A B',                               (O.1)

with ``dA/dalpha`` by the complex step through the connection
(the compiled :func:`geoswim.kinematic.compiled.local_connection`, complex-safe, or
:func:`geoswim.kinematic.connection.local_connection` for interacting drag; the real part of
the same call is ``A``).  The poses' tangents are those of
:mod:`.reconstruction`, ``g^-1 dg = Ad_{g^-1}`` of the last, and the polar factor's tangent
that of :func:`~geoswim.core.lie.nearest_rotation`.  The rotation vector's derivative is
``dw = J_r(w)^-1 (R^T dR)^vee`` and the path length's

    ds/dp = sum_nodes w_n (alpha_dot^T dM/dalpha alpha_dot B + 2 (M alpha_dot)^T B') / (2 sqrt q)

(``sqrt q`` floored at ``1e-12`` of its mean where the gait stands still).

Leakage bounds (mean body frame), SLSQP constraints beside the shape constraints of
:mod:`.constraints`: the rotation other than the objective's below ``max_rotation`` [rad]
and the translation other than the objective's below ``max_translation`` (length unit).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, Literal, overload

import numpy as np
from numpy.typing import NDArray

from geoswim.core.calculus import complex_step_value_and_jacobian
from geoswim.core.errors import GeoswimError
from geoswim.core.lie import SE2, SE3, SO3, nearest_rotation, right_jacobian
from geoswim.core.stokeslet import InteractingDrag
from geoswim.core.units import LengthUnit, length_scale
from geoswim.kinematic.bodies import LinkChain
from geoswim.kinematic.compiled import ChainArrays
from geoswim.kinematic.compiled import local_connection as compiled_connection
from geoswim.kinematic.connection import local_connection
from geoswim.kinematic.netmotion import (
    accumulated_rotation,
    floquet_exponent,
    motion_components,
    net_motion,
)
from geoswim.kinematic.optimize.basis import Basis
from geoswim.kinematic.optimize.constraints import DENSE_SAMPLES, ShapeConstraints
from geoswim.kinematic.optimize.reconstruction import poses, poses_tangent
from geoswim.kinematic.simulate import GAUSS_NODES

__all__ = ["GaitObjective", "directions"]

Array = NDArray[np.float64]


def directions(chain: LinkChain) -> tuple[str, ...]:
    """The components of the net motion per cycle that an objective can name."""
    if chain.planar:
        return ("x", "y", "theta")
    return ("x", "y", "z", "theta_x", "theta_y", "theta_z")


@dataclass
class _Eval:
    comps: Array  # (dim,) net motion components in the start frame (length unit, rad)
    dcomps: Array | None  # (dim, P)
    frame: Array  # (dim,) the same in the mean body frame (the objective's)
    dframe: Array | None  # (dim, P)
    path: float | None = None
    dpath: Array | None = None


@dataclass
class GaitObjective(ShapeConstraints):
    """Net motion per cycle of ``chain`` over a linear gait family, with exact gradients.

    ``evaluate(p, gradient)`` returns the components of the net motion (``directions``) and,
    if asked, their gradient; ``value`` the objective; ``constraints`` the inequality
    functions ``c(p) >= 0`` with Jacobians.  ``steps`` Magnus steps per cycle."""

    chain: LinkChain
    basis: Basis
    objective: str
    component: int
    steps: int
    length_unit: LengthUnit = "link"
    max_rotation: float | None = None
    max_translation: float | None = None
    joint_limits: Array | None = None
    metric: Callable[[LinkChain, Array], Array] | None = None
    n_simulations: int = 0
    n_gradients: int = 0
    _cache: dict[Any, _Eval] = field(default_factory=dict, repr=False)

    def __post_init__(self) -> None:
        self.set_steps(self.steps)
        self._scale = length_scale(self.chain.lengths, self.chain.reference_link, self.length_unit)
        self._group = SE2 if self.chain.planar else SE3
        self._init_shapes()
        self._build_leak_constraints()
        # the compiled connection (isolated links), complex-stepped for the gradient, which
        # gives A as its real part
        self._packed = (
            None if isinstance(self.chain.drag, InteractingDrag) else ChainArrays.pack(self.chain)
        )

    def _connection(self, alpha: Array) -> Array:
        """``A(alpha)`` at the quadrature shapes (complex ``alpha`` for the complex step),
        compiled where the drag allows."""
        if self._packed is None:
            return local_connection(self.chain, alpha, check=False)
        return compiled_connection(self._packed, alpha)

    def set_steps(self, steps: int) -> None:
        """Use ``steps`` Magnus steps per cycle from now on."""
        self.steps = steps
        h = self.basis.period / steps
        self._h = h
        t = (h * np.arange(steps)[:, None] + h * GAUSS_NODES).reshape(-1)
        self._B, self._dB = self.basis(t)
        self._cache = {}

    def shapes(self, p: Array) -> tuple[Array, Array]:
        """Shapes and shape velocities at the quadrature times for the parameters ``p``."""
        P = p.reshape(self.chain.n_joints, self.basis.size)
        return self._B @ P.T, self._dB @ P.T

    # net motion and its tangents
    def evaluate(self, p: Array, gradient: bool) -> _Eval:
        """Net motion over one cycle for ``p`` (and its tangents when ``gradient``), cached:
        its components in the body frame at the start and in the mean body frame."""
        key = (p.tobytes(), gradient)
        if key in self._cache:
            return self._cache[key]
        if not gradient and (p.tobytes(), True) in self._cache:
            return self._cache[(p.tobytes(), True)]
        chain, g_ = self.chain, self._group
        nj, nb = chain.n_joints, self.basis.size
        alpha, adot = self.shapes(p)
        # (t, G, nj); validity is a constraint.  With the gradient, A is the real part of the
        # complex-step evaluation that gives dA/dalpha (exact in double precision)
        if gradient:
            A, dA = complex_step_value_and_jacobian(self._connection, alpha)
        else:
            A = self._connection(alpha)
        xi = -np.einsum("tgj,tj->tg", A, adot)
        n = self.steps
        ev: _Eval
        self.n_simulations += 1
        eye = np.eye(g_.matrix_size)[None]
        if not gradient:
            g = np.concatenate([eye, poses(g_, xi.reshape(n, 2, -1), self._h)])
            L = self._scale
            ev = _Eval(net_motion(g, "start", L), None, net_motion(g, "mean", L), None)
        else:
            self.n_gradients += 1
            P, C = poses_tangent(g_, xi.reshape(n, 2, -1), self._h)
            dAa = np.einsum("tglk,tl->tgk", dA, adot)  # d(A adot)/d alpha_k
            # Eq. O.1: dxi[t, :, j, b] = -(dAa[t, :, j] B[t, b] + A[t, :, j] dB[t, b])
            dxi = -(
                np.einsum("tgj,tb->tgjb", dAa, self._B) + np.einsum("tgj,tb->tgjb", A, self._dB)
            ).reshape(n, 2, g_.dim, nj * nb)
            # spatial-frame tangents of the poses after every step (n, dim, P)
            eta = np.cumsum(np.einsum("nkgh,nkhq->ngq", C, dxi), axis=0)
            g = np.concatenate([eye, P])
            ev = self._tangents(g, np.concatenate([np.zeros_like(eta[:1]), eta]))
        if self.objective == "efficiency":
            ev.path, ev.dpath = self._path(alpha, adot, gradient)
        if len(self._cache) > 64:
            self._cache.clear()
        self._cache[key] = ev
        return ev

    def _tangents(self, g: Array, eta: Array) -> _Eval:
        """Net motion in the start and the mean frame (:mod:`geoswim.kinematic.netmotion`)
        with tangents, from the poses ``g_k`` (N + 1, m, m) and their spatial tangents
        ``eta_k = (dg_k g_k^-1)^vee`` (N + 1, dim, P).

        Start frame: ``delta = Ad_{g_N^-1} eta_N``, the body tangent of ``g(T)``.  Floquet
        exponent ``xi = log g(T)``: ``d xi = J_r(xi)^-1 delta``.  The periodic factor
        ``p_k = exp(-s_k xi) g_k`` (``s_k = k / N``) has the body tangent
        ``beta_k = Ad_{g_k^-1} (eta_k - s_k J_r(-s_k xi) d xi)``, so ``dp_k = p_k hat(beta_k)``
        and the mean frame ``m = (Q, c)`` follows by the polar tangent and the mean.  With
        ``mu = (m^-1 dm)^vee`` the motion in the mean frame ``G = m^-1 g(T) m`` has the body
        tangent ``-Ad_{G^-1} mu + Ad_{m^-1} delta + mu``."""
        gr = self._group
        n = g.shape[0] - 1
        d = gr.matrix_size - 1
        gT = g[-1]
        w = accumulated_rotation(g)[-1]
        delta = gr.Ad(gr.inverse(gT)) @ eta[-1]  # (dim, P)
        comps, dcomps = self._components(gT, gT @ gr.hat(delta.T), w)
        xi = floquet_exponent(gT, w)
        dxi = np.linalg.solve(right_jacobian(gr, xi), delta)
        s = np.arange(n) / n
        E = gr.exp(-s[:, None] * xi)
        p = E @ g[:n]
        Jm = right_jacobian(gr, -s[:, None] * xi)  # (n, dim, dim)
        inner = eta[:n] - s[:, None, None] * np.einsum("nij,jq->niq", Jm, dxi)
        beta = np.einsum("nij,njq->niq", gr.Ad(gr.inverse(g[:n])), inner)  # (n, dim, P)
        dp = p[:, None] @ gr.hat(np.swapaxes(beta, 1, 2))  # (n, P, m, m)
        Q, dQ = nearest_rotation(p[:, :d, :d].mean(axis=0), dp[..., :d, :d].mean(axis=0))
        assert dQ is not None  # nearest_rotation gives the tangent when asked
        m = np.eye(d + 1)
        m[:d, :d], m[:d, d] = Q, p[:, :d, d].mean(axis=0)
        dm = np.zeros((dp.shape[1], d + 1, d + 1))
        dm[:, :d, :d], dm[:, :d, d] = dQ, dp[..., :d, d].mean(axis=0)
        m_inv = gr.inverse(m)
        mu = gr.vee(m_inv @ dm).T  # (dim, P)
        G = m_inv @ gT @ m
        tau = -gr.Ad(gr.inverse(G)) @ mu + gr.Ad(m_inv) @ delta + mu
        wm = w if d == 2 else Q.T @ w
        frame, dframe = self._components(G, G @ gr.hat(tau.T), wm)
        return _Eval(comps, dcomps, frame, dframe)

    def _components(self, g: Array, dg: Array, rotation: Array) -> tuple[Array, Array]:
        """Components of the net motion ``g`` (:func:`~geoswim.kinematic.netmotion.
        motion_components`, the rotation the accumulated ``rotation``) and their tangents for
        the tangents ``dg`` (P, m, m): planar ``d theta`` from ``dR``, spatial
        ``dw = J_r(w)^-1 (R^T dR)^vee``."""
        L = self._scale
        c = motion_components(g, rotation, L)
        if self.chain.planar:
            den = g[0, 0] ** 2 + g[1, 0] ** 2
            dth = (g[0, 0] * dg[:, 1, 0] - g[1, 0] * dg[:, 0, 0]) / den
            return c, np.vstack([dg[:, 0, 2] / L, dg[:, 1, 2] / L, dth])
        R = g[:3, :3]
        delta = SO3.vee(np.einsum("ji,pjk->pik", R, dg[:, :3, :3]))  # (R^T dR)^vee
        dw = delta @ SO3.right_jacobian_inv(rotation).T
        return c, np.vstack([dg[:, :3, 3].T / L, dw.T])

    def _path(self, alpha: Array, adot: Array, gradient: bool) -> tuple[float, Array | None]:
        """Metric path length (Gauss quadrature on the Magnus nodes) and its gradient, with
        ``dM/dalpha`` by the complex step (one batched call for all joints)."""
        metric = self.metric
        if metric is None:
            raise GeoswimError("the efficiency objective needs a metric (e.g. power_metric)")
        if gradient:
            M, dM = complex_step_value_and_jacobian(lambda a: metric(self.chain, a), alpha)
        else:
            M = metric(self.chain, alpha)
        Ma = np.einsum("tij,tj->ti", M, adot)
        sq = np.sqrt(np.maximum(np.einsum("ti,ti->t", adot, Ma), 0.0))
        wts = self._h / 2
        s = float(wts * sq.sum())
        if not gradient:
            return s, None
        aMa = np.einsum("ti,tijk,tj->tk", adot, dM, adot)  # d q / d alpha_k
        dq = aMa[:, :, None] * self._B[:, None, :] + 2 * Ma[:, :, None] * self._dB[:, None, :]
        # where the gait stands still (q = 0, dq = 0) the 1/sqrt(q) is floored, not 1/0
        floor = max(1e-12 * float(sq.mean()), 1e-150)
        ds = wts * np.einsum("tjb,t->jb", dq, 0.5 / np.maximum(sq, floor))
        return s, ds.reshape(-1)

    # objective
    @overload
    def value(self, p: Array, gradient: Literal[False] = False) -> float: ...
    @overload
    def value(self, p: Array, gradient: Literal[True]) -> tuple[float, Array]: ...
    def value(self, p: Array, gradient: bool = False) -> float | tuple[float, Array]:
        """The objective at ``p`` (and its gradient when ``gradient``)."""
        ev = self.evaluate(p, gradient)
        v = ev.frame[self.component]
        if self.objective == "efficiency":
            assert ev.path is not None  # evaluate() adds the path for this objective
            if not gradient:
                return v / ev.path
            assert ev.dframe is not None
            assert ev.dpath is not None
            dv = ev.dframe[self.component] / ev.path - v * ev.dpath / ev.path**2
            return v / ev.path, dv
        if not gradient:
            return v
        assert ev.dframe is not None  # evaluate(p, True) adds the gradients
        return v, ev.dframe[self.component]

    def _leak_indices(self) -> tuple[list[int], list[int]]:
        dim = 3 if self.chain.planar else 6
        trans = list(range(2 if self.chain.planar else 3))
        rot = [k for k in range(dim) if k not in trans]
        return [k for k in rot if k != self.component], [k for k in trans if k != self.component]

    def leakage(self, comps: Array) -> tuple[float, float]:
        """Rotation [rad] and translation (length unit) other than the objective's."""
        rot, trans = self._leak_indices()
        return float(np.linalg.norm(comps[rot])), float(np.linalg.norm(comps[trans]))

    def _build_leak_constraints(self) -> None:
        self.leak_constraints: list[dict[str, Any]] = []
        self.leak_scale = 1.0  # continuation: the bounds are relaxed by this factor
        rot, trans = self._leak_indices()
        for bound, idx in ((self.max_rotation, rot), (self.max_translation, trans)):
            if bound is not None and idx:

                def fun(p: Array, idx: list[int] = idx, bound: float = bound) -> Array:
                    b = bound * self.leak_scale
                    c = self.evaluate(p, False).frame[idx]
                    return np.array([b - math.sqrt(c @ c + (0.1 * b) ** 2)])

                def jac(p: Array, idx: list[int] = idx, bound: float = bound) -> Array:
                    b = bound * self.leak_scale
                    ev = self.evaluate(p, True)
                    assert ev.dframe is not None  # evaluate(p, True) adds the gradients
                    c = ev.frame[idx]
                    return (-(c @ ev.dframe[idx]) / math.sqrt(c @ c + (0.1 * b) ** 2))[None]

                self.leak_constraints.append({"type": "ineq", "fun": fun, "jac": jac})

    def leak_ok(self, p: Array) -> bool:
        """Whether the leakage bounds hold (at their true values)."""
        r, t = self.leakage(self.evaluate(p, False).frame)
        return (self.max_rotation is None or r <= self.max_rotation) and (
            self.max_translation is None or t <= self.max_translation
        )

    def active(
        self, p: Array, leak_rotation: float, leak_translation: float, star_shape: bool = True
    ) -> list[str]:
        """The constraints active at ``p``: a leakage within 2 % of its bound
        (``max_rotation``, ``max_translation``; the smooth bound holds it below 0.995 of
        it), a shape constraint within 1e-3 of its limit on ``DENSE_SAMPLES`` shapes
        (``joint_limits`` [rad], ``clearance`` [relative]) or 1e-4 rad^2 (``star_shape``,
        only where it was imposed: ``star_shape=False`` for a free loop)."""
        out = []
        for name, bound, leak in (
            ("max_rotation", self.max_rotation, leak_rotation),
            ("max_translation", self.max_translation, leak_translation),
        ):
            if bound is not None and leak >= 0.98 * bound:
                out.append(name)
        tol = {"joint_limits": 1e-3, "clearance": 1e-3, "star_shape": 1e-4}
        margins = self.margins(p, DENSE_SAMPLES)
        if not star_shape:  # a free loop (not star-shaped): the constraint was not imposed
            margins.pop("star_shape", None)
        return out + [k for k, v in margins.items() if v < tol[k]]

    @property
    def constraints(self) -> list[dict[str, Any]]:
        """SLSQP inequality constraints ``c(p) >= 0`` with their Jacobians: shape validity
        (joint limits, clearance, star shape) and the leakage bounds."""
        return self.shape_constraints + self.leak_constraints

    @property
    def free_constraints(self) -> list[dict[str, Any]]:
        """:attr:`constraints` without the star shape (loops that may cross themselves)."""
        return self.free_shape_constraints + self.leak_constraints
