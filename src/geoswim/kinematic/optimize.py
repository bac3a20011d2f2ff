"""Optimal gaits: maximise the net motion per cycle, or the efficiency, over Fourier or spline
gaits with exact gradients and shape-validity constraints.

Problem
-------
A gait ``alpha(t; p)`` is linear in its parameters ``p`` (per joint: an offset and ``K`` cosine
and sine amplitudes, or the values of a periodic cubic spline at ``2K + 1`` equally spaced
times), ``alpha(t) = B(t) p`` and ``alpha_dot(t) = B'(t) p``.  One cycle is reconstructed
with the fourth-order Magnus step of :func:`geoswim.kinematic.simulate.simulate_gait`
(Eq. 2.11, 3.10: ``xi = -A(alpha) alpha_dot``, ``g_dot = g hat(xi)``), giving the poses
``g(t_n)`` after every step and the net motion ``g(T) = (R, p)`` in the body frame at the
start.

The objective's frame is the *mean body frame* ``Q``, the rotation nearest to the mean
attitude over the cycle, ``Q = polar(mean_n R(t_n))`` (periodic rectangle rule on the step
ends).  Starting the same loop at another phase ``t0`` conjugates the net motion,
``g(t0)^-1 g(T) g(t0)``: for a gait without net rotation ``p`` turns by ``R(t0)^T`` (the
heading of the reference link inside the cycle), and so does ``Q``, so the components of
``Q^T p`` do not depend on the start phase, where those of ``p`` do.  The components --
position ``Q^T p`` in the chosen length unit and the rotation (planar: heading ``theta``;
spatial: ``Q^T w`` with ``w`` the rotation vector of ``R``) -- give the objective

* ``"displacement"``: the component along ``direction``;
* ``"efficiency"``: that component over the metric path length
  ``s = int_0^T sqrt(alpha_dot^T M(alpha) alpha_dot) dt`` (the power metric of
  :mod:`geoswim.kinematic.metric`; the definition of the Geometric System Plotter).

Rotations per cycle are read in ``(-pi, pi]`` (``atan2``, ``SO3.log``), so a rotation
objective is capped at pi per cycle: a gait that turns further reads as turning the other way.

Gradients (exact, no finite differences of simulations)
-------------------------------------------------------
By the chain rule at the Magnus nodes,

    d xi / d p = -(dA/dalpha . B p') alpha_dot - A B',                               (O.1)

with ``dA/dalpha`` by the complex step through the connection (exact to rounding).  The
poses' tangents are then exact for the discrete reconstruction: with ``P_n`` the product of
the step maps up to step ``n``, ``dP_n P_n^-1 = sum_{k <= n} Ad_{P_k} dexp_{-Omega_k}
dOmega_k`` (a cumulative sum, :func:`_poses_tangent`), ``g^-1 dg = Ad_{g^-1}`` of the last,
and the polar factor's tangent follows from ``M = Q H`` (:func:`_polar`).
The rotation vector's derivative is ``dw = J_r(w)^-1 (R^T dR)^vee`` and the path length's

    ds/dp = sum_nodes w_n (alpha_dot^T dM/dalpha alpha_dot B + 2 (M alpha_dot)^T B') / (2 sqrt q)

(``sqrt q`` floored at ``1e-12`` of its mean where the gait stands still).

Constraints
-----------
Inequalities at ``4 (2K + 1)`` or more sampled times, enforced by SLSQP:

* every joint within its folding limit, ``|alpha_j - offset_j| <= pi - JOINT_MARGIN``, or
  within the user's ``joint_limits`` (linear in ``p``);
* every pair of non-adjacent links at least ``CLEARANCE`` link lengths apart (the distance
  between their centre-line segments, differentiated at the closest points: the envelope
  theorem, exact where the closest pair is unique);
* leakage bounds (mean body frame): the rotation other than the objective's below
  ``max_rotation`` [rad] and the translation other than the objective's below
  ``max_translation`` (length unit).  A translation objective bounds the net rotation by
  ``PURE_TOLERANCE`` (1e-3 rad) by default, planar or spatial: for a rotating gait the
  translation of one cycle is a chord of a circle that depends on the start phase, not a
  net motion.  The sideways translation is then reported (``leakage_translation``) but not
  bounded unless ``max_translation`` is given.  A spatial rotation objective bounds the
  other rotations and the translation by ``PURE_TOLERANCE`` (a pure rotation); a planar
  one (``theta``) bounds nothing.  ``inf`` removes a bound;
* displacement objectives only: each loop projected onto a pair of neighbouring joints turns
  about its mean shape in one sense (the start's), ``sigma (u_j v_{j+1} - u_{j+1} v_j) >= 0``
  with ``u`` the shape minus its mean and ``v`` its velocity.  Only the sign of the turning
  is bound, not its rate, so every ellipse and every travelling wave is admitted, and a
  convex loop whatever its timing (its mean shape lies inside it); loops that are not
  star-shaped about their mean shape are not searched.  It keeps SLSQP from sliding into
  loops run twice, which the check below would reject.

Checked on the result and on every iterate kept (not an SLSQP constraint):

* every shape valid (no folding or crossing) on ``DENSE_SAMPLES`` shapes per cycle;
* displacement objectives only: the loop goes once around -- its projection onto every pair
  of neighbouring joints winds at most once about every point (:func:`max_winding`).  The
  net motion and the path length depend on the loop, not on its timing (``xi dt = -A
  d alpha``), so the timing is free; but a loop run twice moves twice as far per "cycle".
  Efficiency needs no such check: running a loop without net rotation ``k`` times
  multiplies the motion and the path length alike.

Starts are seeded travelling waves (:func:`_start`) shrunk until valid, so results are
deterministic; the best feasible optimum wins.  A planar Fourier optimum is returned started
at the phase where the reference link points along its mean heading (:func:`_align_phase`),
so that its body frame at the start is the mean body frame; it is evaluated by
:func:`geoswim.kinematic.metric.evaluate_gait` (in the start frame; the mean-frame motion is
``GaitOptimum.displacement_mean_frame``).
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, Literal, cast, overload

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.interpolate import CubicSpline
from scipy.optimize import minimize
from threadpoolctl import threadpool_limits

from geoswim.core import budget
from geoswim.core.errors import GeoswimError
from geoswim.core.lie import SE2, SE3, SO3, LieGroup
from geoswim.core.units import LengthUnit, length_scale
from geoswim.core.validate import choice, in_range, integer
from geoswim.gaits import FourierGait, Gait
from geoswim.kinematic.bodies import LinkChain, segment_closest_parameters
from geoswim.kinematic.connection import local_connection
from geoswim.kinematic.metric import GaitEvaluation
from geoswim.kinematic.simulate import GAUSS_NODES

if TYPE_CHECKING:
    from geoswim.gaits import SplineGait

__all__ = [
    "CLEARANCE",
    "JOINT_MARGIN",
    "WINDING_SAMPLES",
    "GaitObjective",
    "GaitOptimum",
    "directions",
    "max_winding",
    "optimize_gait",
]

Array = NDArray[np.float64]

#: Joints stay this far [rad] from folding: ``|alpha_j - offset_j| <= pi - JOINT_MARGIN``.
JOINT_MARGIN = 0.2
#: Non-adjacent links stay this many (shortest) link lengths apart.
CLEARANCE = 0.05
#: Default leakage bound of spatial chains' pure motions [rad, length unit].
PURE_TOLERANCE = 1e-3
#: Shapes sampled per cycle for the final validity check of a gait.
DENSE_SAMPLES = 1024
#: Shapes sampled per cycle (at least) for the once-around check of a gait's projections.
WINDING_SAMPLES = 256

_H = 1e-30  # complex step
_SQ3 = math.sqrt(3.0)


def directions(chain: LinkChain) -> tuple[str, ...]:
    """The components of the net motion per cycle that an objective can name."""
    if chain.planar:
        return ("x", "y", "theta")
    return ("x", "y", "z", "theta_x", "theta_y", "theta_z")


# -- bases ---------------------------------------------------------------------------------


@dataclass(frozen=True)
class _Basis:
    """Scalar basis functions of one joint's curve: ``alpha_j(t) = sum_b B_b(t) p_jb``."""

    kind: str
    order: int
    period: float

    @property
    def size(self) -> int:
        return 2 * self.order + 1

    def __call__(self, t: Array) -> tuple[Array, Array]:
        """Values and time derivatives at ``t``, each (len(t), size)."""
        t = np.asarray(t, dtype=float)
        if self.kind == "fourier":
            w = 2 * np.pi * np.arange(1, self.order + 1) / self.period
            ph = t[:, None] * w
            B = np.hstack([np.ones((t.size, 1)), np.cos(ph), np.sin(ph)])
            dB = np.hstack([np.zeros((t.size, 1)), -w * np.sin(ph), w * np.cos(ph)])
            return B, dB
        n = self.size
        knots = self.period * np.arange(n + 1) / n
        eye = np.vstack([np.eye(n), np.eye(n)[:1]])
        sp = CubicSpline(knots, eye, bc_type="periodic")
        tt = np.mod(t, self.period)
        return sp(tt), sp(tt, 1)


