# Wie Section 6.11: bias-momentum gyrostat, J = (1200, 1000, 800) kg m^2, a pitch momentum wheel
# on +b2 with h = -H0 = -20 N m s (Js = 0.5 kg m^2, idle), 500 km orbit with gravity gradient,
# offset 0.01 rad in roll and pitch. Roll/yaw modes of (6.174), (6.176) (nutation near
# H0 / sqrt(J1 J3) and an orbit-rate mode) and the pitch mode of (6.175).
/**:
  ros__parameters:
    scenario: gyrostat_bias_momentum
    inertia: [1200.0, 0.0, 0.0, 0.0, 1000.0, 0.0, 0.0, 0.0, 800.0]
    orbit:
      altitude: 500000.0
    gravity_gradient: true
    initial:
      frame: lvlh
      quaternion: [0.004999958, 0.004999958, 0.000025, 0.999975]
      rate_frame: lvlh
      body_rate: [0.0, 0.0, 0.0]
    wheels:
      names: [pitch_wheel]
      axes: [0.0, 1.0, 0.0]
      spin_inertia: [0.5]
      initial_momentum: [-20.0]
    integrator:
      dt: 1.0
    publish_rate: 0.2
    rate_factor: 0.0
    stop_after: 60000.0
