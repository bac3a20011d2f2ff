"""Gait optimiser benchmarks: every optimum the docs quote, from one command with seeds.

* Purcell's swimmer (three links of 1/3, c_n = 2 c_t, total lengths), Fourier order 4, 8
  starts, seed 0, ``|y|, |theta| <= 1e-3`` per cycle: the GSP-like box ``|alpha| <= 2.5``, the
  default joint range and the efficiency optimum; value, active constraints, coefficients,
  wall and CPU time, machine load;
* ``--scipy``: beside each, SciPy's SLSQP with finite-difference gradients from the same
  starts (the same constraints as functions, no gradients), its best value and time;
* ``--seeds N``: the success rate over seeds ``0 .. N-1`` (how often the optimum is within
  1e-3 relative of the best known: the best of all runs);
* ``--two-lobe``: the issue's route to the two-lobe box gait, independently of the
  optimiser's objective (SciPy SLSQP, finite differences on ``evaluate_gait``);
* ``--primitives``: the 3D swimmer's pure translations and rotations along every body axis
  (the source of ``geoswim.kinematic.planning.OPTIMISED_GAITS``), then (also alone with
  ``--leakage``) the stored primitives' leakage per cycle under the drag they were optimised
  for, the roll coefficient halved and doubled, and the thesis's printed drag.

.venv/bin/python benchmarks/optimize_gait.py [--scipy] [--seeds 20] [--case CASE] [--primitives]
    [--leakage] [--two-lobe] [--workers 2] [--starts 8]

Times are wall and CPU seconds; the CPU is the main process's only (the workers' first stages
are not in it), so with ``--workers 2`` the wall time is the one to read; ``--workers 1``
gives the serial search (the same optima, bit for bit).
(writes benchmarks/results/optimize_gait.json)
"""

from __future__ import annotations

import argparse
import json
import math
import os
import time
from pathlib import Path
from typing import Any

import numpy as np
from scipy.optimize import minimize
from threadpoolctl import threadpool_limits

from geoswim.core.errors import GeoswimError
from geoswim.core.files import write_text_atomic
from geoswim.core.hydro import RFTDrag, slender_roll_ratio
from geoswim.core.jsonio import to_jsonable
from geoswim.gaits import FourierGait
from geoswim.kinematic.bodies import purcell, swimmer3d
from geoswim.kinematic.metric import evaluate_gait, power_metric
from geoswim.kinematic.optimize import optimize_gait
from geoswim.kinematic.optimize.basis import Basis
from geoswim.kinematic.optimize.objective import GaitObjective, directions
from geoswim.kinematic.optimize.starts import block_start
from geoswim.kinematic.optimize.winding import max_winding, winding_about_mean
from geoswim.kinematic.planning import pure_motions

ORDER, STARTS, SEED = 4, 8, 0
BOX = [(-2.5, 2.5)] * 2
PURCELL = {
    "purcell_box_displacement": {"joint_limits": BOX},
    "purcell_default_displacement": {},
    "purcell_efficiency": {"objective": "efficiency"},
}


PURCELL_STARTS = [STARTS]  # --starts: the Purcell cases' starts
WORKERS = [2]  # --workers: processes for the runs' first stages (the optimum is the same)


def _purcell(seed: int, kw: dict[str, Any]) -> Any:
    return optimize_gait(
        purcell(1 / 3), order=ORDER, starts=PURCELL_STARTS[0], seed=seed, length_unit="total",
        workers=WORKERS[0], **kw,
    )  # fmt: skip


def _timed(fun: Any) -> tuple[Any, float, float, float]:
    load = os.getloadavg()[0]
    t, c = time.perf_counter(), time.process_time()
    out = fun()
    return out, time.perf_counter() - t, time.process_time() - c, load


def _record(res: Any, wall: float, cpu: float, load: float, seed: int) -> dict[str, Any]:
    g = res.gait
    return {
        "seed": seed,
        "starts": len({r["start"] for r in res.starts}),
        "value": res.value,
        "active": res.active,
        "displacement_per_cycle": res.evaluation.displacement_per_cycle,
        "efficiency": res.evaluation.efficiency,
        "offset": g.offset,
        "cos": g.cos,
        "sin": g.sin,
        "wall_s": wall,
        "cpu_s": cpu,
        "workers": WORKERS[0],
        "load_1min_before": load,
        "n_simulations": res.n_simulations,
        "n_gradients": res.n_gradients,
    }