# -- the discrete reconstruction and its tangent ----------------------------------------------


def _prefix(E: Array) -> Array:
    """Inclusive prefix products ``P_n = E_0 E_1 ... E_n`` over axis 0 (Hillis-Steele scan:
    ``log2 n`` batched products)."""
    P = E.copy()
    d = 1
    while d < P.shape[0]:
        nxt = P.copy()
        nxt[d:] = P[:-d] @ P[d:]
        P, d = nxt, 2 * d
    return P


def _omega(group: LieGroup, xi: Array, h: float) -> Array:
    """Fourth-order Magnus exponents ``Omega_n = h/2 (xi_1 + xi_2) + sqrt(3)/12 h^2
    [xi_1, xi_2]`` from twists at the two Gauss nodes, ``xi`` (n, 2, dim) -> (n, dim)."""
    x1, x2 = xi[:, 0], xi[:, 1]
    return h / 2 * (x1 + x2) + _SQ3 / 12 * h * h * np.einsum("nij,nj->ni", group.ad(x1), x2)


def _dexp_inv_free(group: LieGroup, omega: Array) -> Array:
    """``dexp_{-Omega} = sum_k (-ad_Omega)^k / (k+1)!`` (n, dim, dim), summed until the terms
    fall below rounding: ``d exp(Omega)[d Omega] = exp(Omega) hat(dexp_{-Omega} d Omega)``."""
    X = -group.ad(omega)
    out = np.broadcast_to(np.eye(X.shape[-1]), X.shape).copy()
    term = out.copy()
    for k in range(2, 60):
        term = term @ X / k
        out += term
        if np.max(np.abs(term)) < 1e-18:
            break
    return out


