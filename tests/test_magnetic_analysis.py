"""Analyses (steady displacement, sweeps, limit cycle, turning time, paths) and the CLI."""

from __future__ import annotations

import json
import math

import matplotlib
import numpy as np
import pytest

from geoswim.cli import main
from geoswim.magnetic import (
    MagneticChain,
    calibrate_ratios,
    constant,
    follow_waypoints,
    frequency_sweep,
    limit_cycle,
    moment_from_turning_time,
    poincare_map,
    simulate,
    steady_displacement,
    turning_time,
    u_trans,
)

matplotlib.use("Agg")


def test_steady_displacement_of_a_uniform_drift():
    p = np.arange(11)[:, None] * np.array([0.3, -0.1]) + np.array([5.0, 1.0])
    p[:3] += 7.0  # transient is discarded
    np.testing.assert_allclose(steady_displacement(p, 0.5), [0.3, -0.1])


def test_turning_time_closed_form_against_simulation_and_inverse_moment():
    ch = MagneticChain(m_t=(1.0,))
    th_star = math.pi / 2 - 0.05
    T = turning_time(ch, th_star)
    th = simulate(ch, constant(0.0, 1.0), [T], rtol=1e-11, atol=1e-12).angles[0, 0]
    assert th == pytest.approx(th_star, abs=1e-8)
    ch3 = MagneticChain(m_t=(1.0,), magnetization=3.0)
    assert turning_time(ch3, th_star) == pytest.approx(T / 3, rel=1e-12)  # T_turn ~ 1/M
    assert moment_from_turning_time(T, c_n=0.2, theta_star=th_star) == pytest.approx(1.0)


def test_calibration_recovers_ratios_from_noisy_times():
    rng = np.random.default_rng(7)
    truth = np.array([1.0, 2.0, 4.0])
    T1 = turning_time(MagneticChain(m_t=(1.0,)))
    times = [T1 / r * (1 + 0.01 * rng.standard_normal(50)) for r in truth]
    ds = calibrate_ratios(times)
    np.testing.assert_allclose(ds.ratio, truth, rtol=3 * ds.ratio_stderr.max() + 1e-3)


def test_limit_cycle_is_a_fixed_point_with_y_symmetric_cycle():
    """The u_trans map is invariant under y -> -y with a half-period shift, so the net
    displacement on the limit cycle has dy = 0 exactly; the fixed point is attracting."""
    ch = MagneticChain(m_t=(0.5, 1.0))
    fld = u_trans(1.0, 7.6)
    lc = limit_cycle(ch, fld)
    assert lc.residual < 1e-9
    np.testing.assert_allclose(poincare_map(ch, fld, lc.fixed_point), lc.fixed_point,
                               atol=1e-9)
    assert lc.stable
    assert abs(lc.displacement_per_cycle[1]) < 1e-9
    assert lc.displacement_per_cycle[0] != 0


def test_sweep_dataset_and_peak():
    ch = MagneticChain(m_t=(0.5, 1.0))
    ds = frequency_sweep(ch, np.linspace(1, 12, 12), cycles=40)
    assert ds.average_speed.attrs["units"] == "L/s"
    assert ds.frequency.attrs["units"] == "Hz"
    k = int(np.argmax(ds.average_speed.values))
    assert 0 < k < 11  # an interior (resonance-like) peak
    assert abs(ds.attrs["peak_frequency"] - float(ds.frequency[k])) <= 1.0
    fig, _ = __import__("geoswim.magnetic.plotting", fromlist=["plot_sweep"]).plot_sweep(ds)
    assert fig is not None


def test_waypoint_following_reaches_waypoints():
    ch = MagneticChain(m_t=(0.5, 1.0))
    res = follow_waypoints(ch, [[2.0, 0.0], [2.0, 2.0]], frequency=4.0, max_cycles=400)
    assert res.errors["reached"] == 2
    assert res.errors["final"] < 0.25 + 0.2
    _fig, ax = res.plot()
    assert ax is not None


def _cli(args, capsys):
    with pytest.raises(SystemExit) as e:
        main(args)
    out = capsys.readouterr()
    return e.value.code, out.out, out.err


def test_cli_simulate_json(capsys):
    code, out, _ = _cli(["magnetic", "simulate", "--links", "2", "--m", "0.5", "1",
                         "--frequency", "7.6", "--cycles", "20", "--json"], capsys)
    assert code == 0
    d = json.loads(out)
    assert set(d) == {"T_m", "final_state", "displacement", "displacement_per_cycle",
                      "average_speed"}
    assert d["T_m"] == pytest.approx(0.1)
    assert len(d["final_state"]) == 4
    assert d["average_speed"] == pytest.approx(math.hypot(*d["displacement_per_cycle"]) * 7.6)


def test_cli_sweep_and_limit_cycle_json(capsys):
    code, out, _ = _cli(["magnetic", "sweep-frequency", "--links", "2", "--m", "0.5",
                         "--m", "1", "--fmin", "2", "--fmax", "8", "--points", "4",
                         "--cycles", "20", "--json"], capsys)
    assert code == 0
    d = json.loads(out)
    assert set(d) == {"T_m", "frequency", "displacement_per_cycle", "average_speed",
                      "peak_frequency"}
    assert len(d["frequency"]) == 4
    code, out, _ = _cli(["magnetic", "limit-cycle", "--links", "2", "--m", "0.5", "1",
                         "--frequency", "7.6", "--json"], capsys)
    assert code == 0
    d = json.loads(out)
    assert len(d["fixed_point"]) == 2
    assert all(m < 1 for m in d["floquet_moduli"])


@pytest.mark.parametrize("args", [
    ["--m", "0.5", "1", "--kappa", "-1", "--frequency", "7", "--cycles", "5"],
    ["--m", "0.5", "1", "--drag", "0", "--frequency", "7", "--cycles", "5"],
    ["--m", "0.5", "1", "--amplitude", "nan", "--frequency", "7", "--cycles", "5"],
    ["--m", "0.5", "1", "--frequency", "0", "--cycles", "5"],
    ["--m", "0.5", "--frequency", "7", "--cycles", "5"],
])
def test_cli_bad_parameters_exit_2(args, capsys):
    code, _, err = _cli(["magnetic", "simulate", "--links", "2", *args], capsys)
    assert code == 2
    assert "geoswim: error:" in err
