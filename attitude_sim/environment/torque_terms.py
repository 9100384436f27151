# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
The disturbance torques as terms of the one external-torque law, behind one small interface.

A :class:`TorqueTerm` gives its torque about the centre of mass in body axes (N m) from the
:class:`~attitude_sim.environment.model.Surroundings` at an instant and the attitude q_NB; the
laws are those of :mod:`attitude_sim.environment.disturbances`, called, not copied. The terms
of a configuration (:func:`terms_of`, in :data:`TERMS` order) are what the engine adds to the
external torque and what the checker recomputes from a recording. A new disturbance is a new
subclass entered in :data:`TERMS`.

The external torque on the body is then ``tau_B = body_torque + body_torque_cmd +
sum_terms + M_gg`` (gravity gradient (6.146) inside the equations of motion, the terms held
over a publish period: docs/environment.md#how-often).
"""

from __future__ import annotations

import abc
from typing import ClassVar, Optional, Sequence

from attitude_sim.environment import disturbances
from attitude_sim.environment.model import EnvironmentConfig, Surroundings, Vector3
from attitude_sim.kinematics import quaternion as quat


class TorqueTerm(abc.ABC):
    """One disturbance torque: ``name`` (its key on ``environment/torques``) and the law."""

    name: ClassVar[str]

    @classmethod
    @abc.abstractmethod
    def of(cls, config: EnvironmentConfig) -> Optional[TorqueTerm]:
        """Return the term of a configuration, or None where it does not act."""

    @abc.abstractmethod
    def torque_B(self, s: Surroundings, q_NB: Sequence[float]) -> Vector3:
        """Return the torque (N m, body axes) in the surroundings s at attitude q_NB."""


class ResidualDipole(TorqueTerm):
    """``m_B x B_B``: the spacecraft's residual magnetic dipole in the geomagnetic field."""

    name = 'residual_dipole'

    def __init__(self, m_B: Vector3) -> None:
        self.m_B = m_B

    @classmethod
    def of(cls, config: EnvironmentConfig) -> Optional[ResidualDipole]:
        """Act when ``disturbances.residual_dipole`` is not zero."""
        return cls(config.residual_dipole) if any(config.residual_dipole) else None

    def torque_B(self, s: Surroundings, q_NB: Sequence[float]) -> Vector3:
        """Return ``m_B x R(q_NB)^T B_N``."""
        return disturbances.magnetic_dipole_torque(self.m_B, quat.rotate_inverse(q_NB, s.B_N))


class FacetDrag(TorqueTerm):
    """Aerodynamic drag on the plates, the air co-rotating with the Earth (or at rest)."""

    name = 'drag'

    def __init__(self, plates: tuple[disturbances.Plate, ...], corotating: bool) -> None:
        self.plates = plates
        self.corotating = corotating

    @classmethod
    def of(cls, config: EnvironmentConfig) -> Optional[FacetDrag]:
        """Act when ``disturbances.drag`` is true."""
        return cls(config.plates, config.corotating) if config.drag else None

    def torque_B(self, s: Surroundings, q_NB: Sequence[float]) -> Vector3:
        """Return the drag torque of the air-relative velocity rotated into body axes."""
        v_N = disturbances.air_relative_velocity_N(s.r_N, s.v_N, self.corotating)
        return disturbances.facet_drag(self.plates, s.rho, quat.rotate_inverse(q_NB, v_N))[1]


class FacetSrp(TorqueTerm):
    """Solar radiation pressure on the plates, scaled by the lit fraction ``1 - shadow``."""

    name = 'srp'

    def __init__(self, plates: tuple[disturbances.Plate, ...]) -> None:
        self.plates = plates

    @classmethod
    def of(cls, config: EnvironmentConfig) -> Optional[FacetSrp]:
        """Act when ``disturbances.srp`` is true."""
        return cls(config.plates) if config.srp else None

    def torque_B(self, s: Surroundings, q_NB: Sequence[float]) -> Vector3:
        """Return the SRP torque; zero in the umbra."""
        nu = 1.0 - s.shadow
        if nu <= 0.0:
            return (0.0, 0.0, 0.0)
        s_B = quat.rotate_inverse(q_NB, s.sun_from_spacecraft_N)
        return disturbances.facet_srp(self.plates, s_B, nu)[1]


TERMS: tuple[type[TorqueTerm], ...] = (ResidualDipole, FacetDrag, FacetSrp)
"""Every disturbance term, in the order they are summed and published."""


def terms_of(config: EnvironmentConfig) -> tuple[TorqueTerm, ...]:
    """Return the terms that act in a configuration, in :data:`TERMS` order."""
    out = []
    for cls in TERMS:
        term = cls.of(config)
        if term is not None:
            out.append(term)
    return tuple(out)


def torques_B(terms: Sequence[TorqueTerm], s: Surroundings,
              q_NB: Sequence[float]) -> tuple[Vector3, tuple[Vector3, ...]]:
    """Return ``(sum, per term)`` of the terms' torques (N m, body axes), summed in order."""
    each = tuple(term.torque_B(s, q_NB) for term in terms)
    x = y = z = 0.0
    for t in each:
        x, y, z = x + t[0], y + t[1], z + t[2]
    return (x, y, z), each
