# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
Command semantics, written once: validity, plausibility limits, latency, hold and timeout.

A valid command received at integrator step r becomes due at step ``r + L`` (L =
``command_latency / dt`` rounded to steps) and is then held (zero-order hold), the last one due
winning, until ``command_timeout`` T has passed since it started to act: it is in force at time
t while ``t - t_act < T - SLACK`` (T <= 0: no timeout). ``t_act`` is the time of its receipt
without latency, else of the step at which it was taken up (the first step, or with DOP853 the
first period start, at or after it was due). Without a command in force the input is zero.

The engine (:class:`attitude_sim.engine.Simulator`, step by step), the checker's replay of a
recording (:class:`attitude_sim.check.laws.Inputs`) and :mod:`attitude_sim.testing` all ask
:class:`Schedule`; the delayed commands of both the engine and the replay go through
:func:`take_due`.
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass
import math
from typing import Any, Optional, Sequence, TypeVar

WHEEL = 'wheel_torque_cmd'
BODY = 'body_torque_cmd'
MTQ = 'magnetorquer_cmd'
"""The names of the commands (their topics)."""

Pending = tuple[int, str, tuple[float, ...]]
"""A delayed command: ``(due step, name, value)`` (:meth:`Schedule.due`, WHEEL, BODY or MTQ)."""

_Entry = TypeVar('_Entry', bound=tuple[Any, ...])

SLACK = 1e-9
"""s: a command times out at ``t - t_act >= T - SLACK``, so that the step at ``t_act + T``
counts as timed out whatever the rounding of the two times (steps are far longer than SLACK)."""

MAX_ROTATION_PER_STEP = 0.5
"""
rad: the largest rotation per RK4 step that commands may drive the motion to.

The resolved-rate bound is omega_max = MAX_ROTATION_PER_STEP / dt, applied to |omega^{B/N}|
and to |H| / J_min: the body rate and the fastest nutation the total angular momentum H
(wheels, slug, rotor included) can drive (RK4 is stable up to about 2.8 rad per step
on a rotation, accurate far below). J_min: the smallest principal moment of ``inertia``, kg m^2.
Plausibility limits derived from it: a body torque command with |tau| > J_min omega_max / dt,
and a wheel command |u_i| above the same bound on a wheel without ``wheels.max_torque`` (its
reaction on the body), is rejected on arrival: applied for one step from rest it would already
spin the body past omega_max.
"""


class CommandRejected(ValueError):
    """A command that cannot be applied; the state is unchanged."""


@dataclass(frozen=True)
class Schedule:
    """
    When a command acts and for how long: ``dt`` (s), ``latency_steps`` L, ``timeout`` T (s).

    ``timeout`` <= 0 means none: a command is held until the next one.
    """

    dt: float
    latency_steps: int = 0
    timeout: float = 0.0

    @classmethod
    def of(cls, config: Any) -> 'Schedule':
        """Return the schedule of a configuration (``dt``, ``command_latency``, timeout)."""
        return cls(config.dt, int(round(config.command_latency / config.dt)),
                   config.command_timeout)

    def step_of(self, t: float) -> int:
        """Return the integrator step nearest to the time t (s)."""
        return int(round(t / self.dt))

    def due(self, received: int) -> int:
        """Return the step from which a command received at step ``received`` may act."""
        return received + self.latency_steps

    def since(self, received: int, taken: int) -> float:
        """
        Return ``t_act`` (s), the time its timeout counts from, of a command taken up at a step.

        ``received``: the step of its receipt; ``taken``: the step at which it became the held
        one (equal to ``received`` without latency, as the engine takes it up at once).
        """
        return (taken if self.latency_steps else received) * self.dt

    def in_force(self, t: float, since: Optional[float]) -> bool:
        """Tell whether a command that acts from ``since`` (s; None: none) still acts at t."""
        if since is None:
            return False
        timeout = self.timeout
        return not (timeout > 0.0 and t - since >= timeout - SLACK)

    def held(self, value: tuple[float, ...], since: Optional[float], t: float,
             zero: tuple[float, ...]) -> tuple[float, ...]:
        """Return ``value`` if the command acting from ``since`` is in force at t, else zero."""
        # :meth:`in_force` written out: called for each command at every step
        if since is None:
            return zero
        timeout = self.timeout
        return zero if timeout > 0.0 and t - since >= timeout - SLACK else value

    def may_time_out(self, since: Optional[float], t: float, end: float) -> bool:
        """
        Tell whether a command acting from ``since`` may time out at a step in ``[t, end)``.

        True when ``t - since < T <= end - since``: whenever :meth:`held` changes from the
        command to zero at a step in the interval (steps are longer than SLACK), and in a few
        cases within SLACK of the timeout where it does not.
        """
        timeout = self.timeout
        return (timeout > 0.0 and since is not None and t - since < timeout
                and end - since >= timeout)


def take_due(pending: deque[_Entry], step: int) -> list[_Entry]:
    """
    Remove and return the entries of ``pending`` due at ``step``, in order of receipt.

    ``pending``: a deque of tuples whose first item is the due step (:meth:`Schedule.due`),
    in order of receipt (so of due step); the last entry returned is the one to hold.
    """
    out = []
    while pending and pending[0][0] <= step:
        out.append(pending.popleft())
    return out


def finite(values: Sequence[float], n: int, what: str) -> tuple[float, ...]:
    """Return ``values`` as n floats; CommandRejected if the length or a value is bad."""
    vals = list(values)
    if len(vals) != n:
        raise CommandRejected(f'{what} has {len(vals)} elements, expected {n}')
    for x in vals:
        if not math.isfinite(x):
            raise CommandRejected(f'{what} contains a non-finite value ({x})')
    return tuple(float(x) for x in vals)


def wheel_command(values: Sequence[float], wheels: Sequence[Any],
                  limit: float) -> tuple[float, ...]:
    """
    Return a valid ``wheel_torque_cmd`` (N m per wheel) as floats, or raise CommandRejected.

    Invalid: wrong length, not finite, or ``|u_i| > limit`` (N m, the plausibility limit) on a
    wheel without ``max_torque`` (a wheel with one clamps the command instead).
    """
    u = finite(values, len(wheels), 'wheel_torque_cmd')
    for x, w in zip(u, wheels):
        if not w.max_torque > 0.0 and abs(x) > limit:
            raise CommandRejected(
                f'wheel_torque_cmd {w.name} = {x:.6g} N m exceeds the plausibility limit '
                f'{limit:.6g} N m (J_min {MAX_ROTATION_PER_STEP} rad / dt^2; no max_torque)')
    return u


def body_torque_command(values: Sequence[float], limit: float) -> tuple[float, ...]:
    """Return a valid ``body_torque_cmd`` (N m, body axes), or raise CommandRejected."""
    tau = finite(values, 3, 'body_torque_cmd')
    if math.hypot(*tau) > limit:
        raise CommandRejected(
            f'body_torque_cmd |tau| = {math.hypot(*tau):.6g} N m exceeds the plausibility '
            f'limit {limit:.6g} N m (J_min {MAX_ROTATION_PER_STEP} rad / dt^2)')
    return tau
