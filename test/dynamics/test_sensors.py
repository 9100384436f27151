# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""Sensor, friction, torque-noise and latency models against their closed forms (no ROS)."""

import math
import pathlib

from attitude_sim import config as cfg
from attitude_sim.dynamics import codegen, integrators, models, sensors, torques
from attitude_sim.engine import Simulator
from attitude_sim.kinematics import quaternion as quat
import numpy as np
import pytest
from scipy import stats

ALPHA = 1e-4
"""Two-sided false-alarm probability of each statistical bound below (seeded: deterministic)."""

RIGID = {'inertia': [100.0, 0.0, 0.0, 0.0, 120.0, 0.0, 0.0, 0.0, 80.0],
         'gravity_gradient': False, 'initial.rate_frame': 'eci', 'initial.frame': 'eci'}
ONE_WHEEL = dict(RIGID, **{'wheels.names': ['w'], 'wheels.axes': [0.0, 0.0, 1.0],
                           'wheels.spin_inertia': [0.05]})


def chi2_bounds(df):
    """Two-sided ALPHA bounds of chi^2_df / df."""
    return stats.chi2.ppf(ALPHA / 2, df) / df, stats.chi2.ppf(1 - ALPHA / 2, df) / df


# --- gyro ------------------------------------------------------------------------------------

@pytest.mark.parametrize('arw,rrw,period', [(1e-4, 0.0, 0.1), (0.0, 1e-6, 0.1),
                                            (3e-5, 2e-7, 0.05), (1e-3, 1e-4, 1.0)])
def test_discrete_gyro_allan_variance_is_ieee952_exactly(arw, rrw, period):
    """
    The discrete model's expected Allan variance is arw^2/tau + rrw^2 tau/3 at every tau = nT.

    Computed from the model's weights (sensors.allan_discrete), not sampled: equal to
    rounding (1e-12 relative), which shows the discretisation is exact for interval means.
    """
    for n in (1, 2, 3, 8, 50, 333):
        c0, _ = sensors.allan_discrete(arw, rrw, period, n)
        tau = n * period
        assert c0 / 2.0 == pytest.approx(float(sensors.allan_variance_model(arw, rrw, tau)),
                                         rel=1e-12)


def _gyro_errors(arw, rrw, period, n, seed=3, bias=(0.0, 0.0, 0.0), q=0.0):
    g = sensors.Gyro(period, arw, rrw, bias, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0), q,
                     sensors.stream(seed, 'sensors.gyro'))
    w = (0.01, -0.02, 0.003)
    return np.array([g.measure(w) for _ in range(n)]) - np.array(w)


@pytest.mark.slow
def test_gyro_allan_deviation_follows_arw_and_rrw():
    """
    Sampled gyro errors: Allan variance at octaves of tau inside the chi^2 bounds.

    120000 samples at 10 Hz (3.3 h), ARW 1e-4 rad/s^0.5, RRW 2e-6 rad/s^1.5 (cross-over near
    tau = 87 s, so both slopes -1/2 and +1/2 are in range). edf from the model's exact
    difference covariance (Satterthwaite); each bound two-sided 1e-4.
    """
    arw, rrw, period = 1e-4, 2e-6, 0.1
    e = _gyro_errors(arw, rrw, period, 120000, bias=(1e-3, -2e-3, 0.0))
    n = 1
    while len(e) // n >= 10:
        for axis in range(3):
            avar, m = sensors.allan_variance(e[:, axis], n)
            c0, c1 = sensors.allan_discrete(arw, rrw, period, n)
            lo, hi = chi2_bounds(sensors.allan_edf(c0, c1, m))
            assert lo <= avar / (c0 / 2.0) <= hi, (n, axis, avar / (c0 / 2.0), lo, hi)
        n *= 2


