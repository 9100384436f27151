# Wie (6.7) and (6.146) under the whole space environment: a 6U CubeSat in a 500 km
# sun-synchronous orbit with IGRF-14, a residual magnetic dipole, aerodynamic drag and solar
# radiation pressure on its six faces, gravity gradient; three small wheels idle (no command),
# so the disturbances build the body's momentum over the 10 orbits. Not a book case: the checker
# holds the momentum and energy balances with every disturbance torque recomputed from the
# recording, and the published field, Sun, eclipse and torques to their models. Values and their
# sources:
# - body: 10 x 22.6 x 34.05 cm (the CubeSat Design Specification rev. 14's 6U envelope), 12 kg
#   (the specification's 6U limit); inertia of a uniform box of those sides and mass about its
#   centre (assumed; the parallel-axis terms of the offset below, < 5e-3 kg m^2, neglected:
#   a real 6U is within a factor of about 1.5 of it).
# - centre of mass: 2 cm from the geometric centre along +z and 0.5 cm along +x, +y (the
#   specification allows 4.5 cm along z and 2 cm across; assumed): the faces' centres of
#   pressure below are their centres minus this offset.
# - surface: six plates, Cd 2.2 (the usual free-molecular value for a flat plate); body-mounted
#   cells and anodised aluminium, specular 0.1, diffuse 0.2 (assumed).
# - residual dipole: 0.02 A m^2 along z, 0.01 along x (assumed; CubeSat residual dipoles are
#   measured between ~0.001 and ~0.1 A m^2).
# - orbit: 500 km, inclination 97.4 deg (sun-synchronous at 500 km), RAAN 0.5 rad at the March
#   2026 equinox (the Sun near RA 0: a late-morning orbit with eclipses).
# - wheels: 3 wheels of 1.5e-5 kg m^2 (a CubeSat wheel of ~6 mN m s at 4000 rpm; assumed), idle.
# - 10 orbits at dt 0.1 s, published at 1 Hz (the disturbance torques are held over each 1 s
#   period: docs/environment.md#how-often).
/**:
  ros__parameters:
    scenario: leo_environment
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
      quaternion: [0.0, 0.0, 0.0, 1.0]
      rate_frame: lvlh
      body_rate: [0.0, 0.0, 0.0]
    wheels:
      names: [wheel_x, wheel_y, wheel_z]
      axes: [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]
      spin_inertia: [1.5e-5, 1.5e-5, 1.5e-5]
    integrator:
      method: rk4
      dt: 0.1
    publish_rate: 1.0
    rate_factor: 0.0
    stop_after: 56770.0
