# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""The node's generated state packer gives the same bytes as Sample + StatePacker (no ROS)."""

import itertools
import math
import pathlib

from attitude_sim import config as cfg
from attitude_sim.cdr.fastcdr import StatePacker
from attitude_sim.engine import Simulator
from attitude_sim.kinematics import scalar
from attitude_sim.node.fastpath import make_state_packer
import pytest
import yaml

SCENARIOS = pathlib.Path(__file__).resolve().parents[2] / 'config' / 'scenarios'


def _params(name, **extra):
    with open(SCENARIOS / name) as f:
        nested = yaml.safe_load(f)['/**']['ros__parameters']
    flat = {}

    def walk(prefix, d):
        for k, v in d.items():
            if isinstance(v, dict):
                walk(prefix + k + '.', v)
            else:
                flat[prefix + k] = v
    walk('', nested)
    flat.update(extra)
    return flat


def _compare(sim, periods, clock, command=None):
    topics, pack_state = make_state_packer(sim, clock)
    reference = StatePacker(sim.wheel_names)
    for k in range(periods):
        if command is not None:
            command(sim, k)
        sim.advance_period()
        want = reference.pack(sim.sample(), clock=clock)
        got = pack_state(sim.t, sim.y, sim.u_applied)
        assert topics == tuple(want)
        # bit for bit: the generated code performs the helpers' operations in their order
        assert got == tuple(want.values()), f'period {k}'


GYROSTATS = [n.name for n in sorted(SCENARIOS.glob('*.yaml'))
             if Simulator(cfg.build_config(_params(n.name))).kind == 'gyrostat']


@pytest.mark.parametrize('name', GYROSTATS)
def test_fast_path_bytes_equal_sample_path(name):
    """Every gyrostat scenario (rigid bodies included): 300 periods, with and without /clock."""
    _compare(Simulator(cfg.build_config(_params(name))), 300, clock=True)
    _compare(Simulator(cfg.build_config(_params(name))), 20, clock=False)


def test_fast_path_driven_tumbling_and_sign_flips():
    """Wheel torques, a body torque, a fast tumble (q_AB and q_NB change sign many times)."""
    p = _params('leo_gyrostat.yaml', **{'initial.body_rate': [0.9, -0.7, 1.3]})
    sim = Simulator(cfg.build_config(p))
    n = sim.n_wheels

    def command(s, k):
        s.set_wheel_command([0.01 * ((k % 7) - 3) / (i + 1) for i in range(n)])
        s.set_body_torque_command((0.02, -0.01 * (k % 3), 0.005))
    _compare(sim, 400, clock=True, command=command)


def test_other_models_keep_the_sample_path():
    """Fuel slug: no generated packer (the node uses Sample + StatePacker)."""
    sim = Simulator(cfg.build_config(_params('fuel_slug_6_8e.yaml')))
    assert make_state_packer(sim, True) is None


def test_fast_path_with_friction_noise_and_latency():
    """Friction, motor torque noise, command latency (the sensors node test's wheels)."""
    p = {'inertia': [120.0, 0.0, 0.0, 0.0, 100.0, 0.0, 0.0, 0.0, 80.0],
         'wheels.names': ['wx', 'wy', 'wz'],
         'wheels.axes': [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0],
         'wheels.spin_inertia': [0.05, 0.05, 0.05],
         'wheels.initial_momentum': [0.5, -1.0, 0.0],
         'wheels.coulomb_friction': [5e-4, 5e-4, 5e-4],
         'wheels.viscous_friction': [2e-6, 2e-6, 2e-6],
         'wheels.torque_noise': [5e-5, 5e-5, 5e-5],
         'sensors.seed': 17, 'command_latency': 0.2}
    sim = Simulator(cfg.build_config(p))

    def command(s, k):
        if k % 10 == 0:
            s.set_wheel_command([0.001 * (k % 3), -0.002, 0.0005])
    _compare(sim, 300, clock=True, command=command)


def _negative_zeros(values):
    return sum(1 for v in values if v == 0.0 and math.copysign(1.0, v) < 0.0)


def test_fast_path_keeps_the_sign_of_every_zero():
    """
    Exact zeros of either sign in the state (a body held in LVLH, idle wheels): same bytes.

    The packer is generated from the laws with only rewrites exact for signed zeros (no
    ``0 * x`` or ``x + 0.0`` dropped), so ``-0.0`` comes out wherever the Sample has it.
    """
    sim = Simulator(cfg.build_config(_params('leo_gyrostat.yaml')))
    topics, pack_state = make_state_packer(sim, clock=True)
    reference = StatePacker(sim.wheel_names)
    lay = sim.layout
    n = sim.n_wheels
    seen = 0
    for k, (sq, sw, sh) in enumerate(itertools.product((0.0, -0.0), repeat=3)):
        sim.steps = 1000 * k
        q_NA = sim.orbit.q_NA(sim.t)
        y = [0.0] * lay.size
        # attitude: LVLH-aligned, its negative, and a quaternion with zero components
        y[lay.q_NB] = (q_NA, tuple(-c for c in q_NA), (sq, 0.6, sq, -0.8))[k % 3]
        y[lay.omega_BN_B] = (sw, -sim.orbit.rate, sq)
        y[lay.h_W] = [sh] * n
        y[lay.wheel_angle] = [sw] * n
        sim.y = y
        s = sim.sample()
        seen += _negative_zeros(list(s.q_NB) + list(s.q_AB) + list(s.omega_BA_B) + list(s.H_N)
                                + list(s.wheel_speed) + list(s.rpy))
        assert pack_state(sim.t, sim.y, sim.u_applied) == \
            tuple(reference.pack(s, clock=True).values()), (sq, sw, sh, k)
    assert seen > 0  # the states do produce negative zeros in the published quantities


@pytest.mark.parametrize('q', [(0.0, 0.0, 0.0, 0.0), (math.nan, 0.0, 0.0, 1.0),
                               (math.inf, 0.0, 0.0, 1.0)])
def test_fast_path_raises_the_laws_error(q):
    """A quaternion without direction: the packer raises normalize's own ValueError."""
    sim = Simulator(cfg.build_config(_params('leo_gyrostat.yaml')))
    _, pack_state = make_state_packer(sim, clock=False)
    sim.y = list(q) + sim.y[4:]
    with pytest.raises(ValueError) as want:
        sim.sample()
    with pytest.raises(ValueError) as got:
        pack_state(sim.t, sim.y, sim.u_applied)
    assert str(got.value) == str(want.value)
    assert 'has no direction' in str(got.value)


def test_packer_source_is_traced_from_the_laws(monkeypatch):
    """
    The packer follows the laws it is generated from: change one, and the packer changes.

    A different Euler clamp in ``scalar.clamp`` (here: none) and a different q_NA law are
    seen in the generated source; nothing in fastpath restates them.
    """
    sim = Simulator(cfg.build_config(_params('leo_gyrostat.yaml')))
    before = make_state_packer(sim, clock=False)[1].source
    assert 'asin(max(-1.0, min(1.0, ' in before
    monkeypatch.setattr(scalar, 'clamp', lambda x, lo, hi: x)
    assert 'asin(max(' not in make_state_packer(sim, clock=False)[1].source
    monkeypatch.undo()
    monkeypatch.setattr(type(sim.orbit), 'q_NA', lambda self, t: (0.0, 0.0, 0.0, 1.0))
    assert 'sin(' not in make_state_packer(sim, clock=False)[1].source.replace('asin(', '')