def _poses(group: LieGroup, xi: Array, h: float) -> Array:
    """Poses ``P_n = prod_{m <= n} exp(Omega_m)`` after every step (n, m, m), the step maps
    of :func:`geoswim.kinematic.simulate.simulate_gait`; ``P[-1] = g(T)``."""
    return _prefix(group.exp(_omega(group, xi, h)))


def _poses_tangent(group: LieGroup, xi: Array, h: float) -> tuple[Array, Array]:
    """Poses after every step ``P`` (n, m, m) and the linear maps ``C`` (n, 2, dim, dim) of
    their spatial-frame tangents,
    ``(dP_n P_n^-1)^vee = sum_{k <= n, node} C[k, node] d xi[k, node]``.

    With ``E_k = exp(Omega_k)``, ``dP_n P_n^-1 = sum_{k <= n} Ad_{P_k} hat(dexp_{-Omega_k}
    d Omega_k)``, so ``C[k] = Ad_{P_k} dexp_{-Omega_k} d Omega / d xi_k`` with
    ``d Omega / d xi_1 = h/2 - sqrt(3)/12 h^2 ad_{xi_2}`` and
    ``d Omega / d xi_2 = h/2 + sqrt(3)/12 h^2 ad_{xi_1}`` (the body-frame tangent of
    ``g = P[-1]`` is ``Ad_{g^-1}`` of the last one)."""
    omega = _omega(group, xi, h)
    P = _prefix(group.exp(omega))
    W = np.einsum("nij,njk->nik", group.Ad(P), _dexp_inv_free(group, omega))
    c = _SQ3 / 12 * h * h
    eye = np.eye(group.dim)
    d1 = h / 2 * eye - c * group.ad(xi[:, 1])
    d2 = h / 2 * eye + c * group.ad(xi[:, 0])
    return P, np.stack([W @ d1, W @ d2], axis=1)


def _polar(M: Array, dM: Array | None = None) -> tuple[Array, Array | None]:
    """Orthogonal polar factor ``Q = U V^T`` of ``M = U S V^T`` (the rotation nearest to
    ``M``) and, for tangents ``dM`` (P, d, d), ``dQ = U Y V^T`` with
    ``Y_ij = (X - X^T)_ij / (s_i + s_j)``, ``X = U^T dM V`` (from ``M = Q H``:
    ``Q^T dM - dM^T Q = (Q^T dQ) H + H (Q^T dQ)``)."""
    U, s, Vt = np.linalg.svd(M)
    Q = U @ Vt
    if dM is None:
        return Q, None
    X = U.T @ dM @ Vt.T
    Y = (X - np.swapaxes(X, -1, -2)) / (s[:, None] + s[None, :])
    return Q, U @ Y @ Vt


def _connection_derivative(chain: LinkChain, alpha: Array) -> Array:
    """``dA/dalpha`` (t, G, nj, nj), last axis the variable, by the complex step in one batched
    call of :func:`~geoswim.kinematic.connection.local_connection` for all variables."""
    nj = chain.n_joints
    a = alpha[None] + 1j * _H * np.eye(nj)[:, None, :]
    return np.moveaxis(local_connection(chain, a, check=False).imag / _H, 0, -1)


def _right_jacobian_inv(w: Array) -> Array:
    """``J_r(w)^-1 = I + [w]/2 + (1/t^2 - (1 + cos t)/(2 t sin t)) [w]^2`` (SO(3))."""
    t = float(np.linalg.norm(w))
    W = SO3.hat(w)
    c = 1 / 12 + t * t / 720 if t < 1e-4 else 1 / t**2 - (1 + math.cos(t)) / (2 * t * math.sin(t))
    return np.eye(3) + W / 2 + c * (W @ W)


# -- the objective -------------------------------------------------------------------------


@dataclass
class _Eval:
    comps: Array  # (dim,) net motion components in the start frame (length unit, rad)
    dcomps: Array | None  # (dim, P)
    frame: Array  # (dim,) the same in the mean body frame (the objective's)
    dframe: Array | None  # (dim, P)
    path: float | None = None
    dpath: Array | None = None


