# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
Stops that keep the bag, and writing failures reported once with their cause.

The node runs as a process started from the command line (its own session, so that a signal
to its process group reaches it and its children only, never pytest). No test here uses DDS:
the node's state is read from its log lines, its exit code and its bag, so nothing depends on
discovery or delivery. Timing assumptions are stated per test; each takes a few seconds.
"""

import errno
import os
import pathlib
import shutil
import signal
import subprocess
import threading
import time

from attitude_sim.node import messages as msgs
from attitude_sim.node.sim_node import AttitudeSimNode
from attitude_sim.recording.writer_process import AsyncRecorder
from mcap.reader import make_reader
from node_cmd import node_cmd
import pytest
from rclpy.executors import SingleThreadedExecutor
from rclpy.parameter import Parameter
from rosbags.highlevel import AnyReader
from writer import writer_pid
import yaml

pytestmark = pytest.mark.ros

RUNNING = '[attitude_sim]: simulated '  # the progress line, logged first as the run starts


class Node:
    """A node process with its stderr collected line by line (a reader thread)."""

    def __init__(self, *params, prefix=(), env=None):
        self.proc = subprocess.Popen([*prefix, *node_cmd(*params)], stdout=subprocess.DEVNULL,
                                     stderr=subprocess.PIPE, text=True, start_new_session=True,
                                     env=dict(os.environ if env is None else env,
                                              PYTHONUNBUFFERED='1'))
        self.lines = []
        self._reader = threading.Thread(target=self._read, daemon=True)
        self._reader.start()

    def _read(self):
        for line in self.proc.stderr:
            self.lines.append(line)

    def wait_for(self, text, timeout=30.0):
        """Wait until a stderr line contains ``text`` (False if the node exits first)."""
        t0 = time.monotonic()
        while time.monotonic() - t0 < timeout:
            if any(text in ln for ln in self.lines):
                return True
            if self.proc.poll() is not None:
                self._reader.join(5.0)
                return any(text in ln for ln in self.lines)
            time.sleep(0.01)
        return False

    def finish(self, timeout=30.0):
        """Wait for the exit; return (exit code, stderr)."""
        try:
            self.proc.wait(timeout)
        finally:
            if self.proc.poll() is None:
                os.killpg(self.proc.pid, signal.SIGKILL)
                self.proc.wait()
        self._reader.join(5.0)
        return self.proc.returncode, ''.join(self.lines)


def _ended(pid):
    """Return True once ``pid`` has exited (gone, or a zombie left to its new parent)."""
    try:
        return pathlib.Path(f'/proc/{pid}/stat').read_text().rsplit(')', 1)[1].split()[0] == 'Z'
    except OSError:
        return True


def finished_bag(out):
    """
    Check a bag directory as independent readers see it; return its message count.

    The ``mcap`` library's reader needs the summary (a finished file: footer, statistics,
    chunk indexes); ``rosbags`` reads metadata.yaml and decodes every message.
    """
    mcap = next(pathlib.Path(out).glob('*.mcap'))
    with open(mcap, 'rb') as f:
        summary = make_reader(f).get_summary()
    assert summary is not None and summary.chunk_indexes, 'no summary: the file is unfinished'
    count = summary.statistics.message_count
    with AnyReader([pathlib.Path(out)]) as rd:
        decoded = [rd.deserialize(raw, con.msgtype) for con, _, raw in rd.messages()]
    info = yaml.safe_load((pathlib.Path(out) / 'metadata.yaml').read_text())
    assert len(decoded) == count == info['rosbag2_bagfile_information']['message_count']
    return count


@pytest.mark.parametrize('sig', [signal.SIGTERM, signal.SIGINT], ids=['SIGTERM', 'SIGINT'])
@pytest.mark.parametrize('to', ['group', 'node', 'every process'])
def test_a_stop_signal_finishes_the_bag(tmp_path, sig, to):
    """
    SIGTERM or SIGINT to the group, the node alone or every process: exit 0, a finished bag.

    ``group``: what ``timeout``, CI runners and Ctrl-C send (the node's process group);
    ``every process``: what systemd sends to a unit (its cgroup), here the node and its
    writing process. No traceback anywhere (KeyboardInterrupt included), and the writing
    process ends with the node. Timing: the node starts within 30 s; 0.5 s after its first
    progress line it has recorded samples (rate_factor 20: ~10 s simulated); it stops within
    30 s of the signal (measured: ~0.1 s).
    """
    out = tmp_path / 'bag'
    node = Node('rate_factor:=20.0', f'record.path:={out}')
    writer = writer_pid(node.proc)
    assert writer is not None
    assert node.wait_for(RUNNING), ''.join(node.lines)
    time.sleep(0.5)
    if to == 'group':
        os.killpg(node.proc.pid, sig)
    else:
        if to == 'every process':
            os.kill(writer, sig)
        os.kill(node.proc.pid, sig)
    code, err = node.finish()
    assert code == 0, err
    assert 'Traceback' not in err and 'KeyboardInterrupt' not in err, err
    assert 'recording failed' not in err, err
    assert finished_bag(out) > 100  # the start-up messages and ~100 samples of 8 topics
    assert _ended(writer)


def test_sigkill_to_the_node_leaves_the_writer_to_finish_the_bag_and_end(tmp_path):
    """
    SIGKILL to the node alone: the writing process sees its input end, finishes the bag, ends.

    It ignores SIGINT and SIGTERM, so this is what keeps it from outliving its node. Timing:
    as the signal test; the writer finishes within 10 s of the kill (measured: ~0.06 s).
    """
    out = tmp_path / 'bag'
    node = Node('rate_factor:=20.0', f'record.path:={out}')
    writer = writer_pid(node.proc)
    assert writer is not None and node.wait_for(RUNNING), ''.join(node.lines)
    time.sleep(0.5)
    os.kill(node.proc.pid, signal.SIGKILL)
    code, _ = node.finish()
    assert code == -signal.SIGKILL
    t0 = time.monotonic()
    while not _ended(writer) and time.monotonic() - t0 < 10.0:
        time.sleep(0.01)
    assert _ended(writer)
    assert finished_bag(out) > 100


@pytest.fixture
def small_disk(tmp_path):
    """Mount a 256 KiB tmpfs (root only; skipped where mount is not permitted)."""
    mnt = tmp_path / 'small'
    mnt.mkdir()
    p = subprocess.run(['mount', '-t', 'tmpfs', '-o', 'size=256k', 'tmpfs', str(mnt)],
                       capture_output=True, text=True)
    if p.returncode != 0:
        pytest.skip(f'cannot mount a small tmpfs to fill: {p.stderr.strip() or p.returncode}')
    try:
        yield mnt
    finally:
        subprocess.run(['umount', '-l', str(mnt)], capture_output=True)


def _one_failure_line(err, cause):
    """Return the one ``recording failed:`` line of ``err`` (asserted one, with its cause)."""
    failed = [ln for ln in err.splitlines() if 'recording failed:' in ln]
    assert len(failed) == 1, err
    assert f'recording failed: {cause} writing ' in failed[0], err
    return failed[0]


def test_disk_full_is_reported_once_and_the_node_goes_on(small_disk):
    """
    ENOSPC for real (a 256 KiB tmpfs): one line with the cause, no traceback, on to stop_after.

    600 s of the default gyrostat at 10 Hz is 7.7 MB of bag: the first 1 MiB chunk does not
    fit, whatever the timing. The node goes on simulating and publishing to stop_after and
    exits 1. Timing: none, beyond the run (~1 s) ending within 60 s.
    """
    out = small_disk / 'full'
    node = Node('rate_factor:=0.0', 'stop_after:=600.0', f'record.path:={out}')
    code, err = node.finish(60.0)
    assert code == 1, err
    assert 'Traceback' not in err, err
    line = _one_failure_line(err, 'No space left on device')
    assert f'{out}/' in line, line
    assert 'finished: simulated 600.0 s' in err and '6001 samples' in err, err


def test_disk_full_is_on_diagnostics(ros, small_disk):
    """
    ENOSPC for real, the node in this process: /diagnostics says ERROR with key ``recording``.

    The diagnostics message is taken where the node emits it (no DDS involved); the node has
    published every sample to stop_after. Timing: none (the failure is certain, as above).
    """
    out = small_disk / 'full'
    node = AttitudeSimNode(parameter_overrides=[
        Parameter('inertia', value=[120.0, 0.0, 0.0, 0.0, 100.0, 0.0, 0.0, 0.0, 80.0]),
        Parameter('wheels.names', value=['a', 'b', 'c']),
        Parameter('wheels.axes', value=[1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]),
        Parameter('wheels.spin_inertia', value=[0.05, 0.05, 0.05]),
        Parameter('rate_factor', value=0.0), Parameter('stop_after', value=600.0),
        Parameter('record.path', value=str(out))])
    emitted = []
    emit = node._emit

    def capture(messages, t, record=True):
        emitted.append(messages)
        emit(messages, t, record)

    node._emit = capture
    ex = SingleThreadedExecutor()
    ex.add_node(node)
    try:
        node.run(ex)
        node.publish_diagnostics()
        assert node.published == 6001
        status = [m['/diagnostics'] for m in emitted if '/diagnostics' in m][-1].status[0]
        values = {kv.key: kv.value for kv in status.values}
        assert status.level == msgs.ERROR
        assert status.message.startswith('recording failed: No space left on device'), \
            status.message
        assert values['recording'].startswith(
            f'failed: No space left on device writing {out}/'), values['recording']
        assert node.finish().startswith('No space left on device writing ')
    finally:
        node.finish()
        node.destroy_node()


def test_permission_denied_is_reported_once(tmp_path):
    """
    EACCES for real: the bag directory made read-only after the writer has started.

    The bag's MCAP file stays open and writable; its metadata.yaml is rewritten once a wall
    second and at the end, through a new file, which the directory now refuses. As root the
    node runs without CAP_DAC_OVERRIDE (``setpriv``; skipped without it), so that the
    permission applies to it. Timing: the node (rate_factor 50, stop_after 100: 2 s) has not
    finished when the test, polling every 10 ms, finds metadata.yaml and makes the directory
    read-only; the failure then comes at the next rewrite, at the latest at the end.
    """
    prefix = ()
    if os.geteuid() == 0:
        if shutil.which('setpriv') is None:
            pytest.skip('root without setpriv: permissions do not apply')
        prefix = ('setpriv', '--bounding-set=-dac_override,-dac_read_search', '--')
    out = tmp_path / 'ro'
    node = Node('rate_factor:=50.0', 'stop_after:=100.0', f'record.path:={out}', prefix=prefix)
    try:
        t0 = time.monotonic()
        while not (out / 'metadata.yaml').exists() and time.monotonic() - t0 < 30.0:
            time.sleep(0.01)
        out.chmod(0o555)
        code, err = node.finish(60.0)
    finally:
        if out.exists():
            out.chmod(0o755)
    assert code == 1, err
    assert 'Traceback' not in err, err
    line = _one_failure_line(err, 'Permission denied')
    assert f'writing {out}/metadata.yaml.tmp' in line, line
    assert 'finished: simulated 100.0 s' in err, err


# A fake EIO: a sitecustomize module that, in the writing process only, makes the MCAP file
# fail as a failing disk does (OSError EIO), on a write beyond its first 64 KiB or when it
# is closed (FAULT); everything else (the writer's report, the node's relay) is real.
_FAULT = """
import sys
if 'attitude_sim.recording.writer_process' in getattr(sys, 'orig_argv', ()):
    import errno, os
    from attitude_sim.recording import bag

    class _Failing:
        def __init__(self, f):
            self._f, self._n = f, 0

        def _fail(self):
            raise OSError(errno.EIO, os.strerror(errno.EIO))

        def write(self, data):
            self._n += len(data)
            if os.environ['FAULT'] == 'write' and self._n > 65536:
                self._fail()
            return self._f.write(data)

        def close(self):
            self._f.close()
            if os.environ['FAULT'] == 'close':
                self._fail()

        def __getattr__(self, name):
            return getattr(self._f, name)

    def _open(path, *args, **kwargs):
        f = open(path, *args, **kwargs)
        return _Failing(f) if str(path).endswith('.mcap') else f

    bag.open = _open
"""


@pytest.fixture
def io_errors(tmp_path):
    """Return an environment whose writing processes get the fake EIO of ``_FAULT``."""
    d = tmp_path / 'fault'
    d.mkdir()
    (d / 'sitecustomize.py').write_text(_FAULT)
    return dict(os.environ, PYTHONPATH=os.pathsep.join(
        [str(d)] + [p for p in os.environ.get('PYTHONPATH', '').split(os.pathsep) if p]))


def test_io_error_is_reported_once(tmp_path, io_errors):
    """
    EIO, faked (a sitecustomize in the writing process, ``_FAULT``): one line, exit 1.

    The fake fails the MCAP file's first write beyond 64 KiB: the first chunk (1 MiB) or the
    first flush (once a wall second), whatever the timing. The node goes on to stop_after.
    Timing: none, beyond the run (~1 s) ending within 60 s.
    """
    out = tmp_path / 'eio'
    node = Node('rate_factor:=0.0', 'stop_after:=600.0', f'record.path:={out}',
                env=dict(io_errors, FAULT='write'))
    code, err = node.finish(60.0)
    assert code == 1, err
    assert 'Traceback' not in err, err
    line = _one_failure_line(err, os.strerror(errno.EIO))
    assert f'writing {out}/eio_0.mcap' in line, line
    assert 'finished: simulated 600.0 s' in err, err


def test_an_error_while_finishing_the_bag_is_a_failure(tmp_path, io_errors, monkeypatch):
    """
    EIO, faked, when the writing process closes the finished file: close() reports it.

    The bag is not finished, so the recorder's error says why (the node exits 1 on it). The
    recorder runs in this process (no ROS); its writing process is the real one. Timing: none.
    """
    monkeypatch.setenv('PYTHONPATH', io_errors['PYTHONPATH'])
    monkeypatch.setenv('FAULT', 'close')
    rec = AsyncRecorder(str(tmp_path / 'bag'))
    cid = rec.channel('/a', 'std_msgs/msg/String', None)
    for k in range(100):
        rec.write(cid, k, b'\x00\x01\x00\x00\x01\x00\x00\x00\x00\x00\x00\x00')
    rec.close()
    assert rec.error is not None
    assert rec.error.startswith(f'{os.strerror(errno.EIO)} writing {tmp_path}/bag/bag_0.mcap')
    assert 'unfinished' in rec.error
