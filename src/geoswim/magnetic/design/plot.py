"""Figures of the design analyses (Fig. 4.7-4.9).

Every function follows :mod:`geoswim.core.plotting`: ``plot_x(data, *, ax=None, **style)``
returning a :class:`~geoswim.core.plotting.PlotResult` (multi-panel figures take ``ax`` as a
sequence with one Axes per panel).
"""

from __future__ import annotations

from typing import Any

import numpy as np
import xarray as xr
from numpy.typing import ArrayLike, NDArray

from geoswim.core.plotting import PlotResult, axes_for

__all__ = ["plot_curl", "plot_frequency", "plot_inverse", "plot_landscape"]


def plot_frequency(
    omega: Any, asymptotic: Any, simulated: Any, eps: float, *, ax: Any = None, **style: Any
) -> PlotResult:
    """Fig. 4.7: displacement per cycle against frequency, asymptotics and simulation;
    ``style`` goes to the asymptotic curve's ``plot`` call."""
    fig, (ax,) = axes_for(ax, figsize=(6, 4))
    (asym,) = ax.plot(
        omega, asymptotic, "-", **{"label": r"asymptotic $\epsilon^2 T S_x$", **style}
    )
    (sim,) = ax.plot(omega, simulated, "o", ms=4, label="full simulation")
    ax.set_xscale("log")
    ax.set_xlabel(r"$\omega\,T_m$")
    ax.set_ylabel(r"$\Delta x$ per cycle [L]")
    ax.set_title(rf"$\gamma=2, \beta=3, \epsilon={eps:g}$")
    ax.legend()
    return PlotResult(fig, (ax,), (asym, sim))


def _edges(c: ArrayLike) -> NDArray[np.float64]:
    """Cell edges around positive, increasing centres ``c``: geometric midpoints (log axes)."""
    c = np.asarray(c, dtype=float)
    if c.size == 1:
        return c[0] * np.array([0.8, 1.25])
    mid = np.sqrt(c[1:] * c[:-1])
    return np.r_[c[0] ** 2 / mid[0], mid, c[-1] ** 2 / mid[-1]]


def plot_landscape(
    values: xr.DataArray,
    *,
    ax: Any = None,
    optimum: Any = None,
    thesis: Any = None,
    title: str | None = None,
    **style: Any,
) -> PlotResult:
    """Displacement per cycle over ``(gamma, beta)`` (log axes, positive ratios) with the
    ``optimum`` and the ``thesis``'s point, each ``(gamma, beta)``, marked; ``style`` goes to
    the ``pcolormesh`` call."""
    fig, (ax,) = axes_for(ax, figsize=(6, 5))
    m = ax.pcolormesh(_edges(values.beta), _edges(values.gamma), values.values, **style)
    fig.colorbar(m, ax=ax, label=r"$\Delta x$ per cycle [L]")
    ax.set_xscale("log")
    ax.set_yscale("log")
    if optimum is not None:
        ax.plot(optimum[1], optimum[0], "r*", ms=13, mec="k", label="asymptotic optimum")
    if thesis is not None:
        ax.plot(
            thesis[1], thesis[0], "wo", ms=9, mec="k", label=rf"thesis $\gamma=\beta={thesis[0]:g}$"
        )
    if optimum is not None or thesis is not None:
        ax.legend(loc="lower left", fontsize=9)
    ax.set_xlabel(r"$\beta = m_3/m_1$")
    ax.set_ylabel(r"$\gamma = m_2/m_1$")
    if title:
        ax.set_title(title, fontsize=10)
    return PlotResult(fig, (ax,), (m,))


