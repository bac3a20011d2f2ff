"""Constraint curvature of an internally actuated swimmer over its shape space.

Sign convention (derived in ``docs/geometry.md``).  With ``xi = -A(alpha) alpha_dot`` and
``g' = g hat(xi)`` (right multiplication), the Magnus expansion of a loop ``gamma`` of size
``eps`` gives

    log g(T) = -oint_gamma A dalpha + 1/2 int int_{s<t} [A alpha_dot(s), A alpha_dot(t)] + O(eps^3)
             = -iint_S (curl A - [A_1, A_2]) dalpha_1 dalpha_2 + O(eps^3),

where ``S`` is the signed (winding-number weighted) region enclosed by ``gamma``,
``curl A = dA_2/dalpha_1 - dA_1/dalpha_2`` and ``[X, Y] = ad_X Y`` is the Lie bracket of
twists (the matrix commutator of ``hat X`` and ``hat Y``).  geoswim therefore defines the
*constraint curvature*

    DA = curl A - [A_1, A_2]                                            (Lie form)

so that ``log g(T) ~ -iint DA`` and raw odometry ``= -iint curl A`` exactly (thesis Eq. 3.18).
For the velocity connection ``-A`` this is Hatton and Choset's ``D(-A) = d(-A) + [-A_1, -A_2]``
(``= -DA``): the issue's "dA + [A1, A2]" is that formula written for ``-A``.

Chains with any number of joints.  The curvature is a 2-form on shape space, one component
per pair of joints ``j < k`` (:func:`curvature_form`):

    F_jk = dA_k/dalpha_j - dA_j/dalpha_k                    (curl form, ``dA``)
    DA_jk = F_jk - [A_j, A_k]                               (Lie-bracket form)

with ``A_j`` the connection's column j.  Evaluated on two tangent vectors ``u``, ``v`` it is
``sum_jk u_j DA_jk v_k`` (``DA`` antisymmetric in j, k); for two joints the one component is
the curvature above.

Derivatives of ``A`` are exact: :func:`geoswim.kinematic.connection.connection_derivative`
(complex step).
"""

from __future__ import annotations

import math

import numpy as np
import xarray as xr
from numpy.typing import ArrayLike, NDArray

from geoswim.core import budget
from geoswim.core.errors import GeoswimError
from geoswim.core.lie import SE2, SE3, LieGroup
from geoswim.kinematic.bodies import LinkChain, Mask
from geoswim.kinematic.connection import connection_derivative, local_connection, row_labels

__all__ = [
    "CONVENTION",
    "FORMS",
    "curl_connection",
    "curvature",
    "curvature_components",
    "curvature_form",
    "curvature_grid",
    "curvature_parts",
    "default_domain",
    "group_of",
    "joint_pairs",
    "lie_bracket",
    "shape_grid",
    "twist_bracket",
    "valid_shapes",
]

Array = NDArray[np.float64]
#: A rectangle of shapes ``((lo_1, hi_1), (lo_2, hi_2))`` [rad].
Domain = tuple[tuple[float, float], tuple[float, float]]

#: The curvature forms: ``curl`` (Eq. 3.18) and ``lie`` (``curl A - [A1, A2]``).
FORMS = ("curl", "lie")

CONVENTION = (
    "xi = -A(alpha) alpha_dot, g' = g hat(xi); curl A = dA2/da1 - dA1/da2; "
    "DA = curl A - [A1, A2] with [X, Y] = (hat X hat Y - hat Y hat X)^vee; "
    "raw odometry = -iint curl A, log g(T) ~ -iint DA for small loops"
)


def group_of(chain: LinkChain) -> LieGroup:
    """The chain's position group: SE(2) for planar chains, SE(3) otherwise."""
    return SE2 if chain.planar else SE3


def twist_bracket(chain: LinkChain, x: ArrayLike, y: ArrayLike) -> Array:
    """Lie bracket of twists ``[x, y] = ad_x y = (hat x hat y - hat y hat x)^vee``."""
    group = group_of(chain)
    return np.einsum("...ij,...j->...i", group.ad(np.asarray(x)), np.asarray(y))


