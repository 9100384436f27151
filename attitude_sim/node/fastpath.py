# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
The node's per-sample hot path: from the engine state straight to the CDR bytes of every topic.

:meth:`attitude_sim.engine.Simulator.sample` builds a :class:`~attitude_sim.engine.Sample`
from :func:`attitude_sim.engine.published` (about 12 us, ``bench/per_sample.py``), and
:class:`~attitude_sim.cdr.fastcdr.StatePacker` then copies it into bytes (4.6 us). For a
gyrostat, :func:`make_state_packer` generates one function, for the model and orbit at hand,
that computes the published quantities and packs them directly (4.7 us in all), without the
intermediate tuples and dataclass.

No law is written here. :func:`~attitude_sim.engine.published` itself (canonical q_NB,
the orbit's q_NA(t), q_AB, the (1, 2, 3) angles, omega^{B/A}, the wheel speeds and H_N, through
:mod:`attitude_sim.kinematics.quaternion`, :mod:`~attitude_sim.kinematics.euler`,
:class:`~attitude_sim.orbit.circular.CircularOrbit` and
:mod:`attitude_sim.dynamics.equations`) is run once on the symbols of
:mod:`attitude_sim.dynamics.codegen` in an exact trace
(:func:`~attitude_sim.dynamics.codegen.exact_trace`: only rewrites exact for every double,
signed zeros included); the branches of the laws (the norm check of ``normalize``, the sign
choice of ``canonical``, the clamping before ``asin``) are recorded through
:mod:`attitude_sim.kinematics.scalar`, a failed check raising the law's own error. The
recorded operations are written out with the model's and orbit's constants as literals, a
subexpression used twice computed once, and the stamp is :func:`attitude_sim.contract.stamp_of`.
The bytes are therefore identical to ``StatePacker.pack(sim.sample())``;
``test/node/test_fastpath.py`` checks that bit for bit over driven, tumbling and noisy runs and
states with signed zeros, and the recordings of the book scenarios were compared before and
after (``bench/compare_recordings.py``). The quantities go onto the topics' fields through
:func:`attitude_sim.cdr.fastcdr.topic_values`, the one mapping, also ``StatePacker.pack``'s.

Other models (fuel slug, dual spinner) keep the Sample path.
"""

import math
import struct

from attitude_sim import engine
from attitude_sim.cdr import fastcdr
from attitude_sim.contract import stamp_of
from attitude_sim.dynamics import codegen
from attitude_sim.dynamics.codegen import Sym
from attitude_sim.kinematics import scalar


def _flat(args):
    for a in args:
        if isinstance(a, (tuple, list)):
            yield from _flat(a)
        else:
            yield a


def source(model, orbit, wheel_names, clock):
    """Return (source, namespace, topics) of ``pack_state(t, y, u_applied) -> tuple of bytes``."""
    n = model.n_wheels
    size = model.layout.size
    ys = [f'y{i}' for i in range(size)]
    us = [f'u{i}' for i in range(n)]
    with codegen.exact_trace() as checks:
        p = engine.published(model, orbit, Sym.var('t'), [Sym.var(v) for v in ys])
        values = fastcdr.topic_values(p.__getitem__, [Sym.var(v) for v in us],
                                      (Sym.var('sec'), Sym.var('nsec')))
        if clock:
            values['/clock'] = (Sym.var('sec'), Sym.var('nsec'))
        em = codegen.Emitter('_')
        em.count([e for c in checks for e in (c[0], *_flat(c[2]))]
                 + [e for v in values.values() for e in v])
        # the recorded functions by name, inf (normalize's bound) as the Emitter writes it
        ns = dict(scalar.FUNCTIONS, inf=math.inf, struct=struct, _stamp_of=stamp_of)
        for k, (condition, error, args) in enumerate(checks):
            ns[f'_E{k}'] = error
            em.check(condition, f'_E{k}', args)
        lay = fastcdr.layouts(wheel_names)
        exprs = []
        for k, (topic, args) in enumerate(values.items()):
            e, names = lay[topic].expression([em.value(a) for a in args], f'T{k}')
            ns.update(names)
            exprs.append(e)
    ind = '    '
    L = ['def pack_state(t, y, u):', f'{ind}{", ".join(ys)}, = y']
    if n:
        L.append(f'{ind}{", ".join(us)}, = u')
    L.append(f'{ind}sec, nsec = _stamp_of(t)')
    L += [ind + ln for ln in em.lines]
    L.append(f'{ind}return (')
    L += [f'{ind}    {e},' for e in exprs]
    L.append(f'{ind})')
    return '\n'.join(L) + '\n', ns, tuple(values)


def make_state_packer(sim, clock):
    """
    Return ``(topics, pack_state)`` for a Simulator whose samples are its state, else None.

    ``pack_state(sim.t, sim.y, sim.u_applied)`` returns the CDR bytes of ``topics`` (the state
    topics in :data:`attitude_sim.node.messages.STATE_TOPICS` order, then ``/clock`` if
    ``clock``), equal to ``StatePacker.pack(sim.sample(), clock)``. It holds the model's and
    the orbit's constants: build it again if ``sim.model`` or ``sim.orbit`` is replaced. Its
    source is ``pack_state.source``.
    """
    if not sim.plant.state_recorded:   # a fuel slug's or rotor's state is not all published
        return None
    src, ns, topics = source(sim.model, sim.orbit, sim.wheel_names, clock)
    exec(compile(src, '<state packer>', 'exec'), ns)  # noqa: S102
    fn = ns['pack_state']
    fn.source = src
    return topics, fn
