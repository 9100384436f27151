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

# the pipe protocol: records of kind SINGLE (channel, time, length, data), GROUP (group, time,
# the lengths of the group's channels, the data back to back: one per sample) or CONTROL
_SINGLE, _GROUP, _CONTROL = 0, 1, 2
_HEAD = struct.Struct('<BHQI')


def _child(conn, path, custom_data, metadata, ready):
    from attitude_sim.recording.bag import BagError, BagRecorder
    try:
        bag = BagRecorder(path, custom_data=custom_data, metadata=metadata)
    except BagError as e:
        ready.send(str(e))
        return
    ready.send('')
    ids, groups = {}, {}
    try:
        while True:
            try:
                buf = conn.recv_bytes()
            except EOFError:
                break
            pos, end = 0, len(buf)
            while pos < end:
                kind, key, t_ns, n = _HEAD.unpack_from(buf, pos)
                pos += _HEAD.size
                if kind == _GROUP:
                    cids, lens_struct = groups[key]
                    lens = lens_struct.unpack_from(buf, pos)
                    pos = bag.write_group(cids, t_ns, lens, buf, pos + lens_struct.size)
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
                elif what == 'group':
                    gid, members = args
                    groups[gid] = ([ids[m] for m in members],
                                   struct.Struct(f'<{len(members)}I'))
            bag.maybe_flush()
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
        self._groups = []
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
        self._groups.append(struct.Struct(f'<BHQI{len(cids)}I').pack)
        self._append(_CONTROL, 0, 0, pickle.dumps(('group', (gid, list(cids)))))
        return gid

    def _append(self, kind, key, t_ns, data):
        self._batch.append(_HEAD.pack(kind, key, t_ns, len(data)))
        self._batch.append(data)
        self._size += len(data) + _HEAD.size
        if self._size >= self._batch_bytes:
            self.send()

    def write(self, cid, t_ns, data):
        """Queue serialized ``data`` on channel ``cid``."""
        self._append(_SINGLE, cid, t_ns, data)

    def write_group(self, gid, datas, t_ns):
        """Queue one message per channel of a group, all at ``t_ns`` (the per-sample path)."""
        lens = [len(d) for d in datas]
        batch = self._batch
        batch.append(self._groups[gid](_GROUP, gid, t_ns, 0, *lens))
        batch.extend(datas)
        self._size += sum(lens) + _HEAD.size + 4 * len(lens)
        if self._size >= self._batch_bytes:
            self.send()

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
