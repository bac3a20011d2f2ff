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
    "OPTIMISED_AXES",
    "OPTIMISED_GAITS",
    "PRIMITIVE_SETS",
    "TWIST_LABELS",
    "calibrate",
    "default_library",
    "design_objective",
    "design_rotation_gait",
    "pure_motions",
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


#: Body axis of each stored optimal primitive (:data:`OPTIMISED_GAITS`): the direction it was
#: optimised for (translation ``x``, ``y``, ``z`` or rotation ``theta_x`` ...).
OPTIMISED_AXES: dict[str, str] = {
    "translation-x-optimal": "x",
    "translation-y-optimal": "y",
    "translation-z-optimal": "z",
    "rotate-x-optimal": "theta_x",
    "rotate-y-optimal": "theta_y",
    "rotate-z-optimal": "theta_z",
}


def _stored(
    name: str, offset: list[float], cos: list[list[float]], sin: list[list[float]]
) -> FourierGait:
    return FourierGait(np.array(offset), np.array(cos), np.array(sin), 1.0, name)


# offset, cos, sin of each stored primitive (period 1)
_COEFFICIENTS: dict[str, tuple[list[float], list[list[float]], list[list[float]]]] = {
    "translation-x-optimal": (
        [2.89812166, 0.67584421],
        [
            [2.72904337, 0.19593842, 0.19607609, 0.06140176],
            [0.21853081, -1.18924121, 0.49103228, 0.45421945],
        ],
        [
            [0.2757441, -0.38833011, -0.00538743, 0.16841522],
            [-1.54163848, -0.0277865, -1.97034371, -0.14398593],
        ],
    ),
    "translation-y-optimal": (
        [2.81840297, 0.61636965],
        [
            [0.77880983, 0.41832633, 0.47526182, 0.98219907],
            [-0.85031762, 1.16869508, 1.15386267, 0.51346516],
        ],
        [
            [-1.94145213, 0.56852073, 0.74935507, 0.48811137],
            [1.52586411, 0.06687247, 0.29500582, 0.35877851],
        ],
    ),
    "translation-z-optimal": (
        [2.24711795, 0.09439032],
        [
            [1.65062616, -0.5334333, -1.89686625, -0.94752654],
            [0.08494751, 0.04790499, -0.0628962, -0.01105528],
        ],
        [
            [-0.21082336, 0.40142655, 0.12417861, 0.55324875],
            [1.87975097, 0.15391639, -0.93418123, 0.49754954],
        ],
    ),
    "rotate-x-optimal": (
        [3.14723082, -0.00161024],
        [
            [-0.03055818, 0.03640772, -0.11446103, 0.0233244],
            [-0.01564276, 0.10683742, -0.00886091, -0.06009722],
        ],
        [
            [-1.70537568, -0.00332574, -2.02270451, -7.6e-06],
            [-0.00120258, 2.64531823, 0.00512537, -0.69353934],
        ],
    ),
    "rotate-y-optimal": (
        [3.14159249, -0.02576974],
        [
            [-0.00073437, -7.43e-06, 2.93198309, 7.59e-06],
            [-2.621e-05, -0.01247755, 9.11e-06, 0.03358983],
        ],
        [
            [1.08e-06, -0.10592454, -1.11e-06, -0.10944154],
            [-2.48085109, -9.11e-06, 0.13346711, 1.161e-05],
        ],
    ),
    "rotate-z-optimal": (
        [3.1432029, 0.00563817],
        [
            [0.01564276, -0.10683742, 0.00886091, 0.06009722],
            [-0.03055818, 0.03640772, -0.11446103, 0.0233244],
        ],
        [
            [0.00120258, -2.64531823, -0.00512537, 0.69353934],
            [-1.70537568, -0.00332574, -2.02270451, -7.6e-06],
        ],
    ),
}


#: The largest pure motion along and about each body axis of
#: :func:`~geoswim.kinematic.bodies.swimmer3d` (RFT, c_n = 2 c_t, the default roll
#: coefficient) that the search found, by ``optimize_gait(swimmer3d(), direction=AXIS,
#: order=4, starts=8, seed=0)`` (``benchmarks/optimize_gait.py --primitives``): leakage bounds
#: 1e-3 rad and 1e-3 link lengths per cycle in the mean frame
#: (:mod:`geoswim.kinematic.netmotion`), so their motion per cycle does not depend on where
#: the cycle starts; coefficients rounded to 8 decimals.  The translations and
#: ``rotate-y-optimal`` come from the current search; ``rotate-x-optimal`` from the search of
#: commit 1415384 (the current one finds 0.7005 rad per cycle about x with seed 0, a loop
#: that winds once; its larger free loops wind twice), and ``rotate-z-optimal`` is its mirror
#: image under the swimmer's symmetry (the half turn about (x + z)/sqrt(2), which reverses
#: the chain and maps ``(alpha_1 - pi, alpha_2)`` to ``(-alpha_2, alpha_1 - pi)``; the search
#: finds 0.6701 about z).  :data:`OPTIMISED_AXES` names each one's axis; :func:`pure_motions`
#: measures them.
OPTIMISED_GAITS: dict[str, FourierGait] = {
    name: _stored(name, *coefficients) for name, coefficients in _COEFFICIENTS.items()
}

#: Primitive sets of :func:`default_library`: the planners' roles (translation, roll, tilts)
#: and the gaits that play them.
PRIMITIVE_SETS = ("thesis", "optimised")


def default_library(
    chain: LinkChain | None = None, *, steps_per_cycle: int = 40, primitives: str = "thesis"
) -> PrimitiveLibrary:
    """``primitives="thesis"``: the thesis's gaits (translation, rotate-x/y/z) and the
    designed rotation ellipses; ``"optimised"``: besides those, the optimiser's pure motions
    (:data:`OPTIMISED_GAITS`), its largest translation (``translation-x-optimal``) in the
    translation role; the roll keeps the thesis's ``rotate-y`` (pure by symmetry).  The tilt
    roles keep the ellipses: the closed-loop reorientation needs scaled-down primitives for its last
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
        translation="translation-x-optimal",
    )


def pure_motions(
    chain: LinkChain | None = None,
    gaits: dict[str, str] | None = None,
    *,
    steps_per_cycle: int = 400,
) -> dict[str, dict[str, float]]:
    """How pure each stored primitive is on ``chain`` (default :func:`swimmer3d`; another drag
    model shows how the purity depends on it): for ``gaits`` (name -> axis, default
    :data:`OPTIMISED_AXES`), the motion per cycle along the axis (link lengths or rad) and
    the leakage besides it, ``leakage_rotation`` [rad] and ``leakage_translation`` [link
    lengths], in the mean frame (:func:`geoswim.kinematic.metric.evaluate_gait` with
    ``frame="mean"``)."""
    from geoswim.kinematic.metric import evaluate_gait

    chain = swimmer3d() if chain is None else chain
    named = {**NAMED_GAITS, **DESIGNED_GAITS, **OPTIMISED_GAITS}
    out = {}
    for name, axis in (OPTIMISED_AXES if gaits is None else gaits).items():
        ev = evaluate_gait(
            chain, named[name], direction=axis, frame="mean", steps_per_cycle=steps_per_cycle
        )
        k = ("x", "y", "z", "theta_x", "theta_y", "theta_z").index(axis)
        out[name] = {
            "motion_per_cycle": float(ev.displacement_per_cycle[k]),
            "leakage_rotation": ev.leakage_rotation,
            "leakage_translation": ev.leakage_translation,
        }
    return out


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
