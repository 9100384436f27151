# Wie Section 6.5: torque-free axisymmetric (oblate, J3 > J) body. w1, w2 rotate at
# lambda = (J - J3) n / J (6.58); the nutation angle (6.61) is constant; b3 precesses about H at
# (6.69). J = 100, J3 = 150 kg m^2, n = w3 = 1 rad/s, transverse rate 0.1 rad/s.
/**:
  ros__parameters:
    scenario: axisymmetric_torque_free
    inertia: [100.0, 0.0, 0.0, 0.0, 100.0, 0.0, 0.0, 0.0, 150.0]
    gravity_gradient: false
    initial:
      frame: eci
      quaternion: [0.0, 0.0, 0.0, 1.0]
      rate_frame: eci
      body_rate: [0.1, 0.0, 1.0]
    integrator:
      dt: 0.01
    publish_rate: 10.0
    rate_factor: 0.0
    stop_after: 200.0
