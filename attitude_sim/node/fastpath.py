# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
The node's per-sample hot path: from the engine state straight to the CDR bytes of every topic.

:meth:`attitude_sim.engine.Simulator.sample` builds a :class:`~attitude_sim.engine.Sample`
through the kinematics helpers (about 9 us), and :class:`~attitude_sim.cdr.fastcdr.StatePacker`
then copies it into bytes (3 us). For a gyrostat, :func:`make_state_packer` generates one
function, for the model and orbit at hand, that evaluates the same published quantities with
the same floating-point operations in the same order (the helpers inlined: canonical q_NB,
q_NA(t), q_AB, the (1, 2, 3) angles, omega^{B/A}, wheel speeds, H_N) and packs them directly,
without the intermediate tuples and dataclass. Its bytes are therefore identical to
``StatePacker.pack(sim.sample())``; ``test/test_fastpath.py`` checks that bit for bit over
driven, tumbling and noisy runs, and the recordings of the book scenarios before and after
(``bench/compare_recordings.py``).

Other models (fuel slug, dual spinner) keep the Sample path.
"""

import math
import struct
import sys

from attitude_sim.cdr import fastcdr

# sum() of floats: plain left-to-right addition before Python 3.12, compensated after; the
# generated code mirrors what the helpers' ``sum(...)`` computes on this interpreter
_PLAIN_SUM = sys.version_info < (3, 12)


def _sum(terms):
    if _PLAIN_SUM:
        return '(0.0 + ' + ' + '.join(terms) + ')'
    return 'sum((' + ', '.join(terms) + ',))'


def _f(x):
    """Source literal of a double (repr round-trips exactly)."""
    return repr(float(x))


def _normalize(src, dst, indent):
    """Lines of :func:`attitude_sim.kinematics.quaternion.normalize` on names ``src``."""
    a, b, c, d = src
    x, y, z, w = dst
    return [f'{indent}_n = _sqrt({a} * {a} + {b} * {b} + {c} * {c} + {d} * {d})',
            f'{indent}if not (_n > 0.0 and _isfinite(_n)):',
            f"{indent}    raise ValueError(f'quaternion {{({a}, {b}, {c}, {d})}} has no "
            f"direction (norm {{_n}})')",
            f'{indent}{x} = {a} / _n',
            f'{indent}{y} = {b} / _n',
            f'{indent}{z} = {c} / _n',
            f'{indent}{w} = {d} / _n']


def _canonical(src, dst, indent):
    x, y, z, w = dst
    return _normalize(src, dst, indent) + [
        f'{indent}if {w} < 0.0:',
        f'{indent}    {x}, {y}, {z}, {w} = -{x}, -{y}, -{z}, -{w}']


def _rotate(q, v, dst, indent):
    """Lines of :func:`attitude_sim.kinematics.quaternion.rotate` (same operation order)."""
    x, y, z, w = q
    vx, vy, vz = v
    a, b, c = dst
    return [f'{indent}_tx = 2.0 * ({y} * {vz} - {z} * {vy})',
            f'{indent}_ty = 2.0 * ({z} * {vx} - {x} * {vz})',
            f'{indent}_tz = 2.0 * ({x} * {vy} - {y} * {vx})',
            f'{indent}{a} = {vx} + {w} * _tx + {y} * _tz - {z} * _ty',
            f'{indent}{b} = {vy} + {w} * _ty + {z} * _tx - {x} * _tz',
            f'{indent}{c} = {vz} + {w} * _tz + {x} * _ty - {y} * _tx']


def source(model, orbit, wheel_names, clock):
    """Return (source, namespace) of ``pack_state(t, y, u_applied) -> tuple of bytes``."""
    n = model.n_wheels
    ind = '    '
    L = ['def pack_state(t, y, u):']
    ys = [f'y{i}' for i in range(7 + 2 * n)]
    L.append(f'{ind}{", ".join(ys)}, = y')
    L.append(f'{ind}_ns = int(round(t * 1e9))')
    L.append(f'{ind}sec = _ns // 1000000000')
    L.append(f'{ind}nsec = _ns % 1000000000')
    # q_NB = canonical(y[:4])
    L += _canonical(('y0', 'y1', 'y2', 'y3'), ('nbx', 'nby', 'nbz', 'nbw'), ind)
    # q_NA(t) = q_NA(0) * (0, sin(-n t / 2), 0, cos(-n t / 2))  (CircularOrbit.q_NA)
    orbit.q_NA(0.0)  # caches q_NA(0), the constant factor q_NA(t) starts from
    x0, y0, z0, w0 = (_f(v) for v in orbit.__dict__['_q_NA0'])
    L.append(f'{ind}_h = -0.5 * {_f(orbit.rate)} * t')
    L.append(f'{ind}_s, _c = _sin(_h), _cos(_h)')
    L.append(f'{ind}nax = {x0} * _c - {z0} * _s')
    L.append(f'{ind}nay = {w0} * _s + {y0} * _c')
    L.append(f'{ind}naz = {z0} * _c + {x0} * _s')
    L.append(f'{ind}naw = {w0} * _c - {y0} * _s')
    # q_AB = canonical(multiply(conjugate(q_NA), q_NB))
    L.append(f'{ind}px, py, pz, pw = -nax, -nay, -naz, naw')
    L.append(f'{ind}mx = pw * nbx + px * nbw + py * nbz - pz * nby')
    L.append(f'{ind}my = pw * nby - px * nbz + py * nbw + pz * nbx')
    L.append(f'{ind}mz = pw * nbz + px * nby - py * nbx + pz * nbw')
    L.append(f'{ind}mw = pw * nbw - px * nbx - py * nby - pz * nbz')
    L += _canonical(('mx', 'my', 'mz', 'mw'), ('abx', 'aby', 'abz', 'abw'), ind)
    # roll_pitch_yaw(q_AB): euler_from_dcm((1, 2, 3), dcm_from_quaternion(q_AB)), whose
    # to_rotation_matrix normalises again
    L += _normalize(('abx', 'aby', 'abz', 'abw'), ('rx', 'ry', 'rz', 'rw'), ind)
    L.append(f'{ind}r1 = _asin(max(-1.0, min(1.0, -(2.0 * (rx * rz - ry * rw)))))')
    L.append(f'{ind}r0 = _atan2(2.0 * (ry * rz + rx * rw), 1.0 - 2.0 * (rx * rx + ry * ry))')
    L.append(f'{ind}r2 = _atan2(2.0 * (rx * ry + rz * rw), 1.0 - 2.0 * (ry * ry + rz * rz))')
    # omega^{B/A} = omega^{B/N} - R(q_AB)^T omega^{A/N}_A, omega^{A/N}_A = (0, -n, 0)
    L.append(f'{ind}_vx, _vy, _vz = 0.0, {_f(-orbit.rate)}, 0.0')
    L.append(f'{ind}_qx, _qy, _qz, _qw = -abx, -aby, -abz, abw')
    L += _rotate(('_qx', '_qy', '_qz', '_qw'), ('_vx', '_vy', '_vz'), ('ax', 'ay', 'az'), ind)
    L.append(f'{ind}bax, bay, baz = y4 - ax, y5 - ay, y6 - az')
    # wheel speeds Omega_i = h_i / Js_i - g_i . w (Gyrostat.wheel_speeds)
    axes = model.parameters.axes
    inv_js = model.parameters.inv_js
    spd = []
    for i in range(n):
        g = axes[i]
        terms = [f'{_f(g[k])} * y{4 + k}' for k in range(3)]
        L.append(f'{ind}sp{i} = y{7 + i} * {_f(inv_js[i])} - {_sum(terms)}')
        spd.append(f'sp{i}')
    # H_B = J' w + sum h_i g_i (Gyrostat.angular_momentum_B), H_N = R(q_NB raw) H_B
    jr = model.J_rate
    for k in range(3):
        expr = _sum([f'{_f(jr[k][m])} * y{4 + m}' for m in range(3)])
        for i in range(n):
            expr = f'{expr} + y{7 + i} * {_f(axes[i][k])}'
        L.append(f'{ind}hb{k} = {expr}')
    L += _rotate(('y0', 'y1', 'y2', 'y3'), ('hb0', 'hb1', 'hb2'), ('hn0', 'hn1', 'hn2'), ind)
    if n:
        L.append(f'{ind}{", ".join(f"u{i}" for i in range(n))}, = u')
    h = [f'y{7 + i}' for i in range(n)]
    ang = [f'y{7 + n + i}' for i in range(n)]
    us = [f'u{i}' for i in range(n)]
    stamp = ['sec', 'nsec']
    values = {
        'attitude': stamp + ['abx', 'aby', 'abz', 'abw'],
        'attitude_inertial': stamp + ['nbx', 'nby', 'nbz', 'nbw'],
        'attitude_rpy': stamp + ['r0', 'r1', 'r2'],
        'body_rate': stamp + ['y4', 'y5', 'y6'],
        'body_rate_lvlh': stamp + ['bax', 'bay', 'baz'],
        'wheel_momentum': h,
        'wheel_state': stamp + ang + spd + us,
        'angular_momentum': stamp + ['hn0', 'hn1', 'hn2'],
        'imu': stamp + ['nbx', 'nby', 'nbz', 'nbw', 'y4', 'y5', 'y6'],
    }
    if clock:
        values['/clock'] = stamp
    ns = {'_sqrt': math.sqrt, '_isfinite': math.isfinite, '_sin': math.sin, '_cos': math.cos,
          '_asin': math.asin, '_atan2': math.atan2, 'struct': struct}
    lay = fastcdr.layouts(wheel_names)
    exprs = []
    for k, (topic, args) in enumerate(values.items()):
        e, names = lay[topic].expression(args, f'T{k}')
        ns.update(names)
        exprs.append(e)
    L.append(f'{ind}return (')
    L += [f'{ind}    {e},' for e in exprs]
    L.append(f'{ind})')
    return '\n'.join(L) + '\n', ns, tuple(values)


def make_state_packer(sim, clock):
    """
    Return ``(topics, pack_state)`` for a gyrostat Simulator, or None for other models.

    ``pack_state(sim.t, sim.y, sim.u_applied)`` returns the CDR bytes of ``topics`` (the state
    topics in :data:`attitude_sim.node.messages.STATE_TOPICS` order, then ``/clock`` if
    ``clock``), equal to ``StatePacker.pack(sim.sample(), clock)``. It holds the model's and
    the orbit's constants: build it again if ``sim.model`` or ``sim.orbit`` is replaced.
    """
    if sim.kind != 'gyrostat':
        return None
    src, ns, topics = source(sim.model, sim.orbit, sim.wheel_names, clock)
    exec(compile(src, '<state packer>', 'exec'), ns)  # noqa: S102
    return topics, ns['pack_state']
