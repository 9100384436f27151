# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""Command-line plumbing shared by the executables: the ``--ros-args`` part, checked once."""

import contextlib
import datetime
import os
import pathlib
import re
import shutil
import sys
import tempfile

from attitude_sim import config as cfg
from attitude_sim.node import rclpy_private
from rcl_interfaces.srv import ListParameters
import rclpy


def non_ros_args(argv, program):
    """
    Return ``argv`` without its ROS arguments (``rclpy.utilities.remove_ros_args``).

    Malformed ROS arguments (a params file that cannot be opened or parsed, a ``-p`` rule that
    does not parse) stop the program here, before anything starts: one line on stderr naming
    the argument and what is wrong, then exit 2, as for invalid parameters.
    """
    try:
        return rclpy.utilities.remove_ros_args(list(argv))
    except rclpy_private.RCLInvalidROSArgsError as e:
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
    overrides = rclpy_private.parameter_overrides(node)
    out = []
    for target, name, text in parameter_rules(argv):
        if target not in names:
            continue
        given = overrides.get(name)
        try:
            parsed = yaml.safe_load(text)
        except yaml.YAMLError:
            continue  # rcl refused the rule itself (non_ros_args)
        except ValueError:
            parsed = text  # a date PyYAML cannot build (month 13): to rcl, a string
        if isinstance(parsed, datetime.date):
            parsed = text  # rcl has no date type: a timestamp is a string to it
        if given is not None and isinstance(parsed, str) and not isinstance(given.value, str):
            out.append((name, text, given.value))
    return out


def refuse_undeclared(node):
    """
    Refuse a parameter given to ``node`` (``-p``, params file, override) that it never declared.

    Call once the node has declared its parameters: :func:`attitude_sim.config.check_known`
    (which raises :class:`attitude_sim.config.ConfigError`) on every override rclpy holds for
    the node and every name the node declared, rclpy's own (``use_sim_time``) included.
    """
    declared = node.list_parameters([], ListParameters.Request.DEPTH_RECURSIVE).names
    cfg.check_known(rclpy_private.parameter_overrides(node), declared)


_RCL_BOOLS = {'y', 'Y', 'yes', 'Yes', 'YES', 'true', 'True', 'TRUE', 'on', 'On', 'ON',
              'n', 'N', 'no', 'No', 'NO', 'false', 'False', 'FALSE', 'off', 'Off', 'OFF'}
_RCL_INT = re.compile(r'\s*([+-]?)(0[xX][0-9a-fA-F]+|[1-9][0-9]*|0[0-7]*)')


def _rcl_integer(node):
    """
    Return the integer rcl reads a YAML node as, or None (not a scalar rcl takes as an int).

    rcl types each plain (unquoted) scalar itself: a bool word, else what ``strtol`` reads in
    full with base 0 (``10``, ``-3``, ``0x1f``, ``010`` = 8), else a double, else a string.
    Integers beyond int64 (a double for rcl, rounded) are returned too: they are refused.
    """
    import yaml
    if not isinstance(node, yaml.ScalarNode) or node.style is not None \
            or node.value in _RCL_BOOLS:
        return None
    m = _RCL_INT.fullmatch(node.value)
    if m is None:
        return None
    digits = m.group(2)
    base = 16 if digits[:2] in ('0x', '0X') else 8 if digits[0] == '0' and len(digits) > 1 \
        else 10
    n = int(digits, base)
    return -n if m.group(1) == '-' else n


def _integer_edits(node, doubles, path=None):
    """
    Yield ``(name, scalar node, n)`` for each integer given for a parameter named in ``doubles``.

    ``node``: a params file's document (``path`` None: node names and namespaces down to
    ``ros__parameters``) or a parameter's value (``path``: its name, as a tuple of parts).
    """
    import yaml
    if isinstance(node, yaml.MappingNode):
        for key, value in node.value:
            if not isinstance(key, yaml.ScalarNode):
                continue
            if path is not None:
                yield from _integer_edits(value, doubles, path + (key.value,))
            else:
                yield from _integer_edits(value, doubles,
                                          () if key.value == 'ros__parameters' else None)
    elif path is not None and '.'.join(path) in doubles:
        for scalar in node.value if isinstance(node, yaml.SequenceNode) else [node]:
            n = _rcl_integer(scalar)
            if n is not None:
                yield '.'.join(path), scalar, n


