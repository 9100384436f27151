# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""Command-line plumbing shared by the executables: the ``--ros-args`` part, checked once."""

import os
import re
import sys

import rclpy
from rclpy.impl.implementation_singleton import rclpy_implementation as _rclpy


def non_ros_args(argv, program):
    """
    Return ``argv`` without its ROS arguments (``rclpy.utilities.remove_ros_args``).

    Malformed ROS arguments (a params file that cannot be opened or parsed, a ``-p`` rule that
    does not parse) stop the program here, before anything starts: one line on stderr naming
    the argument and what is wrong, then exit 2, as for invalid parameters.
    """
    try:
        return rclpy.utilities.remove_ros_args(list(argv))
    except _rclpy.RCLInvalidROSArgsError as e:
        # rcl appends the C source positions (", at /project/src/...c:NNN"): not for users
        why = re.sub(r', at [^,]*:\d+', '', str(e)).strip()
        print(f'{program}: invalid ROS arguments: {why}', file=sys.stderr)
        raise SystemExit(2) from None


def exit_now(code):
    """
    End the process with ``code`` at once, stdout and stderr flushed first.

    For an executable's ``main()`` run as the program, once everything it owns is closed (the
    recording finished, the node destroyed, rclpy shut down): it skips the interpreter's
    teardown, of which ~0.1 s are rclpy's and Fast DDS's static destructors after
    ``rclpy.shutdown()`` (measured on a minimal rclpy script: 0.33 s whole, 0.21 s ending
    here), which every run paid at its end. Nothing is lost: no atexit handler of ours or of
    rclpy remains, and the ROS log files are flushed by then (checked).
    """
    for stream in (sys.stdout, sys.stderr):
        try:
            stream.flush()
        except (OSError, ValueError):
            pass
    os._exit(code)


def parameter_rules(argv):
    """Return ``(node, name, value text)`` of each ``-p``/``--param`` rule in ``--ros-args``."""
    rules, in_ros = [], False
    it = iter(argv)
    for a in it:
        if a == '--ros-args':
            in_ros = True
        elif a == '--':
            in_ros = False
        elif in_ros and a in ('-p', '--param'):
            target, _, value = next(it, '').partition(':=')
            node, _, name = target.rpartition(':')
            rules.append((node, name, value))
    return rules


def dropped_string_rules(argv, node):
    """
    Return ``(name, text, value in force)`` of each ``-p`` string rcl dropped for ``node``.

    rcl merges ``-p`` rules with the params files, and a rule whose value is a string (``-p
    stop_after:=abc``) for a parameter the params file gives a number loses, silently: the
    file's value stays in force. Such a rule is a typing error of the user's, found here.
    """
    import yaml
    names = ('', node.get_name(), node.get_fully_qualified_name().lstrip('/'))
    out = []
    for target, name, text in parameter_rules(argv):
        if target not in names:
            continue
        given = node._parameter_overrides.get(name)
        try:
            parsed = yaml.safe_load(text)
        except yaml.YAMLError:
            continue  # rcl refused the rule itself (non_ros_args)
        if given is not None and isinstance(parsed, str) and not isinstance(given.value, str):
            out.append((name, text, given.value))
    return out
