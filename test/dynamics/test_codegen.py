# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""codegen.exact_trace: code generated from a traced law equals the law on floats, bit for bit."""

import itertools
import math
import struct

from attitude_sim.dynamics import codegen
from attitude_sim.dynamics.codegen import Sym
from attitude_sim.kinematics import euler
from attitude_sim.kinematics import quaternion as quat
from attitude_sim.kinematics import scalar
import pytest

FUNCTIONS = dict(scalar.FUNCTIONS, inf=math.inf)


def _generate(law, n_args):
    """Trace ``law(*args) -> tuple`` exactly; return the generated function."""
    names = [f'a{i}' for i in range(n_args)]
    with codegen.exact_trace() as checks:
        out = law(*[Sym.var(v) for v in names])
        em = codegen.Emitter('_')
        em.count([c[0] for c in checks] + list(out))
        ns = dict(FUNCTIONS)
        for k, (condition, error, args) in enumerate(checks):
            ns[f'_E{k}'] = error
            em.check(condition, f'_E{k}', args)
        results = [em.value(e) for e in out]
    src = [f'def f({", ".join(names)}):'] + ['    ' + ln for ln in em.lines]
    src.append(f'    return ({", ".join(results)},)')
    exec(compile('\n'.join(src), '<exact>', 'exec'), ns)  # noqa: S102
    return ns['f']


def _bits(values):
    return struct.pack(f'<{len(values)}d', *values)


SPECIAL = (0.0, -0.0, 1.5, -2.0, math.inf, -math.inf)


def _zeros_and_ones(a, b):
    """Return the rewrites an ordinary trace makes and an exact one must not (or may)."""
    return (a + 0.0, 0.0 + a, a - 0.0, a + -0.0, a - -0.0, 0.0 * a, a * -0.0, 1.0 * a,
            -1.0 * a, (-a) * b, a + (-b), (-a) + b, a - (-b), 0.0 - a, a / 1.0,
            0.0 + a * 0.0 + b * 0.0, (a * 0.0 - b) * 2.0)


def test_exact_trace_keeps_every_signed_zero_and_infinity():
    """
    On every pair of +-0, finite and infinite values: identical bits, no tolerance.

    (NaN excluded: its payload is not a published value.) An ordinary trace would turn
    ``a + 0.0`` into ``a``, which gives ``-0.0`` for ``a = -0.0`` instead of ``+0.0``.
    """
    f = _generate(_zeros_and_ones, 2)
    for a, b in itertools.product(SPECIAL, repeat=2):
        want = _zeros_and_ones(a, b)
        if any(math.isnan(x) for x in want):
            continue
        assert _bits(f(a, b)) == _bits(want), (a, b)


def test_exact_trace_of_the_branchy_laws():
    """Canonical (sign choice), the (1, 2, 3) angles (clamp, asin, atan2), tricky inputs."""
    def law(x, y, z, w):
        q = quat.canonical((x, y, z, w))
        return q + euler.roll_pitch_yaw(q)
    f = _generate(law, 4)
    tricky = [(0.0, 0.0, 0.0, 1.0), (0.0, -0.0, 0.0, -1.0), (-0.0, 0.0, -0.0, -1.0),
              (0.5, 0.5, 0.5, 0.5), (0.5, -0.5, 0.5, -0.5), (1e-160, 2.0, -3.0, 1e150),
              (0.1, 0.7071067811865476, -0.1, 0.7), (3.0, 4.0, 0.0, -0.0)]
    for q in tricky:
        assert _bits(f(*q)) == _bits(law(*q)), q


@pytest.mark.parametrize('q', [(0.0, 0.0, 0.0, 0.0), (math.nan, 0.0, 0.0, 1.0),
                               (0.0, math.inf, 0.0, 1.0)])
def test_exact_trace_raises_the_laws_own_error(q):
    """A failed check of normalize raises its ValueError with the same message."""
    f = _generate(lambda *c: quat.normalize(c), 4)
    with pytest.raises(ValueError) as want:
        quat.normalize(q)
    with pytest.raises(ValueError) as got:
        f(*q)
    assert str(got.value) == str(want.value)


def test_exact_trace_refuses_sum_and_branches():
    """sum() (compensated for floats from Python 3.12 on) and an ``if`` on a symbol are refused."""
    with codegen.exact_trace():
        a, b = Sym.var('a'), Sym.var('b')
        with pytest.raises(TypeError, match='sum'):
            sum((a, b))
        with pytest.raises(TypeError, match='truth value'):
            bool(a < b)


def test_require_outside_an_exact_trace_is_refused():
    """A checked law traced by the RK4 generator's ordinary trace would lose its check."""
    with pytest.raises(TypeError, match='exact_trace'):
        scalar.require(Sym.var('a') > 0.0, ValueError, 'x')
