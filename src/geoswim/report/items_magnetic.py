"""Report items of thesis Ch. 4 (magnetic swimmers): Figs. 4.2-4.6, Tables 4.2-4.5 and
Fig. 4.13.

The model is ``geoswim.magnetic`` with Table 4.1's parameters as ``docs/magnetic.md`` reads
them (``T_m = c_t L^3 / (V h B) = 0.1 s``, ``xi = c_t``, ``c_n = 2 c_t``).  The main
discrepancy with the thesis (sweep peak 3.9 Hz vs 7.6 Hz; 33.7 L vs Table 4.2's 18.12) is
diagnosed in ``docs/magnetic_thesis_comparison.md`` with ``scripts/thesis_magnetic_variants.py``;
Fig. 4.2 shows, beside geoswim's curve, the only discrete reading that moves the peak to
7.6 Hz: Table 4.1's ``xi`` taken as the *normal* drag (``c_n = xi``, ``c_t = xi / 2``), which
is a parameter choice of the same library model, not a different model.
"""

from __future__ import annotations

import math

import numpy as np
import xarray as xr

from geoswim.core.plotting import PlotResult
from geoswim.magnetic import (
    MagneticChain,
    basin,
    frequency_sweep,
    limit_cycle,
    make_input,
    regenerate_tables,
    simulate_magnetic,
    simulate_magnetic_batch,
    turning_time,
    u_circle,
)
from geoswim.magnetic.analysis import PRINTED_TABLES
from geoswim.magnetic.paths import centre, swim_circle, swim_rectangle
from geoswim.magnetic.plot import plot_trajectory
from geoswim.magnetic.simulate import MagneticTrajectory
from geoswim.report.core import ItemResult
from geoswim.report.stages import compare, scalar, staged_item

#: Sec. 4.3.1's swimmer: m_t = (0.5, 1), no spring, Table 4.1 defaults.
M_TWO = (0.5, 1.0)
F_THESIS = 7.6  # Hz, the thesis's operating frequency
V_THESIS = 0.092  # BL/s, the thesis's average speed at 7.6 Hz (Sec. 4.3.1)
V_RTOL = 0.1  # tolerance on speeds: within 10 % of the thesis's
T422 = 18.12  # L in 100 s, Table 4.2 u_trans (1, 2)
DIAG = "docs/magnetic_thesis_comparison.md"
BL = "BL = 2L, the length of the two-link chain"


def _chain(**kw) -> MagneticChain:
    return MagneticChain(m_t=M_TWO, **kw)


def _xi_is_cn_chain() -> MagneticChain:
    """Hypothesis (a) of the diagnosis: Table 4.1's xi = 0.1 is c_n, so c_t = 0.05."""
    return _chain(c_t=0.05, c_n=0.1)


def _transient_share(ch: MagneticChain, frequency: float, duration: float = 100.0) -> float:
    """Relative change of the net displacement in ``duration`` from ``theta = 0`` against
    ``n`` steady cycles, ``| |p(nT) - p(0)| / (n |d_cycle|) - 1 |`` with ``n = round(duration
    f)`` and ``d_cycle`` the limit cycle's displacement per period (transient's share)."""
    field = make_input("trans", 1.0, frequency)
    n = round(duration * frequency)
    y = simulate_magnetic_batch(
        ch, field, np.arange(n + 1) / frequency, rtol=1e-10, atol=1e-12
    ).states[0]
    net = np.hypot(*(y[-1, :2] - y[0, :2])) / ch.L
    steady = n * float(np.hypot(*limit_cycle(ch, field).displacement_per_cycle))
    return abs(net / steady - 1)


READINGS = ("geoswim", "xi_is_cn")
READING_LABELS = (
    "geoswim: xi read as c_t (c_n = 0.2, T_m = 0.1 s)",
    "xi read as c_n (c_t = 0.05)",
)
F_RTOL = 0.1  # tolerance on frequencies: within 10 % of the thesis's


def compute_fig4_2(quick: bool) -> xr.Dataset:
    """Steady displacement in ``T_max = 100 s`` under ``u_trans`` against frequency, with
    Table 4.1's ``xi`` read as ``c_t`` (geoswim) and as ``c_n``; the peaks, and the share of the
    transient from ``theta = 0`` in 100 s at the peak and at 7.6 Hz."""
    if quick:
        fr = np.concatenate([np.arange(1.0, 12.0, 1.0), [15, 20, 30, 50, 75, 100]])
        cycles = 30
    else:
        fr = np.concatenate([np.arange(0.5, 20.0, 0.25), np.arange(20.0, 100.1, 5.0)])
        cycles = 80
    sweeps = [frequency_sweep(ch, fr, cycles=cycles) for ch in (_chain(), _xi_is_cn_chain())]
    pg = sweeps[0].attrs["peak_frequency"]
    return xr.Dataset(
        {
            "displacement_100s": (
                ("reading", "frequency"),
                np.stack([100 * ds["average_speed"].values for ds in sweeps]),
                {"units": "L", "long_name": "steady displacement in T_max = 100 s"},
            ),
            "peak_frequency": (
                ("reading",),
                [ds.attrs["peak_frequency"] for ds in sweeps],
                {"units": "Hz"},
            ),
            "peak_speed": (
                ("reading",),
                [ds.attrs["peak_speed"] for ds in sweeps],
                {"units": "L/s"},
            ),
            "transient_share_at_peak": scalar(_transient_share(_chain(), pg), "1"),
            "transient_share_at_thesis_frequency": scalar(
                _transient_share(_chain(), F_THESIS), "1"
            ),
        },
        coords={
            "reading": ("reading", list(READINGS), {"long_name": "; ".join(READING_LABELS)}),
            "frequency": ("frequency", fr, {"units": "Hz"}),
        },
        attrs={"cycles": cycles, "m_t": list(M_TWO), "input": "trans"},
    )


