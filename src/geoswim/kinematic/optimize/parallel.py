"""The first stages of the search's runs on worker processes (:func:`first_stages`).

A run's first stage depends only on its start (:mod:`.stage`), so ``optimize_gait(...,
workers=n)`` computes the first stages of all its runs on ``n`` processes, then goes through
the runs in order as the serial search does, replaying each first stage and deciding from
the runs before it whether to go on.  The result is the serial one to the last bit; only the
wall time changes.  The processes come from a ``forkserver`` (forked from a clean process
that has imported geoswim, so no thread of the caller is forked), kept for the next call, and
build each problem once from its pickled arguments.
"""

from __future__ import annotations

import hashlib
import multiprocessing as mp
import pickle
from collections.abc import Callable
from concurrent.futures import Future, ProcessPoolExecutor
from concurrent.futures.process import BrokenProcessPool
from typing import Any

import numpy as np
from numpy.typing import NDArray

from geoswim.core.errors import GeoswimError
from geoswim.kinematic.optimize.objective import GaitObjective
from geoswim.kinematic.optimize.stage import StageOne, first_stage

__all__ = ["first_stages"]

Array = NDArray[np.float64]

_POOLS: dict[int, ProcessPoolExecutor] = {}
_PROBLEMS: dict[bytes, GaitObjective] = {}  # in a worker: the problems built so far


def _one_thread() -> None:
    """Worker set-up: BLAS and numba on one thread (the arrays are small; threads contend)."""
    import numba
    from threadpoolctl import threadpool_limits

    numba.set_num_threads(1)
    threadpool_limits(limits=1, user_api="blas")


def _pool(workers: int) -> ProcessPoolExecutor:
    pool = _POOLS.get(workers)
    if pool is None:
        ctx = mp.get_context("forkserver")
        ctx.set_forkserver_preload(["geoswim.kinematic.optimize.parallel"])
        pool = _POOLS[workers] = ProcessPoolExecutor(
            workers, mp_context=ctx, initializer=_one_thread
        )
    return pool


def _run(key: bytes, spec: bytes, p0: Array, free: bool, steps: int, iters: int) -> StageOne:
    problem = _PROBLEMS.get(key)
    if problem is None:
        problem = _PROBLEMS[key] = GaitObjective(**pickle.loads(spec))
    return first_stage(problem, p0, free, steps, iters)


def first_stages(
    spec: dict[str, Any],
    jobs: list[tuple[Array, bool]],
    steps: int,
    max_iterations: int,
    workers: int,
) -> list[Callable[[], StageOne]]:
    """:func:`~.stage.first_stage` of every ``(start, free)`` in ``jobs`` for the problem
    ``GaitObjective(**spec)``, started on ``workers`` processes: one function per job, in the
    order of ``jobs``, that waits for its result (so the caller goes on with the first runs
    while the workers compute the later ones)."""
    blob = pickle.dumps(spec)
    key = hashlib.sha256(blob).digest()
    workers = min(workers, len(jobs))  # no idle processes
    pool = _pool(workers)
    futures = [pool.submit(_run, key, blob, p0, free, steps, max_iterations) for p0, free in jobs]

    def waiter(f: Future[StageOne]) -> Callable[[], StageOne]:
        def result() -> StageOne:
            try:
                return f.result()
            except BrokenProcessPool as e:
                _POOLS.pop(workers, None)
                raise GeoswimError(
                    "a worker process of the gait search stopped: a script that calls "
                    "optimize_gait(workers=...) must run it under "
                    "`if __name__ == '__main__':` (the workers import the script)"
                ) from e

        return result

    return [waiter(f) for f in futures]
