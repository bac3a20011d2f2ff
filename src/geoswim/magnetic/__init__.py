"""Magneto-elastic swimmers driven by uniform (or gradient) magnetic fields (thesis Ch. 4)."""

from __future__ import annotations

from .model import TABLE_4_1, Cargo, MagneticChain, NondimChain

__all__ = ["TABLE_4_1", "Cargo", "MagneticChain", "NondimChain"]
