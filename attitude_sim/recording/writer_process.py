# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
The recorder's writing process: the node sends serialized messages, a child writes the bag.

The node packs each message once, publishes those bytes and hands the same bytes to
:class:`AsyncRecorder`, which batches them, framed, into the standard input of a child
interpreter (``python -m attitude_sim.recording.writer_process``, no rclpy in it) running
:class:`attitude_sim.recording.bag.BagRecorder`. The MCAP work then runs on the other core.
The per-sample path in the node is only list and array appends (about 1 us a sample): the state
topics form a group with fixed payload lengths, consecutive samples a run, sent as its times
and its payloads; the child makes the Message records of a run with numpy.
The child flushes the open chunk and ``metadata.yaml`` once a wall second; when the pipe
closes (clean stop, or the node killed) it finishes the file. If both processes are killed, at
most the last second is lost. The node's pipe writes do not block: what the pipe cannot take
yet (while the child starts, ~0.15 s) waits in the node, up to :data:`MAX_BEHIND` bytes, and
would be lost with the node if it were killed then.

Stops. The child runs in a session (and process group) of its own and ignores SIGINT and
SIGTERM from its first instruction (they are blocked from before its exec until it ignores
them), so that a signal to the node's process group (Ctrl-C, ``timeout``, a CI runner) or to
every process of a systemd unit reaches the node only: the node stops and closes the pipe, and
the child finishes the file. It ends at the end of its input, so it never outlives a node
killed with SIGKILL by more than the time it takes to finish the file.

Failures. A writing failure (disk full, no permission, I/O error: any OSError) ends the child
with exit code 1 and one line on its standard output, the status channel (it writes nothing
else there): the cause and the file, e.g. ``No space left on device writing /path/x_0.mcap``.
It prints no traceback, and does not try to finish the file (the bag keeps what was written
before; readers see it as unfinished). The node finds the child gone (its next pipe write
fails, or :meth:`AsyncRecorder.maybe_send` finds it exited) and reads the line:
:attr:`AsyncRecorder.error`. Exit code 0 means the bag was finished.

The pipe protocol (one protocol, little endian throughout). The stream is a sequence of
*frames*: a ``uint32`` byte count, then that many bytes holding whole *records* (one pipe write
per frame; a frame cut short by a dying node is dropped). A record is the header
``<BHQI`` = kind (``uint8``), key (``uint16``), value (``uint64``), length (``uint32``),
followed by its bytes:

- ``CONTROL`` (2): key 0, value 0; ``length`` bytes of UTF-8 JSON ``[what, args]``:
  ``["setup", {"path", "custom_data", "metadata"}]`` (the first record of the stream),
  ``["channel", [local_id, topic, type_name, qos]]`` (local ids 0, 1, ... in order; ``qos``
  the rosbag2 offered-QoS dict), ``["group", [group_id, [local_id, ...], [length, ...]]]``;
- ``SINGLE`` (0): key = channel local id, value = log time (ns); ``length`` bytes of CDR;
- ``RUN`` (3): key = group id, value = the number of samples ``n``; then ``n`` ``uint64``
  times (ns, 8 n bytes, not counted in ``length``), then ``length`` bytes: the payloads of the
  ``n`` samples, each the group's channels in order with the registered lengths.

