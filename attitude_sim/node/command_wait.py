# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""The lockstep's wait on the command subscriptions alone, between the executor's full spins."""

from typing import Any, Callable, Iterable, Tuple

from attitude_sim.node import rclpy_private
from rclpy.context import Context
from rclpy.subscription import Subscription


class CommandWait:
    """
    A wait on a few subscriptions only, their callbacks run on arrival (the lockstep loop).

    ``subs`` are (subscription, callback) pairs; per wait, at most one message of each ready
    subscription is taken, in the order given (what is left is ready at the next wait). Built
    on rclpy's own wait set, as :func:`rclpy.wait_for_message` is
    (:mod:`attitude_sim.node.rclpy_private`); the executor still serves these subscriptions
    in its full spins.
    """

    def __init__(self, context: Context,
                 subs: Iterable[Tuple[Subscription, Callable[[Any], None]]]):
        self._subs = tuple(subs)
        self._subscriptions = tuple(sub for sub, _ in self._subs)
        self._wait_set = rclpy_private.subscription_wait_set(context, len(self._subs))

    def wait(self, timeout: float) -> int:
        """Wait up to ``timeout`` s for a message; run the callbacks; return how many ran."""
        ready = rclpy_private.wait_for_subscriptions(self._wait_set, self._subscriptions,
                                                     timeout)
        ran = 0
        if ready:
            for sub, callback in self._subs:
                if sub in ready:
                    got = rclpy_private.take_message(sub)
                    if got is not None:
                        callback(got)
                        ran += 1
        return ran
