"""Polygon, spline, sampled and re-timed gaits: exact corners, C2 splines, files, timing."""

from __future__ import annotations

import tomllib

import numpy as np
import pytest

from geoswim.core.errors import GeoswimError
from geoswim.gaits import (
    FourierGait,
    PolygonGait,
    RetimedGait,
    SampledGait,
    SplineGait,
    check_gait,
    circle,
    gait_from_mapping,
    gait_to_toml,
    load_gait,
    period_quadrature,
    rectangle,
    save_gait,
)
from geoswim.kinematic.bodies import planar_chain, purcell
from geoswim.kinematic.metric import (
    constant_speed,
    energy_per_cycle,
    evaluate_gait,
    path_length,
    power,
)
from geoswim.kinematic.simulate import simulate_gait

RNG = np.random.default_rng(3)
SQUARE = rectangle((0.1, -0.2), (0.7, 0.5), period=2.0)


def test_polygon_corners_are_sampled_exactly():
    corners = SQUARE.corners
    for n in (5, 17, 64, 257):
        pts = SQUARE.sample(n)
        assert pts.shape == (n, 2)
        for c in corners:  # every corner appears to the last bit
            assert np.any(np.all(pts == c, axis=1))
        np.testing.assert_array_equal(pts[0], pts[-1])
    np.testing.assert_array_equal(SQUARE.alpha(SQUARE.corner_times), corners)


def test_polygon_edges_and_velocity():
    """Constant velocity along each edge, the edge vector over its duration; 'length' timing
    gives constant speed in shape coordinates, so the durations follow the edge lengths."""
    tau = np.append(SQUARE.corner_times, SQUARE.period)
    c = np.vstack([SQUARE.corners, SQUARE.corners[:1]])
    for k in range(4):
        t = np.linspace(tau[k], tau[k + 1], 9)[1:-1]
        v = (c[k + 1] - c[k]) / (tau[k + 1] - tau[k])
        np.testing.assert_allclose(SQUARE.alpha_dot(t), np.broadcast_to(v, (7, 2)), rtol=1e-14)
        np.testing.assert_allclose(
            SQUARE.alpha(t), c[k] + (t - tau[k])[:, None] * v, rtol=0, atol=1e-15
        )
    speed = np.linalg.norm(SQUARE.alpha_dot(np.linspace(0, 2, 50, endpoint=False)), axis=1)
    np.testing.assert_allclose(speed, speed[0], rtol=1e-14)
    uni = PolygonGait(SQUARE.corners, 2.0, "uniform")
    np.testing.assert_allclose(np.diff(np.append(uni.corner_times, 2.0)), 0.5, rtol=1e-15)


def test_spline_interpolates_and_is_periodic_c2():
    pts = RNG.normal(size=(7, 3))
    times = np.sort(RNG.uniform(0, 3.0, 7))
    g = SplineGait(pts, 3.0, times)
    np.testing.assert_allclose(g.alpha(times), pts, atol=1e-13)
    knots = np.append(times, times[0] + 3.0)  # every knot, the period's seam included
    eps = 1e-9
    for f in (g.alpha, g.alpha_dot, g.alpha_ddot):
        np.testing.assert_allclose(f(knots - eps), f(knots + eps), atol=1e-6)
    # the third derivative jumps (a cubic spline is not C3): the check above is not vacuous
    third = (g.alpha_ddot(knots[1:-1] + 1e-6) - g.alpha_ddot(knots[1:-1] - 1e-6)) / 1e-6
    assert np.abs(third).max() > 1
    # alpha_dot and alpha_ddot are the derivatives of alpha
    t = np.linspace(0, 3, 41)
    h = 1e-6
    np.testing.assert_allclose(
        g.alpha_dot(t), (g.alpha(t + h) - g.alpha(t - h)) / (2 * h), atol=1e-7
    )
    np.testing.assert_allclose(
        g.alpha_ddot(t), (g.alpha_dot(t + h) - g.alpha_dot(t - h)) / (2 * h), atol=1e-6
    )
    np.testing.assert_allclose(g.alpha(t + 3.0), g.alpha(t), atol=1e-13)