def figures_fig4_2(ds: xr.Dataset) -> dict[str, PlotResult]:
    """Both sweeps on a log frequency axis with their peaks, and the thesis's point."""
    import matplotlib.pyplot as plt

    fr = ds.frequency.values
    fig, ax = plt.subplots(figsize=(6.5, 4))
    for k, label, c in zip(READINGS, READING_LABELS, ("C0", "C1"), strict=True):
        ax.plot(fr, ds.displacement_100s.sel(reading=k), "-o", ms=2.5, color=c, label=label)
        ax.axvline(float(ds.peak_frequency.sel(reading=k)), color=c, lw=0.8, ls="--")
    ax.plot(
        [F_THESIS],
        [V_THESIS * 2 * 100],
        "k*",
        ms=12,
        label=f"thesis: {F_THESIS} Hz, {V_THESIS} BL/s (BL = 2L)",
    )
    ax.set_xscale("log")
    ax.set_xlabel("frequency [Hz]")
    ax.set_ylabel("displacement in 100 s [L]")
    ax.set_title("u_trans = (1, sin wt), m = (0.5, 1), no spring")
    ax.legend(fontsize="small")
    fig.tight_layout()
    return {"fig4_2.png": PlotResult(fig, (ax,))}


def verdict_fig4_2(ds: xr.Dataset) -> ItemResult:
    """Peak frequency and speed against the thesis's 7.6 Hz and 0.092 BL/s."""
    pg, pa = (float(ds.peak_frequency.sel(reading=k)) for k in READINGS)
    sg, sa = (float(ds.peak_speed.sel(reading=k)) for k in READINGS)
    tr_peak = float(ds.transient_share_at_peak)
    tr_76 = float(ds.transient_share_at_thesis_frequency)
    cycles = int(ds.attrs["cycles"])
    per_v, per_t = V_THESIS * 2 / F_THESIS, T422 / round(100 * F_THESIS)
    vf, cf = compare("peak frequency", pg, F_THESIS, F_RTOL, "Hz")
    vs, cs = compare("peak speed", sg / 2, V_THESIS, V_RTOL, "BL/s")
    return ItemResult(
        thesis=(
            "displacement in T_max = 100 s over 0-100 Hz peaks at 7.6 Hz (~8 Hz); "
            "v_avg = 0.092 BL/s"
        ),
        geoswim=(
            f"peak {pg:.2f} Hz, {sg:.3f} L/s = {sg / 2:.3f} BL/s (BL = 2L), i.e. "
            f"{100 * sg:.1f} L in 100 s; per cycle at the peak {sg / pg:.3f} L. With xi read "
            f"as c_n: peak {pa:.2f} Hz, {sa / 2:.3f} BL/s"
        ),
        verdict="reproduced" if vf == vs == "reproduced" else "differs",
        check=f"{cf}; {cs}",
        difference=(
            f"peak frequency x{F_THESIS / pg:.2f} lower, speed x{sg / 2 / V_THESIS:.1f} "
            f"higher; reading xi = c_n matches the frequency ({pa:.2f} Hz) but the speed "
            f"is then x{sa / 2 / V_THESIS:.1f} the thesis's"
        ),
        explanation=(
            f"{BL}. Both curves are geoswim's derived model; they differ only in which drag "
            "Table 4.1's xi is (legend: 'xi read as c_n' sets c_n = xi = 0.1, c_t = 0.05). "
            "A time-unit change (xi = c_n, Hz vs rad/s, unnormalised m) only "
            "rescales the frequency axis: the displacement per cycle at the speed peak is "
            f"invariant ({sg / pg:.3f} L here) while the thesis's numbers imply "
            f"{per_v:.4f} L per cycle from its speed (0.092 BL/s x 2 L / 7.6 Hz) or "
            f"{per_t:.4f} L from Table 4.2's 18.12 L in 100 s (/ 760 cycles), "
            f"x{sg / pg / per_v:.1f}-{sg / pg / per_t:.1f} less. "
            "Of the discrete hypotheses tested in scripts/thesis_magnetic_variants.py (xi = "
            "c_n; Eq. 2.18's missing c_n as printed; torques about link ends; spring sign; "
            "100 s from theta = 0 vs steady; BL = L vs 2L), only xi = c_n reproduces 7.6 Hz "
            f"and none gives 0.092 BL/s together with it; see {DIAG}. The transient from "
            f"theta = 0 changes the 100 s displacement by {100 * tr_peak:.2f} % at the peak "
            f"({pg:.2f} Hz) and {100 * tr_76:.2f} % at 7.6 Hz against whole steady cycles "
            "(not plotted)."
        ),
        data={
            "peak_frequency_hz": pg,
            "peak_speed_L_per_s": sg,
            "peak_speed_BL_per_s": sg / 2,
            "xi_is_cn": {"peak_frequency_hz": pa, "peak_speed_BL_per_s": sa / 2},
            "cycles": cycles,
            "n_frequencies": int(ds.sizes["frequency"]),
            "transient_share_at_peak": tr_peak,
            "transient_share_at_7.6Hz": tr_76,
            "thesis_per_cycle_L": {"from_0.092_BL_per_s": per_v, "from_table_4.2": per_t},
        },
    )


staged_item("fig4.2", compute=compute_fig4_2, figures=figures_fig4_2, verdict=verdict_fig4_2)


def compute_fig4_3(quick: bool) -> xr.Dataset:
    """The ``u_trans`` limit cycle at 7.6 Hz (fixed point of the period map, Floquet
    multipliers), its basin over seeded random starts, the first starts' paths and one period
    of the cycle."""
    ch = _chain()
    field = make_input("trans", 1.0, F_THESIS)
    lc = limit_cycle(ch, field)
    n_paths, cycles = (8, 12) if quick else (24, 30)
    bs = basin(
        ch,
        field,
        samples=60 if quick else 400,
        cycles=40 if quick else 60,
        seed=1,
        fixed_point=lc.fixed_point,
    )
    th0 = bs["initial"].values[:n_paths]  # the first of the basin's starts are drawn
    t = np.linspace(0, cycles / F_THESIS, 40 * cycles + 1)
    Y = simulate_magnetic_batch(ch, field, t, q0=th0).states
    tc = np.linspace(0, 1 / F_THESIS, 201)  # one period of the cycle itself
    C = simulate_magnetic(ch, field, tc, q0=lc.fixed_point).angles
    ds = bs.assign(
        path=(("path", "time", "link"), Y[:, :, 2:], {"units": "rad"}),
        cycle_angles=(("cycle_time", "link"), C, {"units": "rad"}),
        fixed_point=(("link",), lc.fixed_point, {"units": "rad"}),
        multiplier_modulus=(("mode",), np.abs(lc.multipliers), {"units": "1"}),
        displacement_per_cycle=(("xy",), lc.displacement_per_cycle, {"units": "L"}),
        residual=scalar(lc.residual, "rad"),
    ).assign_coords(
        time=("time", t, {"units": "s"}),
        cycle_time=("cycle_time", tc, {"units": "s"}),
        xy=["x", "y"],
    )
    ds.attrs = {  # the basin's, its fixed point now a variable
        "frequency_Hz": F_THESIS,
        "basin_cycles": bs.attrs["cycles"],
        "fraction_converged": bs.attrs["fraction_converged"],
        "seed": bs.attrs["seed"],
    }
    return ds


