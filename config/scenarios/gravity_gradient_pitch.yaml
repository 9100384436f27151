# Wie Section 6.10: rigid body J = (100, 120, 80) kg m^2 (Lagrange region of Fig. 6.9:
# k1 = 0.4, k3 = 0.25) in a 500 km circular orbit, pitched 0.01 rad from LVLH. The pitch
# libration frequency is n sqrt(3 (J1 - J3) / J2) (6.162).
/**:
  ros__parameters:
    scenario: gravity_gradient_pitch
    inertia: [100.0, 0.0, 0.0, 0.0, 120.0, 0.0, 0.0, 0.0, 80.0]
    orbit:
      altitude: 500000.0
    gravity_gradient: true
    initial:
      frame: lvlh
      quaternion: [0.0, 0.004999979, 0.0, 0.9999875]
      rate_frame: lvlh
      body_rate: [0.0, 0.0, 0.0]
    integrator:
      dt: 1.0
    publish_rate: 0.2
    rate_factor: 0.0
    stop_after: 34000.0
