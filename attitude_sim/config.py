# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
The parameter contract and its validation into a typed, frozen configuration.

ROS-free: the node declares the parameters from :data:`PARAMETERS` and hands the values to
:func:`build_config`; the offline checker rebuilds the same configuration from the parameters
stored in a recording. Every rule violated raises :class:`ConfigError` naming the parameter.
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator, Mapping, Sequence
import dataclasses
from dataclasses import dataclass
import difflib
import functools
import math
import numbers
import os
from typing import Any, Protocol, TYPE_CHECKING

from attitude_sim.dynamics import inertia as inertia_mod, sun_sensor
from attitude_sim.environment import magnetic, time_frames
from attitude_sim.environment.model import EnvironmentConfig, FIELD_MODELS, plates_of
from attitude_sim.orbit.circular import CircularOrbit

if TYPE_CHECKING:
    from typing import TypeGuard


class ConfigError(ValueError):
    """An invalid parameter: ``str()`` is one line naming the parameter and the rule."""

    def __init__(self, name: str, rule: str) -> None:
        super().__init__(f"parameter '{name}': {rule}")
        self.name = name
        self.rule = rule


@dataclass(frozen=True)
class ParamSpec:
    """
    One parameter: name, type ('double', 'bool', 'string', 'double[]', 'string[]'), default.

    ``default`` None means required (for arrays: empty if not given). ``low``/``high`` are the
    descriptor's floating-point range, ``read_only`` marks physical properties.
    """

    name: str
    type: str  # noqa: A003 (the parameter table's word)
    default: object
    description: str
    low: float | None = None
    high: float | None = None
    read_only: bool = True