def test_spline_of_a_circle_converges_at_fourth_order():
    """The periodic cubic spline through m points of a circle: error O(m^-4)."""
    errs = []
    t = np.linspace(0, 1, 1001)
    exact = np.stack([np.cos(2 * np.pi * t), np.sin(2 * np.pi * t)], -1)
    for m in (8, 16, 32):
        s = 2 * np.pi * np.arange(m) / m
        g = SplineGait(np.stack([np.cos(s), np.sin(s)], -1))
        errs.append(np.abs(g.alpha(t) - exact).max())
    orders = np.log2(np.array(errs[:-1]) / np.array(errs[1:]))
    assert np.all(orders > 3.8), orders


def test_spline_keeps_complex_points_complex():
    pts = RNG.normal(size=(5, 2)).astype(complex)
    pts[2, 1] += 1e-30j
    g = SplineGait(pts)
    t = np.linspace(0, 1, 11)
    d = g.alpha(t).imag / 1e-30  # d alpha / d point[2, 1]: the cardinal spline
    cardinal = pts.real.copy()
    cardinal[:, 1] = np.eye(5)[2]  # the spline is linear in the points
    basis = SplineGait(cardinal)
    np.testing.assert_allclose(d[:, 1], basis.alpha(t)[:, 1], atol=1e-12)


def test_sampled_gait_from_csv(tmp_path):
    f = tmp_path / "stroke.csv"
    t = np.arange(8) / 8 * 2.0
    vals = np.stack([np.cos(np.pi * t), 0.5 * np.sin(np.pi * t)], -1)
    rows = "\n".join(f"{a},{b},{c}" for a, (b, c) in zip(t, vals, strict=True))
    f.write_text(
        f"# a circle-ish stroke\nt,alpha_1,alpha_2\n{rows}\n2.0,{vals[0, 0]},{vals[0, 1]}\n"
    )
    g = SampledGait.from_csv(f)
    assert g.period == 2.0  # closed by the repeated first row
    np.testing.assert_allclose(g.alpha(t), vals, atol=1e-13)
    lin = SampledGait.from_csv(f, interpolation="linear")
    np.testing.assert_array_equal(lin.sample(50)[np.isin(np.linspace(0, 2, 50), t)].shape[1], 2)
    for v in vals:  # linear samples are breaks: sampled exactly
        assert np.any(np.all(lin.sample(40) == v, axis=1))
    g2 = load_gait(f)
    np.testing.assert_allclose(g2.alpha(t), vals, atol=1e-13)
    open_loop = tmp_path / "open.csv"  # times, no closing row: how long is the last sample?
    open_loop.write_text(f"t,alpha_1,alpha_2\n{rows}\n")
    with pytest.raises(GeoswimError, match="needs its period"):
        SampledGait.from_csv(open_loop)
    assert SampledGait.from_csv(open_loop, period=2.0).period == 2.0
    bad = tmp_path / "bad.csv"
    bad.write_text("1,2\n3,x\n")
    with pytest.raises(GeoswimError, match="line 2"):
        SampledGait.from_csv(bad)
    ragged = tmp_path / "ragged.csv"
    ragged.write_text("1,2\n3\n0,1\n")
    with pytest.raises(GeoswimError, match="columns"):
        SampledGait.from_csv(ragged)


def _gaits(tmp_path):
    chain = purcell(1 / 3)
    spline = SplineGait(np.array([[0.8, 0.0], [0.0, 0.6], [-0.8, 0.1], [0.1, -0.6]]), 1.5)
    return [
        FourierGait(
            np.array([0.1, 0.2]), RNG.normal(size=(2, 3)) * 0.3, RNG.normal(size=(2, 3)) * 0.3, 1.3
        ),
        SQUARE,
        spline,
        SampledGait(np.arange(6) / 6.0, RNG.normal(size=(6, 2)) * 0.5, 1.0, "linear"),
        constant_speed(chain, SQUARE, knots=64),
    ]


