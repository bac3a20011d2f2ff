"""The magnetiser of Sec. 4.6.2 (Fig. 4.11-4.12): two facing NdFeB magnets whose gap field
programs the links' magnetisation.

The thesis assumes the magnetisation a link takes is proportional to the field at the height
where it hangs, calibrates field against height with a magnetometer (Fig. 4.12) and places
links so that their magnetisations have the wanted ratios.  Here

* :class:`Magnetiser` computes the field along the gap's axis from two coaxial cylindrical
  magnets (magpylib), opposite poles facing, for a setup designed before it is built;
* :class:`MagnetiserCalibration` interpolates measured (height, field) pairs monotonically
  (PCHIP) on the branch between the lower magnet and the field minimum and inverts it: the
  height for a wanted field, and heights for wanted magnetisation ratios.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.interpolate import PchipInterpolator
from scipy.optimize import brentq

from geoswim.core.errors import GeoswimError
from geoswim.core.extras import missing_extra
from geoswim.core.validate import finite_array, positive

try:
    import magpylib as magpy
except ModuleNotFoundError as _exc:
    raise missing_extra(_exc, "lab", "geoswim.lab") from None

__all__ = ["Magnetiser", "MagnetiserCalibration"]

Array = NDArray[np.float64]


#: Widest gap accepted, in magnet sizes (``max(diameter, height)``): the dipole field in the
#: middle of the gap falls as ``gap^-3``, a thousandth of the face field at this width.
MAX_GAP_SIZES = 20


@dataclass(frozen=True)
class Magnetiser:
    """Two coaxial cylinder magnets (diameter, height [m], remanence [T]) with faces ``gap``
    apart along z, the lower face at z = 0; magnetised along +z (attracting)."""

    diameter: float = 0.05
    height: float = 0.025
    remanence: float = 1.3
    gap: float = 0.1

    def __post_init__(self) -> None:
        for name in ("diameter", "height", "remanence", "gap"):
            positive(f"magnetiser {name}", getattr(self, name))
        size = max(self.diameter, self.height)
        if self.gap > MAX_GAP_SIZES * size:
            raise GeoswimError(
                f"magnetiser gap {self.gap:g} m is more than {MAX_GAP_SIZES} magnet sizes "
                f"({size:g} m): the field between the magnets would be too weak to magnetise "
                "anything"
            )

    def sources(self) -> magpy.Collection:
        """The two magnets as a magpylib collection, opposite poles facing."""
        dims = (self.diameter, self.height)
        pol = (0.0, 0.0, self.remanence)
        lower = magpy.magnet.Cylinder(
            polarization=pol, dimension=dims, position=(0, 0, -self.height / 2)
        )
        upper = magpy.magnet.Cylinder(
            polarization=pol, dimension=dims, position=(0, 0, self.gap + self.height / 2)
        )
        return magpy.Collection(lower, upper)

    def field_at_height(self, z: ArrayLike) -> Array:
        """Axial field magnitude [T] on the axis at heights ``z`` [m] above the lower face."""
        z = np.atleast_1d(np.asarray(z, dtype=float))
        if np.any((z < 0) | (z > self.gap)):
            raise GeoswimError(f"heights must lie in the gap [0, {self.gap}] m")
        pts = np.stack([0 * z, 0 * z, z], -1)
        return np.abs(np.asarray(self.sources().getB(pts)).reshape(-1, 3)[:, 2])

    def calibration(self, n: int = 31) -> MagnetiserCalibration:
        """The calibration a magnetometer would measure, from the model."""
        z = np.linspace(0, self.gap, n)
        return MagnetiserCalibration(tuple(z), tuple(self.field_at_height(z)))


@dataclass(frozen=True)
class MagnetiserCalibration:
    """Measured field [T] against height [m] in the magnetiser (Fig. 4.12)."""

    heights: tuple[float, ...]
    fields: tuple[float, ...]

    def __post_init__(self) -> None:
        z = np.asarray(self.heights, dtype=float)
        B = np.asarray(self.fields, dtype=float)
        if z.shape != B.shape or z.size < 3:
            raise GeoswimError(
                "a calibration needs at least 3 (height, field) pairs of equal length"
            )
        if not (np.all(np.isfinite(z)) and np.all(np.isfinite(B))):
            raise GeoswimError("calibration heights and fields must be finite")
        if np.any(np.diff(z) <= 0):
            raise GeoswimError("calibration heights must be strictly increasing")

    def _branch(self) -> tuple[Array, Array]:
        """The part from the first height to the field minimum, where B decreases."""
        z = np.asarray(self.heights)
        B = np.asarray(self.fields)
        k = int(np.argmin(B))
        if k < 2:
            k = len(z) - 1 if B[-1] < B[0] else len(z)
        return z[: k + 1], B[: k + 1]

    def field(self, z: ArrayLike) -> Array:
        """Interpolated field at heights ``z``."""
        return PchipInterpolator(np.asarray(self.heights), np.asarray(self.fields))(z)

    def height_for_field(self, B: float) -> float:
        """Height (on the monotone branch next to the lower magnet) where the field is ``B``."""
        z, Bz = self._branch()
        lo, hi = float(Bz.min()), float(Bz.max())
        if not lo <= B <= hi:
            raise GeoswimError(
                f"field {B:.4g} T is outside the calibrated range [{lo:.4g}, {hi:.4g}] T"
            )
        f = PchipInterpolator(z, Bz)
        if Bz[0] == B:
            return float(z[0])
        return float(brentq(lambda h: float(f(h)) - B, z[0], z[-1], xtol=1e-12))

    def heights_for_ratios(self, ratios: ArrayLike, *, strongest: float | None = None) -> Array:
        """Heights at which to hang links so that their magnetisations (taken proportional to
        the field, as the thesis assumes) are in ``ratios``; the strongest link gets
        ``strongest`` tesla (default: the largest calibrated field)."""
        r = finite_array("magnetisation ratios", ratios, shape=(None,))
        if r.size == 0:
            raise GeoswimError("magnetisation ratios: give at least one")
        for v in r:
            positive("magnetisation ratio", v)
        _, Bz = self._branch()
        top = float(Bz.max()) if strongest is None else float(strongest)
        return np.array([self.height_for_field(top * v / r.max()) for v in r])
