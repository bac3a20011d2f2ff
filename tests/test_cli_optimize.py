"""CLI `optimize-gait`: the written gait file simulates to the reported numbers; bad input
ends in one line and exit 2."""

from __future__ import annotations

import json

import numpy as np
import pytest

from geoswim.gaits import load_gait

THIRD = str(1 / 3)


def test_written_gait_simulates_to_the_reported_numbers(cli, capsys, tmp_path):
    path = tmp_path / "best.toml"
    code, out, _ = cli(
        "optimize-gait", "purcell", "--link-length", THIRD, "--order", "2", "--starts", "1",
        "--length-unit", "total", "--out", str(path), "--json",
    )  # fmt: skip
    assert code == 0
    res = json.loads(out)
    assert res["gait_file"] == str(path)
    assert load_gait(path).n == 2
    assert res["frame"] == "mean"
    assert isinstance(res["active"], list)
    known = {"max_rotation", "max_translation", "joint_limits", "clearance", "star_shape"}
    assert set(res["active"]) <= known
    d = np.array(res["displacement_per_cycle"])
    assert res["objective_value"] == d[0] > 0
    assert abs(d[2]) <= 1e-3  # no net rotation by default
    assert abs(d[1]) <= 1e-3  # no sideways drift by default (--max-translation 1e-3)
    # one evaluation path: every field evaluate-gait prints for the written file, in the
    # optimiser's frame and direction, is the one optimize-gait printed
    code, out, _ = cli("evaluate-gait", "purcell", "--link-length", THIRD, "--gait-file", str(path),
        "--direction", "x", "--length-unit", "total", "--frame", "mean", "--json",
    )  # fmt: skip
    assert code == 0
    ev = json.loads(out)
    assert set(ev) <= set(res)
    for key, value in ev.items():
        assert res[key] == value, key
    # the start frame is the simulator's: the same translation length, the same rotation
    code, out, _ = cli("simulate", "purcell", "--link-length", THIRD, "--gait-file", str(path),
        "--steps-per-cycle", "400", "--json",
    )  # fmt: skip
    assert code == 0
    sim = json.loads(out)
    total = 3 * float(THIRD)
    assert np.linalg.norm(sim["final_position"]) / total == pytest.approx(
        np.linalg.norm(d[:2]), rel=1e-3
    )
    assert sim["final_rotation"] == pytest.approx(d[2], abs=1e-12)


def test_workers_print_the_serial_numbers(cli, capsys, tmp_path):
    """``--workers 2`` writes the same gait and prints the same fields as one process, but
    for the effort counts and the time."""
    outs = []
    for n in ("1", "2"):
        code, out, _ = cli(
            "optimize-gait", "purcell", "--order", "2", "--starts", "2", "--workers", n,
            "--out", str(tmp_path / f"w{n}.toml"), "--json",
        )  # fmt: skip
        assert code == 0
        outs.append(json.loads(out))
    effort = {"seconds", "n_simulations", "n_gradients", "gait_file"}
    assert {k: v for k, v in outs[0].items() if k not in effort} == {
        k: v for k, v in outs[1].items() if k not in effort
    }
    assert (tmp_path / "w1.toml").read_text() == (tmp_path / "w2.toml").read_text()


def test_joint_limits_option_bounds_every_joint(cli, capsys, tmp_path):
    path = tmp_path / "box.toml"
    code, out, _ = cli(
        "optimize-gait", "purcell", "--link-length", THIRD, "--order", "1", "--starts", "1",
        "--joint-limits", "-1", "1", "--out", str(path), "--json",
    )  # fmt: skip
    assert code == 0
    alpha = load_gait(path).sample(4096)
    assert np.abs(alpha).max() <= 1 + 1e-9
    assert "joint_limits" in json.loads(out)["active"]


@pytest.mark.parametrize(
    ("args", "word"),
    [
        (["--direction", "theta_x"], "direction"),
        (["--direction", "forward"], "direction"),
        (["--order", "0"], "--order"),
        (["--starts", "0"], "--starts"),
        (["--objective", "speed"], "objective"),
        (["--max-rotation", "-1"], "--max-rotation"),
        (["--joint-limits", "1", "-1"], "--joint-limits"),
        (["--joint-limits", "0.5", "0.5"], "--joint-limits"),
        (["--joint-limits", "nan", "1"], "--joint-limits"),
        (["--workers", "0"], "--workers"),
        (["--workers", "1000"], "--workers"),
    ],
)
def test_bad_input_is_one_line_exit_2(cli, capsys, tmp_path, args, word):
    code, _, err = cli("optimize-gait", "purcell", *args, "--out", str(tmp_path / "g.toml"))
    assert code == 2
    assert err.count("\n") == 1
    assert word in err
    assert not (tmp_path / "g.toml").exists()


SWIMMER_TOML = """kind = "swimmer"
planar = true
lengths = [1, 1, 1]
[[joints]]
axis = [0, 0, 1]
limits = {first}
[[joints]]
axis = [0, 0, 1]
limits = [0.0, 1.5]
"""


def test_per_joint_limits_in_the_swimmer_toml(cli, tmp_path):
    swimmer = tmp_path / "three.toml"
    swimmer.write_text(SWIMMER_TOML.format(first="[-1.0, 0.5]"), encoding="utf-8")
    path = tmp_path / "g.toml"
    code, _, err = cli(
        "optimize-gait", str(swimmer), "--order", "1", "--starts", "1",
        "--out", str(path),
    )  # fmt: skip
    assert code == 0, err
    alpha = load_gait(path).sample(4096)
    assert alpha[:, 0].min() >= -1.0 - 1e-9
    assert alpha[:, 0].max() <= 0.5 + 1e-9
    assert alpha[:, 1].min() >= -1e-9
    assert alpha[:, 1].max() <= 1.5 + 1e-9


@pytest.mark.parametrize("first", ["[0.5, -1.0]", "[0.5, 0.5]", "[1.0]"])
def test_inverted_or_empty_joint_limits_in_the_toml_are_one_line(cli, tmp_path, first):
    swimmer = tmp_path / "three.toml"
    swimmer.write_text(SWIMMER_TOML.format(first=first), encoding="utf-8")
    code, _, err = cli("optimize-gait", str(swimmer), "--out", str(tmp_path / "g.toml"))
    assert code == 2
    assert err.count("\n") == 1
    assert "limits" in err
