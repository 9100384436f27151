# Wie Section 6.8 and Problem 6.9(a): spinning axisymmetric rocket with a misaligned thrust,
# J3/J = 0.05 (J = 100, J3 = 5 kg m^2), n = 15 rad/s, mu = M1/J = 0.1875 rad/s^2 (M1 = 18.75 N m),
# w1(0) = 0, w2(0) = 0.0 rad/s. Ap, An, wp, wn of (6.104) from the nonlinear run; the tip of the
# symmetry axis traces an epicycloid.
/**:
  ros__parameters:
    scenario: spinning_rocket_6_9a
    inertia: [100.0, 0.0, 0.0, 0.0, 100.0, 0.0, 0.0, 0.0, 5.0]
    gravity_gradient: false
    body_torque: [18.75, 0.0, 0.0]
    initial:
      frame: eci
      quaternion: [0.0, 0.0, 0.0, 1.0]
      rate_frame: eci
      body_rate: [0.0, 0.0, 15.0]
    integrator:
      dt: 0.001
    publish_rate: 100.0
    rate_factor: 0.0
    stop_after: 40.0
