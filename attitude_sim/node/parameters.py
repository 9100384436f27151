# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
The node's ROS parameters: those of :data:`attitude_sim.config.PARAMETERS`, and their changes.

:func:`declare_parameters` declares each with its descriptor (type, description, range,
read-only) at start-up; :func:`as_declared_types` and :func:`refusal` are what the node's
pre-set and on-set parameter callbacks do with a run-time change.
"""

import math
from typing import Any, Callable, Dict, List, Optional

from attitude_sim import config as cfg
from attitude_sim.node import rclpy_private
from rcl_interfaces.msg import FloatingPointRange, ParameterDescriptor, ParameterType
from rclpy.exceptions import (InvalidParameterTypeException, InvalidParameterValueException,
                              ParameterUninitializedException)
from rclpy.node import Node
from rclpy.parameter import Parameter

_TYPES = {
    'double': (ParameterType.PARAMETER_DOUBLE, None),
    'bool': (ParameterType.PARAMETER_BOOL, None),
    'int': (ParameterType.PARAMETER_INTEGER, None),
    'string': (ParameterType.PARAMETER_STRING, None),
    'double[]': (ParameterType.PARAMETER_DOUBLE_ARRAY, Parameter.Type.DOUBLE_ARRAY),
    'string[]': (ParameterType.PARAMETER_STRING_ARRAY, Parameter.Type.STRING_ARRAY),
}


def declare_parameters(node: Node) -> Dict[str, Any]:
    """
    Declare every parameter of :data:`attitude_sim.config.PARAMETERS`; return name->value.

    An integer override of a double (array) parameter is declared as its exact double
    (:func:`attitude_sim.config.declared_value`), so the parameter keeps its declared type.
    Type and range errors of overrides become :class:`attitude_sim.config.ConfigError`.
    """
    values = {}
    overrides = rclpy_private.parameter_overrides(node)
    for p in cfg.PARAMETERS:
        ptype, uninit = _TYPES[p.type]
        d = ParameterDescriptor(name=p.name, type=ptype, description=p.description,
                                read_only=p.read_only)
        if p.low is not None:
            d.floating_point_range = [FloatingPointRange(from_value=p.low, to_value=p.high)]
        default = p.default
        if uninit is not None and not default:
            default = uninit
        elif default is None:
            default = Parameter.Type.DOUBLE_ARRAY
        given = overrides.get(p.name)
        ignore_override = given is not None and _has_int(p, given.value)
        if ignore_override:
            default = cfg.declared_value(p.name, plain(given.value))
        try:
            par = node.declare_parameter(p.name, default, d, ignore_override=ignore_override)
            values[p.name] = par.value
        except InvalidParameterTypeException as e:
            raise cfg.ConfigError(p.name, f'must be of type {p.type} ({e.args[0]})') from None
        except InvalidParameterValueException:
            raise cfg.ConfigError(p.name, f'must be in [{p.low:g}, {p.high:g}]') from None
        except ParameterUninitializedException:
            values[p.name] = None
        if values[p.name] is None and uninit is not None and p.default is not None:
            values[p.name] = []
    return {k: (list(v) if isinstance(v, (list, tuple)) or hasattr(v, 'tolist') else v)
            for k, v in values.items()}


def plain(value: Any) -> Any:
    """Return a parameter value as Python scalars and lists (rclpy gives array.array)."""
    if isinstance(value, (list, tuple)) or hasattr(value, 'tolist'):
        return list(value)
    return value


def _has_int(spec, value):
    """Tell whether a value for a double (array) parameter holds an integer (bools aside)."""
    if spec.type not in ('double', 'double[]'):
        return False
    items = plain(value) if spec.type == 'double[]' else [value]
    return isinstance(items, list) and any(
        isinstance(x, int) and not isinstance(x, bool) for x in items)


class _Refused(Parameter):
    """A run-time change refused before rclpy's type check: the value in force, and why."""

    def __init__(self, current, reason):
        super().__init__(current.name, current.type_, current.value)
        self.reason = reason


def as_declared_types(params: List[Parameter],
                      current: Callable[[str], Parameter]) -> List[Parameter]:
    """
    Give each run-time change of a writable parameter its declared type, before rclpy's check.

    An integer for a double (``ros2 param set /attitude_sim rate_factor 2``) becomes its
    exact double, so that the parameter stays a double. A value that has no such form (a
    string, an integer beyond 2**53) is replaced by the value in force (``current(name)``),
    marked as refused, for :func:`refusal` to refuse with the rule: rclpy's own type check
    would refuse it without naming the parameter.
    """
    out = []
    for p in params:
        spec = cfg.SPECS.get(p.name)
        if spec is None or spec.read_only or p.type_ == Parameter.Type.NOT_SET:
            out.append(p)   # rclpy's own, undeclared, read-only or an undeclare: as given
            continue
        try:
            value = cfg.declared_value(p.name, plain(p.value))
        except cfg.ConfigError as e:
            out.append(_Refused(current(p.name), str(e)))
            continue
        out.append(Parameter(p.name, Parameter.Type(_TYPES[spec.type][0]), value))
    return out


def refusal(params: List[Parameter]) -> Optional[str]:
    """
    Return why run-time changes (after :func:`as_declared_types`) are refused, or None.

    The first change marked refused by :func:`as_declared_types`, else a ``rate_factor`` that
    is not a finite double >= 0. Whether ``initial.*`` changes make a configuration is the
    caller's check (:func:`attitude_sim.config.build_config`).
    """
    for p in params:
        if isinstance(p, _Refused):
            return p.reason
    for p in params:
        if p.name == 'rate_factor':
            if not (isinstance(p.value, float) and math.isfinite(p.value) and p.value >= 0):
                return 'rate_factor must be a double >= 0'
    return None
