"""Start gaits of the optimiser, and the phase at which an optimum is returned.

Starts come in nested blocks (:func:`block_start`): block ``b`` screens a few canonical loops
(:func:`canonical_loops`: circles, rounded squares and two-lobe loops at several centres and
sizes in the joint box, or travelling waves for longer chains) and seeded random travelling
waves (:func:`random_start`, drawn from a generator seeded by ``(seed, b)``), each shrunk
until valid, by the objective on a coarse reconstruction (16 Magnus steps), and returns the
best for refinement.  ``k`` starts are blocks ``0 .. k-1``: with the same seed they are a
prefix of ``2k`` starts, so more starts never give a worse optimum.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from geoswim.core.errors import GeoswimError
from geoswim.gaits import FourierGait
from geoswim.kinematic.bodies import LinkChain
from geoswim.kinematic.optimize.basis import fourier_params
from geoswim.kinematic.optimize.constraints import CLEARANCE
from geoswim.kinematic.optimize.objective import GaitObjective

__all__ = [
    "BLOCK",
    "COARSE_STEPS",
    "align_phase",
    "block_start",
    "canonical_loops",
    "random_start",
    "two_lobe",
    "two_lobe_starts",
]

#: Candidates screened per start.
BLOCK = 12
#: Magnus steps per cycle of the screening reconstruction.
COARSE_STEPS = 16
#: Blocks over which the canonical loops are spread.
LIBRARY_BLOCKS = 4
#: Directions of the canonical two-lobe loops' lobes (both diagonals and both axes, one per
#: library block), and their pinch and size (:func:`two_lobe`).
TWO_LOBE_AXES = (np.pi / 4, -np.pi / 4, 0.0, np.pi / 2)
TWO_LOBE_SHAPE = (0.25, 0.95)

Array = NDArray[np.float64]


def random_start(problem: GaitObjective, rng: np.random.Generator) -> Array:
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
            p = fourier_params(gait) if basis.kind == "fourier" else problem.params_of(gait)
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


def align_phase(chain: LinkChain, gait: FourierGait, steps: int = 1024) -> FourierGait:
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


def canonical_loops(problem: GaitObjective) -> list[Array]:
    """Shape samples (256, n_joints) of canonical loops in the joint box (the joint limits,
    centre ``c``, half-widths ``w``): for two joints ``c + w (u, v)`` with ``(u, v)`` circles
    (radius 0.5, 0.8, 0.95 about the centre, 0.5 about the four quarter centres), rounded
    squares (half-size 0.6 and 0.9) and two-lobe loops pinched at the centre
    (``r = 0.95 (0.25 + 0.75 cos^2(phi - phi0))`` along both diagonals and both axes); for
    longer chains travelling waves ``c_j + a w_j cos(phi - j lag)`` (lags pi/6 .. pi/2,
    ``a`` 0.5 and 0.8)."""
    lim = problem._lim
    c, w = lim.mean(axis=1), (lim[:, 1] - lim[:, 0]) / 2
    phi = 2 * np.pi * np.arange(256) / 256
    cos, sin = np.cos(phi), np.sin(phi)
    nj = problem.chain.n_joints
    if nj != 2:
        j = np.arange(nj)
        return [
            c + a * w * np.cos(phi[:, None] - j * lag)
            for lag in (np.pi / 6, np.pi / 4, np.pi / 3, np.pi / 2)
            for a in (0.5, 0.8)
        ]
    uv = [(r * cos, r * sin) for r in (0.5, 0.8, 0.95)]
    uv += [(x + 0.5 * cos, y + 0.5 * sin) for x in (-0.45, 0.45) for y in (-0.45, 0.45)]
    uv += [
        (s * np.sign(cos) * np.sqrt(np.abs(cos)), s * np.sign(sin) * np.sqrt(np.abs(sin)))
        for s in (0.6, 0.9)
    ]
    out = [c + w * np.column_stack(loop) for loop in uv]
    return out + [two_lobe(problem, phi0, *TWO_LOBE_SHAPE) for phi0 in TWO_LOBE_AXES]


def _shrunk(problem: GaitObjective, p: Array, free: bool = False) -> Array | None:
    """``p`` shrunk about the middle of the joint box until every sampled shape satisfies
    the shape constraints (``free``: without the star shape) and the loop goes once around,
    or None."""
    home = problem.params_of(
        FourierGait(problem._lim.mean(axis=1), np.zeros((problem.chain.n_joints, 1)),
                    np.zeros((problem.chain.n_joints, 1)))
    )  # fmt: skip
    cons = problem.free_shape_constraints if free else problem.shape_constraints
    for _ in range(12):
        problem.orient(p)
        if all(np.min(c["fun"](p)) > 1e-6 for c in cons):
            return p if problem.winds_once(p, free) else None
        p = home + 0.85 * (p - home)
    return None


def two_lobe(problem: GaitObjective, phi0: float, pinch: float, size: float) -> Array:
    """Shape samples (256, 2) of a two-lobe loop pinched at the centre ``c`` of the joint box
    (half-widths ``w``): ``c + w r (cos phi, sin phi)``, ``r = size (pinch + (1 - pinch)
    cos^2(phi - phi0))``, its lobes along ``phi0``."""
    lim = problem._lim
    c, w = lim.mean(axis=1), (lim[:, 1] - lim[:, 0]) / 2
    phi = 2 * np.pi * np.arange(256) / 256
    r = size * (pinch + (1 - pinch) * np.cos(phi - phi0) ** 2)
    return c + w * np.column_stack([r * np.cos(phi), r * np.sin(phi)])


def two_lobe_starts(problem: GaitObjective, seed: int, block: int) -> list[Array]:
    """The free starts of block ``block`` (displacement objectives of two joints): a two-lobe
    loop (:func:`two_lobe`) run in both senses, for refinement without the star-shape
    constraint.  Blocks ``0 .. 3`` take the canonical ones (:func:`canonical_loops`: pinch
    0.25, size 0.95, along both diagonals and both axes); later blocks draw ``phi0`` in
    ``[0, pi)``, the pinch in ``[0.1, 0.5]`` and the size in ``[0.75, 0.95]`` from a generator
    seeded by ``(seed, block, 1)``.  From the sense that first moves backwards SLSQP can pull
    the lobes into the corners of the box where the curvature changes sign and cross the loop
    over, lobes turning against the middle: a loop that is not star-shaped about its mean
    shape (the two-lobe "dumbbell" family of Raz and Avron 2007)."""
    if problem.chain.n_joints != 2 or problem.objective == "efficiency":
        return []
    if block < len(TWO_LOBE_AXES):
        loop = two_lobe(problem, TWO_LOBE_AXES[block], *TWO_LOBE_SHAPE)
    else:
        rng = np.random.default_rng([seed, block, 1])
        loop = two_lobe(
            problem, rng.uniform(0, np.pi), rng.uniform(0.1, 0.5), rng.uniform(0.75, 0.95)
        )
    t = problem.basis.period * np.arange(256) / 256
    out = [_shrunk(problem, problem.params_of_samples(t, a), free=True) for a in (loop, loop[::-1])]
    return [q for q in out if q is not None]


def block_start(problem: GaitObjective, seed: int, block: int) -> Array:
    """The start of block ``block`` (module docstring): the best of its canonical loops and
    seeded random waves, ``BLOCK`` in all, on the coarse reconstruction, run in the sense
    that moves forward."""
    lib = canonical_loops(problem)
    per = -(-len(lib) // LIBRARY_BLOCKS)
    mine = lib[block * per : (block + 1) * per] if block < LIBRARY_BLOCKS else []
    t = problem.basis.period * np.arange(256) / 256
    cands = [
        q
        for q in (_shrunk(problem, problem.params_of_samples(t, a)) for a in mine)
        if q is not None
    ]
    rng = np.random.default_rng([seed, block])
    while len(cands) < BLOCK:
        cands.append(random_start(problem, rng))
    steps = problem.steps
    problem.set_steps(COARSE_STEPS)
    try:
        scored = []
        for q in cands:
            v = float(problem.value(q))
            if v < 0:
                q = problem.params_of(problem.gait(q).reversed())
            scored.append((abs(v), q))
    finally:
        problem.set_steps(steps)
    return max(scored, key=lambda x: x[0])[1]