def test_gyro_white_sigma_and_quantization():
    """Sample std of the error = sqrt(arw^2/T + rrw^2 T/12 + q^2/12): chi^2 bound, 60000 df."""
    arw, period, q = 2e-4, 0.1, 1e-4  # per-sample sigma 6.3e-4 rad/s, q well below it
    e = _gyro_errors(arw, 0.0, period, 20000, q=q)
    var = float(np.mean(e * e))
    g = sensors.Gyro(period, arw, 0.0, (0.0,) * 3, (0.0,) * 3, (0.0,) * 3, q, None)
    lo, hi = chi2_bounds(e.size)
    assert lo <= var / g.variance <= hi
    # every output is a multiple of q (to rounding of q * k)
    raw = e + np.array((0.01, -0.02, 0.003))
    assert np.max(np.abs(raw / q - np.round(raw / q))) < 1e-6


def test_gyro_scale_factor_and_misalignment():
    """Without noise: (I + diag(s))(I - [theta x]) omega + bias, exactly as the formula."""
    s, th, b = (1e-3, -2e-3, 5e-4), (1e-3, 2e-3, -3e-3), (1e-5, 0.0, -2e-5)
    g = sensors.Gyro(0.1, 0.0, 0.0, b, s, th, 0.0, sensors.stream(0, 'x'))
    w = np.array((0.1, -0.2, 0.3))
    cross = np.array([[0.0, -th[2], th[1]], [th[2], 0.0, -th[0]], [-th[1], th[0], 0.0]])
    expected = np.diag(1.0 + np.array(s)) @ (np.eye(3) - cross) @ w + np.array(b)
    np.testing.assert_allclose(g.measure(tuple(w)), expected, rtol=0, atol=1e-16)


# --- star tracker and wheel speed ------------------------------------------------------------

def test_star_tracker_sigma_across_and_about_boresight():
    """Residual rotation vector components across/about the boresight: sigma within chi^2."""
    bore = (0.3, -0.5, 0.8)
    st = sensors.StarTracker(bore, 2e-5, 1.5e-4, sensors.stream(7, 'sensors.star_tracker'))
    e1, e2, b = (np.array(a) for a in st.axes)
    assert abs(float(b @ np.array(bore)) / np.linalg.norm(bore) - 1.0) < 1e-15
    q = quat.normalize((0.1, 0.2, -0.3, 0.9))
    res = np.array([quat.to_rotation_vector(quat.multiply(quat.conjugate(q), st.measure(q)))
                    for _ in range(20000)])
    lo, hi = chi2_bounds(len(res))
    for axis, sigma in ((e1, 2e-5), (e2, 2e-5), (b, 1.5e-4)):
        r = res @ axis
        assert lo <= float(np.mean(r * r)) / sigma ** 2 <= hi


def test_wheel_speed_sigma_and_quantization():
    """Tachometer error sigma^2 + q^2/12 (Sheppard: q = sigma/4 makes it uniform enough)."""
    ws = sensors.WheelSpeedSensor(2, 0.2, 0.05, sensors.stream(1, 'sensors.wheel_speed'))
    true = (100.0, -37.123)
    e = np.array([ws.measure(true) for _ in range(20000)]) - np.array(true)
    lo, hi = chi2_bounds(e.size)
    assert lo <= float(np.mean(e * e)) / (0.2 ** 2 + 0.05 ** 2 / 12) <= hi


# --- streams ---------------------------------------------------------------------------------

def _sensor_params(**extra):
    p = dict(ONE_WHEEL, **{'initial.body_rate': [0.01, -0.02, 0.03],
                           'sensors.seed': 11, 'sensors.gyro.rate': 10.0,
                           'sensors.gyro.arw': 1e-4, 'sensors.gyro.rrw': 1e-6})
    p.update(extra)
    return p


def _readings(params, periods=50):
    sim = Simulator(cfg.build_config(params))
    out = []
    for _ in range(periods):
        sim.advance_period()
        out.append(sim.read_sensors())
    return sim, out


def test_same_seed_same_readings_other_seed_other():
    """Determinism per seed: bit-identical readings; another seed changes them."""
    _, a = _readings(_sensor_params())
    _, b = _readings(_sensor_params())
    _, c = _readings(_sensor_params(**{'sensors.seed': 12}))
    assert a == b
    assert [r['gyro'] for r in a] != [r['gyro'] for r in c]