def plot_curl(
    ds: xr.Dataset,
    *,
    ax: Any = None,
    loops: dict[str, tuple[NDArray[np.float64], str]] | None = None,
    singular: float | None = None,
    singular_label: str = r"$H$ singular: $\theta_1-\theta_2=k\pi$",
    **style: Any,
) -> PlotResult:
    """Fig. 4.8: both components of ``curl J`` with loops ``{label: (theta (M, 2), colour)}``
    and, with ``singular = c``, the singular lines ``theta1 - theta2 = c + k pi`` (dashed; the
    one through the centre labelled ``theta1 = theta2`` when ``c = 0``).  One legend below the
    panels on a grey background, so that white and black loops both show.  ``style`` goes to
    both ``pcolormesh`` calls."""
    if ax is None:
        import matplotlib.pyplot as plt

        fig, axs = plt.subplots(1, 2, figsize=(11, 5.2), layout="constrained")
        axes = tuple(axs)
    else:
        fig, axes = axes_for(ax, panels=2)
    style = {"cmap": "RdBu_r", "shading": "auto", **style}
    meshes = []
    lo, hi = float(ds.theta1[0]), float(ds.theta1[-1])
    for ax, comp in zip(axes, ("x", "y"), strict=True):
        v = ds.curl_J.sel(component=comp).values
        lim = np.nanpercentile(np.abs(v), 99)
        m = ax.pcolormesh(ds.theta1, ds.theta2, v.T, vmin=-lim, vmax=lim, **style)
        meshes.append(m)
        fig.colorbar(m, ax=ax, label=rf"curl $J_{comp}$ [L/rad$^2$]")
        if singular is not None:
            t = np.array([lo, hi])
            for k in range(-2, 3):
                ax.plot(
                    t,
                    t - singular - k * np.pi,
                    color="0.25",
                    ls="--",
                    lw=1.0,
                    label=singular_label if k == 0 else None,
                )
            if abs(singular) < 1e-12:
                ax.text(
                    0.55 * hi,
                    0.55 * hi + 0.25,
                    r"$\theta_1=\theta_2$",
                    rotation=45,
                    ha="center",
                    va="bottom",
                    fontsize=9,
                    color="0.15",
                )
        for label, (th, colour) in (loops or {}).items():
            ax.plot(
                np.r_[th[:, 0], th[:1, 0]],
                np.r_[th[:, 1], th[:1, 1]],
                color=colour,
                lw=1.8,
                label=label,
            )
        ax.set_xlim(lo, hi)
        ax.set_ylim(lo, hi)
        ax.set_title(rf"curl $J_{comp}$")
        ax.set_xlabel(r"$\theta_1$")
        ax.set_ylabel(r"$\theta_2$")
        ax.set_aspect("equal")
    h, lab = axes[0].get_legend_handles_labels()
    if h:
        leg = fig.legend(
            h,
            lab,
            loc="outside lower center",
            ncol=len(h),
            fontsize=9,
            facecolor="0.6",
            framealpha=1.0,
        )
        leg.get_frame().set_edgecolor("0.3")
    return PlotResult(fig, axes, tuple(meshes))


def plot_inverse(
    t: Any,
    states: Any,
    field: Any,
    *,
    ax: Any = None,
    L: float = 1.0,
    title: str | None = None,
    **style: Any,
) -> PlotResult:
    """Fig. 4.9: path of the swimmer, angles and designed field against time (three panels);
    ``style`` goes to the path's ``plot`` call."""
    if ax is None:
        import matplotlib.pyplot as plt

        fig, axs = plt.subplots(1, 3, figsize=(13, 4.2), layout="constrained")
        axes = tuple(axs)
    else:
        fig, axes = axes_for(ax, panels=3)
    (path,) = axes[0].plot(states[:, 0] / L, states[:, 1] / L, **style)
    axes[0].set_xlabel("x [L]")
    axes[0].set_ylabel("y [L]")
    axes[0].set_aspect("equal", adjustable="datalim")
    axes[0].set_title("path of (x, y)", fontsize=10)
    axes[1].plot(t, states[:, 2], label=r"$\theta_1$")
    axes[1].plot(t, states[:, 3], label=r"$\theta_2$")
    axes[1].set_xlabel("t [s]")
    axes[1].set_ylabel("angle [rad]")
    axes[1].set_title("link angles", fontsize=10)
    axes[2].plot(t, field[:, 0], label="$B_x$")
    axes[2].plot(t, field[:, 1], label="$B_y$")
    axes[2].set_xlabel("t [s]")
    axes[2].set_ylabel("field [T]")
    axes[2].set_title("designed field (Eq. 4.24)", fontsize=10)
    for ax in axes[1:]:
        ax.legend(loc="upper right", ncol=2, fontsize=9, framealpha=0.9)
        lo, hi = ax.get_ylim()
        ax.set_ylim(lo, hi + 0.25 * (hi - lo))  # head room for the legend
    if title:
        fig.suptitle(title)
    return PlotResult(fig, axes, (path,))
