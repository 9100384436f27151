# Wie Section 6.9.3: constant torque M2 = 1 N m about the intermediate axis of
# J = (300, 200, 100) kg m^2: mu = M2 / (J2 k2 sqrt(k1 k3)) = 0.00866. x(0) = (0.5, 0, 0.2), i.e.
# w(0) = (0.02687, 0, 0.01861) rad/s: |x1(0)| != |x3(0)|, so bounded; (6.131), (6.137) constant.
/**:
  ros__parameters:
    scenario: constant_torque_intermediate_axis
    inertia: [300.0, 0.0, 0.0, 0.0, 200.0, 0.0, 0.0, 0.0, 100.0]
    gravity_gradient: false
    body_torque: [0.0, 1.0, 0.0]
    initial:
      frame: eci
      quaternion: [0.0, 0.0, 0.0, 1.0]
      rate_frame: eci
      body_rate: [0.026866, 0.0, 0.018612]
    integrator:
      dt: 0.05
    publish_rate: 10.0
    rate_factor: 0.0
    stop_after: 750.0