def figures_fig4_3(ds: xr.Dataset) -> dict[str, PlotResult]:
    """The drawn starts' paths (shifted by 2 pi onto the cycle) and the cycle."""
    import matplotlib.pyplot as plt

    fp = ds.fixed_point.values
    fig, ax = plt.subplots(figsize=(5, 5))
    for p in ds.path.values:
        shift = 2 * np.pi * np.round((p[-1] - fp) / (2 * np.pi))
        ax.plot(*(p - shift).T, lw=0.6)  # same cycle modulo 2 pi per angle
    ax.plot(*ds.cycle_angles.values.T, "k", lw=2, label="limit cycle")
    ax.plot(*fp, "k*", ms=10, label="fixed point of the period map")
    ax.set_xlabel(r"$\theta_1$ [rad]")
    ax.set_ylabel(r"$\theta_2$ [rad]")
    ax.set_title(
        f"u_trans at {F_THESIS} Hz: {ds.sizes['path']} of {ds.sizes['sample']} random starts shown"
    )
    ax.legend(fontsize="small")
    fig.tight_layout()
    return {"fig4_3.png": PlotResult(fig, (ax,))}


def verdict_fig4_3(ds: xr.Dataset) -> ItemResult:
    """Every seeded start reaching the cycle, and its multipliers inside the unit circle."""
    mods = ds.multiplier_modulus.values
    fp = ds.fixed_point.values
    frac = float(ds.attrs["fraction_converged"])
    n_paths = ds.sizes["path"]
    ok = frac == 1.0 and mods.max() < 1
    return ItemResult(
        thesis=(
            "all random initial orientations converge to the same limit cycle in "
            "(theta_1, theta_2): a large basin, even from links off by pi"
        ),
        geoswim=(
            f"{100 * frac:.1f} % of {ds.sizes['sample']} seeded uniform starts in "
            f"[-pi, pi]^2 reach the cycle (mod 2 pi) within {ds.attrs['basin_cycles']} periods; "
            f"Floquet multipliers |mu| = {mods[0]:.3g}, {mods[1]:.3g}; fixed point "
            f"theta = ({fp[0]:.3f}, {fp[1]:.3f}) rad; "
            f"{float(ds.displacement_per_cycle[0]):.4f} L per cycle along x"
        ),
        verdict="reproduced" if ok else "differs",
        check=(
            "'all converge': every seeded start reaches the cycle (mod 2 pi) and both Floquet "
            f"multipliers lie inside the unit circle ({100 * frac:.1f} %, max |mu| "
            f"{mods.max():.3g})"
        ),
        difference=(
            "qualitatively the same; the thesis gives no multipliers (geoswim's are an addition)"
        ),
        explanation=(
            "The angle dynamics are independent of (x, y), so the stroboscopic map on "
            "(theta_1, theta_2) carries the stability; its fixed point is found by "
            "Newton and its Jacobian by central differences. Both multipliers are well "
            "inside the unit circle, so the cycle is exponentially stable; paths are "
            "drawn shifted by multiples of 2 pi onto the cycle; the drawn paths are "
            f"the first {n_paths} of the basin's seeded starts. The cycle's size "
            f"depends on the drag reading (see {DIAG})."
        ),
        data={
            "multipliers_modulus": mods.tolist(),
            "fixed_point": fp.tolist(),
            "fraction_converged": frac,
            "residual": float(ds.residual),
        },
    )


staged_item("fig4.3", compute=compute_fig4_3, figures=figures_fig4_3, verdict=verdict_fig4_3)


def compute_fig4_4(quick: bool) -> xr.Dataset:
    """The two-link swimmer of Sec. 4.3.1 under ``u_trans`` at the thesis's frequency: states
    (head position [m], link angles [rad]) and field [T] sampled 20 times per field period."""
    ch = _chain()
    T = 20.0 if quick else 100.0
    t = np.linspace(0, T, int(T * F_THESIS * 20) + 1)
    tr = simulate_magnetic(ch, make_input("trans", 1.0, F_THESIS), t)
    return xr.Dataset(
        {
            "state": (("time", "variable"), tr.states, {"units": "m, m, rad, rad"}),
            "field": (("time", "component"), tr.field, {"units": "T"}),
        },
        coords={
            "time": ("time", t, {"units": "s"}),
            "variable": ["x", "y", "theta1", "theta2"],
            "component": ["Bx", "By"],
        },
        attrs={"duration_s": T, "frequency_Hz": F_THESIS, "L_m": ch.L, "input": "trans"},
    )


def _trajectory_fig4_4(ds: xr.Dataset) -> MagneticTrajectory:
    return MagneticTrajectory(_chain(), ds.time.values, ds.state.values, ds.field.values)


def figures_fig4_4(ds: xr.Dataset) -> dict[str, PlotResult]:
    """Head path and the link angles of the last four field periods."""
    T = float(ds.attrs["duration_s"])
    n_show = 4  # field periods shown in the angle panel
    res = plot_trajectory(
        _trajectory_fig4_4(ds), angle_window=(T - n_show / F_THESIS, T), equal_aspect=False
    )
    res.figure.set_size_inches(10, 4)
    res.axes[0].set_title(f"head path, u_trans at {F_THESIS} Hz, {T:g} s", fontsize="medium")
    res.axes[1].set_title(f"link angles, last {n_show} field periods", fontsize="medium")
    res.figure.tight_layout()
    return {"fig4_4.png": res}


