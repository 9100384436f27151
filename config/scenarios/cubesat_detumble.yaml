# Wie (6.7) and (6.146) under the space environment, closed loop with magnetic actuators only:
# a wheel-less 6U CubeSat tumbling at 3 deg/s after separation, detumbled by the reference
# ADCS's B-dot law (attitude_sim_adcs) on three magnetorquer rods and a magnetometer, in
# lockstep (examples/test_detumble.py, config/campaigns/detumble_dispersions.yaml). The body,
# orbit and environment are those of leo_environment.yaml (the sources there); the rods and
# the magnetometer those of cubesat_adcs.yaml (NCTR-M016 class, 0.2 A m^2; RM3100 class).
# The gyro (MEMS class, as cubesat_adcs.yaml) gives the ADCS its control tick and the rate
# it reports; B-dot itself uses the magnetometer only.
/**:
  ros__parameters:
    scenario: cubesat_detumble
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
      body_rate: [0.03, -0.036, 0.024]
    magnetorquers:
      names: [rod_x, rod_y, rod_z]
      axes: [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]
      max_dipole: [0.2, 0.2, 0.2]
    sensors:
      seed: 7
      gyro:
        rate: 1.0
        arw: 4.36e-5
        rrw: 1.0e-7
        bias: [4.85e-6, -4.85e-6, 4.85e-6]
      magnetometer:
        rate: 1.0
        noise: 1.5e-8
        bias: [2.0e-7, -1.0e-7, 1.5e-7]
        scale_factor: [0.001, -0.001, 0.0005]
        misalignment: [0.001, 0.0, -0.001]
        quantization: 1.3e-8
    integrator:
      method: rk4
      dt: 0.1
    publish_rate: 1.0
    rate_factor: 0.0
    lockstep: true
    stop_after: 11354.0
