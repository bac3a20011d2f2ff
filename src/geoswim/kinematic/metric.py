"""The power metric of a kinematic swimmer, path length, energy and efficiency of gaits.

A link's body twist is ``xi_i = Ad_i (xi + sum_{k in path(i)} s_k zeta_k alpha_dot_k)``
(notation of :mod:`geoswim.kinematic.connection`); with the body velocity eliminated by the
connection, ``xi = -A alpha_dot``, it is ``xi_i = J_i^full alpha_dot`` with the full link
Jacobian ``J_i^full = J_i - Ad_i A``.  The fluid does work ``-xi_i^T R_i xi_i`` on link i, so
the power the swimmer dissipates is the quadratic form

    P = alpha_dot^T M(alpha) alpha_dot,   M = sum_i (J_i^full)^T R_i J_i^full,

the Riemannian metric of the Geometric System Plotter's efficiency work (Ramasamy and Hatton,
"The geometry of optimal gaits for drag-dominated kinematic systems", 2019).  In the
recursive terms (locked resistances ``Omega_i``, outboard sums ``S_k``, signed joint twists
``z_k = s_k zeta_k``, ``omega_alpha[:, k] = S_k z_k``), the sum collapses to

    M_kl = z_k^T S_{far(k, l)} z_l [k, l on one side of the reference link]
           - (A^T omega_alpha)_kl - (omega_alpha'^T A)_kl + (A^T omega_xi A)_kl,

``far(k, l)`` the joint farther from the reference link and ``omega_alpha' `` built with
``S_k^T``: the n x n entries cost O(1) each, and ``P`` along a gait costs O(N) without forming
``M`` (:func:`power`).  For a drag model in SI units (RFT coefficients in N s m^-2, lengths in
m) ``P`` is in W.

When the links interact (the grand resistance ``R_ij`` of
:class:`~geoswim.kinematic.connection.ChainTerms`), with ``Z_j`` the signed joint twists on
link j's path (``V_j = xi + Z_j alpha_dot`` its body-frame twist),

    P = sum_ij V_i^T R_ij V_j,   M = sum_ij (Z_i - A)^T R_ij (Z_j - A).

Along a gait ``alpha(t)`` of period ``T``:

* path length ``s = int_0^T sqrt(alpha_dot^T M alpha_dot) dt`` (independent of the timing);
* energy per cycle ``E = int_0^T P dt >= s^2 / T``, with equality exactly when the gait runs
  at constant metric speed (Cauchy-Schwarz); see :func:`constant_speed`;
* efficiency (the Geometric System Plotter's definition) ``|d| / s``, ``d`` the net
  displacement per cycle along a chosen direction in a chosen length unit.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from geoswim.core.errors import GeoswimError
from geoswim.core.hydro import planar_indices
from geoswim.core.units import LengthUnit, length_scale, unit_suffix
from geoswim.core.validate import integer
from geoswim.gaits.base import Gait, check_gait, period_quadrature, sample_times
from geoswim.gaits.retime import RetimedGait, hermite_min_rate
from geoswim.kinematic.bodies import LinkChain
from geoswim.kinematic.connection import chain_terms, row_labels
from geoswim.kinematic.netmotion import check_frame, net_motion

__all__ = [
    "DIRECTIONS",
    "EVALUATION_STEPS",
    "GaitEvaluation",
    "constant_speed",
    "energy_per_cycle",
    "evaluate_gait",
    "path_length",
    "power",
    "power_metric",
]

Array = NDArray[np.float64]

#: Magnus steps per cycle of :func:`evaluate_gait` by default.
EVALUATION_STEPS = 400

#: Directions along which displacement and efficiency are measured; ``None`` (the default of
#: :func:`evaluate_gait`) means the length of the net translation ``||p||``.
DIRECTIONS = {
    True: ("x", "y", "theta"),
    False: ("x", "y", "z", "theta_x", "theta_y", "theta_z"),
}


def _reduced(chain: LinkChain, alpha: ArrayLike) -> tuple[Array, Array, Array, Array, Any]:
    """Recursive terms restricted to the group's components (planar: vx, vy, wz), and the
    grand resistance (``None`` for isolated links)."""
    terms = chain_terms(chain, alpha)
    if not chain.planar:
        return terms.omega, terms.outboard, terms.zeta, terms.total, terms.grand
    idx = np.asarray(planar_indices)
    sq = (..., idx[:, None], idx[None, :])
    return (
        terms.omega[sq],
        terms.outboard[sq],
        terms.zeta[..., idx],
        terms.total[sq],
        None if terms.grand is None else terms.grand[sq],
    )


def _path_twists(chain: LinkChain, z: Array) -> Array:
    """``Z (..., n_links, dim, n_joints)``: column k of link j is ``z_k`` when joint k lies
    between the reference link and link j, zero otherwise."""
    r = chain.reference_link
    j = np.arange(chain.n_links)[:, None]
    k = np.arange(chain.n_joints)[None, :]
    on_path = ((k >= r) & (k < j)) | ((k >= j) & (k < r))
    return np.swapaxes(z, -1, -2)[..., None, :, :] * on_path[:, None, :]


def power_metric(chain: LinkChain, alpha: ArrayLike) -> Array:
    """``M(alpha)`` with ``P = alpha_dot^T M alpha_dot`` (module docstring), shape
    (..., n_joints, n_joints); keeps complex input complex (complex-step derivatives)."""
    alpha = np.asarray(alpha)
    _, S, z, total, grand = _reduced(chain, alpha)
    W = np.einsum("...kij,...kj->...ki", S, z)  # S_k z_k: the columns of omega_alpha
    if grand is not None:
        A = np.linalg.solve(total, np.swapaxes(W, -1, -2))
        V = _path_twists(chain, z) - A[..., None, :, :]
        return np.einsum("...iak,...ijab,...jbl->...kl", V, grand, V)
    Wt = np.einsum("...kji,...kj->...ki", S, z)  # S_k^T z_k
    A = np.linalg.solve(total, np.swapaxes(W, -1, -2))
    G = np.einsum("...ki,...li->...kl", z, W)  # z_k^T S_l z_l
    Gt = np.einsum("...ki,...li->...kl", Wt, z)  # z_k^T S_k z_l
    k = np.arange(chain.n_joints)
    r = chain.reference_link
    far = k >= r
    same = far[:, None] == far[None, :]
    # On the far side the larger index is farther out, on the near side the smaller one.
    l_out = np.where(far[:, None], k[None, :] >= k[:, None], k[None, :] <= k[:, None])
    C = np.where(same, np.where(l_out, G, Gt), 0.0)
    AtW = np.einsum("...ik,...il->...kl", A, np.swapaxes(W, -1, -2))
    WtA = np.einsum("...ki,...il->...kl", Wt, A)
    AtOA = np.einsum("...ik,...ij,...jl->...kl", A, total, A)
    return C - AtW - WtA + AtOA


def power(chain: LinkChain, alpha: ArrayLike, alpha_dot: ArrayLike) -> Array:
    """Dissipated power ``P = sum_i xi_i^T R_i xi_i`` at shapes ``alpha`` and rates
    ``alpha_dot`` (both (..., n_joints)), in O(N) per shape: the link twists are cumulative
    sums along the chain (module docstring); equals ``alpha_dot^T M alpha_dot``."""
    alpha = np.asarray(alpha)
    ad = np.asarray(alpha_dot)
    omega, S, z, total, grand = _reduced(chain, alpha)
    c = z * ad[..., None]  # z_k alpha_dot_k
    W = np.einsum("...kij,...kj->...i", S, c)  # omega_alpha alpha_dot
    xi = -np.linalg.solve(total, W[..., None])[..., 0]
    zero = np.zeros_like(c[..., :1, :])
    Cp = np.concatenate([zero, np.cumsum(c, axis=-2)], axis=-2)  # Cp[m] = sum_{k<m} c_k
    r = chain.reference_link
    sgn = np.sign(np.arange(chain.n_links) - r)[:, None]
    V = xi[..., None, :] + sgn * (Cp - Cp[..., r : r + 1, :])
    if grand is not None:
        return np.einsum("...ma,...mnab,...nb->...", V, grand, V)
    return np.einsum("...ni,...nij,...nj->...", V, omega, V)


def _samples(gait: Gait, samples: int | None) -> int:
    n = 4 * gait.resolution if samples is None else integer("samples", samples, minimum=8)
    return int(n)


def path_length(chain: LinkChain, gait: Gait, *, samples: int | None = None) -> float:
    """``s = int_0^T sqrt(alpha_dot^T M alpha_dot) dt``, the gait's length under the power
    metric [sqrt(J s) for SI drag]; quadrature of :func:`~geoswim.gaits.period_quadrature`
    with ``samples`` nodes (default ``4 * gait.resolution``)."""
    gait = check_gait(gait)
    t, w = period_quadrature(gait, _samples(gait, samples))
    P = power(chain, gait.alpha(t), gait.alpha_dot(t))
    return float(np.sum(w * np.sqrt(np.maximum(P, 0.0))))


def energy_per_cycle(chain: LinkChain, gait: Gait, *, samples: int | None = None) -> float:
    """``E = int_0^T alpha_dot^T M alpha_dot dt`` [J for SI drag] at the gait's own period."""
    gait = check_gait(gait)
    t, w = period_quadrature(gait, _samples(gait, samples))
    return float(np.sum(w * power(chain, gait.alpha(t), gait.alpha_dot(t))))