def verdict_fig4_4(ds: xr.Dataset) -> ItemResult:
    """Direction, alignment and speed against the thesis's statement."""
    tr = _trajectory_fig4_4(ds)
    T = float(ds.attrs["duration_s"])
    d = (tr.head[-1] - tr.head[0]) / float(ds.attrs["L_m"])
    v = float(np.hypot(*d) / T)
    late = tr.angles[len(tr.times) // 2 :]
    mean = late.mean(axis=0)
    mean = np.where(np.abs(mean) < 0.005, 0.0, mean)  # no "-0.00" at the printed 2 decimals
    verdict, check = compare("v_avg at 7.6 Hz", v / 2, V_THESIS, V_RTOL, "BL/s")
    return ItemResult(
        verdict=verdict,
        check=check,
        thesis=(
            "translation along the constant field component (X_w); links stay aligned "
            "with it; v_avg = 0.092 BL/s at 7.6 Hz"
        ),
        geoswim=(
            f"over {T:g} s: dx = {d[0]:.2f} L, dy = {d[1]:.3f} L, v_avg = {v:.3f} L/s = "
            f"{v / 2:.3f} BL/s ({BL}); angles oscillate about ({mean[0]:.2f}, "
            f"{mean[1]:.2f}) rad with amplitudes "
            f"({np.ptp(late[:, 0]) / 2:.2f}, {np.ptp(late[:, 1]) / 2:.2f}) rad"
        ),
        difference=(f"direction and alignment agree; speed x{v / 2 / V_THESIS:.1f} the thesis's"),
        explanation=(
            "Motion is along +x, the constant component, with the links oscillating "
            "about it (the 'magnetisation spring'); the head's y oscillates at the "
            f"field frequency (the path plot's y axis has its own scale to show it; "
            f"net dy {d[1]:.3f} L). The speed factor is the drag/time-scale discrepancy "
            f"diagnosed in {DIAG}."
        ),
        data={"duration_s": T, "dx_L": float(d[0]), "dy_L": float(d[1]), "speed_BL_per_s": v / 2},
    )


staged_item("fig4.4", compute=compute_fig4_4, figures=figures_fig4_4, verdict=verdict_fig4_4)


#: "tracks a rectangle": the centroid stays within this share of the shorter side of the
#: reference rectangle.
FIG4_5_SHARE = 0.25


def compute_fig4_5(quick: bool) -> xr.Dataset:
    """A rectangle by switching ``R_{k pi/2} u_trans`` (Eq. 4.9) at 7.6 Hz: the chain centroid
    relative to its start [L], the link angles, the reference and the tracking errors."""
    ch = _chain()
    w, h = (2.0, 1.0) if quick else (4.0, 2.0)
    res = swim_rectangle(ch, w, h, frequency=F_THESIS, samples_per_cycle=4 if quick else 10)
    tr = res.trajectory
    e = res.errors
    return xr.Dataset(
        {
            "centroid": (
                ("time", "xy"),
                centre(ch, tr.states) - centre(ch, tr.states[0]),
                {"units": "L"},
            ),
            "angles": (("time", "link"), tr.angles, {"units": "rad"}),
            "reference": (("corner", "xy"), res.reference, {"units": "L"}),
            "switching_time": (("side",), e["switching_times"], {"units": "s"}),
            "error_max": scalar(e["max"], "L", "largest distance to the reference"),
            "error_rms": scalar(e["rms"], "L"),
            "error_final": scalar(e["final"], "L", "distance from the start at the end"),
        },
        coords={
            "time": ("time", tr.times, {"units": "s"}),
            "xy": ["x", "y"],
            "link": [1, 2],
            "side": [1, 2, 3, 4],
        },
        attrs={"width_L": w, "height_L": h, "frequency_Hz": F_THESIS},
    )


def figures_fig4_5(ds: xr.Dataset) -> dict[str, PlotResult]:
    """The centroid's path over the reference, and each side's wrapped angle cycle."""
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    axes[0].plot(*ds.centroid.values.T, lw=0.8, label="chain centroid")
    axes[0].plot(*ds.reference.values.T, "r--", lw=1, label="reference (Eq. 4.9)")
    axes[0].set_aspect("equal", adjustable="datalim")
    axes[0].set_xlabel("x / L")
    axes[0].set_ylabel("y / L")
    axes[0].legend(fontsize="small")
    t = ds.time.values
    edges = [0.0, *ds.switching_time.values]
    for k in range(4):
        m = (t >= edges[k]) & (t < edges[k + 1])
        th = np.angle(np.exp(1j * ds.angles.values[m]))
        axes[1].plot(*th.T, ".", ms=1.5, label=f"side {k + 1}: R_{k}pi/2 u_trans")
    axes[1].set_xlabel(r"$\theta_1$ (wrapped) [rad]")
    axes[1].set_ylabel(r"$\theta_2$ (wrapped) [rad]")
    axes[1].legend(fontsize="small", markerscale=5)
    fig.tight_layout()
    return {"fig4_5.png": PlotResult(fig, tuple(axes))}


def verdict_fig4_5(ds: xr.Dataset) -> ItemResult:
    """The tracking error against 'tracks a rectangle'."""
    w, h = float(ds.attrs["width_L"]), float(ds.attrs["height_L"])
    e = {
        "max": float(ds.error_max),
        "rms": float(ds.error_rms),
        "final": float(ds.error_final),
        "switching_times": ds.switching_time.values.tolist(),
    }
    bound = FIG4_5_SHARE * min(w, h)
    return ItemResult(
        thesis=(
            "switching R_{k pi/2} u_trans at t_1..t_4 (Eq. 4.9, chosen from the average "
            "speed) tracks a rectangle, with transients at each switch; one limit cycle per "
            "side"
        ),
        geoswim=(
            f"{w:g} x {h:g} L rectangle, switching at "
            f"{', '.join(f'{s:.1f}' for s in e['switching_times'])} s: centroid max "
            f"distance to the reference {e['max']:.3f} L, rms {e['rms']:.3f} L, final "
            f"{e['final']:.3f} L from the start"
        ),
        verdict="reproduced" if e["max"] <= bound else "differs",
        check=(
            f"'tracks a rectangle': the centroid stays within {FIG4_5_SHARE:g} of the shorter "
            f"side ({bound:.3g} L) of the reference (largest distance {e['max']:.3f} L)"
        ),
        difference="same behaviour; the thesis gives no error numbers",
        explanation=(
            "Switching times are side / measured steady speed; the heading turn is "
            "angle(d) - angle(v0) by rotation equivariance. The errors are the "
            "re-orientation transients after each switch (the links swing by pi/2 "
            "to the new constant component), as the thesis notes. Each side's "
            "(theta_1, theta_2) cycle is the first one rotated by k pi/2."
        ),
        data={"errors": e, "width_L": w, "height_L": h},
    )


staged_item("fig4.5", compute=compute_fig4_5, figures=figures_fig4_5, verdict=verdict_fig4_5)

RATIOS = (20.0, 200.0)  # w_slow = w / ratio
#: "turns (nearly) in place" against "traces a circle": the w/20 circle at most this share of
#: the w/200 one, which is a circle (fit rms at most 1 % of its radius).
FIG4_6_SHARE, FIG4_6_FIT = 0.2, 0.01


def compute_fig4_6(quick: bool) -> xr.Dataset:
    """``u_circle`` (Eq. 4.10) with ``w_slow = w/20`` and ``w/200``: the fitted circles of the
    centroid, their predicted radii ``v0 / w_slow``, and head and centroid paths sampled 40
    times a field cycle."""
    ch = _chain()
    runs = {r: swim_circle(ch, ratio=r, frequency=F_THESIS) for r in RATIOS}
    keys = ("w_slow", "radius", "predicted_radius", "fit_rms", "net_displacement")
    units = ("rad/s", "L", "L", "L", "L")
    ds = xr.Dataset(
        {
            k: (("ratio",), [float(c[k]) for c in runs.values()], {"units": u})
            for k, u in zip(keys, units, strict=True)
        },
        coords={"ratio": list(RATIOS), "xy": ["x", "y"]},
        attrs={"frequency_Hz": F_THESIS},
    )
    ds["circle_centre"] = (("ratio", "xy"), np.stack([c["centre"] for c in runs.values()]))
    ds["circle_centre"].attrs["units"] = "L"
    for r, c in runs.items():
        # swim_circle() samples once per field cycle; redraw the same run, 40 samples a cycle
        T = c["trajectory"].times[-1]
        t = np.linspace(0, T, 40 * round(T * F_THESIS) + 1)
        tr = simulate_magnetic(ch, u_circle(1.0, F_THESIS, c["w_slow"]), t)
        dim = f"time_w{r:g}"
        ds = ds.assign_coords({dim: (dim, t, {"units": "s"})})
        ds[f"head_w{r:g}"] = ((dim, "xy"), tr.head / ch.L, {"units": "L"})
        ds[f"centroid_w{r:g}"] = ((dim, "xy"), centre(ch, tr.states), {"units": "L"})
    return ds


def figures_fig4_6(ds: xr.Dataset) -> dict[str, PlotResult]:
    """Head and centroid paths for both slow rates, with the fitted circles."""
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(10, 4.5))
    for ax, r in zip(axes, RATIOS, strict=True):
        c = ds.sel(ratio=r)
        ax.plot(*ds[f"head_w{r:g}"].values.T, lw=0.5, label="head")
        ax.plot(*ds[f"centroid_w{r:g}"].values.T, lw=1.0, label="centroid")
        phi = np.linspace(0, 2 * np.pi, 200)
        R, (cx, cy) = float(c.radius), c.circle_centre.values
        ax.plot(
            cx + R * np.cos(phi),
            cy + R * np.sin(phi),
            "k:",
            lw=1.2,
            label="circle fitted to the\ncentroid once per cycle",
        )
        ax.set_aspect("equal", adjustable="datalim")
        ax.set_title(f"w_slow = w/{r:g}: R = {R:.3f} L")
        ax.set_xlabel("x / L")
        ax.set_ylabel("y / L")
        ax.legend(fontsize="small")
    fig.tight_layout()
    return {"fig4_6.png": PlotResult(fig, tuple(axes))}


