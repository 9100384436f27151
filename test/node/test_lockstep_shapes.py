# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
The lockstep holds for the FSW shapes teams write (test/fsw_shapes.py), each in its own process.

For every shape the simulator node and the FSW run as two processes, twice, on the scenario
test/fixtures/lockstep_sensors.yaml (every sensor at the 10 Hz publish rate, 10 s simulated):
the two recordings must be identical on every topic but /diagnostics (wall-clock figures),
bit for bit (tolerance 0: a lockstep run is a function of its parameters and its FSW only),
and the FSW must report 0 stale ticks (a tick whose newest gyro sample is older than the
tick's time). The timer shapes run with ``lockstep_fsw: timer``. Nothing here depends on
timing: a slow machine makes the runs slower, not different.
"""

import json
import pathlib
import signal
import subprocess
import sys

from attitude_sim.check import reader
from attitude_sim.node import replay
import pytest

HERE = pathlib.Path(__file__).resolve().parents[1]
SCENARIO = HERE / 'fixtures' / 'lockstep_sensors.yaml'
SHAPES = HERE / 'fsw_shapes.py'
STOP = 10.0
PERIODS = 100           # STOP at the 10 Hz publish rate


def _run_session(tmp_path, name, shape, fsw_mode, profile=True, ns=None):
    """Run node + FSW processes once; return (bag path, FSW summary dict, node stderr)."""
    bag = tmp_path / name
    summary = tmp_path / f'{name}.json'
    ros = ['--ros-args', '--params-file', str(SCENARIO)]
    if ns:
        ros += ['-r', f'__ns:=/{ns}']
    fsw = subprocess.Popen([sys.executable, str(SHAPES), shape, '--summary', str(summary)]
                           + (['--lockstep-profile'] if profile else []) + ros,
                           stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    try:
        node = subprocess.run(
            [sys.executable, '-m', 'attitude_sim.node.sim_node'] + ros
            + ['-p', f'stop_after:={STOP}', '-p', f'record.path:={bag}',
               '-p', f'lockstep_fsw:={fsw_mode}'],
            capture_output=True, text=True, timeout=240)
    finally:
        fsw.send_signal(signal.SIGINT)
        _, fsw_err = fsw.communicate(timeout=30)
    assert node.returncode == 0, node.stderr
    assert summary.exists(), fsw_err
    return bag, json.loads(summary.read_text()), node.stderr


def _assert_identical(bag_a, bag_b):
    rec_a, rec_b = reader.read(str(bag_a)), reader.read(str(bag_b))
    topics = sorted(t for t in rec_a.messages if not t.endswith('/diagnostics'))
    assert topics == sorted(t for t in rec_b.messages if not t.endswith('/diagnostics'))
    diffs = replay.compare(rec_a, rec_b, topics)
    text = replay.format_comparison(diffs)
    for d in diffs:
        assert d.count_a == d.count_b == d.matched, text
        assert d.max_diff == 0.0, text
    return rec_a


@pytest.mark.ros
@pytest.mark.parametrize('shape, mode, profile', [
    ('callback', 'callback', True),
    ('timer', 'timer', True),
    ('rate_groups', 'timer', True),
    ('multithreaded', 'timer', True),
    # another process reading sensors/* only, without the lockstep's Fast DDS profile: as a
    # user's FSW runs (each period then waits for its reader's 5 ms acknowledgement delay)
    ('sensor_only', 'timer', False),
])
def test_shape_runs_bit_identical_twice_with_no_stale_tick(tmp_path, shape, mode, profile):
    """Two process runs give the same recording, and the FSW always saw its tick's samples."""
    bag_a, sum_a, _ = _run_session(tmp_path, 'a', shape, mode, profile)
    bag_b, sum_b, _ = _run_session(tmp_path, 'b', shape, mode, profile)
    rec = _assert_identical(bag_a, bag_b)
    cmds = rec.messages['/wheel_torque_cmd']
    for s in (sum_a, sum_b):
        assert s['stale_ticks'] == 0, s['stale_at'][:10]
    if mode == 'callback':
        assert len(cmds) >= PERIODS    # one answer per sample, the one to the last included
    else:
        # ticks at 0.1 .. 10.0 s: the first one period after t = 0, each answered once
        assert sum_a['first_tick'] == pytest.approx(0.1)
        assert PERIODS - 1 <= len(cmds) <= PERIODS
        ticks = {round(0.1 * k, 6) for k in range(1, PERIODS)}
        assert {round(t * 1e-9, 6) for t, _ in cmds} >= ticks
    assert sum_a['commands'] == sum_b['commands']


@pytest.mark.ros
def test_fleet_two_spacecraft_one_clock_deterministic(tmp_path):
    """Two spacecraft of one fleet process, each with its timer FSW: reproducible, no stale."""
    sc2_file = tmp_path / 'sc2.yaml'   # sc2: its own initial rate
    sc2_file.write_text(SCENARIO.read_text().replace(
        'body_rate: [0.0001, -0.00005, 0.00008]', 'body_rate: [0.001, 0.0, -0.0005]'))

    def fleet(name):
        out = tmp_path / name
        fsws = []
        for ns in ('sc1', 'sc2'):
            fsws.append((ns, tmp_path / f'{name}_{ns}.json', subprocess.Popen(
                [sys.executable, str(SHAPES), 'timer', '--lockstep-profile', '--summary',
                 str(tmp_path / f'{name}_{ns}.json'), '--ros-args', '--params-file',
                 str(SCENARIO), '-r', f'__ns:=/{ns}'],
                stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)))
        try:
            p = subprocess.run(
                [sys.executable, '-m', 'attitude_sim.node.fleet', f'sc1={SCENARIO}',
                 f'sc2={sc2_file}', '--record', str(out), '--ros-args', '-p',
                 f'stop_after:={STOP}', '-p', 'lockstep_fsw:=timer'],
                capture_output=True, text=True, timeout=240)
        finally:
            for _, _, proc in fsws:
                proc.send_signal(signal.SIGINT)
                proc.communicate(timeout=30)
        assert p.returncode == 0, p.stderr
        return out, {ns: json.loads(f.read_text()) for ns, f, _ in fsws}

    out_a, sums_a = fleet('a')
    out_b, sums_b = fleet('b')
    for ns in ('sc1', 'sc2'):
        _assert_identical(out_a / ns, out_b / ns)
        for sums in (sums_a, sums_b):
            assert sums[ns]['stale_ticks'] == 0
            assert sums[ns]['ticks'] >= PERIODS - 1
    # the two spacecraft are distinct (sc2's own initial rate), each on its own topics
    sc1 = reader.read(str(out_a / 'sc1')).messages['/sc1/body_rate']
    sc2 = reader.read(str(out_a / 'sc2')).messages['/sc2/body_rate']
    assert sc1[0][1].vector.x != sc2[0][1].vector.x
