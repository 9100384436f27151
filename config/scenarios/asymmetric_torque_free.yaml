# Wie Section 6.6: torque-free asymmetric body, J1 > J2 > J3 = 3500, 2700, 1000 kg m^2 (the
# principal moments of the 6.3 example). H (6.75) and T (6.76) constant, the polhode
# (6.80)-(6.83), and w(t) against the Jacobi-elliptic closed form.
/**:
  ros__parameters:
    scenario: asymmetric_torque_free
    inertia: [3500.0, 0.0, 0.0, 0.0, 2700.0, 0.0, 0.0, 0.0, 1000.0]
    gravity_gradient: false
    initial:
      frame: eci
      quaternion: [0.0, 0.0, 0.0, 1.0]
      rate_frame: eci
      body_rate: [0.2, 0.05, 0.1]
    integrator:
      dt: 0.02
    publish_rate: 10.0
    rate_factor: 0.0
    stop_after: 300.0