def verdict_fig4_6(ds: xr.Dataset) -> ItemResult:
    """The two circles against 'turns nearly in place' and 'traces a circle'."""
    keys = ("w_slow", "radius", "predicted_radius", "fit_rms", "net_displacement")
    a, b = ({k: float(ds[k].sel(ratio=r)) for k in keys} for r in RATIOS)
    for d, r in zip((a, b), RATIOS, strict=True):
        d["centre"] = ds.circle_centre.sel(ratio=r).values
    v0 = a["predicted_radius"] * a["w_slow"]  # steady u_trans speed [L/s] at 7.6 Hz
    ok = a["radius"] <= FIG4_6_SHARE * b["radius"] and b["fit_rms"] <= FIG4_6_FIT * b["radius"]
    return ItemResult(
        thesis=(
            "u_circle = R(w_slow t) u_trans (Eq. 4.10): w_slow = w/20 turns (nearly) in "
            "place, w_slow = w/200 traces a circle"
        ),
        geoswim=(
            f"w/20: centroid circle R = {a['radius']:.3f} L (v0/w_slow = "
            f"{a['predicted_radius']:.3f} L); w/200: R = {b['radius']:.3f} L (v0/w_slow = "
            f"{b['predicted_radius']:.3f} L, fit rms {b['fit_rms']:.1e} L); one slow "
            f"turn returns the centroid to within {a['net_displacement']:.3f} / "
            f"{b['net_displacement']:.3f} L of its start"
        ),
        verdict="reproduced" if ok else "differs",
        check=(
            f"'nearly in place' and 'a circle': the w/20 circle's radius at most "
            f"{FIG4_6_SHARE:g} of the w/200 one's ({a['radius'] / b['radius']:.3f}), and the "
            f"w/200 path a circle to {100 * FIG4_6_FIT:g} % of its radius (fit rms "
            f"{b['fit_rms'] / b['radius']:.1e})"
        ),
        difference=(
            "same qualitative result; the thesis gives no radii. 'Turn in place' is a "
            f"circle {a['radius'] / 2:.2f} body lengths in radius here"
        ),
        explanation=(
            "Following the slowly rotating constant component, the swimmer moves at "
            "its steady speed v0 along it, so it traces a circle of radius ~ "
            "v0 / w_slow: ten times smaller for w/20 (plus a lag, hence the larger "
            f"measured radius). The radii scale with v0 = {v0:.3f} L/s = "
            f"{v0 / 2:.3f} BL/s ({BL}) at {F_THESIS} Hz, x{v0 / 2 / V_THESIS:.1f} the "
            f"thesis's {V_THESIS} BL/s (as in fig4.4; see {DIAG})."
        ),
        data={"v0_L_per_s": v0, "w20": a, "w200": b},
    )


staged_item("fig4.6", compute=compute_fig4_6, figures=figures_fig4_6, verdict=verdict_fig4_6)


#: Tolerances (rtol, atol) of the single-input rows' convergence check; the tables themselves
#: are ``regenerate_tables``' default rtol 1e-8, atol 1e-10.
TOLERANCES = ((1e-8, 1e-10), (1e-10, 1e-12), (1e-12, 1e-14))
SINGLE = ("sin", "sin8")  # B = (0, sin wt), (0, 8 sin wt): one field direction only