@dataclass
class GaitObjective:
    """Net motion per cycle of ``chain`` over a linear gait family, with exact gradients.

    ``evaluate(p, gradient)`` returns the components of the net motion (``directions``) and,
    if asked, their gradient; ``value`` the objective; ``constraints`` the inequality
    functions ``c(p) >= 0`` with Jacobians.  ``steps`` Magnus steps per cycle."""

    chain: LinkChain
    basis: _Basis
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
        T = self.basis.period
        self.set_steps(self.steps)
        n_samples = max(64, 4 * self.basis.size)
        ts = T * np.arange(n_samples) / n_samples
        self._Bs, self._dBs = self.basis(ts)
        self.orientation = np.ones(max(self.chain.n_joints - 1, 0))
        self._scale = length_scale(self.chain.lengths, self.chain.reference_link, self.length_unit)
        self._group = SE2 if self.chain.planar else SE3
        self._pairs = [
            (i, k) for i in range(self.chain.n_links) for k in range(i + 2, self.chain.n_links)
        ]
        self._cons_cache: dict[tuple[Any, ...], Array] = {}
        self._build_constraints()

    def set_steps(self, steps: int) -> None:
        """Use ``steps`` Magnus steps per cycle from now on."""
        self.steps = steps
        h = self.basis.period / steps
        self._h = h
        t = (h * np.arange(steps)[:, None] + h * GAUSS_NODES).reshape(-1)
        self._B, self._dB = self.basis(t)
        self._cache = {}

    @property
    def n_params(self) -> int:
        """Number of optimisation parameters: the basis coefficients of every joint."""
        return self.chain.n_joints * self.basis.size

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
        A = local_connection(chain, alpha, check=False)  # (t, G, nj); validity is a constraint
        xi = -np.einsum("tgj,tj->tg", A, adot)
        n, d = self.steps, g_.matrix_size - 1
        ev: _Eval
        self.n_simulations += 1
        if not gradient:
            P = _poses(g_, xi.reshape(n, 2, -1), self._h)
            Q, _ = _polar(P[:, :d, :d].mean(axis=0))
            comps = self._components(P[-1])
            ev = _Eval(comps, None, self._in_frame(comps, Q)[0], None)
        else:
            self.n_gradients += 1
            P, C = _poses_tangent(g_, xi.reshape(n, 2, -1), self._h)
            dA = _connection_derivative(chain, alpha)  # (t, G, nj, nj), last = variable
            dAa = np.einsum("tglk,tl->tgk", dA, adot)  # d(A adot)/d alpha_k
            # Eq. O.1: dxi[t, :, j, b] = -(dAa[t, :, j] B[t, b] + A[t, :, j] dB[t, b])
            dxi = -(
                np.einsum("tgj,tb->tgjb", dAa, self._B) + np.einsum("tgj,tb->tgjb", A, self._dB)
            ).reshape(n, 2, g_.dim, nj * nb)
            # spatial-frame tangents of the poses after every step (n, dim, P)
            eta = np.cumsum(np.einsum("nkgh,nkhq->ngq", C, dxi), axis=0)
            g = P[-1]
            delta = g_.Ad(g_.inverse(g)) @ eta[-1]  # body-frame tangent of g(T)
            comps, dcomps = self._components(g, g @ g_.hat(delta.T))
            # the mean body frame: dR_n = hat(eta_n)_rot R_n
            R = P[:, :d, :d]
            dR = g_.hat(np.swapaxes(eta, 1, 2))[..., :d, :d] @ R[:, None]
            Q, dQ = _polar(R.mean(axis=0), dR.mean(axis=0))
            frame, dframe = self._in_frame(comps, Q, dcomps, dQ)
            ev = _Eval(comps, dcomps, frame, dframe)
        if self.objective == "efficiency":
            ev.path, ev.dpath = self._path(alpha, adot, gradient)
        if len(self._cache) > 64:
            self._cache.clear()
        self._cache[key] = ev
        return ev

    def _in_frame(
        self, c: Array, Q: Array, dc: Array | None = None, dQ: Array | None = None
    ) -> tuple[Array, Array | None]:
        """Components ``c`` of the net motion (start frame) in the mean body frame ``Q``: the
        translation ``Q^T p`` and, spatial, the rotation vector ``Q^T w`` (planar: the heading
        is frame-free); with tangents when ``dc``, ``dQ`` are given."""
        d = Q.shape[0]
        k = d if self.chain.planar else 2 * d
        out = c.copy()
        for s in range(0, k, d):
            out[s : s + d] = Q.T @ c[s : s + d]
        if dc is None or dQ is None:
            return out, None
        dout = dc.copy()
        for s in range(0, k, d):
            dout[s : s + d] = Q.T @ dc[s : s + d] + np.einsum("qij,i->jq", dQ, c[s : s + d])
        return out, dout

    @overload
    def _components(self, g: Array, dg: None = None) -> Array: ...
    @overload
    def _components(self, g: Array, dg: Array) -> tuple[Array, Array]: ...
    def _components(self, g: Array, dg: Array | None = None) -> Array | tuple[Array, Array]:
        L = self._scale
        if self.chain.planar:
            c = np.array([g[0, 2] / L, g[1, 2] / L, math.atan2(g[1, 0], g[0, 0])])
            if dg is None:
                return c
            den = g[0, 0] ** 2 + g[1, 0] ** 2
            dth = (g[0, 0] * dg[:, 1, 0] - g[1, 0] * dg[:, 0, 0]) / den
            return c, np.vstack([dg[:, 0, 2] / L, dg[:, 1, 2] / L, dth])
        R = g[:3, :3]
        w = SO3.log(R)
        c = np.concatenate([g[:3, 3] / L, w])
        if dg is None:
            return c
        delta = SO3.vee(np.einsum("ji,pjk->pik", R, dg[:, :3, :3]))  # (R^T dR)^vee
        dw = delta @ _right_jacobian_inv(w).T
        return c, np.vstack([dg[:, :3, 3].T / L, dw.T])

    def _path(self, alpha: Array, adot: Array, gradient: bool) -> tuple[float, Array | None]:
        """Metric path length (Gauss quadrature on the Magnus nodes) and its gradient, with
        ``dM/dalpha`` by the complex step (one batched call for all joints)."""
        nj = self.chain.n_joints
        metric = self.metric
        if metric is None:
            raise GeoswimError("the efficiency objective needs a metric (e.g. power_metric)")
        if gradient:
            Mc = metric(self.chain, alpha[None] + 1j * _H * np.eye(nj)[:, None, :])
            M, dM = Mc[0].real, np.moveaxis(Mc.imag / _H, 0, -1)  # dM[..., k] = dM/dalpha_k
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

    # constraints
    def _leak_indices(self) -> tuple[list[int], list[int]]:
        dim = 3 if self.chain.planar else 6
        trans = list(range(2 if self.chain.planar else 3))
        rot = [k for k in range(dim) if k not in trans]
        return [k for k in rot if k != self.component], [k for k in trans if k != self.component]

    def leakage(self, comps: Array) -> tuple[float, float]:
        """Rotation [rad] and translation (length unit) other than the objective's."""
        rot, trans = self._leak_indices()
        return float(np.linalg.norm(comps[rot])), float(np.linalg.norm(comps[trans]))

    def _build_constraints(self) -> None:
        nj = self.chain.n_joints
        lim = self.joint_limits
        if lim is None:
            off = self.chain.offsets
            lim = np.column_stack([off - np.pi + JOINT_MARGIN, off + np.pi - JOINT_MARGIN])
        self._lim = lim
        families = [(self._joint_family, j) for j in range(2 * nj)]
        families += [(self._clearance_family, m) for m in range(len(self._pairs))]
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
        self.leak_constraints = []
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

    @property
    def constraints(self) -> list[dict[str, Any]]:
        """SLSQP inequality constraints ``c(p) >= 0`` with their Jacobians: shape validity
        (joint limits, clearance, star shape) and the leakage bounds."""
        return self.shape_constraints + self.leak_constraints

    def _family(
        self,
        p: Array,
        family: Callable[[Array, int, bool], tuple[Array, Array | None]],
        m: int,
        gradient: bool,
    ) -> Array:
        """A family's sampled values ``c >= 0`` or their Jacobian, cached per point."""
        key = (family.__name__, m, p.tobytes(), gradient)
        hit = self._cons_cache.get(key)
        if hit is None:
            c, J = family(p, m, gradient)
            hit = J if gradient else c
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

    def _clearance_family(self, p: Array, m: int, gradient: bool) -> tuple[Array, Array | None]:
        """Distance of the ``m``-th pair of non-adjacent links over ``CLEARANCE`` times the
        shortest link, minus one.  The derivative is the distance's at the fixed closest-point
        parameters (envelope theorem), by the complex step in each joint."""
        i, k = self._pairs[m]
        scale = CLEARANCE * min(self.chain.lengths)
        alpha = self._sample_shapes(p)
        start, end = self.chain.link_segments(alpha)
        s, t = segment_closest_parameters(start[:, i], end[:, i], start[:, k], end[:, k])

        def dist(start: Array, end: Array) -> Array:
            diff = start[..., i, :] + s[:, None] * (end[..., i, :] - start[..., i, :])
            diff = diff - start[..., k, :] - t[:, None] * (end[..., k, :] - start[..., k, :])
            return np.sqrt(np.sum(diff * diff, -1))

        c = dist(start, end) / scale - 1.0
        if not gradient:
            return c, None
        nj, S = self.chain.n_joints, alpha.shape[0]
        a = alpha[None] + 1j * _H * np.eye(nj)[:, None, :]
        dd = dist(*self.chain.link_segments(a)).imag.T / (_H * scale)  # (S, nj)
        return c, (dd[:, :, None] * self._Bs[:, None, :]).reshape(S, -1)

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

    def orient(self, p: Array) -> None:
        """Take the turning sense of each neighbouring-joint pair from the loop ``p``."""
        nj, nb = self.chain.n_joints, self.basis.size
        P = p.reshape(nj, nb)
        u = (self._Bs - self._Bs.mean(axis=0)) @ P.T
        v = self._dBs @ P.T
        cross = (u[:, :-1] * v[:, 1:] - u[:, 1:] * v[:, :-1]).mean(axis=0)
        self.orientation = np.where(cross >= 0, 1.0, -1.0)

    def winds_once(self, p: Array) -> bool:
        """Whether the loop ``p`` goes once around: the projection onto every pair of
        neighbouring joints winds at most once about every point (:func:`max_winding`)."""
        n = max(WINDING_SAMPLES, 16 * self.basis.size)
        alpha = self.gait(p).sample(n)
        return all(max_winding(alpha[:, j : j + 2]) <= 1 for j in range(self.chain.n_joints - 1))

    def violation(self, p: Array) -> float:
        """Largest violation of the sampled shape constraints (0 when they hold)."""
        return max(0.0, *(-float(np.min(c["fun"](p))) for c in self.shape_constraints))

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
        B, _ = _Basis(self.basis.kind, self.basis.order, gait.period)(t)
        P = cast(Array, np.linalg.lstsq(B, gait.alpha(t), rcond=None)[0])
        return P.T.reshape(-1)


