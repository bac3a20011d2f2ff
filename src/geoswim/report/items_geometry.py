"""Report items of the geometric analysis: Figs. 3.2, 3.3 and 3.4, each in three parts
(:mod:`geoswim.report.stages`)."""

from __future__ import annotations

import numpy as np
import xarray as xr

from geoswim.core.plotting import PlotResult
from geoswim.gaits import get_gait
from geoswim.kinematic.bodies import swimmer3d
from geoswim.kinematic.geometry import body_velocity_integrals, curvature_grid, sigma_min_grid
from geoswim.kinematic.geometry.controllability import ControllabilityResult
from geoswim.report.core import ItemResult
from geoswim.report.stages import staged_item


def compute_fig3_2(quick: bool) -> xr.Dataset:
    """``sigma_min`` of ``C = [g1..g6]`` (Eq. 3.14, raw-odometry form) and of the alternative
    choices over the ``n`` x ``n`` shape grid on ``D``, with ``det C``."""
    n = 113 if quick else 241
    ds = sigma_min_grid(swimmer3d(), n).dataset.drop_vars("fields")
    return ds.assign_attrs(grid_points=n)


def _controllability(ds: xr.Dataset) -> ControllabilityResult:
    return ControllabilityResult(ds)


def figures_fig3_2(ds: xr.Dataset) -> dict[str, PlotResult]:
    """The ``sigma_min`` map with the grid edges where ``det C`` changes sign (red)."""
    from geoswim.kinematic.geometry.plot import plot_sigma_min

    z = _controllability(ds).zero_set()
    return {"fig3_2.png": plot_sigma_min(ds, zero_points=z["points"])}


def verdict_fig3_2(ds: xr.Dataset) -> ItemResult:
    """The thesis's sigma_min > 0 on D against the sign changes of det C on the grid."""
    res = _controllability(ds)
    s, z = res.summary(), res.zero_set()
    n = int(ds.attrs["grid_points"])
    alt = {str(c): float(ds.sigma_min_choice.sel(choice=c).min()) for c in ds.choice.values}
    return ItemResult(
        thesis="sigma_min(C(alpha)) > 0 for all alpha in D = (0, 2pi) x (-pi, pi), C = [g1..g6] "
        "of Eq. 3.14 in the raw-odometry form",
        geoswim=(
            f"{n} x {n} grid: min sigma_min = {s['sigma_min']:.2e} at "
            f"{np.round(s['argmin'], 3).tolist()}, median {s['median']:.3g}; det C changes "
            f"sign across {z['sign_change_edges']} grid edges ({100 * z['edge_fraction']:.1f}"
            f"%), so C is singular on curves (red). Adding [g1,g4], [g2,g5] (6 x 8): min "
            f"sixth singular value {alt['all depth<=3']:.2e}."
        ),
        verdict="reproduced" if z["sign_change_edges"] == 0 else "differs",
        check=(
            "the claim holds on the grid if det C keeps one sign (no grid edge across which it "
            f"changes sign): {z['sign_change_edges']} edges change sign"
        ),
        difference="the claim fails: sigma_min vanishes on curves crossing D (det C takes both "
        "signs); the thesis's coarse plot cannot show a zero set of measure zero",
        explanation="a square 6 x 6 matrix field over a 2D domain is generically singular on "
        "curves where det changes sign; Chow's condition only needs the whole "
        "bracket algebra to span, which g1..g6 plus [g1,g4], [g2,g5] do on the grid. "
        f"All numbers are for this {n} x {n} grid: the grid minimum of sigma_min "
        "and its location only say how close some node falls to a zero curve, and "
        "the edge count grows with n, so other grids give other values "
        "(docs/geometry.md quotes a 257 x 257 grid)",
        data={**s, "min_by_choice": alt, "small_fraction": z["small_fraction"]},
    )


staged_item("fig3.2", compute=compute_fig3_2, figures=figures_fig3_2, verdict=verdict_fig3_2)


def compute_fig3_3(quick: bool) -> xr.Dataset:
    """curl A, the bracket [A1, A2] and the Lie-form curvature DA = curl A - [A1, A2]
    (Eq. 3.18) of the 3D swimmer per component over an ``n`` x ``n`` grid on ``D``."""
    return curvature_grid(swimmer3d(), 31 if quick else 101, form="lie")