def _single_input(ds, rtol: float, atol: float) -> np.ndarray:
    """Net displacement [L] in ``ds.duration`` from ``theta = 0`` of the single-input rows of
    a regenerated table, recomputed at ``rtol``/``atol`` (same chains and fields as
    ``regenerate_tables``: ``m_t = ratios / max``, the table's ``kappa``)."""
    f, kappa = ds.attrs["frequency"], ds.attrs["kappa"]
    rows = [r for r in SINGLE if r in ds["input"].values]
    cols = [tuple(float(v) for v in c.strip("()").split(",")) for c in ds["magnetization"].values]
    chains = [
        MagneticChain(m_t=tuple(np.asarray(c) / max(c)), kappa=kappa) for _ in rows for c in cols
    ]
    fields = [make_input(r, 1.0, f) for r in rows for _ in cols]
    te = np.arange(round(ds.attrs["duration"] * f) + 1) / f
    Y = simulate_magnetic_batch(chains, fields, te, rtol=rtol, atol=atol).states
    return np.hypot(*(Y[:, -1, :2] - Y[:, 0, :2]).T).reshape(len(rows), len(cols))


def _printed_rows(table: str) -> dict[str, list[float]]:
    """The printed rows (input -> values in column order) of Table ``table``."""
    rows: dict[str, list[float]] = PRINTED_TABLES[table]["rows"]  # type: ignore[assignment]
    return rows


def _printed(v: float) -> str:
    """A printed table value as the thesis prints it (shortest repr: 20.525, 0.104)."""
    return f"{v:g}"


def _tables_html(tabs, single) -> str:
    parts = []
    for name, ds in tabs.items():
        cols = list(ds["magnetization"].values)
        head = "".join(f"<th>{c}</th>" for c in cols)
        body = []
        for inp in ds["input"].values:
            cells = []
            for j, c in enumerate(cols):
                g = float(ds.displacement.sel(input=inp, magnetization=c))
                if inp in SINGLE:
                    k = list(single[name]["rows"]).index(inp)
                    g = single[name]["d"][-1][k, j]
                cells.append(
                    f"<td>{_printed(float(ds.printed.sel(input=inp, magnetization=c)))}"
                    f" / {g:.4g}</td>"
                )
            body.append(f"<tr><th>{inp}</th>{''.join(cells)}</tr>")
        parts.append(
            f"<h3>Table {name} (printed / geoswim, L in 100 s; (0, sin) and "
            f"(0, 8 sin) rows at rtol {TOLERANCES[-1][0]:g})</h3><table border=1>"
            f"<tr><th>input</th>{head}</tr>{''.join(body)}</table>"
        )
    return "\n".join(parts)


TABLE_VARS = ("displacement", "dx", "dy", "per_cycle", "printed")


def _key(name: str) -> str:
    """Variable suffix of Table ``name`` (``4.2`` -> ``T4_2``)."""
    return "T" + name.replace(".", "_")


def compute_tables4_2_5(quick: bool) -> xr.Dataset:
    """Tables 4.2-4.5 regenerated (net displacement [L] in 100 s at 7.6 Hz from theta = 0,
    beside the printed values), and their single-input rows recomputed at three tolerances;
    each table's variables carry its suffix (``displacement_T4_2``)."""
    names = ("4.2", "4.3") if quick else ("4.2", "4.3", "4.4", "4.5")
    tabs = regenerate_tables(frequency=F_THESIS, tables=names)
    parts = []
    for n, ds in tabs.items():
        k = _key(n)
        rows = [r for r in SINGLE if r in ds["input"].values]
        d = np.stack([_single_input(ds, rt, at) for rt, at in TOLERANCES])
        t = ds[list(TABLE_VARS)].rename(
            {v: f"{v}_{k}" for v in TABLE_VARS}
            | {"input": f"input_{k}", "magnetization": f"magnetization_{k}"}
        )
        t[f"single_{k}"] = (
            ("rtol", f"single_input_{k}", f"magnetization_{k}"),
            d,
            {"units": "L", "long_name": "single-input rows at rtol"},
        )
        t = t.assign_coords({f"single_input_{k}": rows})
        t.attrs = {f"{k}_{a}": int(v) if isinstance(v, bool) else v for a, v in ds.attrs.items()}
        parts.append(t)
    out = xr.merge(parts, combine_attrs="no_conflicts")
    out = out.assign_coords(
        rtol=("rtol", [rt for rt, _ in TOLERANCES]), atol=("rtol", [at for _, at in TOLERANCES])
    )
    out.attrs["tables"] = list(names)
    out.attrs["quick"] = int(quick)
    return out


def _split_tables(ds: xr.Dataset) -> tuple[dict[str, xr.Dataset], dict[str, dict]]:
    """The regenerated tables (dims ``input``, ``magnetization``, their own attrs) and the
    single-input rows (``rows``, ``d`` per tolerance) of the Dataset of
    :func:`compute_tables4_2_5`."""
    tabs, single = {}, {}
    for n in [str(v) for v in np.atleast_1d(ds.attrs["tables"])]:
        k = _key(n)
        t = ds[[f"{v}_{k}" for v in TABLE_VARS]].rename(
            {f"{v}_{k}": v for v in TABLE_VARS}
            | {f"input_{k}": "input", f"magnetization_{k}": "magnetization"}
        )
        t = t.drop_vars([c for c in t.coords if c not in ("input", "magnetization")])
        t.attrs = {a[len(k) + 1 :]: v for a, v in ds.attrs.items() if a.startswith(f"{k}_")}
        tabs[n] = t
        d = ds[f"single_{k}"].values
        single[n] = {
            "rows": [str(r) for r in ds[f"single_input_{k}"].values],
            "d": [d[j] for j in range(d.shape[0])],
        }
    return tabs, single


def tables_tables4_2_5(ds: xr.Dataset) -> dict[str, str]:
    """Printed against regenerated values, one table per thesis table."""
    tabs, single = _split_tables(ds)
    html = _tables_html(tabs, single)
    return {"tables4_2-4_5.html": f"<!doctype html><meta charset='utf-8'>{html}"}


