"""Preload of the Dask workers a sweep's ``LocalCluster`` starts: each worker ends with the
driver that started it (:func:`geoswim.core.procs.end_with_parent`, as the process pool's
workers do), also while a compiled kernel holds the interpreter."""

from __future__ import annotations

import os

from geoswim.core.procs import end_with_parent


def dask_setup(worker: object) -> None:
    """Dask's preload hook, run in the worker process before it takes a task."""
    end_with_parent(os.getppid())
