# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
Scalar functions the kinematic laws use, for a Python float or a symbol of the code generator.

On floats (and ints, numpy scalars) each is the :mod:`math` function or the plain Python
expression it names. On a symbol (:class:`attitude_sim.dynamics.codegen.Sym`, recognised by
its ``symbolic_call`` hook, so that this module imports nothing of ``dynamics``) the operation
is recorded instead, so that :mod:`attitude_sim.node.fastpath` can generate the node's state
packer from the laws of :mod:`quaternion`, :mod:`euler` and :mod:`attitude_sim.orbit.circular`
themselves: a square root, an inverse sine, ``max(lo, min(hi, x))``, a sign choice
(:func:`negate_if`) and a check that raises the law's own error (:func:`require`).
"""

import math

FUNCTIONS = {'sqrt': math.sqrt, 'sin': math.sin, 'cos': math.cos, 'asin': math.asin,
             'acos': math.acos, 'atan2': math.atan2, 'max': max, 'min': min}
"""The functions recorded on symbols, by the names the generated code calls them."""


def _hook(args, name):
    """Return the named hook of the first symbolic argument, or None when all are numbers."""
    for a in args:
        if a.__class__ is not float:
            h = getattr(a, name, None)
            if h is not None:
                return h
    return None


def _call(name, *args):
    h = _hook(args, 'symbolic_call')
    return FUNCTIONS[name](*args) if h is None else h(name, *args)


def sqrt(x):
    """Square root."""
    if x.__class__ is float:
        return math.sqrt(x)
    return _call('sqrt', x)


def sin(x):
    """Sine (rad)."""
    if x.__class__ is float:
        return math.sin(x)
    return _call('sin', x)


def cos(x):
    """Cosine (rad)."""
    if x.__class__ is float:
        return math.cos(x)
    return _call('cos', x)


def asin(x):
    """Inverse sine (rad, in [-pi/2, pi/2])."""
    if x.__class__ is float:
        return math.asin(x)
    return _call('asin', x)


def acos(x):
    """Inverse cosine (rad, in [0, pi])."""
    if x.__class__ is float:
        return math.acos(x)
    return _call('acos', x)


def atan2(y, x):
    """Four-quadrant inverse tangent of y / x (rad)."""
    if y.__class__ is float and x.__class__ is float:
        return math.atan2(y, x)
    return _call('atan2', y, x)


def clamp(x, lo, hi):
    """``max(lo, min(hi, x))``: x limited to [lo, hi] (a NaN x gives ``hi``, as min does)."""
    if x.__class__ is float:
        return max(lo, min(hi, x))
    h = _hook((x,), 'symbolic_call')
    if h is None:
        return max(lo, min(hi, x))
    return h('max', lo, h('min', hi, x))


def negate_if(condition, values):
    """Return the tuple ``values`` negated where ``condition`` holds, else ``values``."""
    if condition.__class__ is bool:
        if not condition:
            return values
        if len(values) == 4:  # a quaternion (canonical): the common case written out
            return (-values[0], -values[1], -values[2], -values[3])
        return tuple([-v for v in values])
    h = _hook((condition,), 'symbolic_select')
    if h is None:
        return tuple([-v for v in values]) if condition else values
    return tuple([h(condition, -v, v) for v in values])


def require(condition, error, *args):
    """
    Raise ``error(*args)`` (an exception the law builds) unless ``condition`` holds.

    On a symbolic condition the check is recorded: the generated code raises the same error
    with the run-time values at the same point of the computation.
    """
    if condition.__class__ is bool:
        if not condition:
            raise error(*args)
        return
    h = _hook((condition,), 'symbolic_require')
    if h is not None:
        h(condition, error, args)
    elif not condition:
        raise error(*args)