# -- result --------------------------------------------------------------------------------


@dataclass
class GaitOptimum:
    """The best gait found, its evaluation (:class:`geoswim.kinematic.metric.GaitEvaluation`,
    net motion in the body frame at the start), ``value`` and ``displacement_mean_frame`` (the
    net motion per cycle in the mean body frame, the objective's; length unit and rad), the
    leakage (mean frame), the optimiser's ``history`` (one record per iteration: start,
    iteration, value), the numbers of simulated cycles and gradient evaluations, and whether
    it was cancelled."""

    gait: Gait
    evaluation: GaitEvaluation
    value: float
    objective: str
    direction: str
    history: list[dict[str, Any]]
    n_simulations: int
    n_gradients: int
    cancelled: bool
    seconds: float
    leakage_rotation: float
    leakage_translation: float
    displacement_mean_frame: Array
    starts: list[dict[str, Any]] = field(default_factory=list)

    def summary(self) -> dict[str, Any]:
        """The evaluation's fields plus the optimiser's."""
        out = dict(self.evaluation.summary())
        out.update(
            {
                "objective": self.objective,
                "direction": self.direction,
                "objective_value": self.value,
                "leakage_rotation_per_cycle": self.leakage_rotation,
                "leakage_translation_per_cycle": self.leakage_translation,
                "displacement_per_cycle_mean_frame": self.displacement_mean_frame,
                "n_simulations": self.n_simulations,
                "n_gradients": self.n_gradients,
                "iterations": len(self.history),
                "cancelled": self.cancelled,
                "seconds": self.seconds,
            }
        )
        return out