def constant_speed(
    chain: LinkChain, gait: Gait, *, knots: int | None = None, period: float | None = None
) -> RetimedGait:
    """``gait`` re-timed to constant metric speed ``sqrt(alpha_dot^T M alpha_dot) = s / T``,
    the timing that minimises the energy per cycle of the loop (``E = s^2 / T``).

    Phase knots ``u_j`` (``knots`` + 1 of them, default ``4 * gait.resolution``, every break
    among them) are mapped to the times ``t_j = T s(u_j) / s`` at which the re-timed gait
    reaches them (``s(u)`` the metric arc length, Gauss-Legendre on each interval); the rates
    at both ends of each interval are ``du/dt = (s / T) / v(u)``, ``v`` the base gait's metric
    speed (one-sided at breaks), and :class:`~geoswim.gaits.RetimedGait` interpolates the map
    by cubic Hermite pieces, so the speed is constant to O(h^3) in the knot spacing ``h``
    (the constant grows where the base gait nearly stalls: add knots there).  Where a piece
    would not be monotone, the knots are doubled (up to three times)."""
    gait = check_gait(gait)
    J = 4 * gait.resolution if knots is None else integer("knots", knots, minimum=4)
    T = gait.period if period is None else float(period)
    if not (math.isfinite(T) and T > 0):
        raise GeoswimError(f"period must be positive, got {period}")
    Tb = gait.period

    def speed(x: Array) -> Array:
        return np.sqrt(np.maximum(power(chain, gait.alpha(x), gait.alpha_dot(x)), 0.0))

    xg, wg = np.polynomial.legendre.leggauss(8)
    for attempt in range(4):
        u = sample_times(Tb, gait.breaks, int(J) * 2**attempt + 1)
        lo, du = u[:-1], np.diff(u)
        nodes = lo[:, None] + du[:, None] * (xg + 1) / 2
        pieces = np.sum(speed(nodes) * wg, axis=1) * du / 2
        S = float(pieces.sum())
        v_start = speed(lo)
        v_end = speed(u[1:] - 1e-9 * du)  # left limits at breaks
        if S <= 0 or min(v_start.min(), v_end.min()) <= 1e-12 * S / Tb:
            raise GeoswimError(
                f"gait {gait.name!r} stands still somewhere in its cycle: it cannot be re-timed "
                "to constant metric speed"
            )
        t = T * np.concatenate([[0.0], np.cumsum(pieces)]) / S
        t[-1] = T
        rates = S / T / v_start, S / T / v_end
        if attempt == 3 or np.all(hermite_min_rate(np.diff(t), du, *rates) > 0):
            break
    return RetimedGait(gait, t, u, *rates, f"{gait.name}-constant-speed")


