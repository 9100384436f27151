# Wie Sections 6.10-6.11 gyrostat (as leo_gyrostat.yaml) read through realistic sensors and
# driven through imperfect wheels: what a flight-software prototype sees. Not a book case: the
# checker holds each error model to its closed form (Allan variance, chi-square sigmas,
# dh/dt = u - f). Values and their sources:
# - gyro: Northrop Grumman LN-200S (tactical-grade FOG IMU, space version) data sheet: angle
#   random walk 0.07 deg/sqrt(h) = 2.036e-5 rad/s^0.5, bias repeatability 1 deg/h, scale
#   factor 100 ppm. The data sheet gives no rate random walk: taken as a bias walking 1 deg/h
#   (1 sigma) in one hour, 4.848e-6 rad/s / sqrt(3600 s) = 8.08e-8 rad/s^1.5. Initial bias
#   1 deg/h per axis with signs; misalignment 0.1 mrad after calibration and resolution
#   1e-6 rad/s are assumptions. 10 Hz output.
# - star tracker: Blue Canyon Technologies Nano Star Tracker (NST) data sheet: 6 arcsec across
#   the boresight, 40 arcsec about it (1 sigma) = 2.909e-5 and 1.939e-4 rad, 5 Hz;
#   boresight along -b3 (away from nadir: a3 points to the Earth).
# - wheels: speed limit 6000 rpm = 628.3 rad/s (Honeywell HR16 class); Coulomb 0.5 mN m and
#   viscous 2e-6 N m s friction are assumed orders of magnitude for a wheel of this size, in
#   the Coulomb + viscous form of Bialke, "High fidelity mathematical modeling of reaction
#   wheel performance", AAS 98-063 (1998); motor torque noise 50 uN m (assumed); tachometer
#   noise 0.02 rad/s, resolution 0.01 rad/s (assumed), 10 Hz.
# - command latency 0.2 s: two 10 Hz control cycles (assumed).
/**:
  ros__parameters:
    scenario: leo_sensors
    inertia: [100.0, 0.0, 0.0, 0.0, 120.0, 0.0, 0.0, 0.0, 80.0]
    orbit:
      altitude: 500000.0
      inclination: 0.9
      raan: 0.3
      arg_latitude: 0.0
    gravity_gradient: true
    initial:
      frame: lvlh
      quaternion: [0.02, -0.015, 0.01, 1.0]
      rate_frame: lvlh
      body_rate: [0.0001, -0.00005, 0.00008]
    wheels:
      names: [wheel_x, wheel_y, wheel_z]
      axes: [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]
      spin_inertia: [0.05, 0.05, 0.05]
      initial_momentum: [0.0, -1.0, 0.0]
      max_torque: [0.2, 0.2, 0.2]
      max_momentum: [20.0, 20.0, 20.0]
      max_speed: [628.3, 628.3, 628.3]
      coulomb_friction: [0.0005, 0.0005, 0.0005]
      viscous_friction: [0.000002, 0.000002, 0.000002]
      torque_noise: [0.00005, 0.00005, 0.00005]
    sensors:
      seed: 2026
      gyro:
        rate: 10.0
        arw: 2.036e-5
        rrw: 8.08e-8
        bias: [4.848e-6, -4.848e-6, 2.424e-6]
        scale_factor: [0.0001, -0.0001, 0.0001]
        misalignment: [0.0001, -0.0001, 0.0001]
        quantization: 1.0e-6
      star_tracker:
        rate: 5.0
        boresight: [0.0, 0.0, -1.0]
        noise_cross: 2.909e-5
        noise_about: 1.939e-4
      wheel_speed:
        rate: 10.0
        noise: 0.02
        quantization: 0.01
    command_latency: 0.2
    integrator:
      method: rk4
      dt: 0.1
    publish_rate: 10.0
    rate_factor: 0.0
    stop_after: 5677.0
