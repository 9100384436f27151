# Monte Carlo campaign: the example controller's 30 deg slew back to LVLH, over dispersed
# inertia, initial attitude, initial rate and initial wheel momenta, on the
# closed-loop scenario leo_slew.yaml (4-wheel pyramid, gravity gradient).
# Run: attitude_sim_campaign config/campaigns/slew_dispersions.yaml --out campaign_out
name: slew_dispersions
description: >-
  Quaternion-feedback PD controller (attitude_sim_example_controller, nominal inertia
  diag(100, 120, 80) kg m^2, 4-wheel pyramid) slewing a gyrostat in a 500 km orbit with
  gravity gradient from 30 deg off LVLH back to LVLH hold.
scenario: leo_slew            # config/scenarios/leo_slew.yaml (or a path to a params file)
parameters:                   # fixed overrides on top of the scenario (node parameter names)
  scenario: slew_dispersions  # a closed-loop case: universal and law checks, no book checks
  publish_rate: 2.0           # control rate, Hz
cases: 100
seed: 20261214
dispersions:
  inertia:                    # 1 sigma about the scenario's value: 5 % on each principal moment
    normal: {sigma: [5.0, 6.0, 4.0]}
  initial.quaternion:         # a random rotation of the 30 deg initial attitude, 1 sigma 3 deg
    rotation: {sigma_deg: 3.0}
  initial.body_rate:          # omega^{B/A}, rad/s per body axis
    normal: {sigma: [0.0005, 0.0005, 0.0005]}
  wheels.initial_momentum:    # N m s per wheel, about the scenario's 0
    uniform: {half_width: [0.5, 0.5, 0.5, 0.5]}
fsw:
  executable: attitude_sim_example_controller
  args: []
  parameters:                 # what the flight computer is configured with (nominal values)
    inertia: [100.0, 0.0, 0.0, 0.0, 120.0, 0.0, 0.0, 0.0, 80.0]
    wheel_axes: [0.816496580927726, 0.0, 0.5773502691896258,
                 0.0, 0.816496580927726, 0.5773502691896258,
                 -0.816496580927726, 0.0, 0.5773502691896258,
                 0.0, -0.816496580927726, 0.5773502691896258]
    bandwidth: 0.05           # rad/s
    damping_ratio: 0.9
    max_torque: 0.2           # N m
stop:
  after: 400.0                # simulated s (the node's stop_after)
  timeout: 300.0              # wall s; a case still running then fails
target:
  quaternion: [0.0, 0.0, 0.0, 1.0]   # in LVLH: the example controller's target
metrics:
  final_attitude_error: {max: 0.1}           # deg
  settling_time: {threshold: 1.0, max: 250.0}  # deg, s
  final_rate_error: {max: 0.01}              # deg/s
  peak_wheel_momentum: {max: 3.0}            # N m s (the wheels hold 4.0)
  peak_wheel_torque: {max: 0.2}              # N m
  saturation_time: {max: 0.0}                # s: no wheel at a limit
