# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
Code generated from the equations: the fused RK4 step of a Gyrostat and the batch's rhs.

The equations are not written here: :func:`attitude_sim.dynamics.equations.gyrostat` (the one
definition, also evaluated on floats by ``Gyrostat.rhs``) is run once on :class:`Sym`
symbols, which record every operation. The recorded expressions are written out as Python
source with the model's constants (its public
:class:`~attitude_sim.dynamics.equations.GyrostatParameters`) as literals, products with a
constant 0 and additions of a constant 0 dropped, a constant 1 or -1 factor dropped, negated
constants folded, and a subexpression used twice (also across the RK4 stages) computed once.
The four RK4 stages are unrolled on local variables (same stages, weights and renormalisation
as :func:`attitude_sim.dynamics.integrators.rk4_step`). The vectorised batch
(:mod:`attitude_sim.dynamics.batch`) gets its numpy right-hand sides from the same tracing
(:func:`make_batch_rigid_rhs`, :func:`make_batch_fuel_slug_rhs`).

Every rewrite is exact in IEEE arithmetic (``a + (-b) = a - b``, ``(-a) b = -(a b)``,
``a + b = b + a``, ``1 a = a``) except dropping ``0 * x`` and ``+ 0`` terms, which differ only
for an infinite or NaN x or in the sign of a zero: on finite states the generated step equals
``integrators.rk4_step(model.rhs, ...)`` bit for bit (``test/dynamics/test_core_physics.py``, seven
models), and every scenario's states equal those of the step generated before the equations
were written once in :mod:`equations` (``test/engine/test_state_regression.py``). Like
``sympy.lambdify`` with common-subexpression elimination, for one fixed model.

