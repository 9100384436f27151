# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
A check whose precondition the session does not meet is not judged: neither PASS nor FAIL.

Sessions recorded in-process with :class:`attitude_sim.testing.Simulation`: ``leo_sensors`` for
2.8 s (too short for the star tracker's statistics), ``leo_gyrostat`` with the wheels driven
(its book check needs them idle), and the same recordings tampered, where a real failure must
stay a FAIL.
"""

import json
import subprocess
import sys

from attitude_sim.check import checker
from attitude_sim.testing import CheckResult, Simulation
import pytest
import tamper

pytestmark = pytest.mark.ros

STAR = 'star tracker samples on truth stamps'
IDLE = 'wheels idle (Jacobi energy applies)'


@pytest.fixture(scope='module')
def short_sensors(tmp_path_factory):
    """Record ``leo_sensors`` for 2.8 s (15 star tracker samples at 5 Hz); its check result."""
    path = tmp_path_factory.mktemp('short') / 'leo_sensors'
    with Simulation('leo_sensors', overrides={'stop_after': 0.0}, record=str(path)) as sim:
        sim.run_until(2.8)
        result = sim.check()
    return path, result


@pytest.fixture(scope='module')
def driven_gyrostat(tmp_path_factory):
    """Record ``leo_gyrostat`` with the wheels commanded for 5 s; its check result."""
    path = tmp_path_factory.mktemp('driven') / 'leo_gyrostat'
    with Simulation('leo_gyrostat', overrides={'stop_after': 0.0}, record=str(path)) as sim:
        for k in range(50):
            sim.command_wheels([0.01, -0.01 * (k % 3), 0.005])
        result = sim.check()
    return path, result


def check(path):
    """Run the checker on a recording: a :class:`CheckResult`."""
    ctx, checks = checker.check_recording(str(path))
    return CheckResult(path, checks, ctx.notes)


def run_cli(path, tmp_path):
    """Run ``attitude_sim_check PATH --json --report``: (exit code, stdout, JSON, report.md)."""
    js, rep = tmp_path / 'result.json', tmp_path / 'report'
    p = subprocess.run([sys.executable, '-m', 'attitude_sim.check.checker', str(path),
                        '--json', str(js), '--report', str(rep)], capture_output=True,
                       text=True, timeout=300)
    return p.returncode, p.stdout, json.loads(js.read_text()), (rep / 'report.md').read_text()


def test_a_session_too_short_for_the_star_tracker_is_not_judged(short_sensors, tmp_path):
    """2.8 s of leo_sensors: the star tracker's statistics are not judged, the session passes."""
    path, result = short_sensors
    row = result.row(STAR)
    assert not row.judged and not row.passed and row.result == 'NOT JUDGED'
    assert row.reason == ('session too short: 2.8 s holds 15 samples at 5 Hz, the statistics '
                          'need 20 (a session of 3.8 s or more)')
    assert result.passed, str(result)
    assert row in result.not_judged and row not in result.failed
    # what the session does hold is judged: the count, the gyro's 29 samples and their Allan
    # deviation (10 Hz), the wheel speed residual
    for name in ('sensors/star_tracker messages at 5 Hz', 'gyro samples on truth stamps',
                 'gyro x Allan deviation', 'wheel speed residual'):
        assert result.row(name).judged and result.row(name).passed, name
    assert f'not judged: {STAR}: session too short' in str(result)
    code, out, js, report = run_cli(path, tmp_path)
    assert code == 0, out
    assert 'NOT JUDGED' in out and any(ln.endswith(' passed, 0 failed, 2 not judged')
                                       for ln in out.splitlines()), out
    assert js['passed'] and js['not_judged'] == 2     # the star tracker and the invariant
    star = next(c for c in js['checks'] if c['name'] == STAR)
    assert (star['judged'], star['passed'], star['result']) == (False, False, 'NOT JUDGED')
    assert star['reason'] == row.reason
    assert 'Result: **PASS**' in report and f'| {STAR} |' in report
    assert f'- not judged: {STAR}: session too short' in report


def test_missing_sensor_samples_still_fail_in_a_short_session(short_sensors, tmp_path):
    """Two star tracker messages left out of the 2.8 s recording: a FAIL, not 'too short'."""
    path, _ = short_sensors
    bad = tamper.rewrite(path, tmp_path / 'dropped',
                         drop=lambda topic, i: topic.endswith('sensors/star_tracker')
                         and i in (3, 7))
    result = check(bad)
    assert not result.passed
    failed = {c.name for c in result.failed}
    assert {STAR, 'sensors/star_tracker messages at 5 Hz'} <= failed, str(result)
    assert result.row(STAR).judged and result.row(STAR).measured == '13'


def test_driven_wheels_leave_the_idle_wheels_check_not_judged(driven_gyrostat):
    """leo_gyrostat with an FSW on the wheels: every law passes, the idle-wheels check is moot."""
    _, result = driven_gyrostat
    row = result.row(IDLE)
    assert not row.judged and row.measured == 'driven' and 'wheels were driven' in row.reason
    assert result.passed, str(result)
    assert {c.name for c in result.not_judged} == {IDLE, 'invariant'}
    laws = [c for c in result.checks if c.family == 'law']
    assert len(laws) >= 4 and all(c.judged and c.passed for c in laws)
    assert result.row('reference DOP853: wheel momentum deviation').passed


def test_a_tampered_driven_session_still_fails(driven_gyrostat, tmp_path):
    """Wheel 1's momentum offset by 1e-4 N m s from t = 2 s: the balances FAIL, the verdict too."""
    path, _ = driven_gyrostat

    def offset(topic, i, t, m):
        if topic.endswith('/wheel_momentum') and t >= 2e9:
            m.data[0] += 1e-4
        return t, m
    result = check(tamper.rewrite(path, tmp_path / 'h', offset))
    assert not result.passed
    failed = {c.name.split(':')[0] for c in result.failed}
    assert {'angular momentum balance', 'work-energy'} <= failed, str(result)
    assert not result.row(IDLE).judged    # still moot, and no failure of its own
    code = subprocess.run([sys.executable, '-m', 'attitude_sim.check.checker',
                           str(tmp_path / 'h')], capture_output=True, text=True,
                          timeout=300).returncode
    assert code == 1


def test_a_growth_fit_the_session_is_too_short_for_is_not_judged():
    """spin_intermediate_axis for 5 s: the growth fit needs more; the tumble row still FAILs."""
    with Simulation('spin_intermediate_axis', overrides={'stop_after': 0.0}) as sim:
        sim.run_until(5.0)
        result = sim.check()
    growth = result.row('exponential growth rate')
    assert not growth.judged and growth.reason.startswith('session too short: the growth is '
                                                          'fitted from t = ')
    tumble = result.row('unstable: tumbles')
    assert tumble.judged and not tumble.passed and not result.passed
