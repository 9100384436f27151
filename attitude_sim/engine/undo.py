# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
Undoing a publish period that commands drove past the plausibility bound, or that failed.

:meth:`attitude_sim.engine.Simulator.advance_period` takes a :class:`Snapshot` before the
period, names the commands in force over it (:func:`culprits`), and after it asks
:func:`plausible`; a period that is not, or that raised one of :data:`STEP_FAILURES`, is put
back from the snapshot and run again without the culprits (:func:`without`).
"""

from __future__ import annotations

import math
from typing import Any, Callable, NamedTuple, Optional

from attitude_sim.dynamics.integrators import IntegrationError
from attitude_sim.engine.commands import BODY, MTQ, Pending

STEP_FAILURES = (IntegrationError, OverflowError, ValueError, ZeroDivisionError)
"""What a step of a state driven out of range raises."""


class Snapshot(NamedTuple):
    """
    What a publish period may change, taken before it: state, time, commands, outputs, noise.

    The steppers return new state lists (the old one is never modified), so ``y`` is kept
    as is. ``pending``: the delayed commands as a tuple; ``rng_state``: the torque-noise
    stream's state (None without one), so that a rerun draws the same noise. A named tuple:
    taken every period, it is built at the cost of a tuple (a frozen dataclass costs 3 us).
    """

    y: list[float]
    steps: int
    u_applied: tuple[float, ...]
    saturated: tuple[bool, ...]
    externally_driven: bool
    wheels_driven: bool
    u_cmd: tuple[float, ...]
    u_cmd_time: Optional[float]
    tau_cmd: tuple[float, ...]
    tau_cmd_time: Optional[float]
    pending: tuple[Pending, ...]
    rng_state: Any
    m_cmd: tuple[float, ...]
    m_cmd_time: Optional[float]
    m_applied: tuple[float, ...]

    @classmethod
    def take(cls, sim: Any) -> Snapshot:
        """Return the snapshot of a :class:`~attitude_sim.engine.Simulator` now."""
        rng = sim._torque_rng
        return tuple.__new__(cls, (  # the fields in order, without the keyword constructor
            sim.y, sim.steps, sim.u_applied, sim.saturated, sim._externally_driven,
            sim._wheels_driven, sim.u_cmd, sim.u_cmd_time, sim.tau_cmd, sim.tau_cmd_time,
            tuple(sim._pending) if sim._pending else (),
            rng.bit_generator.state if rng is not None else None,
            sim.m_cmd, sim.m_cmd_time, sim.m_applied))

    def restore(self, sim: Any) -> None:
        """Put the simulator back as it was when the snapshot was taken."""
        sim.y, sim.steps = self.y, self.steps
        sim.u_applied, sim.saturated = self.u_applied, self.saturated
        sim._externally_driven, sim._wheels_driven = self.externally_driven, self.wheels_driven
        sim.u_cmd, sim.u_cmd_time = self.u_cmd, self.u_cmd_time
        sim.tau_cmd, sim.tau_cmd_time = self.tau_cmd, self.tau_cmd_time
        sim.m_cmd, sim.m_cmd_time, sim.m_applied = self.m_cmd, self.m_cmd_time, self.m_applied
        sim._pending.clear()
        sim._pending.extend(self.pending)
        if self.rng_state is not None:
            sim._torque_rng.bit_generator.state = self.rng_state


def culprits(held: list[str], pending: tuple[Pending, ...], end: int) -> list[str]:
    """
    Return the names of the commands in force over a period that ends at step ``end``.

    ``held``: the names of the commands held now with a nonzero value; ``pending``: the
    delayed commands ``(due step, name, value)``; one due before ``end`` starts acting within
    the period (``command_latency``).
    """
    out = list(held)
    for due, name, _ in pending:
        if due < end and name not in out:
            out.append(name)
    return out


def without(pending: tuple[Pending, ...], culprits: list[str], end: int) -> list[Pending]:
    """Return the delayed commands less those of the culprits due before step ``end``."""
    return [p for p in pending if not (p[0] < end and p[1] in culprits)]


def plausible(y: list[float], y0: list[float], culprits: list[str], omega_max: float,
              rate: slice, momentum_rate: Callable[[list[float]], float]) -> bool:
    """
    Tell whether a period from y0 to y is acceptable.

    Not if y is not finite; with commands in force (``culprits``), not if ``|omega|``
    (``y[rate]``, rad/s) or, with a body torque or the magnetorquers among them (external
    torques), ``momentum_rate(y)`` exceeds ``omega_max`` and is higher than at y0.
    """
    # one sum instead of a test per entry: NaN and +-Inf propagate into it (a finite sum
    # beyond 1.8e308 also counts, from a state that is garbage anyway)
    if not math.isfinite(sum(y)):
        return False
    if not culprits:
        return True
    w = math.hypot(*y[rate])
    if w > omega_max and w > math.hypot(*y0[rate]):
        return False
    # wheel torques are internal: only an external torque changes H
    if BODY in culprits or MTQ in culprits:
        h = momentum_rate(y)
        if h > omega_max and h > momentum_rate(y0):
            return False
    return True
