"""Gaits as servo programmes for the 3D swimmer robot (Sec. 3.5).

The robot's two micro-servos are driven by PWM from an ESP8266 whose app takes, per servo, an
offset, an amplitude, a frequency and a number of cycles.  :func:`servo_program` turns a gait
(in the swimmer's shape variables) into

* per-servo angles relative to each servo's straight position (the chain's joint offsets),
  sampled at ``rate`` Hz, and the pulse widths for a servo with a linear angle-to-pulse map;
* for first-order (sinusoidal) gaits, the app's parameters per servo: offset, amplitude,
  frequency and phase, exactly representing the gait.

Angles outside the servo's travel are refused.
"""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from geoswim.core.errors import GeoswimError
from geoswim.core.files import atomic_path
from geoswim.core.validate import integer, positive
from geoswim.gaits import FourierGait
from geoswim.kinematic.bodies import LinkChain

__all__ = ["ServoProgram", "servo_program"]

Array = NDArray[np.float64]


@dataclass(frozen=True)
class ServoProgram:
    """Sampled joint angles from straight [deg], pulse widths [us], sinusoid parameters when
    the gait is first order, and where each servo's neutral sits."""

    t: Array
    angles_deg: Array
    pulse_us: Array
    sinusoids: list[dict] | None
    mount_deg: Array  # joint angle (from straight) at each servo's neutral pulse

    def write_csv(self, path: str | Path) -> None:
        """Write the programme as CSV: time, every servo's angle [deg], every servo's pulse [us]."""
        n = self.angles_deg.shape[1]
        with atomic_path(path) as tmp, open(tmp, "w", newline="", encoding="utf-8") as fh:
            w = csv.writer(fh)
            w.writerow(
                [
                    "t",
                    *[f"angle{j + 1}_deg" for j in range(n)],
                    *[f"pulse{j + 1}_us" for j in range(n)],
                ]
            )
            for k in range(self.t.size):
                w.writerow(
                    [
                        f"{self.t[k]:.6f}",
                        *[f"{a:.4f}" for a in self.angles_deg[k]],
                        *[f"{p:.1f}" for p in self.pulse_us[k]],
                    ]
                )


def servo_program(
    chain: LinkChain,
    gait: FourierGait,
    *,
    cycles: int = 1,
    rate: float = 100.0,
    travel_deg: float = 180.0,
    pulse_range_us: tuple[float, float] = (500.0, 2500.0),
    neutral: str = "gait",
) -> ServoProgram:
    """Servo angles and pulses for ``cycles`` periods of ``gait``, sampled at ``rate`` Hz.

    A servo's angle is the joint rotation ``alpha_j - offset_j`` in degrees (0 = straight).
    The servo horn is mounted with its neutral (centre pulse) at the gait's mean shape
    (``neutral="gait"``, so that a +-90 deg servo can run a gait centred 60 deg from straight)
    or at the straight shape (``neutral="straight"``); ``pulse_range_us`` spans
    ``travel_deg``."""
    if gait.n != chain.n_joints:
        raise GeoswimError(
            f"gait has {gait.n} shape variables, {chain.name} has {chain.n_joints} joints"
        )
    rate = positive("rate", rate)
    cycles = integer("cycles", cycles, minimum=1)
    n = round(cycles * gait.period * rate)
    t = np.arange(n + 1) / rate
    if neutral not in ("gait", "straight"):
        raise GeoswimError(f"neutral must be 'gait' or 'straight', got {neutral!r}")
    ang = np.degrees(gait.alpha(t) - chain.offsets)
    mount = np.degrees(gait.offset - chain.offsets) if neutral == "gait" else np.zeros(gait.n)
    horn = ang - mount
    if np.any(np.abs(horn) > travel_deg / 2):
        j = int(np.argmax(np.abs(horn).max(0)))
        raise GeoswimError(
            f"servo {j + 1} would turn {np.abs(horn[:, j]).max():.1f} deg from "
            f"its neutral, beyond its +-{travel_deg / 2:g} deg travel"
        )
    lo, hi = pulse_range_us
    pulse = (lo + hi) / 2 + horn * (hi - lo) / travel_deg
    sins = None
    if gait.order == 1:
        sins = []
        for j in range(gait.n):
            a, b = gait.cos[j, 0], gait.sin[j, 0]
            # a cos wt + b sin wt = A sin(wt + phase)
            sins.append(
                {
                    "servo": j + 1,
                    "offset_deg": math.degrees(gait.offset[j] - chain.offsets[j]),
                    "amplitude_deg": math.degrees(math.hypot(a, b)),
                    "frequency_hz": 1.0 / gait.period,
                    "phase_deg": math.degrees(math.atan2(a, b)),
                    "cycles": int(cycles),
                }
            )
    return ServoProgram(t, ang, pulse, sins, mount)