def _as_doubles(text, doubles, path, check):
    """Return ``text`` (YAML) with each integer for a double written as its double, or None."""
    import yaml
    try:
        root = yaml.compose(text)
    except yaml.YAMLError:
        return None  # rcl says what is wrong with it
    edits = sorted(((s.start_mark.index, s.end_mark.index, check(name, n))
                    for name, s, n in _integer_edits(root, doubles, path)), reverse=True)
    for start, end, double in edits:
        text = text[:start] + repr(double) + text[end:]
    return text if edits else None


@contextlib.contextmanager
def integers_as_doubles(argv, doubles, check, program):
    """
    Yield ``argv`` with every integer given for a parameter in ``doubles`` written as a double.

    rcl types the ROS arguments' YAML by itself, before the node declares anything: an integer
    for a double parameter reaches rclpy as an integer, a sequence mixing integers and doubles
    (``inertia: [100, 0, 0.5, ...]``) is no array at all and rcl refuses the whole params file
    ("Sequence should be of same type"), and a ``-p`` double loses silently against an integer
    of a params file (rcl keeps both; rclpy takes the integer). So the integers of ``-p``
    values are rewritten in place, and a params file that holds some is given to rcl as a
    copy with them rewritten (in a temporary directory, removed when the context ends: rcl has
    read it by then). ``check(name, n)`` returns the double of ``n`` or raises ValueError
    (:func:`attitude_sim.config.as_double`): then one line on stderr and exit 2. Files that
    cannot be read or parsed are left to rcl, which reports them.
    """
    out, in_ros, tmp = [], False, None
    try:
        it = iter(argv)
        for a in it:
            out.append(a)
            if a == '--ros-args':
                in_ros = True
            elif a == '--':
                in_ros = False
            elif in_ros and a in ('-p', '--param', '--params-file'):
                arg = next(it, None)
                if arg is None:
                    break
                if a == '--params-file':
                    try:
                        text = pathlib.Path(arg).read_text()
                    except (OSError, UnicodeDecodeError):
                        text = None
                    new = _as_doubles(text, doubles, None, check) if text else None
                    if new is not None:
                        tmp = tmp or tempfile.mkdtemp(prefix='attitude_sim_params_')
                        copy = os.path.join(tmp, f'{len(out)}_{os.path.basename(arg)}')
                        pathlib.Path(copy).write_text(new)
                        arg = copy
                else:
                    target, sep, value = arg.partition(':=')
                    name = target.rpartition(':')[2]
                    new = _as_doubles(value, doubles, (name,), check) if sep else None
                    if new is not None:
                        arg = f'{target}:={new}'
                out.append(arg)
    except ValueError as e:
        print(f'{program}: {e}', file=sys.stderr)
        if tmp:
            shutil.rmtree(tmp, ignore_errors=True)
        raise SystemExit(2) from None
    try:
        yield out
    finally:
        if tmp:
            shutil.rmtree(tmp, ignore_errors=True)


def fsw_main(argv, prog, doc, parameters, make_node):
    """
    Run a flight-software node's console script: ``--help`` (no ROS), spin, exit code.

    ``parameters``: its (name, default, description) table, listed by ``--help``;
    ``make_node()``: the node, built after ``rclpy.init``; a ValueError (ConfigError among
    them) or a parameter type or value error while building it exits 2 with one line.
    """
    import textwrap

    from attitude_sim.node import fastdds
    from rclpy.exceptions import InvalidParameterTypeException, InvalidParameterValueException
    from rclpy.executors import ExternalShutdownException
    if any(a in ('-h', '--help') for a in non_ros_args(argv, prog)[1:]):
        print(f'usage: {prog} [-h] [--ros-args [-p NAME:=VALUE ...] [-r __ns:=/NAMESPACE]]\n\n'
              + doc.strip() + '\n\nparameters (set them with -p NAME:=VALUE; the types are '
              'those of the defaults):')
        for name, default, desc in parameters:
            print(f'  {name} (default {default!r})')
            print(textwrap.fill(desc, 95, initial_indent=' ' * 6, subsequent_indent=' ' * 6))
        return 0
    fastdds.use_lockstep_profile()
    rclpy.init(args=argv)
    try:
        node = make_node()
    except (ValueError, InvalidParameterTypeException, InvalidParameterValueException) as e:
        # one line naming the parameter, as the simulator node: no traceback
        print(f'{prog}: invalid parameters: {" ".join(str(e).split())}', file=sys.stderr)
        rclpy.try_shutdown()
        return 2
    try:
        rclpy.spin(node)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
    return 0
