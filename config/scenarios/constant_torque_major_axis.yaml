# Wie Section 6.9.2: constant torque M1 = 1 N m about the major axis of J = (300, 200, 100)
# kg m^2, so mu = M1 / (J1 k1 sqrt(k2 k3)) = 0.01 and x = w / sqrt(mu k). x(0) = (0, 0, 3) as in
# Fig. 6.6 (w(0) = (0, 0, 0.3) rad/s): A = 3 > sqrt(2) and E below the separatrix (6.125), so
# the motion is bounded; (6.115) and (6.123) are constant.
/**:
  ros__parameters:
    scenario: constant_torque_major_axis
    inertia: [300.0, 0.0, 0.0, 0.0, 200.0, 0.0, 0.0, 0.0, 100.0]
    gravity_gradient: false
    body_torque: [1.0, 0.0, 0.0]
    initial:
      frame: eci
      quaternion: [0.0, 0.0, 0.0, 1.0]
      rate_frame: eci
      body_rate: [0.0, 0.0, 0.3]
    integrator:
      dt: 0.05
    publish_rate: 10.0
    rate_factor: 0.0
    stop_after: 700.0
