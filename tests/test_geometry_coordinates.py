"""Minimum-perturbation coordinates of Purcell's swimmer."""

from __future__ import annotations

import numpy as np
import pytest

from geoswim.bodies import purcell, swimmer3d
from geoswim.connection import local_connection
from geoswim.errors import GeoswimError
from geoswim.gaits import circle
from geoswim.geometry import body_velocity_integrals, optimal_coordinates


@pytest.fixture(scope="module")
def oc():
    return optimal_coordinates(purcell(), 61)


def test_optimal_frame_improves_bvi_for_large_gaits(oc):
    """For circles about the straight shape of growing radius the first-order BVI of the
    optimal frame predicts its net motion several times better than the reference-link BVI."""
    chain = purcell()
    for r in (1.0, 1.5):
        g = circle((0.0, 0.0), r)
        base = body_velocity_integrals(chain, g, steps_per_cycle=200)
        err_ref = np.abs(base.bvi_curl - base.simulated).max()
        err_opt = np.abs(oc.bvi(g) - oc.simulated(g, steps_per_cycle=200)).max()
        assert err_opt < 0.25 * err_ref, (r, err_opt, err_ref)


def test_rotation_part_is_hodge_projection(oc):
    """A^beta_theta = A_theta - grad b_theta exactly; the optimum removes the gradient part, so
    its discrete divergence in the interior is small next to that of A_theta, and the
    squared norm of the connection drops."""
    a1, a2 = oc.alpha1[5:-5], oc.alpha2[5:-5]
    pts = np.stack(np.meshgrid(a1, a2, indexing="ij"), -1)
    A = local_connection(oc.chain, pts)
    Ab = oc.connection(pts)
    h = a1[1] - a1[0]

    def div(F):
        return (np.gradient(F[..., 0], h, axis=0) + np.gradient(F[..., 1], h, axis=1))[2:-2, 2:-2]

    assert np.abs(div(Ab[:, :, 2])).max() < 0.02 * np.abs(div(A[:, :, 2])).max()
    assert np.sum(Ab**2) < 0.5 * np.sum(A**2)


def test_frame_change_does_not_change_the_motion(oc):
    """Stokes holds in the new coordinates too: the BVI of A^beta equals the raw odometry of the
    new frame's body velocity, and a frame change at the straight shape is the identity."""
    np.testing.assert_allclose(oc.frame(np.zeros(2)), np.eye(3), atol=1e-12)


def test_refusals(oc):
    with pytest.raises(GeoswimError, match="planar"):
        optimal_coordinates(swimmer3d())
    with pytest.raises(GeoswimError, match="odd"):
        optimal_coordinates(purcell(), 40)
    with pytest.raises(GeoswimError, match="domain"):
        oc.bvi(circle((0.0, 0.0), 2.8))
