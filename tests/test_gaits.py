"""Gaits: analytic derivatives, the thesis's equations, and TOML files with clear errors."""

from __future__ import annotations

import numpy as np
import pytest

from geoswim.config import load_config
from geoswim.core.errors import GeoswimError
from geoswim.gaits import NAMED_GAITS, FourierGait, circle, ellipse, get_gait

T = np.linspace(0, 1, 37)


def test_named_gaits_are_the_thesis_equations():
    tau = 2 * np.pi * T
    expect = {
        "translation": (0.7 * np.sin(tau) + 4.2, 0.7 * np.cos(tau) + 1.1),  # Eq. 3.19-3.20
        "rotate-x": (-0.707 * np.sin(tau) + np.pi, -0.707 * np.sin(2 * tau)),  # Eq. 3.23
        "rotate-y": (0.3 * np.sin(tau) + np.pi, 0.3 * np.cos(tau)),  # Eq. 3.24
        "rotate-z": (-0.707 * np.sin(2 * tau) + np.pi, 0.707 * np.sin(tau)),  # Eq. 3.25
    }
    for name, (a1, a2) in expect.items():
        np.testing.assert_allclose(get_gait(name).alpha(T), np.stack([a1, a2], -1), atol=1e-14)


@pytest.mark.parametrize("name", list(NAMED_GAITS))
def test_alpha_dot_is_the_derivative(name):
    g = get_gait(name).with_period(2.5)
    h = 1e-6
    fd = (g.alpha(T + h) - g.alpha(T - h)) / (2 * h)
    np.testing.assert_allclose(g.alpha_dot(T), fd, atol=1e-8)
    np.testing.assert_allclose(g.alpha(T), g.alpha(T + g.period), atol=1e-12)


def test_circle_and_ellipse_geometry():
    c = circle((1.0, -0.5), 0.3)
    pts = c.sample(50)
    np.testing.assert_allclose(np.linalg.norm(pts - [1.0, -0.5], axis=1), 0.3, atol=1e-14)
    e = ellipse((0, 0), (0.4, 0.1), angle=np.pi / 2)
    pts = e.sample(100)
    np.testing.assert_allclose(np.ptp(pts[:, 1]), 0.8, atol=1e-3)
    np.testing.assert_allclose(np.ptp(pts[:, 0]), 0.2, atol=1e-3)
    # counter-clockwise: positive shoelace area equal to pi r1 r2
    x, y = pts[:-1, 0], pts[:-1, 1]
    area = 0.5 * np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y)
    np.testing.assert_allclose(area, np.pi * 0.04, rtol=1e-3)


def test_toml_round_trip(tmp_path):
    f = tmp_path / "g.toml"
    f.write_text(
        "period = 2.0\n[[alpha]]\noffset = 4.2\ncos = [0.0]\nsin = [0.7]\n"
        "[[alpha]]\noffset = 1.1\ncos = [0.7, 0.1]\n"
    )
    g = load_config(f, kind="gait")
    ref = FourierGait(
        np.array([4.2, 1.1]),
        np.array([[0.0, 0.0], [0.7, 0.1]]),
        np.array([[0.7, 0.0], [0.0, 0.0]]),
        2.0,
    )
    np.testing.assert_allclose(g.alpha(T), ref.alpha(T))
    assert g.period == 2.0
    assert g.n == 2


@pytest.mark.parametrize(
    ("text", "match"),
    [
        ("[[alpha]]\noffset = 1.0\n", "period"),
        ("period = -1\n[[alpha]]\noffset = 1.0\n", "period"),
        ("period = 1\n[[alpha]]\ncos = [1.0]\n", "offset"),
        ("period = 1\n[[alpha]]\noffset = 1.0\nsine = [1.0]\n", "sine"),
        ("period = 1\nalpha = []\n", "alpha"),
        ("period = = 1", "not valid TOML"),
        ('kind = "field"\nperiod = 1\n[[alpha]]\noffset = 1.0\n', "kind"),
    ],
)
def test_bad_gait_files_name_the_field(tmp_path, text, match):
    f = tmp_path / "bad.toml"
    f.write_text(text)
    with pytest.raises(GeoswimError, match=match) as err:
        load_config(f, kind="gait")
    assert str(f) in str(err.value)


def test_unknown_gait_and_missing_file(tmp_path):
    with pytest.raises(GeoswimError, match="unknown gait"):
        get_gait("moonwalk")
    with pytest.raises(GeoswimError, match="does not exist"):
        load_config(tmp_path / "none.toml", kind="gait")


def test_kind_tag_is_accepted(tmp_path):
    f = tmp_path / "k.toml"
    f.write_text('kind = "gait"\nperiod = 1.0\n[[alpha]]\noffset = 0.5\nsin = [0.1]\n')
    np.testing.assert_allclose(load_config(f, kind="gait").alpha(0.25), [0.6])


def test_sampled_loop_interpolates_and_refuses_unresolved_harmonics():
    """An odd number M of samples is interpolated exactly by (M - 1) / 2 harmonics; a band
    limited loop is recovered from any M that resolves it; more harmonics than M resolves are
    refused (an even M's Nyquist term would be doubled)."""
    from geoswim.gaits.integrals import sampled_loop

    rng = np.random.default_rng(3)
    pts = rng.normal(size=(9, 2))
    g = sampled_loop(pts, period=2.0)
    np.testing.assert_allclose(g.alpha(2.0 * np.arange(9) / 9), pts, atol=1e-13)
    ref = FourierGait([0.1, -0.2], [[0.3, 0.1], [0.0, 0.2]], [[0.0, -0.1], [0.4, 0.05]], 1.0)
    for M in (6, 10):
        back = sampled_loop(ref.alpha(np.arange(M) / M), order=2)
        t = np.linspace(0, 1, 37)
        np.testing.assert_allclose(back.alpha(t), ref.alpha(t), atol=1e-13)
    with pytest.raises(GeoswimError, match="at most 2"):
        sampled_loop(ref.alpha(np.arange(6) / 6), order=3)