:func:`exact_trace` is the third use: only the rewrites exact for every double (signed zeros
included), and the checks, sign choices and clamps of the kinematic laws recorded through
:mod:`attitude_sim.kinematics.scalar`. The node's state packer
(:mod:`attitude_sim.node.fastpath`) is generated that way from
:func:`attitude_sim.engine.published` and gives the Sample's values bit for bit.
"""

import contextlib
import functools
import math
import re
import threading

from attitude_sim.dynamics import dispatch, equations
import numpy as np


class Sym:
    """
    A symbolic float: an operation on other symbols, a named variable or a constant.

    ``op`` is 'var', 'const', 'neg', 'call' (``value`` names the function), 'if' (a choice,
    see :meth:`symbolic_select`) or one of '+', '-', '*', '/', '<', '>', '&'. Arithmetic and
    comparisons with Python floats and other symbols return symbols; nothing is evaluated.
    The ``symbolic_*`` hooks are what :mod:`attitude_sim.kinematics.scalar` calls.
    """

    __slots__ = ('op', 'args', 'value')

    def __init__(self, op, args=(), value=None):
        self.op = op
        self.args = args
        self.value = value

    @staticmethod
    def var(name):
        """Return a variable of the generated code."""
        return _make('var', value=name)

    @staticmethod
    def const(x):
        """Return a constant (written as its repr, exact)."""
        return _make('const', value=float(x))

    def call(self, name):
        """``name(self)``: cos, sin, tanh or sign (a function of the generated code)."""
        return _make('call', (self,), name)

    @staticmethod
    def symbolic_call(name, *args):
        """``name(*args)``, a function of the generated code (sqrt, asin, atan2, max, ...)."""
        return _make('call', tuple(_sym(a) for a in args), name)

    @staticmethod
    def symbolic_select(condition, a, b):
        """Return ``a if condition else b`` (a shared a or b is computed before, in any case)."""
        return _make('if', (condition, _sym(a), _sym(b)))

    @staticmethod
    def symbolic_require(condition, error, args):
        """
        Record a check of an exact trace: the code raises ``error(*args)`` unless condition.

        ``args``: symbols, numbers, or tuples or lists of them. The checks are written in the order
        recorded, each before anything computed after it (:func:`exact_trace`).
        """
        if _EXACT['checks'] is None:
            raise TypeError('a checked law (scalar.require) outside codegen.exact_trace')
        _EXACT['checks'].append((condition, error, args))

    def _is(self, c):
        return self.op == 'const' and self.value == c

    def _is_zero(self, sign):
        """Tell a constant zero that may be dropped: any zero, or in an exact trace one of sign."""
        if not self._is(0.0):
            return False
        return not _EXACT['on'] or math.copysign(1.0, self.value) == sign

    def __lt__(self, other):
        return _make('<', (self, _sym(other)))

    def __gt__(self, other):
        return _make('>', (self, _sym(other)))

    def __and__(self, other):
        return _make('&', (self, _sym(other)))

    def __rand__(self, other):
        return _make('&', (_sym(other), self))

    def __neg__(self):
        if self.op == 'neg':
            return self.args[0]
        if self.op == 'const':
            return Sym.const(-self.value)
        return _make('neg', (self,))

    def __add__(self, other):
        b = _sym(other)
        if b._is_zero(-1.0):
            return self
        if self._is_zero(-1.0):
            return b
        if self.op == 'const' and b.op == 'const':
            return Sym.const(self.value + b.value)
        if _negated(b):
            return _make('-', (self, b.args[0]))
        if _negated(self):
            return _make('-', (b, self.args[0]))
        return _make('+', (self, b))

    def __radd__(self, other):
        if _EXACT['on'] and other.__class__ is int and other == 0:
            # sum() starts from int 0, and sums floats compensated from Python 3.12 on
            raise TypeError('sum() in a law traced exactly: write the additions out')
        return _sym(other) + self

    def __sub__(self, other):
        b = _sym(other)
        if b._is_zero(1.0):
            return self
        if self.op == 'const' and b.op == 'const':
            return Sym.const(self.value - b.value)
        if _negated(b):
            return self + b.args[0]
        return _make('-', (self, b))

    def __rsub__(self, other):
        return _sym(other) - self

    def __mul__(self, other):
        b = _sym(other)
        for x, y in ((self, b), (b, self)):
            if x._is(0.0) and not _EXACT['on']:
                return Sym.const(0.0)
            if x._is(1.0):
                return y
            if x._is(-1.0):
                return -y
        if self.op == 'const' and b.op == 'const':
            return Sym.const(self.value * b.value)
        if _negated(self):
            return -(self.args[0] * b)
        if _negated(b):
            return -(self * b.args[0])
        return _make('*', (self, b))

    def __rmul__(self, other):
        return _sym(other) * self

    def __truediv__(self, other):
        b = _sym(other)
        if b._is(1.0):
            return self
        if self.op == 'const' and b.op == 'const':
            return Sym.const(self.value / b.value)
        return _make('/', (self, b))

    def __rtruediv__(self, other):
        return _sym(other) / self

    def __bool__(self):
        raise TypeError('a symbol has no truth value (a branch on a state in the equations)')


_INTERN = {}
"""Symbols by (op, arguments, value): the same operation on the same operands is one object,
so a subexpression shared between RK4 stages (e.g. the nadir vector at t + dt/2 in stages 2
and 3, or terms of the held inputs) is computed once. Used by one generator at a time (_LOCK)
and emptied after it."""
_LOCK = threading.Lock()
_EXACT = {'on': False, 'checks': None}
"""During :func:`exact_trace`: ``on`` (only the rewrites exact for every IEEE double, signed
zeros included) and the list of recorded checks (:meth:`Sym.symbolic_require`)."""


def _make(op, args=(), value=None):
    key = (op, tuple(id(a) for a in args), repr(value))
    s = _INTERN.get(key)
    if s is None:
        s = _INTERN[key] = Sym(op, args, value)
    return s


def _sym(x):
    if isinstance(x, Sym):
        return x
    if isinstance(x, (int, float)) and not isinstance(x, bool):
        return Sym.const(x)
    raise TypeError(f'cannot mix {type(x).__name__} with a symbol')


def _negated(s):
    """Tell ``-x`` of a non-constant x."""
    return s.op == 'neg'


_UFUNCS = {'+': 'add', '-': 'subtract', '*': 'multiply', '/': 'divide'}


class Emitter:
    """Writes expressions as assignments; a subexpression used more than once gets a name."""

    def __init__(self, prefix):
        self.prefix = prefix
        self.lines = []
        self._names = {}
        self._uses = {}

    def _count(self, roots):
        stack = list(roots)
        while stack:
            s = stack.pop()
            k = id(s)
            n = self._uses.get(k, 0)
            self._uses[k] = n + 1
            if n == 0 and s.op not in ('var', 'const'):
                stack.extend(s.args)

    def count(self, exprs):
        """Count the uses of every subexpression of ``exprs`` (before :meth:`emit`)."""
        self._count([_sym(e) for e in exprs])

    def emit(self, targets_exprs, into=False):
        """
        Append ``target = expr`` for each pair, a counted shared subexpression named first.

        ``into``: numpy targets (``out[i]``) get the last operation written into them
        (``multiply(a, b, out=out[i])``, the same ufunc, no temporary array).
        """
        for target, e in targets_exprs:
            e = _sym(e)
            if into and e.op in _UFUNCS:
                a, b = (self._src(x, top=True) for x in e.args)
                self.lines.append(f'{_UFUNCS[e.op]}({a}, {b}, out={target})')
            else:
                self.lines.append(f'{target} = {self._src(e, top=True)}')

    def value(self, e):
        """Source of ``e`` as an argument: a name or an inline expression (lines as needed)."""
        return self._src(_sym(e), top=True)

    def check(self, condition, error_name, args):
        """
        Append ``if not (condition): raise error_name(args)`` (a recorded check).

        ``args`` as recorded: symbols, numbers, or tuples or lists of them (written as such).
        """
        def arg(a):
            if isinstance(a, tuple):
                return '(' + ''.join(arg(x) + ', ' for x in a).rstrip(' ') + ')'
            if isinstance(a, list):
                return '[' + ', '.join(arg(x) for x in a) + ']'
            return self._src(_sym(a), top=True)
        # rendered before the if: a subexpression named on the way is a line of its own
        text = ', '.join(arg(a) for a in args)
        cond = self._src(_sym(condition), top=True)
        self.lines.append(f'if not ({cond}):')
        self.lines.append(f'    raise {error_name}({text})')

    def assign(self, targets_exprs, into=False):
        """:meth:`count` and :meth:`emit` the pairs."""
        self.count([e for _, e in targets_exprs])
        self.emit(targets_exprs, into)

    def _src(self, s, top=False):
        op = s.op
        if op == 'var':
            return s.value
        if op == 'const':
            return repr(s.value) if s.value >= 0.0 or top else f'({s.value!r})'
        k = id(s)
        if k in self._names:
            return self._names[k]
        if op == 'neg':
            text = f'-{self._src(s.args[0])}'
        elif op == 'call':
            text = f'{s.value}({", ".join(self._src(a, top=True) for a in s.args)})'
        elif op == 'if':
            c, a, b = (self._src(x) for x in s.args)
            text = f'{a} if {c} else {b}'
        else:
            text = f'{self._src(s.args[0])} {op} {self._src(s.args[1])}'
        if self._uses.get(k, 0) > 1:
            name = f'{self.prefix}{len(self._names)}'
            self.lines.append(f'{name} = {text}')
            self._names[k] = name
            return name
        return text if top else f'({text})'


@contextlib.contextmanager
def exact_trace():
    """
    Trace laws with only the rewrites exact on every double: ``with ... as checks:``.

    Holds the generators' lock and an empty symbol table, like the generators of this module,
    and differs from them in two ways. Only rewrites that are exact for every IEEE double,
    the sign of a zero and infinities included (NaN: the sign and payload may differ), are
    made: ``1 x = x``, ``-1 x = -x``, ``x + (-0.0) = x``,
    ``x - 0.0 = x``, ``a + (-b) = a - b``, ``(-a) b = -(a b)``, constants folded; a product
    with 0 and a sum with +0.0 stay (``-0.0 + 0.0`` is ``+0.0``). And the checks the laws
    make (:func:`attitude_sim.kinematics.scalar.require`) are collected in ``checks``, in
    order, as ``(condition, error, args)``; :meth:`Emitter.check` writes one. With them, code
    generated from the traced laws gives their results bit for bit (and their errors), as
    the node's state packer must (:mod:`attitude_sim.node.fastpath`). A ``sum()`` of
    symbols is refused: Python 3.12 sums floats with compensation, symbols plainly.
    """
    with _LOCK:
        _INTERN.clear()
        _EXACT['on'] = True
        _EXACT['checks'] = []
        try:
            yield _EXACT['checks']
        finally:
            _EXACT['on'] = False
            _EXACT['checks'] = None
            _INTERN.clear()


def _rhs_pairs(params, s, k, tname, tau=None, targets=None):
    """
    Pairs (target, expression) of the derivatives k* of the stage state s* at time tname.

    ``tau``: the body torque (default the variables tau0..tau2); ``targets``: the names the
    derivatives are assigned to (default k + state name).
    """
    nw = params.n_wheels
    q = tuple(Sym.var(f'{s}q{i}') for i in range(4))
    w = tuple(Sym.var(f'{s}w{i}') for i in range(3))
    h = [Sym.var(f'{s}h{j}') for j in range(nw)]
    u = [Sym.var(f'u{j}') for j in range(nw)]
    if tau is None:
        tau = tuple(Sym.var(f'tau{i}') for i in range(3))
    dq, dw, dh, dphi = equations.gyrostat(params, Sym.var(tname), q, w, h, u, tau)
    return list(zip(targets or _names(nw, k), [*dq, *dw, *dh, *dphi]))


def _free_temporaries(lines, prefix):
    """Insert ``del`` of each temporary after its last use (numpy: big arrays leave the cache)."""
    pat = re.compile(rf'\b{re.escape(prefix)}\d+\b')
    last = {}
    for i, ln in enumerate(lines):
        for name in pat.findall(ln):
            last[name] = i
    out = []
    for i, ln in enumerate(lines):
        out.append(ln)
        dead = sorted(n for n, j in last.items() if j == i and not ln.startswith(f'{n} ='))
        if dead:
            out.append(f'del {", ".join(dead)}')
    return out


def _traced(fn):
    """Run a generator with the symbol table to itself (a lock) and empty before and after."""
    @functools.wraps(fn)
    def wrapper(*args, **kwargs):
        with _LOCK:
            _INTERN.clear()
            try:
                return fn(*args, **kwargs)
            finally:
                _INTERN.clear()
    return wrapper


def _compile(src, name, namespace):
    code = '\n'.join(src)
    exec(compile(code, f'<{name}>', 'exec'), namespace)  # noqa: S102
    fn = namespace[src[0].split()[1].split('(')[0]]
    fn.source = code
    return fn


@_traced
def make_batch_rigid_rhs(gravity_gradient, orbit):
    """
    Return ``rhs(t, y, J, J_inv) -> out`` for M torque-free rigid bodies (numpy rows).

    Generated from :func:`attitude_sim.dynamics.equations.gyrostat` without wheels and with
    the diagonal inertia ``J`` (shape (3, M), kg m^2) and its inverse as run-time arrays:
    the off-diagonal zeros are dropped as in the scalar step. ``y`` and ``out`` have shape
    (7, M) in the order of :class:`attitude_sim.dynamics.state.StateLayout`.
    """
    j = [Sym.var(f'J{i}') for i in range(3)]
    k = [Sym.var(f'K{i}') for i in range(3)]
    zero = 0.0
    rows = ((j[0], zero, zero), (zero, j[1], zero), (zero, zero, j[2]))
    inv = ((k[0], zero, zero), (zero, k[1], zero), (zero, zero, k[2]))
    params = equations.GyrostatParameters(
        J_B=rows, J_rate=rows, J_rate_inv=inv, axes=(), inv_js=(), friction=(),
        orbit=orbit, gravity_gradient=gravity_gradient)
    body = [f'{", ".join(_names(0, "y"))}, = y', 'J0, J1, J2 = J', 'K0, K1, K2 = J_inv',
            'out = empty_like(y)']
    em = Emitter('_d')
    em.assign(_rhs_pairs(params, 'y', 'd', 't', tau=(0.0, 0.0, 0.0),
                         targets=[f'out[{i}]' for i in range(7)]), into=True)
    body += _free_temporaries(em.lines, '_d')
    body.append('return out')
    src = ['def rhs(t, y, J, J_inv):'] + ['    ' + ln for ln in body]
    namespace = {'cos': math.cos, 'sin': math.sin, 'tanh': np.tanh, 'sign': np.sign,
                 'empty_like': np.empty_like, **{f: getattr(np, f) for f in _UFUNCS.values()}}
    return _compile(src, 'batch rigid rhs', namespace)


@_traced
def make_batch_fuel_slug_rhs(model):
    """
    Return ``rhs(t, y) -> out`` for M copies of a :class:`models.FuelSlug` (numpy rows).

    Generated from :func:`attitude_sim.dynamics.equations.fuel_slug` with the model's constants
    as literals; ``y`` and ``out`` have shape (10, M), torque-free.
    """
    q = tuple(Sym.var(f'yq{i}') for i in range(4))
    w = tuple(Sym.var(f'yw{i}') for i in range(3))
    sg = tuple(Sym.var(f'ys{i}') for i in range(3))
    dq, dw, ds = equations.fuel_slug(model.J_B, model.J_rate_inv, model.J, model.mu, q, w, sg,
                                     (0.0, 0.0, 0.0))
    em = Emitter('_d')
    em.assign([(f'out[{i}]', e) for i, e in enumerate([*dq, *dw, *ds])], into=True)
    body = ['yq0, yq1, yq2, yq3, yw0, yw1, yw2, ys0, ys1, ys2 = y', 'out = empty_like(y)']
    body += _free_temporaries(em.lines, '_d') + ['return out']
    src = ['def rhs(t, y):'] + ['    ' + ln for ln in body]
    return _compile(src, 'batch fuel slug rhs', {'empty_like': np.empty_like,
                                                 **{f: getattr(np, f) for f in _UFUNCS.values()}})


def _names(nw, prefix):
    return ([f'{prefix}q{i}' for i in range(4)] + [f'{prefix}w{i}' for i in range(3)]
            + [f'{prefix}h{j}' for j in range(nw)] + [f'{prefix}p{j}' for j in range(nw)])


@_traced
def make_rk4_step(model):
    """
    Return ``step(t, y, dt, u, tau_B) -> list``: one RK4 step of the gyrostat, inputs held.

    Same contract as ``integrators.rk4_step(model.rhs, t, y, dt, (u, tau_B))``, quaternion
    renormalised; ``u`` has one torque per wheel (N m), ``tau_B`` three (N m). Generated from
    ``model.parameters`` (:class:`~attitude_sim.dynamics.equations.GyrostatParameters`) and the
    state order of ``model.layout``; the source is ``step.source``.
    """
    params = model.parameters
    nw = params.n_wheels
    lay = model.layout
    assert (lay.q_NB, lay.omega_BN_B, lay.h_W.stop, lay.size) == (
        slice(0, 4), slice(4, 7), 7 + nw, 7 + 2 * nw), 'state order of _names'
    y = _names(nw, 'y')
    src = ['def step(t, y, dt, u, tau_B):']
    body = [f'{", ".join(y)}, = y']
    if nw:
        body.append(f'{", ".join(f"u{j}" for j in range(nw))}, = u')
    body.append('tau0, tau1, tau2 = tau_B')
    body.append('h2 = 0.5 * dt')
    body.append('t2 = t + h2')
    body.append('t4 = t + dt')
    stages = (('y', 'a', 't'), ('b', 'c_', 't2'), ('d', 'e', 't2'), ('f', 'g', 't4'))
    # all four stages traced into one table, so that what they share is computed once
    pairs = [_rhs_pairs(params, s, k, tname) for s, k, tname in stages]
    em = Emitter('_')
    em.count([e for p in pairs for _, e in p])
    for idx, (s, k, tname) in enumerate(stages):
        if idx > 0:
            prev_k = stages[idx - 1][1]
            hh = 'dt' if idx == 3 else 'h2'
            for yn, pk, sn in zip(y, _names(nw, prev_k), _names(nw, s)):
                body.append(f'{sn} = {yn} + {hh} * {pk}')
        em.lines = []
        em.emit(pairs[idx])
        body.extend(em.lines)
    body.append('h6 = dt / 6.0')
    out = []
    for yn, a, b, d, g in zip(y, _names(nw, 'a'), _names(nw, 'c_'), _names(nw, 'e'),
                              _names(nw, 'g')):
        out.append(f'{yn} + h6 * ({a} + 2.0 * ({b} + {d}) + {g})')
    body.append('r = [' + ', '.join(out) + ']')
    body.append('nq = sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2] + r[3] * r[3])')
    body.append('if not (nq > 0.0 and nq < 1e300):')
    body.append('    raise IntegrationError(f"state is no longer finite: {r[:7]}")')
    body.append('inv = 1.0 / nq')
    body.append('r[0] *= inv')
    body.append('r[1] *= inv')
    body.append('r[2] *= inv')
    body.append('r[3] *= inv')
    body.append('return r')
    src += ['    ' + ln for ln in body]
    from attitude_sim.dynamics.integrators import IntegrationError
    namespace = {'cos': math.cos, 'sin': math.sin, 'sqrt': math.sqrt, 'tanh': math.tanh,
                 'sign': dispatch.sign, 'IntegrationError': IntegrationError}
    return _compile(src, f'rk4 step of {type(model).__name__}', namespace)
