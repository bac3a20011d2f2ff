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
from pathlib import Path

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
from geoswim.report.core import ItemResult, item
from geoswim.report.stages import compare, staged_item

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


@item("fig4.2")
def fig4_2(out: Path, quick: bool) -> ItemResult:
    import matplotlib.pyplot as plt

    if quick:
        fr = np.concatenate([np.arange(1.0, 12.0, 1.0), [15, 20, 30, 50, 75, 100]])
        cycles = 30
    else:
        fr = np.concatenate([np.arange(0.5, 20.0, 0.25), np.arange(20.0, 100.1, 5.0)])
        cycles = 80
    runs = {
        "geoswim: xi read as c_t (c_n = 0.2, T_m = 0.1 s)": _chain(),
        "xi read as c_n (c_t = 0.05)": _xi_is_cn_chain(),
    }
    short = ("geoswim", "xi_is_cn")
    sweeps = {k: frequency_sweep(ch, fr, cycles=cycles) for k, ch in runs.items()}
    fig, ax = plt.subplots(figsize=(6.5, 4))
    cols = ["frequency_hz"]
    table = [fr]
    for (k, ds), c, sk in zip(sweeps.items(), ("C0", "C1"), short, strict=True):
        d100 = 100 * ds["average_speed"].values  # steady displacement in T_max = 100 s [L]
        ax.plot(fr, d100, "-o", ms=2.5, color=c, label=k)
        ax.axvline(ds.attrs["peak_frequency"], color=c, lw=0.8, ls="--")
        cols.append(f"disp_100s_L_{sk}")
        table.append(d100)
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
    fig.savefig(out / "fig4_2.png", dpi=110)
    plt.close(fig)
    np.savetxt(
        out / "fig4_2.csv",
        np.column_stack(table),
        delimiter=",",
        header=",".join(cols),
        comments="",
    )
    g, a = sweeps.values()
    pg, sg = g.attrs["peak_frequency"], g.attrs["peak_speed"]
    pa, sa = a.attrs["peak_frequency"], a.attrs["peak_speed"]
    tr_peak = _transient_share(_chain(), pg)
    tr_76 = _transient_share(_chain(), F_THESIS)
    per_v, per_t = V_THESIS * 2 / F_THESIS, T422 / round(100 * F_THESIS)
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
        files=["fig4_2.png", "fig4_2.csv"],
        data={
            "peak_frequency_hz": pg,
            "peak_speed_L_per_s": sg,
            "peak_speed_BL_per_s": sg / 2,
            "xi_is_cn": {"peak_frequency_hz": pa, "peak_speed_BL_per_s": sa / 2},
            "cycles": cycles,
            "n_frequencies": int(fr.size),
            "transient_share_at_peak": tr_peak,
            "transient_share_at_7.6Hz": tr_76,
            "thesis_per_cycle_L": {"from_0.092_BL_per_s": per_v, "from_table_4.2": per_t},
        },
    )