_P = ParamSpec
PARAMETERS = (
    _P('scenario', 'string', 'custom', "name of the case; recorded; selects the checker's book "
       'checks'),
    _P('inertia', 'double[]', None, 'row-major 3x3 inertia of the whole spacecraft (wheels '
       'included) about its centre of mass in body axes, kg m^2; symmetric, positive definite, '
       'triangle inequalities'),
    _P('orbit.altitude', 'double', 500000.0, 'circular orbit altitude above R_earth, m',
       low=-6378137.0 + 1.0, high=1e12),
    _P('orbit.rate', 'double', 0.0, 'orbital rate n, rad/s; if > 0 it overrides the altitude',
       low=0.0, high=10.0),
    _P('orbit.inclination', 'double', 0.0, 'orbit inclination, rad', low=-math.pi, high=math.pi),
    _P('orbit.raan', 'double', 0.0, 'right ascension of the ascending node, rad',
       low=-2 * math.pi, high=2 * math.pi),
    _P('orbit.arg_latitude', 'double', 0.0, 'argument of latitude at t = 0, rad',
       low=-2 * math.pi, high=2 * math.pi),
    _P('gravity_gradient', 'bool', True, 'gravity-gradient torque (Wie 6.146) on/off'),
    _P('initial.frame', 'string', 'lvlh', "frame of initial.quaternion: 'lvlh' or 'eci'",
       read_only=False),
    _P('initial.quaternion', 'double[]', [0.0, 0.0, 0.0, 1.0],
       'x, y, z, w of the body in initial.frame (normalised on load)', read_only=False),
    _P('initial.rate_frame', 'string', 'lvlh', "'eci': initial.body_rate is omega^{B/N}; "
       "'lvlh': it is omega^{B/A}", read_only=False),
    _P('initial.body_rate', 'double[]', [0.0, 0.0, 0.0], 'initial body rate, rad/s, body axes',
       read_only=False),
    _P('wheels.names', 'string[]', [], 'one name per wheel (empty: a plain rigid body)'),
    _P('wheels.axes', 'double[]', [], 'spin axes in body axes, 3 per wheel, normalised on load'),
    _P('wheels.spin_inertia', 'double[]', [], 'wheel spin inertias, kg m^2'),
    _P('wheels.initial_momentum', 'double[]', [], 'initial wheel momenta h_i, N m s '
       '(default 0)'),
    _P('wheels.max_torque', 'double[]', [], 'motor torque limits, N m (default: none)'),
    _P('wheels.max_momentum', 'double[]', [], 'momentum limits, N m s (default: none)'),
    _P('body_torque', 'double[]', [0.0, 0.0, 0.0], 'constant external torque, body axes, N m'),
    _P('fuel_slug.enabled', 'bool', False, 'Problem 6.8 dissipative fuel slug model'),
    _P('fuel_slug.inertia', 'double', 0.0, 'slug inertia J, kg m^2', low=0.0, high=1e12),
    _P('fuel_slug.damping', 'double', 0.0, 'slug viscous damping mu, N m s', low=0.0, high=1e12),
    _P('fuel_slug.initial_rate', 'double[]', [0.0, 0.0, 0.0],
       'slug rate relative to the body sigma, rad/s'),
    _P('dual_spin.enabled', 'bool', False, 'Section 6.12 dual spinner with platform damper; '
       'inertia must then be diagonal (J1, J2, J3)'),
    _P('dual_spin.rotor_inertia', 'double', 0.0, 'rotor axial inertia J, kg m^2', low=0.0,
       high=1e12),
    _P('dual_spin.rotor_rate', 'double', 0.0, 'initial rotor rate relative to the platform, '
       'rad/s', low=-1e6, high=1e6),
    _P('dual_spin.rotor_torque', 'double', 0.0, 'constant rotor spin torque T (6.188), N m',
       low=-1e9, high=1e9),
    _P('dual_spin.damper_mass', 'double', 0.0, 'damper point mass m, kg', low=0.0, high=1e9),
    _P('dual_spin.total_mass', 'double', 0.0, 'total spacecraft mass M, kg', low=0.0, high=1e12),
    _P('dual_spin.damper_arm', 'double', 0.0, 'damper distance l along b1, m', low=-1e3,
       high=1e3),
    _P('dual_spin.damper_stiffness', 'double', 0.0, 'damper spring k, N/m', low=0.0, high=1e12),
    _P('dual_spin.damper_damping', 'double', 0.0, 'damper dashpot c, N s/m', low=0.0, high=1e12),
    _P('dual_spin.initial_z', 'double', 0.0, 'initial damper displacement z, m', low=-1e3,
       high=1e3),
    _P('dual_spin.initial_zdot', 'double', 0.0, 'initial damper rate, m/s', low=-1e3, high=1e3),
    _P('integrator.method', 'string', 'rk4', "'rk4' (fixed step) or 'dop853' (scipy, adaptive, "
       'between publish steps)'),
    _P('integrator.dt', 'double', 0.1, 'RK4 step, s; must divide 1/publish_rate', low=1e-6,
       high=3600.0),
    _P('publish_rate', 'double', 10.0, 'publish rate, Hz of simulated time', low=1e-6,
       high=1e6),
    _P('rate_factor', 'double', 1.0, '1.0 real time, k > 1 k-times faster, 0.0 as fast as '
       'possible', low=0.0, high=1e9, read_only=False),
    _P('lockstep', 'bool', False, 'advance one publish period per received wheel_torque_cmd '
       '(magnetorquer_cmd with magnetorquers and no wheels), or ~/step call'),
    _P('lockstep_timeout', 'double', 0.0, 'lockstep: wall seconds to wait for a '
       'wheel_torque_cmd after publishing a sample; then advance anyway with the held command '
       '(interactive use: the run is then marked non-deterministic); 0 = wait forever',
       low=0.0, high=1e6),
    _P('lockstep_fsw', 'string', 'callback', "lockstep: how the FSW answers. 'callback': one "
       "wheel_torque_cmd per published sample, t = 0 included; 'timer': at the ticks of a "
       'timer on /clock (period lockstep_fsw_period, first tick one period after t = 0): '
       '/clock is published only after every reader acknowledged the sample'),
    _P('lockstep_fsw_period', 'double', 0.0, "lockstep_fsw 'timer': the FSW's tick period, s, "
       'a multiple of the publish period; 0 = the publish period', low=0.0, high=1e6),
    _P('start_paused', 'bool', False, 'wait for ~/pause false or ~/step before advancing'),
    _P('stop_after', 'double', 0.0, 'simulated seconds after which the node finishes and exits '
       '0; 0 = never', low=0.0, high=1e12),
    _P('publish_clock', 'bool', False, 'publish /clock from simulated time'),
    _P('command_timeout', 'double', 0.0, 'simulated seconds after which a command not renewed '
       'falls to zero; 0 = hold', low=0.0, high=1e12),
    _P('record.path', 'string', '', 'directory of the rosbag2/MCAP recording; empty = none'),
    # sensors, actuator errors and command latency (all off by default)
    _P('sensors.seed', 'int', 0, 'seed of every random stream (gyro, star tracker, wheel '
       'speed, wheel torque noise, magnetometer, sun sensor), each derived from it '
       'independently; >= 0'),
    _P('sensors.gyro.rate', 'double', 0.0, 'gyro output rate, Hz; 0 = no gyro; its period '
       'must be a multiple of the publish period', low=0.0, high=1e6),
    _P('sensors.gyro.arw', 'double', 0.0, 'angle random walk sigma_v, rad/s^(1/2)', low=0.0,
       high=1.0),
    _P('sensors.gyro.rrw', 'double', 0.0, 'rate random walk of the bias sigma_u, rad/s^(3/2)',
       low=0.0, high=1.0),
    _P('sensors.gyro.bias', 'double[]', [0.0, 0.0, 0.0], 'initial gyro bias, rad/s, 3 values'),
    _P('sensors.gyro.scale_factor', 'double[]', [0.0, 0.0, 0.0],
       'scale-factor errors per axis (dimensionless, 1e-4 = 100 ppm)'),
    _P('sensors.gyro.misalignment', 'double[]', [0.0, 0.0, 0.0],
       'small-angle rotation vector of the gyro axes relative to the body, rad (each <= 0.1 in '
       'magnitude)'),
    _P('sensors.gyro.quantization', 'double', 0.0, 'gyro output resolution, rad/s; 0 = none',
       low=0.0, high=1.0),
    _P('sensors.star_tracker.rate', 'double', 0.0, 'star tracker output rate, Hz; 0 = none; '
       'its period must be a multiple of the publish period', low=0.0, high=1e6),
    _P('sensors.star_tracker.boresight', 'double[]', [0.0, 0.0, 1.0],
       'star tracker boresight, body axes (normalised on load)'),
    _P('sensors.star_tracker.noise_cross', 'double', 0.0, '1-sigma error about each axis '
       'across the boresight, rad', low=0.0, high=1.0),
    _P('sensors.star_tracker.noise_about', 'double', 0.0, '1-sigma error about the boresight, '
       'rad', low=0.0, high=1.0),
    _P('sensors.wheel_speed.rate', 'double', 0.0, 'wheel speed sensor output rate, Hz; 0 = '
       'none; its period must be a multiple of the publish period', low=0.0, high=1e6),
    _P('sensors.wheel_speed.noise', 'double', 0.0, '1-sigma wheel speed noise, rad/s',
       low=0.0, high=1e6),
    _P('sensors.wheel_speed.quantization', 'double', 0.0, 'wheel speed resolution, rad/s; '
       '0 = none', low=0.0, high=1e6),
    _P('wheels.coulomb_friction', 'double[]', [], 'Coulomb friction per wheel, N m (default '
       '0): opposes the speed relative to the body'),
    _P('wheels.viscous_friction', 'double[]', [], 'viscous friction per wheel, N m s '
       '(default 0)'),
    _P('wheels.max_speed', 'double[]', [], 'speed limit relative to the body per wheel, rad/s '
       '(default: none)'),
    _P('wheels.torque_noise', 'double[]', [], '1-sigma motor torque noise per wheel, N m, '
       'drawn every integrator step (default 0)'),
    _P('command_latency', 'double', 0.0, 'simulated seconds from the reception of a command to '
       'the moment it acts; a multiple of integrator.dt', low=0.0, high=1e6),
    # the space environment (all off by default)
    _P('orbit.epoch', 'string', '', 'UTC of t = 0, ISO 8601 (e.g. 2026-03-20T12:00:00Z); '
       'needed by every environment model; empty = none'),
    _P('environment.magnetic_field', 'string', 'none', "geomagnetic field: 'none', 'dipole' "
       "(IGRF-14's tilted dipole) or 'igrf' (IGRF-14 to degree 13)"),
    _P('environment.interpolation_step', 'double', 10.0, 'simulated seconds between the '
       'evaluations of the field, the Sun and the air density, linear in between; 0 = at '
       'every publish period', low=0.0, high=86400.0),
    _P('disturbances.residual_dipole', 'double[]', [0.0, 0.0, 0.0], 'residual magnetic dipole '
       'of the spacecraft, A m^2, body axes: torque m x B'),
    _P('disturbances.drag', 'bool', False, 'aerodynamic drag torque on the facets'),
    _P('disturbances.srp', 'bool', False, 'solar radiation pressure torque on the facets'),
    _P('facets.names', 'string[]', [], 'one name per flat plate of the surface model'),
    _P('facets.area', 'double[]', [], 'plate areas, m^2, one per facet'),
    _P('facets.normals', 'double[]', [], 'outward plate normals, body axes, 3 per facet '
       '(normalised on load)'),
    _P('facets.centers', 'double[]', [], 'centres of pressure from the centre of mass, m, body '
       'axes, 3 per facet (default 0)'),
    _P('facets.drag_coefficient', 'double[]', [], 'drag coefficients Cd per facet (default 2.2)'),
    _P('facets.specular', 'double[]', [], 'specular reflectivity per facet, 0..1 (default 0)'),
    _P('facets.diffuse', 'double[]', [], 'diffuse reflectivity per facet, 0..1, specular + '
       'diffuse <= 1 (default 0)'),
    # magnetorquers and magnetometer
    _P('magnetorquers.names', 'string[]', [], 'one name per magnetorquer rod (empty: none); '
       'needs a field model'),
    _P('magnetorquers.axes', 'double[]', [], 'rod axes in body axes, 3 per rod, normalised '
       'on load'),
    _P('magnetorquers.max_dipole', 'double[]', [], 'largest dipole per rod, A m^2, each > 0: '
       'a command beyond it is clamped'),
    _P('sensors.magnetometer.rate', 'double', 0.0, 'magnetometer output rate, Hz; 0 = none; '
       'its period must be a multiple of the publish period; needs a field model', low=0.0,
       high=1e6),
    _P('sensors.magnetometer.noise', 'double', 0.0, '1-sigma white noise per axis, T',
       low=0.0, high=1e-3),
    _P('sensors.magnetometer.bias', 'double[]', [0.0, 0.0, 0.0], 'constant bias, T, 3 values'),
    _P('sensors.magnetometer.scale_factor', 'double[]', [0.0, 0.0, 0.0],
       'scale-factor errors per axis (dimensionless)'),
    _P('sensors.magnetometer.misalignment', 'double[]', [0.0, 0.0, 0.0],
       'small-angle rotation vector of the sensor axes relative to the body, rad (each <= 0.1 '
       'in magnitude)'),
    _P('sensors.magnetometer.quantization', 'double', 0.0, 'output resolution, T; 0 = none',
       low=0.0, high=1e-3),
    _P('sensors.magnetometer.torquer_coupling', 'double[]', [], 'field of the rods at the '
       'sensor, T per A m^2, row-major 3 x N rods (empty: none): B_meas += C m_applied'),
    # sun sensors and star-tracker exclusions
    _P('sensors.sun.rate', 'double', 0.0, 'coarse sun sensor output rate, Hz; 0 = none; its '
       'period must be a multiple of the publish period; needs orbit.epoch', low=0.0,
       high=1e6),
    _P('sensors.sun.normals', 'double[]', [1.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0,
                                           -1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, -1.0],
       'sun sensor head normals, body axes, 3 per head (normalised on load; default six heads '
       'along +x, -x, +y, -y, +z, -z); at least 3 heads whose normals span the body axes'),
    _P('sensors.sun.field_of_view', 'double[]', [math.pi / 2], 'half-angle field of view of '
       'each head, rad, in (0, pi/2]: one value for every head or one per head'),
    _P('sensors.sun.noise', 'double', 0.0, "1-sigma noise on each head's normalised reading "
       '(1 = the full Sun on its normal)', low=0.0, high=1.0),
    _P('sensors.sun.quantization', 'double', 0.0, 'resolution of the normalised head '
       'readings; 0 = none', low=0.0, high=1.0),
    _P('sensors.star_tracker.sun_exclusion', 'double', 0.0, 'no star tracker measurement '
       'while the boresight is within this angle of the Sun (not in umbra), deg; 0 = none; '
       'needs orbit.epoch', low=0.0, high=180.0),
    _P('sensors.star_tracker.earth_exclusion', 'double', 0.0, 'no star tracker measurement '
       "while the boresight is within this angle of the Earth's limb (or inside its disc), "
       'deg; 0 = none; needs orbit.epoch', low=0.0, high=180.0),
)
SPECS = {p.name: p for p in PARAMETERS}


