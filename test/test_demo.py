# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""make demo's closed loop, shortened: two processes in lockstep, recorded, checked, reported."""

import subprocess
import sys

from attitude_sim.check import reader
import pytest

pytestmark = pytest.mark.ros


def test_adcs_demo_end_to_end(tmp_path):
    """The default of make demo: the reference ADCS in another process, modes reported, PASS."""
    out = tmp_path / 'demo'
    p = subprocess.run([sys.executable, '-m', 'attitude_sim.demo', '--out', str(out),
                        '--stop-after', '120.0', '--timeout', '240'],
                       capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, p.stdout + p.stderr
    assert 'attitude_sim_adcs' in p.stdout and 'ADCS modes:' in p.stdout
    assert 't = 0 s: detumble' in p.stdout      # a 5 deg/s tumble: B-dot for the 120 s
    for row in ('angular momentum balance', 'work-energy', 'applied dipole'):
        line = next(ln for ln in p.stdout.splitlines() if ln.startswith(row))
        assert line.rstrip().endswith('PASS'), line
    assert (out / 'report' / 'modes.png').stat().st_size > 10000
    assert "## The ADCS's modes" in (out / 'report' / 'report.md').read_text()
    rec = reader.read(str(out / 'cubesat_adcs'))
    # lockstep: one wheel command (it drives the period) per gyro sample but the last. The
    # rods' command of a period is sent before its wheel command on another topic (another DDS
    # writer): on a loaded machine it can arrive after it and act a period late (seen once in
    # 120 periods); the lockstep contract does not yet wait for it (docs/lockstep.md)
    n = len(rec.topic('sensors/imu'))
    assert n == 121
    assert len(rec.topic('wheel_torque_cmd')) == n - 1
    assert n - 2 <= len(rec.topic('magnetorquer_cmd')) <= n - 1


def test_closed_loop_demo_end_to_end(tmp_path):
    """Simulator and example controller as two processes: one command per sample, all PASS."""
    out = tmp_path / 'demo'
    p = subprocess.run([sys.executable, '-m', 'attitude_sim.demo', '--out', str(out),
                        '--scenario', 'leo_slew', '--stop-after', '30.0', '--timeout', '120'],
                       capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stdout + p.stderr
    assert 'closed loop on ROS domain' in p.stdout
    assert "scenario 'leo_slew' has no book checks: universal and law checks only" in p.stdout
    for row in ('angular momentum balance', 'work-energy', 'applied u = last valid command',
                'reference DOP853: rate deviation'):
        line = next(ln for ln in p.stdout.splitlines() if ln.startswith(row))
        assert line.rstrip().endswith('PASS'), line
    assert (out / 'report' / 'closed_loop.png').stat().st_size > 10000
    rec = reader.read(str(out / 'leo_slew'))
    stamps = {m.header.stamp.sec * 10**9 + m.header.stamp.nanosec
              for _, m in rec.topic('attitude')}
    assert len(stamps) == 301
    # lockstep across processes: the controller answered every sample exactly once, each
    # answer recorded at the time of the sample it answers; the node stops on publishing the
    # last sample (stop_after), in the callback of the answer before it, so the answer to the
    # last sample is never received
    cmd_times = [t for t, _ in rec.topic('wheel_torque_cmd')]
    assert cmd_times == sorted(stamps)[:-1]
