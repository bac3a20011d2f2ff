"""Rotation and translation primitives of the 3D swimmer: the thesis's gaits, gaits designed
for pure rotation, and the calibration table of their per-cycle motion.

The thesis's rotation gaits (Eq. 3.23-3.25) are kept as they are.  With the derived RFT drag
the figure-eights ``rotate-x`` (Eq. 3.23) and ``rotate-z`` (Eq. 3.25) turn the swimmer by only
about 1e-3 rad per cycle -- the lobes of a figure-eight enclose opposite signed areas, and the
curvature of the lateral rotations is nearly antisymmetric across them -- so a planner cannot
use them.  :func:`design_rotation_gait` finds ellipses in shape space whose home-based cycle
(Eq. L.1 of :mod:`.library`) rotates the body about a chosen body axis with little rotation
about the others and little translation, by maximising

    J = w . e - 2 |w - (w . e) e| - 0.5 |v| / L                                      (P.1)

over the ellipse's centre, radii and tilt (Nelder-Mead), where ``(v, w) = log M`` is the
per-cycle twist and ``e`` the wanted axis; shapes must keep every joint within
``pi - 0.35`` of straight.  :data:`DESIGNED_GAITS` holds the results of
``design_rotation_gait(swimmer3d(), axis, start)`` for x (start (1.02, 0, 0.5, 0.5, 0)) and z
(start (pi, -2.1, 0.5, 0.5, 0)), rounded to 3 decimals (the centres rounded inwards so that
the loop keeps the joint margin).
"""

from __future__ import annotations

import math

import numpy as np
import xarray as xr
from numpy.typing import ArrayLike
from scipy.optimize import minimize

from geoswim.core.errors import GeoswimError
from geoswim.core.lie import SE3
from geoswim.core.validate import choice
from geoswim.gaits import NAMED_GAITS, FourierGait, ellipse
from geoswim.kinematic.bodies import LinkChain, swimmer3d
from geoswim.kinematic.planning.library import PrimitiveLibrary

__all__ = [
    "DESIGNED_GAITS",
    "JOINT_MARGIN",
    "OPTIMISED_GAITS",
    "PRIMITIVE_SETS",
    "TWIST_LABELS",
    "calibrate",
    "default_library",
    "design_objective",
    "design_rotation_gait",
]

TWIST_LABELS = ("vx", "vy", "vz", "wx", "wy", "wz")

#: Joints stay at least this far [rad] from folding (|alpha - offset| < pi - margin).
JOINT_MARGIN = 0.35

#: Ellipses found by :func:`design_rotation_gait` for pure rotation about body x and z.
DESIGNED_GAITS: dict[str, FourierGait] = {
    "rotate-x-ellipse": ellipse(
        (0.767, -0.010), (0.416, 1.038), angle=0.015, name="rotate-x-ellipse"
    ),
    "rotate-z-ellipse": ellipse(
        (3.053, -2.175), (0.546, 0.616), angle=0.0, name="rotate-z-ellipse"
    ),
}


#: Pure motions of :func:`~geoswim.kinematic.bodies.swimmer3d` found by
#: :func:`geoswim.kinematic.optimize.optimize_gait` (order 4, 8 starts, seed 0, leakage bounds
#: 1e-3 rad and 1e-3 link lengths per cycle; coefficients rounded to 8 decimals):
#: ``direction="y"`` (the largest of the three body-axis translations), ``"theta_x"`` and
#: ``"theta_z"``.  The optimiser found no pure rotation about the long axis y within the
#: bounds that beats the thesis's ``rotate-y``, which stays the roll primitive.  These were
#: found by an earlier version of the optimiser, which measured the motion in the body frame
#: at the start of the cycle (today's measures it in the mean body frame, which does not
#: depend on where the cycle starts, and re-running it gives other coefficients); they are
#: kept as stored because the planners' results and their tests are computed from them, and
#: :func:`calibrate` measures their net motion and leakage as it does every primitive's.
OPTIMISED_GAITS: dict[str, FourierGait] = {
    "translation-y-optimal": FourierGait(
        np.array([5.18680651, 0.21052927]),
        np.array(
            [
                [-0.07874729, 0.18313350, -0.36167572, 0.01700009],
                [2.25136163, -0.09895274, 0.21557700, 0.02337087],
            ]
        ),
        np.array(
            [
                [1.14861825, -0.23157195, 0.09227249, 0.14026342],
                [0.57701581, 0.18341544, 0.27683174, 0.03228099],
            ]
        ),
        1.0,
        "translation-y-optimal",
    ),
    "rotate-x-optimal": FourierGait(
        np.array([3.86498457, -2.12153366]),
        np.array(
            [
                [1.42474163, 0.18490019, -0.15513476, 0.09253553],
                [-0.20339737, -0.34608617, 0.24555250, -0.00145055],
            ]
        ),
        np.array(
            [
                [-0.74383982, -0.14770664, -0.19976887, -0.25687252],
                [1.11022994, -0.29432822, 0.01297657, 0.14060233],
            ]
        ),
        1.0,
        "rotate-x-optimal",
    ),
    "rotate-z-optimal": FourierGait(
        np.array([3.88771933, 1.00178313]),
        np.array(
            [
                [1.43884528, -0.09408899, -0.42774146, 0.23183678],
                [0.95269493, 0.42647976, 0.15587781, -0.03723876],
            ]
        ),
        np.array(
            [
                [-2.00627124, 0.45696023, -0.20610585, -0.27608125],
                [0.76970231, -0.69713148, -0.55201247, 0.18069263],
            ]
        ),
        1.0,
        "rotate-z-optimal",
    ),
}