@dataclass(frozen=True)
class WheelConfig:
    """One wheel: unit axis (body), spin inertia kg m^2, initial momentum, limits (0 = none)."""

    name: str
    axis: tuple[float, ...]
    spin_inertia: float
    initial_momentum: float
    max_torque: float
    max_momentum: float
    coulomb_friction: float = 0.0
    viscous_friction: float = 0.0
    max_speed: float = 0.0
    torque_noise: float = 0.0


@dataclass(frozen=True)
class FuelSlugConfig:
    """Problem 6.8 slug: inertia J (kg m^2), damping mu (N m s), initial sigma (rad/s)."""

    inertia: float
    damping: float
    initial_rate: tuple[float, ...]


@dataclass(frozen=True)
class DualSpinConfig:
    """Section 6.12 rotor and damper properties and initial state (SI units)."""

    rotor_inertia: float
    rotor_rate: float
    rotor_torque: float
    damper_mass: float
    total_mass: float
    damper_arm: float
    damper_stiffness: float
    damper_damping: float
    initial_z: float
    initial_zdot: float


@dataclass(frozen=True)
class GyroConfig:
    """Rate gyro: output period (s), ARW, RRW, bias, scale factor, misalignment, resolution."""

    period: float
    arw: float
    rrw: float
    bias: tuple[float, ...]
    scale_factor: tuple[float, ...]
    misalignment: tuple[float, ...]
    quantization: float


@dataclass(frozen=True)
class StarTrackerConfig:
    """Star tracker: output period (s), boresight (body, unit), 1-sigma errors (rad)."""

    period: float
    boresight: tuple[float, ...]
    noise_cross: float
    noise_about: float
    sun_exclusion: float = 0.0
    """Half-angle about the Sun (rad) in which no measurement is made; 0 = none."""
    earth_exclusion: float = 0.0
    """Angle above the Earth's limb (rad) below which no measurement is made; 0 = none."""

    @property
    def excludes(self) -> bool:
        """Tell whether an exclusion angle is set (some samples may be dropped)."""
        return self.sun_exclusion > 0.0 or self.earth_exclusion > 0.0


@dataclass(frozen=True)
class WheelSpeedConfig:
    """Wheel speed sensor: output period (s), 1-sigma noise and resolution (rad/s)."""

    period: float
    noise: float
    quantization: float


@dataclass(frozen=True)
class SunSensorConfig:
    """
    Coarse sun sensor heads: output period (s), unit normals (body), fields of view (rad).

    One normal and one half-angle field of view per head; ``noise`` and ``quantization`` are
    of the normalised reading (1 = the full Sun on the head's normal).
    """

    period: float
    normals: tuple[tuple[float, float, float], ...]
    field_of_view: tuple[float, ...]
    noise: float
    quantization: float


@dataclass(frozen=True)
class SensorsConfig:
    """The seed and the enabled sensors (None = off)."""

    seed: int
    gyro: GyroConfig | None = None
    star_tracker: StarTrackerConfig | None = None
    wheel_speed: WheelSpeedConfig | None = None
    sun: SunSensorConfig | None = None