def figures_fig3_3(ds: xr.Dataset) -> dict[str, PlotResult]:
    """Heat maps of curl A (as the thesis) and of the Lie-form curvature."""
    from geoswim.kinematic.geometry.plot import plot_curvature

    return {f"fig3_3_{var}.png": plot_curvature(ds, var=var) for var in ("curl_A", "curvature")}


def _bracket_over_curl(ds: xr.Dataset) -> xr.DataArray:
    """max|[A1, A2]| / max|curl A| over D per component."""
    dims = ("alpha1", "alpha2")
    return abs(ds["bracket"]).max(dims) / abs(ds["curl_A"]).max(dims)


def verdict_fig3_3(ds: xr.Dataset) -> ItemResult:
    """The maps drawn beside the thesis's, and the size of the bracket term."""
    ratio = _bracket_over_curl(ds)
    comps = ds.component.values.tolist()
    small = ratio < 0.1
    big = ratio.values[~small.values]
    rest = ", ".join(f"{c} ({float(ratio.sel(component=c)):.2f})" for c in np.array(comps)[small])
    n = ds.sizes["alpha1"]
    return ItemResult(
        thesis="curl A per component (x, y, z, theta_x, theta_y, theta_z) over D (Eq. 3.18)",
        geoswim=f"curl A (as the thesis) and the Lie form DA = curl A - [A1, A2] on {n}^2 points",
        verdict="unchecked",
        check=(
            "the thesis's Fig. 3.3 is a set of colour maps without printed values or colour "
            "scale, so geoswim's maps can be set beside it but not compared number by number"
        ),
        difference="max|[A1,A2]| / max|curl A| per component: "
        + ", ".join(
            f"{c}: {float(v):.2f}" for c, v in zip(ds.component.values, ratio.values, strict=True)
        ),
        explanation="curl A predicts raw odometry only; the net motion g(T) needs the Lie "
        "bracket term, whose maximum over D is "
        f"{big.min():.2f}-{big.max():.2f} of curl A's for every row except {rest}",
        data={"bracket_over_curl": dict(zip(comps, ratio.values.tolist(), strict=True))},
    )


staged_item("fig3.3", compute=compute_fig3_3, figures=figures_fig3_3, verdict=verdict_fig3_3)

#: Fig. 3.4's claim holds if curl A's prediction misses the simulated net motion of the
#: full-size gait by more than this share of that motion (max component).
FIG3_4_MISS = 0.1


def compute_fig3_4(quick: bool) -> xr.Dataset:
    """The body-velocity integrals (curl A and Lie form) of the translation gait (Eq.
    3.19-3.20) scaled in radius, beside the simulated net motion per cycle, and the
    curvature maps they integrate."""
    chain = swimmer3d()
    gait = get_gait("translation")
    ds = curvature_grid(chain, 31 if quick else 101, form="lie")
    scales = (0.25, 1.0) if quick else (0.125, 0.25, 0.5, 0.75, 1.0)
    kinds: dict[str, list[np.ndarray]] = {"curl": [], "lie": [], "simulated": []}
    for f in scales:
        r = body_velocity_integrals(
            chain, gait.scaled(f), n_t=128 if quick else None, steps_per_cycle=100 if quick else 400
        )
        for k, v in zip(kinds, (r.bvi_curl, r.bvi_lie, r.simulated), strict=True):
            v_arr: np.ndarray = np.asarray(v)
            kinds[k].append(v_arr)
    motion = np.stack([np.stack(v) for v in kinds.values()])
    return (
        ds.assign(
            net_motion=(
                ("prediction", "radius", "component"),
                motion,
                {"units": "link_length, rad", "long_name": "net motion per cycle"},
            )
        )
        .assign_coords(
            prediction=list(kinds),
            radius=("radius", 0.7 * np.asarray(scales), {"units": "rad"}),
            scale=("radius", np.asarray(scales)),
        )
        .assign_attrs(gait=gait.name)
    )


