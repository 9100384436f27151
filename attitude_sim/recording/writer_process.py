# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
The recorder's writing process: the node sends serialized messages, a child writes the bag.

The node packs each message once, publishes those bytes and hands the same bytes to
:class:`AsyncRecorder`, which batches them, framed, into the standard input of a child
interpreter (``python -m attitude_sim.recording.writer_process``, no rclpy in it) running
:class:`attitude_sim.recording.bag.BagRecorder`. The MCAP work then runs on the other core.
The child flushes the open chunk and ``metadata.yaml`` once a wall second; when the pipe
closes (clean stop, or the node killed) it finishes the file. If both processes are killed, at
most the last second is lost.
"""

from array import array
import json
import os
import pickle
import struct
import subprocess
import sys
import time

from attitude_sim.recording.mcap_lean import MESSAGE_FIXED
from mcap.opcode import Opcode

# the pipe protocol: records of kind SINGLE (channel, time, length, data), RUN (a group's
# record lengths, the sample times, then complete MCAP Message records) or CONTROL (pickled)
_SINGLE, _CONTROL, _RUN = 0, 2, 3
_HEAD = struct.Struct('<BHQI')
_PREFIX = struct.Struct('<BQHI')  # Message record: opcode, length, channel, sequence
_TIMES = struct.Struct('<QQ')     # log time, publish time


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


def _child(stream, path, custom_data, metadata):
    from attitude_sim.recording.bag import BagRecorder
    bag = BagRecorder(path, custom_data=custom_data, metadata=metadata)
    ids, groups = {}, {}
    try:
        for buf in _frames(stream):
            pos, end = 0, len(buf)
            while pos < end:
                kind, key, t_ns, n = _HEAD.unpack_from(buf, pos)
                pos += _HEAD.size
                if kind == _RUN:
                    cids, lens_struct = groups[key]
                    lens = lens_struct.unpack_from(buf, pos)
                    pos += lens_struct.size
                    times = array('Q')
                    times.frombytes(buf[pos:pos + 8 * t_ns])  # t_ns carries the count
                    if sys.byteorder != 'little':
                        times.byteswap()
                    pos += 8 * t_ns
                    bag.write_run(cids, lens, times, buf[pos:pos + n])
                    pos += n
                    continue
                data = buf[pos:pos + n]
                pos += n
                if kind == _SINGLE:
                    bag.write_raw(ids[key], t_ns, data)
                    continue
                what, args = pickle.loads(data)
                if what == 'channel':
                    local_id, topic, type_name, qos = args
                    ids[local_id] = bag.channel(topic, type_name, qos)
                    if ids[local_id] != local_id + 1:
                        raise RuntimeError('recorder channel ids out of step')
                elif what == 'group':
                    gid, members = args
                    groups[gid] = ([ids[m] for m in members],
                                   struct.Struct(f'<{len(members)}I'))
            bag.maybe_flush()
    finally:
        bag.close()


def _enlarge_pipe(fd, size=1 << 20):
    """Give the pipe a 1 MiB buffer (Linux F_SETPIPE_SZ) so the node rarely waits on it."""
    try:
        import fcntl
        fcntl.fcntl(fd, getattr(fcntl, 'F_SETPIPE_SZ', 1031), size)
    except (ImportError, OSError):
        pass  # the default 64 KiB still works, with more waiting


def main():
    """
    Entry of the writing process: ``python -m attitude_sim.recording.writer_process``.

    The first frame on standard input is the JSON set-up (path, custom data, metadata).
    """
    stream = sys.stdin.buffer
    setup = json.loads(next(_frames(stream)))
    _child(stream, setup['path'], setup['custom_data'], setup['metadata'])
    return 0


class AsyncRecorder:
    """Parent side: channel registration, batching, and the child's life cycle."""

    def __init__(self, path, custom_data=None, metadata=None, batch_bytes=1 << 16):
        from attitude_sim.recording.bag import check_path
        check_path(path)  # errors (a non-empty directory) are raised here, before the child
        # a plain child interpreter (not multiprocessing's spawn, which would import the node's
        # main module and rclpy again): it imports only the bag writer
        # close_fds=False lets subprocess use posix_spawn (no fork of a process with DDS
        # threads: a forked child can deadlock on a lock held by another thread); Python's own
        # descriptors are non-inheritable anyway
        self._proc = subprocess.Popen(
            [sys.executable, '-m', 'attitude_sim.recording.writer_process'],
            stdin=subprocess.PIPE, bufsize=0, close_fds=False)
        self._fd = self._proc.stdin.fileno()
        _enlarge_pipe(self._fd)
        self._write_frame(json.dumps({'path': path, 'custom_data': custom_data or {},
                                      'metadata': metadata or {}}).encode())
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
            self._append(_CONTROL, 0, 0, pickle.dumps(('channel', (cid, topic, type_name,
                                                                   qos))))
        return cid

    def group(self, cids):
        """Register a fixed list of channels written together; return the group id."""
        gid = len(self._groups)
        # MCAP channel ids are assigned in registration order from 1: local id + 1
        self._groups.append([c + 1 for c in cids])
        self._append(_CONTROL, 0, 0, pickle.dumps(('group', (gid, list(cids)))))
        return gid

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
        Queue one message per channel of a group, all at ``t_ns`` (the per-sample path).

        The complete MCAP Message records are built here, so that the writing process only
        appends and indexes them: a cached prefix (opcode, length, channel, sequence 0, which
        MCAP allows: the field is an optional publisher counter) and the log/publish times.
        Consecutive samples of a group with unchanged lengths form one run, sent as a block.
        """
        run = self._run
        if run is None or run[0] != gid or run[5] != sum(map(len, datas)):
            # a new run (the state packer's lengths are fixed, so the total is enough to see a
            # change; a different layout starts a new run)
            self._close_run()
            lens = tuple(map(len, datas))
            mcap_ids = self._groups[gid]
            pres = tuple(_PREFIX.pack(Opcode.MESSAGE, MESSAGE_FIXED + n, cid, 0)
                         for cid, n in zip(mcap_ids, lens))
            run = self._run = (gid, lens, pres, array('Q'), [], sum(lens),
                               sum(lens) + 40 * len(lens))
        times = _TIMES.pack(t_ns, t_ns)
        run[3].append(t_ns)
        parts = run[4]
        for pre, d in zip(run[2], datas):
            parts += (pre, times, d)
        self._size += run[6]
        if self._size >= self._batch_bytes:
            self.send()

    def _close_run(self):
        run = self._run
        if run is None:
            return
        self._run = None
        gid, lens, _, times, parts, _, _ = run
        records = b''.join(parts)
        if sys.byteorder != 'little':
            times.byteswap()
        self._batch.append(_HEAD.pack(_RUN, gid, len(times), len(records))
                           + struct.pack(f'<{len(lens)}I', *lens) + times.tobytes())
        self._batch.append(records)

    def _write_frame(self, payload):
        view = memoryview(_FRAME.pack(len(payload)) + payload)
        while view:
            n = os.write(self._fd, view)
            view = view[n:]

    def send(self):
        """Hand the queued messages to the writing process (one pipe write)."""
        self._close_run()
        if self._batch:
            self._write_frame(b''.join(self._batch))
            self._batch = []
            self._size = 0
        self._last_send = time.monotonic()

    def maybe_send(self, period=0.25):
        """Send if the last send is ``period`` wall seconds old (bounds the loss on a kill)."""
        if time.monotonic() - self._last_send >= period:
            self.send()

    def close(self, timeout=120.0):
        """Send the rest, let the child finish the file, and wait for it."""
        if self.closed:
            return
        self.closed = True
        self.send()
        self._proc.stdin.close()
        try:
            self._proc.wait(timeout)
        except subprocess.TimeoutExpired:
            self._proc.kill()


if __name__ == '__main__':
    sys.exit(main())
