# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
Every use the package makes of rclpy's private internals (Jazzy, rclpy 7.1.6), in one place.

rclpy documents none of these: a point release may rename or change them without notice.
Each one is wrapped here, says what it relies on and which public API would do instead,
and test/node/test_rclpy_private.py holds each to what the package expects of it. Nothing
else in the package imports ``rclpy.impl`` or reaches into ``handle`` or ``_``-attributes of
rclpy's objects.
"""

from typing import Any, Callable, List, Mapping, Sequence

from rclpy.context import Context
from rclpy.impl.implementation_singleton import rclpy_implementation as _rclpy
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.publisher import Publisher
from rclpy.subscription import Subscription

RCLError = _rclpy.RCLError
"""
The error rclpy's C extension raises when an rcl call fails (``_rclpy.RCLError``).

The node and the replay catch it around their loops: a signal that shuts the context down
while a message is being published makes that publish raise it. Public alternative: its base
class, ``RuntimeError``, which catches more than rcl's failures.
"""

RCLInvalidROSArgsError = _rclpy.RCLInvalidROSArgsError
"""
The error rcl raises for malformed ``--ros-args`` (``_rclpy.RCLInvalidROSArgsError``).

Raised by :func:`rclpy.utilities.remove_ros_args` (an unreadable params file, a ``-p`` rule
that does not parse). Public alternative: its bases, ``RCLError`` (private too) and
``RuntimeError``, which cannot tell a bad argument from other failures.
"""


def parameter_overrides(node: Node) -> Mapping[str, Parameter]:
    """
    Return every parameter override rclpy holds for ``node``, declared or not: name -> value.

    The command line's ``-p`` rules and params files, merged by rcl, and the node's
    ``parameter_overrides`` argument on top, as rclpy declares from them. Uses
    ``Node._parameter_overrides``. Public alternative: none that shows undeclared overrides
    without declaring them (``automatically_declare_parameters_from_overrides=True`` declares
    every one); :func:`rclpy.parameter.parameter_dict_from_yaml_file` reads one params file
    only, without the ``-p`` rules.
    """
    return node._parameter_overrides


def raw_publisher(publisher: Publisher) -> Callable[[bytes], None]:
    """
    Return a function that publishes already serialized CDR bytes on ``publisher``.

    The bound ``publish_raw`` of the publisher's C handle (``Publisher.handle``), which skips
    :meth:`rclpy.publisher.Publisher.publish`'s Python layer (its handle lock and type checks)
    on the node's per-sample path. Public alternative: ``publisher.publish(data)``, which in
    Jazzy takes ``bytes`` too and publishes the same bytes through the same call.
    """
    return publisher.handle.publish_raw


def subscription_wait_set(context: Context, count: int) -> '_rclpy.WaitSet':
    """
    Return an rcl wait set for ``count`` subscriptions (no other entities) of ``context``.

    ``_rclpy.WaitSet`` on ``Context.handle``, as :func:`rclpy.wait_for_message` builds one. For
    :func:`wait_for_subscriptions`. Public alternative: an executor's ``spin_once``, which
    builds its wait set anew from every entity of its nodes at each call.
    """
    return _rclpy.WaitSet(count, 0, 0, 0, 0, 0, context.handle)


def wait_for_subscriptions(wait_set: '_rclpy.WaitSet', subscriptions: Sequence[Subscription],
                           timeout: float) -> List[Subscription]:
    """
    Wait up to ``timeout`` s until one of ``subscriptions`` has a message; return the ready ones.

    The ready subscriptions come in the order given (an empty list after the timeout). Uses
    the wait set of :func:`subscription_wait_set` (``clear_entities``, ``add_subscription``
    with ``Subscription.handle``, ``wait`` in integer ns, ``get_ready_entities``, matched by
    the handles' ``pointer``), as :func:`rclpy.wait_for_message` does. Public alternative:
    :func:`rclpy.wait_for_message`, for one topic, with a subscription made for each call.
    """
    wait_set.clear_entities()
    for sub in subscriptions:
        wait_set.add_subscription(sub.handle)
    wait_set.wait(max(0, int(timeout * 1e9)))
    ready = wait_set.get_ready_entities('subscription')
    if not ready:
        return []
    return [sub for sub in subscriptions if sub.handle.pointer in ready]


def take_message(subscription: Subscription) -> Any:
    """
    Take one message from ``subscription``; return it, or None if none was there.

    The message as the subscription's callback gets it (its ``msg_type``, or bytes if it is
    ``raw``). Uses ``Subscription.handle.take_message`` inside the handle's ``with`` (which
    keeps it from being destroyed meanwhile), as rclpy's executors take messages. Public
    alternative: none that takes without an executor (:func:`rclpy.wait_for_message` takes
    from a subscription of its own).
    """
    handle = subscription.handle
    with handle:
        got = handle.take_message(subscription.msg_type, subscription.raw)
    return None if got is None else got[0]