class _Cancelled(Exception):
    pass


def max_winding(loop: ArrayLike) -> int:
    """Largest ``|winding number|`` about any point of the plane of the closed polygon through
    the points ``loop`` (S, 2) (the last point joins the first).

    The winding number is constant on each face of the plane cut by the polygon and changes by
    one across an edge; when the polygon crosses itself every face touches a crossing, so the
    largest value is found among the four points just beside each crossing (winding number by
    the sum of the signed angles the edges subtend).  A polygon without crossings is simple
    and winds at most once."""
    a = np.asarray(loop, dtype=float)
    d = np.roll(a, -1, axis=0) - a
    S = a.shape[0]

    def cross(u: Array, v: Array) -> Array:
        return u[..., 0] * v[..., 1] - u[..., 1] * v[..., 0]

    den = cross(d[:, None], d[None, :])
    r = a[None, :] - a[:, None]  # r[i, k] = a_k - a_i
    with np.errstate(divide="ignore", invalid="ignore"):
        t = cross(r, d[None, :]) / den
        u = cross(r, d[:, None]) / den
    i, k = np.nonzero((t >= 0) & (t < 1) & (u >= 0) & (u < 1) & (den != 0))
    keep = (k > i + 1) & ~((i == 0) & (k == S - 1))  # each pair once, neighbours excluded
    i, k = i[keep], k[keep]
    if i.size == 0:
        return 1 if S > 2 else 0
    X = a[i] + t[i, k, None] * d[i]
    n1 = np.linalg.norm(d[i], axis=1, keepdims=True)
    n2 = np.linalg.norm(d[k], axis=1, keepdims=True)
    e1, e2 = d[i] / n1, d[k] / n2
    step = 1e-2 * np.minimum(n1, n2)
    z = np.concatenate([X + step * (s1 * e1 + s2 * e2) for s1 in (-1, 1) for s2 in (-1, 1)])
    v0 = a[None, :] - z[:, None]
    v1 = np.roll(a, -1, axis=0)[None, :] - z[:, None]
    turn = np.arctan2(cross(v0, v1), np.sum(v0 * v1, axis=-1)).sum(axis=1)
    return int(np.max(np.abs(np.rint(turn / (2 * np.pi)))))


def _start(problem: GaitObjective, rng: np.random.Generator) -> Array:
    """A seeded valid start: a travelling wave ``alpha_j = c_j + a (cos(w t - j phi), ...)``
    (first harmonic of random amplitude ``a`` about 0.6 rad, the same for every joint, and a
    random phase lag ``phi`` per joint between pi/8 and pi/2, so every neighbouring pair
    traces an ellipse) about a random centre, with small random higher harmonics (a fifth of
    it, decaying like 1/k^2); shrunk towards the straight shape (or the middle of the joint
    limits) until every sampled shape satisfies the shape constraints and the loop goes once
    around."""
    chain, basis = problem.chain, problem.basis
    nj, K = chain.n_joints, basis.order
    home = chain.offsets
    for _ in range(50):
        if problem.joint_limits is None:
            home = chain.offsets
            centre = home + rng.uniform(-1.0, 1.0, nj)
        else:
            lo, hi = problem.joint_limits[:, 0], problem.joint_limits[:, 1]
            centre = home = lo + (hi - lo) * rng.uniform(0.3, 0.7, nj)
        amp = rng.normal(0.0, 0.6, (nj, 2, K)) * np.r_[1.0, 0.2 / np.arange(2, K + 1) ** 2]
        size, lag = rng.uniform(0.3, 0.9), rng.uniform(np.pi / 8, np.pi / 2)
        ph = rng.uniform(0.0, 2 * np.pi) - lag * np.arange(nj)
        amp[:, 0, 0], amp[:, 1, 0] = size * np.cos(ph), size * np.sin(ph)
        for _ in range(30):
            gait = FourierGait(centre, amp[:, 0], amp[:, 1], basis.period)
            p = _fourier_params(gait) if basis.kind == "fourier" else problem.params_of(gait)
            problem.orient(p)
            if all(np.min(c["fun"](p)) > 1e-6 for c in problem.shape_constraints):
                if problem.winds_once(p):
                    return p
                break  # the higher harmonics curl the loop: draw again
            amp *= 0.85
            centre = home + 0.9 * (centre - home)
    if problem.joint_limits is not None:
        home = problem.joint_limits.mean(axis=1)
    still = problem.params_of(FourierGait(home, np.zeros((nj, 1)), np.zeros((nj, 1))))
    if not all(np.min(c["fun"](still)) > 0 for c in problem.shape_constraints):
        raise GeoswimError(
            "no valid start gait: at the middle of the joint limits non-adjacent links come "
            f"closer than {CLEARANCE} link lengths; move the joint limits"
        )
    raise GeoswimError(
        "no valid start gait found in 50 seeded draws: try another seed or a lower order"
    )