def test_enabling_other_sensors_leaves_the_gyro_noise_unchanged():
    """Star tracker and wheel-speed streams are separate: the gyro readings stay bit-identical."""
    _, a = _readings(_sensor_params())
    _, b = _readings(_sensor_params(**{
        'sensors.star_tracker.rate': 5.0, 'sensors.star_tracker.noise_cross': 1e-5,
        'sensors.star_tracker.noise_about': 1e-4, 'sensors.wheel_speed.rate': 10.0,
        'sensors.wheel_speed.noise': 0.1}))
    assert [r['gyro'] for r in a] == [r['gyro'] for r in b]
    assert sum('star_tracker' in r for r in b) == 25  # 5 Hz out of 10 Hz periods
    assert sum('wheel_speed' in r for r in b) == 50


def test_streams_are_independent():
    """Different names give uncorrelated streams (|r| < 4.5 sigma for 1e5 samples)."""
    a = sensors.stream(5, 'sensors.gyro').standard_normal(100000)
    b = sensors.stream(5, 'sensors.star_tracker').standard_normal(100000)
    assert abs(float(np.corrcoef(a, b)[0, 1])) < 4.5 / math.sqrt(1e5)


# --- friction --------------------------------------------------------------------------------

def _spinning_wheel(**friction):
    """One wheel on the body's principal z axis spinning at 200 rad/s, body at rest."""
    p = dict(ONE_WHEEL, **{'wheels.initial_momentum': [0.05 * 200.0]})
    p.update(friction)
    return Simulator(cfg.build_config(p))


def test_viscous_friction_exponential_ramp_down():
    """
    Viscous b: Omega(t) = Omega0 exp(-b (1/Js + 1/J3') t) (body coupling on the z axis).

    With H = J3' w + h constant: dh/dt = -b Omega, Omega = h/Js - w. RK4 at dt 0.1 s with
    b dt/Js = 2e-5: truncation ~1e-20 per step; 1e-10 relative covers rounding over 20000
    steps. Total angular momentum conserved to 1e-12 (friction is internal).
    """
    b = 1e-4
    sim = _spinning_wheel(**{'wheels.viscous_friction': [b]})
    js, j3 = 0.05, 80.0 - 0.05
    lam = b * (1.0 / js + 1.0 / j3)
    om0 = sim.sample().wheel_speed[0]
    h0 = sim.sample().H_N
    for _ in range(200):
        sim.advance_period()
        s = sim.sample()
        assert s.wheel_speed[0] == pytest.approx(om0 * math.exp(-lam * s.t), rel=1e-10)
    assert np.max(np.abs(np.array(s.H_N) - h0)) < 1e-12 * 10.0
    assert s.u_applied == (0.0,)  # the motor did nothing: friction is not motor torque


@pytest.mark.slow
def test_coulomb_friction_linear_ramp_down_then_rest():
    """
    Coulomb c: Omega(t) = Omega0 - c (1/Js + 1/J3') t while Omega > 10 Omega_s, then at rest.

    From 200 rad/s with c = 1e-3 N m: the stop time Omega0 / (c (1/Js + 1/J3')) is 999.4 s.
    Above 10 Omega_s the smoothed sign is 1 to 4e-9 and the derivatives are constant, so RK4
    is exact up to rounding (1e-9 rad/s over 10000 steps at |Omega| <= 200 rad/s). Near rest
    |Omega| decays at about 1/(10 dt): below 1e-12 rad/s 60 s after the stop time.
    """
    c = 1e-3
    sim = _spinning_wheel(**{'wheels.coulomb_friction': [c]})
    js, j3 = 0.05, 79.95
    rate = c * (1.0 / js + 1.0 / j3)
    om0 = sim.sample().wheel_speed[0]
    omega_s = torques.coulomb_speed(c, js, 0.1)
    assert om0 == pytest.approx(200.0, rel=1e-12) and omega_s == pytest.approx(0.02)
    while True:
        sim.step()
        om = sim.model.wheel_speeds(sim.y)[0]
        if om <= 10.0 * omega_s:
            break
        assert om == pytest.approx(om0 - rate * sim.t, abs=1e-9)
    assert sim.t == pytest.approx((om0 - 10.0 * omega_s) / rate, abs=0.1)
    for _ in range(600):
        sim.step()
    assert abs(sim.model.wheel_speeds(sim.y)[0]) < 1e-12