@dataclass
class GaitEvaluation:
    """Net motion, path length, efficiency and energy of one gait cycle.

    ``displacement_per_cycle``: one entry per group component (``components``), the pose after
    one cycle in the body frame at the start: position in ``length_unit`` followed by the
    rotation (angle, or rotation vector) in rad.  It depends on where in the loop the cycle
    starts: starting at ``t0`` conjugates it, ``g(t0)^-1 g(T) g(t0)``.  Without net rotation
    the translation turns by the reference link's heading at ``t0`` (its length is the same);
    for a gait that rotates by ``theta`` per cycle the translation is a chord of a circle of
    radius ``|p| / (2 sin(theta / 2))`` and changes length and direction with the start phase
    (only ``theta``, and that radius, are phase-free).  ``efficiency = |d| / path_length``
    with ``d`` the component named by ``direction`` (or the length of the translation when
    ``direction`` is ``None``), in ``length_unit`` (rad for rotations) per sqrt(J s).
    ``path_length`` in sqrt(J s), ``energy_per_cycle`` in J at the gait's ``period`` [s] (SI
    drag coefficients).  ``unit_lengths`` holds the length [m] of each unit (``link``, ``total``).
    ``frame`` ``"mean"`` reads the net motion in the mean frame instead
    (:mod:`geoswim.kinematic.netmotion`), the same from every start phase; rotations are
    accumulated over the cycle in either frame (never wrapped at pi).
    ``leakage_rotation`` [rad] and ``leakage_translation`` (``length_unit``) are the lengths of
    the rotation and of the translation other than ``direction``'s (``direction`` ``None``:
    the whole rotation, no translation).
    """

    components: tuple[str, ...]
    displacement_per_cycle: Array
    path_length: float
    efficiency: float
    energy_per_cycle: float
    period: float
    direction: str | None
    length_unit: LengthUnit
    unit_lengths: dict[str, float] = field(repr=False)
    frame: str = "start"
    leakage_rotation: float = 0.0
    leakage_translation: float = 0.0

    def summary(self) -> dict[str, Any]:
        """The CLI's JSON: one field per quantity in the chosen ``length_unit``, each unit
        named once in the ``"units"`` map."""
        length = unit_suffix(self.length_unit)
        rot = self.direction is not None and self.direction.startswith("theta")
        return {
            "components": list(self.components),
            "displacement_per_cycle": self.displacement_per_cycle,
            "path_length": self.path_length,
            "efficiency": self.efficiency,
            "energy_per_cycle": self.energy_per_cycle,
            "period": self.period,
            "direction": self.direction if self.direction is not None else "translation",
            "length_unit": self.length_unit,
            "frame": self.frame,
            "leakage_rotation_per_cycle": self.leakage_rotation,
            "leakage_translation_per_cycle": self.leakage_translation,
            "link_length": self.unit_lengths["link"],
            "total_length": self.unit_lengths["total"],
            "units": {
                "displacement_per_cycle": f"{length} (translations), rad (rotations)",
                "path_length": "sqrt(J s)",
                "efficiency": f"{'rad' if rot else length} per sqrt(J s)",
                "energy_per_cycle": "J",
                "period": "s",
                "leakage_rotation_per_cycle": "rad",
                "leakage_translation_per_cycle": length,
                "link_length": "m",
                "total_length": "m",
            },
        }


