# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
The environment recomputed from a recording (checker family ``law``).

:func:`disturbance_rows` gives, at every recorded sample, the disturbance torque the engine held
over the publish period starting there: the one definition
(:func:`attitude_sim.engine.surroundings.evaluate`: the surroundings of
:mod:`attitude_sim.environment.model` and the terms of
:mod:`attitude_sim.environment.torque_terms`) called with the recorded time and attitude and the
recorded parameters. The balance laws (:mod:`.laws`) integrate it; :func:`environment_checks`
holds the published truth topics (field, Sun, eclipse, each torque and their sum) to the same
recomputation, so a recording whose field or torques were altered fails.
"""

from __future__ import annotations

from typing import Any, Callable

from attitude_sim import contract
from attitude_sim.check.verdict import at_most, Check, holds, not_judged
from attitude_sim.engine.surroundings import EnvironmentState, evaluate
from attitude_sim.environment.model import Environment
from attitude_sim.environment.torque_terms import terms_of
from attitude_sim.kinematics import quaternion as quat
import numpy as np

REL = 1e-12
"""Tolerance of a published truth value against its recomputation, relative to its scale:
the same operations on the same numbers but for the recorded attitude, canonicalised and
normalised (a few ulps), through the rotation into body axes."""

MAGNETIC_FIELD = 'environment/magnetic_field'
SUN_DIRECTION = 'environment/sun_direction'
ECLIPSE = 'environment/eclipse'
TORQUES = 'environment/torques/'


def states(ctx: Any) -> list[EnvironmentState]:
    """Return the environment at every recorded sample (empty without an epoch); cached."""
    cached = getattr(ctx, '_environment_states', None)
    if cached is not None and cached[0] is ctx.s:
        return cached[1]
    env = ctx.config.environment
    out: list[EnvironmentState] = []
    if env.enabled:
        environment = Environment(env, ctx.config.orbit)
        terms = terms_of(env)
        s = ctx.s
        out = [evaluate(environment, terms, float(t), tuple(q)) for t, q in zip(s.t, s.q_NB)]
    ctx._environment_states = (ctx.s, out)
    return out


def disturbance_rows(ctx: Any) -> np.ndarray:
    """Rows (n, 3) of the disturbance torque held from each sample on (N m, body axes)."""
    n = len(ctx.s.t)
    if not ctx.config.environment.has_torques:
        return np.zeros((n, 3))
    return np.array([e.tau_B for e in states(ctx)], dtype=float).reshape(n, 3)


def _vector(m: Any) -> tuple[float, float, float]:
    v = m.vector if hasattr(m, 'vector') else m.magnetic_field
    return (v.x, v.y, v.z)


def _compare(ctx: Any, topic: str, what: str, expected: Callable[[EnvironmentState], Any],
             get: Callable[[Any], Any], unit: str) -> Check:
    """Return the row of a recorded truth topic's largest difference from its recomputation."""
    by_time = {round(float(t) * 1e9): e for t, e in zip(ctx.s.t, states(ctx))}
    msgs = ctx.rec.topic(topic)
    worst, scale, matched = 0.0, 0.0, 0
    for ns, m in msgs:
        if hasattr(m, 'header'):
            ns = contract.stamp_ns(m.header.stamp.sec, m.header.stamp.nanosec)
        e = by_time.get(int(ns))
        if e is None:
            continue
        a = np.atleast_1d(np.asarray(get(m), dtype=float))
        b = np.atleast_1d(np.asarray(expected(e), dtype=float))
        worst = max(worst, float(np.max(np.abs(a - b))))
        scale = max(scale, float(np.max(np.abs(b))))
        matched += 1
    name = f'{topic} = {what} recomputed from the recorded state ({unit})'
    if not matched:
        return at_most(name, 'docs/environment.md', float('inf'), 0.0, 'law')
    return at_most(name, 'docs/environment.md', worst, REL * max(scale, 1e-300), 'law')


def _term(i: int) -> Callable[[EnvironmentState], Any]:
    return lambda e: e.terms[i]


def environment_checks(ctx: Any) -> list[Check]:
    """Hold the recorded environment topics to the model (none without an epoch)."""
    env = ctx.config.environment
    if not env.enabled:
        return []
    out = []
    if env.magnetic_field != 'none':
        out.append(_compare(ctx, MAGNETIC_FIELD, f'{env.magnetic_field} field R(q)^T B_N',
                            lambda e: e.B_B, _vector, 'T'))
    out.append(_compare(ctx, SUN_DIRECTION, 'unit Sun vector', lambda e: e.sun_B, _vector, '1'))
    out.append(_compare(ctx, ECLIPSE, 'shadow fraction', lambda e: e.s.shadow,
                        lambda m: m.data, '1'))
    if env.has_torques:
        names = states(ctx)[0].names if states(ctx) else ()
        for i, name in enumerate(names):
            out.append(_compare(ctx, TORQUES + name, f'{name} torque', _term(i), _vector,
                                'N m'))
        out.append(_compare(ctx, TORQUES + 'total', 'sum of the torques', lambda e: e.tau_B,
                            _vector, 'N m'))
    return out


def _topics(ctx: Any) -> list[str]:
    env = ctx.config.environment
    out = [SUN_DIRECTION, ECLIPSE]
    if env.magnetic_field != 'none':
        out.insert(0, MAGNETIC_FIELD)
    if env.has_torques and states(ctx):
        out += [TORQUES + name for name in states(ctx)[0].names] + [TORQUES + 'total']
    return out


def scenario_checks(ctx: Any) -> list[Check]:
    """
    ``leo_environment``: the truth published at every sample; the disturbances' effect is seen.

    The second row is what makes the momentum balance a test of the environment: the momentum
    the disturbance torques add over the run, ``|sum R(q_i) M_env,i P_i|`` (the engine's held
    torques), must exceed the balance's tolerance a hundredfold, so that a recording whose
    disturbances were left out (or changed by 1 %) fails it.
    """
    n = len(ctx.s.t)
    counts = {topic: len(ctx.rec.topic(topic)) for topic in _topics(ctx)}
    short = {k: v for k, v in counts.items() if v != n}
    out = [holds('every environment topic at every sample', 'docs/environment.md',
                 f'{n} each', 'yes' if not short else f'{short}', not short, 'environment')]
    tau = disturbance_rows(ctx)[:-1]
    q = np.asarray(ctx.s.q_NB, dtype=float)[:-1]
    dt = np.diff(ctx.s.t)
    tau_N = np.array(quat.rotate(tuple(q.T), tuple(tau.T))).T
    dH = np.linalg.norm(np.sum(tau_N * dt[:, None], axis=0))
    tol = getattr(ctx, 'law_figures', {}).get('momentum', {}).get('tolerance')
    name = 'disturbance momentum |int R(q) M_env dt| / momentum-balance tolerance'
    if tol is None:
        return out + [not_judged(holds(name, '(6.7)', '>= 100', 'n/a', True, 'environment'),
                                 'the momentum balance was not computed')]
    ratio = dH / tol if tol > 0.0 else float('inf')
    # as error <= tolerance: the balance's tolerance over the disturbance momentum <= 1/100
    out.append(Check(name, '(6.7)', '>= 100', f'{ratio:.3g} ({dH:.3e} N m s)',
                     1.0 / ratio if ratio > 0.0 else float('inf'), 0.01, bool(ratio >= 100.0),
                     'environment'))
    return out
