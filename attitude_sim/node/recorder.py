# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""The node's recording: its topics as channels of an :class:`AsyncRecorder`, written as sent."""

from typing import Any, Mapping, Optional, Sequence

from attitude_sim import config as cfg
from attitude_sim.cdr import exact as cdr
from attitude_sim.node import messages as msgs
from attitude_sim.node.messages import COMMAND_QOS, LATCHED_QOS, STATE_QOS
from attitude_sim.recording import bag as bagmod
from attitude_sim.recording import msgdefs
from attitude_sim.recording.writer_process import AsyncRecorder
from geometry_msgs.msg import Vector3Stamped
from rclpy.node import Node
from rclpy.publisher import Publisher
from rclpy.serialization import serialize_message
from std_msgs.msg import Float64MultiArray


class NodeRecorder:
    """Adapter from the node's topics to the recording: resolved names, QoS, channels."""

    def __init__(self, node: Node, publishers: Mapping[str, Publisher]):
        """
        Open ``node.config.record_path`` with a channel for each of ``publishers`` and commands.

        ``publishers``: the node's, by the name it writes them under (relative topic names,
        ``/clock``, ``/diagnostics``); the commands and their ``/rejected`` topics get one each.
        A record path that cannot be opened raises :class:`attitude_sim.config.ConfigError`.
        """
        try:
            self.bag = AsyncRecorder(
                node.config.record_path,
                custom_data={'scenario': node.config.scenario, 'package': 'attitude_sim'},
                metadata=bagmod.parameters_metadata(node.param_values, node.config.scenario,
                                                    node.get_fully_qualified_name()))
        except bagmod.BagError as e:
            raise cfg.ConfigError('record.path', str(e)) from None
        state_qos = bagmod.offered_qos(STATE_QOS)
        latched_qos = bagmod.offered_qos(LATCHED_QOS)
        cmd_qos = bagmod.offered_qos(COMMAND_QOS)
        self.channels = {}
        self._gid = None
        for name, pub in publishers.items():
            self._add(name, pub.topic_name, pub.msg_type,
                      latched_qos if name in msgs.LATCHED_TOPICS else state_qos)
        ns = node.get_namespace().rstrip('/')
        rods = (('magnetorquer_cmd', Float64MultiArray),) if node.config.magnetorquers else ()
        for name, t in (('wheel_torque_cmd', Float64MultiArray),
                        ('body_torque_cmd', Vector3Stamped)) + rods:
            self._add(name, f'{ns}/{name}', t, cmd_qos)
            self._add(name + '/rejected', f'{ns}/{name}/rejected', t, cmd_qos)

    def _add(self, name, topic, msg_type, qos):
        cid = self.bag.channel(topic, msgdefs.type_name(msg_type), qos)
        self.channels[name] = (topic, cid)

    def write(self, name: str, data: bytes, ns: int) -> None:
        """Record the serialized message ``data`` on channel ``name`` at log time ``ns``."""
        self.bag.write(self.channels[name][1], ns, data)

    def write_sample(self, topics: Sequence[str], datas: Sequence[bytes], ns: int) -> None:
        """Record one sample: ``datas[i]`` on channel ``topics[i]``, all at log time ``ns``."""
        # the state packer's topics, their order and payload lengths are fixed at start-up
        # (a change would be refused by the recorder), so the group is registered once
        gid = self._gid
        if gid is None:
            gid = self._gid = self.bag.group([self.channels[k][1] for k in topics],
                                             [len(d) for d in datas])
        self.bag.write_group(gid, datas, ns)

    def record_command(self, name: str, msg: Any, t: float, rejected: bool) -> None:
        """Record a command message as received at simulated time ``t`` (s), or as rejected."""
        key = name + ('/rejected' if rejected else '')
        self.write(key, cdr.exact(serialize_message(msg), msg), msgs.stamp_ns(t))

    def maybe_send(self) -> None:
        """Send what is queued to the writing process once a quarter wall second; see its end."""
        self.bag.maybe_send()

    @property
    def error(self) -> Optional[str]:
        """Why the recording stopped, or None."""
        return self.bag.error

    def close(self) -> None:
        """Send the rest and wait for the writing process to finish the file."""
        self.bag.close()
