# Wie Sections 6.10-6.11 in closed loop (make demo, examples/test_fsw_slew.py): a 30 deg
# eigenaxis slew to LVLH hold with gravity gradient on, on a 4-wheel pyramid (axes 54.74 deg
# from b3, 90 deg apart in azimuth), commanded by a flight-software node in lockstep (one
# wheel_torque_cmd per published sample).
# Not a book case: the checker judges it by the universal and the law checks (angular momentum
# balance with the gravity-gradient torque, work-energy with motor power, applied = held
# command within the limits, DOP853 reference).
/**:
  ros__parameters:
    scenario: leo_slew
    inertia: [100.0, 0.0, 0.0, 0.0, 120.0, 0.0, 0.0, 0.0, 80.0]
    orbit:
      altitude: 500000.0
      inclination: 0.9
      raan: 0.3
      arg_latitude: 0.0
    gravity_gradient: true
    initial:
      frame: lvlh
      # 30 deg about (1, 1, 1)/sqrt(3): (sin(15 deg) / sqrt(3) x 3, cos(15 deg))
      quaternion: [0.14942924536134225, 0.14942924536134225, 0.14942924536134225,
                   0.9659258262890683]
      rate_frame: lvlh
      body_rate: [0.0, 0.0, 0.0]
    wheels:
      names: [wheel_1, wheel_2, wheel_3, wheel_4]
      axes: [0.816496580927726, 0.0, 0.5773502691896258,
             0.0, 0.816496580927726, 0.5773502691896258,
             -0.816496580927726, 0.0, 0.5773502691896258,
             0.0, -0.816496580927726, 0.5773502691896258]
      spin_inertia: [0.05, 0.05, 0.05, 0.05]
      initial_momentum: [0.0, 0.0, 0.0, 0.0]
      max_torque: [0.2, 0.2, 0.2, 0.2]
      max_momentum: [4.0, 4.0, 4.0, 4.0]
    integrator:
      method: rk4
      dt: 0.1
    publish_rate: 10.0
    rate_factor: 0.0
    lockstep: true
    publish_clock: true
    stop_after: 600.0
