"""Report items beyond the thesis: optimal gaits of the Purcell swimmer on its curvature map,
the 3D swimmer's optimised pure motions against the thesis's gaits (Eq. 3.19-3.25), and
planning with the optimised translation, each in three parts (:mod:`geoswim.report.stages`).
None has a thesis value to compare with, so their verdict is "beyond_thesis"."""

from __future__ import annotations

from typing import Any, cast

import numpy as np
import pandas as pd
import xarray as xr

from geoswim.core.plotting import PlotResult
from geoswim.gaits import NAMED_GAITS, FourierGait
from geoswim.kinematic.bodies import purcell, swimmer3d
from geoswim.kinematic.metric import evaluate_gait
from geoswim.kinematic.optimize import optimize_gait
from geoswim.report.prose import Prose
from geoswim.report.registry import ItemResult
from geoswim.report.stages import staged_item, table_html

TEXT = Prose(__name__)

#: The optima drawn: the most x-displacement in the GSP-like box |alpha| <= 2.5 and in the
#: default joint range (pi - 0.2 either side of straight), and the best x-efficiency.
OBJECTIVES = ("displacement, box 2.5", "displacement, default range", "efficiency")
_RUNS: dict[str, dict[str, Any]] = {
    OBJECTIVES[0]: {"objective": "displacement", "joint_limits": [(-2.5, 2.5)] * 2},
    OBJECTIVES[1]: {"objective": "displacement"},
    OBJECTIVES[2]: {"objective": "efficiency"},
}
COLOURS = ("k", "tab:red", "tab:green")


def compute_purcell(quick: bool) -> xr.Dataset:
    """Purcell's swimmer (three links of 1/3, c_n = 2 c_t): the Fourier gaits of most x
    displacement in the GSP-like box and in the default range, and of best x efficiency, all
    translating along x (rotation and sideways drift <= 1e-3 per cycle, the optimiser's
    defaults), their net motion per cycle (total lengths, mean frame), efficiency, path
    length, active constraints and optimiser effort, over the curvature map."""
    from geoswim.kinematic.geometry.curvature import curvature_grid

    chain = purcell(1 / 3)
    kw: dict[str, Any] = (
        {"order": 1, "starts": 1, "max_iterations": 5} if quick else {"order": 4, "starts": 8}
    )
    runs = [optimize_gait(chain, length_unit="total", **kw, **_RUNS[o]) for o in OBJECTIVES]
    ds = curvature_grid(chain, 15 if quick else 61)
    gaits = [cast(FourierGait, r.gait) for r in runs]
    return (
        ds.assign(
            displacement_per_cycle=(
                ("objective", "motion"),
                np.stack([np.asarray(r.evaluation.displacement_per_cycle) for r in runs]),
                {"units": "total length (x, y), rad (theta); mean frame"},
            ),
            active=(("objective",), [", ".join(r.active) or "none" for r in runs]),
            objective_value=(
                ("objective",),
                [r.value for r in runs],
                {"units": "total length (displacement), total length / sqrt(J s) (efficiency)"},
            ),
            efficiency=(
                ("objective",),
                [r.evaluation.efficiency for r in runs],
                {"units": "total length / sqrt(J s)"},
            ),
            path_length=(
                ("objective",),
                [r.evaluation.path_length for r in runs],
                {"units": "rad"},
            ),
            n_simulations=(("objective",), [r.n_simulations for r in runs]),
            n_gradients=(("objective",), [r.n_gradients for r in runs]),
            seconds=(("objective",), [r.seconds for r in runs], {"units": "s"}),
            gait_offset=(
                ("objective", "joint"),
                np.stack([g.offset for g in gaits]),
                {"units": "rad"},
            ),
            gait_cos=(
                ("objective", "joint", "harmonic"),
                np.stack([g.cos for g in gaits]),
            ),
            gait_sin=(
                ("objective", "joint", "harmonic"),
                np.stack([g.sin for g in gaits]),
            ),
            gait_period=(("objective",), [g.period for g in gaits], {"units": "s"}),
        )
        .assign_coords(
            objective=list(OBJECTIVES),
            motion=["x", "y", "theta"],
            harmonic=np.arange(1, kw["order"] + 1),
        )
        .assign_attrs(order=kw["order"], starts=kw["starts"])
    )