def test_friction_generated_step_equals_generic_path():
    """Generated RK4 step with friction = Gyrostat.rhs + rk4_step, to 1e-14 over 500 steps."""
    wheels = [models.Wheel((1.0, 0.0, 0.0), 0.05, name='a', coulomb_friction=2e-3,
                           viscous_friction=1e-5, coulomb_speed=20.0),
              models.Wheel((0.0, 0.6, 0.8), 0.04, name='b', viscous_friction=3e-5),
              models.Wheel((0.0, 1.0, 0.0), 0.05, name='c', coulomb_friction=1e-3)]
    from attitude_sim.orbit.circular import CircularOrbit
    m = models.Gyrostat([[120.0, 2.0, -1.5], [2.0, 100.0, 0.8], [-1.5, 0.8, 80.0]], wheels,
                        orbit=CircularOrbit.from_altitude(5e5, inclination=0.9),
                        gravity_gradient=True)
    step = codegen.make_rk4_step(m)
    y0 = m.initial_state(quat.normalize((0.1, 0.2, 0.3, 0.9)), (0.01, -0.02, 0.03),
                         [1.0, -0.3, 0.01])
    a, b = list(y0), list(y0)
    u, tau = (0.01, -0.02, 0.0), (0.0, 0.0, 1e-4)
    for k in range(500):
        a = step(k * 0.1, a, 0.1, u, tau)
        b = integrators.rk4_step(m.rhs, k * 0.1, b, 0.1, (u, tau))
    np.testing.assert_allclose(a, b, rtol=0, atol=1e-13)
    assert m.has_friction


def test_zero_friction_generates_the_frictionless_step():
    """Friction parameters present but zero: the same generated source and bit-identical states."""
    off = Simulator(cfg.build_config(dict(ONE_WHEEL, **{
        'initial.body_rate': [0.1, 0.0, 0.2], 'wheels.initial_momentum': [1.0]})))
    zero = Simulator(cfg.build_config(dict(ONE_WHEEL, **{
        'initial.body_rate': [0.1, 0.0, 0.2], 'wheels.initial_momentum': [1.0],
        'wheels.coulomb_friction': [0.0], 'wheels.viscous_friction': [0.0],
        'wheels.max_speed': [0.0], 'wheels.torque_noise': [0.0], 'command_latency': 0.0,
        'sensors.seed': 99})))
    assert off._fast_step.source == zero._fast_step.source
    assert 'O0' not in off._fast_step.source
    for _ in range(100):
        off.advance_period()
        zero.advance_period()
    assert off.y == zero.y


# --- actuator limits, noise, latency ---------------------------------------------------------

def test_max_speed_stops_the_spin_up():
    """A constant command spins the wheel up to wheels.max_speed and no further."""
    sim = Simulator(cfg.build_config(dict(ONE_WHEEL, **{'wheels.max_speed': [50.0],
                                                        'wheels.max_torque': [0.1]})))
    sim.set_wheel_command([0.1])
    for _ in range(400):  # dOmega/dt = u (1/Js + 1/J3') = 2 rad/s^2: 50 rad/s at 25 s
        sim.advance_period()
    om = sim.sample().wheel_speed[0]
    # the limit neglects the body's 0.05/80 share of the reaction: within 1e-3 relative
    assert 50.0 * (1 - 1e-3) <= om <= 50.0 * (1 + 1e-3)
    assert sim.saturated == (True,)