def _check_direction(chain: LinkChain, direction: str | None) -> str | None:
    if direction is None or direction == "translation":
        return None
    allowed = DIRECTIONS[chain.planar]
    if direction not in allowed:
        raise GeoswimError(
            f"unknown direction {direction!r} for {chain.name}: choose one of "
            f"{', '.join(allowed)} or translation"
        )
    return direction


def evaluate_gait(
    chain: LinkChain,
    gait: Gait,
    *,
    direction: str | None = None,
    length_unit: LengthUnit = "link",
    steps_per_cycle: int = EVALUATION_STEPS,
    samples: int | None = None,
    frame: str = "start",
) -> GaitEvaluation:
    """Simulate one cycle of ``gait`` from the identity and measure it (see
    :class:`GaitEvaluation`; the net motion is in the body frame at the gait's ``t = 0`` and,
    for a rotating gait, depends on that start phase).

    ``direction``: ``x``, ``y``, ``theta`` (planar) or ``x``, ``y``, ``z``, ``theta_x``,
    ``theta_y``, ``theta_z`` (spatial) for the efficiency's numerator; ``None`` (default) uses
    the length of the net translation. ``length_unit``: ``"link"`` (reference link) or
    ``"total"`` (sum of link lengths), :mod:`geoswim.core.units`.  ``frame``: ``"start"``
    (the body frame at ``t = 0``) or ``"mean"`` (the mean frame, phase-free), Eq. N.2.
    """
    from geoswim.kinematic.simulate import simulate_gait

    gait = check_gait(gait)
    direction = _check_direction(chain, direction)
    frame = check_frame(frame)
    scale = length_scale(chain.lengths, chain.reference_link, length_unit)
    traj = simulate_gait(chain, gait, cycles=1, steps_per_cycle=steps_per_cycle)
    d = 2 if chain.planar else 3  # translation components
    disp = net_motion(traj.g, frame, scale)
    s = path_length(chain, gait, samples=samples)
    E = energy_per_cycle(chain, gait, samples=samples)
    labels = row_labels(chain)
    k = None if direction is None else labels.index(direction)
    along = float(np.linalg.norm(disp[:d])) if k is None else abs(float(disp[k]))
    eff = along / s if s > 0 else math.nan
    others = [i for i in range(len(labels)) if i != k]
    rot, trans = [i for i in others if i >= d], [i for i in others if i < d and k is not None]
    return GaitEvaluation(
        components=labels,
        displacement_per_cycle=disp,
        path_length=s,
        efficiency=eff,
        energy_per_cycle=E,
        period=gait.period,
        direction=direction,
        length_unit=length_unit,
        unit_lengths={
            u: length_scale(chain.lengths, chain.reference_link, u) for u in ("link", "total")
        },
        frame=frame,
        leakage_rotation=float(np.linalg.norm(disp[rot])),
        leakage_translation=float(np.linalg.norm(disp[trans])),
    )