#: Primitive sets of :func:`default_library`: the planners' roles (translation, roll, tilts)
#: and the gaits that play them.
PRIMITIVE_SETS = ("thesis", "optimised")


def default_library(
    chain: LinkChain | None = None, *, steps_per_cycle: int = 40, primitives: str = "thesis"
) -> PrimitiveLibrary:
    """``primitives="thesis"``: the thesis's gaits (translation, rotate-x/y/z) and the
    designed rotation ellipses; ``"optimised"``: besides those, the optimiser's pure motions
    (:data:`OPTIMISED_GAITS`), its translation in the translation role.  The tilt roles keep
    the ellipses: the closed-loop reorientation needs scaled-down primitives for its last
    corrections, and a scaled optimal rotation is no longer pure (the planner then stalls
    above a 0.3 degree tolerance)."""
    chain = swimmer3d() if chain is None else chain
    primitives = choice("primitives", primitives, PRIMITIVE_SETS)
    gaits = {**NAMED_GAITS, **DESIGNED_GAITS}
    if primitives == "thesis":
        return PrimitiveLibrary(chain, gaits, steps_per_cycle=steps_per_cycle)
    return PrimitiveLibrary(
        chain,
        {**gaits, **OPTIMISED_GAITS},
        steps_per_cycle=steps_per_cycle,
        translation="translation-y-optimal",
    )


def _ellipse(p: ArrayLike) -> FourierGait:
    c1, c2, r1, r2, ang = (float(v) for v in np.asarray(p))
    return ellipse((c1, c2), (r1, r2), angle=ang, name="candidate")


def design_objective(
    chain: LinkChain, params: ArrayLike, axis: int, *, steps_per_cycle: int = 24
) -> float:
    """``-J`` of Eq. P.1 for the ellipse ``params = (c1, c2, r1, r2, tilt)``; +1 for shapes
    that fold or cross the links or come within :data:`JOINT_MARGIN` of folding."""
    gait = _ellipse(params)
    alpha = gait.sample(64)
    if np.abs(alpha - chain.offsets).max() > math.pi - JOINT_MARGIN:
        return 1.0
    try:
        chain.check_shape(alpha)
        lib = PrimitiveLibrary(chain, {"c": gait}, steps_per_cycle=steps_per_cycle, segment_steps=8)
        x = SE3.log(lib.cycle_motion("c"))
    except GeoswimError:
        return 1.0
    w, v = x[3:], x[:3]
    leak = np.linalg.norm(np.delete(w, axis))
    return -(abs(w[axis]) - 2.0 * leak - 0.5 * np.linalg.norm(v) / chain.body_length)


def design_rotation_gait(
    chain: LinkChain, axis: int, start: ArrayLike, *, maxiter: int = 400
) -> tuple[FourierGait, float]:
    """Maximise Eq. P.1 for rotation about body axis ``axis`` (0, 1, 2) from the ellipse
    ``start = (c1, c2, r1, r2, tilt)``; returns the gait and the objective ``J``."""
    if axis not in (0, 1, 2):
        raise GeoswimError(f"axis must be 0, 1 or 2, got {axis}")
    res = minimize(
        lambda p: design_objective(chain, p, axis),
        np.asarray(start, float),
        method="Nelder-Mead",
        options={"maxiter": maxiter, "xatol": 1e-3, "fatol": 1e-6},
    )
    return _ellipse(res.x), float(-res.fun)


def calibrate(
    library: PrimitiveLibrary,
    scales: ArrayLike = (0.25, 0.5, 0.75, 1.0),
    names: list[str] | None = None,
) -> xr.Dataset:
    """Per-cycle motion of each primitive against its amplitude scale.

    ``twist[primitive, scale, component]`` is ``log M`` (Eq. L.1) of one home-based cycle:
    translation in body lengths and rotation in rad, both in the body frame at the start of
    the cycle; ``angle`` is ``|w|``, ``purity`` the share ``max|w_i| / |w|`` of the dominant
    axis, ``axis`` its index, and ``translation`` ``|v|`` [BL].  Scales beyond a
    primitive's maximum are NaN."""
    names = list(library.gaits) if names is None else names
    scales = np.asarray(scales, dtype=float)
    tw = np.full((len(names), scales.size, 6), np.nan)
    for i, n in enumerate(names):
        for j, s in enumerate(scales):
            if s <= library.max_scale[n]:
                tw[i, j] = SE3.log(library.cycle_motion(n, float(s)))
    tw[..., :3] /= library.chain.body_length
    w = tw[..., 3:]
    angle = np.linalg.norm(w, axis=-1)
    with np.errstate(invalid="ignore"):
        purity = np.nanmax(np.abs(w), axis=-1) / angle
    ds = xr.Dataset(
        {
            "twist": (
                ("primitive", "scale", "component"),
                tw,
                {"long_name": "per-cycle twist log M", "units": "BL (v), rad (w)"},
            ),
            "angle": (("primitive", "scale"), angle, {"units": "rad/cycle"}),
            "purity": (("primitive", "scale"), purity, {"units": "1"}),
            "axis": (
                ("primitive", "scale"),
                np.where(np.isfinite(angle), np.argmax(np.nan_to_num(np.abs(w)), -1), -1),
            ),
            "translation": (
                ("primitive", "scale"),
                np.linalg.norm(tw[..., :3], axis=-1),
                {"units": "BL/cycle"},
            ),
        },
        coords={"primitive": names, "scale": scales, "component": list(TWIST_LABELS)},
        attrs={
            "swimmer": library.chain.name,
            "home_shape": library.home_shape.tolist(),
            "steps_per_cycle": library.steps_per_cycle,
        },
    )
    return ds