def test_torque_noise_mean_is_what_acted():
    """
    Noisy motor torque: the published (period-mean) torque integrates to the momentum change.

    h_{k+1} - h_k = P u_mean up to rounding (no friction: dh/dt = u in each of the 10 steps
    of a period); the variance of u_mean over 2000 periods is sigma^2 / 10 within chi^2 bounds.
    """
    sim = Simulator(cfg.build_config(dict(ONE_WHEEL, **{'wheels.torque_noise': [1e-3],
                                                        'sensors.seed': 4,
                                                        'integrator.dt': 0.01})))
    sim.set_wheel_command([2e-3])
    prev = sim.sample().h[0]
    means = []
    for _ in range(2000):
        sim.advance_period()
        s = sim.sample()
        # 10 additions to |h| <= 0.5 N m s, each rounding by <= 5.6e-17
        assert s.h[0] - prev == pytest.approx(0.1 * s.u_applied[0], abs=1e-15)
        prev = s.h[0]
        means.append(s.u_applied[0])
    e = np.array(means) - 2e-3
    lo, hi = chi2_bounds(len(e))
    assert lo <= float(np.mean(e * e)) / (1e-3 ** 2 / 10) <= hi


def test_command_latency_delays_the_torque():
    """A command received at t acts from t + latency: h = u (t - t0 - L) afterwards, exactly."""
    sim = Simulator(cfg.build_config(dict(ONE_WHEEL, **{'command_latency': 0.5})))
    for _ in range(3):
        sim.advance_period()
    t0 = sim.t
    sim.set_wheel_command([0.01])
    for _ in range(4):
        sim.advance_period()
        assert sim.sample().h[0] == 0.0 and sim.t < t0 + 0.5 + 1e-9
    for _ in range(10):
        sim.advance_period()
        assert sim.sample().h[0] == pytest.approx(0.01 * (sim.t - t0 - 0.5), abs=1e-15)


# --- validation ------------------------------------------------------------------------------

@pytest.mark.parametrize('override,name', [
    # a 3 Hz gyro's period is not a multiple of the 0.1 s publish period
    ({'sensors.gyro.rate': 3.0}, 'sensors.gyro.rate'),
    # 20 Hz is faster than the 10 Hz publish rate
    ({'sensors.star_tracker.rate': 20.0}, 'sensors.star_tracker.rate'),
    ({'sensors.wheel_speed.rate': 10.0}, 'sensors.wheel_speed.rate'),  # no wheels
    ({'sensors.gyro.rate': 10.0, 'sensors.gyro.misalignment': [0.2, 0.0, 0.0]},
     'sensors.gyro.misalignment'),
    ({'sensors.star_tracker.rate': 1.0, 'sensors.star_tracker.boresight': [0.0, 0.0, 0.0]},
     'sensors.star_tracker.boresight'),
    ({'sensors.gyro.rate': 10.0, 'sensors.gyro.bias': [0.0, 0.0]}, 'sensors.gyro.bias'),
    ({'sensors.seed': -1}, 'sensors.seed'),
    ({'sensors.seed': 1.5}, 'sensors.seed'),
    ({'command_latency': 0.05}, 'command_latency'),  # not a multiple of dt 0.1 s
])
def test_invalid_sensor_parameters_are_refused(override, name):
    """Each bad value raises ConfigError naming the parameter."""
    with pytest.raises(cfg.ConfigError) as e:
        cfg.build_config(dict(RIGID, **override))
    assert e.value.name == name


@pytest.mark.parametrize('name', ['wheels.coulomb_friction', 'wheels.viscous_friction',
                                  'wheels.max_speed', 'wheels.torque_noise'])
def test_wheel_error_parameters_per_wheel(name):
    """One non-negative value per wheel."""
    with pytest.raises(cfg.ConfigError, match='one value per wheel'):
        cfg.build_config(dict(ONE_WHEEL, **{name: [0.1, 0.1]}))
    with pytest.raises(cfg.ConfigError, match='>= 0'):
        cfg.build_config(dict(ONE_WHEEL, **{name: [-0.1]}))


