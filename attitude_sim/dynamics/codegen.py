# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
A fused RK4 step for one :class:`attitude_sim.dynamics.models.Gyrostat`, generated as code.

The generic path (``Gyrostat.rhs`` + ``integrators.rk4_step``) loops over wheels, indexes
tuples and allocates a list per stage. Here the model's constants (inertia, its inverse, wheel
axes, 1/Js, orbit plane vectors) are written into the source as literals, zero terms are
dropped, and the four stages are unrolled on local variables: the same equations (6.146),
(6.169)-(6.170) and the same RK4, evaluated in a different order, so results agree with the
generic path to rounding (tested). Like ``sympy.lambdify``, but for one fixed model. Wheel
friction, when configured, is evaluated in every stage (lines only generated then: without
friction the source is the same as before friction existed).
"""

import math


def _lin(coeffs, names):
    """Source of sum(c * v), zero coefficients dropped ('0.0' if all vanish)."""
    terms = []
    for c, v in zip(coeffs, names):
        if c == 0.0:
            continue
        if c == 1.0:
            terms.append(v)
        elif c == -1.0:
            terms.append(f'-{v}')
        else:
            terms.append(f'{c!r} * {v}')
    if not terms:
        return '0.0'
    return ' + '.join(terms).replace('+ -', '- ')


def _rhs_lines(model, s, k, tname):
    """Lines computing derivatives k* of the state variables s* at time tname."""
    nw = model.n_wheels
    jr, ji, jb = model.J_rate, model.J_rate_inv, model.J_B
    axes = model._axes
    w = [f'{s}w{i}' for i in range(3)]
    L = []
    u = [f'u{j}' for j in range(nw)]
    if model.has_friction:
        # net torque on each wheel: motor minus friction of its speed relative to the body
        u = [f'v{j}' for j in range(nw)]
        for j in range(nw):
            L.append(f'O{j} = {model._inv_js[j]!r} * {s}h{j} - ({_lin(axes[j], w)})')
            c, b, sp = model.friction[j]
            f = []
            if b > 0.0:
                f.append(f'{b!r} * O{j}')
            if c > 0.0 and sp > 0.0:
                f.append(f'{c!r} * tanh(O{j} / {sp!r})')
            elif c > 0.0:
                f.append(f'({c!r} if O{j} > 0.0 else -{c!r} if O{j} < 0.0 else 0.0)')
            L.append(f'v{j} = u{j} - ({" + ".join(f)})' if f else f'v{j} = u{j}')
    for i, comp in enumerate('xyz'):
        hs = _lin(list(jr[i]) + [a[i] for a in axes], w + [f'{s}h{j}' for j in range(nw)])
        L.append(f'H{comp} = {hs}')
    for i, comp in enumerate('xyz'):
        L.append(f'm{comp} = tau{i}' + ''.join(
            f' - {a[i]!r} * {u[j]}' for j, a in enumerate(axes) if a[i] != 0.0))
    if model.gravity_gradient:
        px, py, pz, qx, qy, qz = model._pq
        L.append(f'ang = {model._u0!r} + {model._n!r} * {tname}')
        L.append('c = cos(ang)')
        L.append('sn = sin(ang)')
        for comp, p, q in (('x', px, qx), ('y', py, qy), ('z', pz, qz)):
            L.append(f'n{comp} = -(' + _lin([p, q], ['c', 'sn']) + ')')
        qx_, qy_, qz_, qw_ = (f'{s}q{i}' for i in range(4))
        L.append(f'tx = 2.0 * ({qz_} * ny - {qy_} * nz)')
        L.append(f'ty = 2.0 * ({qx_} * nz - {qz_} * nx)')
        L.append(f'tz = 2.0 * ({qy_} * nx - {qx_} * ny)')
        L.append(f'ax = nx + {qw_} * tx - {qy_} * tz + {qz_} * ty')
        L.append(f'ay = ny + {qw_} * ty - {qz_} * tx + {qx_} * tz')
        L.append(f'az = nz + {qw_} * tz - {qx_} * ty + {qy_} * tx')
        for i, comp in enumerate('xyz'):
            L.append(f'j{comp} = ' + _lin(list(jb[i]), ['ax', 'ay', 'az']))
        kgg = 3.0 * model._n * model._n
        L.append(f'mx += {kgg!r} * (ay * jz - az * jy)')
        L.append(f'my += {kgg!r} * (az * jx - ax * jz)')
        L.append(f'mz += {kgg!r} * (ax * jy - ay * jx)')
    w0, w1, w2 = w
    L.append(f'rx = mx - ({w1} * Hz - {w2} * Hy)')
    L.append(f'ry = my - ({w2} * Hx - {w0} * Hz)')
    L.append(f'rz = mz - ({w0} * Hy - {w1} * Hx)')
    q0, q1, q2, q3 = (f'{s}q{i}' for i in range(4))
    L.append(f'{k}q0 = 0.5 * ({q3} * {w0} + {q1} * {w2} - {q2} * {w1})')
    L.append(f'{k}q1 = 0.5 * ({q3} * {w1} + {q2} * {w0} - {q0} * {w2})')
    L.append(f'{k}q2 = 0.5 * ({q3} * {w2} + {q0} * {w1} - {q1} * {w0})')
    L.append(f'{k}q3 = -0.5 * ({q0} * {w0} + {q1} * {w1} + {q2} * {w2})')
    for i in range(3):
        L.append(f'{k}w{i} = ' + _lin(list(ji[i]), ['rx', 'ry', 'rz']))
    for j in range(nw):
        L.append(f'{k}h{j} = {u[j]}')
        if model.has_friction:
            L.append(f'{k}p{j} = O{j}')
        else:
            L.append(f'{k}p{j} = {model._inv_js[j]!r} * {s}h{j} - ({_lin(axes[j], w)})')
    return L


def _names(model, prefix):
    nw = model.n_wheels
    return ([f'{prefix}q{i}' for i in range(4)] + [f'{prefix}w{i}' for i in range(3)]
            + [f'{prefix}h{j}' for j in range(nw)] + [f'{prefix}p{j}' for j in range(nw)])


def make_rk4_step(model):
    """
    Return ``step(t, y, dt, u, tau_B) -> list``: one RK4 step of the gyrostat, inputs held.

    Same contract as ``integrators.rk4_step(model.rhs, t, y, dt, (u, tau_B))``, quaternion
    renormalised; ``u`` has one torque per wheel (N m), ``tau_B`` three (N m).
    """
    nw = model.n_wheels
    y = _names(model, 'y')
    src = ['def step(t, y, dt, u, tau_B):']
    body = [f'{", ".join(y)}, = y' if y else 'pass']
    if nw:
        body.append(f'{", ".join(f"u{j}" for j in range(nw))}, = u')
    body.append('tau0, tau1, tau2 = tau_B')
    body.append('h2 = 0.5 * dt')
    body.append('t2 = t + h2')
    body.append('t4 = t + dt')
    stages = (('y', 'a', 't'), ('b', 'c_', 't2'), ('d', 'e', 't2'), ('f', 'g', 't4'))
    for idx, (s, k, tname) in enumerate(stages):
        if idx > 0:
            prev_k = stages[idx - 1][1]
            h = 'dt' if idx == 3 else 'h2'
            for yn, pk, sn in zip(y, _names(model, prev_k), _names(model, s)):
                body.append(f'{sn} = {yn} + {h} * {pk}')
        body.extend(_rhs_lines(model, s, k, tname))
    body.append('h6 = dt / 6.0')
    out = []
    for yn, a, b, d, g in zip(y, _names(model, 'a'), _names(model, 'c_'), _names(model, 'e'),
                              _names(model, 'g')):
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
                 'IntegrationError': IntegrationError}
    code = '\n'.join(src)
    exec(compile(code, f'<rk4 step of {type(model).__name__}>', 'exec'), namespace)  # noqa: S102
    step = namespace['step']
    step.source = code
    return step
