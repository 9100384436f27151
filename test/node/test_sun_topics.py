# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
The sun sensor's topics and the star tracker's dropouts on the node, from a recorded session.

One lockstep session of ``leo_gyrostat`` (tumbling slowly, an epoch, 3000 s at 0.2 Hz: an
eclipse entry and exit) with a noise-free six-head sun sensor and a star tracker with Sun and
Earth exclusions, recorded through :class:`attitude_sim.testing.Simulation`. Every value is
recomputed from other recorded topics (``attitude_inertial``, ``environment/sun_direction``,
``environment/eclipse``, ``environment/position``) with numpy, not with the model's code.
"""

import math
import subprocess

from attitude_sim.check import checker, reader
from attitude_sim.contract import stamp_ns
from attitude_sim.kinematics import quaternion as quat
from attitude_sim.orbit.circular import R_EARTH
from attitude_sim.testing import Simulation
from mcap.reader import make_reader
from node_cmd import node_cmd
import numpy as np
import pytest

pytestmark = pytest.mark.ros

EPOCH = '2026-03-20T12:00:00Z'
SESSION = {
    'orbit.epoch': EPOCH, 'publish_rate': 0.2, 'integrator.dt': 0.5, 'stop_after': 0.0,
    'initial.rate_frame': 'eci', 'initial.body_rate': [0.01, 0.02, -0.015],
    'gravity_gradient': False,
    'sensors.sun.rate': 0.2,
    'sensors.star_tracker.rate': 0.2, 'sensors.star_tracker.boresight': [0.0, 0.6, 0.8],
    'sensors.star_tracker.sun_exclusion': 40.0, 'sensors.star_tracker.earth_exclusion': 15.0,
}
SECONDS = 3000.0
SIX = np.array([[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1]], float)
ROUNDING = 1e-12
"""Tolerance of a recomputed unit quantity: the recorded attitude and Sun vector are the
engine's to a few ulps, the rotation and the cosines add a few more."""


@pytest.fixture(scope='module')
def session(tmp_path_factory):
    """Record the session; return (path, histories of the sun topics)."""
    out = tmp_path_factory.mktemp('sun') / 'bag'
    with Simulation('leo_gyrostat', overrides=SESSION, record=out) as sim:
        sim.run_until(SECONDS, timeout=600)
        hist = {t: sim.history(t) for t in ('sensors/sun', 'sensors/sun_heads')}
        latest = {t: sim.latest(t) for t in hist}
        sim.finish()
    return out, hist, latest


def _by_stamp(rec, topic):
    out = {}
    for _, m in rec.topic(topic):
        out.setdefault(stamp_ns(m.header.stamp.sec, m.header.stamp.nanosec), m)
    return out


def test_types_frames_names_and_order(session):
    """Heads as a JointState head_0..5 (effort), then a Vector3Stamped, frame body, each sample."""
    out, _, _ = session
    rec = reader.read(str(out))
    assert rec.types['/sensors/sun_heads'] == 'sensor_msgs/msg/JointState'
    assert rec.types['/sensors/sun'] == 'geometry_msgs/msg/Vector3Stamped'
    n = int(SECONDS * 0.2) + 1
    heads, sun = rec.topic('sensors/sun_heads'), rec.topic('sensors/sun')
    assert len(heads) == len(sun) == n
    for (_, h), (_, s) in zip(heads, sun):
        assert h.header.frame_id == s.header.frame_id == 'body'
        assert (h.header.stamp.sec, h.header.stamp.nanosec) == (s.header.stamp.sec,
                                                                s.header.stamp.nanosec)
        assert list(h.name) == [f'head_{i}' for i in range(6)]
        assert len(h.effort) == 6 and not h.position and not h.velocity
    # within a sample the heads come first, then the vector, then the star tracker
    order = []
    with open(reader.mcap_path(str(out)), 'rb') as f:
        for _, channel, m in make_reader(f).iter_messages(log_time_order=False):
            if m.log_time == 10 * 10 ** 9 and channel.topic.startswith('/sensors/'):
                order.append(channel.topic)
    assert order[:2] == ['/sensors/sun_heads', '/sensors/sun']


def test_readings_and_vector_recomputed_from_the_recorded_truth(session):
    """
    Noise off: each head reads nu max(0, n.s); the vector is s when lit, zero in umbra.

    s from ``environment/sun_direction``, nu = 1 - ``environment/eclipse`` of the same sample.
    The session holds lit samples, umbra samples (the vector zero) and at least one penumbra
    sample (readings scaled by nu, the vector still s).
    """
    out, _, _ = session
    rec = reader.read(str(out))
    sun_dir = [m for _, m in rec.topic('environment/sun_direction')]
    shadow = [m.data for _, m in rec.topic('environment/eclipse')]
    truth = {stamp_ns(m.header.stamp.sec, m.header.stamp.nanosec): (
        np.array([m.vector.x, m.vector.y, m.vector.z]), 1.0 - f) for m, f in zip(sun_dir, shadow)}
    heads, vec = _by_stamp(rec, 'sensors/sun_heads'), _by_stamp(rec, 'sensors/sun')
    kinds = {'lit': 0, 'umbra': 0, 'penumbra': 0}
    for ns, h in heads.items():
        s, nu = truth[ns]
        ideal = nu * np.maximum(SIX @ s, 0.0)
        np.testing.assert_allclose(h.effort, ideal, rtol=0, atol=ROUNDING)
        v = vec[ns].vector
        if nu >= 0.01:
            np.testing.assert_allclose((v.x, v.y, v.z), s, rtol=0, atol=ROUNDING)
            kinds['lit' if nu == 1.0 else 'penumbra'] += 1
        else:
            assert (v.x, v.y, v.z) == (0.0, 0.0, 0.0)
            kinds['umbra'] += nu == 0.0
    assert kinds['lit'] > 100 and kinds['umbra'] > 100 and kinds['penumbra'] >= 1, kinds