@dataclass(frozen=True)
class SimConfig:
    """The validated configuration handed to the simulation engine."""

    scenario: str
    inertia: tuple[float, ...]
    orbit: CircularOrbit
    gravity_gradient: bool
    initial_frame: str
    initial_quaternion: tuple[float, ...]
    initial_rate_frame: str
    initial_body_rate: tuple[float, ...]
    wheels: tuple[WheelConfig, ...]
    body_torque: tuple[float, ...]
    fuel_slug: FuelSlugConfig | None
    dual_spin: DualSpinConfig | None
    method: str
    dt: float
    publish_rate: float
    rate_factor: float
    lockstep: bool
    lockstep_timeout: float
    start_paused: bool
    stop_after: float
    publish_clock: bool
    command_timeout: float
    record_path: str
    sensors: SensorsConfig | None = None
    command_latency: float = 0.0
    lockstep_fsw: str = 'callback'
    lockstep_tick: int = 1
    """lockstep_fsw 'timer': publish periods per FSW tick."""
    environment: EnvironmentConfig = EnvironmentConfig()
    """The space environment (epoch, field, disturbance torques); all off by default."""
    magnetorquers: tuple[MagnetorquerConfig, ...] = ()
    """The magnetorquer rods, in ``magnetorquers.names`` order (empty: none)."""
    magnetometer: MagnetometerConfig | None = None
    """The magnetometer (None: off)."""

    @functools.cached_property
    def steps_per_publish(self) -> int:
        """Integrator steps in one publish period (computed once: read every period)."""
        return int(round(1.0 / (self.publish_rate * self.dt)))

    def is_fsw_tick(self, n: int) -> bool:
        """Tell whether sample ``n`` (t = n / publish_rate) is a tick of a 'timer' FSW."""
        return n > 0 and n % self.lockstep_tick == 0

    @property
    def model_kind(self) -> str:
        """'gyrostat', 'fuel_slug' or 'dual_spin'."""
        if self.fuel_slug is not None:
            return 'fuel_slug'
        if self.dual_spin is not None:
            return 'dual_spin'
        return 'gyrostat'


def defaults() -> dict[str, object]:
    """Return every parameter's default (None for required ones)."""
    return {p.name: p.default for p in PARAMETERS}


def check_known(given: Iterable[str], declared: Iterable[str]) -> None:
    """
    Refuse a parameter that is given (override, params-file entry) but never declared.

    ``given``: the names set for this node; ``declared``: the names the node declared (this
    table and rclpy's own, such as ``use_sim_time``). Names under ``qos_overrides.`` belong to
    rclpy's QoS-override mechanism and are left to it. Raises :class:`ConfigError` for the first
    unknown name (sorted), naming the closest declared name (difflib) and any other unknown.
    """
    names = sorted(declared)
    unknown = sorted(n for n in given if n not in names and not n.startswith('qos_overrides.'))
    if not unknown:
        return

    def closest(name: str) -> str:
        return difflib.get_close_matches(name, names, n=1, cutoff=0.0)[0]
    rule = f"no such parameter; closest declared name: '{closest(unknown[0])}'"
    if len(unknown) > 1:
        rule += '; also unknown: ' + ', '.join(f"'{n}' (closest '{closest(n)}')"
                                               for n in unknown[1:])
    raise ConfigError(unknown[0], rule)


EXACT_INTEGER = 2 ** 53
"""Largest magnitude up to which a double holds every integer: an int beyond it is refused."""


def _given(x: object) -> str:
    """Describe a value in an error message: its kind and its text."""
    if isinstance(x, bool):
        return f'the bool {x}'
    if isinstance(x, str):
        return f'the string {x!r}'
    if isinstance(x, numbers.Integral):
        return f'the integer {x}'
    return repr(x)


def as_double(name: str, x: object) -> float:
    """
    Return ``x``, given for the double parameter ``name``, as a float; ConfigError if it is none.

    An integer is taken exactly: up to 2**53 in magnitude every integer is a double; beyond,
    most are not, and such an integer is refused rather than rounded.
    """
    if isinstance(x, bool) or not isinstance(x, numbers.Real):
        raise ConfigError(name, f'must be of type double (got {_given(x)})')
    if isinstance(x, numbers.Integral):
        if abs(int(x)) > EXACT_INTEGER:
            raise ConfigError(name, f'the integer {int(x)} is not exactly a double (|n| > 2**53 '
                                    f'= {EXACT_INTEGER}): write it as a double')
        return float(int(x))
    return float(x)


def parameter_value(name: str, v: object) -> object:
    """
    Return ``v`` as rclpy wants it for parameter ``name``: integers given for doubles exact.

    Tuples and numpy arrays become lists; an integer for a double (or in a double array) goes
    through :func:`as_double` (ConfigError beyond 2**53). Other values are returned as given.
    """
    spec = SPECS.get(name)
    if isinstance(v, tuple):
        v = list(v)
    if hasattr(v, 'tolist'):
        v = v.tolist()
    if spec is not None and spec.type == 'double' and isinstance(v, numbers.Integral) \
            and not isinstance(v, bool):
        return as_double(name, v)
    if spec is not None and spec.type == 'double[]' and isinstance(v, list):
        return [as_double(name, x) if isinstance(x, numbers.Integral)
                and not isinstance(x, bool) else x for x in v]
    return v


class _Sequence(Protocol):
    """What :func:`_is_sequence` accepts: a sized iterable (not a string)."""

    def __len__(self) -> int: ...

    def __iter__(self) -> Iterator[object]: ...


def _is_sequence(v: object) -> TypeGuard[_Sequence]:
    return hasattr(v, '__len__') and hasattr(v, '__iter__') and not isinstance(v, (str, bytes))


def declared_value(name: str, value: object) -> object:
    """
    Return ``value`` as the type ``name`` is declared with, integers for doubles converted.

    For the node's parameters as rclpy hands them over (params file, ``-p``, a run-time set):
    an int (or ints in an array) given for a double (array) becomes its exact float
    (:func:`as_double`); any other type than the declared one raises :class:`ConfigError`.
    """
    kind = SPECS[name].type
    if kind == 'double':
        return as_double(name, value)
    if kind == 'double[]':
        if not _is_sequence(value):
            raise ConfigError(name, f'must be of type double[] (got {_given(value)})')
        return [as_double(name, x) for x in value]
    scalar = {'bool': bool, 'int': numbers.Integral, 'string': str}.get(kind)
    if scalar is not None:
        if isinstance(value, scalar) and (kind == 'bool' or not isinstance(value, bool)):
            return value
        raise ConfigError(name, f'must be of type {kind} (got {_given(value)})')
    if not _is_sequence(value) or not all(isinstance(x, str) for x in value):
        raise ConfigError(name, f'must be of type {kind} (got {_given(value)})')
    return list(value)


