"""Figures of the design analyses (Fig. 4.7-4.9); each returns ``(fig, axes)``."""

from __future__ import annotations

import numpy as np
import xarray as xr


def _plt():
    import matplotlib.pyplot as plt

    return plt


def plot_frequency(omega, asymptotic, simulated, eps: float, ax=None):
    """Fig. 4.7: displacement per cycle against frequency, asymptotics and simulation."""
    plt = _plt()
    fig, ax = (plt.subplots(figsize=(6, 4)) if ax is None else (ax.figure, ax))
    ax.plot(omega, asymptotic, "-", label=r"asymptotic $\epsilon^2 T S_x$")
    ax.plot(omega, simulated, "o", ms=4, label="full simulation")
    ax.set_xscale("log")
    ax.set_xlabel(r"$\omega\,T_m$")
    ax.set_ylabel(r"$\Delta x$ per cycle [L]")
    ax.set_title(rf"$\gamma=2, \beta=3, \epsilon={eps:g}$")
    ax.legend()
    return fig, ax


def plot_landscape(values: xr.DataArray, optimum=None, ax=None):
    """Displacement per cycle over ``(gamma, beta)`` with the optimum marked."""
    plt = _plt()
    fig, ax = (plt.subplots(figsize=(6, 5)) if ax is None else (ax.figure, ax))
    m = ax.pcolormesh(values.beta, values.gamma, values.values, shading="auto")
    fig.colorbar(m, ax=ax, label=r"$\Delta x$ per cycle [L]")
    if optimum is not None:
        ax.plot(optimum[1], optimum[0], "r*", ms=12, label="asymptotic optimum")
        ax.legend()
    ax.set_xlabel(r"$\beta = m_3/m_1$")
    ax.set_ylabel(r"$\gamma = m_2/m_1$")
    return fig, ax


def plot_curl(ds: xr.Dataset, loops: dict | None = None):
    """Fig. 4.8: both components of ``curl J`` with loops ``{label: (theta (M, 2), colour)}``."""
    plt = _plt()
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.6))
    for ax, comp in zip(axes, ("x", "y"), strict=True):
        v = ds.curl_J.sel(component=comp).values
        lim = np.nanpercentile(np.abs(v), 99)
        m = ax.pcolormesh(ds.theta1, ds.theta2, v.T, cmap="RdBu_r", vmin=-lim, vmax=lim,
                          shading="auto")
        fig.colorbar(m, ax=ax)
        for label, (th, colour) in (loops or {}).items():
            ax.plot(np.r_[th[:, 0], th[:1, 0]], np.r_[th[:, 1], th[:1, 1]], color=colour,
                    lw=1.8, label=label)
        ax.set_title(rf"curl $J_{comp}$")
        ax.set_xlabel(r"$\theta_1$")
        ax.set_ylabel(r"$\theta_2$")
        ax.set_aspect("equal")
    axes[0].legend(loc="lower left", fontsize=8)
    return fig, axes


def plot_inverse(t, states, field, L: float = 1.0):
    """Fig. 4.9: path of the swimmer, angles and designed field against time."""
    plt = _plt()
    fig, axes = plt.subplots(1, 3, figsize=(13, 3.8))
    axes[0].plot(states[:, 0] / L, states[:, 1] / L)
    axes[0].set_xlabel("x [L]")
    axes[0].set_ylabel("y [L]")
    axes[0].set_aspect("equal", adjustable="datalim")
    axes[1].plot(t, states[:, 2], label=r"$\theta_1$")
    axes[1].plot(t, states[:, 3], label=r"$\theta_2$")
    axes[1].set_xlabel("t [s]")
    axes[1].legend()
    axes[2].plot(t, field[:, 0], label="$B_x$")
    axes[2].plot(t, field[:, 1], label="$B_y$")
    axes[2].set_xlabel("t [s]")
    axes[2].set_ylabel("field [T]")
    axes[2].legend()
    return fig, axes