def test_every_gait_round_trips_through_toml_exactly(tmp_path):
    t = np.linspace(-1, 4, 203)
    for k, g in enumerate(_gaits(tmp_path)):
        check_gait(g)
        f = save_gait(g, tmp_path / f"g{k}.toml")
        back = load_gait(f)
        assert type(back) is type(g)
        np.testing.assert_array_equal(back.alpha(t), g.alpha(t))
        np.testing.assert_array_equal(back.alpha_dot(t), g.alpha_dot(t))
        assert back.period == g.period
        assert gait_to_toml(back).split("\n", 1)[1] == gait_to_toml(g).split("\n", 1)[1]


def test_with_period_is_a_pure_time_scaling_for_every_type(tmp_path):
    """alpha_{T'}(t) = alpha(t T / T') and alpha_dot_{T'} = (T / T') alpha_dot(t T / T'): the
    same loop, traversed faster or slower, for every gait kind (the lab commands re-time any
    gait to the robot's period)."""
    t = np.linspace(-1, 4, 203) + 0.01234  # off the corners, where alpha_dot jumps
    for g in _gaits(tmp_path):
        for new in (0.37, 5.0):
            s = new / g.period
            h = g.with_period(new)
            assert type(h) is type(g)
            assert h.period == pytest.approx(new, rel=1e-15)
            np.testing.assert_allclose(h.alpha(t * s), g.alpha(t), atol=1e-12)
            np.testing.assert_allclose(h.alpha_dot(t * s), g.alpha_dot(t) / s, atol=1e-10)
            np.testing.assert_allclose(np.sort(h.breaks), np.sort(g.breaks) * s, atol=1e-12)
    with pytest.raises(GeoswimError, match="period must be positive"):
        _gaits(tmp_path)[-1].with_period(0.0)


def test_old_fourier_files_still_load(tmp_path):
    f = tmp_path / "old.toml"
    f.write_text("period = 2.0\n[[alpha]]\noffset = 0.1\nsin = [0.3]\n")
    g = load_gait(f)
    assert isinstance(g, FourierGait)
    np.testing.assert_allclose(g.alpha(0.5), [0.4])


@pytest.mark.parametrize(
    ("text", "match"),
    [
        ('type = "hexagon"\n', "type"),
        ('type = "polygon"\ncorners = [[0.0, 0.0]]\n', "corners"),
        ('type = "polygon"\ncorners = [[0.0, 0.0], [1.0]]\n', "same number"),
        ('type = "polygon"\ncorners = [[0.0, 0.0], [0.0, 0.0]]\n', "coincide"),
        (
            'type = "spline"\npoints = [[0.0], [1.0], [2.0]]\ntimes = [0.0, 0.5, 0.2]\n',
            "increasing",
        ),
        (
            'type = "spline"\npoints = [[0.0], [1.0], [2.0]]\ntimes = [0.0, 0.5, 1.2]\n',
            "less than the period",
        ),
        ('type = "sampled"\n', "exactly one of file or values"),
        ('type = "sampled"\nfile = "none.csv"\n', "does not exist"),
        ('type = "polygon"\ncorners = [[0.0, 0.0], [1.0, 1.0]]\ncorner = 1\n', "corner"),
    ],
)
def test_bad_gait_files_say_what_is_wrong(tmp_path, text, match):
    f = tmp_path / "bad.toml"
    f.write_text(text)
    with pytest.raises(GeoswimError, match=match) as err:
        load_gait(f)
    assert str(f) in str(err.value)
    assert "\n" not in str(err.value)


