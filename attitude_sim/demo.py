# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""`make demo`: a core-only run of the LEO gyrostat printing its invariants (no ROS needed)."""

import sys
import time

from attitude_sim.dynamics import integrators, invariants, models
from attitude_sim.kinematics import euler
from attitude_sim.kinematics import quaternion as quat
from attitude_sim.orbit.circular import CircularOrbit


def main(argv=None):
    """Simulate one orbit of a 3-wheel gyrostat with gravity gradient; print invariants."""
    orbit = CircularOrbit.from_altitude(500e3)
    J_B = [[120.0, 0.0, 0.0], [0.0, 100.0, 0.0], [0.0, 0.0, 80.0]]
    wheels = [models.Wheel(a, 0.05) for a in ((1.0, 0, 0), (0, 1.0, 0), (0, 0, 1.0))]
    model = models.Gyrostat(J_B, wheels, orbit=orbit, gravity_gradient=True)
    q_AB = euler.quaternion_from_euler((1, 2, 3), (0.02, -0.01, 0.03))
    q_NB = quat.multiply(orbit.q_NA(0.0), q_AB)
    w = [a + b for a, b in zip(quat.rotate_inverse(q_AB, orbit.omega_AN_A()), (1e-4, 0, -1e-4))]
    y = model.initial_state(q_NB, w, h=(0.0, -2.0, 0.0))
    e0 = invariants.jacobi_energy(model, orbit, 0.0, y)
    dt, steps = 0.1, int(orbit.period / 0.1)
    wall = time.perf_counter()
    t, y = integrators.rk4(model.rhs, 0.0, y, dt, steps)
    wall = time.perf_counter() - wall
    e1 = invariants.jacobi_energy(model, orbit, t, y)
    q_AB = quat.multiply(quat.conjugate(orbit.q_NA(t)), y[:4])
    print(f'simulated {t:.1f} s ({steps} RK4 steps) in {wall:.2f} s wall: '
          f'{steps / wall:.0f} steps/s, {wall / steps * 1e6:.1f} us/step')
    print('roll/pitch/yaw at the end (rad):', [round(a, 6) for a in euler.roll_pitch_yaw(q_AB)])
    print(f'Jacobi energy E = T + V + n a2.H: start {e0:.15e} J, end {e1:.15e} J, '
          f'relative drift {abs(e1 - e0) / abs(e0):.3e}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