def test_history_is_what_was_published(session):
    """Simulation.history of both topics: one row a sample, the recorded values bit for bit."""
    out, hist, latest = session
    rec = reader.read(str(out))
    heads, vec = _by_stamp(rec, 'sensors/sun_heads'), _by_stamp(rec, 'sensors/sun')
    h, s = hist['sensors/sun_heads'], hist['sensors/sun']
    assert len(h) == len(s) == len(heads) == len(vec)
    for row_h, row_s, (ns, mh), ms in zip(h, s, heads.items(), vec.values()):
        assert round(row_h['t'] * 1e9) == ns == round(row_s['t'] * 1e9)
        assert tuple(row_h['reading']) == tuple(mh.effort)
        assert tuple(row_s['s']) == (ms.vector.x, ms.vector.y, ms.vector.z)
    assert latest['sensors/sun']['t'] == SECONDS
    assert tuple(latest['sensors/sun_heads']['reading']) == tuple(h[-1]['reading'])


def test_star_tracker_published_exactly_outside_the_exclusions(session):
    """
    The star tracker's stamps: the due ones minus those inside an exclusion, recomputed.

    From the recorded attitude and environment: angle(b, s) < 40 deg with shadow < 1, or
    angle(b, nadir) - asin(R/|r|) < 15 deg (arccos of the dot products; no sample within
    1e-6 rad of an edge). Both exclusions drop some samples and some are published.
    """
    out, _, _ = session
    rec = reader.read(str(out))
    b = np.array([0.0, 0.6, 0.8])
    q = _by_stamp(rec, 'attitude_inertial')
    sun = _by_stamp(rec, 'environment/sun_direction')
    pos = _by_stamp(rec, 'environment/position')
    shadow = dict(zip(sun, (m.data for _, m in rec.topic('environment/eclipse'))))
    published = set(_by_stamp(rec, 'sensors/star_tracker'))
    expected, by = set(), {'sun': 0, 'earth': 0}
    for ns, m in q.items():
        qq = (m.quaternion.x, m.quaternion.y, m.quaternion.z, m.quaternion.w)
        s = sun[ns].vector
        r = np.array([pos[ns].point.x, pos[ns].point.y, pos[ns].point.z])
        nadir_B = np.array(quat.rotate_inverse(qq, tuple(-r / np.linalg.norm(r))))
        a_sun = math.acos(float(np.clip(b @ np.array([s.x, s.y, s.z]), -1, 1)))
        limb = (math.acos(float(np.clip(b @ nadir_B, -1, 1)))
                - math.asin(R_EARTH / np.linalg.norm(r)))
        assert abs(a_sun - math.radians(40)) > 1e-6 and abs(limb - math.radians(15)) > 1e-6
        by_sun = shadow[ns] < 1.0 and a_sun < math.radians(40.0)
        by_earth = limb < math.radians(15.0)
        by['sun'] += by_sun
        by['earth'] += by_earth
        if not (by_sun or by_earth):
            expected.add(ns)
    assert published == expected
    assert by['sun'] > 10 and by['earth'] > 10 and len(published) > 100, by


@pytest.mark.parametrize('param, name', [
    ('sensors.sun.rate:=1.0', 'sensors.sun.rate'),
    ('sensors.star_tracker.sun_exclusion:=30.0', 'sensors.star_tracker.sun_exclusion'),
])
def test_without_an_epoch_the_node_stops_with_one_line(param, name):
    """No orbit.epoch: exit 2 and one line naming the parameter and the rule."""
    p = subprocess.run(node_cmd(param, 'sensors.star_tracker.rate:=1.0'), capture_output=True,
                       text=True, timeout=60)
    assert p.returncode == 2, p.stderr
    lines = [ln for ln in p.stderr.splitlines() if ln.strip()]
    assert len(lines) == 1, p.stderr
    assert f"'{name}'" in lines[0] and 'needs orbit.epoch' in lines[0]


def test_the_checker_judges_the_noise_free_session(session):
    """The sun rows with the noise off: residuals 0 to rounding, dark heads 0, every row passes."""
    out, _, _ = session
    _, checks = checker.run_checks(reader.read(str(out)))
    assert not [c.name for c in checks if c.failed], checker.format_table(
        [c for c in checks if c.failed])
    sun = [c for c in checks if c.name.startswith(('sun sensor', 'sensors/sun'))]
    assert len(sun) == 6 and all(c.judged for c in sun)
    assert sum('noise off' in c.name for c in sun) == 3
