"""Motion planning for the 3D swimmer (thesis Sec. 3.4.2-3.4.4): the averaged body frame,
calibrated rotation primitives, closed-loop reorientation (Algorithm 1), point-and-shoot and
waypoints."""

from __future__ import annotations

from .averaged import AveragedFrame, averaged_frame, r_des, rotation_between, screw_direction
from .library import Execution, PlanStep, PrimitiveLibrary, segment_poses
from .primitives import DESIGNED_GAITS, calibrate, default_library, design_rotation_gait
from .reorient import ReorientResult, attitude_error, plan_rotation, reorient

__all__ = [
    "DESIGNED_GAITS",
    "AveragedFrame",
    "Execution",
    "PlanStep",
    "PrimitiveLibrary",
    "ReorientResult",
    "attitude_error",
    "averaged_frame",
    "calibrate",
    "default_library",
    "design_rotation_gait",
    "plan_rotation",
    "r_des",
    "reorient",
    "rotation_between",
    "screw_direction",
    "segment_poses",
]