@item("fig4.3")
def fig4_3(out: Path, quick: bool) -> ItemResult:
    import matplotlib.pyplot as plt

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
    # one period of the cycle itself
    tc = np.linspace(0, 1 / F_THESIS, 201)
    C = simulate_magnetic(ch, field, tc, q0=lc.fixed_point).angles
    fig, ax = plt.subplots(figsize=(5, 5))
    for p in Y[:, :, 2:]:
        shift = 2 * np.pi * np.round((p[-1] - lc.fixed_point) / (2 * np.pi))
        ax.plot(*(p - shift).T, lw=0.6)  # same cycle modulo 2 pi per angle
    ax.plot(*C.T, "k", lw=2, label="limit cycle")
    ax.plot(*lc.fixed_point, "k*", ms=10, label="fixed point of the period map")
    ax.set_xlabel(r"$\theta_1$ [rad]")
    ax.set_ylabel(r"$\theta_2$ [rad]")
    ax.set_title(f"u_trans at {F_THESIS} Hz: {n_paths} of {bs.sizes['sample']} random starts shown")
    ax.legend(fontsize="small")
    fig.tight_layout()
    fig.savefig(out / "fig4_3.png", dpi=110)
    plt.close(fig)
    np.savetxt(
        out / "fig4_3.csv",
        np.column_stack([tc, C]),
        delimiter=",",
        header="t_s,theta1_rad,theta2_rad",
        comments="",
    )
    mods = np.abs(lc.multipliers)
    frac = bs.attrs["fraction_converged"]
    return ItemResult(
        thesis=(
            "all random initial orientations converge to the same limit cycle in "
            "(theta_1, theta_2): a large basin, even from links off by pi"
        ),
        geoswim=(
            f"{100 * frac:.1f} % of {bs.sizes['sample']} seeded uniform starts in "
            f"[-pi, pi]^2 reach the cycle (mod 2 pi) within {bs.attrs['cycles']} periods; "
            f"Floquet multipliers |mu| = {mods[0]:.3g}, {mods[1]:.3g}; fixed point "
            f"theta = ({lc.fixed_point[0]:.3f}, {lc.fixed_point[1]:.3f}) rad; "
            f"{lc.displacement_per_cycle[0]:.4f} L per cycle along x"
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
        files=["fig4_3.png", "fig4_3.csv"],
        data={
            "multipliers_modulus": mods.tolist(),
            "fixed_point": lc.fixed_point.tolist(),
            "fraction_converged": frac,
            "residual": lc.residual,
        },
    )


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


@item("fig4.5")
def fig4_5(out: Path, quick: bool) -> ItemResult:
    import matplotlib.pyplot as plt

    ch = _chain()
    w, h = (2.0, 1.0) if quick else (4.0, 2.0)
    res = swim_rectangle(ch, w, h, frequency=F_THESIS, samples_per_cycle=4 if quick else 10)
    tr = res.trajectory
    c = centre(ch, tr.states) - centre(ch, tr.states[0])
    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    axes[0].plot(*c.T, lw=0.8, label="chain centroid")
    axes[0].plot(*res.reference.T, "r--", lw=1, label="reference (Eq. 4.9)")
    axes[0].set_aspect("equal", adjustable="datalim")
    axes[0].set_xlabel("x / L")
    axes[0].set_ylabel("y / L")
    axes[0].legend(fontsize="small")
    edges = [0.0, *res.errors["switching_times"]]
    for k in range(4):
        m = (tr.times >= edges[k]) & (tr.times < edges[k + 1])
        th = np.angle(np.exp(1j * tr.angles[m]))
        axes[1].plot(*th.T, ".", ms=1.5, label=f"side {k + 1}: R_{k}pi/2 u_trans")
    axes[1].set_xlabel(r"$\theta_1$ (wrapped) [rad]")
    axes[1].set_ylabel(r"$\theta_2$ (wrapped) [rad]")
    axes[1].legend(fontsize="small", markerscale=5)
    fig.tight_layout()
    fig.savefig(out / "fig4_5.png", dpi=110)
    plt.close(fig)
    np.savetxt(
        out / "fig4_5.csv",
        np.column_stack([tr.times, c, tr.angles]),
        delimiter=",",
        header="t_s,cx_L,cy_L,theta1_rad,theta2_rad",
        comments="",
    )
    e = res.errors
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
        difference="same behaviour; the thesis gives no error numbers",
        explanation=(
            "Switching times are side / measured steady speed; the heading turn is "
            "angle(d) - angle(v0) by rotation equivariance. The errors are the "
            "re-orientation transients after each switch (the links swing by pi/2 "
            "to the new constant component), as the thesis notes. Each side's "
            "(theta_1, theta_2) cycle is the first one rotated by k pi/2."
        ),
        files=["fig4_5.png", "fig4_5.csv"],
        data={"errors": e, "width_L": w, "height_L": h},
    )


@item("fig4.6")
def fig4_6(out: Path, quick: bool) -> ItemResult:
    import matplotlib.pyplot as plt

    ch = _chain()
    res = {r: swim_circle(ch, ratio=r, frequency=F_THESIS) for r in (20.0, 200.0)}
    fig, axes = plt.subplots(1, 2, figsize=(10, 4.5))
    rows = []
    for ax, (r, c) in zip(axes, res.items(), strict=True):
        # swim_circle() samples once per field cycle; redraw the same run with 40 samples a cycle
        T = c["trajectory"].times[-1]
        t = np.linspace(0, T, 40 * round(T * F_THESIS) + 1)
        tr = simulate_magnetic(ch, u_circle(1.0, F_THESIS, c["w_slow"]), t)
        p = centre(ch, tr.states)
        ax.plot(*(tr.head / ch.L).T, lw=0.5, label="head")
        ax.plot(*p.T, lw=1.0, label="centroid")
        phi = np.linspace(0, 2 * np.pi, 200)
        ax.plot(
            c["centre"][0] + c["radius"] * np.cos(phi),
            c["centre"][1] + c["radius"] * np.sin(phi),
            "k:",
            lw=1.2,
            label="circle fitted to the\ncentroid once per cycle",
        )
        ax.set_aspect("equal", adjustable="datalim")
        ax.set_title(f"w_slow = w/{r:g}: R = {c['radius']:.3f} L")
        ax.set_xlabel("x / L")
        ax.set_ylabel("y / L")
        ax.legend(fontsize="small")
        rows.append(
            [
                r,
                c["w_slow"],
                c["radius"],
                c["predicted_radius"],
                c["fit_rms"],
                c["net_displacement"],
            ]
        )
    fig.tight_layout()
    fig.savefig(out / "fig4_6.png", dpi=110)
    plt.close(fig)
    np.savetxt(
        out / "fig4_6.csv",
        np.array(rows),
        delimiter=",",
        comments="",
        header="ratio,w_slow_rad_s,radius_L,predicted_radius_L,fit_rms_L,net_displacement_L",
    )
    a, b = res[20.0], res[200.0]
    v0 = a["predicted_radius"] * a["w_slow"]  # steady u_trans speed [L/s] at 7.6 Hz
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
        files=["fig4_6.png", "fig4_6.csv"],
        data={
            "v0_L_per_s": v0,
            "w20": {k: v for k, v in a.items() if k != "trajectory"},
            "w200": {k: v for k, v in b.items() if k != "trajectory"},
        },
    )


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


