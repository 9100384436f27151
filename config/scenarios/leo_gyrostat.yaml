# Wie Sections 6.10-6.11: the default demo. A gyrostat with three orthogonal reaction wheels in
# a 500 km circular orbit with gravity gradient, starting LVLH-aligned up to a small offset, the
# wheels idle: the rotating-frame (Jacobi) energy E = T + V + n a2.H must stay constant.
# Inertia in the Lagrange region of Fig. 6.9 (J2 > J1 > J3: k1 = 0.4, k3 = 0.25).
/**:
  ros__parameters:
    scenario: leo_gyrostat
    inertia: [100.0, 0.0, 0.0, 0.0, 120.0, 0.0, 0.0, 0.0, 80.0]
    orbit:
      altitude: 500000.0
      inclination: 0.9
      raan: 0.3
      arg_latitude: 0.0
    gravity_gradient: true
    initial:
      frame: lvlh
      quaternion: [0.02, -0.015, 0.01, 1.0]
      rate_frame: lvlh
      body_rate: [0.0001, -0.00005, 0.00008]
    wheels:
      names: [wheel_x, wheel_y, wheel_z]
      axes: [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]
      spin_inertia: [0.05, 0.05, 0.05]
      initial_momentum: [0.0, -1.0, 0.0]
      max_torque: [0.2, 0.2, 0.2]
      max_momentum: [20.0, 20.0, 20.0]
    integrator:
      method: rk4
      dt: 0.1
    publish_rate: 10.0
    rate_factor: 0.0
    stop_after: 5677.0
