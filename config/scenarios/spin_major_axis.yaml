# Wie Section 6.7: J = 3500, 2700, 1000 kg m^2, n = 0.5 rad/s;
# spin about the major axis b1: Lyapunov stable, oscillation at the (6.89) frequency.
/**:
  ros__parameters:
    scenario: spin_major_axis
    inertia: [3500.0, 0.0, 0.0, 0.0, 2700.0, 0.0, 0.0, 0.0, 1000.0]
    gravity_gradient: false
    initial:
      frame: eci
      quaternion: [0.0, 0.0, 0.0, 1.0]
      rate_frame: eci
      body_rate: [0.5, 0.00005, 0.00005]
    integrator:
      dt: 0.05
    publish_rate: 10.0
    rate_factor: 0.0
    stop_after: 1000.0
