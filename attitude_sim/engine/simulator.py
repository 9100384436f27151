# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
The Simulator: one spacecraft's state and simulated time, stepped with the held commands.

It composes the plant (:mod:`.plant`: model, layout, how commands act), the command semantics
(:mod:`.commands`), the sensor schedule (:mod:`.sensing`), the undoing of implausible periods
(:mod:`.undo`), the conserved quantity (:mod:`.conservation`) and the published quantities
(:mod:`.outputs`). Simulated time advances only in integrator steps (``t = k dt``).
"""

from __future__ import annotations

import collections
import math
from typing import Any, Optional, Sequence

from attitude_sim.dynamics import integrators, sensors
from attitude_sim.dynamics.integrators import IntegrationError
from attitude_sim.engine import commands, conservation, undo
from attitude_sim.engine.commands import (BODY, CommandRejected, MAX_ROTATION_PER_STEP, MTQ,
                                          Pending, WHEEL)
from attitude_sim.engine.magnetorquers import MagnetometerSensor, Rods
from attitude_sim.engine.outputs import published, Sample
from attitude_sim.engine.plant import Inputs, plant_of
from attitude_sim.engine.sensing import Sensors
from attitude_sim.engine.surroundings import Effects, EnvironmentState
import numpy as np

_ZERO3 = (0.0, 0.0, 0.0)


class Simulator:
    """
    One spacecraft: plant, state, time, held commands (zero-order hold), limits.

    ``plant``: the :class:`~attitude_sim.engine.plant.Plant` of the configuration; ``model``,
    ``layout``, ``kind``, ``n_wheels``, ``wheel_names``: its dynamics model, state layout,
    model kind and wheels. ``u_cmd``, ``tau_cmd``: the held wheel and body torque commands,
    acting from ``u_cmd_time``, ``tau_cmd_time`` (s; None: no command). ``rods``: the
    magnetorquers (:class:`~attitude_sim.engine.magnetorquers.Rods`, None without), ``m_cmd``
    their held command from ``m_cmd_time``, ``m_applied`` the dipoles that acted at the last
    integrator step (A m^2, through ``max_dipole``).
    """

    def __init__(self, config: Any) -> None:
        self.config = config
        self.orbit = config.orbit
        self.plant = plant_of(config)
        self.model = self.plant.model
        self.kind = self.plant.kind
        # which state entries hold what (q_NB, omega_BN_B, h_W, ...)
        self.layout = self.plant.layout
        # the plant's fused RK4 step, or None: integrators.rk4_step on model.rhs
        self._fast_step = self.plant.make_step()
        self.n_wheels = self.plant.n_wheels
        self.wheel_names = self.plant.wheel_names
        self.steps = 0
        self.resets = 0
        self.schedule = commands.Schedule.of(config)
        # delayed commands (due step, name, value)
        self._pending: collections.deque[Pending] = collections.deque()
        self.u_cmd = (0.0,) * self.n_wheels
        self.u_cmd_time: Optional[float] = None
        self.tau_cmd: tuple[float, ...] = _ZERO3
        self.tau_cmd_time: Optional[float] = None
        self._zero_u = self.plant.zero_u
        self.u_applied = self._zero_u
        self.saturated = self.plant.no_sat
        self._externally_driven = any(config.body_torque)
        self._wheels_driven = False
        # the space environment (with an epoch) and its disturbance torques, held per period
        env = config.environment
        self.effects = Effects(config, self.layout.q_NB) if env.enabled else None
        self._disturbed = self.effects is not None and self.effects.has_torques
        self.tau_env: tuple[float, ...] = _ZERO3
        self.sensors = Sensors(config, self.n_wheels)
        self._sensor_models = self.sensors.models
        sc = config.sensors
        # the magnetorquers, held like the body torque command, in the field of the period's
        # start (self._B_held, T, body axes); the magnetometer
        self.rods = Rods(config.magnetorquers) if config.magnetorquers else None
        self.m_cmd: tuple[float, ...] = () if self.rods is None else self.rods.zero
        self.m_cmd_time: Optional[float] = None
        self.m_applied = self.m_cmd
        self._B_held: tuple[float, ...] = _ZERO3
        self.magnetometer = (MagnetometerSensor(config, sc.seed if sc is not None else 0,
                                                len(config.magnetorquers))
                             if config.magnetometer is not None else None)
        self._torque_noise = tuple(w.torque_noise for w in config.wheels)
        self._torque_rng = (sensors.stream(sc.seed if sc is not None else 0,
                                           'wheels.torque_noise')
                            if any(self._torque_noise) else None)
        self.y = self.initial_state(0.0)
        if self.rods is not None and self.effects is not None:
            self._B_held = self.effects.state(self.t, self.y).B_B
        self._restart_invariant()
        # plausibility limits (MAX_ROTATION_PER_STEP) and the periods undone because of them
        self.omega_max = MAX_ROTATION_PER_STEP / config.dt
        self._j_min = _smallest_principal_moment(config.inertia)
        self.command_torque_limit = self._j_min * self.omega_max / config.dt
        self.rejected_periods = 0
        self.last_rejection = ''

    @property
    def t(self) -> float:
        """Return the simulated time, s (integer steps times dt: no accumulated round-off)."""
        return self.steps * self.config.dt

    # --- state ---------------------------------------------------------------------------

    def initial_state(self, t: float) -> list[float]:
        """State from the initial.* parameters, with LVLH evaluated at time t."""
        return self.plant.initial_state(t, self.config)

    def reset(self, config: Any = None) -> None:
        """
        Back to the initial state (attitude relative to LVLH at the current time).

        Simulated time keeps running (a ROS clock must not jump back); commands are cleared.
        ``config``: a configuration that differs from the current one in ``initial_*`` only
        (run-time ``initial.*`` parameters); its initial state is applied and kept.
        """
        if config is not None:
            self.config = config
        self.y = self.initial_state(self.t)
        self.u_cmd = (0.0,) * self.n_wheels
        self.u_cmd_time = None
        self.tau_cmd = _ZERO3
        self.tau_cmd_time = None
        if self.rods is not None:
            self.m_cmd = self.m_applied = self.rods.zero
            self.m_cmd_time = None
        self.resets += 1
        self._pending.clear()
        self.sensors.reset()
        self._externally_driven = any(self.config.body_torque)
        self._wheels_driven = False
        self._restart_invariant()

    # --- commands ------------------------------------------------------------------------

    def set_wheel_command(self, values: Sequence[float]) -> None:
        """
        Hold a new motor-torque command (N m per wheel); CommandRejected if invalid.

        Invalid: wrong length, not finite, or above :attr:`command_torque_limit` on a wheel
        without ``max_torque`` (a wheel with one clamps the command instead). With
        ``command_latency`` L > 0 a valid command acts from t + L (t now), and its timeout
        counts from then.
        """
        u = commands.wheel_command(values, self.config.wheels, self.command_torque_limit)
        self._receive(WHEEL, u)

    def set_body_torque_command(self, values: Sequence[float]) -> None:
        """Hold a new external torque (N m, body axes); CommandRejected if invalid."""
        tau = commands.body_torque_command(values, self.command_torque_limit)
        self._receive(BODY, tau)

    def set_magnetorquer_command(self, values: Sequence[float]) -> None:
        """
        Hold a new magnetorquer command (A m^2 per rod); CommandRejected if invalid.

        Invalid: no rods, wrong length, not finite. It is held as the body torque command is
        (latency, timeout); each rod's ``max_dipole`` clamps it where it acts.
        """
        if self.rods is None:
            raise CommandRejected('magnetorquer_cmd: this spacecraft has no magnetorquers '
                                  '(magnetorquers.names is empty)')
        self._receive(MTQ, self.rods.command(values))

    def _receive(self, name: str, value: tuple[float, ...]) -> None:
        if self.schedule.latency_steps:
            self._pending.append((self.schedule.due(self.steps), name, value))
        else:
            self._hold(name, value, self.steps)

    def _hold(self, name: str, value: tuple[float, ...], received: int) -> None:
        since = self.schedule.since(received, self.steps)
        if name == WHEEL:
            self.u_cmd, self.u_cmd_time = value, since
        elif name == BODY:
            self.tau_cmd, self.tau_cmd_time = value, since
        else:
            self.m_cmd, self.m_cmd_time = value, since

    def _activate(self) -> None:
        """Make the delayed commands that are due at the current step the held ones."""
        for due, name, value in commands.take_due(self._pending, self.steps):
            self._hold(name, value, due - self.schedule.latency_steps)

    def held_wheel_command(self) -> tuple[float, ...]:
        """Return the wheel command in force now (N m per wheel; zeros if none)."""
        return self.schedule.held(self.u_cmd, self.u_cmd_time, self.t, self._zero_u)

    def _commands_in_force(self) -> list[str]:
        out = []
        t = self.t
        if any(self.schedule.held(self.u_cmd, self.u_cmd_time, t, self._zero_u)):
            out.append(WHEEL)
        if any(self.schedule.held(self.tau_cmd, self.tau_cmd_time, t, _ZERO3)):
            out.append(BODY)
        if self.rods is not None and any(
                self.schedule.held(self.m_cmd, self.m_cmd_time, t, self.rods.zero)):
            out.append(MTQ)
        return out

    # --- sensors -------------------------------------------------------------------------

    @property
    def sensor_names(self) -> tuple[str, ...]:
        """Names of the enabled sensors ('gyro', 'star_tracker', 'wheel_speed', 'magnetometer')."""
        return self.sensors.names + (() if self.magnetometer is None else ('magnetometer',))

    def read_sensors(self) -> dict[str, tuple[Any, ...]]:
        """
        Measurements due at the current time, once per instant: ``{name: value}``.

        'gyro': rad/s (gyro = body axes), 'star_tracker': q_NB (x, y, z, w), 'wheel_speed':
        rad/s per wheel, 'magnetometer': T (body axes; the field now, the rods at
        :attr:`m_applied`), 'sun': a :class:`~attitude_sim.dynamics.sun_sensor.SunReading`. A
        sensor of period T is due at t = 0, T, 2T, ...; a star tracker sample inside an
        exclusion is missing.
        """
        out = (self.sensors.read(self.steps, self.plant, self.y, self.environment)
               if self._sensor_models else {})
        meter = self.magnetometer
        if meter is not None and self.effects is not None:
            b = meter.read(self.steps, self.effects.state(self.t, self.y).B_B, self.m_applied)
            if b is not None:
                out['magnetometer'] = b
        return out

    def magnetometer_variance(self) -> Optional[float]:
        """Per-axis variance of one magnetometer reading's error (T^2), or None."""
        return None if self.magnetometer is None else self.magnetometer.variance

    def gyro_variance(self) -> Optional[float]:
        """Per-axis variance of one gyro sample's white error (rad^2/s^2), or None."""
        return self.sensors.gyro_variance()

    # --- stepping ------------------------------------------------------------------------

    def _inputs(self, dt: float) -> Inputs:
        t = self.t
        schedule = self.schedule
        tau = schedule.held(self.tau_cmd, self.tau_cmd_time, t, _ZERO3)
        bt = self.config.body_torque
        tau_B = (bt[0] + tau[0], bt[1] + tau[1], bt[2] + tau[2])
        if self._disturbed:
            d = self.tau_env
            tau_B = (tau_B[0] + d[0], tau_B[1] + d[1], tau_B[2] + d[2])
        rods = self.rods
        if rods is not None:
            m = rods.applied(schedule.held(self.m_cmd, self.m_cmd_time, t, rods.zero))
            self.m_applied = m
            if any(m):
                d = rods.torque_B(m, self._B_held)
                tau_B = (tau_B[0] + d[0], tau_B[1] + d[1], tau_B[2] + d[2])
        if tau_B != _ZERO3:
            self._externally_driven = True
        u_cmd = schedule.held(self.u_cmd, self.u_cmd_time, t, self._zero_u)
        if self._torque_rng is not None:
            e = self._torque_rng.standard_normal(self.n_wheels)
            u_cmd = tuple(u + s * float(x) for u, s, x in zip(u_cmd, self._torque_noise, e))
        args, self.u_applied, self.saturated = self.plant.apply(u_cmd, tau_B, self.y, dt)
        if not self._wheels_driven and self.u_applied is not self._zero_u and any(self.u_applied):
            self._wheels_driven = True
        return args

    def step(self) -> None:
        """Advance by one RK4 integrator step with the held inputs."""
        dt = self.config.dt
        if self._pending:
            self._activate()
        args = self._inputs(dt)
        if self._fast_step is not None:
            self.y = self._fast_step(self.t, self.y, dt, *args)
        else:
            self.y = integrators.rk4_step(self.model.rhs, self.t, self.y, dt, args)
        self.steps += 1

    def advance_period(self) -> tuple[str, ...]:
        """
        Advance one publish period; return the names of the held commands it had to reject.

        A period whose result is not finite, or that leaves ``|omega|`` or
        :meth:`momentum_rate` above :attr:`omega_max` and higher than before while a command is
        in force (held, or delayed by ``command_latency`` and due within the period), is undone
        (state, time, held and delayed commands, torque-noise stream and outputs as before), the
        commands in force are dropped (their names returned, :attr:`rejected_periods` counted)
        and the period is run again without them. If it fails without any command in force,
        the model itself failed: IntegrationError.
        """
        before = undo.Snapshot.take(self)
        held: list[str] = (self._commands_in_force()
                           if self.u_cmd_time is not None or self.tau_cmd_time is not None
                           or self.m_cmd_time is not None else [])
        end = self.steps + self.config.steps_per_publish
        culprits = undo.culprits(held, before.pending, end) if held or before.pending else held
        try:
            self._advance_period()
            if undo.plausible(self.y, before.y, culprits, self.omega_max,
                              self.layout.omega_BN_B, self.momentum_rate):
                return ()
            why = (f'|omega| or |H|/J_min would exceed {self.omega_max:.6g} rad/s '
                   f'({MAX_ROTATION_PER_STEP} rad per step)')
        except undo.STEP_FAILURES as e:
            why = f'{type(e).__name__}: {e}'
        before.restore(self)
        if not culprits:
            raise IntegrationError(f'no command in force and the period failed ({why})')
        self.rejected_periods += 1
        self.last_rejection = why
        self._pending = collections.deque(undo.without(before.pending, culprits, end))
        if WHEEL in culprits:
            self.u_cmd, self.u_cmd_time = self._zero_u, None
        if BODY in culprits:
            self.tau_cmd, self.tau_cmd_time = _ZERO3, None
        if MTQ in culprits and self.rods is not None:
            self.m_cmd, self.m_cmd_time = self.rods.zero, None
        self._advance_period()
        if not all(map(math.isfinite, self.y)):
            raise IntegrationError(f'state is no longer finite without commands: {self.y[:7]}')
        return tuple(culprits)

    def momentum_rate(self, y: Optional[list[float]] = None) -> float:
        """``|H| / J_min``, rad/s: the fastest nutation the total angular momentum can drive."""
        h = self.model.angular_momentum_B(self.y if y is None else y)
        return math.hypot(h[0], h[1], h[2]) / self._j_min

    def environment(self) -> Optional[EnvironmentState]:
        """
        Return the environment at the current time and state, or None without an epoch.

        Its ``tau_B`` is the disturbance torque held over the publish period starting now.
        """
        if self.effects is None:
            return None
        return self.effects.state(self.t, self.y)

    def _advance_period(self) -> None:
        k = self.config.steps_per_publish
        if self.rods is not None:
            # the field at the period's start, held over it (the rods' torque)
            self._B_held = self.effects.state(self.t, self.y).B_B  # type: ignore[union-attr]
        if self._disturbed:
            # the disturbance torques of the state at the period's start, held over it
            self.tau_env = self.effects.state(self.t, self.y).tau_B  # type: ignore[union-attr]
            if any(self.tau_env):
                self._externally_driven = True
        if self.config.method == 'dop853':
            period = k * self.config.dt
            if self._pending:
                self._activate()
            args = self._inputs(period)
            self.y = integrators.dop853_step(self.model.rhs, self.t, self.y, period, args,
                                             rtol=1e-11, atol=1e-12)
            self.steps += k
            return
        if self._fast_step is not None and self._inputs_constant_over(k):
            # idle wheels and no command expiring within the period: the inputs are the same
            # for every step, so they are computed once (same results as step() k times)
            dt = self.config.dt
            step = self._fast_step
            u, tau = self._inputs(dt)
            y, n0 = self.y, self.steps
            for i in range(k):
                y = step((n0 + i) * dt, y, dt, u, tau)
            self.y, self.steps = y, n0 + k
            return
        if self._torque_rng is not None or self._pending:
            # noisy motor torques change every step, a delayed command may start acting within
            # the period: publish the mean motor torque over the period, the torque that acted
            # on average (dh/dt = u - f integrates to it exactly)
            total = [0.0] * self.n_wheels
            for _ in range(k):
                self.step()
                total = [a + b for a, b in zip(total, self.u_applied)]
            self.u_applied = tuple(a / k for a in total)
            return
        for _ in range(k):
            self.step()

    def _inputs_constant_over(self, k: int) -> bool:
        if self._torque_rng is not None or self._pending:
            return False
        t = self.t
        schedule = self.schedule
        if any(schedule.held(self.u_cmd, self.u_cmd_time, t, self._zero_u)):
            return False
        if schedule.timeout <= 0.0:   # held until the next one: nothing expires
            return True
        end = t + k * self.config.dt
        return not (schedule.may_time_out(self.u_cmd_time, t, end)
                    or schedule.may_time_out(self.tau_cmd_time, t, end)
                    or schedule.may_time_out(self.m_cmd_time, t, end))

    # --- outputs -------------------------------------------------------------------------

    def _restart_invariant(self) -> None:
        self._inv0 = conservation.value(self.plant, self.t, self.y)
        self._inv_scale = conservation.scale(self.plant, self.t, self.y, self._inv0)

    def invariant_name(self) -> str:
        """Name of the quantity the active model conserves in the present conditions."""
        return conservation.conserved(self.plant, self._externally_driven, self._wheels_driven)

    def invariant_drift(self) -> float:
        """Relative drift of the conserved quantity since start/reset (NaN if none holds)."""
        name = self.invariant_name()
        if name == conservation.NONE:
            return float('nan')
        return conservation.drift(name, conservation.value(self.plant, self.t, self.y),
                                  self._inv0, self._inv_scale)

    def sample(self) -> Sample:
        """Snapshot of the published quantities at the current time."""
        return Sample(t=self.t, u_applied=self.u_applied, saturated=self.saturated,
                      m_applied=self.m_applied,
                      **published(self.model, self.orbit, self.t, self.y))


def _smallest_principal_moment(flat: Sequence[float]) -> float:
    return float(np.linalg.eigvalsh(np.array(flat, dtype=float).reshape(3, 3))[0])