def test_viscous_friction_with_dop853_matches_the_closed_form():
    """The generic right-hand side carries friction too: DOP853 (rtol 1e-11) to 1e-9."""
    b = 1e-4
    sim = _spinning_wheel(**{'wheels.viscous_friction': [b], 'integrator.method': 'dop853'})
    lam = b * (1.0 / 0.05 + 1.0 / 79.95)
    om0 = sim.sample().wheel_speed[0]
    for _ in range(100):
        sim.advance_period()
    assert sim.sample().wheel_speed[0] == pytest.approx(om0 * math.exp(-lam * sim.t), rel=1e-9)


def test_reset_restores_the_gyro_bias_and_drops_delayed_commands():
    """~/reset semantics in the engine: bias back to its initial value, pending commands gone."""
    p = _sensor_params(**{'sensors.gyro.arw': 0.0, 'sensors.gyro.rrw': 1e-3,
                          'sensors.gyro.bias': [1e-3, 0.0, 0.0], 'command_latency': 1.0})
    sim = Simulator(cfg.build_config(p))
    for _ in range(20):
        sim.advance_period()
        sim.read_sensors()
    gyro = sim._sensor_models['gyro']
    assert gyro.bias != (1e-3, 0.0, 0.0)
    sim.set_wheel_command([0.05])
    sim.reset()
    assert gyro.bias == (1e-3, 0.0, 0.0)
    h0 = sim.sample().h[0]
    for _ in range(20):
        sim.advance_period()
    assert sim.sample().h[0] == h0  # the delayed command never acted


ZERO_MODELS = {
    'sensors.seed': 123, 'sensors.gyro.rate': 0.0, 'sensors.gyro.arw': 0.0,
    'sensors.gyro.rrw': 0.0, 'sensors.star_tracker.rate': 0.0, 'sensors.wheel_speed.rate': 0.0,
    'command_latency': 0.0, 'sensors.sun.rate': 0.0, 'sensors.star_tracker.sun_exclusion': 0.0,
    'sensors.star_tracker.earth_exclusion': 0.0,
}


def _flat(d, prefix=''):
    out = {}
    for k, v in d.items():
        if isinstance(v, dict):
            out.update(_flat(v, prefix + k + '.'))
        else:
            out[prefix + k] = v
    return out


SCENARIO_FILES = sorted((pathlib.Path(__file__).resolve().parents[2] / 'config' / 'scenarios')
                        .glob('*.yaml'))


@pytest.mark.slow
@pytest.mark.parametrize('path', SCENARIO_FILES, ids=lambda p: p.stem)
def test_book_scenarios_unchanged_by_zero_model_parameters(path):
    """
    Every scenario: all new parameters present at zero give bit-identical states and samples.

    300 publish periods, a wheel command at period 100 and a body torque at 200 (so the
    limited, commanded paths run too). Scenarios that enable models (leo_sensors) are run
    with and without their own values zeroed.
    """
    import yaml
    params = _flat(yaml.safe_load(path.read_text())['/**']['ros__parameters'])
    params = {k: v for k, v in params.items() if not k.startswith('sensors.')
              and k not in ('command_latency',) and not any(
                  k == 'wheels.' + x for x in ('coulomb_friction', 'viscous_friction',
                                               'max_speed', 'torque_noise'))}
    nw = len(params.get('wheels.names', []))
    zero = dict(params, **ZERO_MODELS)
    if nw:
        zero.update({f'wheels.{x}': [0.0] * nw for x in (
            'coulomb_friction', 'viscous_friction', 'max_speed', 'torque_noise')})
    a, b = Simulator(cfg.build_config(params)), Simulator(cfg.build_config(zero))
    if a._fast_step is not None:
        assert a._fast_step.source == b._fast_step.source
    for k in range(300):
        if k == 100 and nw:
            a.set_wheel_command([0.01] * nw)
            b.set_wheel_command([0.01] * nw)
        if k == 200:
            a.set_body_torque_command([1e-3, 0.0, 0.0])
            b.set_body_torque_command([1e-3, 0.0, 0.0])
        a.advance_period()
        b.advance_period()
        assert a.y == b.y and a.sample() == b.sample() and not b.read_sensors()
