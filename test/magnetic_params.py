# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
The spacecraft of the magnetorquer and magnetometer tests (ROS-free parameters).

A 6U CubeSat in a 500 km sun-synchronous orbit (``config/scenarios/leo_environment.yaml``'s
inertia and orbit) with IGRF, three rods (one tilted, so that the rods' dipole is not the
command itself) and no disturbance torque, so that the rods' torque is the only external one
beside gravity gradient.
"""

EPOCH = '2026-03-20T12:00:00Z'
ROD_AXES = [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.6, 0.8]
MAX_DIPOLE = [0.2, 0.2, 0.15]
WHEELS = {
    'wheels.names': ['wheel_x', 'wheel_y', 'wheel_z'],
    'wheels.axes': [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0],
    'wheels.spin_inertia': [1.5e-5, 1.5e-5, 1.5e-5],
    'wheels.max_torque': [0.002, 0.002, 0.002],
}


def cubesat(**over):
    """Return the parameters (dotted names), with overrides; no wheels unless given."""
    p = {
        'scenario': 'magnetorquer_test',
        'inertia': [0.1670, 0.0, 0.0, 0.0, 0.1259, 0.0, 0.0, 0.0, 0.0611],
        'orbit.altitude': 500000.0, 'orbit.inclination': 1.69995, 'orbit.raan': 0.5,
        'orbit.epoch': EPOCH, 'environment.magnetic_field': 'igrf',
        'initial.body_rate': [0.02, -0.03, 0.04],
        'gravity_gradient': True,
        'magnetorquers.names': ['rod_x', 'rod_y', 'rod_yz'],
        'magnetorquers.axes': list(ROD_AXES),
        'magnetorquers.max_dipole': list(MAX_DIPOLE),
        'integrator.dt': 0.1, 'publish_rate': 1.0, 'rate_factor': 0.0,
    }
    p.update(over)
    return p
