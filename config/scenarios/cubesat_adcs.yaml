# Wie (6.7) and (6.146) under the space environment, closed loop: the reference ADCS
# (attitude_sim_adcs) takes a 6U CubeSat from a 5 deg/s tumble through B-dot detumbling and Sun
# acquisition to fine pointing in LVLH, dumping wheel momentum with its magnetorquers, on its
# sensors only, in lockstep (make demo). The spacecraft and its environment are those of
# leo_environment.yaml (the sources there); the actuators and sensors, with their sources:
# - wheels: three orthogonal wheels of the Blue Canyon RWP050 class (data sheet: 50 mN m s,
#   7 mN m): spin inertia 8e-5 kg m^2 (50 mN m s at 6000 rpm), max torque 0.007 N m, max
#   momentum 0.05 N m s, speed limit 628 rad/s.
# - magnetorquers: three orthogonal rods of the NewSpace Systems NCTR-M016 class (data sheet:
#   0.2 A m^2).
# - magnetometer: PNI RM3100 class (data sheet: 13 nT resolution at 200 cycle counts, noise
#   15 nT); bias 200 nT, scale factor 1e-3, misalignment 1 mrad after calibration (assumed);
#   1 Hz; no torquer coupling: the reading is taken with the rods off (duty-cycled; assumed).
# - sun sensors: six coarse cosine photodiode heads, one on each face, each seeing its
#   hemisphere (90 deg half-angle: with fewer, the six heads leave directions where fewer than
#   three see the Sun and no vector is solved); noise 1 % of full scale, 12-bit (assumed),
#   1 Hz.
# - gyro: MEMS class (ADIS16505: 0.15 deg/sqrt(h) = 4.36e-5 rad/s^0.5 angle random walk);
#   bias 1 deg/h, rate random walk 1e-7 rad/s^1.5 (assumed); 1 Hz (one control tick each).
# - star tracker: Blue Canyon NST (data sheet: 6 arcsec across, 40 arcsec about the boresight,
#   45 deg Sun exclusion); boresight -z (away from nadir in LVLH), Earth exclusion 20 deg
#   from the limb (assumed), 1 Hz.
# - wheel speed: tachometers, noise 0.01 rad/s (assumed), 1 Hz.
/**:
  ros__parameters:
    scenario: cubesat_adcs
    inertia: [0.1670, 0.0, 0.0, 0.0, 0.1259, 0.0, 0.0, 0.0, 0.0611]
    orbit:
      altitude: 500000.0
      inclination: 1.69995
      raan: 0.5
      arg_latitude: 0.0
      epoch: '2026-03-20T12:00:00Z'
    gravity_gradient: true
    environment:
      magnetic_field: igrf
      interpolation_step: 10.0
    disturbances:
      residual_dipole: [0.01, 0.0, 0.02]
      drag: true
      srp: true
    facets:
      names: [plus_x, minus_x, plus_y, minus_y, plus_z, minus_z]
      area: [0.0770, 0.0770, 0.0341, 0.0341, 0.0226, 0.0226]
      normals: [1.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0, 1.0,
                0.0, 0.0, -1.0]
      centers: [0.045, -0.005, -0.02, -0.055, -0.005, -0.02, -0.005, 0.108, -0.02,
                -0.005, -0.118, -0.02, -0.005, -0.005, 0.15025, -0.005, -0.005, -0.19025]
      drag_coefficient: [2.2, 2.2, 2.2, 2.2, 2.2, 2.2]
      specular: [0.1, 0.1, 0.1, 0.1, 0.1, 0.1]
      diffuse: [0.2, 0.2, 0.2, 0.2, 0.2, 0.2]
    initial:
      frame: lvlh
      quaternion: [0.3, -0.2, 0.5, 0.78]
      rate_frame: eci
      body_rate: [0.05, -0.06, 0.04]
    wheels:
      names: [wheel_x, wheel_y, wheel_z]
      axes: [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]
      spin_inertia: [8.0e-5, 8.0e-5, 8.0e-5]
      max_torque: [0.007, 0.007, 0.007]
      max_momentum: [0.05, 0.05, 0.05]
      max_speed: [628.0, 628.0, 628.0]
    magnetorquers:
      names: [rod_x, rod_y, rod_z]
      axes: [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]
      max_dipole: [0.2, 0.2, 0.2]
    sensors:
      seed: 6
      gyro:
        rate: 1.0
        arw: 4.36e-5
        rrw: 1.0e-7
        bias: [4.85e-6, -4.85e-6, 4.85e-6]
      star_tracker:
        rate: 1.0
        boresight: [0.0, 0.0, -1.0]
        noise_cross: 2.909e-5
        noise_about: 1.939e-4
        sun_exclusion: 45.0
        earth_exclusion: 20.0
      wheel_speed:
        rate: 1.0
        noise: 0.01
      magnetometer:
        rate: 1.0
        noise: 1.5e-8
        bias: [2.0e-7, -1.0e-7, 1.5e-7]
        scale_factor: [0.001, -0.001, 0.0005]
        misalignment: [0.001, 0.0, -0.001]
        quantization: 1.3e-8
      sun:
        rate: 1.0
        normals: [1.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0, 1.0,
                  0.0, 0.0, -1.0]
        field_of_view: [1.5707963267948966]
        noise: 0.01
        quantization: 0.000244
    integrator:
      method: rk4
      dt: 0.1
    publish_rate: 1.0
    rate_factor: 0.0
    lockstep: true
    stop_after: 6000.0
