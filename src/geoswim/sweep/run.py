"""Running a sweep chunk by chunk into a Zarr store: checkpoint, resume, local pool or Dask.

Layout.  The grid (the product of the spec's axes) is cut into hyper-rectangular blocks of at
most ``chunk_size`` points that coincide with the Zarr chunks of every output variable.  The
store holds the outputs (named dims = the axes, coordinates with units), the spec's canonical
JSON and fingerprint in its attributes, and ``chunk_done`` (one int8 per block, Zarr chunk 1).

Protocol.  Workers only compute; the driver process is the only writer.  For each finished
block it writes the outputs' chunk files, then sets ``chunk_done[k] = 1``; Zarr's local store
writes every file to a temporary name and renames it, so each chunk file is either old or
new, never torn.  A run killed at any moment (SIGKILL included) therefore leaves every block
either marked done with all its data on disk, or unmarked (recomputed and rewritten by the
next run): rerunning the same command resumes without recomputing finished blocks and without
losing or duplicating points.  A store whose fingerprint differs from the spec is refused.

Memory.  At most ``2 x workers`` blocks are in flight; a block holds only scalar outputs, so a
sweep's memory does not grow with its size.
"""

from __future__ import annotations

import itertools
import json
import os
import sys
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from dataclasses import dataclass
from multiprocessing import get_context
from pathlib import Path

import numpy as np
import xarray as xr
import zarr
from tqdm import tqdm

from ..errors import GeoswimError
from .models import MODELS
from .spec import SweepSpec, spec_from_mapping

__all__ = ["SweepResult", "block_shape", "blocks", "compute_block", "open_sweep", "run_sweep"]

_SPEC_ATTR = "geoswim_sweep_spec"
_HASH_ATTR = "geoswim_sweep_fingerprint"


