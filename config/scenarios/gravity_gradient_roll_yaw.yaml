# Wie Section 6.10: J = (100, 120, 80) kg m^2 (k1 = 0.4, k3 = 0.25, Lagrange region), rolled
# 0.01 rad from LVLH: the roll/yaw motion has the two frequencies of (6.167).
/**:
  ros__parameters:
    scenario: gravity_gradient_roll_yaw
    inertia: [100.0, 0.0, 0.0, 0.0, 120.0, 0.0, 0.0, 0.0, 80.0]
    orbit:
      altitude: 500000.0
    gravity_gradient: true
    initial:
      frame: lvlh
      quaternion: [0.004999979, 0.0, 0.0, 0.9999875]
      rate_frame: lvlh
      body_rate: [0.0, 0.0, 0.0]
    integrator:
      dt: 2.0
    publish_rate: 0.1
    rate_factor: 0.0
    stop_after: 120000.0
