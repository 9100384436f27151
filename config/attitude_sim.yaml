# Default parameters of attitude_sim_node: a 3-wheel gyrostat in a 500 km circular orbit with
# gravity gradient, held LVLH-aligned at start. Floats are written as floats (1.0, not 1).
/**:
  ros__parameters:
    scenario: default
    inertia: [120.0, 0.0, 0.0, 0.0, 100.0, 0.0, 0.0, 0.0, 80.0]
    orbit:
      altitude: 500000.0
      inclination: 0.0
      raan: 0.0
      arg_latitude: 0.0
    gravity_gradient: true
    initial:
      frame: lvlh
      quaternion: [0.0, 0.0, 0.0, 1.0]
      rate_frame: lvlh
      body_rate: [0.0, 0.0, 0.0]
    wheels:
      names: [wheel_x, wheel_y, wheel_z]
      axes: [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]
      spin_inertia: [0.05, 0.05, 0.05]
      initial_momentum: [0.0, 0.0, 0.0]
      max_torque: [0.2, 0.2, 0.2]
      max_momentum: [20.0, 20.0, 20.0]
    integrator:
      method: rk4
      dt: 0.1
    publish_rate: 10.0
    rate_factor: 1.0
    command_timeout: 0.0
