"""The optimiser's search: :func:`optimize_gait`.

Starts come in nested blocks (:func:`~.starts.block_start`: canonical loops and seeded random
travelling waves, screened), so results are deterministic; each is refined by SLSQP with the
exact gradients of :mod:`.objective` under the constraints of :mod:`.constraints`, the
leakage bounds relaxed first and tightened in stages (continuation, :mod:`.stage`).  For
displacement objectives of two joints every block also refines a two-lobe loop in both senses
without the star-shape constraint (:func:`~.starts.two_lobe_starts`, canonical in blocks 0-3,
seeded beyond): loops that cross themselves, lobes turning against the middle, once around
every point (:func:`~.winding.max_winding`); in Purcell's GSP-like box they reach twice the
best star-shaped loop.  The runs go in order, each block's free runs first.

A run ends after its relaxed first stage (``"stopped"`` in its record) where going on cannot
pay: its value there is below the best run so far that passed the full check (tightening the
bounds only lowers the value of a basin: ``"below_best"``), its loop winds twice
(``"winds_twice"``: tightening does not unwind it), or it ended in the loop (up to phase,
:func:`same_loop`) where an earlier run of its kind ended its first stage
(``"same_as_start_J"``).  Every decision rests on earlier runs only, so k starts are still a
prefix of 2k.  A run whose end meets the leakage bounds at the search's steps but not at the
reported evaluation's (:data:`EVALUATION_STEPS`; large 3D loops) is polished at the latter's.
With ``workers > 1`` the first stages of all runs are computed on worker processes and
replayed (:mod:`.parallel`): the same optimum, bit for bit.

The best feasible point wins.  A planar
Fourier optimum is returned started at the phase where the reference link points along its
mean heading (:func:`~.starts.align_phase`), so that its body frame at the start is the mean
body frame; it is evaluated by :func:`geoswim.kinematic.metric.evaluate_gait` in the mean
frame, so every number of the result is the one ``evaluate-gait --frame mean`` gives for it.

A translation objective bounds, by default, the net rotation by ``PURE_TOLERANCE`` (1e-3
rad) and the translation perpendicular to ``direction`` by ``PURE_TOLERANCE`` (1e-3 in the
length unit), planar or spatial, both in the mean frame: the motion goes along the direction
asked for.  A spatial rotation objective bounds the other rotations and the translation by
``PURE_TOLERANCE`` (a pure rotation); a planar one (``theta``) bounds nothing.  ``inf``
removes a bound.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from typing import Any, cast

import numpy as np
from numpy.typing import ArrayLike, NDArray
from threadpoolctl import threadpool_limits

from geoswim.core import budget
from geoswim.core.errors import GeoswimError
from geoswim.core.units import LengthUnit
from geoswim.core.validate import choice, in_range, integer
from geoswim.gaits import FourierGait, Gait
from geoswim.kinematic.bodies import LinkChain
from geoswim.kinematic.metric import EVALUATION_STEPS
from geoswim.kinematic.optimize.basis import Basis, fourier_params
from geoswim.kinematic.optimize.constraints import JOINT_MARGIN
from geoswim.kinematic.optimize.objective import GaitObjective, directions
from geoswim.kinematic.optimize.parallel import first_stages
from geoswim.kinematic.optimize.result import GaitOptimum
from geoswim.kinematic.optimize.stage import (
    Iterate,
    StageOne,
    first_stage,
    run_stage,
    set_stage,
    stages_of,
)
from geoswim.kinematic.optimize.starts import align_phase, block_start, two_lobe_starts

__all__ = ["MAX_BOUND", "PURE_TOLERANCE", "optimize_gait", "same_loop"]

Array = NDArray[np.float64]

#: Default leakage bound of pure motions [rad, length unit].
PURE_TOLERANCE = 1e-3


class _Cancelled(Exception):
    pass


@contextmanager
def _single_threaded() -> Iterator[None]:
    """BLAS and the compiled connection on one thread (numba's setting is per thread) for the
    block: the arrays are small, so threads only contend."""
    import numba

    n = numba.get_num_threads()
    numba.set_num_threads(1)
    try:
        with threadpool_limits(limits=1, user_api="blas"):
            yield
    finally:
        numba.set_num_threads(n)


#: Largest finite leakage bound (per cycle, rad or length units): beyond it nothing is bounded.
MAX_BOUND = 1e6
MIN_BOUND = 1e-12  # below the round-off of a reconstructed cycle a bound cannot be checked


#: Factor by which a run's end that dips through a shape constraint between the samples is
#: refined with denser samples.
DENSER = 4
#: Most worker processes of one search.
MAX_WORKERS = 64
#: Samples per cycle on which two loops are compared (:func:`same_loop`).
LOOP_SAMPLES = 512
#: RMS distance [rad] below which two loops, shifted in phase, are the same.
SAME_LOOP_RMS = 0.05


def same_loop(a: Array, b: Array, tol: float = SAME_LOOP_RMS) -> bool:
    """Whether the loops sampled uniformly as ``a`` and ``b`` (S, n_joints) are the same loop
    started at another phase: ``min_s sqrt(mean_t |a_t - b_(t+s)|^2) < tol``, the cross
    terms for every shift ``s`` at once by the FFT."""
    fa, fb = np.fft.rfft(a, axis=0), np.fft.rfft(b, axis=0)
    corr = np.fft.irfft(np.conj(fa) * fb, n=a.shape[0], axis=0).sum(axis=1)
    d2 = float(np.sum(a * a) + np.sum(b * b) - 2 * corr.max()) / a.shape[0]
    return d2 < tol**2


def _bound(name: str, value: float | None) -> float | None:
    """A leakage bound: in ``[MIN_BOUND, MAX_BOUND]``, or None / infinity for none."""
    if value is None or (isinstance(value, float) and value == math.inf):
        return None
    return in_range(name, value, MIN_BOUND, MAX_BOUND)


def _resolve_direction(chain: LinkChain, direction: str) -> int:
    opts = directions(chain)
    return opts.index(choice("direction", direction, opts))


def _limits(
    chain: LinkChain, joint_limits: Sequence[Sequence[float]] | ArrayLike | None
) -> Array | None:
    """The joint box: ``joint_limits``, else the chain's joints' own ``limits`` (the swimmer
    TOML's per-joint form; the default range where a joint has none), else None."""
    if joint_limits is None:
        if all(j.limits is None for j in chain.joints):
            return None
        joint_limits = [
            (j.offset - np.pi + JOINT_MARGIN, j.offset + np.pi - JOINT_MARGIN)
            if j.limits is None
            else j.limits
            for j in chain.joints
        ]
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
    callback: Callable[[int, float, object, tuple[float, object] | None], bool | None]
    | None = None,
    length_unit: LengthUnit = "link",
    steps_per_cycle: int | None = None,
    max_iterations: int = 200,
    workers: int = 1,
) -> GaitOptimum:
    """Maximise the net motion per cycle along ``direction`` (``"displacement"``) or it over
    the metric path length (``"efficiency"``) over gaits of ``order`` harmonics (Fourier) or
    ``2 order + 1`` points per joint (periodic cubic spline), from ``starts`` seeded random
    starts (the first one ``initial`` if given); see the module docstring for the method.

    The motion is measured in the mean body frame, so the value does not depend on where in
    the loop the cycle starts.  ``max_rotation`` [rad] and ``max_translation``
    (``length_unit``) bound the per-cycle motion other than the objective's (``None``: the
    defaults of the module docstring -- translation objectives and spatial rotation objectives
    both ``1e-3``; planar ``theta`` none; ``math.inf``: no bound);
    ``joint_limits`` gives (low, high) per joint; ``workers`` processes compute the runs'
    first stages (the same result; serial where a ``callback`` is given).
    ``callback(iteration, value, gait, best)`` runs after every iteration (``value`` and
    ``gait`` the current iterate's, ``best`` the ``(value, gait)`` of the best gait so far
    within the sampled constraints and the leakage bounds, ``None`` while there is none; the
    full check runs once, at the end); returning True stops the search, which then returns
    the best feasible gait so far, flagged ``cancelled`` (if none met the leakage bounds yet,
    the best valid one, its leakage in ``leakage_rotation`` / ``leakage_translation``)."""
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
    workers = integer("workers", workers, minimum=1, maximum=MAX_WORKERS)
    if initial is not None and getattr(initial, "n", None) != chain.n_joints:
        raise GeoswimError(f"initial gait must have {chain.n_joints} shape variables")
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
    if max_translation is None and (not rotation or not chain.planar):
        max_translation = PURE_TOLERANCE  # along the direction only; spatial turn: pure
    max_rotation = _bound("max_rotation", max_rotation)
    max_translation = _bound("max_translation", max_translation)
    spec: dict[str, Any] = {
        "chain": chain,
        "basis": Basis(basis, order, 1.0),
        "objective": objective,
        "component": comp,
        "steps": steps,
        "length_unit": length_unit,
        "max_rotation": max_rotation,
        "max_translation": max_translation,
        "joint_limits": _limits(chain, joint_limits),
        "metric": power_metric,
    }
    problem = GaitObjective(**spec)
    t0 = time.perf_counter()
    history: list[dict[str, Any]] = []
    runs: list[dict[str, Any]] = []
    # every point SLSQP visits, with its value and whether it met the leakage bounds (read
    # from the evaluation SLSQP just made): checked for the rest once, at the end, best first
    kept: list[tuple[float, bool, Array, bool, int]] = []
    density = [1]  # how many times as densely as usual the shape constraints are sampled now
    cancelled = False
    tol = 1e-7

    def feasible(p: Array, leak: bool = True, free: bool = False, dense: bool = True) -> bool:
        """Constraints met at the samples, (``leak``) the leakage bounds met, the loop once
        around (displacement objectives; ``free``: a loop that is not star-shaped) and
        (``dense``) every shape valid on a dense sample (the cheap tests first)."""
        return (
            problem.violation(p, free) <= tol
            and (not leak or problem.leak_ok(p))
            and (objective == "efficiency" or problem.winds_once(p, free))
            and (not dense or problem.shapes_valid(p))
        )

    # the best kept point within the sampled constraints and the bounds so far (the
    # callback's ``best``; pruning uses ``best_run``, which passed the full check)
    leader: list[tuple[float, Array]] = []
    best_run = [-math.inf]  # the best end point of a run that passed the full check

    def consider(it: Iterate, free: bool) -> None:
        kept.append((it.value, it.leak_ok, it.p, free, density[0]))
        if it.leak_ok and (not leader or it.value > leader[0][0]) and it.violation <= tol:
            leader[:] = [(it.value, it.p)]

    def reported_leak_ok(p: Array) -> bool:
        """The leakage bounds met by the numbers the result reports (``evaluate_gait``)."""
        ev = evaluate_gait(
            chain, problem.gait(p), direction=direction, length_unit=length_unit, frame="mean"
        )
        return (max_rotation is None or ev.leakage_rotation <= max_rotation) and (
            max_translation is None or ev.leakage_translation <= max_translation
        )

    def pick(leak: bool) -> tuple[Array, bool] | None:
        """The best kept point that is feasible (``leak``: with the leakage bounds, which the
        optimiser's coarser reconstruction screened and the reported evaluation confirms),
        and whether it came from a free (not star-shaped) refinement."""
        for _, leak_ok, p, free, factor in sorted(kept, key=lambda c: -c[0]):
            if not (leak_ok or not leak):
                continue
            problem.orient(p)  # the star shape in the loop's own sense, not the last start's
            with problem.denser(factor):  # checked as densely as it was refined
                if feasible(p, False, free) and (not leak or reported_leak_ok(p)):
                    return p, free
        return None

    stages = stages_of(problem)
    # the loops where earlier runs ended their first stage, with whether they were free
    basins: list[tuple[int, Array, bool]] = []
    basis_t = problem.basis.period * np.arange(LOOP_SAMPLES) / LOOP_SAMPLES

    def stop_reason(k: int, i: int, x: Array, free: bool) -> str | None:
        """Why the run of start ``k`` ends after stage ``i`` (module docstring), or None."""
        v = float(problem.value(x))
        if v < best_run[0]:
            return "below_best"
        if objective != "efficiency" and not problem.winds_once(x, free):
            return "winds_twice"  # tightening the leakage bounds does not unwind a loop
        if i == 0:
            a = problem.basis(basis_t)[0] @ x.reshape(chain.n_joints, -1).T
            for j, q, was_free in basins:
                if was_free == free and same_loop(a, q):
                    return f"same_as_start_{j}"
            basins.append((k, a, free))
        return None

    def refine(k: int, p0: Array, free: bool, first: StageOne | None) -> None:
        """SLSQP from ``p0`` through the continuation ``stages`` (``free``: without the
        star-shape constraint), every iterate kept, the first stage replayed from ``first``
        where the workers computed it; raises ``_Cancelled`` on request."""
        it = [0]

        def keep(r: Iterate) -> None:
            it[0] += 1
            history.append({"start": k, "iteration": it[0], "value": r.value})
            consider(r, free)
            top = (leader[0][0], problem.gait(leader[0][1])) if leader else None
            if callback is not None and callback(len(history), r.value, problem.gait(r.p), top):
                raise _Cancelled

        def take(r: Iterate, i: int) -> None:
            if i == 0:  # the start is kept, not counted as an iteration
                consider(r, free)
            else:
                keep(r)

        if first is None:  # serial: each record kept as it is made
            first = first_stage(problem, p0, free, steps, max_iterations, take)
        else:  # computed by a worker: replayed in the same order, in the same stage
            problem.orient(p0)
            set_stage(problem, steps, stages[0])
            for i, r in enumerate(first.iterates):
                take(r, i)
            problem.n_simulations += first.n_simulations
            problem.n_gradients += first.n_gradients
        x, message = first.x, first.message
        stopped = None
        for i, scale in enumerate(stages):  # continuation: relaxed leakage bounds first
            if i:
                x, message = run_stage(
                    problem, x, free, scale, steps, max_iterations,
                    lambda xk: keep(Iterate.at(problem, xk, free)),
                )  # fmt: skip
            if i < len(stages) - 1:
                stopped = stop_reason(k, i, x, free)
                if stopped is not None:
                    break
        ok = feasible(x, True, free)
        # valid at the samples, not between them (a fast pass close to a constraint): refine
        # with the shape constraints sampled DENSER times as densely, and check it so
        factor = DENSER if stopped is None and not ok and feasible(x, True, free, False) else 1
        with problem.denser(factor):
            density[0] = factor
            if factor > 1:
                x, message = run_stage(
                    problem, x, free, 1.0, steps, max_iterations,
                    lambda xk: keep(Iterate.at(problem, xk, free)),
                )  # fmt: skip
                ok = feasible(x, True, free)
            if stopped is None and ok and not reported_leak_ok(x):
                # the leakage met at the search's steps but not at the reported evaluation's:
                # polish at the latter's steps (large loops need them)
                x, message = run_stage(
                    problem, x, free, 1.0, EVALUATION_STEPS // 2, max_iterations,
                    lambda xk: keep(Iterate.at(problem, xk, free)),
                )  # fmt: skip
                ok = feasible(x, True, free)
            v = float(problem.value(x))
            consider(Iterate.at(problem, x, free, v), free)
            density[0] = 1
        if ok and reported_leak_ok(x):  # the pruning bound: what pick() would accept
            best_run[0] = max(best_run[0], v)
        runs.append(
            {
                "start": k,
                "value": v,
                "iterations": it[0],
                "feasible": ok,
                "star_shaped": not free,
                "stopped": stopped,
                "gait": problem.gait(x, f"start {k}" + (" (free)" if free else "")),
                "message": message,
            }
        )

    # small dense algebra: threads only contend; the limit ends with the block, however it ends
    with _single_threaded():
        jobs: list[tuple[int, Array, bool]] = []
        for k in range(starts):
            if k == 0 and initial is not None:
                p0 = problem.params_of(initial)
            else:
                p0 = block_start(problem, seed, k)  # nested: see geoswim...optimize.starts
            if problem.value(p0) < 0:  # run the loop backwards: the sign of the motion flips
                p0 = problem.params_of(problem.gait(p0).reversed())
            # both senses of the block's two-lobe loop, not star-shaped, then the start
            jobs += [(k, q, True) for q in two_lobe_starts(problem, seed, k)] + [(k, p0, False)]
        firsts: list[Callable[[], StageOne] | None] = [None] * len(jobs)
        if workers > 1 and callback is None:
            firsts = list(first_stages(spec, [(q, f) for _, q, f in jobs], steps, max_iterations,
                                       workers))  # fmt: skip
        try:
            for (k, q, free), first in zip(jobs, firsts, strict=True):
                refine(k, q, free, None if first is None else first())
        except _Cancelled:
            cancelled = True
        found = pick(leak=True)
        if found is None and cancelled:  # before the leakage bounds were met: reported
            found = pick(leak=False)
    if found is None:
        raise GeoswimError(
            "no start reached a gait that satisfies the constraints: "
            "loosen max_rotation / max_translation or add starts"
        )
    p, free = found
    if chain.planar and basis == "fourier":  # start where the start frame is the mean frame
        p = fourier_params(align_phase(chain, cast(FourierGait, problem.gait(p))))
    gait = problem.gait(p)
    evaluation = evaluate_gait(
        chain, gait, direction=direction, length_unit=length_unit, frame="mean"
    )
    value = (
        evaluation.efficiency
        if objective == "efficiency"
        else float(evaluation.displacement_per_cycle[comp])
    )
    return GaitOptimum(
        gait=gait,
        evaluation=evaluation,
        value=value,
        objective=objective,
        direction=direction,
        history=history,
        n_simulations=problem.n_simulations,
        n_gradients=problem.n_gradients,
        cancelled=cancelled,
        seconds=time.perf_counter() - t0,
        active=problem.active(
            p, evaluation.leakage_rotation, evaluation.leakage_translation, star_shape=not free
        ),
        starts=runs,
    )
