"""CLI command of gait optimisation: ``optimize-gait``."""

from __future__ import annotations

import math
from pathlib import Path

import typer

from geoswim.cli._common import emit_json, length_unit_option, output_path, print_fields
from geoswim.cli._core import DRAG, LINK, RATIO, SWIMMER, drag_options, load_swimmer
from geoswim.core.errors import GeoswimError
from geoswim.core.validate import choice

__all__ = ["register"]


def _tolerance(name: str, value: float | None) -> float | None:
    if value is None:
        return None
    if math.isnan(value) or value <= 0:
        raise GeoswimError(f"{name} must be positive (or inf for no bound), got {value}")
    return value


def register(app: typer.Typer, magnetic_app: typer.Typer) -> None:
    @app.command("optimize-gait")
    @drag_options
    def optimize_cmd(
        swimmer: str = SWIMMER,
        objective: str = typer.Option(
            "displacement",
            "--objective",
            help="displacement (net motion per cycle along DIRECTION) or efficiency "
            "(that motion over the metric path length)",
        ),
        direction: str = typer.Option(
            "x",
            "--direction",
            help="x, y, theta (planar) or x, y, z, theta_x, theta_y, theta_z (spatial)",
        ),
        order: int = typer.Option(4, "--order", help="Fourier harmonics (spline: 2N+1 points)"),
        basis: str = typer.Option("fourier", "--basis", help="fourier or spline"),
        starts: int = typer.Option(8, "--starts", help="seeded random starts"),
        seed: int = typer.Option(0, "--seed", help="seed of the starts"),
        workers: int = typer.Option(
            1,
            "--workers",
            help="processes for the runs' first stages (the same optimum, to the last bit, "
            "for every count; 2 on a 2-core machine)",
        ),
        max_rotation: float | None = typer.Option(
            None,
            "--max-rotation",
            help="bound on the rotation per cycle other than the objective's [rad] "
            "(1e-3 by default for translation objectives and spatial rotations, inf for none)",
        ),
        max_translation: float | None = typer.Option(
            None,
            "--max-translation",
            help="bound on the translation per cycle other than the objective's, in the mean "
            "frame [length unit]: for translation objectives the drift perpendicular to "
            "DIRECTION (1e-3 by default for translation objectives and spatial rotations, "
            "inf for none)",
        ),
        joint_limits: tuple[float, float] | None = typer.Option(
            None,
            "--joint-limits",
            metavar="LO HI",
            help="every joint within [LO, HI] rad (default: pi - 0.2 either side of the "
            "straight shape); per-joint limits: joint_limits in the swimmer TOML",
        ),
        length_unit: str = typer.Option(
            "link", "--length-unit", help="'link' (reference link) or 'total' (whole swimmer)"
        ),
        link_length: float = LINK,
        drag_ratio: float = RATIO,
        drag: str = DRAG,
        out: Path = typer.Option(..., "--out", help="gait TOML file to write"),
        json_out: bool = typer.Option(False, "--json", help="print JSON"),
    ) -> None:
        """Optimise a gait (exact gradients, seeded starts) and write it as a gait file that
        simulate --gait-file and evaluate-gait read; prints the fields evaluate-gait --frame
        mean --direction DIRECTION prints for that file, plus the optimiser's (objective_value,
        active constraints, ...) and "gait_file"."""

        from geoswim.gaits import save_gait
        from geoswim.kinematic.optimize import optimize_gait
        from geoswim.kinematic.optimize.search import MAX_WORKERS

        objective = choice("--objective", objective, ("displacement", "efficiency"))
        basis = choice("--basis", basis, ("fourier", "spline"))
        unit = length_unit_option(length_unit)
        if order < 1:
            raise GeoswimError(f"--order must be at least 1, got {order}")
        if starts < 1:
            raise GeoswimError(f"--starts must be at least 1, got {starts}")
        if seed < 0:
            raise GeoswimError(f"--seed must be >= 0, got {seed}")
        if not 1 <= workers <= MAX_WORKERS:
            raise GeoswimError(f"--workers must be between 1 and {MAX_WORKERS}, got {workers}")
        if joint_limits is not None:
            lo, hi = joint_limits
            if not (math.isfinite(lo) and math.isfinite(hi) and lo < hi):
                raise GeoswimError(
                    f"--joint-limits LO HI: LO must be below HI (both finite), got {lo} {hi}"
                )
        rot = _tolerance("--max-rotation", max_rotation)
        trans = _tolerance("--max-translation", max_translation)
        output_path("--out", out, (".toml",))
        chain = load_swimmer(swimmer, link_length, drag_ratio, drag)
        from geoswim.kinematic.optimize import directions

        choice("--direction", direction, directions(chain))
        res = optimize_gait(
            chain,
            objective=objective,
            direction=direction,
            order=order,
            basis=basis,
            starts=starts,
            seed=seed,
            max_rotation=rot,
            max_translation=trans,
            joint_limits=None if joint_limits is None else [joint_limits] * chain.n_joints,
            length_unit=unit,
            workers=workers,
        )
        save_gait(res.gait, out)
        summary = {**res.summary(), "gait_file": str(out)}
        if json_out:
            emit_json(summary)
        else:
            print_fields(summary)
