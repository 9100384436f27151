# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
The checker's sun sensor and star tracker exclusion rows: a real session passes, tampered fail.

One recorded lockstep session (``leo_gyrostat`` tumbling, an epoch, 3000 s at 0.2 Hz through
an eclipse) with a noisy, quantised six-head sun sensor and a star tracker with Sun and Earth
exclusions; then copies with one message or one recorded parameter changed, each of which must
fail the row that reads it. The statistical rows' own calibration (false alarms at alpha =
1e-4) is that of the models' tests (test/dynamics/test_sun_sensor.py).
"""

import json
import math

from attitude_sim.check import checker, reader
from attitude_sim.testing import Simulation
import pytest
import tamper

pytestmark = pytest.mark.ros

SESSION = {
    'orbit.epoch': '2026-03-20T12:00:00Z', 'publish_rate': 0.2, 'integrator.dt': 0.5,
    'stop_after': 0.0, 'initial.rate_frame': 'eci', 'initial.body_rate': [0.01, 0.02, -0.015],
    'gravity_gradient': False, 'sensors.seed': 7,
    'sensors.sun.rate': 0.2, 'sensors.sun.noise': 0.01, 'sensors.sun.quantization': 0.001,
    'sensors.star_tracker.rate': 0.2, 'sensors.star_tracker.boresight': [0.0, 0.6, 0.8],
    'sensors.star_tracker.noise_cross': 2e-5, 'sensors.star_tracker.noise_about': 2e-4,
    'sensors.star_tracker.sun_exclusion': 40.0, 'sensors.star_tracker.earth_exclusion': 15.0,
}
SUN_ROWS = ('sun sensor samples', 'sun sensor lit heads', 'sun sensor dark heads',
            'sensors/sun = normalised least squares', 'sensors/sun zero exactly',
            'sensors/sun vs the true s_B')
EXCLUSION_ROW = 'star tracker published exactly outside the exclusions'


@pytest.fixture(scope='module')
def recording(tmp_path_factory):
    """Record the session (3000 s); return its path."""
    out = tmp_path_factory.mktemp('sun_check') / 'bag'
    with Simulation('leo_gyrostat', overrides=SESSION, record=out) as sim:
        sim.run_until(3000.0, timeout=600)
        sim.finish()
    return out


def failed(path):
    """Return the names of the failed rows of a recording."""
    _, checks = checker.run_checks(reader.read(str(path)))
    return [c.name for c in checks if c.failed]


def test_the_session_passes_every_row(recording):
    """Every check passes; each sun row and the exclusion row is there and judged."""
    _, checks = checker.run_checks(reader.read(str(recording)))
    assert not [c.name for c in checks if c.failed], checker.format_table(
        [c for c in checks if c.failed])
    for key in SUN_ROWS + (EXCLUSION_ROW, 'star tracker residual about boresight'):
        row = next(c for c in checks if c.name.startswith(key))
        assert row.judged and row.passed and row.family == 'sensors', row
    zero = next(c for c in checks if c.name.startswith('sensors/sun zero exactly'))
    assert 'of 601 samples' in zero.name and not zero.name.startswith(
        'sensors/sun zero exactly when no vector is solved (0 ')   # umbra samples are there


def _lit_sample(rec):
    """Return the index of a sensors/sun message with a non-zero vector and its +x head lit."""
    for i, (_, m) in enumerate(rec.topic('sensors/sun')):
        if m.vector.x > 0.5:
            return i
    raise AssertionError('no lit sample')


def test_a_head_reading_changed_fails_the_least_squares_row(recording, tmp_path):
    """One lit head's reading 0.05 higher: the published vector is no longer its solution."""
    i = _lit_sample(reader.read(str(recording)))

    def bump(topic, k, t, m):
        if topic.endswith('sensors/sun_heads') and k == i:
            m.effort[0] += 0.05
        return t, m
    bad = failed(tamper.rewrite(recording, tmp_path / 'head', bump))
    assert any(n.startswith('sensors/sun = normalised least squares') for n in bad), bad


def test_a_vector_turned_fails_the_least_squares_row(recording, tmp_path):
    """One measured vector rotated by 0.01 rad about x: it is not the heads' solution."""
    i = _lit_sample(reader.read(str(recording)))

    def turn(topic, k, t, m):
        if topic.endswith('/sensors/sun') and k == i:
            c, s = math.cos(0.01), math.sin(0.01)
            v = m.vector
            v.y, v.z = c * v.y - s * v.z, s * v.y + c * v.z
        return t, m
    bad = failed(tamper.rewrite(recording, tmp_path / 'turn', turn))
    assert any(n.startswith('sensors/sun = normalised least squares') for n in bad), bad


