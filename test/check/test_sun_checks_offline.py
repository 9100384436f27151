# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
The sun sensor and exclusion rows on sessions made by the engine alone (no ROS, no recording).

The engine's readings at every sample are put in message-shaped objects beside the truth
arrays a recording gives the checker (``t``, ``q_NB``), so that each row's noise-off,
quantised and too-short branches are judged cheaply. The recorded path (a node, the MCAP, the
reader) is test/check/test_sun_checks.py's.
"""

from types import SimpleNamespace

from attitude_sim import config as cfg
from attitude_sim.check import sun_checks
from attitude_sim.contract import stamp_of, time_ns
from attitude_sim.engine import Simulator
import numpy as np
import pytest

RIGID = {'inertia': [100.0, 0.0, 0.0, 0.0, 120.0, 0.0, 0.0, 0.0, 80.0],
         'gravity_gradient': False, 'initial.rate_frame': 'eci', 'initial.frame': 'eci',
         'orbit.epoch': '2026-03-20T12:00:00Z', 'publish_rate': 0.2, 'integrator.dt': 1.0,
         'initial.body_rate': [0.01, 0.02, -0.015], 'sensors.sun.rate': 0.2,
         'sensors.seed': 3}


class _Recording:
    """The part of a :class:`attitude_sim.check.reader.Recording` the rows read."""

    def __init__(self, messages):
        self.messages = messages

    def topic(self, name):
        return self.messages.get(name, [])


def _header(t):
    sec, nanosec = stamp_of(t)
    return SimpleNamespace(stamp=SimpleNamespace(sec=sec, nanosec=nanosec), frame_id='body')


def session(params, periods):
    """Run the engine for ``periods`` publish periods; return a checker context of it."""
    c = cfg.build_config(params)
    sim = Simulator(c)
    t, q = [], []
    msgs = {'sensors/sun_heads': [], 'sensors/sun': [], 'sensors/star_tracker': []}
    for _ in range(periods + 1):
        r = sim.read_sensors()
        ns = time_ns(sim.t)
        t.append(sim.t)
        q.append(sim.sample().q_NB)
        if 'sun' in r:
            msgs['sensors/sun_heads'].append((ns, SimpleNamespace(
                header=_header(sim.t), effort=list(r['sun'].readings))))
            x, y, z = r['sun'].s_B
            msgs['sensors/sun'].append((ns, SimpleNamespace(
                header=_header(sim.t), vector=SimpleNamespace(x=x, y=y, z=z))))
        if 'star_tracker' in r:
            msgs['sensors/star_tracker'].append((ns, SimpleNamespace(header=_header(sim.t))))
        sim.advance_period()
    return SimpleNamespace(rec=_Recording(msgs), config=c,
                           s=SimpleNamespace(t=np.array(t), q_NB=np.array(q)))


def rows(ctx):
    """Return the sun and exclusion rows by the start of their names."""
    return {c.name.split(' (')[0].split(':')[0]: c for c in sun_checks.checks(ctx)}


@pytest.fixture(scope='module')
def orbit_noise_off():
    """Return a session of a quantised noise-free sun sensor: 3000 s, through an eclipse."""
    return session(dict(RIGID, **{'sensors.sun.quantization': 0.01}), 600)


def test_noise_off_rows_hold_the_deterministic_bounds(orbit_noise_off):
    """
    Noise off, q = 0.01: lit residuals within q/2, dark heads 0, vector within its bound.

    Every row is judged and passes; the zero rule counts the umbra samples.
    """
    r = rows(orbit_noise_off)
    for name in ('sun sensor lit heads', 'sun sensor dark heads',
                 'sensors/sun = normalised least squares of sensors/sun_heads',
                 'sensors/sun zero exactly when no vector is solved',
                 'sensors/sun vs the true s_B'):
        assert r[name].judged and r[name].passed, r[name]
    assert 'noise off' in sun_checks.checks(orbit_noise_off)[1].name
    lit = r['sun sensor lit heads']
    assert 0.0 < lit.error <= 0.005 + 1e-12   # rounding to 0.01 does err, by at most q/2


def test_a_coarse_quantization_is_not_judged_statistically():
    """Q = 0.05 > 2 sigma = 0.02: the lit heads' and the vector's sigma rows are not judged."""
    r = rows(session(dict(RIGID, **{'sensors.sun.noise': 0.01,
                                    'sensors.sun.quantization': 0.05}), 200))
    assert not r['sun sensor lit heads'].judged
    assert 'coarser than twice the noise' in r['sun sensor lit heads'].reason
    assert not r['sensors/sun vs the true s_B'].judged
    assert r['sensors/sun = normalised least squares of sensors/sun_heads'].passed


def test_a_short_session_is_not_judged_and_a_missing_sample_fails():
    """10 samples (50 s at 0.2 Hz): not judged; the same span with one sample lost fails."""
    ctx = session(RIGID, 9)
    (row,) = sun_checks.checks(ctx)
    assert not row.judged and 'session too short' in row.reason
    long = session(RIGID, 30)
    long.rec.messages['sensors/sun_heads'] = long.rec.messages['sensors/sun_heads'][:-12]
    long.rec.messages['sensors/sun'] = long.rec.messages['sensors/sun'][:-12]
    (row,) = sun_checks.checks(long)
    assert row.judged and not row.passed


def test_a_star_tracker_message_off_schedule_is_wrong():
    """A measurement stamped between due instants counts against the exclusion row."""
    p = dict(RIGID, **{'publish_rate': 1.0, 'sensors.sun.rate': 0.0,
                       'sensors.star_tracker.rate': 0.5,
                       'sensors.star_tracker.sun_exclusion': 30.0})
    ctx = session(p, 40)
    row = rows(ctx)['star tracker published exactly outside the exclusions']
    assert row.passed, row
    ctx.rec.messages['sensors/star_tracker'].append(
        (time_ns(3.0), SimpleNamespace(header=_header(3.0))))
    row = rows(ctx)['star tracker published exactly outside the exclusions']
    assert not row.passed and '1 off schedule' in row.measured