def _align_phase(chain: LinkChain, gait: FourierGait, steps: int = 1024) -> FourierGait:
    """The same loop started at the phase ``t0`` where the reference link's heading equals
    its circular mean over the cycle, so that the body frame at the start is the mean body
    frame (planar chains): ``alpha(t + t0)``, exact for a Fourier gait.  The heading is
    simulated at ``steps`` steps and ``t0`` linearly interpolated between them (an error in
    ``t0`` turns the motion by ``theta_dot dt0``; its component along it changes to second
    order)."""
    from geoswim.kinematic.simulate import simulate_gait

    tr = simulate_gait(chain, gait, steps_per_cycle=steps)
    R = tr.rotations
    heading = np.unwrap(np.arctan2(R[:, 1, 0], R[:, 0, 0]))
    mean = math.atan2(float(np.mean(np.sin(heading[1:]))), float(np.mean(np.cos(heading[1:]))))
    f = np.angle(np.exp(1j * (heading - mean)))  # wrapped to (-pi, pi]
    k = np.nonzero((f[:-1] <= 0) & (f[1:] > 0) | (f[:-1] >= 0) & (f[1:] < 0))[0]
    if k.size == 0:
        return gait
    i = int(k[0])
    t0 = float(tr.t[i] + (tr.t[i + 1] - tr.t[i]) * f[i] / (f[i] - f[i + 1]))
    w = 2 * np.pi * np.arange(1, gait.order + 1) * t0 / gait.period
    c, s = np.cos(w), np.sin(w)
    return FourierGait(
        gait.offset, gait.cos * c + gait.sin * s, gait.sin * c - gait.cos * s, gait.period,
        gait.name,
    )  # fmt: skip


def _fourier_params(g: FourierGait) -> Array:
    return np.hstack([g.offset[:, None], g.cos, g.sin]).reshape(-1)


#: Largest finite leakage bound (per cycle, rad or length units): beyond it nothing is bounded.
MAX_BOUND = 1e6


def _bound(name: str, value: float | None) -> float | None:
    """A leakage bound: in ``(0, MAX_BOUND]``, or None / infinity for none."""
    if value is None or (isinstance(value, float) and value == math.inf):
        return None
    return in_range(name, value, 0.0, MAX_BOUND, closed=(False, True))


def _resolve_direction(chain: LinkChain, direction: str) -> int:
    opts = directions(chain)
    return opts.index(choice("direction", direction, opts))


def _limits(
    chain: LinkChain, joint_limits: Sequence[Sequence[float]] | ArrayLike | None
) -> Array | None:
    if joint_limits is None:
        return None
    lim = np.asarray(joint_limits, dtype=float)
    if lim.shape != (chain.n_joints, 2) or not np.all(np.isfinite(lim)):
        raise GeoswimError(
            f"joint_limits must give (low, high) for each of the {chain.n_joints} joints"
        )
    if np.any(lim[:, 1] <= lim[:, 0]):
        raise GeoswimError("joint_limits: each low must be below its high")
    off = chain.offsets
    if np.any(lim[:, 0] < off - np.pi) or np.any(lim[:, 1] > off + np.pi):
        raise GeoswimError("joint_limits must lie within pi of the straight shape (no folding)")
    return lim


