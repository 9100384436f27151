# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
The reference ADCS: three modes, each with its entry and exit condition, on sensors only.

Modes (:data:`MODES`), entered in this order from a tumble:

- ``detumble``: B-dot on the magnetometer (rods only; wheels idle). To ``sun_acquisition``
  when |omega| (gyro) stays below ``detumbled_rate`` for ``mode_hold`` s (a satellite without
  wheels stays here: B-dot keeps the rate down).
- ``sun_acquisition``: the wheels turn ``sun_axis`` to the measured Sun direction, rate
  damped (damping only while no head sees the Sun); the rods dump the wheel momentum. To
  ``fine_pointing`` when the star tracker has a fresh measurement (within
  ``star_tracker_timeout`` s) and |omega| stays below ``pointing_entry_rate`` for
  ``mode_hold`` s.
- ``fine_pointing``: quaternion feedback to LVLH on the attitude estimate, wheels; rods
  dumping momentum by the cross-product law. The estimate is the latest star-tracker
  measurement propagated with the gyro (``q <- q exp(omega dt / 2)`` at each tick; a tracker
  blinded by the Sun or the Earth leaves the gyro alone for a while), the orbit known from the
  parameters (as a flight computer is configured). Back to ``sun_acquisition`` when the star
  tracker has been silent for ``star_tracker_timeout`` s (the gyro's drift then too large).

From any mode to ``detumble`` when |omega| exceeds ``tumble_rate``. The laws:
:mod:`attitude_sim.adcs.laws`. Everything is a pure function of the measurements given to
:meth:`Adcs.update` (no clock, no randomness): a run is reproducible bit for bit.
"""

from __future__ import annotations

from dataclasses import dataclass
import math
from typing import Any, Mapping, NamedTuple, Optional, Sequence

from attitude_sim.adcs import laws
from attitude_sim.kinematics import quaternion as quat
from attitude_sim.orbit.circular import CircularOrbit
import numpy as np

DETUMBLE, SUN_ACQUISITION, FINE_POINTING = 'detumble', 'sun_acquisition', 'fine_pointing'
MODES = (DETUMBLE, SUN_ACQUISITION, FINE_POINTING)
"""The modes, in the order a tumbling spacecraft goes through them."""

PARAMETERS: tuple[tuple[str, Any, str], ...] = (
    ('inertia', [0.167, 0.0, 0.0, 0.0, 0.126, 0.0, 0.0, 0.0, 0.0611],
     'spacecraft inertia model, kg m^2, row-major'),
    ('wheel_axes', [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0],
     'wheel spin axes, body, 3 per wheel; [] = no wheels (detumble only)'),
    ('wheel_spin_inertia', [8.0e-5, 8.0e-5, 8.0e-5],
     'wheel spin inertias, kg m^2 (momentum h = Js (Omega + g . omega) from sensors/wheel_speed)'),
    ('wheel_max_torque', 0.007, 'wheel command limit, N m'),
    ('rod_axes', [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0],
     'magnetorquer axes, body, 3 per rod'),
    ('rod_max_dipole', [0.2, 0.2, 0.2], 'magnetorquer limits, A m^2 per rod'),
    ('bdot_gain', 0.0, 'B-dot gain k, N m s; 0 = 2 n (1 + sin i) J_min (Avanzini and '
     'Giulietti)'),
    ('detumbled_rate', 0.0087, 'detumble exit: |omega| below this, rad/s (0.5 deg/s)'),
    ('tumble_rate', 0.0524, 'any mode to detumble: |omega| above this, rad/s (3 deg/s)'),
    ('mode_hold', 60.0, 'seconds an entry condition must hold before the mode changes'),
    ('sun_axis', [1.0, 0.0, 0.0], 'body axis turned to the Sun in sun acquisition (cells)'),
    ('sun_bandwidth', 0.03, 'sun acquisition natural frequency, rad/s'),
    ('pointing_entry_rate', 0.0035, 'fine pointing entry: |omega| below this, rad/s '
     '(0.2 deg/s)'),
    ('star_tracker_timeout', 1800.0, 'a star-tracker measurement older than this is stale '
     '(the gyro-propagated estimate no longer trusted), s'),
    ('bandwidth', 0.05, 'fine pointing natural frequency, rad/s'),
    ('max_slew_rate', 0.0087, 'fine pointing: a large error is slewed at about this rate, '
     'rad/s (0.5 deg/s)'),
    ('damping_ratio', 0.9, 'damping ratio of sun acquisition and fine pointing'),
    ('dump_gain', 0.002, 'cross-product dumping gain k, 1/s (h across B decays at k)'),
    ('orbit_altitude', 500000.0, 'orbit altitude, m (LVLH and the B-dot gain)'),
    ('orbit_rate', 0.0, 'orbit rate, rad/s (> 0 overrides the altitude)'),
    ('orbit_inclination', 1.69995, 'orbit inclination, rad'),
    ('orbit_raan', 0.5, 'orbit RAAN, rad'),
    ('orbit_arg_latitude', 0.0, 'argument of latitude at t = 0, rad'),
)
"""The ADCS's parameters: (name, default, description); the node declares and --help lists
them. The defaults fit the 6U CubeSat of config/scenarios/leo_environment.yaml."""


class Measurements(NamedTuple):
    """What the sensors gave by time t (None: never, or not this tick)."""

    t: float
    omega_B: Vector3
    B_B: Optional[Vector3] = None
    """The magnetometer reading taken at t (None: none new at t)."""
    s_B: Optional[Vector3] = None
    """The sun sensor's unit vector (zero: no Sun seen); None: no sun sensor reading yet."""
    q_NB: Optional[tuple[float, ...]] = None
    q_time: float = -math.inf
    """The time of the latest star-tracker measurement ``q_NB``."""
    wheel_speeds: Optional[tuple[float, ...]] = None


Vector3 = tuple[float, float, float]


class Commands(NamedTuple):
    """The ADCS's output for one tick: its mode, the rods' dipoles, the wheels' torques."""

    mode: str
    dipoles: tuple[float, ...]
    wheel_torques: tuple[float, ...]


@dataclass(frozen=True)
class AdcsConfig:
    """The validated parameters (:data:`PARAMETERS`)."""

    inertia: tuple[float, ...]
    G: tuple[tuple[float, ...], ...]
    """Wheel axes as columns: rows x, y, z; one column per wheel."""
    js: tuple[float, ...]
    wheel_max_torque: float
    rods_A: tuple[tuple[float, ...], ...]
    rod_max_dipole: tuple[float, ...]
    bdot_gain: float
    detumbled_rate: float
    tumble_rate: float
    mode_hold: float
    sun_axis: Vector3
    sun_kp: Vector3
    sun_kd: Vector3
    pointing_entry_rate: float
    star_tracker_timeout: float
    kp: Vector3
    kd: Vector3
    dump_gain: float
    orbit: CircularOrbit
    max_slew_rate: float = 0.0

    @classmethod
    def of(cls, values: Mapping[str, Any]) -> AdcsConfig:
        """Validate parameter values; a ValueError names the parameter and the rule."""
        v = {name: default for name, default, _ in PARAMETERS}
        unknown = set(values) - set(v)
        if unknown:
            raise ValueError(f"parameter '{sorted(unknown)[0]}': unknown")
        v.update(values)

        def vectors(name: str) -> np.ndarray:
            a = np.asarray(v[name], dtype=float)
            if a.size % 3 or not np.all(np.isfinite(a)):
                raise ValueError(f"parameter '{name}': needs 3 finite values per entry")
            a = a.reshape(-1, 3)
            n = np.linalg.norm(a, axis=1)
            if not np.all(n > 0.0):
                raise ValueError(f"parameter '{name}': every axis must be non-zero")
            return a / n[:, None]
        J = np.asarray(v['inertia'], dtype=float)
        if J.size != 9:
            raise ValueError("parameter 'inertia': needs 9 values (row-major 3x3)")
        J = J.reshape(3, 3)
        if not np.all(np.linalg.eigvalsh(0.5 * (J + J.T)) > 0.0):
            raise ValueError("parameter 'inertia': must be positive definite")
        wheels = vectors('wheel_axes') if len(v['wheel_axes']) else np.zeros((0, 3))
        js = tuple(float(x) for x in v['wheel_spin_inertia'])
        if wheels.shape[0] and (len(js) != wheels.shape[0] or min(js) <= 0.0):
            raise ValueError("parameter 'wheel_spin_inertia': one value > 0 per wheel")
        rods = vectors('rod_axes')
        lim = tuple(float(x) for x in v['rod_max_dipole'])
        if len(lim) != rods.shape[0] or min(lim) <= 0.0:
            raise ValueError("parameter 'rod_max_dipole': one value > 0 per rod")
        for name in ('detumbled_rate', 'tumble_rate', 'mode_hold', 'sun_bandwidth',
                     'max_slew_rate',
                     'pointing_entry_rate', 'star_tracker_timeout', 'bandwidth',
                     'damping_ratio', 'wheel_max_torque'):
            if not float(v[name]) > 0.0:
                raise ValueError(f"parameter '{name}': must be > 0")
        for name in ('bdot_gain', 'dump_gain'):
            if not float(v[name]) >= 0.0:
                raise ValueError(f"parameter '{name}': must be >= 0")
        orbit = CircularOrbit.from_altitude(float(v['orbit_altitude']), float(v['orbit_rate']),
                                            float(v['orbit_inclination']),
                                            float(v['orbit_raan']),
                                            float(v['orbit_arg_latitude']))
        j_diag = np.diag(J)
        j_min = float(np.linalg.eigvalsh(J)[0])
        gain = float(v['bdot_gain']) or laws.bdot_gain(orbit.rate, orbit.inclination, j_min)
        ws, wn, zeta = float(v['sun_bandwidth']), float(v['bandwidth']), float(v['damping_ratio'])
        axis = vectors('sun_axis')[0]

        def vec(a: np.ndarray) -> Vector3:
            return (float(a[0]), float(a[1]), float(a[2]))
        return cls(tuple(float(x) for x in J.reshape(9)),
                   tuple(tuple(float(x) for x in row) for row in wheels.T),
                   js, float(v['wheel_max_torque']),
                   tuple(tuple(float(x) for x in row) for row in rods.T), lim, gain,
                   float(v['detumbled_rate']), float(v['tumble_rate']), float(v['mode_hold']),
                   vec(axis), vec(j_diag * ws * ws), vec(2.0 * zeta * ws * j_diag),
                   float(v['pointing_entry_rate']), float(v['star_tracker_timeout']),
                   vec(j_diag * wn * wn), vec(2.0 * zeta * wn * j_diag),
                   float(v['dump_gain']), orbit, float(v['max_slew_rate']))

    @property
    def n_wheels(self) -> int:
        """Return the number of wheels."""
        return len(self.js)


class Adcs:
    """The mode logic and laws, fed one :class:`Measurements` per control tick."""

    def __init__(self, config: AdcsConfig) -> None:
        self.c = config
        self.mode = DETUMBLE
        self._since: Optional[float] = None    # when the current exit condition started
        self._B_prev: Optional[tuple[float, Vector3]] = None
        self._m_B: Vector3 = (0.0, 0.0, 0.0)
        self._B_last: Optional[Vector3] = None
        rods = np.array(config.rods_A, dtype=float)
        self._pinv_A = tuple(tuple(float(x) for x in row) for row in np.linalg.pinv(rods))
        G = np.array(config.G, dtype=float).reshape(3, config.n_wheels)
        self._pinv_G = (tuple(tuple(float(x) for x in row) for row in np.linalg.pinv(G))
                        if config.n_wheels else ())
        self._J = np.array(config.inertia).reshape(3, 3)
        self._q_est: Optional[tuple[float, ...]] = None   # q_NB, gyro-propagated
        self._q_est_t = -math.inf
        self._w_prev: Optional[Vector3] = None
        self.transitions: list[tuple[float, str]] = [(0.0, DETUMBLE)]
        """(t, mode entered), from the first mode on."""

    # --- mode logic ------------------------------------------------------------------------

    def _held(self, t: float, condition: bool) -> bool:
        """Tell whether ``condition`` has held for ``mode_hold`` s (restarted when it fails)."""
        if not condition:
            self._since = None
            return False
        if self._since is None:
            self._since = t
        return t - self._since >= self.c.mode_hold

    def _enter(self, t: float, mode: str) -> None:
        self.mode = mode
        self._since = None
        self.transitions.append((t, mode))

    def _next_mode(self, m: Measurements) -> None:
        c = self.c
        rate = laws.norm(m.omega_B)
        fresh = m.q_NB is not None and m.t - m.q_time <= c.star_tracker_timeout
        if self.mode != DETUMBLE and rate > c.tumble_rate:
            self._enter(m.t, DETUMBLE)
        elif self.mode == DETUMBLE:
            if c.n_wheels and self._held(m.t, rate < c.detumbled_rate):
                self._enter(m.t, SUN_ACQUISITION)
        elif self.mode == SUN_ACQUISITION:
            if self._held(m.t, fresh and rate < c.pointing_entry_rate):
                self._enter(m.t, FINE_POINTING)
        elif not fresh:
            self._enter(m.t, SUN_ACQUISITION)

    # --- the tick ----------------------------------------------------------------------------

    def estimate(self, m: Measurements) -> Optional[tuple[float, ...]]:
        """
        Return the attitude estimate q_NB at m.t: the star tracker's, gyro-propagated.

        A measurement newer than the estimate replaces it; otherwise the estimate is carried
        from its time to m.t with the previous tick's rate (``q exp(omega dt / 2)``).
        """
        if m.q_NB is not None and m.q_time > self._q_est_t:
            self._q_est, self._q_est_t = tuple(m.q_NB), m.q_time
        if self._q_est is not None and m.t > self._q_est_t and self._w_prev is not None:
            dt = m.t - self._q_est_t
            w = self._w_prev
            self._q_est = quat.normalize(quat.multiply(
                self._q_est, quat.from_rotation_vector((w[0] * dt, w[1] * dt, w[2] * dt))))
            self._q_est_t = m.t
        self._w_prev = m.omega_B
        return self._q_est

    def update(self, m: Measurements) -> Commands:
        """Return the commands of one control tick from the measurements so far."""
        q_est = self.estimate(m)
        self._next_mode(m)
        c = self.c
        w = m.omega_B
        if m.B_B is not None:
            self._B_last = m.B_B
        h_B = self._wheel_momentum_B(m)
        u: tuple[float, ...] = (0.0,) * c.n_wheels
        if self.mode == DETUMBLE:
            if m.B_B is not None:
                prev = self._B_prev
                self._m_B = (laws.bdot_dipole(m.B_B, prev[1], m.t - prev[0], c.bdot_gain)
                             if prev is not None else (0.0, 0.0, 0.0))
        else:
            B = self._B_last
            self._m_B = (laws.dump_dipole(h_B, B, c.dump_gain) if B is not None
                         else (0.0, 0.0, 0.0))
            H_B = tuple(float(x) for x in self._J @ np.array(w) + np.array(h_B))
            if self.mode == SUN_ACQUISITION:
                s = m.s_B if m.s_B is not None else (0.0, 0.0, 0.0)
                T = laws.sun_pointing_torque(s, c.sun_axis, w, c.sun_kp, c.sun_kd)
                g = laws.cross(w, H_B)
                T = (T[0] + g[0], T[1] + g[1], T[2] + g[2])
            else:
                assert q_est is not None
                q_AB = quat.multiply(quat.conjugate(c.orbit.q_NA(m.t)), q_est)
                w_AN_B = quat.rotate_inverse(q_AB, c.orbit.omega_AN_A())
                w_BA = (w[0] - w_AN_B[0], w[1] - w_AN_B[1], w[2] - w_AN_B[2])
                T = laws.quaternion_feedback_torque(q_AB, w_BA, w, H_B, c.kp, c.kd,
                                                    c.max_slew_rate)
            u = laws.allocate_wheels(T, self._pinv_G, c.wheel_max_torque)
        if m.B_B is not None:
            self._B_prev = (m.t, m.B_B)
        dipoles = laws.allocate_rods(self._m_B, self._pinv_A, c.rod_max_dipole)
        return Commands(self.mode, dipoles, u)

    def _wheel_momentum_B(self, m: Measurements) -> Vector3:
        """Return ``sum h_i g_i`` with ``h_i = Js_i (Omega_i + g_i . omega)`` (N m s, body)."""
        c = self.c
        if not c.n_wheels or m.wheel_speeds is None:
            return (0.0, 0.0, 0.0)
        hx = hy = hz = 0.0
        for i, (js, om) in enumerate(zip(c.js, m.wheel_speeds)):
            g = (c.G[0][i], c.G[1][i], c.G[2][i])
            h = js * (om + laws.dot(g, m.omega_B))
            hx, hy, hz = hx + h * g[0], hy + h * g[1], hz + h * g[2]
        return (hx, hy, hz)


def dipole_of(rods_A: Sequence[Sequence[float]], dipoles: Sequence[float]) -> Vector3:
    """Return the body dipole ``sum m_i a_i`` of rod dipoles (A m^2)."""
    return tuple(sum(rods_A[k][i] * d for i, d in enumerate(dipoles))
                 for k in range(3))  # type: ignore[return-value]