def _two_joints(chain: LinkChain) -> None:
    if chain.n_joints != 2:
        raise GeoswimError(
            f"curvature over a shape plane needs two shape variables; {chain.name} has "
            f"{chain.n_joints}"
        )


def curl_connection(chain: LinkChain, alpha: ArrayLike, *, check: bool = True) -> Array:
    """``curl A = dA_2/dalpha_1 - dA_1/dalpha_2`` per group component (thesis Eq. 3.18),
    from exact derivatives; shape (..., group_dim).  ``check``: refuse non-finite and folded
    shapes (:func:`~geoswim.kinematic.connection.checked_shapes`)."""
    _two_joints(chain)
    dA = connection_derivative(chain, alpha, check=check)  # (..., row, column j, variable k)
    return dA[..., :, 1, 0] - dA[..., :, 0, 1]


def lie_bracket(chain: LinkChain, alpha: ArrayLike, *, check: bool = True) -> Array:
    """``[A_1, A_2]``, the Lie bracket of the connection's two columns; (..., group_dim)."""
    _two_joints(chain)
    A = local_connection(chain, alpha, check=check)
    return twist_bracket(chain, A[..., 0], A[..., 1])


def curvature(
    chain: LinkChain, alpha: ArrayLike, form: str = "lie", *, check: bool = True
) -> Array:
    """The curvature of the chosen ``form``: ``curl A`` or ``DA = curl A - [A_1, A_2]``."""
    if form not in FORMS:
        raise GeoswimError(f"unknown curvature form {form!r}: use 'curl' or 'lie'")
    c = curl_connection(chain, alpha, check=check)
    return c if form == "curl" else c - lie_bracket(chain, alpha, check=False)


def joint_pairs(n_joints: int) -> list[tuple[int, int]]:
    """The pairs ``(j, k)``, ``j < k`` (0-based), in the order of
    :func:`curvature_components`: (0, 1), (0, 2), ..., (1, 2), ..."""
    return [(j, k) for j in range(n_joints) for k in range(j + 1, n_joints)]


def curvature_form(
    chain: LinkChain, alpha: ArrayLike, form: str = "lie", *, check: bool = True
) -> Array:
    """The curvature 2-form of a chain with any number of joints (module docstring):
    shape (..., group_dim, n_joints, n_joints), antisymmetric in the last two axes, entry
    ``[..., :, j, k]`` the component on the pair of joints (j, k)."""
    if form not in FORMS:
        raise GeoswimError(f"unknown curvature form {form!r}: use 'curl' or 'lie'")
    if chain.n_joints < 2:
        raise GeoswimError(f"curvature needs two or more shape variables; {chain.name} has 1")
    F, br = curvature_parts(chain, alpha, check=check)
    return F if form == "curl" else F - br


def curvature_parts(
    chain: LinkChain, alpha: ArrayLike, *, check: bool = True
) -> tuple[Array, Array]:
    """``(dA, [A_j, A_k])``: the curl 2-form and the bracket 2-form, each of shape
    (..., group_dim, n_joints, n_joints); the Lie form is their difference.  ``check``:
    refuse non-finite and folded shapes (as :func:`curl_connection`)."""
    dA = connection_derivative(chain, alpha, check=check)  # (..., row, column, variable)
    F = np.swapaxes(dA, -1, -2) - dA  # [..., :, j, k] = dA_k/da_j - dA_j/da_k
    A = local_connection(chain, alpha, check=False)
    ad = group_of(chain).ad(np.moveaxis(A, -1, -2))  # (..., j, row, row): ad_{A_j}
    return F, np.einsum("...jab,...bk->...ajk", ad, A)


def curvature_components(
    chain: LinkChain, alpha: ArrayLike, form: str = "lie", *, check: bool = True
) -> Array:
    """The independent components of :func:`curvature_form`, one per pair of
    :func:`joint_pairs`: shape (..., group_dim, n_pairs)."""
    F = curvature_form(chain, alpha, form, check=check)
    j, k = np.array(joint_pairs(chain.n_joints)).T
    return F[..., j, k]