def _finite(name: str, values: Iterable[float]) -> None:
    for v in values:
        if not math.isfinite(v):
            raise ConfigError(name, f'must be finite (got {v})')


def _array(v: object, name: str, length: int | None = None) -> tuple[float, ...]:
    if v is not None and not _is_sequence(v):
        raise ConfigError(name, f'must be of type double[] (got {_given(v)})')
    vals = [as_double(name, x) for x in (v or [])]
    _finite(name, vals)
    if length is not None and len(vals) != length:
        raise ConfigError(name, f'must have {length} elements (got {len(vals)})')
    return tuple(vals)


def _per_wheel(v: object, name: str, n: int, default: float,
               each: str = 'wheel in wheels.names') -> tuple[float, ...]:
    vals = _array(v, name)
    if not vals:
        return (default,) * n
    if len(vals) != n:
        raise ConfigError(name, f'must have one value per {each} ({n}), got {len(vals)}')
    return vals


def build_config(values: Mapping[str, object]) -> SimConfig:
    """
    Validate parameter values (a dict name -> value) into a :class:`SimConfig`.

    Missing names take their defaults; a required parameter missing raises ConfigError.
    """
    v: dict[str, Any] = defaults()
    unknown = set(values) - set(v)
    if unknown:
        name = sorted(unknown)[0]
        raise ConfigError(name, 'unknown parameter')
    v.update({k: x for k, x in values.items() if x is not None})
    for p in PARAMETERS:
        x = v[p.name]
        if x is None:
            raise ConfigError(p.name, 'is required: ' + p.description)
        if p.type == 'double':
            x = as_double(p.name, x)
            _finite(p.name, [x])
            if p.low is not None and p.high is not None and not p.low <= x <= p.high:
                raise ConfigError(p.name, f'must be in [{p.low:g}, {p.high:g}] (got {x:g})')
            v[p.name] = x
        elif p.type == 'int' and (isinstance(x, bool) or not isinstance(x, int)):
            raise ConfigError(p.name, f'must be an integer (got {x!r})')
        elif p.type == 'bool' and not isinstance(x, bool):
            raise ConfigError(p.name, f'must be a bool (got {x!r})')
        elif p.type == 'string' and not isinstance(x, str):
            raise ConfigError(p.name, f'must be a string (got {x!r})')

    try:
        j = inertia_mod.validate(_array(v['inertia'], 'inertia', 9))
    except inertia_mod.InertiaError as e:
        raise ConfigError('inertia', str(e)) from None
    inertia = tuple(float(x) for x in j.reshape(9))

    if v['orbit.rate'] <= 0.0 and v['orbit.altitude'] < 0.0:
        raise ConfigError('orbit.altitude', 'must be >= 0 m (below the surface is no orbit)')
    orbit = CircularOrbit.from_altitude(v['orbit.altitude'], v['orbit.rate'],
                                        v['orbit.inclination'], v['orbit.raan'],
                                        v['orbit.arg_latitude'])

    frame = v['initial.frame']
    if frame not in ('lvlh', 'eci'):
        raise ConfigError('initial.frame', f"must be 'lvlh' or 'eci' (got {frame!r})")
    rate_frame = v['initial.rate_frame']
    if rate_frame not in ('lvlh', 'eci'):
        raise ConfigError('initial.rate_frame', f"must be 'lvlh' or 'eci' (got {rate_frame!r})")
    q = _array(v['initial.quaternion'], 'initial.quaternion', 4)
    nq = math.sqrt(sum(a * a for a in q))
    if not nq > 1e-9:
        raise ConfigError('initial.quaternion', 'must have a non-zero norm')
    q = tuple(a / nq for a in q)
    rate = _array(v['initial.body_rate'], 'initial.body_rate', 3)
    body_torque = _array(v['body_torque'], 'body_torque', 3)

    names = tuple(str(s) for s in (v['wheels.names'] or []))
    if len(set(names)) != len(names):
        raise ConfigError('wheels.names', 'names must be unique')
    nw = len(names)
    axes = _array(v['wheels.axes'], 'wheels.axes')
    if len(axes) != 3 * nw:
        raise ConfigError('wheels.axes', f'must have 3 values per wheel in wheels.names '
                                         f'({3 * nw}), got {len(axes)}')
    js = _array(v['wheels.spin_inertia'], 'wheels.spin_inertia')
    if len(js) != nw:
        raise ConfigError('wheels.spin_inertia', f'must have one value per wheel in '
                                                 f'wheels.names ({nw}), got {len(js)}')
    h0 = _per_wheel(v['wheels.initial_momentum'], 'wheels.initial_momentum', nw, 0.0)
    umax = _per_wheel(v['wheels.max_torque'], 'wheels.max_torque', nw, 0.0)
    hmax = _per_wheel(v['wheels.max_momentum'], 'wheels.max_momentum', nw, 0.0)
    errors = _wheel_errors(v, names)
    wheels = []
    for i, name in enumerate(names):
        a = axes[3 * i: 3 * i + 3]
        na = math.sqrt(sum(x * x for x in a))
        if not na > 1e-12:
            raise ConfigError('wheels.axes', f'axis of wheel {name!r} has zero length')
        if not js[i] > 0.0:
            raise ConfigError('wheels.spin_inertia', f'must be > 0 (wheel {name!r})')
        if umax[i] < 0.0:
            raise ConfigError('wheels.max_torque', f'must be >= 0 (wheel {name!r}; 0 = none)')
        if hmax[i] < 0.0:
            raise ConfigError('wheels.max_momentum', f'must be >= 0 (wheel {name!r}; 0 = none)')
        if hmax[i] > 0.0 and abs(h0[i]) > hmax[i]:
            raise ConfigError('wheels.initial_momentum',
                              f'|h| of wheel {name!r} exceeds wheels.max_momentum')
        wheels.append(WheelConfig(name, tuple(x / na for x in a), js[i], h0[i], umax[i],
                                  hmax[i], *errors[i]))

    slug = None
    if v['fuel_slug.enabled']:
        if nw:
            raise ConfigError('fuel_slug.enabled', 'the fuel slug model has no wheels')
        if not v['fuel_slug.inertia'] > 0.0:
            raise ConfigError('fuel_slug.inertia', 'must be > 0 when fuel_slug.enabled')
        slug = FuelSlugConfig(v['fuel_slug.inertia'], v['fuel_slug.damping'],
                              _array(v['fuel_slug.initial_rate'], 'fuel_slug.initial_rate', 3))
    dual = None
    if v['dual_spin.enabled']:
        if nw or slug is not None:
            raise ConfigError('dual_spin.enabled', 'the dual spinner has no wheels or slug')
        if any(abs(inertia[k]) > 0.0 for k in (1, 2, 3, 5, 6, 7)):
            raise ConfigError('inertia', 'must be diagonal (principal axes) for dual_spin')
        for key in ('rotor_inertia', 'damper_mass'):
            if not v['dual_spin.' + key] > 0.0:
                raise ConfigError('dual_spin.' + key, 'must be > 0 when dual_spin.enabled')
        if not v['dual_spin.total_mass'] > v['dual_spin.damper_mass']:
            raise ConfigError('dual_spin.total_mass', 'must exceed dual_spin.damper_mass')
        dual = DualSpinConfig(*(v['dual_spin.' + k] for k in (
            'rotor_inertia', 'rotor_rate', 'rotor_torque', 'damper_mass', 'total_mass',
            'damper_arm', 'damper_stiffness', 'damper_damping', 'initial_z', 'initial_zdot')))

    method = v['integrator.method']
    if method not in ('rk4', 'dop853'):
        raise ConfigError('integrator.method', f"must be 'rk4' or 'dop853' (got {method!r})")
    dt = v['integrator.dt']
    if not dt > 0.0:
        raise ConfigError('integrator.dt', 'must be > 0')
    period = 1.0 / v['publish_rate']
    k = round(period / dt)
    if k < 1 or abs(k * dt - period) > 1e-9 * period:
        raise ConfigError('integrator.dt', f'must divide the publish period 1/publish_rate = '
                                           f'{period:g} s (got {dt:g} s)')
    if (slug is not None or dual is not None) and v['gravity_gradient']:
        raise ConfigError('gravity_gradient', 'is not modelled for the fuel slug or the dual '
                                              'spinner: set it false')
    sensors = _sun_and_exclusions(v, _sensors(v, nw, period), period)
    latency = v['command_latency']
    if latency > 0.0 and abs(round(latency / dt) * dt - latency) > 1e-9 * max(latency, dt):
        raise ConfigError('command_latency', f'must be a multiple of integrator.dt = {dt:g} s '
                                             f'(got {latency:g} s)')
    off_period = abs(round(latency / period) * period - latency)
    if latency > 0.0 and method == 'dop853' and off_period > 1e-9 * period:
        raise ConfigError('command_latency', f'must be a multiple of the publish period '
                                             f'{period:g} s with integrator.method dop853')
    environment = _environment(v, v['stop_after'])
    fsw = v['lockstep_fsw']
    if fsw not in ('callback', 'timer'):
        raise ConfigError('lockstep_fsw', f"must be 'callback' or 'timer' (got {fsw!r})")
    tick = 1
    if v['lockstep_fsw_period'] > 0.0:
        tick = round(v['lockstep_fsw_period'] / period)
        if tick < 1 or abs(tick * period - v['lockstep_fsw_period']) > 1e-9 * period:
            raise ConfigError('lockstep_fsw_period', f'must be a multiple of the publish period '
                                                     f'1/publish_rate = {period:g} s (got '
                                                     f"{v['lockstep_fsw_period']:g} s)")
    return SimConfig(
        scenario=v['scenario'], inertia=inertia, orbit=orbit,
        gravity_gradient=v['gravity_gradient'], initial_frame=frame, initial_quaternion=q,
        initial_rate_frame=rate_frame, initial_body_rate=rate, wheels=tuple(wheels),
        body_torque=body_torque, fuel_slug=slug, dual_spin=dual, method=method, dt=dt,
        publish_rate=v['publish_rate'], rate_factor=v['rate_factor'], lockstep=v['lockstep'],
        lockstep_timeout=v['lockstep_timeout'], start_paused=v['start_paused'],
        stop_after=v['stop_after'],
        publish_clock=v['publish_clock'], command_timeout=v['command_timeout'],
        record_path=v['record.path'], sensors=sensors, command_latency=latency,
        lockstep_fsw=fsw, lockstep_tick=tick, environment=environment,
        **_magnetics(v, environment, period))


