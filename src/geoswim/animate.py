"""Animations of swimmer trajectories: GIF (Pillow) or MP4 (ffmpeg, where installed).

Each frame draws the links in the world frame and the trail of the reference point up to that
time:

* internally actuated chains (:class:`geoswim.kinematic.simulate.GaitTrajectory`): the
  body-frame link
  segments ``chain.link_segments(alpha(t))`` mapped by the pose ``g(t)``,
  ``p_world = R(t) p_body + r(t)`` (2D for planar chains, 3D for spatial ones); the trail is
  the body-frame origin ``r(t)`` (the centre of the reference link);
* magnetic chains (:class:`geoswim.magnetic.simulate.MagneticTrajectory`): from
  ``q = (x, y, theta_1..theta_N)`` the joint points ``p_1 = (x, y)``,
  ``p_{i+1} = p_i + L_i (cos theta_i, sin theta_i)``; the trail is ``p_1`` and an arrow in
  the corner shows the field vector ``B(t)`` (scaled by the largest ``|B|`` of the run).

Frames are drawn by matplotlib's movie writers (``PillowWriter``, ``FFMpegWriter``) in their
``saving`` loop, one render per frame.  Frames are a subset of the trajectory's samples
(``frames`` evenly spaced ones, or every ``stride``-th), so nothing is interpolated.
Memory is bounded: only the selected frames' geometry is computed, GIF frames are kept
palette-quantised (one byte per pixel) until the file is written, and a request above
:data:`MAX_GIF_BYTES` is refused; MP4 frames stream to ffmpeg.
"""

from __future__ import annotations

import math
import shutil
from pathlib import Path
from typing import TYPE_CHECKING, cast

import numpy as np
from numpy.typing import NDArray

from geoswim.core.errors import GeoswimError
from geoswim.core.files import atomic_path
from geoswim.core.results import RunResult

if TYPE_CHECKING:
    from mpl_toolkits.mplot3d.art3d import Line3D
    from mpl_toolkits.mplot3d.axes3d import Axes3D

__all__ = ["MAX_FRAMES", "MAX_GIF_BYTES", "animate", "frame_indices", "world_links"]

Array = NDArray[np.float64]

#: Most frames one animation may have.
MAX_FRAMES = 2000
#: Most bytes of palette frames a GIF may hold in memory before it is written.
MAX_GIF_BYTES = 256 * 2**20


def frame_indices(
    n_samples: int, frames: int | None = None, stride: int | None = None
) -> NDArray[np.int64]:
    """Indices of the samples shown: every ``stride``-th sample, or ``frames`` evenly spaced
    ones including the first and last (at most ``n_samples``); default 100 frames."""
    if frames is not None and stride is not None:
        raise GeoswimError("give either frames or stride, not both")
    if stride is not None:
        if stride < 1:
            raise GeoswimError(f"stride must be a positive integer, got {stride}")
        idx = np.arange(0, n_samples, stride)
    else:
        frames = 100 if frames is None else frames
        if frames < 2:
            raise GeoswimError(f"an animation needs at least 2 frames, got {frames}")
        idx = np.unique(np.round(np.linspace(0, n_samples - 1, min(frames, n_samples)))).astype(
            np.int64
        )
    if idx.size > MAX_FRAMES:
        raise GeoswimError(
            f"{idx.size} frames is more than {MAX_FRAMES}: use fewer frames or a larger stride"
        )
    return idx


def world_links(traj: RunResult, index: NDArray[np.int64] | int) -> tuple[Array, Array]:
    """Start and end points of every link in the world frame at the samples ``index``:
    two arrays of shape ``(k, n_links, d)``, ``d = 2`` for planar and magnetic chains,
    ``3`` for spatial ones (units of the trajectory: m); the run's own
    :meth:`~geoswim.core.results.RunResult.link_positions`."""
    return traj.link_positions(np.atleast_1d(np.asarray(index, dtype=np.int64)))


def _writer(out: Path, fps: int):
    from matplotlib.animation import FFMpegWriter, PillowWriter

    suffix = out.suffix.lower()
    if suffix == ".gif":

        class _PaletteWriter(PillowWriter):
            """PillowWriter keeping each frame palette-quantised (1 byte per pixel)."""

            def grab_frame(self, **savefig_kwargs):
                super().grab_frame(**savefig_kwargs)
                self._frames[-1] = self._frames[-1].convert("RGB").quantize(colors=256)

        return _PaletteWriter(fps=fps)
    if suffix == ".mp4":
        if shutil.which("ffmpeg") is None:
            raise GeoswimError(
                f"writing {out} needs ffmpeg, which is not on PATH: install it or write a .gif"
            )
        return FFMpegWriter(fps=fps)
    raise GeoswimError(f"cannot write animation {out}: the file name must end in .gif or .mp4")


