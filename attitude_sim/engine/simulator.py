# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
The simulation engine: model, state, simulated time and command semantics, without ROS.

Simulated time advances only in integrator steps (``t = k dt``, never by the wall clock). The
node converts messages to the calls below and :class:`Sample` back to messages.
"""

import collections
from dataclasses import dataclass
import math

from attitude_sim.dynamics import codegen, integrators, invariants, models, sensors, torques
from attitude_sim.dynamics.integrators import IntegrationError
from attitude_sim.kinematics import euler
from attitude_sim.kinematics import quaternion as quat
import numpy as np


@dataclass(frozen=True)
class Sample:
    """Everything published at one instant (SI units; quaternions canonical, w >= 0)."""

    t: float
    q_NB: tuple
    q_AB: tuple
    rpy: tuple
    omega_BN_B: tuple
    h: tuple
    wheel_angle: tuple
    wheel_speed: tuple
    u_applied: tuple
    H_N: tuple
    saturated: tuple
    # omega^{B/A}, body axes: omega^{B/N} - R(q_AB)^T omega^{A/N}_A (rad/s)
    omega_BA_B: tuple = (0.0, 0.0, 0.0)


_ZERO3 = (0.0, 0.0, 0.0)


class CommandRejected(ValueError):
    """A command that cannot be applied; the state is unchanged."""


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

_STEP_FAILURES = (IntegrationError, OverflowError, ValueError, ZeroDivisionError)


def _check_finite(values, n, what):
    vals = list(values)
    if len(vals) != n:
        raise CommandRejected(f'{what} has {len(vals)} elements, expected {n}')
    for x in vals:
        if not math.isfinite(x):
            raise CommandRejected(f'{what} contains a non-finite value ({x})')
    return tuple(float(x) for x in vals)


class Simulator:
    """One spacecraft: model, state, time, held commands (zero-order hold), limits."""

    def __init__(self, config):
        self.config = config
        self.orbit = config.orbit
        kind = config.model_kind
        if kind == 'fuel_slug':
            s = config.fuel_slug
            self.model = models.FuelSlug(_matrix(config.inertia), s.inertia, s.damping)
        elif kind == 'dual_spin':
            d = config.dual_spin
            j = config.inertia
            self.model = models.DualSpinner(j[0], j[4], j[8], d.rotor_inertia, d.damper_mass,
                                            d.total_mass, d.damper_arm, d.damper_stiffness,
                                            d.damper_damping)
        else:
            wheels = [models.Wheel(w.axis, w.spin_inertia, w.max_torque, w.max_momentum, w.name,
                                   w.coulomb_friction, w.viscous_friction,
                                   torques.coulomb_speed(w.coulomb_friction, w.spin_inertia,
                                                         config.dt))
                      for w in config.wheels]
            self.model = models.Gyrostat(_matrix(config.inertia), wheels, orbit=config.orbit,
                                         gravity_gradient=config.gravity_gradient)
        self.kind = kind
        # which state entries hold what (q_NB, omega_BN_B, h_W, ...)
        self.layout = self.model.layout
        # the gyrostat's hot path: an RK4 step generated from equations.gyrostat for this model
        # (equal to integrators.rk4_step(model.rhs) bit for bit on finite states, tested)
        self._fast_step = codegen.make_rk4_step(self.model) if kind == 'gyrostat' else None
        self.n_wheels = len(config.wheels)
        self.wheel_names = tuple(w.name for w in config.wheels)
        self.steps = 0
        self.resets = 0
        self.u_cmd = (0.0,) * self.n_wheels
        self.u_cmd_time = None
        self.tau_cmd = (0.0, 0.0, 0.0)
        self.tau_cmd_time = None
        self._zero_u = (0.0,) * self.n_wheels
        self._no_sat = (False,) * self.n_wheels
        self.u_applied = self._zero_u
        self.saturated = self._no_sat
        self._externally_driven = any(config.body_torque)
        self._wheels_driven = False
        self._setup_errors()
        self.y = self.initial_state(0.0)
        self._inv0 = self._invariant_value()
        self._inv_scale = self._invariant_scale()
        # plausibility limits (MAX_ROTATION_PER_STEP) and the periods undone because of them
        self.omega_max = MAX_ROTATION_PER_STEP / config.dt
        self._j_min = _smallest_principal_moment(config.inertia)
        self.command_torque_limit = self._j_min * self.omega_max / config.dt
        self.rejected_periods = 0
        self.last_rejection = ''

    @property
    def t(self):
        """Return the simulated time, s (integer steps times dt: no accumulated round-off)."""
        return self.steps * self.config.dt

    # --- state ---------------------------------------------------------------------------

    def initial_state(self, t):
        """State from the initial.* parameters, with LVLH evaluated at time t."""
        c = self.config
        q = c.initial_quaternion
        q_NA = self.orbit.q_NA(t)
        q_NB = quat.multiply(q_NA, q) if c.initial_frame == 'lvlh' else quat.normalize(q)
        w = c.initial_body_rate
        if c.initial_rate_frame == 'lvlh':
            q_AB = quat.multiply(quat.conjugate(q_NA), q_NB)
            w_AN_B = quat.rotate_inverse(q_AB, self.orbit.omega_AN_A())
            w = tuple(a + b for a, b in zip(w, w_AN_B))
        if self.kind == 'fuel_slug':
            return self.model.initial_state(q_NB, w, c.fuel_slug.initial_rate)
        if self.kind == 'dual_spin':
            d = c.dual_spin
            return self.model.initial_state(q_NB, w, d.rotor_rate, d.initial_z, d.initial_zdot)
        return self.model.initial_state(q_NB, w, [wh.initial_momentum for wh in c.wheels])

    def reset(self, config=None):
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
        self.tau_cmd = (0.0, 0.0, 0.0)
        self.tau_cmd_time = None
        self.resets += 1
        self._pending.clear()
        for sensor in self._sensor_models.values():
            if hasattr(sensor, 'reset'):
                sensor.reset()
        self._externally_driven = any(self.config.body_torque)
        self._wheels_driven = False
        self._inv0 = self._invariant_value()
        self._inv_scale = self._invariant_scale()

    # --- commands ------------------------------------------------------------------------

    def set_wheel_command(self, values):
        """
        Hold a new motor-torque command (N m per wheel); CommandRejected if invalid.

        Invalid: wrong length, not finite, or above :attr:`command_torque_limit` on a wheel
        without ``max_torque`` (a wheel with one clamps the command instead). With
        ``command_latency`` L > 0 a valid command acts from t + L (t now), and its timeout
        counts from then.
        """
        u = _check_finite(values, self.n_wheels, 'wheel_torque_cmd')
        lim = self.command_torque_limit
        for x, w in zip(u, self.config.wheels):
            if not w.max_torque > 0.0 and abs(x) > lim:
                raise CommandRejected(
                    f'wheel_torque_cmd {w.name} = {x:.6g} N m exceeds the plausibility limit '
                    f'{lim:.6g} N m (J_min {MAX_ROTATION_PER_STEP} rad / dt^2; no max_torque)')
        if self._latency_steps:
            self._pending.append((self.steps + self._latency_steps, 'u', u))
            return
        self.u_cmd = u
        self.u_cmd_time = self.t

    def set_body_torque_command(self, values):
        """Hold a new external torque (N m, body axes); CommandRejected if invalid."""
        tau = _check_finite(values, 3, 'body_torque_cmd')
        lim = self.command_torque_limit
        if math.hypot(*tau) > lim:
            raise CommandRejected(
                f'body_torque_cmd |tau| = {math.hypot(*tau):.6g} N m exceeds the plausibility '
                f'limit {lim:.6g} N m (J_min {MAX_ROTATION_PER_STEP} rad / dt^2)')
        if self._latency_steps:
            self._pending.append((self.steps + self._latency_steps, 'tau', tau))
            return
        self.tau_cmd = tau
        self.tau_cmd_time = self.t

    def _commands_in_force(self):
        out = []
        if any(self._held(self.u_cmd, self.u_cmd_time, self._zero_u)):
            out.append('wheel_torque_cmd')
        if any(self._held(self.tau_cmd, self.tau_cmd_time, _ZERO3)):
            out.append('body_torque_cmd')
        return out

    def _activate(self):
        """Make the delayed commands that are due at the current step the held ones."""
        pending = self._pending
        while pending and pending[0][0] <= self.steps:
            _, kind, value = pending.popleft()
            if kind == 'u':
                self.u_cmd, self.u_cmd_time = value, self.t
            else:
                self.tau_cmd, self.tau_cmd_time = value, self.t

    # --- sensor and actuator errors ------------------------------------------------------

    def _setup_errors(self):
        c = self.config
        self._pending = collections.deque()
        self._latency_steps = int(round(c.command_latency / c.dt))
        sc = c.sensors
        seed = sc.seed if sc is not None else 0
        self._torque_noise = tuple(w.torque_noise for w in c.wheels)
        self._torque_rng = (sensors.stream(seed, 'wheels.torque_noise')
                            if any(self._torque_noise) else None)
        self._speed_limited = any(w.max_speed > 0.0 for w in c.wheels)
        self._sensor_models = {}
        self._sensor_every = {}
        self._sensor_last = {}
        if sc is None:
            return
        k = c.steps_per_publish
        if sc.gyro is not None:
            g = sc.gyro
            self._sensor_models['gyro'] = sensors.Gyro(
                g.period, g.arw, g.rrw, g.bias, g.scale_factor, g.misalignment, g.quantization,
                sensors.stream(seed, 'sensors.gyro'))
            self._sensor_every['gyro'] = k * int(round(g.period * c.publish_rate))
        if sc.star_tracker is not None:
            st = sc.star_tracker
            self._sensor_models['star_tracker'] = sensors.StarTracker(
                st.boresight, st.noise_cross, st.noise_about,
                sensors.stream(seed, 'sensors.star_tracker'))
            self._sensor_every['star_tracker'] = k * int(round(st.period * c.publish_rate))
        if sc.wheel_speed is not None:
            ws = sc.wheel_speed
            self._sensor_models['wheel_speed'] = sensors.WheelSpeedSensor(
                self.n_wheels, ws.noise, ws.quantization,
                sensors.stream(seed, 'sensors.wheel_speed'))
            self._sensor_every['wheel_speed'] = k * int(round(ws.period * c.publish_rate))

    @property
    def sensor_names(self):
        """Names of the enabled sensors ('gyro', 'star_tracker', 'wheel_speed')."""
        return tuple(self._sensor_models)

    def read_sensors(self):
        """
        Measurements due at the current time, once per instant: ``{name: value}``.

        'gyro': rad/s (gyro = body axes), 'star_tracker': q_NB (x, y, z, w), 'wheel_speed':
        rad/s per wheel. A sensor of period T is due at t = 0, T, 2T, ...
        """
        out = {}
        if not self._sensor_models:
            return out
        n = self.steps
        for name, model in self._sensor_models.items():
            if n % self._sensor_every[name] or self._sensor_last.get(name) == n:
                continue
            self._sensor_last[name] = n
            y = self.y
            if name == 'gyro':
                out[name] = model.measure(tuple(y[self.layout.omega_BN_B]))
            elif name == 'star_tracker':
                out[name] = model.measure(tuple(y[self.layout.q_NB]))
            else:
                out[name] = model.measure(self.model.wheel_speeds(y))
        return out

    def gyro_variance(self):
        """Per-axis variance of one gyro sample's white error (rad^2/s^2), or None."""
        g = self._sensor_models.get('gyro')
        return None if g is None else g.variance

    def _held(self, cmd, stamp, zero):
        timeout = self.config.command_timeout
        if stamp is None or (timeout > 0.0 and self.t - stamp >= timeout - 1e-9):
            return zero
        return cmd

    # --- stepping ------------------------------------------------------------------------

    def _inputs(self, dt):
        c = self.config
        tau = self._held(self.tau_cmd, self.tau_cmd_time, _ZERO3)
        tau_B = (c.body_torque[0] + tau[0], c.body_torque[1] + tau[1],
                 c.body_torque[2] + tau[2])
        if tau_B != _ZERO3:
            self._externally_driven = True
        if self.kind == 'gyrostat':
            u_cmd = self._held(self.u_cmd, self.u_cmd_time, self._zero_u)
            if self._torque_rng is not None:
                e = self._torque_rng.standard_normal(self.n_wheels)
                u_cmd = tuple(u + s * float(x) for u, s, x in zip(u_cmd, self._torque_noise, e))
            if not any(u_cmd):
                # idle wheels: nothing to limit (the common case, kept cheap)
                self.u_applied = self._zero_u
                self.saturated = self._no_sat
                return (self.u_applied, tau_B)
            applied, sat = [], []
            h0 = self.layout.h_W.start
            for i, w in enumerate(c.wheels):
                u, s = torques.limit_wheel_torque(u_cmd[i], self.y[h0 + i], w.max_torque,
                                                  w.max_momentum, dt)
                if self._speed_limited and w.max_speed > 0.0:
                    u, s2 = torques.limit_wheel_speed(u, self.model.wheel_speeds(self.y)[i],
                                                      w.max_speed, w.spin_inertia, dt)
                    s = s or s2
                applied.append(u)
                sat.append(s)
            self.u_applied = tuple(applied)
            self.saturated = tuple(sat)
            if any(applied):
                self._wheels_driven = True
            return (self.u_applied, tau_B)
        if self.kind == 'dual_spin':
            return (c.dual_spin.rotor_torque, tau_B)
        return (tau_B,)

    def step(self):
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

    def advance_period(self):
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
        # the steppers return new lists: the old state list is never modified, keep it as is
        before = (self.y, self.steps, self.u_applied, self.saturated,
                  self._externally_driven, self._wheels_driven,
                  self.u_cmd, self.u_cmd_time, self.tau_cmd, self.tau_cmd_time)
        pending = tuple(self._pending) if self._pending else ()
        rng_state = (self._torque_rng.bit_generator.state
                     if self._torque_rng is not None else None)
        culprits = (self._commands_in_force()
                    if self.u_cmd_time is not None or self.tau_cmd_time is not None else [])
        end = self.steps + self.config.steps_per_publish
        for due, kind, _ in pending:
            # a delayed command that starts acting within this period (command_latency)
            name = 'wheel_torque_cmd' if kind == 'u' else 'body_torque_cmd'
            if due < end and name not in culprits:
                culprits.append(name)
        try:
            self._advance_period()
            if self._plausible(before[0], culprits):
                return ()
            why = (f'|omega| or |H|/J_min would exceed {self.omega_max:.6g} rad/s '
                   f'({MAX_ROTATION_PER_STEP} rad per step)')
        except _STEP_FAILURES as e:
            why = f'{type(e).__name__}: {e}'
        (self.y, self.steps, self.u_applied, self.saturated, self._externally_driven,
         self._wheels_driven, self.u_cmd, self.u_cmd_time, self.tau_cmd,
         self.tau_cmd_time) = before
        if rng_state is not None:
            self._torque_rng.bit_generator.state = rng_state  # the rerun draws the same noise
        if not culprits:
            raise IntegrationError(f'no command in force and the period failed ({why})')
        self.rejected_periods += 1
        self.last_rejection = why
        dropped = {'u' if c == 'wheel_torque_cmd' else 'tau' for c in culprits}
        self._pending = collections.deque(
            p for p in pending if not (p[0] < end and p[1] in dropped))
        if 'wheel_torque_cmd' in culprits:
            self.u_cmd, self.u_cmd_time = self._zero_u, None
        if 'body_torque_cmd' in culprits:
            self.tau_cmd, self.tau_cmd_time = _ZERO3, None
        self._advance_period()
        if not all(map(math.isfinite, self.y)):
            raise IntegrationError(f'state is no longer finite without commands: {self.y[:7]}')
        return tuple(culprits)

    def _plausible(self, y0, culprits):
        y = self.y
        # one sum instead of a test per entry: NaN and +-Inf propagate into it (a finite sum
        # beyond 1.8e308 also counts, from a state that is garbage anyway)
        if not math.isfinite(sum(y)):
            return False
        if not culprits:
            return True
        w_max = self.omega_max
        rate = self.layout.omega_BN_B
        w = math.hypot(*y[rate])
        if w > w_max and w > math.hypot(*y0[rate]):
            return False
        # wheel torques are internal: only an external torque changes H
        if 'body_torque_cmd' in culprits:
            h = self.momentum_rate(y)
            if h > w_max and h > self.momentum_rate(y0):
                return False
        return True

    def momentum_rate(self, y=None):
        """``|H| / J_min``, rad/s: the fastest nutation the total angular momentum can drive."""
        h = self.model.angular_momentum_B(self.y if y is None else y)
        return math.hypot(h[0], h[1], h[2]) / self._j_min

    def _advance_period(self):
        k = self.config.steps_per_publish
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

    def _inputs_constant_over(self, k):
        if self._torque_rng is not None or self._pending:
            return False
        if any(self._held(self.u_cmd, self.u_cmd_time, self._zero_u)):
            return False
        timeout = self.config.command_timeout
        if timeout > 0.0:
            end = self.t + k * self.config.dt
            for stamp in (self.u_cmd_time, self.tau_cmd_time):
                if stamp is not None and self.t - stamp < timeout and end - stamp >= timeout:
                    return False
        return True

    # --- outputs -------------------------------------------------------------------------

    def invariant_name(self):
        """Name of the quantity the active model conserves in the present conditions."""
        if self._externally_driven:
            return 'none'
        if self.kind == 'gyrostat' and self.model.gravity_gradient:
            # wheel friction dissipates energy (it leaves the angular momentum alone)
            driven = self._wheels_driven or self.model.has_friction
            return 'none' if driven else 'jacobi_energy'
        return 'angular_momentum'

    def _invariant_value(self):
        if self.kind == 'gyrostat' and self.model.gravity_gradient:
            return invariants.jacobi_energy(self.model, self.orbit, self.t, self.y)
        return invariants.angular_momentum_N(self.model, self.y)

    def _invariant_scale(self):
        if self.kind == 'gyrostat' and self.model.gravity_gradient:
            return invariants.jacobi_energy_scale(self.model, self.orbit, self.t, self.y)
        return invariants.norm3(self._inv0)

    def invariant_drift(self):
        """Relative drift of the conserved quantity since start/reset (NaN if none holds)."""
        name = self.invariant_name()
        if name == 'none':
            return float('nan')
        v = self._invariant_value()
        if name == 'angular_momentum':
            d = math.sqrt(sum((a - b) ** 2 for a, b in zip(v, self._inv0)))
        else:
            d = abs(v - self._inv0)
        s = self._inv_scale
        return d / s if s > 0.0 else d

    def sample(self):
        """Snapshot of the published quantities at the current time."""
        return Sample(t=self.t, u_applied=self.u_applied, saturated=self.saturated,
                      **published(self.model, self.orbit, self.t, self.y))


