# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""The disturbance torques in the engine: held per period, summed, integrated as the laws say."""

import math

from attitude_sim import config as cfg, processes
from attitude_sim.engine import Simulator
from attitude_sim.environment import magnetic
from attitude_sim.environment.model import Environment, EnvironmentConfig
from attitude_sim.kinematics import quaternion as quat
import numpy as np
import pytest
from scipy import integrate

EPOCH = '2026-03-20T12:00:00Z'
ENVIRONMENT_KEYS = ('orbit.epoch', 'environment.', 'disturbances.', 'facets.')


def leo_environment(**over):
    """Return the parameters of config/scenarios/leo_environment.yaml, with overrides."""
    p = processes.load_params(processes.scenario_path('leo_environment'))
    p.update(over)
    return p


def without_environment(p):
    """Return the parameters without any environment parameter (every model off)."""
    return {k: v for k, v in p.items() if not k.startswith(ENVIRONMENT_KEYS)}


def run(p, periods):
    """Return the states after each of ``periods`` publish periods."""
    sim = Simulator(cfg.build_config(p))
    out = []
    for _ in range(periods):
        sim.advance_period()
        out.append(list(sim.y))
    return sim, out


@pytest.mark.parametrize('scenario', ['leo_gyrostat', 'gravity_gradient_pitch',
                                      'spin_major_axis'])
def test_an_epoch_alone_changes_nothing(scenario):
    """An epoch without any torque model gives the same trajectory, bit for bit."""
    p = processes.load_params(processes.scenario_path(scenario))
    _, a = run(p, 200)
    _, b = run({**p, 'orbit.epoch': EPOCH, 'environment.magnetic_field': 'igrf'}, 200)
    assert a == b


def test_no_epoch_no_environment():
    """Without orbit.epoch the engine has no environment (the book scenarios' case)."""
    sim = Simulator(cfg.build_config(without_environment(leo_environment())))
    assert sim.effects is None and sim.environment() is None


def test_held_torque_is_the_sum_of_the_terms_at_the_period_start():
    """tau_env over a period = sum of residual dipole, drag, SRP at the state it starts from."""
    sim = Simulator(cfg.build_config(leo_environment()))
    for _ in range(37):
        sim.advance_period()
    e = sim.environment()
    assert e.names == ('residual_dipole', 'drag', 'srp')
    total = tuple(sum(v[i] for v in e.terms) for i in range(3))
    assert e.tau_B == total
    sim.advance_period()
    assert sim.tau_env == e.tau_B
    # the dipole term is m x R(q)^T B_N with the recorded quantities
    m = (0.01, 0.0, 0.02)
    b_B = quat.rotate_inverse(e.q_NB, e.s.B_N)
    assert np.allclose(e.terms[0], np.cross(m, b_B), rtol=1e-15, atol=0)