def test_a_vector_in_umbra_fails_the_zero_rule(recording, tmp_path):
    """A unit vector published where none can be solved (umbra): the zero rule fails."""
    rec = reader.read(str(recording))
    i = next(k for k, (_, m) in enumerate(rec.topic('sensors/sun'))
             if (m.vector.x, m.vector.y, m.vector.z) == (0.0, 0.0, 0.0))

    def fill(topic, k, t, m):
        if topic.endswith('/sensors/sun') and k == i:
            m.vector.x = 1.0
        return t, m
    bad = failed(tamper.rewrite(recording, tmp_path / 'umbra', fill))
    assert any(n.startswith('sensors/sun zero exactly') for n in bad), bad


@pytest.mark.parametrize('params, row', [
    ({'sensors.sun.noise': 0.013}, 'sun sensor lit heads'),            # 1.3 x the noise
    ({'sensors.sun.noise': 0.013}, 'sensors/sun vs the true s_B'),
    ({'sensors.sun.noise': 0.008}, 'sun sensor dark heads'),
    # 69 deg, not 90: heads that read the Sun would be dark, fewer heads would solve
    ({'sensors.sun.field_of_view': [1.2]}, 'sun sensor dark heads'),
    ({'sensors.sun.field_of_view': [1.2]}, 'sensors/sun zero exactly'),
    ({'sensors.star_tracker.sun_exclusion': 30.0}, EXCLUSION_ROW),
    ({'sensors.star_tracker.earth_exclusion': 20.0}, EXCLUSION_ROW),
])
def test_other_recorded_parameters_fail(recording, tmp_path, params, row):
    """Claiming another model than the one that ran makes the matching row fail."""
    bad = failed(tamper.rewrite(recording, tmp_path / 'params', params=params))
    assert any(n.startswith(row) for n in bad), bad


def test_a_star_tracker_sample_dropped_outside_the_exclusions_fails(recording, tmp_path):
    """A due measurement that the geometry keeps, missing from the recording: the row fails."""
    bad = failed(tamper.rewrite(recording, tmp_path / 'drop',
                                drop=lambda topic, k: topic.endswith('sensors/star_tracker')
                                and k == 3))
    assert any(n.startswith(EXCLUSION_ROW) for n in bad), bad


def test_a_star_tracker_that_sees_only_the_earth_is_not_judged_but_its_dropouts_are(tmp_path):
    """
    Boresight on nadir, Earth exclusion 1 deg: no sample published, none is a failure.

    leo_gyrostat holds the body near LVLH (gravity gradient, 0.01 rad/s at most): +z is
    within a degree of nadir, far inside the Earth's disc (68 deg), for the 100 s: the
    residual statistics are NOT JUDGED and the exclusion row passes with every sample dropped.
    """
    p = {'orbit.epoch': '2026-03-20T12:00:00Z', 'publish_rate': 1.0, 'stop_after': 0.0,
         'sensors.star_tracker.rate': 1.0, 'sensors.star_tracker.noise_cross': 1e-5,
         'sensors.star_tracker.noise_about': 1e-4, 'sensors.star_tracker.earth_exclusion': 1.0}
    with Simulation('leo_gyrostat', overrides=p, record=tmp_path / 'nadir') as sim:
        sim.run_until(100.0, timeout=120)
        res = sim.check()
    assert res.passed, str(res)
    star = res.row('star tracker samples')
    assert not star.judged and 'outside the exclusions' in star.reason
    row = res.row(EXCLUSION_ROW)
    assert row.judged and row.passed and '101 due, 101 dropped' in row.name
    assert not reader.read(str(tmp_path / 'nadir')).topic('sensors/star_tracker')


def test_parameters_recorded_are_the_checker_s(recording):
    """The recording keeps the sun sensor's and the exclusions' parameters (as given)."""
    params = json.loads(reader.read(str(recording)).metadata['attitude_sim']['parameters'])
    assert params['sensors.sun.noise'] == 0.01
    assert params['sensors.star_tracker.sun_exclusion'] == 40.0