def test_sampled_file_path_is_relative_to_the_gait_file(tmp_path):
    (tmp_path / "sub").mkdir()
    (tmp_path / "sub" / "s.csv").write_text("0.0,0.0\n0.5,0.2\n0.0,0.5\n")
    (tmp_path / "sub" / "g.toml").write_text('type = "sampled"\nfile = "s.csv"\nperiod = 2.0\n')
    g = load_gait(tmp_path / "sub" / "g.toml")
    assert isinstance(g, SampledGait)
    assert g.period == 2.0


def test_constant_speed_minimises_energy_and_keeps_the_motion():
    """Re-timing leaves the loop, its path length and (rate independence) the net motion per
    cycle unchanged; at constant metric speed E = s^2 / T, the Cauchy-Schwarz minimum."""
    chain = planar_chain(4, [0.3, 0.2, 0.3, 0.2])
    spline = SplineGait(
        np.array([[0.8, 0.0, 0.3], [0.0, 0.6, -0.4], [-0.8, 0.1, 0.2], [0.1, -0.6, 0.0]]), 1.5
    )
    for g in (circle((0.2, -0.1), 0.9), SQUARE, spline):
        ch = purcell(1 / 3) if g.n == 2 else chain
        r = constant_speed(ch, g)
        assert isinstance(r, RetimedGait)
        s, E = path_length(ch, g), energy_per_cycle(ch, g)
        sr, Er = path_length(ch, r), energy_per_cycle(ch, r)
        np.testing.assert_allclose(sr, s, rtol=1e-7)
        np.testing.assert_allclose(Er, s**2 / g.period, rtol=1e-6)
        assert Er < E
        t = np.linspace(0, r.period, 301)
        v = np.sqrt(power(ch, r.alpha(t), r.alpha_dot(t)))
        np.testing.assert_allclose(v, s / g.period, rtol=1e-4)
        d0 = evaluate_gait(ch, g, steps_per_cycle=800).displacement_per_cycle
        d1 = evaluate_gait(ch, r, steps_per_cycle=800).displacement_per_cycle
        np.testing.assert_allclose(d1, d0, atol=1e-7)


def test_retiming_maps_never_run_backwards():
    """The smallest rate of each Hermite piece, in closed form, equals the dense minimum of
    u'(t); a map that would run backwards is refused; constant_speed of a gait that nearly
    stalls refines its knots until the map is monotone."""
    from geoswim.gaits.retime import hermite_min_rate

    h, du = np.array([0.1, 0.1, 0.2]), np.array([0.1, 0.05, 0.3])
    r0, r1 = np.array([1.0, 4.0, 0.2]), np.array([1.0, 6.0, 3.0])
    x = np.linspace(0, 1, 200001)[:, None]
    m0, m1 = r0 * h, r1 * h
    dense = ((6 * x**2 - 6 * x) * -du + (3 * x**2 - 4 * x + 1) * m0 + (3 * x**2 - 2 * x) * m1) / h
    np.testing.assert_allclose(hermite_min_rate(h, du, r0, r1), dense.min(axis=0), atol=1e-8)
    base = circle((0.0, 0.0), 0.5, period=1.0)
    with pytest.raises(GeoswimError, match="runs backwards"):
        RetimedGait(base, np.array([0.0, 0.5, 1.0]), np.array([0.0, 0.5, 1.0]), [9.0, 1], [1, 1])
    stall = FourierGait([0.0, 0.3], [[0.0, 0.0], [-0.5, 0.0]], [[1.0, -0.5], [1e-3, 0.0]], 1.0)
    r = constant_speed(purcell(1 / 3), stall)
    t = np.linspace(0, 1, 20001)
    u, _ = r._map(t)
    assert np.all(np.diff(u) > 0)