def scipy_baseline(kw: dict[str, Any]) -> dict[str, Any]:
    """SciPy SLSQP, finite-difference gradients, from the optimiser's starts (seed 0)."""
    chain = purcell(1 / 3)
    objective = kw.get("objective", "displacement")
    lim = kw.get("joint_limits")
    pr = GaitObjective(
        chain, Basis("fourier", ORDER, 1.0), objective, 0, max(48, 12 * ORDER),
        length_unit="total", max_rotation=1e-3, max_translation=1e-3,
        joint_limits=None if lim is None else np.asarray(lim, float), metric=power_metric,
    )  # fmt: skip
    cons = [{"type": "ineq", "fun": c["fun"]} for c in pr.constraints]

    def run() -> list[float]:
        best = []
        with threadpool_limits(limits=1, user_api="blas"):
            for k in range(STARTS):
                p0 = block_start(pr, SEED, k)
                pr.orient(p0)
                res = minimize(lambda p: -pr.value(p), p0, constraints=cons, bounds=pr.bounds(),
                               method="SLSQP", options={"maxiter": 200, "ftol": 1e-8})  # fmt: skip
                ok = pr.violation(res.x) <= 1e-7 and pr.leak_ok(res.x) and pr.shapes_valid(res.x)
                best.append(float(pr.value(res.x)) if ok else -math.inf)
        return best

    values, wall, cpu, load = _timed(run)
    return {"best": max(values), "values": values, "wall_s": wall, "cpu_s": cpu,
            "load_1min_before": load}  # fmt: skip


def scipy_two_lobe() -> list[dict[str, Any]]:
    """The issue's route to the two-lobe box gait, independent of the optimiser's objective:
    SciPy SLSQP with finite differences on ``evaluate_gait`` (mean frame, 96 steps), the box
    ``|alpha| <= 2.5`` at 256 samples, ``|y|, |theta| <= 1e-3``, no star-shape constraint,
    from pinched two-lobe loops ``r = R (q + (1 - q) cos^2(phi - pi/4))`` (R = 2.4)."""
    chain, K, ts = purcell(1 / 3), ORDER, np.arange(256) / 256
    cols = [np.ones_like(ts)] + [
        f(2 * np.pi * k * ts) for f in (np.cos, np.sin) for k in range(1, K + 1)
    ]
    B = np.column_stack(cols)

    def gait(p: Any) -> FourierGait:
        P = p.reshape(2, 2 * K + 1)
        return FourierGait(P[:, 0], P[:, 1 : K + 1], P[:, K + 1 :], 1.0)

    def motion(p: Any) -> Any:
        try:
            ev = evaluate_gait(
                chain, gait(p), direction="x", length_unit="total", frame="mean",
                steps_per_cycle=96,
            )  # fmt: skip
        except GeoswimError:  # links cross at an iterate: backwards, far outside the bounds
            return np.array([-1.0, 1.0, 1.0])
        return np.asarray(ev.displacement_per_cycle)

    cons = [{"type": "ineq", "fun": lambda p: 2.5 - np.abs(gait(p).alpha(ts)).ravel()},
            {"type": "ineq", "fun": lambda p: 1e-3 - np.abs(motion(p)[1:])}]  # fmt: skip
    out = []
    phi = 2 * np.pi * ts
    for pinch in (0.15, 0.4):
        r = 2.4 * (pinch + (1 - pinch) * np.cos(phi - np.pi / 4) ** 2)
        a = np.column_stack([r * np.cos(-phi), r * np.sin(-phi)])
        p0 = np.linalg.lstsq(B, a, rcond=None)[0].T.reshape(-1)
        if motion(p0)[0] < 0:
            p0 = np.linalg.lstsq(B, a[::-1], rcond=None)[0].T.reshape(-1)
        res, wall, cpu, load = _timed(lambda p0=p0: minimize(
            lambda p: -motion(p)[0], p0, constraints=cons, method="SLSQP",
            options={"maxiter": 150, "ftol": 1e-9}))  # fmt: skip
        A = gait(res.x).sample(4096)
        d = evaluate_gait(chain, gait(res.x), direction="x", length_unit="total", frame="mean",
                          steps_per_cycle=800).displacement_per_cycle  # fmt: skip
        out.append({"pinch": pinch, "value": d[0], "y": d[1], "theta": d[2],
                    "max_abs_alpha": float(np.abs(A).max()), "max_winding": max_winding(A),
                    "winding_about_mean": winding_about_mean(A), "wall_s": wall, "cpu_s": cpu,
                    "load_1min_before": load})  # fmt: skip
    return out


