# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
The functions the laws of :mod:`equations` and :mod:`torques` call, on any kind of number.

Each takes a Python float (:mod:`math`), a numpy array (numpy, elementwise) or a symbol of
:mod:`codegen` (its ``call`` method records the operation). Imports nothing of
:mod:`attitude_sim.dynamics`: the modules of the laws import it.
"""

import math

import numpy as np


def _math(name, x):
    """``name(x)`` for a float (math), a symbol (its own method) or an array (numpy)."""
    if isinstance(x, float):
        return getattr(math, name)(x)
    f = getattr(x, 'call', None)
    if f is not None:
        return f(name)
    return getattr(np, name)(x)


def cos(x):
    """Cosine of a float, array or symbol."""
    return _math('cos', x)


def sin(x):
    """Sine of a float, array or symbol."""
    return _math('sin', x)


def tanh(x):
    """Hyperbolic tangent of a float, array or symbol."""
    return _math('tanh', x)


def sign(x):
    """-1.0, 0.0 or 1.0 with the sign of x (float, array or symbol)."""
    if isinstance(x, float):
        return 1.0 if x > 0.0 else -1.0 if x < 0.0 else 0.0
    return _math('sign', x)
