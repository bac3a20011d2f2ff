"""Magneto-elastic swimmers driven by uniform (or gradient) magnetic fields (thesis Ch. 4).

Model (:class:`MagneticChain`), field inputs (:mod:`.fields`), compiled batch integration
(:func:`integrate_batch`), simulation (:func:`simulate`) and analyses (sweeps, limit cycles,
Tables 4.2-4.5, paths, turning-time calibration).  See ``docs/magnetic.md``.
"""

from __future__ import annotations

from .analysis import (
    PRINTED_TABLES,
    LimitCycle,
    basin,
    displacement_per_cycle,
    floquet_vs_ratio,
    frequency_sweep,
    limit_cycle,
    make_input,
    poincare_map,
    regenerate_tables,
    steady_displacement,
)
from .dynamics import NonUniformField, control_affine, rates
from .fields import (
    FunctionField,
    Harmonic,
    LinearGradientField,
    Rotated,
    Switching,
    UniformField,
    constant,
    rotate,
    sinusoid,
    u_circle,
    u_trans,
)
from .integrate import integrate_batch, solve_ivp_reference
from .model import TABLE_4_1, Cargo, MagneticChain, NondimChain
from .paths import PathResult, circle, follow_waypoints, rectangle
from .simulate import Trajectory, simulate, simulate_batch
from .turning import (
    calibrate_ratios,
    moment_from_turning_time,
    turning_time,
    turning_time_curve,
)

__all__ = [
    "PRINTED_TABLES", "TABLE_4_1", "Cargo", "FunctionField", "Harmonic", "LimitCycle",
    "LinearGradientField", "MagneticChain", "NonUniformField", "NondimChain", "PathResult",
    "Rotated", "Switching", "Trajectory", "UniformField", "basin", "calibrate_ratios",
    "circle", "constant", "control_affine", "displacement_per_cycle", "floquet_vs_ratio",
    "follow_waypoints", "frequency_sweep", "integrate_batch", "limit_cycle", "make_input",
    "moment_from_turning_time", "poincare_map", "rates", "rectangle", "regenerate_tables",
    "rotate", "simulate", "simulate_batch", "sinusoid", "solve_ivp_reference",
    "steady_displacement", "turning_time", "turning_time_curve", "u_circle", "u_trans",
]
