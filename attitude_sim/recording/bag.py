# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
Write a rosbag2 (Jazzy) bag directory with the ``mcap`` library.

``<name>_0.mcap`` plus ``metadata.yaml`` (version 9), as ``ros2 bag record -s mcap`` leaves
it. Records are written with the ``mcap`` library's record classes through
:class:`attitude_sim.recording.mcap_lean.LeanWriter` (a fast path for messages).

MCAP: profile ``ros2``, schemas ``ros2msg`` (complete concatenated definitions), messages
``cdr`` as the caller serialized them (the node's bytes from :mod:`attitude_sim.cdr`;
:meth:`BagRecorder.write` serializes an rclpy message itself), chunked and indexed. log_time =
publish_time = simulated time in ns (:func:`attitude_sim.contract.time_ns`). The offered QoS
of each channel is derived from a QoS profile object (:func:`offered_qos`). The open chunk is
closed and written out at least once a wall second (and whenever it exceeds ``chunk_size``),
and ``metadata.yaml`` is rewritten then, so that a killed process leaves a file readable up to
its last second. A write that fails (disk full, no permission, I/O error) raises
:class:`BagWriteError`, whose message names the cause and the file
(``No space left on device writing /path/x_0.mcap``).
"""

import json
import os
import time

from attitude_sim.contract import NS_PER_S
from attitude_sim.recording import msgdefs
from attitude_sim.recording.mcap_lean import LeanWriter
import yaml

ROS_DISTRO = 'jazzy'
_INFINITE = {'sec': 9223372036, 'nsec': 854775807}


def qos_dict(reliability='reliable', depth=10, durability='volatile', history='keep_last',
             deadline=None, lifespan=None, liveliness='automatic', lease=None,
             avoid_ros_namespace_conventions=False):
    """One rosbag2 v9 offered-QoS profile as a dict (durations in ns, None = infinite)."""
    def duration(ns):
        if ns is None:
            return dict(_INFINITE)
        sec, nsec = divmod(ns, NS_PER_S)
        return {'sec': sec, 'nsec': nsec}
    return {'history': history, 'depth': depth, 'reliability': reliability,
            'durability': durability, 'deadline': duration(deadline),
            'lifespan': duration(lifespan), 'liveliness': liveliness,
            'liveliness_lease_duration': duration(lease),
            'avoid_ros_namespace_conventions': avoid_ros_namespace_conventions}


# what a publisher offers for a SYSTEM_DEFAULT policy (rmw_fastrtps, Jazzy); a zero duration
# is the rmw default, infinite
_SYSTEM_DEFAULT = {'history': 'keep_last', 'reliability': 'reliable', 'durability': 'volatile',
                   'liveliness': 'automatic'}


def offered_qos(profile):
    """
    Return the rosbag2 offered-QoS dict of a QoS profile (an ``rclpy.qos.QoSProfile``).

    The recording's QoS entries are derived from the node's profile objects (``STATE_QOS``,
    ``COMMAND_QOS``, ``LATCHED_QOS``), read by attribute: no rclpy import here.
    """
    def policy(kind):
        name = getattr(profile, kind).name.lower()
        return _SYSTEM_DEFAULT[kind] if name == 'system_default' else name

    def duration(kind):
        ns = getattr(profile, kind).nanoseconds
        return ns or None
    return qos_dict(policy('reliability'), profile.depth, policy('durability'),
                    policy('history'), duration('deadline'), duration('lifespan'),
                    policy('liveliness'), duration('liveliness_lease_duration'),
                    bool(profile.avoid_ros_namespace_conventions))


class _NoAliases(yaml.SafeDumper):
    """YAML without anchors/aliases (each QoS profile written out in full, as rosbag2 does)."""

    def ignore_aliases(self, data):
        return True


class BagError(RuntimeError):
    """The bag cannot be created (path exists, not writable, ...)."""


class BagWriteError(BagError):
    """Writing the bag failed (ENOSPC, EACCES, EIO, ...): the cause and the file, one line."""

    def __init__(self, err, path):
        """``err``: the OSError; ``path``: the file written (if the error does not name it)."""
        super().__init__(f'{err.strerror or err} writing {err.filename or path}')
        self.errno = err.errno


class _BagFile:
    """The MCAP file of a bag: what the writer calls, its OSErrors as BagWriteError."""

    def __init__(self, path):
        self.path = path
        self._f = open(path, 'wb')

    def write(self, data):
        try:
            return self._f.write(data)
        except OSError as e:
            raise BagWriteError(e, self.path) from None

    def tell(self):
        return self._f.tell()

    def flush(self):
        try:
            self._f.flush()
        except OSError as e:
            raise BagWriteError(e, self.path) from None

    def close(self):
        try:
            self._f.close()
        except OSError as e:
            raise BagWriteError(e, self.path) from None


def check_path(path):
    """Raise BagError unless ``path`` can become a new bag directory."""
    path = os.path.abspath(path)
    if os.path.exists(path) and (not os.path.isdir(path) or os.listdir(path)):
        raise BagError(f'{path} exists and is not empty (rosbag2 will not overwrite)')
    parent = os.path.dirname(path.rstrip('/')) or '.'
    if os.path.exists(parent) and not os.access(parent, os.W_OK):
        raise BagError(f'cannot create {path}: {parent} is not writable')


class BagRecorder:
    """Write messages to a new bag directory; ``close()`` finishes and indexes it."""

    def __init__(self, path, custom_data=None, metadata=None, chunk_size=1 << 20,
                 flush_period=1.0):
        self.path = os.path.abspath(path)
        check_path(self.path)
        try:
            os.makedirs(self.path, exist_ok=True)
            self.file_name = os.path.basename(self.path.rstrip('/')) + '_0.mcap'
            self._stream = _BagFile(os.path.join(self.path, self.file_name))
        except OSError as e:
            raise BagError(f'cannot create {self.path}: {e}') from None
        self._writer = LeanWriter(self._stream, chunk_size=chunk_size)
        from attitude_sim import __version__
        self._writer.start(profile='ros2', library=f'attitude_sim {__version__}')
        self._writer.add_metadata('ROS_DISTRO', {'ROS_DISTRO': ROS_DISTRO})
        for name, data in (metadata or {}).items():
            self._writer.add_metadata(name, {k: str(v) for k, v in data.items()})
        self.custom_data = {k: str(v) for k, v in (custom_data or {}).items()}
        self._schemas = {}
        self._channels = {}
        self._topics = {}
        self.start_ns = None
        self.end_ns = None
        self.flush_period = flush_period
        self._last_flush = time.monotonic()
        self.closed = False
        self._write_metadata_yaml()

    def channel(self, topic, type_name, qos=None):
        """Register (once) and return the channel id of a topic of type ``pkg/msg/Name``."""
        cid = self._channels.get(topic)
        if cid is not None:
            return cid
        sid = self._schemas.get(type_name)
        if sid is None:
            sid = self._writer.register_schema(
                name=type_name, encoding='ros2msg',
                data=msgdefs.full_definition(type_name).encode('utf-8'))
            self._schemas[type_name] = sid
        qos = qos or qos_dict()
        cid = self._writer.register_channel(
            topic=topic, message_encoding='cdr', schema_id=sid,
            metadata={'offered_qos_profiles': yaml.dump([qos], Dumper=_NoAliases,
                                                        sort_keys=False).strip()})
        self._channels[topic] = cid
        self._topics[topic] = (type_name, qos)
        return cid

    def write_raw(self, cid, t_ns, data):
        """Append serialized CDR ``data`` on channel ``cid`` at ``t_ns`` (log = publish time)."""
        self._writer.add_message(cid, t_ns, data, t_ns, self._writer.count(cid))
        self._times(t_ns)

    def write_run(self, cids, lengths, times, blob):
        """Append a run of samples of complete records (see LeanWriter.add_run)."""
        self._times(min(times))
        self._times(max(times))
        self._writer.add_run(cids, lengths, times, blob)

    def _times(self, t_ns):
        if self.start_ns is None or t_ns < self.start_ns:
            self.start_ns = t_ns
        if self.end_ns is None or t_ns > self.end_ns:
            self.end_ns = t_ns

    @property
    def counts(self):
        """Messages recorded per topic."""
        return {topic: self._writer.count(cid) for topic, cid in self._channels.items()}

    def write(self, topic, msg, t_ns, qos=None):
        """Serialize and append one ROS message (rclpy needed only here)."""
        from attitude_sim.cdr import exact as cdr
        from rclpy.serialization import serialize_message
        cid = self.channel(topic, msgdefs.type_name(type(msg)), qos)
        self.write_raw(cid, t_ns, cdr.exact(serialize_message(msg), msg))
        self.maybe_flush()

    def maybe_flush(self):
        """Flush if the last flush is ``flush_period`` wall seconds old."""
        now = time.monotonic()
        if now - self._last_flush >= self.flush_period:
            self.flush(now)

    def flush(self, now=None):
        """Write out the open chunk and refresh metadata.yaml (bounded loss on a crash)."""
        self._writer.flush()
        self._stream.flush()
        self._write_metadata_yaml()
        self._last_flush = time.monotonic() if now is None else now

    def _write_metadata_yaml(self):
        start = self.start_ns or 0
        duration = (self.end_ns - start) if self.end_ns is not None else 0
        counts = self.counts
        total = sum(counts.values())
        info = {
            'version': 9,
            'storage_identifier': 'mcap',
            'duration': {'nanoseconds': duration},
            'starting_time': {'nanoseconds_since_epoch': start},
            'message_count': total,
            'topics_with_message_count': [
                {'topic_metadata': {'name': topic, 'type': tname, 'serialization_format': 'cdr',
                                    'offered_qos_profiles': [qos],
                                    'type_description_hash': ''},
                 'message_count': counts[topic]}
                for topic, (tname, qos) in self._topics.items()],
            'compression_format': '',
            'compression_mode': '',
            'relative_file_paths': [self.file_name],
            'files': [{'path': self.file_name, 'starting_time': {'nanoseconds_since_epoch': start},
                       'duration': {'nanoseconds': duration}, 'message_count': total}],
            'custom_data': self.custom_data,
            'ros_distro': ROS_DISTRO,
        }
        tmp = os.path.join(self.path, 'metadata.yaml.tmp')
        try:
            with open(tmp, 'w', encoding='utf-8') as f:
                yaml.dump({'rosbag2_bagfile_information': info}, f, Dumper=_NoAliases,
                          sort_keys=False)
            os.replace(tmp, os.path.join(self.path, 'metadata.yaml'))
        except OSError as e:
            raise BagWriteError(e, tmp) from None

    def close(self):
        """Finish the MCAP (summary, indexes) and write the final metadata.yaml."""
        if self.closed:
            return
        self.closed = True
        self._writer.finish()
        self._stream.close()
        self._write_metadata_yaml()


def parameters_metadata(values, scenario, node_name):
    """Return the MCAP metadata of a run: package version, scenario, parameters (JSON)."""
    from attitude_sim import __version__
    return {'attitude_sim': {'package_version': __version__, 'scenario': scenario,
                             'node': node_name,
                             'parameters': json.dumps(values, sort_keys=True)}}