def verdict_tables4_2_5(ds: xr.Dataset) -> ItemResult:
    """Table 4.2's u_trans (1, 2) entry against 18.12, the zero rows and the single-input
    rows."""
    tabs, single = _split_tables(ds)
    names = tuple(tabs)
    quick = bool(ds.attrs["quick"])

    def value(n, inp, c):
        ds = tabs[n]
        if inp in SINGLE:
            j = list(ds["magnetization"].values).index(c)
            return single[n]["d"][-1][single[n]["rows"].index(inp), j]
        return float(ds.displacement.sel(input=inp, magnetization=c))

    text = "; ".join(
        f"T{n} "
        + ", ".join(
            f"{inp} " + "/".join(f"{value(n, inp, c):.3g}" for c in ds["magnetization"].values)
            for inp in ds["input"].values
        )
        for n, ds in tabs.items()
    )
    # spring-free single-input entries: 0 by the driftless argument; the rest: tolerance change
    free = [(n, np.stack(single[n]["d"])) for n in names if not tabs[n].attrs["spring"]]
    free_max = np.max([d.max(axis=(1, 2)) for _, d in free], axis=0)
    spring = np.concatenate(
        [
            np.stack(single[n]["d"]).reshape(len(TOLERANCES), -1)
            for n in names
            if tabs[n].attrs["spring"]
        ],
        axis=1,
    )
    big = spring[-1] > 1e-3
    spring_rel = float(np.max(np.abs(spring[0, big] / spring[-1, big] - 1)))
    spring_small = spring[:, ~big].max(axis=1)
    tol_txt = ", ".join(f"{v:.2g}" for v in free_max)
    rt_txt = "/".join(f"{rt:g}" for rt, _ in TOLERANCES)
    t2 = tabs["4.2"]
    g12 = float(t2.displacement.sel(input="trans", magnetization="(1, 2)"))
    three = ""
    if "4.4" in tabs:
        t4 = tabs["4.4"]
        r3 = [
            float(t4.displacement.sel(input="trans", magnetization=c)) / p
            for c, p in zip(t4["magnetization"].values, _printed_rows("4.4")["trans"], strict=True)
        ]
        three = (
            f"; three-link Table 4.4 u_trans: geoswim/printed x{r3[0]:.2f} (1,4.54,0), "
            f"x{r3[2]:.2f} (1,4.54,4.54), i.e. geoswim is *slower* there while it is "
            f"x{g12 / T422:.2f} faster for the two-link (1,2): no single drag or time "
            "factor explains both. Consistent with unnormalised thesis magnetisations "
            "(Sec. 4.4.1 sets m_t^1 = 1: (1, 4.54, 4.54) is 4.54x geoswim's (0.22, 1, 1) "
            "torque, against 2x for the two-link (1, 2)) combined with the unresolved "
            f"drag difference, as {DIAG} suggests (not tested as a model change)"
        )
        cyc = round(100 * F_THESIS)
        sin8 = single["4.4"]["d"]
        k8 = single["4.4"]["rows"].index("sin8")
        per = float(t4.per_cycle.sel(input="sin8", magnetization="(1, 4.54, 4.54)"))
        three += (
            f". Table 4.4 (0, 8 sin) (1,4.54,4.54): {sin8[0][k8, 2]:.3g} L at rtol 1e-8 "
            f"(the regenerated table's tolerance; 'steady' per-cycle {per:.1e} L, "
            f"{sin8[0][k8, 2] / cyc:.1e} L on average over the {cyc} cycles), "
            f"{sin8[1][k8, 2]:.2g} at 1e-10, {sin8[2][k8, 2]:.2g} at 1e-12: integration "
            "error converging to the exact 0 (no transient: the angles return to 0 at "
            "every cycle end)"
        )
    skipped = "" if not quick else " (--quick: Tables 4.4-4.5, the three-link ones, skipped)"
    verdict, check = compare(
        "Table 4.2 u_trans (1, 2), the two-link swimmer's translation", g12, T422, V_RTOL, "L"
    )
    return ItemResult(
        verdict=verdict,
        check=check,
        thesis="; ".join(
            f"T{n} "
            + ", ".join(
                f"{r} " + "/".join(_printed(v) for v in vals)
                for r, vals in _printed_rows(n).items()
            )
            for n in names
        )
        + " (columns as in the headers, rows in input order)",
        geoswim=(
            text + " [L in 100 s at 7.6 Hz from theta = 0; (0, sin) and (0, 8 sin) rows at "
            f"rtol {TOLERANCES[-1][0]:g}, atol {TOLERANCES[-1][1]:g}, the others at rtol "
            "1e-8]" + skipped
        ),
        difference=(
            f"Table 4.2 u_trans (1,2): {g12:.2f} vs {T422} (geoswim x{g12 / T422:.2f}); "
            "zero rows agree; every spring-free (0, sin) and (0, 8 sin) entry is 0 here "
            f"up to integration error (largest {tol_txt} L at rtol {rt_txt}) where the "
            "thesis prints 0.013, 0.104 (Table 4.2) and 0.133/0.03/0.02, "
            "3.48/2.4/1.56 (Table 4.4)" + three
        ),
        explanation=(
            "Reading of the garbled tables (docs/magnetic.md): columns in header order "
            "(Table 4.2's displaced '(0,1)' belongs to the header); Tables 4.3-4.5's data rows "
            "are shifted up one line and are shifted back (u_trans, (1,0), (0, sin), "
            "(0, 8 sin)); ratios (1, r) realised as m_t = ratios / max; quantity read as net "
            "displacement in L over 100 s at 7.6 Hz from theta = 0 (18.12 ~ 0.092 BL/s x 100 "
            "s x 2 L, BL = 2L for the two-link chain). Without springs, (0, sin) and "
            "(0, 8 sin) are driftless single-input systems, q(t) = exp(W(t) g_2) q_0 with "
            "W = int B_y periodic, so the net motion "
            "over whole cycles is exactly 0 for two and three links alike: the printed "
            "non-zero entries of Tables 4.2 and 4.4 in these rows cannot be net displacements "
            "(perhaps peak excursions). With springs these rows do move; their entries with "
            f"more than 1e-3 L change by at most {spring_rel:.1e} (relative) from rtol 1e-8 "
            f"to 1e-12, and the others stay below {spring_small[0]:.1g} / "
            f"{spring_small[-1]:.1g} L at those tolerances. (1,1) u_trans is a pure transient "
            "(zero steady speed). The (1,2) factor is the drag/time-scale discrepancy of "
            f"Fig. 4.2; no discrete hypothesis reproduces 18.12 (see {DIAG}). (0, 8 sin) "
            "entries depend on which side the links swing to (the thesis's remark)."
        ),
        data={
            n: {
                "displacement": ds.displacement.values.tolist(),
                "printed": ds.printed.values.tolist(),
                "inputs": list(ds["input"].values),
                "magnetizations": list(ds["magnetization"].values),
                "single_input_rows": single[n]["rows"],
                "single_input_by_rtol": {
                    f"{rt:g}": d.tolist()
                    for (rt, _), d in zip(TOLERANCES, single[n]["d"], strict=True)
                },
            }
            for n, ds in tabs.items()
        },
    )