def published(model, orbit, t, y):
    """
    Return the published quantities of the state ``y`` at time t (s): the Sample's fields.

    ``{'q_NB', 'q_AB', 'rpy', 'omega_BN_B', 'omega_BA_B', 'h', 'wheel_angle', 'wheel_speed',
    'H_N'}``: ``q_NB`` canonical (w >= 0), ``q_AB = q_NA(t)^-1 q_NB`` canonical, the (1, 2, 3)
    angles of B relative to LVLH (rad), the body rates relative to N and to A (rad/s, body
    axes), the wheel momenta, angles and speeds relative to the body (gyrostat only, else
    empty), and the total angular momentum in ECI (N m s), read through ``model.layout``.

    The one definition of what is published: :meth:`Simulator.sample` evaluates it on floats,
    and :mod:`attitude_sim.node.fastpath` runs it once on the code generator's symbols to
    generate the node's state packer (the same operations in the same order).
    """
    layout = model.layout
    q_NB = quat.canonical(y[layout.q_NB])
    q_AB = quat.canonical(quat.multiply(quat.conjugate(orbit.q_NA(t)), q_NB))
    if layout.kind == 'gyrostat':
        h = tuple(y[layout.h_W])
        ang = tuple(y[layout.wheel_angle])
        spd = tuple(model.wheel_speeds(y))
    else:
        h = ang = spd = ()
    w = tuple(y[layout.omega_BN_B])
    w_AN_B = quat.rotate_inverse(q_AB, orbit.omega_AN_A())
    return {'q_NB': q_NB, 'q_AB': q_AB, 'rpy': euler.roll_pitch_yaw(q_AB), 'omega_BN_B': w,
            'omega_BA_B': (w[0] - w_AN_B[0], w[1] - w_AN_B[1], w[2] - w_AN_B[2]),
            'h': h, 'wheel_angle': ang, 'wheel_speed': spd,
            'H_N': invariants.angular_momentum_N(model, y)}


def _matrix(flat):
    return [list(flat[0:3]), list(flat[3:6]), list(flat[6:9])]


def _smallest_principal_moment(flat):
    return float(np.linalg.eigvalsh(np.array(flat, dtype=float).reshape(3, 3))[0])