def _purcell_gaits(ds: xr.Dataset) -> list[FourierGait]:
    return [
        FourierGait(
            ds.gait_offset.sel(objective=o).values,
            ds.gait_cos.sel(objective=o).values,
            ds.gait_sin.sel(objective=o).values,
            float(ds.gait_period.sel(objective=o)),
            "optimal",
        )
        for o in OBJECTIVES
    ]


def figures_purcell(ds: xr.Dataset) -> dict[str, PlotResult]:
    """The three optimal gaits on the x curvature map."""
    from geoswim.kinematic.geometry.plot import plot_curvature

    plot = plot_curvature(ds.sel(component=["x"]), gaits=_purcell_gaits(ds))
    ax = plot.axes[0]
    for line, colour in zip(ax.lines, COLOURS, strict=True):
        line.set_color(colour)
    lines = list(ax.lines)
    (lo, hi), *_ = _RUNS[OBJECTIVES[0]]["joint_limits"]  # the box, the same for both joints
    box = ax.plot([lo, hi, hi, lo, lo], [lo, lo, hi, hi, lo], ls=":", lw=1, color="0.3")[0]
    # below the map: the loops fill it
    ax.legend(
        [*lines, box], [*OBJECTIVES, f"box |alpha| <= {hi:g}"], loc="upper center",
        bbox_to_anchor=(0.5, -0.14), ncol=2, fontsize=7, frameon=False,
    )  # fmt: skip
    return {"beyond_purcell.png": plot}


def verdict_purcell(ds: xr.Dataset) -> ItemResult:
    """The optima; the thesis designs gaits by hand only."""
    data: dict[str, dict[str, Any]] = {}
    for o in OBJECTIVES:
        s = ds.sel(objective=o)
        data[o] = {
            "displacement_per_cycle": s.displacement_per_cycle.values,
            "objective_value": float(s.objective_value),
            "efficiency": float(s.efficiency),
            "path_length": float(s.path_length),
            "active": str(s.active.values),
            "n_simulations": int(s.n_simulations),
            "n_gradients": int(s.n_gradients),
            "seconds": float(s.seconds),
        }
    b, d, e = (data[k] for k in OBJECTIVES)
    return TEXT.result(
        "beyond.purcell",
        verdict="beyond_thesis",
        order=ds.attrs["order"],
        starts=ds.attrs["starts"],
        box=b["objective_value"],
        box_active=b["active"],
        default=d["objective_value"],
        default_active=d["active"],
        ratio=d["objective_value"] / b["objective_value"],
        efficiency=e["objective_value"],
        efficiency_displacement=e["displacement_per_cycle"][0],
        efficiency_ratio=e["objective_value"] / b["efficiency"],
        data=data,
    )


staged_item(
    "beyond.purcell",
    compute=compute_purcell,
    figures=figures_purcell,
    verdict=verdict_purcell,
    title="Beyond the thesis: optimal Purcell gaits on the curvature map",
)

AXES6 = ("x", "y", "z", "theta_x", "theta_y", "theta_z")


def _pairs() -> list[tuple[str, FourierGait, int]]:
    from geoswim.kinematic.planning import OPTIMISED_AXES, OPTIMISED_GAITS

    thesis = [
        ("translation (Eq. 3.19-3.20)", NAMED_GAITS["translation"], 1),
        ("rotate-x (Eq. 3.23)", NAMED_GAITS["rotate-x"], 3),
        ("rotate-y (Eq. 3.24)", NAMED_GAITS["rotate-y"], 4),
        ("rotate-z (Eq. 3.25)", NAMED_GAITS["rotate-z"], 5),
    ]
    return thesis + [(n, OPTIMISED_GAITS[n], AXES6.index(a)) for n, a in OPTIMISED_AXES.items()]