@item("tables4.2-4.5")
def tables4_2_5(out: Path, quick: bool) -> ItemResult:
    names = ("4.2", "4.3") if quick else ("4.2", "4.3", "4.4", "4.5")
    tabs = regenerate_tables(frequency=F_THESIS, tables=names)
    single = {
        n: {
            "rows": [r for r in SINGLE if r in ds["input"].values],
            "d": [_single_input(ds, rt, at) for rt, at in TOLERANCES],
        }
        for n, ds in tabs.items()
    }
    tol_cols = ",".join(f"single_input_L_rtol{rt:g}" for rt, _ in TOLERANCES)
    rows = [
        "table,input,magnetization,printed,geoswim_displacement_L,dx_L,dy_L,"
        f"steady_per_cycle_L,{tol_cols}"
    ]
    for name, ds in tabs.items():
        for inp in ds["input"].values:
            for j, c in enumerate(ds["magnetization"].values):
                s = ds.sel(input=inp, magnetization=c)
                if inp in SINGLE:
                    k = single[name]["rows"].index(inp)
                    extra = ",".join(f"{d[k, j]:.6g}" for d in single[name]["d"])
                else:
                    extra = "," * (len(TOLERANCES) - 1)
                rows.append(
                    f'{name},{inp},"{c}",{_printed(float(s.printed))},'
                    f"{float(s.displacement):.6g},{float(s.dx):.6g},{float(s.dy):.6g},"
                    f"{float(s.per_cycle):.6g},{extra}"
                )
    (out / "tables4_2-4_5.csv").write_text("\n".join(rows) + "\n")
    html = _tables_html(tabs, single)
    (out / "tables4_2-4_5.html").write_text(f"<!doctype html><meta charset='utf-8'>{html}")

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
            for c, p in zip(
                t4["magnetization"].values, PRINTED_TABLES["4.4"]["rows"]["trans"], strict=True
            )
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
    return ItemResult(
        thesis="; ".join(
            f"T{n} "
            + ", ".join(
                f"{r} " + "/".join(_printed(v) for v in vals)
                for r, vals in PRINTED_TABLES[n]["rows"].items()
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
        files=["tables4_2-4_5.csv", "tables4_2-4_5.html"],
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


def _simulated_turning_time(ch: MagneticChain, theta_star: float, t_max: float) -> float:
    """Time for a single link from theta = 0 in B = (0, B) to reach ``theta_star`` (dense
    sampling of the integrated motion, linear interpolation)."""
    t = np.linspace(0, t_max, 4001)
    th = simulate_magnetic(ch, (0.0, ch.field_scale), t, rtol=1e-10, atol=1e-12).angles[:, 0]
    k = int(np.searchsorted(th, theta_star))
    return float(t[k - 1] + (theta_star - th[k - 1]) * (t[k] - t[k - 1]) / (th[k] - th[k - 1]))


@item("fig4.13")
def fig4_13(out: Path, quick: bool) -> ItemResult:
    import matplotlib.pyplot as plt

    target = math.pi / 2 - 0.05
    h = np.linspace(0.25, 4.0, 6 if quick else 16)
    chains = [MagneticChain(m_t=(1.0,), magnetization=v) for v in h]
    closed = np.array([turning_time(c, target) for c in chains])
    # Eq. 4.26 as printed, theta = 2 atan(tanh(3 t / T_m)), inverted at theta*
    eq426 = np.array([c.T_m / 3 * math.atanh(math.tan(target / 2)) for c in chains])
    sim = np.array(
        [_simulated_turning_time(c, target, 3 * tc) for c, tc in zip(chains, closed, strict=True)]
    )
    slope = float(np.polyfit(np.log(h), np.log(sim), 1)[0])
    fig, ax = plt.subplots(figsize=(5.5, 4))
    ax.plot(h, closed, "-", label="closed form (Eq. 4.26)")
    ax.plot(h, sim, "o", ms=4, label="simulation")
    ax.set_xlabel("magnetisation h [A/m] (V = 1 m^3, B = 1 T)")
    ax.set_ylabel("time to turn 0 -> pi/2 - 0.05 [s]")
    ax.set_title("single link; experimental curve not available")
    ax.legend(fontsize="small")
    fig.tight_layout()
    fig.savefig(out / "fig4_13.png", dpi=110)
    plt.close(fig)
    np.savetxt(
        out / "fig4_13.csv",
        np.column_stack([h, closed, eq426, sim]),
        delimiter=",",
        header="h_A_per_m,T_closed_form_s,T_eq4_26_s,T_simulated_s",
        comments="",
    )
    rel = float(np.max(np.abs(sim - closed) / closed))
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
        files=["fig4_13.png", "fig4_13.csv"],
        data={
            "h": h.tolist(),
            "closed_form_s": closed.tolist(),
            "eq4_26_s": eq426.tolist(),
            "simulated_s": sim.tolist(),
            "loglog_slope": slope,
            "max_rel_diff": rel,
        },
    )