No pickle: the stream is data only, JSON or binary as above.
"""

from array import array
import collections
import json
import os
import pathlib
import select
import signal
import struct
import subprocess
import sys
import time

from attitude_sim.recording.mcap_lean import MESSAGE_FIXED, MESSAGE_HEADER, MESSAGE_PREFIX
from mcap.opcode import Opcode

# the pipe protocol (module docstring): record kinds and the record header
_SINGLE, _CONTROL, _RUN = 0, 2, 3
_HEAD = struct.Struct('<BHQI')  # kind, key, value, length
_PREFIX = MESSAGE_PREFIX  # of an MCAP Message record (mcap_lean defines the layout)
_RECORD_FIXED = MESSAGE_HEADER.size  # a record without its payload


_FRAME = struct.Struct('<I')


def _read_exact(stream, n):
    parts, got = [], 0
    while got < n:
        b = stream.read(n - got)
        if not b:
            raise EOFError
        parts.append(b)
        got += len(b)
    return b''.join(parts)


def _frames(stream):
    """Yield the framed batches of the pipe until it closes (a partial frame is dropped)."""
    while True:
        try:
            (n,) = _FRAME.unpack(_read_exact(stream, _FRAME.size))
            yield _read_exact(stream, n)
        except EOFError:
            return


class _Group:
    """Child side of a group: its MCAP channels and how to make records from its payloads."""

    def __init__(self, cids, lengths):
        self.cids = cids
        self.lengths = lengths
        self.stride = sum(lengths)
        self.record_lengths = [_RECORD_FIXED + n for n in lengths]
        self.prefixes = [_PREFIX.pack(Opcode.MESSAGE, MESSAGE_FIXED + n, cid, 0)
                         for cid, n in zip(cids, lengths)]

    def records(self, times, blob):
        """
        Return the complete MCAP Message records of a run, sample after sample.

        ``blob`` holds ``len(times)`` samples of payloads, each the group's channels in order;
        each record is its cached prefix (opcode, length, channel, sequence 0, which MCAP
        allows: the field is an optional publisher counter), log time = publish time = the
        sample's time, then the payload. Assembled column by column with numpy.
        """
        import numpy as np
        n = len(times)  # the node refuses a run whose bytes do not add up (_close_run)
        src = np.frombuffer(blob, np.uint8).reshape(n, self.stride)
        stamp = np.frombuffer(times.tobytes(), np.uint8).reshape(n, 8)
        out = np.empty((n, sum(self.record_lengths)), np.uint8)
        col = off = 0
        for pre, length in zip(self.prefixes, self.lengths):
            out[:, col:col + _PREFIX.size] = np.frombuffer(pre, np.uint8)
            col += _PREFIX.size
            out[:, col:col + 8] = stamp  # log time
            out[:, col + 8:col + 16] = stamp  # publish time
            col += 16
            out[:, col:col + length] = src[:, off:off + length]
            col += length
            off += length
        return memoryview(out.reshape(-1))  # appended to the chunk without another copy


def _control(what, args):
    """Return the bytes of a CONTROL record (header and JSON)."""
    data = json.dumps([what, args]).encode('utf-8')
    return _HEAD.pack(_CONTROL, 0, 0, len(data)) + data


def _child(stream):
    from attitude_sim.recording.bag import BagError, BagRecorder
    bag = None
    ids, groups = {}, {}
    try:
        for buf in _frames(stream):
            pos, end = 0, len(buf)
            while pos < end:
                kind, key, count, n = _HEAD.unpack_from(buf, pos)
                pos += _HEAD.size
                if kind == _RUN:  # count samples: their times, then their payloads
                    group = groups[key]
                    times = array('Q')
                    times.frombytes(buf[pos:pos + 8 * count])
                    if sys.byteorder != 'little':
                        times.byteswap()
                    pos += 8 * count
                    bag.write_run(group.cids, group.record_lengths, times,
                                  group.records(times, buf[pos:pos + n]))
                    pos += n
                    continue
                data = buf[pos:pos + n]
                pos += n
                if kind == _SINGLE:  # count is the time
                    bag.write_raw(ids[key], count, data)
                    continue
                what, args = json.loads(bytes(data).decode('utf-8'))
                if what == 'setup':
                    bag = BagRecorder(args['path'], custom_data=args['custom_data'],
                                      metadata=args['metadata'])
                elif what == 'channel':
                    local_id, topic, type_name, qos = args
                    ids[local_id] = bag.channel(topic, type_name, qos)
                    if ids[local_id] != local_id + 1:
                        raise RuntimeError('recorder channel ids out of step')
                elif what == 'group':
                    gid, members, lengths = args
                    groups[gid] = _Group([ids[m] for m in members], lengths)
            if bag is not None:
                bag.maybe_flush()
    except (BagError, OSError):
        # a writing failure leaves the file as it is: finishing it would fail again, or append
        # a summary after a partly written chunk
        raise
    except BaseException:
        if bag is not None:
            bag.close()  # a bug: what was written is still finished
        raise
    if bag is not None:
        bag.close()


def _child_env():
    """
    Return the writing process's environment: the node's, glibc's malloc told to reuse memory.

    The child allocates and frees buffers of hundreds of KiB (runs, chunks); by default glibc
    maps each one afresh and every page faults on first touch (28,000 faults an orbit at 10 Hz,
    measured, a third of the child's CPU). A 32 MiB mmap threshold keeps them on the heap.
    Other C libraries ignore these variables.
    """
    env = dict(os.environ)
    env.setdefault('MALLOC_MMAP_THRESHOLD_', str(32 << 20))
    env.setdefault('MALLOC_TRIM_THRESHOLD_', str(128 << 20))
    # the child imports the package the node runs (first on its path), and not what the
    # working directory holds: the child starts with -P (no working directory on sys.path),
    # else a folder named attitude_sim or config there shadows the package
    root = str(pathlib.Path(__file__).resolve().parents[2])
    env['PYTHONPATH'] = os.pathsep.join([root] + [p for p in env.get('PYTHONPATH', '').split(
        os.pathsep) if p and p != root])
    return env


def _enlarge_pipe(fd, size=1 << 20):
    """Give the pipe a 1 MiB buffer (Linux F_SETPIPE_SZ) so the node rarely waits on it."""
    try:
        import fcntl
        fcntl.fcntl(fd, getattr(fcntl, 'F_SETPIPE_SZ', 1031), size)
    except (ImportError, OSError):
        pass  # the default 64 KiB still works, with more waiting


_STOPS = (signal.SIGINT, signal.SIGTERM)


def _ignore_stops():
    """Ignore SIGINT and SIGTERM (pending ones, blocked by the node at the spawn, are dropped)."""
    for sig in _STOPS:
        signal.signal(sig, signal.SIG_IGN)
    signal.pthread_sigmask(signal.SIG_UNBLOCK, _STOPS)


def _reason(e):
    """One line for a writing failure: the bag's own message, else the OSError's cause."""
    from attitude_sim.recording.bag import BagError
    if isinstance(e, BagError):
        return str(e)
    return f'{e.strerror or e}' + (f' on {e.filename}' if e.filename else '')


def main():
    """
    Entry of the writing process: ``python -m attitude_sim.recording.writer_process``.

    Standard input carries the pipe protocol of the module docstring, starting with the
    ``setup`` record (path, custom data, metadata); standard output is the status channel.
    SIGINT and SIGTERM are ignored: the process ends at the end of its input.

    Once the bag is finished and closed, the process ends at once (``os._exit``): the
    interpreter's teardown with numpy and mcap loaded took ~85 ms here, which the node, waiting
    for this process, paid at the end of every recorded run. A writing failure (OSError) ends
    it with exit code 1 and its cause as one line on standard output, no traceback (and no
    teardown, which would try the failed write again when it closes the file). Anything else
    is a bug and raises as usual.
    """
    _ignore_stops()
    from attitude_sim.recording.bag import BagError
    try:
        _child(sys.stdin.buffer)
        code = 0
    except (BagError, OSError) as e:
        try:
            os.write(sys.stdout.fileno(), (_reason(e).replace('\n', ' ') + '\n').encode())
        except OSError:
            pass  # the node is gone: nobody to tell
        code = 1
    if __name__ == '__main__' or code:
        for stream in (sys.stdout, sys.stderr):
            try:
                stream.flush()
            except (OSError, ValueError):
                pass
        os._exit(code)
    return 0


_UNFINISHED = 'the bag is unfinished: it holds what was written before'

MAX_BEHIND = 64 << 20
"""Bytes the node may hold for the writing process before it waits for it (64 MiB)."""


class AsyncRecorder:
    """Parent side: channel registration, batching, and the child's life cycle."""

    def __init__(self, path, custom_data=None, metadata=None, batch_bytes=1 << 16):
        from attitude_sim.recording.bag import check_path
        check_path(path)  # errors (a non-empty directory) are raised here, before the child
        # a plain child interpreter (not multiprocessing's spawn, which would import the node's
        # main module and rclpy again): it imports only the bag writer. Its own session: the
        # signals of the node's process group do not reach it (module docstring, Stops), and
        # SIGINT and SIGTERM are blocked from here until it ignores them (the signal mask is
        # inherited across the exec; this thread's only, for the spawn). subprocess runs no
        # Python between fork and exec (vfork, no preexec_fn: a forked copy of a process with
        # DDS threads must not take locks); Python's own descriptors are non-inheritable
        blocked = signal.pthread_sigmask(signal.SIG_BLOCK, _STOPS)
        try:
            self._proc = subprocess.Popen(
                [sys.executable, '-P', '-m', 'attitude_sim.recording.writer_process'],
                stdin=subprocess.PIPE, stdout=subprocess.PIPE, bufsize=0, close_fds=False,
                start_new_session=True, env=_child_env())
        finally:
            signal.pthread_sigmask(signal.SIG_SETMASK, blocked)
        self._fd = self._proc.stdin.fileno()
        self.error = None  # set (a sentence) when the writing process can no longer be fed
        _enlarge_pipe(self._fd)
        # frames the pipe did not take yet: the node does not wait while the child starts
        # (its interpreter and imports, ~0.15 s) or falls behind briefly, only beyond
        # MAX_BEHIND bytes (then it waits for room: back-pressure)
        os.set_blocking(self._fd, False)
        self._unsent = collections.deque()
        self._unsent_bytes = 0
        self._write_frame(_control('setup', {'path': path, 'custom_data': custom_data or {},
                                             'metadata': metadata or {}}))
        self._batch = []
        self._size = 0
        self._batch_bytes = batch_bytes
        self._ids = {}
        self._groups = []
        self._run = None
        self.closed = False
        self._last_send = time.monotonic()

    def channel(self, topic, type_name, qos):
        """Register a topic (once) and return its local id."""
        cid = self._ids.get(topic)
        if cid is None:
            cid = self._ids[topic] = len(self._ids)
            self._append_control('channel', [cid, topic, type_name, qos])
        return cid

    def group(self, cids, lengths):
        """
        Register channels written together with fixed payload lengths; return the group id.

        The per-sample path (:meth:`write_group`) only keeps references: the payload lengths
        of a group never change (the node's state packer has a layout fixed at start-up), and
        a run whose bytes do not add up is refused when it is sent.
        """
        gid = len(self._groups)
        self._groups.append(sum(lengths))
        self._append_control('group', [gid, list(cids), list(lengths)])
        return gid

    def _append_control(self, what, args):
        self._close_run()
        record = _control(what, args)
        self._batch.append(record)
        self._size += len(record)
        if self._size >= self._batch_bytes:
            self.send()

    def _append(self, kind, key, t_ns, data):
        self._close_run()
        self._batch.append(_HEAD.pack(kind, key, t_ns, len(data)))
        self._batch.append(data)
        self._size += len(data) + _HEAD.size
        if self._size >= self._batch_bytes:
            self.send()

    def write(self, cid, t_ns, data):
        """Queue serialized ``data`` on channel ``cid``."""
        self._append(_SINGLE, cid, t_ns, data)

    def write_group(self, gid, datas, t_ns):
        """
        Queue one payload per channel of a group, all at ``t_ns`` (the per-sample path).

        Consecutive samples of a group form one run: the payloads are only referenced here
        (joined once per pipe write); the writing process makes the MCAP records.
        """
        run = self._run
        if run is None or run[0] != gid:
            self._close_run()
            run = self._run = (gid, [], array('Q'), self._groups[gid])
        run[1].extend(datas)
        run[2].append(t_ns)
        self._size += run[3]
        if self._size >= self._batch_bytes:
            self.send()

    def _close_run(self):
        run = self._run
        if run is None:
            return
        self._run = None
        gid, parts, times, stride = run
        payloads = b''.join(parts)
        if len(payloads) != stride * len(times):
            raise ValueError(f'recorder group {gid}: payload lengths changed within a run')
        if sys.byteorder != 'little':
            times.byteswap()
        self._batch.append(_HEAD.pack(_RUN, gid, len(times), len(payloads)) + times.tobytes())
        self._batch.append(payloads)

    def _write_frame(self, payload):
        if self.error is not None:
            return  # the writer is gone: what is queued now is dropped, never fatal
        self._unsent.append(memoryview(_FRAME.pack(len(payload)) + payload))
        self._unsent_bytes += len(payload) + _FRAME.size
        self._drain(wait=self._unsent_bytes > MAX_BEHIND)

    def _drain(self, wait):
        """Write what the pipe takes now; ``wait``: until all is written (or the child died)."""
        unsent = self._unsent
        try:
            while unsent:
                view = unsent[0]
                try:
                    n = os.write(self._fd, view)
                except BlockingIOError:
                    if not wait:
                        return
                    select.select([], [self._fd], [], 1.0)
                    continue
                self._unsent_bytes -= n
                if n == len(view):
                    unsent.popleft()
                else:
                    unsent[0] = view[n:]
        except OSError as e:
            self._failed(e.strerror)

    def _failed(self, how, rc=None):
        """
        Set :attr:`error` (once): the writing process ended or stopped reading.

        Its reason is its status line (module docstring, Failures), else its exit code (killed
        by a signal, ...), else ``how`` it stopped. It closed the pipe because it is ending:
        it is given a moment to end, to read its status line.
        """
        self._unsent.clear()
        self._unsent_bytes = 0
        if self.error is not None:
            return
        if rc is None:
            try:
                rc = _wait(self._proc, 2.0)
            except subprocess.TimeoutExpired:
                pass
        reason = ''
        if rc is not None:  # ended: its status channel holds all it wrote
            try:
                lines = self._proc.stdout.read().decode('utf-8', 'replace').splitlines()
                reason = next((ln.strip() for ln in reversed(lines) if ln.strip()), '')
            except (OSError, ValueError):
                pass
        if not reason:
            if rc is None:
                reason = f'the writing process stopped reading ({how})'
            elif rc < 0:
                reason = f'the writing process exited with code {rc} ({_signal_name(-rc)})'
            else:
                reason = f'the writing process exited with code {rc} ({how})'
        self.error = f'{reason}; {_UNFINISHED}'

    def send(self):
        """Hand the queued messages to the writing process (one frame; what the pipe takes)."""
        self._close_run()
        if self._batch:
            self._write_frame(b''.join(self._batch))
            self._batch = []
            self._size = 0
        elif self._unsent and self.error is None:
            self._drain(wait=False)
        self._last_send = time.monotonic()

    def maybe_send(self, period=0.25):
        """
        Send if the last send is ``period`` wall seconds old (bounds the loss on a kill).

        Then also look whether the writing process has ended (a writing failure): found even
        when nothing is sent (a paused node).
        """
        if time.monotonic() - self._last_send >= period:
            self.send()
            if self.error is None:
                rc = self._proc.poll()
                if rc is not None:
                    self._failed('it ended', rc)

    def close(self, timeout=120.0):
        """
        Send the rest, let the child finish the file, and wait for it.

        Afterwards :attr:`error` is None only if the bag was finished (the child's exit code
        0); else it says why not.
        """
        if self.closed:
            return
        self.closed = True
        self.send()
        if self.error is None:
            self._drain(wait=True)
        try:
            self._proc.stdin.close()
        except OSError:
            pass  # a dead writer: the error is already recorded
        try:
            rc = _wait(self._proc, timeout)
        except subprocess.TimeoutExpired:
            self._proc.kill()
            self._proc.wait()
            rc = None
            if self.error is None:
                self.error = (f'the writing process did not finish the bag within {timeout:g} '
                              's and was killed; ' + _UNFINISHED)
        if rc:
            self._failed('while finishing the bag', rc)
        self._proc.stdout.close()


def _signal_name(number):
    try:
        return signal.Signals(number).name
    except ValueError:
        return f'signal {number}'


def _wait(proc, timeout):
    """
    ``proc.wait(timeout)`` woken by the child's exit (a Linux pidfd) instead of polling.

    ``Popen.wait`` with a timeout polls with sleeps growing to 50 ms, which a short run paid
    at its end (the writer finishes the file within a few ms of the last message).
    """
    try:
        fd = os.pidfd_open(proc.pid)
    except (AttributeError, OSError):
        return proc.wait(timeout)
    try:
        if not select.select([fd], [], [], timeout)[0]:
            raise subprocess.TimeoutExpired(proc.args, timeout)
    finally:
        os.close(fd)
    return proc.wait()


if __name__ == '__main__':
    sys.exit(main())
