# Wie Section 6.7: J = 3500, 2700, 1000 kg m^2, n = 0.5 rad/s;
# spin about the minor axis b3: Lyapunov stable (no dissipation), oscillation at the (6.89) frequency.
/**:
  ros__parameters:
    scenario: spin_minor_axis
    inertia: [3500.0, 0.0, 0.0, 0.0, 2700.0, 0.0, 0.0, 0.0, 1000.0]
    gravity_gradient: false
    initial:
      frame: eci
      quaternion: [0.0, 0.0, 0.0, 1.0]
      rate_frame: eci
      body_rate: [0.00005, 0.00005, 0.5]
    integrator:
      dt: 0.05
    publish_rate: 10.0
    rate_factor: 0.0
    stop_after: 1000.0
