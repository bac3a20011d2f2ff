"""The JSON of ``plan3d`` and the ``geoswim magnetic`` commands: every bare field whose unit the
name does not say has a twin that says it, equal to it, and the twin's unit is the one the
command computes in (lengths over the link length ``L`` for the magnetic commands, the
reference link for ``plan3d``; checked against the simulated state)."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from geoswim.cli import main
from geoswim.gaits import ellipse, save_gait

M = ["--m", "0.5", "1"]
COMMANDS = {
    "simulate": (
        ["magnetic", "simulate", *M, "--frequency", "7.6", "--cycles", "3"],
        {
            "T_m_s": "T_m",
            "displacement_L": "displacement",
            "displacement_per_cycle_L": "displacement_per_cycle",
            "average_speed_L_per_s": "average_speed",
        },
    ),
    "sweep-frequency": (
        ["magnetic", "sweep-frequency", *M, "--fmin", "5", "--fmax", "8", "--points", "2"]
        + ["--cycles", "4"],
        {
            "T_m_s": "T_m",
            "frequency_Hz": "frequency",
            "displacement_per_cycle_L": "displacement_per_cycle",
            "average_speed_L_per_s": "average_speed",
            "peak_frequency_Hz": "peak_frequency",
        },
    ),
    "limit-cycle": (
        ["magnetic", "limit-cycle", *M, "--frequency", "7.6"],
        {
            "T_m_s": "T_m",
            "fixed_point_rad": "fixed_point",
            "displacement_per_cycle_L": "displacement_per_cycle",
        },
    ),
    "optimize": (
        ["magnetic", "optimize", "--links", "2"],
        {"displacement_per_cycle_L": "displacement_per_cycle"},
    ),
    "inverse": (
        ["magnetic", "inverse", *M, "--loop-file", "{loop}", "--cycles", "1"],
        {"displacement_per_cycle_L": "displacement_per_cycle", "max_field_T": "max_field"},
    ),
    "plan3d": (
        ["plan3d", "--target", "2", "0", "1"],
        {"final_position_body_lengths": "final_position"},
    ),
}


def _json(capsys, argv):
    with pytest.raises(SystemExit) as exc:
        main([*argv, "--json"])
    assert exc.value.code == 0, capsys.readouterr().err
    return json.loads(capsys.readouterr().out)


@pytest.mark.parametrize("name", list(COMMANDS))
def test_each_unit_named_twin_equals_its_field(name, tmp_path, capsys):
    loop = tmp_path / "loop.toml"
    save_gait(ellipse((5 * math.pi / 4, 3 * math.pi / 4), (0.5, 0.25), angle=math.pi / 4), loop)
    argv, twins = COMMANDS[name]
    out = _json(capsys, [a.replace("{loop}", str(loop)) for a in argv])
    for twin, field in twins.items():
        assert twin in out, twin
        np.testing.assert_array_equal(np.asarray(out[twin]), np.asarray(out[field]), err_msg=twin)


def test_simulate_lengths_are_in_link_lengths_and_speed_follows(capsys):
    """``displacement_L`` is the simulated head displacement [m] over ``L`` (Table 4.1's
    chain, whose field scale is the amplitude 1 T), and the average speed [L/s] is the
    per-cycle displacement times the frequency."""
    from geoswim.magnetic import MagneticChain
    from geoswim.magnetic.analysis import make_input
    from geoswim.magnetic.simulate import simulate_magnetic_batch

    out = _json(capsys, COMMANDS["simulate"][0])
    chain = MagneticChain(m_t=(0.5, 1.0), kappa=0.0, c_t=0.1, field_scale=1.0)
    Y = simulate_magnetic_batch(
        chain, make_input("trans", 1.0, 7.6), np.arange(4) / 7.6, q0=np.zeros(2)
    ).states[0]
    np.testing.assert_allclose(out["displacement_L"], (Y[-1, :2] - Y[0, :2]) / chain.L)
    assert out["T_m_s"] == pytest.approx(chain.T_m)
    assert out["average_speed_L_per_s"] == pytest.approx(
        math.hypot(*out["displacement_per_cycle_L"]) * 7.6
    )


def test_plan3d_names_its_body_length(capsys):
    out = _json(capsys, COMMANDS["plan3d"][0])
    assert out["body_lengths_unit"] == "link_length"
    err = np.linalg.norm(np.subtract(out["final_position_body_lengths"], [2, 0, 1]))
    assert err == pytest.approx(out["final_error_body_lengths"])