def leakage_by_drag() -> dict[str, dict[str, dict[str, float]]]:
    """The stored primitives' motion and leakage per cycle (mean frame) under the drag they
    were optimised for (RFT, c_n = 2 c_t, roll ratio 0.015), the roll coefficient halved and
    doubled, and the thesis's printed drag matrices: a primitive is only as pure as the drag
    model."""
    roll = slender_roll_ratio()
    drags: dict[str, Any] = {
        "rft": "rft",
        "rft_roll_halved": RFTDrag(roll_ratio=roll / 2),
        "rft_roll_doubled": RFTDrag(roll_ratio=2 * roll),
        "thesis": "thesis",
    }
    return {name: pure_motions(swimmer3d(drag=d)) for name, d in drags.items()}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--scipy", action="store_true")
    ap.add_argument("--seeds", type=int, default=0)
    ap.add_argument("--primitives", action="store_true")
    ap.add_argument("--two-lobe", action="store_true", help="the issue's SciPy route, alone")
    ap.add_argument("--case", choices=sorted(PURCELL), help="only this Purcell case")
    ap.add_argument("--leakage", action="store_true", help="only the stored primitives' leakage")
    ap.add_argument("--workers", type=int, default=2, help="optimize_gait's worker processes")
    ap.add_argument("--starts", type=int, default=STARTS, help="the Purcell cases' starts")
    args = ap.parse_args()
    WORKERS[0] = args.workers
    PURCELL_STARTS[0] = args.starts
    out: dict[str, Any] = {}
    cases = {k: v for k, v in PURCELL.items() if args.case in (None, k)}
    alone = (args.leakage or args.two_lobe) and not args.primitives
    for name, kw in ({} if alone else cases).items():
        out[name] = _record(*_timed(lambda kw=kw: _purcell(SEED, kw)), SEED)
        if args.scipy:
            out[name]["scipy_slsqp_fd"] = scipy_baseline(kw)
        print(name, json.dumps(to_jsonable(out[name])), flush=True)
        if args.seeds:
            runs = [out[name]] + [
                _record(*_timed(lambda kw=kw, s=s: _purcell(s, kw)), s)
                for s in range(1, args.seeds)
            ]
            values = [r["value"] for r in runs]
            known = max(values + [out[name].get("scipy_slsqp_fd", {}).get("best", -math.inf)])
            hits = sum(v >= known * (1 - 1e-3) for v in values)
            out[name]["seeds"] = {
                "values": values,
                "cpu_s": [r["cpu_s"] for r in runs],
                "wall_s": [r["wall_s"] for r in runs],
                "load_1min_before": [r["load_1min_before"] for r in runs],
                "best_known": known,
                "success": hits,
                "of": args.seeds,
            }
            print(name, "seeds", json.dumps(to_jsonable(out[name]["seeds"])), flush=True)
    if args.primitives:
        chain = swimmer3d()
        for d in directions(chain):
            res, wall, cpu, load = _timed(
                lambda d=d: optimize_gait(
                    chain, direction=d, order=ORDER, starts=STARTS, seed=SEED, workers=args.workers
                )
            )
            key = f"swimmer3d_{d}"
            out[key] = _record(res, wall, cpu, load, SEED)
            out[key]["leakage_rotation"] = res.leakage_rotation
            out[key]["leakage_translation"] = res.leakage_translation
            print(key, json.dumps(to_jsonable(out[key])), flush=True)
    if args.two_lobe:
        out["scipy_two_lobe_box"] = scipy_two_lobe()
        print("scipy_two_lobe_box", json.dumps(to_jsonable(out["scipy_two_lobe_box"])), flush=True)
    if args.primitives or args.leakage:
        out["swimmer3d_leakage_by_drag"] = leakage_by_drag()
        for drag, rows in out["swimmer3d_leakage_by_drag"].items():
            print("leakage", drag, json.dumps(to_jsonable(rows)), flush=True)
    folder = Path(__file__).parent / "results"
    folder.mkdir(exist_ok=True)
    name = "optimize_gait" + (f"_{args.case}" if args.case else "")
    name += (f"_starts{args.starts}" if args.starts != STARTS else "") + ".json"
    write_text_atomic(folder / name, json.dumps(to_jsonable(out), indent=2) + "\n")


if __name__ == "__main__":
    main()
