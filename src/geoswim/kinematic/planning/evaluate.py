"""Seeded evaluation of the planners: random targets and random attitudes."""

from __future__ import annotations

from typing import Any

import numpy as np
from scipy.spatial.transform import Rotation

from geoswim.kinematic.planning.library import PrimitiveLibrary
from geoswim.kinematic.planning.pointshoot import point_and_shoot
from geoswim.kinematic.planning.primitives import default_library
from geoswim.kinematic.planning.reorient import reorient

__all__ = ["evaluate"]


def evaluate(
    n_targets: int = 20,
    n_attitudes: int = 20,
    *,
    seed: int = 2024,
    distance: tuple[float, float] = (5.0, 30.0),
    library: PrimitiveLibrary | None = None,
) -> dict[str, Any]:
    """Point-and-shoot to ``n_targets`` targets ``distance`` body lengths away in uniformly
    random directions, and reorientation to ``n_attitudes`` uniformly random attitudes, from
    the identity; returns per-run errors and cycles and their median/max."""
    lib = default_library() if library is None else library
    rng = np.random.default_rng(seed)
    L = lib.chain.body_length
    pos_err, pos_cyc, att_err, att_cyc = [], [], [], []
    for _ in range(n_targets):
        u = rng.normal(size=3)
        target = rng.uniform(*distance) * L * u / np.linalg.norm(u)
        r = point_and_shoot(lib, target)
        pos_err.append(r.final_error_body_lengths)
        pos_cyc.append(r.total_cycles)
    for R in Rotation.random(n_attitudes, random_state=rng).as_matrix().reshape(-1, 3, 3):
        ro = reorient(lib, R)
        att_err.append(ro.final_attitude_error_deg)
        att_cyc.append(ro.total_cycles)

    def stats(x: list[float]) -> dict[str, float]:
        return {"median": float(np.median(x)), "max": float(np.max(x))} if x else {}

    return {
        "seed": seed,
        "position_error_body_lengths": stats(pos_err),
        "position_cycles": stats(pos_cyc),
        "attitude_error_deg": stats(att_err),
        "attitude_cycles": stats(att_cyc),
        "runs": {
            "position_error": pos_err,
            "position_cycles": pos_cyc,
            "attitude_error": att_err,
            "attitude_cycles": att_cyc,
        },
    }