def _environment(v: Mapping[str, Any], stop_after: float) -> EnvironmentConfig:
    """Validate the epoch, the field model, the disturbances and the facets."""
    epoch = v['orbit.epoch']
    try:
        days0 = time_frames.epoch_days(epoch) if epoch else 0.0
    except ValueError:
        raise ConfigError('orbit.epoch', 'must be ' + time_frames.EPOCH_RULE) from None
    model = v['environment.magnetic_field']
    if model not in FIELD_MODELS:
        raise ConfigError('environment.magnetic_field',
                          f"must be one of {', '.join(FIELD_MODELS)} (got {model!r})")
    m = _array(v['disturbances.residual_dipole'], 'disturbances.residual_dipole', 3)
    names = tuple(str(s) for s in (v['facets.names'] or []))
    if len(set(names)) != len(names):
        raise ConfigError('facets.names', 'names must be unique')
    nf = len(names)
    area = _array(v['facets.area'], 'facets.area')
    if len(area) != nf:
        raise ConfigError('facets.area', f'must have one value per facet in facets.names '
                                         f'({nf}), got {len(area)}')
    normals = _array(v['facets.normals'], 'facets.normals')
    if len(normals) != 3 * nf:
        raise ConfigError('facets.normals', f'must have 3 values per facet in facets.names '
                                            f'({3 * nf}), got {len(normals)}')
    centers = _array(v['facets.centers'], 'facets.centers') or (0.0,) * (3 * nf)
    if len(centers) != 3 * nf:
        raise ConfigError('facets.centers', f'must have 3 values per facet in facets.names '
                                            f'({3 * nf}) or none, got {len(centers)}')
    each = 'facet in facets.names'
    cd = _per_wheel(v['facets.drag_coefficient'], 'facets.drag_coefficient', nf, 2.2, each)
    spec = _per_wheel(v['facets.specular'], 'facets.specular', nf, 0.0, each)
    diff = _per_wheel(v['facets.diffuse'], 'facets.diffuse', nf, 0.0, each)
    for i, name in enumerate(names):
        if not area[i] >= 0.0:
            raise ConfigError('facets.area', f'must be >= 0 (facet {name!r})')
        if not math.sqrt(sum(x * x for x in normals[3 * i: 3 * i + 3])) > 1e-12:
            raise ConfigError('facets.normals', f'normal of facet {name!r} has zero length')
        if not cd[i] >= 0.0:
            raise ConfigError('facets.drag_coefficient', f'must be >= 0 (facet {name!r})')
        if not (0.0 <= spec[i] <= 1.0 and 0.0 <= diff[i] <= 1.0 and spec[i] + diff[i] <= 1.0):
            raise ConfigError('facets.specular', f'specular and diffuse must each be in [0, 1] '
                                                 f'with a sum <= 1 (facet {name!r})')
    drag, srp = v['disturbances.drag'], v['disturbances.srp']
    needs = [n for n, on in (('environment.magnetic_field', model != 'none'),
                             ('disturbances.drag', drag), ('disturbances.srp', srp)) if on]
    if needs and not epoch:
        raise ConfigError(needs[0], "needs orbit.epoch (the Earth's rotation, the field and "
                                    'the Sun depend on the date)')
    if any(m) and model == 'none':
        raise ConfigError('disturbances.residual_dipole', 'needs environment.magnetic_field '
                                                          "'dipole' or 'igrf'")
    if (drag or srp) and not nf:
        raise ConfigError('disturbances.drag' if drag else 'disturbances.srp',
                          'needs the surface: facets.names, facets.area, facets.normals')
    if model != 'none':
        first = time_frames.decimal_year(days0)
        last = time_frames.decimal_year(days0 + stop_after / time_frames.SECONDS_PER_DAY)
        if not (magnetic.YEAR_MIN <= first and last <= magnetic.YEAR_MAX):
            raise ConfigError('orbit.epoch', f'IGRF-14 covers {magnetic.YEAR_MIN:g}-'
                                             f'{magnetic.YEAR_MAX:g}: the run spans '
                                             f'{first:.3f}-{last:.3f}')
    plates = plates_of(names, area, normals, centers, cd, spec, diff)
    return EnvironmentConfig(epoch=epoch, magnetic_field=model,
                             interpolation_step=v['environment.interpolation_step'],
                             residual_dipole=(m[0], m[1], m[2]), drag=drag, srp=srp, plates=plates,
                             plate_names=names)