def animate(
    traj: RunResult,
    out: str | Path,
    *,
    frames: int | None = None,
    stride: int | None = None,
    fps: int = 20,
    dpi: int = 80,
    size: float = 5.0,
    trail: bool = True,
) -> Path:
    """Write an animation of ``traj`` (a kinematic or magnetic trajectory) to ``out``
    (``.gif``, or ``.mp4`` where ffmpeg is installed); returns the path.

    ``frames`` evenly spaced samples (default 100) or every ``stride``-th sample are shown at
    ``fps`` frames per second; the figure is ``size`` inches square at ``dpi``."""
    from matplotlib import colormaps
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    from matplotlib.patches import FancyArrowPatch

    out = Path(out)
    if not (isinstance(fps, int) and fps >= 1):
        raise GeoswimError(f"fps must be a positive integer, got {fps}")
    if not (dpi >= 10 and math.isfinite(size) and size > 0):
        raise GeoswimError(f"need dpi >= 10 and a positive size, got dpi={dpi}, size={size}")
    idx = frame_indices(len(traj.times), frames, stride)
    pixels = round(size * dpi) ** 2
    if out.suffix.lower() == ".gif" and idx.size * pixels > MAX_GIF_BYTES:
        raise GeoswimError(
            f"{idx.size} frames of {int(size * dpi)}^2 pixels exceed the GIF "
            f"memory bound ({MAX_GIF_BYTES // 2**20} MiB): lower frames or dpi, "
            "or write an .mp4"
        )
    writer = _writer(out, fps)
    start, end = world_links(traj, idx)
    path = np.asarray(traj.trail)
    t = np.asarray(traj.times)
    d = start.shape[-1]
    allpts = np.concatenate([start.reshape(-1, d), end.reshape(-1, d), path])
    lo, hi = allpts.min(0), allpts.max(0)
    half = max(float(np.max(hi - lo)) / 2, 1e-9) * 1.08
    mid = (hi + lo) / 2

    fig = Figure(figsize=(size, size))  # no pyplot: works under any backend, nothing to close
    FigureCanvasAgg(fig)
    ax = fig.add_subplot(projection="3d" if d == 3 else None)
    n_links = start.shape[1]
    ref = traj.reference_link
    colors = colormaps["viridis"](np.linspace(0.1, 0.85, n_links))
    links = [
        ax.plot(
            *([np.nan] * 2 if d == 2 else [[np.nan]] * 3),
            "-o",
            lw=3.5 if k == ref else 2.5,
            ms=3,
            color=colors[k],
        )[0]
        for k in range(n_links)
    ]
    (tr,) = ax.plot(*([np.nan] * 2 if d == 2 else [[np.nan]] * 3), "-", lw=1, color="0.4")
    if d == 2:
        ax.set_xlim(mid[0] - half, mid[0] + half)
        ax.set_ylim(mid[1] - half, mid[1] + half)
        ax.set_aspect("equal")
    else:
        ax3 = cast("Axes3D", ax)
        for setter, m in zip((ax3.set_xlim, ax3.set_ylim, ax3.set_zlim), mid, strict=True):
            setter(m - half, m + half)
        ax3.set_zlabel("z [m]")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    name = traj.name
    label = ax.set_title("")
    arrow = None
    if traj.field is not None:
        B = np.asarray(traj.field)
        bmax = float(np.max(np.linalg.norm(B, axis=1))) or 1.0
        arrow = FancyArrowPatch(
            (0.12, 0.85),
            (0.12, 0.85),
            transform=ax.transAxes,
            arrowstyle="-|>",
            mutation_scale=12,
            color="crimson",
            lw=2,
        )
        ax.add_patch(arrow)
        ax.text(0.12, 0.95, "B", transform=ax.transAxes, color="crimson", ha="center")

    def update(k: int):
        i = idx[k]
        for n, line in enumerate(links):
            seg = np.stack([start[k, n], end[k, n]])
            if d == 2:
                line.set_data(seg[:, 0], seg[:, 1])
            else:
                cast("Line3D", line).set_data_3d(seg[:, 0], seg[:, 1], seg[:, 2])
        if trail:
            p = path[: i + 1]
            if d == 2:
                tr.set_data(p[:, 0], p[:, 1])
            else:
                cast("Line3D", tr).set_data_3d(p[:, 0], p[:, 1], p[:, 2])
        if arrow is not None:
            b = B[i] / bmax * 0.1
            arrow.set_positions((0.12, 0.85), (0.12 + b[0], 0.85 + b[1]))
        label.set_text(f"{name}: t = {t[i]:.3f} s")

    # The movie writer's own loop (what FuncAnimation.save runs), without FuncAnimation's extra
    # redraw after each frame: one render per frame.
    with atomic_path(out) as tmp, writer.saving(fig, str(tmp), dpi):  # old file kept on a kill
        for k in range(len(idx)):
            update(k)
            writer.grab_frame()
    return out
