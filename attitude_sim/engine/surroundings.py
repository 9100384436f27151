# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
The environment as the engine sees it: the surroundings and the disturbance torques of a state.

:class:`Effects` evaluates, for a state at time t, the
:class:`~attitude_sim.environment.model.Surroundings` and every
:class:`~attitude_sim.environment.torque_terms.TorqueTerm` of the configuration at that state's
attitude (:class:`EnvironmentState`). The simulator holds their sum over the publish period
that starts at t (a zero-order hold, like a command: docs/environment.md#how-often); the node
publishes the same numbers; the checker recomputes them from the recorded samples with
:func:`evaluate`.
"""

from __future__ import annotations

import math
from typing import Any, NamedTuple, Optional, Sequence

from attitude_sim.environment.model import Environment, Surroundings, Vector3
from attitude_sim.environment.torque_terms import terms_of, torques_B, TorqueTerm
from attitude_sim.kinematics import quaternion as quat


class EnvironmentState(NamedTuple):
    """
    The environment at one instant and attitude.

    ``s``: the surroundings (ECI); ``q_NB``: the attitude they were seen at; ``tau_B``: the sum
    of the disturbance torques (N m, body axes); ``names``, ``terms``: each term's name and
    torque, in summation order.
    """

    s: Surroundings
    q_NB: tuple[float, ...]
    tau_B: Vector3
    names: tuple[str, ...]
    terms: tuple[Vector3, ...]

    @property
    def B_B(self) -> Vector3:
        """Return the geomagnetic field in body axes (T)."""
        return quat.rotate_inverse(self.q_NB, self.s.B_N)

    @property
    def sun_B(self) -> Vector3:
        """Return the unit vector from the spacecraft to the Sun, body axes."""
        d = quat.rotate_inverse(self.q_NB, self.s.sun_from_spacecraft_N)
        n = math.sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2])
        return (d[0] / n, d[1] / n, d[2] / n)


def evaluate(environment: Environment, terms: Sequence[TorqueTerm], t: float,
             q_NB: Sequence[float]) -> EnvironmentState:
    """Return the environment at time t (s) and attitude q_NB: surroundings and torques."""
    s = environment.at(t)
    total, each = torques_B(terms, s, q_NB)
    return EnvironmentState(s, tuple(q_NB), total, tuple(term.name for term in terms), each)


class Effects:
    """The environment of a configuration, evaluated for the simulator's states (cached)."""

    def __init__(self, config: Any, q_slice: slice) -> None:
        self.environment = Environment(config.environment, config.orbit)
        self.terms = terms_of(config.environment)
        self.has_torques = bool(self.terms)
        self._q = q_slice
        self._last: Optional[tuple[float, list[float], EnvironmentState]] = None

    def state(self, t: float, y: list[float]) -> EnvironmentState:
        """Return the environment of the state y at time t (the last one is remembered)."""
        last = self._last
        if last is not None and last[0] == t and last[1] is y:
            return last[2]
        out = evaluate(self.environment, self.terms, t, y[self._q])
        self._last = (t, y, out)
        return out