def _errors_fig3_4(ds: xr.Dataset) -> tuple[np.ndarray, np.ndarray]:
    sim = ds.net_motion.sel(prediction="simulated")
    e = [
        np.abs(ds.net_motion.sel(prediction=k) - sim).max("component").values
        for k in ("curl", "lie")
    ]
    return e[0], e[1]


def figures_fig3_4(ds: xr.Dataset) -> dict[str, PlotResult]:
    """curl A with the gait drawn on it, and the BVI errors against the radius."""
    from geoswim.kinematic.geometry.plot import plot_curvature

    e_curl, e_lie = _errors_fig3_4(ds)
    errors = {"radius": ds.radius.values, "err_curl": e_curl, "err_lie": e_lie}
    gait = get_gait(str(ds.attrs["gait"]))
    return {"fig3_4.png": plot_curvature(ds, var="curl_A", gaits=[gait], errors=errors)}


def verdict_fig3_4(ds: xr.Dataset) -> ItemResult:
    """The thesis's 'g(T) differs from raw odometry for large gaits' against the errors."""
    radius = ds.radius.values
    e_curl, e_lie = _errors_fig3_4(ds)
    curl = ds.net_motion.sel(prediction="curl").values
    sim = ds.net_motion.sel(prediction="simulated").values
    comps = ds.component.values.tolist()
    slope_curl, slope_lie = (
        float(np.polyfit(np.log(radius), np.log(e), 1)[0]) for e in (e_curl, e_lie)
    )
    wrong = [k for k in range(6) if np.sign(curl[0, k]) != np.sign(sim[0, k])]
    signs = "; ".join(
        f"{comps[k]}: curl {curl[0, k]:+.2g} vs simulated {sim[0, k]:+.2g}" for k in wrong
    )
    gait = get_gait(str(ds.attrs["gait"]))
    centre = {"alpha1": gait.offset[0], "alpha2": gait.offset[1]}
    at_c = (
        ds["bracket"].sel(centre, method="nearest") / ds["curl_A"].sel(centre, method="nearest")
    ).values
    miss = float(e_curl[-1] / np.abs(sim[-1]).max())
    return ItemResult(
        thesis="the translation gait (Eq. 3.19-3.20) encloses curvature that moves the body "
        "frame; g(T) differs from the raw odometry for large gaits",
        geoswim="max-component error of the BVI vs the simulated net motion per cycle, radius "
        + ", ".join(
            f"{r:.3g}: curl {c:.3g}, Lie {k:.3g}"
            for r, c, k in zip(radius, e_curl, e_lie, strict=True)
        )
        + f"; log-log slopes: curl {slope_curl:.2f}, Lie {slope_lie:.2f} (last panel)",
        verdict="reproduced" if miss > FIG3_4_MISS else "differs",
        check=(
            "the claim holds if curl A (raw odometry) misses the simulated net motion of the "
            f"full gait (radius {radius[-1]:.3g}) by more than {100 * FIG3_4_MISS:g} % of its "
            f"largest component: it misses by {100 * miss:.0f} %"
        ),
        difference="the Lie form tracks the simulation far better than curl A at every radius; "
        f"at the smallest radius {radius[0]:.3g} curl A already gets the sign of "
        + (", ".join(comps[k] for k in wrong) or "no component")
        + f" wrong ({signs})",
        explanation="curl A integrates raw odometry; the bracket term is second order like the "
        "displacement itself, so curl A is not asymptotically right unless [A1, A2] "
        "vanishes on the enclosed region: its error shrinks like r^2, the Lie form's "
        "like r^3. At the gait's centre [A1, A2] / curl A is "
        + ", ".join(f"{c} {v:.2f}" for c, v in zip(comps, at_c, strict=True))
        + " (theta_y's small maximum ratio in fig3.3 comes from its curl peak at "
        "the straight shape)",
        data={
            "radius": radius,
            "err_curl": e_curl,
            "err_lie": e_lie,
            "slope_curl": slope_curl,
            "slope_lie": slope_lie,
            "bracket_over_curl_at_centre": dict(zip(comps, at_c.tolist(), strict=True)),
        },
    )


staged_item("fig3.4", compute=compute_fig3_4, figures=figures_fig3_4, verdict=verdict_fig3_4)