def test_residual_dipole_momentum_over_an_orbit_is_the_integral_of_m_x_b():
    """
    H_N(T) - H_N(0) = int R(q) (m x B_B) dt over one orbit, the integral done independently.

    A body so stiff (J = 1e9 kg m^2) that the torque hardly turns it (by 2e-9 rad over the
    orbit; bounded below by 1e-8 rad, which moves the integral by at most that fraction of
    |dH|): the integral is (R(q0) m) x int B_N dt, by adaptive quadrature (scipy's quad,
    rel 1e-12) of the exact IGRF (no interpolation). The engine holds m x B over each 1 s
    period and interpolates B on 10 s nodes; the stated bound is the sum of
    - the hold: a left Riemann sum of a smooth f over [0, T] errs by (P/2)|f(T) - f(0)| plus
      at most P^2/12 int |f''| dt (Euler-Maclaurin; P = 1 s), |f''| <= |m| (4 x 2n)^2 |B|max
      (twice the dipole's turning rate, for the higher degrees);
    - the interpolation: |m| x max|B_interp - B| T with the 5 nT bound of test_model.py.
    """
    J = 1e9
    p = leo_environment(**{'inertia': [J, 0.0, 0.0, 0.0, J, 0.0, 0.0, 0.0, J],
                           'gravity_gradient': False, 'disturbances.drag': False,
                           'disturbances.srp': False, 'wheels.names': [], 'wheels.axes': [],
                           'wheels.spin_inertia': [], 'initial.frame': 'eci',
                           'initial.rate_frame': 'eci',
                           'initial.quaternion': [0.1, -0.2, 0.3, 0.9]})
    config = cfg.build_config(p)
    sim = Simulator(config)
    q0 = tuple(sim.y[0:4])
    H0 = np.array(sim.sample().H_N)
    periods = int(round(config.orbit.period))
    for _ in range(periods):
        sim.advance_period()
    T = sim.t
    dH = np.array(sim.sample().H_N) - H0
    turned = quat.angle_between(q0, tuple(sim.y[0:4]))
    assert turned < 1e-8
    exact = Environment(EnvironmentConfig(epoch=EPOCH, magnetic_field='igrf',
                                          interpolation_step=0.0), config.orbit)
    m_N = np.array(quat.rotate(q0, (0.01, 0.0, 0.02)))
    integral_B = np.array([integrate.quad(lambda t, i=i: exact.at(t).B_N[i], 0.0, T,
                                          limit=400, epsrel=1e-12, epsabs=0.0)[0]
                           for i in range(3)])
    want = np.cross(m_N, integral_B)
    b_max = max(np.linalg.norm(exact.at(t).B_N) for t in np.linspace(0.0, T, 200))
    n = config.orbit.rate
    m_abs = np.linalg.norm(m_N)
    ends = np.linalg.norm(np.cross(m_N, np.subtract(exact.at(T).B_N, exact.at(0.0).B_N)))
    hold = 0.5 * ends + 1.0 / 12.0 * m_abs * (8.0 * n) ** 2 * b_max * T
    interp = m_abs * 5.0 * magnetic.NT * T
    err = float(np.linalg.norm(dH - want))
    attitude = turned * np.linalg.norm(want)
    assert err <= hold + interp + attitude, (err, hold, interp, attitude)
    # and the effect is real: |dH| is orders above the bound
    assert np.linalg.norm(want) > 30.0 * (hold + interp + attitude)
    print(f'|dH| {np.linalg.norm(dH):.4e} N m s, error {err:.2e}, bound {hold + interp:.2e}')


def test_disturbances_are_off_by_default_and_refused_without_their_inputs():
    """Each model is off by default; one that lacks its inputs stops with one line."""
    base = without_environment(leo_environment())
    c = cfg.build_config(base)
    assert not c.environment.enabled and not c.environment.has_torques
    for extra, name in [({'disturbances.srp': True, 'orbit.epoch': EPOCH}, 'disturbances.srp'),
                        ({'disturbances.residual_dipole': [0.1, 0.0, 0.0],
                          'orbit.epoch': EPOCH}, 'disturbances.residual_dipole'),
                        ({'environment.magnetic_field': 'wmm', 'orbit.epoch': EPOCH},
                         'environment.magnetic_field'),
                        ({'orbit.epoch': '2031-01-01T00:00:00Z',
                          'environment.magnetic_field': 'igrf'}, 'orbit.epoch'),
                        ({'orbit.epoch': '2026-02-30T00:00:00Z'}, 'orbit.epoch')]:
        with pytest.raises(cfg.ConfigError) as e:
            cfg.build_config({**base, **extra})
        assert e.value.name == name and '\n' not in str(e.value)
    assert math.isfinite(c.orbit.period)


def test_an_unquoted_epoch_in_a_params_file_is_the_string_rcl_reads(tmp_path):
    """YAML would make 2026-03-20T12:00:00Z a datetime; rcl (and read_params_file) a string."""
    f = tmp_path / 'p.yaml'
    f.write_text('/**:\n  ros__parameters:\n    orbit:\n      epoch: 2026-03-20T12:00:00Z\n'
                 '    scenario: 2026-03-20\n')
    p = cfg.read_params_file(f)
    assert p['orbit.epoch'] == EPOCH and p['scenario'] == '2026-03-20'
    assert cfg.build_config({**without_environment(leo_environment()),
                             'orbit.epoch': p['orbit.epoch']}).environment.days0 == 9575.0
