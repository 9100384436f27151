# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
The recorder's writing process: the node sends serialized messages, a child writes the bag.

The node serializes each message once, publishes those bytes and hands the same bytes to
:class:`AsyncRecorder`, which batches them (one pipe write per publish period) to a child
process (``spawn``, no rclpy in it) running :class:`attitude_sim.recording.bag.BagRecorder`.
The MCAP work then runs on the other core. The child flushes the open chunk and
``metadata.yaml`` once a wall second; when the pipe closes (clean stop, or the node killed) it
finishes the file. If both processes are killed, at most the last second is lost.
"""

import multiprocessing
import pickle
import struct
import time

_HEAD = struct.Struct('<HQI')  # channel id, log time ns, length
_CTRL_CHANNEL = 0xFFFF


def _child(conn, path, custom_data, metadata, ready):
    from attitude_sim.recording.bag import BagError, BagRecorder
    try:
        bag = BagRecorder(path, custom_data=custom_data, metadata=metadata)
    except BagError as e:
        ready.send(str(e))
        return
    ready.send('')
    ids = {}
    try:
        while True:
            try:
                buf = conn.recv_bytes()
            except EOFError:
                break
            view = memoryview(buf)
            pos = 0
            while pos < len(buf):
                cid, t_ns, n = _HEAD.unpack_from(view, pos)
                pos += _HEAD.size
                data = bytes(view[pos:pos + n])
                pos += n
                if cid == _CTRL_CHANNEL:
                    kind, args = pickle.loads(data)
                    if kind == 'channel':
                        local_id, topic, type_name, qos = args
                        ids[local_id] = bag.channel(topic, type_name, qos)
                    elif kind == 'close':
                        raise EOFError
                else:
                    bag.write_raw(ids[cid], t_ns, data)
            bag.maybe_flush()
    except EOFError:
        pass
    finally:
        bag.close()


class AsyncRecorder:
    """Parent side: channel registration, batching, and the child's life cycle."""

    def __init__(self, path, custom_data=None, metadata=None, batch_bytes=1 << 16):
        ctx = multiprocessing.get_context('spawn')
        child_conn, self._conn = ctx.Pipe(duplex=False)
        ready_r, ready_w = ctx.Pipe(duplex=False)
        self._proc = ctx.Process(target=_child, args=(child_conn, path, custom_data, metadata,
                                                      ready_w),
                                 daemon=False, name='attitude_sim_recorder')
        self._proc.start()
        child_conn.close()
        err = ready_r.recv() if ready_r.poll(60.0) else 'the recorder process did not start'
        if err:
            self._proc.join(5.0)
            from attitude_sim.recording.bag import BagError
            raise BagError(err)
        self._batch = []
        self._size = 0
        self._batch_bytes = batch_bytes
        self._ids = {}
        self.counts = {}
        self.closed = False
        self._last_send = time.monotonic()

    def channel(self, topic, type_name, qos):
        """Register a topic (once) and return its local id."""
        cid = self._ids.get(topic)
        if cid is None:
            cid = self._ids[topic] = len(self._ids)
            self.counts[topic] = 0
            self._append(_CTRL_CHANNEL, 0, pickle.dumps(('channel', (cid, topic, type_name,
                                                                     qos))))
        return cid

    def _append(self, cid, t_ns, data):
        self._batch.append(_HEAD.pack(cid, t_ns, len(data)))
        self._batch.append(data)
        self._size += len(data) + _HEAD.size
        if self._size >= self._batch_bytes:
            self.send()

    def write(self, topic, cid, t_ns, data):
        """Queue serialized ``data`` on channel ``cid``."""
        self.counts[topic] += 1
        self._append(cid, t_ns, data)

    def send(self):
        """Hand the queued messages to the writing process (one pipe write)."""
        if self._batch:
            self._conn.send_bytes(b''.join(self._batch))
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
        self._conn.close()
        self._proc.join(timeout)