def compute_swimmer3d(quick: bool) -> xr.Dataset:
    """Net motion per cycle (link lengths, rad; mean frame, so independent of the start
    phase) of the thesis's translation and rotation gaits and of the optimised pure motions,
    with the axis each is meant for."""
    chain = swimmer3d()
    pairs = _pairs()
    d = [
        np.asarray(
            evaluate_gait(
                chain, g, steps_per_cycle=100 if quick else 400, frame="mean"
            ).displacement_per_cycle
        )
        for _, g, _ in pairs
    ]
    return xr.Dataset(
        {
            "displacement_per_cycle": (
                ("gait", "component"),
                np.stack(d),
                {"units": "link_length (x, y, z), rad (theta)"},
            ),
            "axis": (("gait",), [AXES6[a] for _, _, a in pairs]),
        },
        coords={"gait": [n for n, _, _ in pairs], "component": list(AXES6)},
        attrs={"swimmer": chain.name, "drag": "rft", "frame": "mean"},
    )


def _motion(d: np.ndarray, axis: int) -> tuple[float, float, float]:
    """Motion along ``axis`` and the leakage: rotation and translation besides it."""
    rot = np.delete(d[3:], axis - 3) if axis >= 3 else d[3:]
    trans = d[:3] if axis >= 3 else np.delete(d[:3], axis)
    return float(d[axis]), float(np.linalg.norm(rot)), float(np.linalg.norm(trans))


def _swimmer3d_rows(ds: xr.Dataset) -> dict[str, dict[str, Any]]:
    rows = {}
    for name in ds.gait.values:
        d = ds.displacement_per_cycle.sel(gait=name).values
        axis = str(ds.axis.sel(gait=name).values)
        along, rot, trans = _motion(d, AXES6.index(axis))
        rows[str(name)] = {
            "axis": axis,
            "motion_per_cycle": along,
            "leak_rotation_rad": rot,
            "leak_translation_link_lengths": trans,
            "displacement_per_cycle": d.tolist(),
        }
    return rows


def tables_swimmer3d(ds: xr.Dataset) -> dict[str, str]:
    """Motion along each gait's axis and the leakage besides it."""
    df = pd.DataFrame(_swimmer3d_rows(ds)).T.drop(columns="displacement_per_cycle")
    df = df.rename(
        columns={
            "motion_per_cycle": "motion/cycle",
            "leak_rotation_rad": "rotation leak [rad]",
            "leak_translation_link_lengths": "translation leak [L]",
        }
    ).rename_axis("gait")
    return {"beyond_swimmer3d.html": table_html(df)}


def verdict_swimmer3d(ds: xr.Dataset) -> ItemResult:
    """The optimised motions beside the thesis's gaits."""
    rows = _swimmer3d_rows(ds)
    thesis = ds.displacement_per_cycle.sel(gait="translation (Eq. 3.19-3.20)").values
    tx, ty, tz = (rows[f"rotate-{a} (Eq. 3.2{k})"] for a, k in (("x", 3), ("y", 4), ("z", 5)))
    opt = {a: rows[n] for n, a in _optimised_axes().items()}
    leaks = [opt[a] for a in AXES6]
    return TEXT.result(
        "beyond.swimmer3d",
        verdict="beyond_thesis",
        vx=opt["x"]["motion_per_cycle"],
        vy=opt["y"]["motion_per_cycle"],
        vz=opt["z"]["motion_per_cycle"],
        thesis=float(np.linalg.norm(thesis[:3])),
        thesis_rotation=float(np.linalg.norm(thesis[3:])),
        rx=opt["theta_x"]["motion_per_cycle"],
        ry=opt["theta_y"]["motion_per_cycle"],
        rz=opt["theta_z"]["motion_per_cycle"],
        leak_rotation=max(r["leak_rotation_rad"] for r in leaks),
        leak_translation=max(r["leak_translation_link_lengths"] for r in leaks),
        tx=abs(tx["motion_per_cycle"]),
        tz=abs(tz["motion_per_cycle"]),
        ty=ty["motion_per_cycle"],
        ty_translation=ty["leak_translation_link_lengths"],
        ty_rotation=ty["leak_rotation_rad"],
        data=rows,
    )