def _wheel_errors(v: Mapping[str, Any], names: Sequence[str]) -> list[tuple[float, ...]]:
    """Per wheel (coulomb, viscous, max_speed, torque_noise), validated (>= 0)."""
    nw = len(names)
    cols = []
    for key in ('coulomb_friction', 'viscous_friction', 'max_speed', 'torque_noise'):
        name = 'wheels.' + key
        vals = _per_wheel(v[name], name, nw, 0.0)
        for wheel, x in zip(names, vals):
            if x < 0.0:
                raise ConfigError(name, f'must be >= 0 (wheel {wheel!r}; 0 = none)')
        cols.append(vals)
    return list(zip(*cols)) if nw else []


def _sensor_period(v: Mapping[str, Any], name: str, publish_period: float) -> float | None:
    """Output period (s) of a sensor rate (Hz), a multiple of the publish period; None = off."""
    rate = v[name]
    if not rate > 0.0:
        return None
    period = 1.0 / rate
    k = round(period / publish_period)
    if k < 1 or abs(k * publish_period - period) > 1e-9 * period:
        raise ConfigError(name, f'its period 1/rate = {period:g} s must be a multiple of the '
                                f'publish period 1/publish_rate = {publish_period:g} s')
    return k * publish_period


def _sensors(v: Mapping[str, Any], nw: int, publish_period: float) -> SensorsConfig:
    """Build the sensors block of the configuration (seed; None for each sensor off)."""
    seed = v['sensors.seed']
    if seed < 0:
        raise ConfigError('sensors.seed', f'must be >= 0 (got {seed})')
    gyro = star = speed = None
    period = _sensor_period(v, 'sensors.gyro.rate', publish_period)
    if period is not None:
        mis = _array(v['sensors.gyro.misalignment'], 'sensors.gyro.misalignment', 3)
        if any(abs(x) > 0.1 for x in mis):
            raise ConfigError('sensors.gyro.misalignment', 'small angles only: |.| <= 0.1 rad')
        gyro = GyroConfig(period, v['sensors.gyro.arw'], v['sensors.gyro.rrw'],
                          _array(v['sensors.gyro.bias'], 'sensors.gyro.bias', 3),
                          _array(v['sensors.gyro.scale_factor'], 'sensors.gyro.scale_factor', 3),
                          mis, v['sensors.gyro.quantization'])
    period = _sensor_period(v, 'sensors.star_tracker.rate', publish_period)
    if period is not None:
        b = _array(v['sensors.star_tracker.boresight'], 'sensors.star_tracker.boresight', 3)
        nb = math.sqrt(sum(x * x for x in b))
        if not nb > 1e-12:
            raise ConfigError('sensors.star_tracker.boresight', 'must have a non-zero length')
        star = StarTrackerConfig(period, tuple(x / nb for x in b),
                                 v['sensors.star_tracker.noise_cross'],
                                 v['sensors.star_tracker.noise_about'])
    period = _sensor_period(v, 'sensors.wheel_speed.rate', publish_period)
    if period is not None:
        if nw == 0:
            raise ConfigError('sensors.wheel_speed.rate', 'needs wheels (wheels.names is empty)')
        speed = WheelSpeedConfig(period, v['sensors.wheel_speed.noise'],
                                 v['sensors.wheel_speed.quantization'])
    return SensorsConfig(seed, gyro, star, speed)


@dataclass(frozen=True)
class MagnetorquerConfig:
    """One magnetorquer rod: name, unit axis (body), largest dipole (A m^2, > 0)."""

    name: str
    axis: tuple[float, float, float]
    max_dipole: float


@dataclass(frozen=True)
class MagnetometerConfig:
    """
    Three-axis magnetometer: output period (s), errors (T; dimensionless; rad), rod coupling.

    ``coupling``: the rods' field at the sensor, T per A m^2, row-major 3 x N rods (N the
    rods in ``magnetorquers.names``; zeros when not given).
    """

    period: float
    noise: float
    bias: tuple[float, ...]
    scale_factor: tuple[float, ...]
    misalignment: tuple[float, ...]
    quantization: float
    coupling: tuple[float, ...]


_NEEDS_FIELD = "needs environment.magnetic_field 'dipole' or 'igrf'"