def test_square_stroke_simulation_is_fourth_order():
    """Steps are moved onto the corners, so the Magnus method keeps order 4 on a polygon
    whose corner times do not fall on the uniform grid."""
    chain = purcell(1 / 3)
    g = PolygonGait(np.array([[0.9, -0.5], [0.7, 0.6], [-0.6, 0.4], [-0.5, -0.7]]), 1.0)
    ref = simulate_gait(chain, g, steps_per_cycle=3200).g[-1]
    errs = [
        np.abs(simulate_gait(chain, g, steps_per_cycle=n).g[-1] - ref).max() for n in (50, 100, 200)
    ]
    orders = np.log2(np.array(errs[:-1]) / np.array(errs[1:]))
    assert np.all(orders > 3.5), orders


def test_quadrature_is_exact_on_polygon_pieces():
    """Gauss-Legendre on each edge integrates the (piecewise polynomial) |alpha|^2 exactly."""
    t, w = period_quadrature(SQUARE, 64)
    val = np.sum(w * np.sum(SQUARE.alpha(t) ** 2, axis=1))
    tf = np.linspace(0, 2, 400001)
    f = np.sum(SQUARE.alpha(tf) ** 2, axis=1)
    ref = np.sum((f[1:] + f[:-1]) / 2 * np.diff(tf))
    np.testing.assert_allclose(val, ref, rtol=1e-9)


def test_gait_from_mapping_accepts_new_types():
    g = gait_from_mapping(
        tomllib.loads('type = "polygon"\ncorners = [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]]\n')
    )
    assert isinstance(g, PolygonGait)
    assert g.n == 2


def test_scaled_and_reversed_for_every_type():
    """Scaling keeps the time-mean shape and scales deviations from it; reversing runs
    alpha(-t); both as for Fourier gaits (which the planners use)."""
    t = np.linspace(0, 1, 97)
    spline = SplineGait(np.array([[0.8, 0.0], [0.0, 0.6], [-0.8, 0.1], [0.1, -0.6]]), 1.0)
    sampled = SampledGait(np.arange(5) / 5.0, RNG.normal(size=(5, 2)), 1.0, "linear")
    cubic = SampledGait(np.arange(5) / 5.0, RNG.normal(size=(5, 2)), 1.0)
    square = rectangle((0.1, -0.2), (0.7, 0.5))
    for g in (spline, sampled, cubic, square):
        tq, w = period_quadrature(g, 512)
        mean = np.einsum("t,ti->i", w, g.alpha(tq)) / g.period
        np.testing.assert_allclose(g.mean_shape(), mean, atol=1e-12)
        np.testing.assert_allclose(
            g.scaled(0.4).alpha(t), mean + 0.4 * (g.alpha(t) - mean), atol=1e-12
        )
        np.testing.assert_allclose(g.reversed().alpha(t), g.alpha(-t), atol=1e-12)


def test_run_files_take_every_gait_type(tmp_path):
    """Run files name gait files or inline tables of any type; sampled files are found beside
    the run file, and nested errors name the whole field path."""
    from geoswim.config import load_config

    (tmp_path / "s.csv").write_text("0.4,0.0\n0.0,0.4\n-0.4,0.0\n0.0,-0.4\n")
    run = tmp_path / "run.toml"
    run.write_text('kind = "run"\nswimmer = "purcell"\n[gait]\ntype = "sampled"\nfile = "s.csv"\n')
    cfg = load_config(run)
    assert isinstance(cfg.gait, SampledGait)
    traj = cfg.execute()
    ref = simulate_gait(purcell(), SampledGait.from_csv(tmp_path / "s.csv"), steps_per_cycle=100)
    np.testing.assert_allclose(traj.g[-1], ref.g[-1], atol=1e-14)
    bad = tmp_path / "bad.toml"
    bad.write_text(
        'kind = "run"\nswimmer = "purcell"\n[gait]\ntype = "retimed"\nknots = [0.0, 1.0]\n'
        "phase = [0.0, 1.0]\nrate_start = [1.0]\nrate_end = [1.0]\n"
        '[gait.base]\ntype = "polygon"\ncorner = 1\n'
    )
    with pytest.raises(GeoswimError, match=r"field 'gait\.base\.corners'"):
        load_config(bad)
