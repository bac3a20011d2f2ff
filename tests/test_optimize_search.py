"""The gait search's machinery: loops compared up to phase, the compiled complex-step
connection of the gradient, runs stopped after their relaxed stage, and worker processes
that give the serial optimum bit for bit."""

from __future__ import annotations

import subprocess
import sys
import textwrap

import numpy as np
import pytest

from geoswim.core.calculus import complex_step_value_and_jacobian
from geoswim.kinematic.bodies import purcell, swimmer3d
from geoswim.kinematic.compiled import ChainArrays
from geoswim.kinematic.compiled import local_connection as compiled_connection
from geoswim.kinematic.connection import local_connection
from geoswim.kinematic.optimize import optimize_gait
from geoswim.kinematic.optimize.search import same_loop

S = 512


def _loop(t: np.ndarray, shift: float = 0.0) -> np.ndarray:
    u = 2 * np.pi * (t + shift)
    return np.column_stack([np.cos(u) + 0.3 * np.cos(3 * u), np.sin(u) - 0.2 * np.sin(2 * u)])


def test_same_loop_is_the_loop_at_any_start_phase():
    """A loop started at another phase is the same loop (the FFT finds the shift, here a
    whole number of samples: distance 0); the loop run backwards, moved by 0.1 rad or scaled
    by 5 % is not."""
    t = np.arange(S) / S
    a = _loop(t)
    assert same_loop(a, _loop(t, 37 / S))
    assert same_loop(a, _loop(t, 0.5 + 1 / S))
    assert not same_loop(a, a[::-1])  # run backwards
    assert not same_loop(a, _loop(t) + 0.1)
    assert not same_loop(a, 1.05 * a)
    # between samples the nearest shift is half a sample off: within the tolerance
    assert same_loop(a, _loop(t, 0.5 / S))


@pytest.mark.parametrize("chain", [purcell(1 / 3), swimmer3d()], ids=["planar", "3d"])
def test_compiled_complex_step_connection(chain):
    """The compiled connection is analytic in complex shapes: its complex step gives A and
    dA/dalpha equal to the NumPy connection's complex step (1e-13) and to central
    differences of the compiled connection (1e-7, an independent derivative)."""
    packed = ChainArrays.pack(chain)
    alpha = np.random.default_rng(4).uniform(-1.2, 1.2, (40, chain.n_joints))
    A, dA = complex_step_value_and_jacobian(lambda a: compiled_connection(packed, a), alpha)
    A0, dA0 = complex_step_value_and_jacobian(
        lambda a: local_connection(chain, a, check=False), alpha
    )
    np.testing.assert_allclose(A, A0, atol=1e-13)
    np.testing.assert_allclose(dA, dA0, atol=1e-13 * max(1.0, np.abs(dA0).max()))
    h = 1e-6
    for k in range(chain.n_joints):
        e = np.zeros(chain.n_joints)
        e[k] = h
        fd = (compiled_connection(packed, alpha + e) - compiled_connection(packed, alpha - e)) / (
            2 * h
        )
        np.testing.assert_allclose(dA[..., k], fd, atol=1e-7)
    assert np.abs(dA).max() > 1e-2  # a derivative that is not zero


def _small(**kw):
    return optimize_gait(
        purcell(1 / 3), order=2, starts=3, seed=1, max_iterations=40, length_unit="total", **kw
    )


def test_workers_give_the_serial_optimum_bit_for_bit():
    """The first stages on two worker processes, replayed in order, give the serial search's
    optimum, history and runs exactly (not merely close)."""
    one, two = _small(), _small(workers=2)
    assert np.array_equal(one.gait.cos, two.gait.cos)
    assert np.array_equal(one.gait.sin, two.gait.sin)
    assert np.array_equal(one.gait.offset, two.gait.offset)
    assert one.value == two.value
    assert one.history == two.history
    assert [(r["value"], r["stopped"]) for r in one.starts] == [
        (r["value"], r["stopped"]) for r in two.starts
    ]


def test_runs_stop_only_below_the_best_or_in_a_basin_already_found():
    """A run ends after its relaxed stage only where that stage's value (an upper bound of
    what tightening gives in its basin) is below the best feasible point so far, or where it
    ended in a loop an earlier run of the same kind (free or star-shaped) ended in."""
    res = optimize_gait(
        purcell(1 / 3), order=3, starts=6, seed=0, max_iterations=60, length_unit="total"
    )
    stopped = [r for r in res.starts if r["stopped"]]
    assert stopped  # the search does skip work
    for r in stopped:
        if r["stopped"] == "below_best":
            assert r["value"] < res.value * (1 + 1e-3)
        else:
            j = int(r["stopped"].removeprefix("same_as_start_"))
            assert j <= r["start"]
    assert res.value >= max(r["value"] for r in res.starts if r["feasible"]) * (1 - 1e-6)


def test_workers_in_a_script_without_a_main_guard_is_a_clear_error(tmp_path):
    """Worker processes import the calling script: one without ``if __name__ ==
    '__main__':`` gets a one-line GeoswimError that says so, not a broken pool."""
    script = tmp_path / "unguarded.py"
    script.write_text(
        textwrap.dedent(
            """
            from geoswim.kinematic.bodies import purcell
            from geoswim.kinematic.optimize import optimize_gait
            optimize_gait(purcell(1 / 3), order=1, starts=1, max_iterations=3, workers=2)
            """
        )
    )
    run = subprocess.run([sys.executable, str(script)], capture_output=True, text=True, timeout=300)
    assert run.returncode != 0
    assert "__name__ == '__main__'" in run.stderr
