# Wie Section 6.7: J = 3500, 2700, 1000 kg m^2, n = 0.5 rad/s;
# spin about the intermediate axis b2: unstable, exponential growth at the (6.89) real root.
# dt 0.01 s: the tumbling that follows has fast rate changes (H drift 4e-9 at dt 0.05 s).
/**:
  ros__parameters:
    scenario: spin_intermediate_axis
    inertia: [3500.0, 0.0, 0.0, 0.0, 2700.0, 0.0, 0.0, 0.0, 1000.0]
    gravity_gradient: false
    initial:
      frame: eci
      quaternion: [0.0, 0.0, 0.0, 1.0]
      rate_frame: eci
      body_rate: [0.000000001, 0.5, 0.000000001]
    integrator:
      dt: 0.01
    publish_rate: 10.0
    rate_factor: 0.0
    stop_after: 100.0