def _optimised_axes() -> dict[str, str]:
    from geoswim.kinematic.planning import OPTIMISED_AXES

    return OPTIMISED_AXES


staged_item(
    "beyond.swimmer3d",
    compute=compute_swimmer3d,
    figures=None,
    tables=tables_swimmer3d,
    verdict=verdict_swimmer3d,
    title="Beyond the thesis: pure translation and rotations of the 3D swimmer",
)

PRIMITIVES = ("thesis", "optimised")
PLANNING_SEED = 2024


def compute_planning(quick: bool) -> xr.Dataset:
    """Point and shoot to seeded random targets 5-30 L away and reorientation to seeded
    random attitudes, with the thesis's primitives and with the optimised pure translation:
    final errors and cycles per run."""
    from geoswim.kinematic.planning import default_library
    from geoswim.kinematic.planning.evaluate import evaluate

    n_t, n_a = (1, 0) if quick else (20, 20)
    runs = [
        evaluate(n_t, n_a, seed=PLANNING_SEED, library=default_library(primitives=p))["runs"]
        for p in PRIMITIVES
    ]
    units = {
        "position_error": ("target", "link_length"),
        "position_cycles": ("target", "cycles"),
        "attitude_error": ("attitude", "deg"),
        "attitude_cycles": ("attitude", "cycles"),
    }
    return xr.Dataset(
        {
            k: (
                ("primitives", dim),
                np.array([r[k] for r in runs], dtype=float),
                {"units": u},
            )
            for k, (dim, u) in units.items()
        },
        coords={"primitives": list(PRIMITIVES)},
        attrs={"seed": PLANNING_SEED, "targets": n_t, "attitudes": n_a},
    )


def _stats(x: np.ndarray) -> dict[str, float]:
    return {"median": float(np.median(x)), "max": float(np.max(x))} if x.size else {}


def verdict_planning(ds: xr.Dataset) -> ItemResult:
    """Cycles and misses with both primitive sets; the thesis gives no numbers."""
    n_t, n_a = int(ds.attrs["targets"]), int(ds.attrs["attitudes"])
    res: dict[str, dict[str, Any]] = {
        str(p): {
            "seed": int(ds.attrs["seed"]),
            "position_error_body_lengths": _stats(ds.position_error.sel(primitives=p).values),
            "position_cycles": _stats(ds.position_cycles.sel(primitives=p).values),
            "attitude_error_deg": _stats(ds.attitude_error.sel(primitives=p).values),
            "attitude_cycles": _stats(ds.attitude_cycles.sel(primitives=p).values),
        }
        for p in PRIMITIVES
    }
    b, a = res["thesis"], res["optimised"]
    turn = (
        TEXT(
            "beyond.planning",
            "turn",
            median=b["attitude_cycles"]["median"],
            max=b["attitude_cycles"]["max"],
        )
        if n_a
        else ""
    )
    return TEXT.result(
        "beyond.planning",
        verdict="beyond_thesis",
        targets=n_t,
        attitudes=n_a,
        thesis_median=b["position_cycles"]["median"],
        thesis_max=b["position_cycles"]["max"],
        optimised_median=a["position_cycles"]["median"],
        optimised_max=a["position_cycles"]["max"],
        turn=turn,
        thesis_miss=b["position_error_body_lengths"]["max"],
        optimised_miss=a["position_error_body_lengths"]["max"],
        data=res,
    )


staged_item(
    "beyond.planning",
    compute=compute_planning,
    figures=None,
    verdict=verdict_planning,
    title="Beyond the thesis: planning with the optimised translation",
)
