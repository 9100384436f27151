# Monte Carlo campaign: B-dot detumbling of the wheel-less 6U of cubesat_detumble.yaml (three
# 0.2 A m^2 rods, a magnetometer) by the reference ADCS, over dispersed initial rates, inertia
# and field models. Pass: detumbled (|omega| below 0.5 deg/s for good) within two orbits.
# Run: attitude_sim_campaign config/campaigns/detumble_dispersions.yaml --out campaign_out
name: detumble_dispersions
description: >-
  Reference ADCS (attitude_sim_adcs) in its B-dot mode on a wheel-less 6U CubeSat, 500 km
  sun-synchronous, IGRF-14 or its dipole, residual dipole, drag and SRP: tip-off rates of about
  3 deg/s per axis, inertia 10 % about nominal.
scenario: cubesat_detumble    # config/scenarios/cubesat_detumble.yaml
parameters:
  scenario: detumble_dispersions
cases: 20
seed: 20261216
dispersions:
  inertia:                    # 1 sigma 10 % on each principal moment
    normal: {sigma: [0.0167, 0.0126, 0.0061]}
  initial.body_rate:          # omega^{B/N}, rad/s per body axis, 1 sigma 1.7 deg/s
    normal: {sigma: [0.03, 0.03, 0.03], mean: [0.0, 0.0, 0.0]}
  environment.magnetic_field: # the truth field: the FSW's B-dot does not know it
    list: {values: [igrf, dipole], mode: cycle}
fsw:
  executable: attitude_sim_adcs
  args: []
  parameters:                 # the flight computer's configuration (nominal values)
    inertia: [0.1670, 0.0, 0.0, 0.0, 0.1259, 0.0, 0.0, 0.0, 0.0611]
    wheel_axes: []
    wheel_spin_inertia: []
    rod_axes: [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]
    rod_max_dipole: [0.2, 0.2, 0.2]
    orbit_inclination: 1.69995
    orbit_raan: 0.5
stop:
  after: 11354.0              # simulated s: two orbits
  timeout: 900.0              # wall s
target:
  quaternion: [0.0, 0.0, 0.0, 1.0]
metrics:
  detumble_time: {threshold: 0.5, max: 11354.0}   # deg/s, s
