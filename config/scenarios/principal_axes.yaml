# Wie Section 6.3 example: J = [[1500, 0, -1000], [0, 2700, 0], [-1000, 0, 3000]] kg m^2 has
# principal moments 1000, 2700, 3500 and the DCM C of (6.35). Torque-free (no gravity
# gradient): H (6.7) and T (6.25) must stay constant.
/**:
  ros__parameters:
    scenario: principal_axes
    inertia: [1500.0, 0.0, -1000.0, 0.0, 2700.0, 0.0, -1000.0, 0.0, 3000.0]
    gravity_gradient: false
    initial:
      frame: eci
      quaternion: [0.0, 0.0, 0.0, 1.0]
      rate_frame: eci
      body_rate: [0.01, 0.02, -0.015]
    integrator:
      dt: 0.1
    publish_rate: 10.0
    rate_factor: 0.0
    stop_after: 600.0