def _magnetics(v: Mapping[str, Any], environment: EnvironmentConfig,
               publish_period: float) -> dict[str, Any]:
    """
    Validate the magnetorquers and the magnetometer: the SimConfig fields they fill.

    Both need a field model (the torque is m x B; the sensor measures B).
    """
    names = tuple(str(s) for s in (v['magnetorquers.names'] or []))
    if len(set(names)) != len(names):
        raise ConfigError('magnetorquers.names', 'names must be unique')
    nr = len(names)
    axes = _array(v['magnetorquers.axes'], 'magnetorquers.axes')
    if len(axes) != 3 * nr:
        raise ConfigError('magnetorquers.axes', f'must have 3 values per rod in '
                                                f'magnetorquers.names ({3 * nr}), got '
                                                f'{len(axes)}')
    limits = _array(v['magnetorquers.max_dipole'], 'magnetorquers.max_dipole')
    if len(limits) != nr:
        raise ConfigError('magnetorquers.max_dipole', f'must have one value per rod in '
                                                      f'magnetorquers.names ({nr}), got '
                                                      f'{len(limits)}')
    field_model = environment.magnetic_field != 'none'
    if nr and not field_model:
        raise ConfigError('magnetorquers.names', _NEEDS_FIELD + ' (the torque is m x B)')
    rods = []
    for i, name in enumerate(names):
        a = axes[3 * i: 3 * i + 3]
        na = math.sqrt(sum(x * x for x in a))
        if not na > 1e-12:
            raise ConfigError('magnetorquers.axes', f'axis of rod {name!r} has zero length')
        if not limits[i] > 0.0:
            raise ConfigError('magnetorquers.max_dipole', f'must be > 0 (rod {name!r})')
        rods.append(MagnetorquerConfig(name, (a[0] / na, a[1] / na, a[2] / na), limits[i]))
    meter = None
    period = _sensor_period(v, 'sensors.magnetometer.rate', publish_period)
    if period is not None:
        if not field_model:
            raise ConfigError('sensors.magnetometer.rate', _NEEDS_FIELD)
        key = 'sensors.magnetometer.'
        mis = _array(v[key + 'misalignment'], key + 'misalignment', 3)
        if any(abs(x) > 0.1 for x in mis):
            raise ConfigError(key + 'misalignment', 'small angles only: |.| <= 0.1 rad')
        coupling = _array(v[key + 'torquer_coupling'], key + 'torquer_coupling')
        if coupling and len(coupling) != 3 * nr:
            raise ConfigError(key + 'torquer_coupling', f'must have 3 x {nr} values (row-major, '
                                                        f'one column per rod in '
                                                        f'magnetorquers.names) or none, got '
                                                        f'{len(coupling)}')
        bias = _array(v[key + 'bias'], key + 'bias', 3)
        scale = _array(v[key + 'scale_factor'], key + 'scale_factor', 3)
        meter = MagnetometerConfig(period, v[key + 'noise'], bias, scale, mis,
                                   v[key + 'quantization'], coupling or (0.0,) * (3 * nr))
    return {'magnetorquers': tuple(rods), 'magnetometer': meter}


SUN_NEEDS_EPOCH = "needs orbit.epoch (the Sun's direction and the eclipse depend on the date)"


def _sun_and_exclusions(v: Mapping[str, Any], sensors: SensorsConfig,
                        publish_period: float) -> SensorsConfig:
    """Add the sun sensor and the star tracker's exclusion angles to the sensors block."""
    epoch = bool(v['orbit.epoch'])
    star = sensors.star_tracker
    if star is not None:
        for name in ('sensors.star_tracker.sun_exclusion', 'sensors.star_tracker.earth_exclusion'):
            if v[name] > 0.0 and not epoch:
                raise ConfigError(name, SUN_NEEDS_EPOCH)
        star = dataclasses.replace(
            star, sun_exclusion=math.radians(v['sensors.star_tracker.sun_exclusion']),
            earth_exclusion=math.radians(v['sensors.star_tracker.earth_exclusion']))
    period = _sensor_period(v, 'sensors.sun.rate', publish_period)
    if period is None:
        return dataclasses.replace(sensors, star_tracker=star)
    if not epoch:
        raise ConfigError('sensors.sun.rate', SUN_NEEDS_EPOCH)
    flat = _array(v['sensors.sun.normals'], 'sensors.sun.normals')
    if len(flat) % 3 or len(flat) < 9:
        raise ConfigError('sensors.sun.normals', f'must have 3 values per head and at least 3 '
                                                 f'heads (got {len(flat)} values)')
    normals = []
    for i in range(len(flat) // 3):
        x, y, z = flat[3 * i: 3 * i + 3]
        n = math.sqrt(x * x + y * y + z * z)
        if not n > 1e-12:
            raise ConfigError('sensors.sun.normals', f'normal of head {i} has zero length')
        normals.append((x / n, y / n, z / n))
    if sun_sensor.smallest_eigenvalue(normals) < sun_sensor.MIN_EIGENVALUE:
        raise ConfigError('sensors.sun.normals', 'the normals must span the body axes (not all '
                                                 f'in one plane: the smallest eigenvalue of N^T '
                                                 f'N must be >= {sun_sensor.MIN_EIGENVALUE:g})')
    fov = _array(v['sensors.sun.field_of_view'], 'sensors.sun.field_of_view')
    if len(fov) == 1:
        fov = fov * len(normals)
    elif len(fov) != len(normals):
        raise ConfigError('sensors.sun.field_of_view', f'must have one value for every head or '
                                                       f'one per head in sensors.sun.normals '
                                                       f'({len(normals)}), got {len(fov)}')
    for i, f in enumerate(fov):
        if not 0.0 < f <= math.pi / 2:
            raise ConfigError('sensors.sun.field_of_view', f'must be in (0, pi/2] rad (head {i}: '
                                                           f'{f:g})')
    sun = SunSensorConfig(period, tuple(normals), fov, v['sensors.sun.noise'],
                          v['sensors.sun.quantization'])
    return dataclasses.replace(sensors, star_tracker=star, sun=sun)


def flatten(tree: Mapping[str, object], prefix: str = '') -> dict[str, object]:
    """Flatten nested parameter dictionaries into dotted names (``orbit.altitude``)."""
    out: dict[str, object] = {}
    for k, v in tree.items():
        name = f'{prefix}{k}'
        if isinstance(v, dict):
            out.update(flatten(v, name + '.'))
        else:
            out[name] = v
    return out


def unflatten(flat: Mapping[str, object]) -> dict[str, Any]:
    """Nest dotted names again (what a ROS params file holds)."""
    out: dict[str, Any] = {}
    for name, v in flat.items():
        d = out
        parts = name.split('.')
        for p in parts[:-1]:
            d = d.setdefault(p, {})
        d[parts[-1]] = v
    return out


def read_params_file(path: str | os.PathLike[str]) -> dict[str, object]:
    """
    Return the parameters of a ROS params file, flattened to dotted names.

    The block read is ``/**``, else the node's (``attitude_sim`` or ``/attitude_sim``), else the
    first block holding ``ros__parameters``; ValueError if there is none.
    """
    import yaml

    class RclLoader(yaml.SafeLoader):
        """YAML as rcl reads a params file: an unquoted date or time stays a string."""

    RclLoader.yaml_implicit_resolvers = {
        k: [(tag, rx) for tag, rx in v if tag != 'tag:yaml.org,2002:timestamp']
        for k, v in yaml.SafeLoader.yaml_implicit_resolvers.items()}
    with open(path) as f:
        doc = yaml.load(f, Loader=RclLoader) or {}
    blocks = [doc.get(k) for k in ('/**', 'attitude_sim', '/attitude_sim')] + list(doc.values())
    for block in blocks:
        if isinstance(block, dict) and 'ros__parameters' in block:
            return flatten(block['ros__parameters'] or {})
    raise ValueError(f'{path} has no ros__parameters block')