def block_shape(shape: tuple[int, ...], chunk_size: int) -> tuple[int, ...]:
    """Largest C-ordered block with at most ``chunk_size`` points: trailing dims whole first."""
    out = [1] * len(shape)
    room = chunk_size
    for i in range(len(shape) - 1, -1, -1):
        out[i] = max(1, min(shape[i], room))
        room = max(1, room // out[i])
        if out[i] < shape[i]:
            break
    return tuple(out)


def blocks(shape: tuple[int, ...], bshape: tuple[int, ...]) -> list[tuple[slice, ...]]:
    """The blocks of the grid in C order, as tuples of slices."""
    ranges = [range(0, n, b) for n, b in zip(shape, bshape, strict=True)]
    return [tuple(slice(s, min(s + b, n)) for s, b, n in zip(starts, bshape, shape,
                                                                  strict=True))
            for starts in itertools.product(*ranges)]


def compute_block(spec_json: str, k: int) -> tuple[int, dict[str, np.ndarray]]:
    """Compute block ``k`` of the sweep given as :meth:`SweepSpec.to_json` (the worker entry
    point)."""
    spec = spec_from_mapping(json.loads(spec_json))
    model = MODELS[spec.model]
    sl = blocks(spec.shape, block_shape(spec.shape, spec.chunk_size))[k]
    grids = [a.grid()[s] for a, s in zip(spec.axes.values(), sl, strict=True)]
    mesh = np.meshgrid(*grids, indexing="ij")
    bshape = mesh[0].shape
    points = {name: m.reshape(-1) for name, m in zip(spec.axes, mesh, strict=True)}
    out = model.compute(model.values(points, spec.fixed))
    return k, {name: np.asarray(v).reshape(bshape) for name, v in out.items()}


@dataclass(frozen=True)
class SweepResult:
    """What a run did: ``chunks`` in the sweep, ``computed`` by this run, ``skipped`` (done
    before), ``points`` in the grid, and the ``store`` path."""

    store: str
    points: int
    chunks: int
    computed: int
    skipped: int

    def summary(self) -> dict:
        return {"store": self.store, "points": self.points, "chunks": self.chunks,
                "computed": self.computed, "skipped": self.skipped}


def _create_store(spec: SweepSpec, out: Path, bshape: tuple[int, ...], n_blocks: int) -> None:
    import dask.array as da

    model = MODELS[spec.model]
    dims = tuple(spec.axes)
    coords = {name: (name, ax.grid(), {"units": model.params[name].units})
              for name, ax in spec.axes.items()}
    data = {}
    for name, (units, long_name) in model.outputs.items():
        integer = name in model.int_outputs
        arr = (da.zeros(spec.shape, chunks=bshape, dtype="int8") if integer
               else da.full(spec.shape, np.nan, chunks=bshape))
        data[name] = (dims, arr, {"units": units, "long_name": long_name})
    data["chunk_done"] = (("chunk",), da.zeros(n_blocks, chunks=1, dtype="int8"),
                          {"long_name": "1 where the block's results are complete"})
    fixed = {n: model.params[n].default for n in model.params if n not in spec.axes}
    fixed.update(spec.fixed)
    attrs = {_SPEC_ATTR: spec.canonical(), _HASH_ATTR: spec.fingerprint(),
             "model": spec.model, "fixed_parameters": json.dumps(fixed, sort_keys=True),
             "block_shape": list(bshape)}
    xr.Dataset(data, coords=coords, attrs=attrs).to_zarr(out, mode="w-", compute=False,
                                                         consolidated=False)


def _open_checked(spec: SweepSpec, out: Path) -> zarr.Group:
    try:
        grp = zarr.open_group(out, mode="r+")
    except (FileNotFoundError, zarr.errors.GroupNotFoundError, ValueError):
        raise GeoswimError(f"{out} exists but is not a geoswim sweep store: give a new --out "
                           "path") from None
    fp = grp.attrs.get(_HASH_ATTR)
    if fp is None:
        raise GeoswimError(f"{out} exists but is not a geoswim sweep store: give a new --out "
                           "path")
    if fp != spec.fingerprint():
        old = json.loads(grp.attrs.get(_SPEC_ATTR, "{}"))
        new = json.loads(spec.canonical())
        diff = sorted(k for k in {*old, *new} if old.get(k) != new.get(k))
        raise GeoswimError(f"{out} holds results of a different sweep spec (differs in "
                           f"{', '.join(diff)}); its finished results are kept: give a new "
                           "--out path, or delete the store to start over")
    return grp


def run_sweep(
    spec: SweepSpec, out: str | Path, *, scheduler: str | None = None,
    workers: int | None = None, progress: bool = True,
) -> SweepResult:
    """Run (or resume) ``spec`` into the Zarr store ``out``.

    ``scheduler``: ``None`` for a local process pool (``workers`` processes, default the CPU
    count; ``workers=1`` computes in this process), ``"local"`` for a Dask ``LocalCluster``
    that geoswim starts with ``workers`` workers, or the address of a running Dask scheduler.
    """
    if workers is not None and workers < 1:
        raise GeoswimError(f"--workers must be at least 1, got {workers}")
    out = Path(out)
    bshape = block_shape(spec.shape, spec.chunk_size)
    n_blocks = len(blocks(spec.shape, bshape))
    if not out.exists():
        _create_store(spec, out, bshape, n_blocks)
    grp = _open_checked(spec, out)
    done = np.asarray(grp["chunk_done"][:]).astype(bool)
    todo = [k for k in range(n_blocks) if not done[k]]
    all_blocks = blocks(spec.shape, bshape)
    spec_json = spec.to_json()
    names = list(MODELS[spec.model].outputs)
    bar = tqdm(total=n_blocks, initial=n_blocks - len(todo), unit="chunk", desc="sweep",
               disable=not progress, file=sys.stderr, dynamic_ncols=True)

    def write(k: int, res: dict[str, np.ndarray]) -> None:
        sl = all_blocks[k]
        for name in names:
            grp[name][sl] = res[name]
        grp["chunk_done"][k] = 1
        bar.update(1)

    try:
        if scheduler is None:
            _run_local(spec_json, todo, workers or os.cpu_count() or 1, write)
        else:
            _run_dask(spec_json, todo, scheduler, workers, write)
    finally:
        bar.close()
    return SweepResult(str(out), spec.size, n_blocks, len(todo), n_blocks - len(todo))


def _init_worker() -> None:
    """Pool processes parallelise over blocks: one numba thread each."""
    import numba

    numba.set_num_threads(1)


def _run_local(spec_json: str, todo: list[int], workers: int, write) -> None:
    if workers == 1 or len(todo) <= 1:
        for k in todo:
            write(*compute_block(spec_json, k))
        return
    ctx = get_context("spawn")  # no fork of a process holding numba/OpenMP threads
    with ProcessPoolExecutor(max_workers=workers, mp_context=ctx,
                             initializer=_init_worker) as pool:
        pending: set = set()
        it = iter(todo)
        for k in itertools.islice(it, 2 * workers):
            pending.add(pool.submit(compute_block, spec_json, k))
        while pending:
            finished, pending = wait(pending, return_when=FIRST_COMPLETED)
            for fut in finished:
                write(*fut.result())
                nxt = next(it, None)
                if nxt is not None:
                    pending.add(pool.submit(compute_block, spec_json, nxt))


def _run_dask(spec_json: str, todo: list[int], scheduler: str, workers: int | None,
              write) -> None:
    from distributed import Client, LocalCluster, as_completed

    cluster = None
    if scheduler == "local":
        cluster = LocalCluster(n_workers=workers or 1, threads_per_worker=1,
                               dashboard_address=None)
        client = Client(cluster)
    else:
        try:
            client = Client(scheduler, timeout="10s")
        except OSError as err:
            raise GeoswimError(f"cannot reach the Dask scheduler at {scheduler}: {err}") from None
    try:
        n_slots = 2 * max(1, len(client.nthreads()))
        it = iter(todo)
        futs = [client.submit(compute_block, spec_json, k, pure=False)
                for k in itertools.islice(it, n_slots)]
        ac = as_completed(futs)
        for fut in ac:
            write(*fut.result())
            fut.release()
            nxt = next(it, None)
            if nxt is not None:
                ac.add(client.submit(compute_block, spec_json, nxt, pure=False))
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


def open_sweep(out: str | Path) -> xr.Dataset:
    """The results of a sweep store as an ``xarray.Dataset`` (lazy), with
    ``attrs["complete"]`` telling whether every block is done; ``chunk_done`` is dropped."""
    out = Path(out)
    if not out.exists():
        raise GeoswimError(f"sweep store {out} does not exist")
    ds = xr.open_zarr(out, consolidated=False)
    done = ds["chunk_done"].values
    ds = ds.drop_vars("chunk_done")
    ds.attrs["complete"] = bool(np.all(done == 1))
    ds.attrs["chunks_done"] = int(np.sum(done == 1))
    return ds

