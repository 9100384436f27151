# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
Which quantity a run conserves, and its relative drift since the start or a reset.

Without gravity gradient the inertial angular momentum ``H_N`` (6.7) is conserved unless an
external torque acts (the wheel torques and friction are internal). With gravity gradient the
rotating-frame (Jacobi) energy (6.138), (6.146) is, while no external torque acts, the wheels
are idle and no wheel has friction. The laws themselves are
:mod:`attitude_sim.dynamics.invariants`.
"""

from __future__ import annotations

import math
from typing import Any, TYPE_CHECKING

from attitude_sim.dynamics import invariants

if TYPE_CHECKING:
    from attitude_sim.engine.plant import Plant

JACOBI = 'jacobi_energy'
MOMENTUM = 'angular_momentum'
NONE = 'none'


def quantity(plant: Plant) -> str:
    """Return the quantity the plant conserves when no torque drives it (JACOBI or MOMENTUM)."""
    return JACOBI if plant.gravity_gradient else MOMENTUM


def conserved(plant: Plant, externally_driven: bool, wheels_driven: bool) -> str:
    """
    Return the name of the quantity conserved so far: JACOBI, MOMENTUM or NONE.

    ``externally_driven``: an external body torque has acted; ``wheels_driven``: a wheel motor
    torque has acted.
    """
    if externally_driven:
        return NONE
    name = quantity(plant)
    if name == JACOBI and (wheels_driven or plant.has_friction):
        # wheel torques and friction are internal: they change the energy, not H
        return NONE
    return name


def value(plant: Plant, t: float, y: list[float]) -> Any:
    """Return the conserved quantity's value at (t, y): H_N (N m s, a 3-tuple) or E (J)."""
    if quantity(plant) == JACOBI:
        return invariants.jacobi_energy(plant.model, plant.orbit, t, y)
    return invariants.angular_momentum_N(plant.model, y)


def scale(plant: Plant, t: float, y: list[float], v0: Any) -> float:
    """Return the scale of the relative drift: that of the Jacobi energy at (t, y), or |H_N|."""
    if quantity(plant) == JACOBI:
        return invariants.jacobi_energy_scale(plant.model, plant.orbit, t, y)
    return invariants.norm3(v0)


def drift(name: str, v: Any, v0: Any, s: float) -> float:
    """
    Return the relative drift ``|v - v0| / s`` of the quantity ``name`` (JACOBI or MOMENTUM).

    ``|v - v0|`` alone when the scale s is not positive.
    """
    if name == MOMENTUM:
        d = math.sqrt(sum((a - b) ** 2 for a, b in zip(v, v0)))
    else:
        d = abs(v - v0)
    return d / s if s > 0.0 else d
