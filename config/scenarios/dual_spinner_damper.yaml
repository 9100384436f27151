# Wie Section 6.12: prolate dual spinner (J3 = 200 < J1 = 300, J2 = 320 kg m^2, rotor included)
# with a despun platform and a platform mass-spring-damper (m = 2 kg at l = 1 m, k = 50 N/m,
# c = 5 N s/m, tuned near the nutation frequency J_r Omega / J1 = 5 rad/s); rotor J_r = 150
# kg m^2 at Omega = 10 rad/s. The text: an energy sink on the despun platform makes the prolate
# dual spinner stable: H constant, energy decreasing, the nutation damped.
/**:
  ros__parameters:
    scenario: dual_spinner_damper
    inertia: [300.0, 0.0, 0.0, 0.0, 320.0, 0.0, 0.0, 0.0, 200.0]
    gravity_gradient: false
    dual_spin:
      enabled: true
      rotor_inertia: 150.0
      rotor_rate: 10.0
      damper_mass: 2.0
      total_mass: 600.0
      damper_arm: 1.0
      damper_stiffness: 50.0
      damper_damping: 5.0
    initial:
      frame: eci
      quaternion: [0.0, 0.0, 0.0, 1.0]
      rate_frame: eci
      body_rate: [0.05, 0.0, 0.0]
    integrator:
      dt: 0.005
    publish_rate: 20.0
    rate_factor: 0.0
    stop_after: 600.0