staged_item(
    "tables4.2-4.5",
    compute=compute_tables4_2_5,
    figures=None,
    tables=tables_tables4_2_5,
    verdict=verdict_tables4_2_5,
)


def _simulated_turning_time(ch: MagneticChain, theta_star: float, t_max: float) -> float:
    """Time for a single link from theta = 0 in B = (0, B) to reach ``theta_star`` (dense
    sampling of the integrated motion, linear interpolation)."""
    t = np.linspace(0, t_max, 4001)
    th = simulate_magnetic(ch, (0.0, ch.field_scale), t, rtol=1e-10, atol=1e-12).angles[:, 0]
    k = int(np.searchsorted(th, theta_star))
    return float(t[k - 1] + (theta_star - th[k - 1]) * (t[k] - t[k - 1]) / (th[k] - th[k - 1]))


#: Eq. 4.26's T_turn ~ 1/M: the log-log slope within this of -1, and the simulation within
#: this (relative) of the closed form.
FIG4_13_SLOPE, FIG4_13_RTOL = 0.01, 1e-4
TURN_TARGET = math.pi / 2 - 0.05


def compute_fig4_13(quick: bool) -> xr.Dataset:
    """Time for a single link to turn from 0 to ``pi/2 - 0.05`` against magnetisation: the
    closed form (Eq. 4.26 inverted), Eq. 4.26 as printed and the simulation."""
    h = np.linspace(0.25, 4.0, 6 if quick else 16)
    chains = [MagneticChain(m_t=(1.0,), magnetization=v) for v in h]
    closed = np.array([turning_time(c, TURN_TARGET) for c in chains])
    # Eq. 4.26 as printed, theta = 2 atan(tanh(3 t / T_m)), inverted at theta*
    eq426 = np.array([c.T_m / 3 * math.atanh(math.tan(TURN_TARGET / 2)) for c in chains])
    sim = np.array(
        [
            _simulated_turning_time(c, TURN_TARGET, 3 * tc)
            for c, tc in zip(chains, closed, strict=True)
        ]
    )
    return xr.Dataset(
        {
            "closed_form": (("magnetization",), closed, {"units": "s"}),
            "eq4_26": (("magnetization",), eq426, {"units": "s"}),
            "simulated": (("magnetization",), sim, {"units": "s"}),
        },
        coords={"magnetization": ("magnetization", h, {"units": "A/m"})},
        attrs={"target_rad": TURN_TARGET, "volume_m3": 1.0, "field_T": 1.0},
    )


def figures_fig4_13(ds: xr.Dataset) -> dict[str, PlotResult]:
    """Closed form and simulation against magnetisation."""
    import matplotlib.pyplot as plt

    h = ds.magnetization.values
    fig, ax = plt.subplots(figsize=(5.5, 4))
    ax.plot(h, ds.closed_form.values, "-", label="closed form (Eq. 4.26)")
    ax.plot(h, ds.simulated.values, "o", ms=4, label="simulation")
    ax.set_xlabel("magnetisation h [A/m] (V = 1 m^3, B = 1 T)")
    ax.set_ylabel("time to turn 0 -> pi/2 - 0.05 [s]")
    ax.set_title("single link; experimental curve not available")
    ax.legend(fontsize="small")
    fig.tight_layout()
    return {"fig4_13.png": PlotResult(fig, (ax,))}


def verdict_fig4_13(ds: xr.Dataset) -> ItemResult:
    """The 1/M law and the simulation against the closed form (the experiment is missing)."""
    h, closed, sim = ds.magnetization.values, ds.closed_form.values, ds.simulated.values
    slope = float(np.polyfit(np.log(h), np.log(sim), 1)[0])
    rel = float(np.max(np.abs(sim - closed) / closed))
    ok = abs(slope + 1) <= FIG4_13_SLOPE and rel <= FIG4_13_RTOL
    return ItemResult(
        thesis=(
            "T_turn ~ 1/M from theta = 2 atan(tanh(3 t / T_m)) (Eq. 4.26); simulation "
            "(blue) and experiment (red) agree"
        ),
        geoswim=(
            f"simulated T_turn matches the closed form within {rel:.1e} (relative) over "
            f"h = {h[0]:g}-{h[-1]:g} A/m; log-log slope {slope:.4f}; e.g. h = 1: "
            f"{closed[np.argmin(abs(h - 1))]:.4f} s to reach pi/2 - 0.05"
        ),
        verdict="reproduced" if ok else "differs",
        check=(
            f"T_turn ~ 1/M: the log-log slope within {FIG4_13_SLOPE:g} of -1 ({slope:.4f}) and "
            f"the simulation within {FIG4_13_RTOL:g} of Eq. 4.26 ({rel:.1e}); the experimental "
            "curve is not available and is not checked"
        ),
        difference=(
            "closed form and simulation agree; the experimental red curve is not "
            "available to geoswim, so only the simulated side is reproduced"
        ),
        explanation=(
            "theta reaches pi/2 only as t -> infinity, so the turning time is taken "
            "to theta* = pi/2 - 0.05: T = (2/k) atanh(tan(theta*/2)) with k = "
            "12 V h m_t B / (c_n L^3) = 6/T_m, which is Eq. 4.26 inverted (T_m with "
            "xi = c_t, docs/magnetic.md) and exactly proportional to 1/h (slope -1). "
            "Eq. 4.25's printed x-entry of g_1 is corrected (-3 sin^2), which does "
            "not affect theta."
        ),
        data={
            "h": h.tolist(),
            "closed_form_s": closed.tolist(),
            "eq4_26_s": ds.eq4_26.values.tolist(),
            "simulated_s": sim.tolist(),
            "loglog_slope": slope,
            "max_rel_diff": rel,
        },
    )


staged_item("fig4.13", compute=compute_fig4_13, figures=figures_fig4_13, verdict=verdict_fig4_13)
