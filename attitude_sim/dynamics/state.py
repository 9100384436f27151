# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
The named layout of the flat state vector of every model: which entries hold what.

Every state starts with the attitude ``q_NB`` (x, y, z, w) of the body in ECI and the body rate
``omega_BN_B`` (rad/s, body axes); then the model's own parts:

- gyrostat (:class:`attitude_sim.dynamics.models.Gyrostat`): ``h_W`` the N wheel spin momenta
  ``h_i = Js_i (Omega_i + g_i . omega)`` (N m s), then ``wheel_angle`` the N wheel angles
  relative to the body (rad);
- fuel slug (Problem 6.8): ``sigma_B``, the slug's rate relative to the body (rad/s, body axes);
- dual spinner (Section 6.12): ``rotor_rate`` Omega relative to the platform (rad/s), the
  damper mass position ``damper_z`` (m) and its rate ``damper_zdot`` (m/s).

Code that reads or builds states (engine, checker, batch, tests) uses these slices and indices
instead of literal numbers; a part a model lacks is an empty slice.
"""

from dataclasses import dataclass

GYROSTAT = 'gyrostat'
FUEL_SLUG = 'fuel_slug'
DUAL_SPIN = 'dual_spin'

Q_NB = slice(0, 4)
OMEGA_BN_B = slice(4, 7)
_EMPTY = slice(7, 7)


@dataclass(frozen=True)
class StateLayout:
    """Slices (and scalar indices) of one model's flat state; ``size`` entries in all."""

    kind: str = GYROSTAT
    n_wheels: int = 0

    def __post_init__(self):
        if self.kind not in (GYROSTAT, FUEL_SLUG, DUAL_SPIN):
            raise ValueError(f'unknown model kind {self.kind!r}')
        if self.kind != GYROSTAT and self.n_wheels:
            raise ValueError(f'a {self.kind} state has no wheels')
        if self.n_wheels < 0:
            raise ValueError('n_wheels must be >= 0')

    q_NB = Q_NB
    """Attitude quaternion of the body in ECI, (x, y, z, w)."""
    omega_BN_B = OMEGA_BN_B
    """Body rate omega^{B/N}, body axes, rad/s."""

    @property
    def h_W(self):
        """Wheel spin momenta, one per wheel, N m s (empty without wheels)."""
        return slice(7, 7 + self.n_wheels)

    @property
    def wheel_angle(self):
        """Wheel angles relative to the body, rad (empty without wheels)."""
        return slice(7 + self.n_wheels, 7 + 2 * self.n_wheels)

    def h(self, i):
        """Index of wheel i's spin momentum."""
        if not 0 <= i < self.n_wheels:
            raise IndexError(f'wheel {i} of {self.n_wheels}')
        return 7 + i

    @property
    def sigma_B(self):
        """Fuel slug rate relative to the body, body axes, rad/s (empty unless fuel slug)."""
        return slice(7, 10) if self.kind == FUEL_SLUG else _EMPTY

    @property
    def rotor_rate(self):
        """Index of the dual spinner's rotor rate relative to the platform, rad/s."""
        return self._dual(7)

    @property
    def damper_z(self):
        """Index of the dual spinner's damper mass position, m."""
        return self._dual(8)

    @property
    def damper_zdot(self):
        """Index of the dual spinner's damper mass rate, m/s."""
        return self._dual(9)

    def _dual(self, i):
        if self.kind != DUAL_SPIN:
            raise AttributeError(f'a {self.kind} state has no dual-spinner part')
        return i

    @property
    def size(self):
        """Return the number of entries of the state."""
        if self.kind == GYROSTAT:
            return 7 + 2 * self.n_wheels
        return 10