def default_domain(chain: LinkChain) -> Domain:
    """The shape rectangle ``offset_j +- pi`` of each joint: for the 3D swimmer the thesis's
    ``D = (0, 2 pi) x (-pi, pi)``, for Purcell ``(-pi, pi)^2``.  One full period of ``A`` in
    each variable (its edges are the folded shapes)."""
    _two_joints(chain)
    o = chain.offsets
    return ((o[0] - math.pi, o[0] + math.pi), (o[1] - math.pi, o[1] + math.pi))


def shape_grid(domain: Domain, n: int) -> tuple[Array, Array]:
    """Cell-centred grid of ``n`` x ``n`` points on an open rectangle ``domain``:
    ``alpha = lo + (k + 1/2) (hi - lo) / n``, so no point sits on the (folded) edges."""
    if isinstance(n, bool) or not isinstance(n, int | np.integer) or n < 2:
        raise GeoswimError(f"the grid needs at least 2 points per axis, got {n!r}")
    # every map over the grid holds a few dozen 6 x 2 fields per point
    budget.check(
        f"a {n} x {n} shape grid",
        nbytes=float(n) ** 2 * 4096,
        seconds=float(n) ** 2 * 1e-4,
        advice="use a coarser grid",
    )
    axes = []
    for lo, hi in domain:
        if not (math.isfinite(lo) and math.isfinite(hi) and hi > lo):
            raise GeoswimError(f"shape domain bounds must be finite with lo < hi, got {lo, hi}")
        axes.append(lo + (np.arange(n) + 0.5) * (hi - lo) / n)
    return axes[0], axes[1]


def valid_shapes(chain: LinkChain, alpha: ArrayLike) -> Mask:
    """Boolean mask, shape ``alpha.shape[:-1]``: True where :meth:`LinkChain.check_shape`
    would accept the shape (see :meth:`LinkChain.valid_shapes`)."""
    return chain.valid_shapes(alpha)


def curvature_grid(
    chain: LinkChain,
    n: int = 61,
    *,
    domain: Domain | None = None,
    form: str = "lie",
    mask_invalid: bool = True,
) -> xr.Dataset:
    """Curvature over an ``n`` x ``n`` cell-centred shape grid.

    Returns an :class:`xarray.Dataset` with dims ``(alpha1, alpha2, component)`` holding
    ``curvature`` (the chosen ``form``), ``curl_A``, ``bracket`` (``[A_1, A_2]``) and
    ``connection`` (``A``, extra dim ``joint``), a boolean ``valid`` (shapes that neither fold
    nor cross; curvature is NaN elsewhere when ``mask_invalid``), and attrs ``swimmer``,
    ``units``, ``convention``, ``form``.
    """
    if form not in FORMS:
        raise GeoswimError(f"unknown curvature form {form!r}: use 'curl' or 'lie'")
    _two_joints(chain)
    a1, a2 = shape_grid(default_domain(chain) if domain is None else domain, n)
    alpha = np.stack(np.meshgrid(a1, a2, indexing="ij"), -1)
    A = local_connection(chain, alpha, check=False)  # every shape; invalid ones masked below
    curl = curl_connection(chain, alpha, check=False)
    br = twist_bracket(chain, A[..., 0], A[..., 1])
    curv = curl if form == "curl" else curl - br
    valid = valid_shapes(chain, alpha)
    if mask_invalid:
        curv = np.where(valid[..., None], curv, np.nan)
    comps = list(row_labels(chain))
    dims = ("alpha1", "alpha2", "component")
    L = chain.body_length
    units = (
        "per-radian^2 curvature: translation rows in m (link length "
        f"{L:g} m), rotation rows in rad, per rad^2 of shape area"
    )
    return xr.Dataset(
        {
            "curvature": (dims, curv),
            "curl_A": (dims, curl),
            "bracket": (dims, br),
            "connection": ((*dims, "joint"), A),
            "valid": (("alpha1", "alpha2"), valid),
        },
        coords={"alpha1": a1, "alpha2": a2, "component": comps, "joint": [1, 2]},
        attrs={
            "swimmer": chain.name,
            "units": units,
            "convention": CONVENTION,
            "form": form,
            "link_length": L,
        },
    )
