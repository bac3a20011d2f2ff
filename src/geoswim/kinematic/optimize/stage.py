"""One SLSQP stage of the search's continuation, and a run's first stage on its own.

A run refines a start through the stages :data:`STAGES`: the leakage bounds relaxed by 100
and 10 (at half the Magnus steps: finding the basin), then tight (at twice the steps: the
leakage resolved well below its bound).  The first stage depends only on the start, so the
search can run the first stages of all its runs at once on worker processes
(:mod:`.parallel`) and replay them: :func:`first_stage` records every iterate with what the
search keeps of it (value, leakage bounds met, shape violation), computed by the same code in
the same order as the serial search, so both give the same optimum to the last bit.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy.optimize import minimize

from geoswim.kinematic.optimize.objective import GaitObjective

__all__ = ["STAGES", "Iterate", "StageOne", "first_stage", "run_stage", "stages_of"]

Array = NDArray[np.float64]

#: Relaxation factors of the leakage bounds, stage by stage (continuation: loose to tight).
STAGES = (100.0, 10.0, 1.0)


def stages_of(problem: GaitObjective) -> tuple[float, ...]:
    """The stages of ``problem``: :data:`STAGES` with leakage bounds, else one tight stage."""
    return STAGES if problem.leak_constraints else (1.0,)


def set_stage(problem: GaitObjective, steps: int, scale: float) -> None:
    """Put ``problem`` in the stage of relaxation ``scale`` for ``steps`` nominal steps."""
    problem.leak_scale = scale
    n = len(stages_of(problem))
    problem.set_steps(steps // 2 if scale > 1 else 2 * steps if n > 1 else steps)


def run_stage(
    problem: GaitObjective,
    x: Array,
    free: bool,
    scale: float,
    steps: int,
    max_iterations: int,
    callback: Callable[[Array], None],
) -> tuple[Array, str]:
    """SLSQP from ``x`` with the leakage bounds relaxed by ``scale`` (``free``: without the
    star-shape constraint), ``callback(xk)`` after every iteration; the end point and
    SLSQP's message."""
    set_stage(problem, steps, scale)
    res = minimize(
        lambda p: -problem.value(p),
        x,
        jac=lambda p: -problem.value(p, True)[1],
        constraints=problem.free_constraints if free else problem.constraints,
        bounds=problem.bounds(),
        method="SLSQP",
        callback=callback,
        options={"maxiter": max_iterations, "ftol": 1e-6 if scale > 1 else 1e-8},
    )
    return res.x, str(res.message)


@dataclass
class Iterate:
    """A point of a run with what the search keeps of it: the objective, whether the
    leakage bounds (at their true values) hold and the largest shape violation."""

    p: Array
    value: float
    leak_ok: bool
    violation: float

    @classmethod
    def at(
        cls, problem: GaitObjective, p: Array, free: bool, value: float | None = None
    ) -> Iterate:
        """The record of ``p`` (its ``value`` if known) in the problem's current stage."""
        v = float(problem.value(p)) if value is None else value
        return cls(p.copy(), v, problem.leak_ok(p), problem.violation(p, free))


@dataclass
class StageOne:
    """A run's first stage: its start and every iterate (:class:`Iterate`, the start
    first), the end point, SLSQP's message and the cycles simulated for it."""

    iterates: list[Iterate]
    x: Array
    message: str
    n_simulations: int = 0
    n_gradients: int = 0


def first_stage(
    problem: GaitObjective,
    p0: Array,
    free: bool,
    steps: int,
    max_iterations: int,
    on_record: Callable[[Iterate, int], None] | None = None,
) -> StageOne:
    """The first stage of the run from ``p0`` (module docstring); ``on_record(r, i)`` is
    called with each record as it is made (``i = 0`` the start), as the serial search
    keeps them."""
    sims, grads = problem.n_simulations, problem.n_gradients
    problem.orient(p0)
    set_stage(problem, steps, stages_of(problem)[0])
    out: list[Iterate] = []

    def record(p: Array) -> None:
        out.append(Iterate.at(problem, p, free))
        if on_record is not None:
            on_record(out[-1], len(out) - 1)

    record(p0)
    x, message = run_stage(problem, p0, free, stages_of(problem)[0], steps, max_iterations, record)
    return StageOne(out, x, message, problem.n_simulations - sims, problem.n_gradients - grads)
