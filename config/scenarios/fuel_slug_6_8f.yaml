# Wie Problem 6.8(f): rigid body with a spherical dissipative fuel slug,
# (J1, J2, J3, J) = (2000, 1500, 1000, 18) kg m^2, mu = 30 N m s; from w = (0.125, 0, 2.99) rad/s
# the body ends at (+1.5, 0, 0) rad/s with H = 3000 N m s constant.
/**:
  ros__parameters:
    scenario: fuel_slug_6_8f
    inertia: [2000.0, 0.0, 0.0, 0.0, 1500.0, 0.0, 0.0, 0.0, 1000.0]
    gravity_gradient: false
    fuel_slug:
      enabled: true
      inertia: 18.0
      damping: 30.0
      initial_rate: [0.0, 0.0, 0.0]
    initial:
      frame: eci
      quaternion: [0.0, 0.0, 0.0, 1.0]
      rate_frame: eci
      body_rate: [0.125, 0.0, 2.99]
    integrator:
      dt: 0.01
    publish_rate: 10.0
    rate_factor: 0.0
    stop_after: 4000.0