def optimize_gait(
    chain: LinkChain,
    *,
    objective: str = "displacement",
    direction: str = "x",
    order: int = 4,
    basis: str = "fourier",
    starts: int = 8,
    seed: int = 0,
    initial: Gait | None = None,
    max_rotation: float | None = None,
    max_translation: float | None = None,
    joint_limits: Sequence[Sequence[float]] | ArrayLike | None = None,
    callback: Callable[[int, float, object], bool | None] | None = None,
    length_unit: LengthUnit = "link",
    steps_per_cycle: int | None = None,
    max_iterations: int = 200,
) -> GaitOptimum:
    """Maximise the net motion per cycle along ``direction`` (``"displacement"``) or it over
    the metric path length (``"efficiency"``) over gaits of ``order`` harmonics (Fourier) or
    ``2 order + 1`` points per joint (periodic cubic spline), from ``starts`` seeded random
    starts (the first one ``initial`` if given); see the module docstring for the method.

    The motion is measured in the mean body frame, so the value does not depend on where in
    the loop the cycle starts.  ``max_rotation`` [rad] and ``max_translation``
    (``length_unit``) bound the per-cycle motion other than the objective's (``None``: the
    defaults of the module docstring -- translation objectives ``max_rotation = 1e-3``;
    spatial rotation objectives both ``1e-3``; planar ``theta`` none; ``math.inf``: no bound);
    ``joint_limits`` gives (low, high) per joint.  ``callback(iteration, value, gait)``
    runs after every iteration; returning True stops the search, which then returns the best
    feasible gait so far, flagged ``cancelled`` (if none met the leakage bounds yet, the best
    valid one, its leakage in ``leakage_rotation`` / ``leakage_translation``)."""
    from geoswim.kinematic.metric import evaluate_gait, power_metric

    if not isinstance(chain, LinkChain):
        raise GeoswimError("chain must be a LinkChain (see geoswim.kinematic.bodies)")
    objective = choice("objective", objective, ("displacement", "efficiency"))
    basis = choice("basis", basis, ("fourier", "spline"))
    comp = _resolve_direction(chain, direction)
    order = integer("order", order, minimum=1)
    starts = integer("starts", starts, minimum=1)
    seed = integer("seed", seed, minimum=0)
    max_iterations = integer("max_iterations", max_iterations, minimum=1)
    steps = integer(
        "steps_per_cycle",
        max(48, 12 * order) if steps_per_cycle is None else steps_per_cycle,
        minimum=8,
    )
    n_params = chain.n_joints * (2 * order + 1)
    budget.check(
        f"optimising a gait of order {order} from {starts} starts",
        nbytes=float(steps) * n_params * chain.n_joints * 8 * 4,
        seconds=float(starts) * max_iterations * steps * n_params * 1e-6,
        advice="ask for a lower order or fewer starts",
    )
    rotation = direction.startswith("theta")
    if max_rotation is None and (not rotation or not chain.planar):
        max_rotation = PURE_TOLERANCE  # translation: no net rotation; spatial turn: about one axis
    if max_translation is None and rotation and not chain.planar:
        max_translation = PURE_TOLERANCE  # spatial rotation: a pure rotation
    max_rotation = _bound("max_rotation", max_rotation)
    max_translation = _bound("max_translation", max_translation)
    problem = GaitObjective(
        chain,
        _Basis(basis, order, 1.0),
        objective,
        comp,
        steps,
        length_unit=length_unit,
        max_rotation=max_rotation,
        max_translation=max_translation,
        joint_limits=_limits(chain, joint_limits),
        metric=power_metric,
    )
    cons = problem.constraints
    rng = np.random.default_rng(seed)
    t0 = time.perf_counter()
    history: list[dict[str, Any]] = []
    runs: list[dict[str, Any]] = []
    best: dict[str, Any] = {"value": -math.inf, "p": None}
    valid: dict[str, Any] = {
        "value": -math.inf,
        "p": None,
    }  # leakage bounds not met: kept for a cancel
    cancelled = False
    tol = 1e-7

    def feasible(p: Array, leak: bool = True) -> bool:
        """Constraints met at the samples, every shape valid on a dense sample, the loop
        once around (displacement objectives) and (``leak``) the leakage bounds met."""
        return (
            problem.violation(p) <= tol
            and (not leak or problem.leak_ok(p))
            and bool(np.all(chain.valid_shapes(problem.gait(p).sample(DENSE_SAMPLES))))
            and (objective == "efficiency" or problem.winds_once(p))
        )

    def consider(p: Array, value: float) -> None:
        if value > best["value"] and feasible(p):
            best.update(value=value, p=p.copy())
        elif best["p"] is None and value > valid["value"] and feasible(p, leak=False):
            valid.update(value=value, p=p.copy())

    stages = (100.0, 10.0, 1.0) if problem.leak_constraints else (1.0,)
    limits = threadpool_limits(1)  # small dense algebra: threads only contend
    for k in range(starts):
        if k == 0 and initial is not None:
            if getattr(initial, "n", None) != chain.n_joints:
                raise GeoswimError(f"initial gait must have {chain.n_joints} shape variables")
            p0 = problem.params_of(initial)
        else:
            p0 = _start(problem, rng)
        if problem.value(p0) < 0:  # run the loop backwards: the sign of the motion flips
            p0 = problem.params_of(problem.gait(p0).reversed())
        problem.orient(p0)
        consider(p0, float(problem.value(p0)))
        it = [0]

        def cb(xk: Array, k: int = k, it: list[int] = it) -> None:
            it[0] += 1
            v = float(problem.value(xk))
            history.append({"start": k, "iteration": it[0], "value": v})
            consider(xk, v)
            if callback is not None and callback(len(history), v, problem.gait(xk)):
                raise _Cancelled

        try:
            x, message = p0, ""
            for scale in stages:  # continuation: relaxed leakage bounds first
                problem.leak_scale = scale
                # the tight bounds at twice the steps: leakage resolved well below its bound
                problem.set_steps(steps if scale > 1 or len(stages) == 1 else 2 * steps)
                res = minimize(
                    lambda p: -problem.value(p),
                    x,
                    jac=lambda p: -problem.value(p, True)[1],
                    constraints=cons,
                    bounds=problem.bounds(),
                    method="SLSQP",
                    callback=cb,
                    options={"maxiter": max_iterations, "ftol": 1e-8},
                )
                x, message = res.x, str(res.message)
            v = float(problem.value(x))
            consider(x, v)
            runs.append(
                {
                    "start": k,
                    "value": v,
                    "iterations": it[0],
                    "feasible": feasible(x),
                    "gait": problem.gait(x, f"start {k}"),
                    "message": message,
                }
            )
        except _Cancelled:
            cancelled = True
            break
    limits.unregister()
    if best["p"] is None and cancelled and valid["p"] is not None:
        best = valid  # cancelled before the leakage bounds were met: its leakage is reported
    if best["p"] is None:
        raise GeoswimError(
            "no start reached a gait that satisfies the constraints: "
            "loosen max_rotation / max_translation or add starts"
        )
    p = best["p"]
    if chain.planar and basis == "fourier":  # start where the start frame is the mean frame
        p = _fourier_params(_align_phase(chain, cast(FourierGait, problem.gait(p))))
    gait = problem.gait(p)
    evaluation = evaluate_gait(chain, gait, direction=direction, length_unit=length_unit)
    frame = problem.evaluate(p, False).frame
    leak_r, leak_t = problem.leakage(frame)
    return GaitOptimum(
        gait=gait,
        evaluation=evaluation,
        value=float(problem.value(p)),
        objective=objective,
        direction=direction,
        history=history,
        n_simulations=problem.n_simulations,
        n_gradients=problem.n_gradients,
        cancelled=cancelled,
        seconds=time.perf_counter() - t0,
        leakage_rotation=leak_r,
        leakage_translation=leak_t,
        displacement_mean_frame=frame,
        starts=runs,
    )
