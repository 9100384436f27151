# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
The plant: one model kind behind one interface, chosen once from the configuration.

A :class:`Plant` holds the dynamics model of :mod:`attitude_sim.dynamics.models` built from the
configuration and says what the engine and the checker need to know of it: the state layout,
the initial state, the inputs of its right-hand side and how the commanded torques become them
(:meth:`Plant.apply`, where the wheels' limits act), whether the published samples hold its
whole state, whether gravity gradient and wheel friction act, and its fused RK4 step if it has
one. :func:`plant_of` picks the class by ``config.model_kind`` from :data:`PLANTS`; a new model
kind is a new subclass registered with :func:`register`. Building a plant generates no code
(:meth:`Plant.make_step` does), so the checker reads a recording's plant without a Simulator.
"""

from __future__ import annotations

import abc
from typing import Any, Callable, ClassVar, Optional, Sequence, TypeVar

from attitude_sim.dynamics import codegen, models, torques
from attitude_sim.kinematics import quaternion as quat

Inputs = tuple[float | tuple[float, ...], ...]
"""The inputs of ``model.rhs`` after ``(t, y)``: torques, a tuple per vector (N m)."""

Step = Callable[..., list[float]]
"""A fused RK4 step ``step(t, y, dt, *inputs) -> y`` (:meth:`Plant.make_step`)."""

PLANTS: dict[str, type[Plant]] = {}
"""``{config.model_kind: Plant subclass}``: the registry :func:`plant_of` reads."""

_P = TypeVar('_P', bound='type[Plant]')


def register(cls: _P) -> _P:
    """Class decorator: enter a :class:`Plant` subclass in :data:`PLANTS` under its ``kind``."""
    if cls.kind in PLANTS:
        raise ValueError(f'model kind {cls.kind!r} is registered twice')
    PLANTS[cls.kind] = cls
    return cls


def plant_of(config: Any) -> Plant:
    """Return the plant of a configuration: the class registered for ``config.model_kind``."""
    try:
        cls = PLANTS[config.model_kind]
    except KeyError:
        raise ValueError(f'unknown model kind {config.model_kind!r}; known: '
                         f'{", ".join(sorted(PLANTS))}') from None
    return cls(config)


class Plant(abc.ABC):
    """
    One spacecraft model built from a configuration: dynamics, layout, inputs, outputs.

    ``model``: the dynamics object (``rhs(t, y, *inputs)``, ``angular_momentum_B``,
    ``kinetic_energy``, ``layout``); ``layout``: its :class:`~attitude_sim.dynamics.state.
    StateLayout`; ``wheel_names``, ``n_wheels``: the configured wheels; ``zero_u``,
    ``no_sat``: the wheel torques and saturation flags of idle wheels; ``orbit``: the
    configuration's orbit. Class attributes: ``kind``, the name in ``config.model_kind``;
    ``state_recorded``, whether the published samples (q_NB, omega_BN_B, wheel momenta and
    angles) are the whole state, so that a recording can be re-integrated from its samples.
    """

    kind: ClassVar[str]
    state_recorded: ClassVar[bool] = False

    def __init__(self, config: Any) -> None:
        self.config = config
        self.orbit = config.orbit
        self.model = self.build(config)
        self.layout = self.model.layout
        self.wheel_names = tuple(w.name for w in config.wheels)
        self.n_wheels = len(config.wheels)
        self.zero_u = (0.0,) * self.n_wheels
        self.no_sat = (False,) * self.n_wheels

    @staticmethod
    @abc.abstractmethod
    def build(config: Any) -> Any:
        """Return the dynamics model of the configuration."""

    @abc.abstractmethod
    def internal_state(self, config: Any) -> tuple[float | Sequence[float], ...]:
        """Return the initial values of the model's own state after q_NB and omega_BN_B."""

    @abc.abstractmethod
    def arguments(self, u: tuple[float, ...], tau_B: tuple[float, ...]) -> Inputs:
        """Return the inputs of ``model.rhs`` for applied wheel torques u and body torque tau_B."""

    @property
    def gravity_gradient(self) -> bool:
        """Tell whether the gravity-gradient torque (6.146) acts on the model."""
        return False

    @property
    def has_friction(self) -> bool:
        """Tell whether any wheel has Coulomb or viscous friction."""
        return False

    def make_step(self) -> Optional[Step]:
        """Return a fused RK4 step ``step(t, y, dt, *inputs)``, or None: the generic RK4."""
        return None

    def apply(self, u_cmd: tuple[float, ...], tau_B: tuple[float, ...], y: list[float],
              dt: float) -> tuple[Inputs, tuple[float, ...], tuple[bool, ...]]:
        """
        Return ``(inputs, u_applied, saturated)`` for the held commands over a step dt (s).

        ``u_cmd``: the wheel command held (N m per wheel, with its noise); ``tau_B``: the
        external body torque (N m); ``y``: the state at the step's start. ``inputs`` are those
        of ``model.rhs``, ``u_applied`` the wheel torques that act, ``saturated`` per wheel
        whether a limit cut the command. Without actuators of its own: no wheel torque acts.
        """
        return self.arguments(self.zero_u, tau_B), self.zero_u, self.no_sat

    def initial_state(self, t: float, config: Any = None) -> list[float]:
        """
        Return the state from the ``initial.*`` parameters, with LVLH evaluated at time t (s).

        ``config``: the configuration whose ``initial.*`` values to use (default: the plant's
        own; a run-time reset may bring others); the orbit is the plant's.
        """
        c = self.config if config is None else config
        q = c.initial_quaternion
        q_NA = self.orbit.q_NA(t)
        q_NB = quat.multiply(q_NA, q) if c.initial_frame == 'lvlh' else quat.normalize(q)
        w = c.initial_body_rate
        if c.initial_rate_frame == 'lvlh':
            q_AB = quat.multiply(quat.conjugate(q_NA), q_NB)
            w_AN_B = quat.rotate_inverse(q_AB, self.orbit.omega_AN_A())
            w = tuple(a + b for a, b in zip(w, w_AN_B))
        return self.model.initial_state(q_NB, w, *self.internal_state(c))


def _matrix(flat: Sequence[float]) -> list[list[float]]:
    return [list(flat[0:3]), list(flat[3:6]), list(flat[6:9])]


@register
class GyrostatPlant(Plant):
    """
    Rigid body with N reaction wheels in orbit (:class:`models.Gyrostat`; no wheels: rigid).

    The wheel command acts through each wheel's limits (``max_torque``, ``max_momentum``,
    ``max_speed``); gravity gradient as configured; the samples hold the whole state.
    """

    kind = 'gyrostat'
    state_recorded = True

    def __init__(self, config: Any) -> None:
        super().__init__(config)
        self._speed_limited = any(w.max_speed > 0.0 for w in config.wheels)

    @staticmethod
    def build(config: Any) -> models.Gyrostat:
        """Return the gyrostat, its wheels' Coulomb sign smoothed for ``integrator.dt``."""
        wheels = [models.Wheel(w.axis, w.spin_inertia, w.max_torque, w.max_momentum, w.name,
                               w.coulomb_friction, w.viscous_friction,
                               torques.coulomb_speed(w.coulomb_friction, w.spin_inertia,
                                                     config.dt))
                  for w in config.wheels]
        return models.Gyrostat(_matrix(config.inertia), wheels, orbit=config.orbit,
                               gravity_gradient=config.gravity_gradient)

    def internal_state(self, config: Any) -> tuple[list[float]]:
        """Return the initial wheel momenta (wheel angles start at zero)."""
        return ([wh.initial_momentum for wh in config.wheels],)

    def arguments(self, u: tuple[float, ...],
                  tau_B: tuple[float, ...]) -> tuple[tuple[float, ...], tuple[float, ...]]:
        """Return ``(u, tau_B)``: the motor torques and the external body torque."""
        return (u, tau_B)

    @property
    def gravity_gradient(self) -> bool:
        """Tell whether the gravity-gradient torque (6.146) acts (configured, in an orbit)."""
        return self.model.gravity_gradient

    @property
    def has_friction(self) -> bool:
        """Tell whether any wheel has Coulomb or viscous friction."""
        return self.model.has_friction

    def make_step(self) -> Callable[[float, list[float], float, tuple[float, ...],
                                     tuple[float, ...]], list[float]]:
        """
        Return the RK4 step generated from :func:`attitude_sim.dynamics.equations.gyrostat`.

        Equal to ``integrators.rk4_step(model.rhs, ...)`` bit for bit on finite states
        (``test/test_core_physics.py``).
        """
        return codegen.make_rk4_step(self.model)

    def apply(self, u_cmd: tuple[float, ...], tau_B: tuple[float, ...], y: list[float],
              dt: float) -> tuple[Inputs, tuple[float, ...], tuple[bool, ...]]:
        """
        Return ``((u, tau_B), u, saturated)``: the command through each wheel's limits.

        :func:`attitude_sim.dynamics.torques.limit_wheel_torque` on the momentum at the step's
        start, then :func:`~attitude_sim.dynamics.torques.limit_wheel_speed` on a wheel with
        ``max_speed``; ``saturated``: a momentum or speed limit cut the command.
        """
        if not any(u_cmd):
            # idle wheels: nothing to limit (the common case, kept cheap)
            return (self.zero_u, tau_B), self.zero_u, self.no_sat
        applied, sat = [], []
        h0 = self.layout.h_W.start
        for i, w in enumerate(self.config.wheels):
            u, s = torques.limit_wheel_torque(u_cmd[i], y[h0 + i], w.max_torque,
                                              w.max_momentum, dt)
            if self._speed_limited and w.max_speed > 0.0:
                u, s2 = torques.limit_wheel_speed(u, self.model.wheel_speeds(y)[i],
                                                  w.max_speed, w.spin_inertia, dt)
                s = s or s2
            applied.append(u)
            sat.append(s)
        u_applied = tuple(applied)
        return (u_applied, tau_B), u_applied, tuple(sat)


@register
class FuelSlugPlant(Plant):
    """Problem 6.8: rigid body with a dissipative fuel slug (:class:`models.FuelSlug`)."""

    kind = 'fuel_slug'

    @staticmethod
    def build(config: Any) -> models.FuelSlug:
        """Return the fuel-slug model."""
        s = config.fuel_slug
        return models.FuelSlug(_matrix(config.inertia), s.inertia, s.damping)

    def internal_state(self, config: Any) -> tuple[tuple[float, ...]]:
        """Return the slug's initial rate relative to the body."""
        return (config.fuel_slug.initial_rate,)

    def arguments(self, u: tuple[float, ...],
                  tau_B: tuple[float, ...]) -> tuple[tuple[float, ...]]:
        """Return ``(tau_B,)``: the external body torque."""
        return (tau_B,)


@register
class DualSpinPlant(Plant):
    """Section 6.12: dual spinner with a platform damper (:class:`models.DualSpinner`)."""

    kind = 'dual_spin'

    @staticmethod
    def build(config: Any) -> models.DualSpinner:
        """Return the dual-spinner model (principal inertias: the diagonal of ``inertia``)."""
        d = config.dual_spin
        j = config.inertia
        return models.DualSpinner(j[0], j[4], j[8], d.rotor_inertia, d.damper_mass,
                                  d.total_mass, d.damper_arm, d.damper_stiffness,
                                  d.damper_damping)

    def internal_state(self, config: Any) -> tuple[float, float, float]:
        """Return the initial rotor rate, damper position and damper rate."""
        d = config.dual_spin
        return (d.rotor_rate, d.initial_z, d.initial_zdot)

    def arguments(self, u: tuple[float, ...],
                  tau_B: tuple[float, ...]) -> tuple[float, tuple[float, ...]]:
        """Return ``(T, tau_B)``: the configured rotor torque (6.188) and the body torque."""
        return (self.config.dual_spin.rotor_torque, tau_B)
