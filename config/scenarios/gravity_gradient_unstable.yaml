# Wie Section 6.10: J = (120, 100, 80) kg m^2: k1 = 0.167, k3 = -0.25, so k1 k3 < 0 and (6.168a)
# fails: roll/yaw diverges from a 1e-4 rad roll offset at the rate of the largest real part of
# the (6.167) roots (pitch is stable: J1 > J3, (6.163)).
/**:
  ros__parameters:
    scenario: gravity_gradient_unstable
    inertia: [120.0, 0.0, 0.0, 0.0, 100.0, 0.0, 0.0, 0.0, 80.0]
    orbit:
      altitude: 500000.0
    gravity_gradient: true
    initial:
      frame: lvlh
      quaternion: [0.00005, 0.0, 0.0, 1.0]
      rate_frame: lvlh
      body_rate: [0.0, 0.0, 0.0]
    integrator:
      dt: 1.0
    publish_rate: 0.1
    rate_factor: 0.0
    stop_after: 40000.0
