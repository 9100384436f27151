# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
The magnetorquers and the magnetometer recomputed from a recording (docs/sensors.md).

- :func:`rod_steps`: the dipoles the rods applied at every integrator step, replayed from the
  recorded ``magnetorquer_cmd`` through the engine's :class:`~attitude_sim.engine.commands.
  Schedule` (latency, hold, timeout) and the one clamping
  (:func:`attitude_sim.engine.magnetorquers.clamp`), and their torque ``(sum m_i a_i) x B_B``
  in the field recomputed at each period's start (:mod:`.environment_checks`), held over the
  period as the engine holds it: the balance laws (:mod:`.laws`) add it to the external
  torque;
- :func:`applied_dipole_checks` (family ``law``): the published ``magnetorquer_state`` is the
  replay exactly, no rod beyond its ``max_dipole``;
- :func:`magnetometer_checks` (family ``sensors``): the residual of ``sensors/magnetometer``
  against the model of the truth (the recomputed field, the recorded applied dipoles through
  the coupling, bias, scale factor, misalignment) has mean zero (normal bound) and the
  model's variance (chi-square bound), per axis, at the false-alarm probability
  :data:`attitude_sim.check.sensor_checks.ALPHA` of each row.
"""

from __future__ import annotations

import math
from typing import Any

from attitude_sim import contract
from attitude_sim.check import environment_checks
from attitude_sim.check.sensor_checks import _samples_row as samples_row
from attitude_sim.check.sensor_checks import ALPHA, measured, MIN_SAMPLES, SAMPLED
from attitude_sim.check.verdict import Check, holds, not_judged
from attitude_sim.dynamics.magnetometer import Magnetometer
from attitude_sim.engine.magnetorquers import Rods
import numpy as np
from numpy.typing import NDArray

ROD_CMD = 'magnetorquer_cmd'
ROD_STATE = 'magnetorquer_state'
MAGNETOMETER = 'sensors/magnetometer'
EQ_RODS = 'docs/sensors.md#magnetorquers'
EQ_METER = 'docs/sensors.md#magnetometer'
REL = environment_checks.REL
"""The recomputed field's agreement with the engine's, relative to its scale."""


def rod_steps(ctx: Any, inputs: Any) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """
    Return the rods' dipoles and torque at each integrator step of each publish interval.

    ``(m, tau)``, shapes (n - 1, k, rods) in A m^2 and (n - 1, k, 3) in N m (body axes):
    ``m`` the recorded commands replayed (``inputs``: the laws'
    :class:`attitude_sim.check.laws.Inputs`, whose schedule replays them) through
    ``max_dipole``, ``tau = (sum m_i a_i) x B_B(t_i)``. Zeros without rods.
    """
    s, c = ctx.s, ctx.config
    ni = max(len(s.t) - 1, 0)
    k = inputs.k
    if not c.magnetorquers or not ni:
        return np.zeros((ni, k, len(c.magnetorquers))), np.zeros((ni, k, 3))
    rods = Rods(c.magnetorquers)
    held = inputs._steps_schedule(ctx.rec.topic(ROD_CMD), s.t, rods.n,
                                  lambda m: tuple(m.data), c)
    fields = environment_checks.states(ctx)
    m = np.zeros_like(held)
    tau = np.zeros((ni, k, 3))
    for i, j in zip(*np.nonzero(np.any(held != 0.0, axis=2))):
        applied = rods.applied(tuple(held[i, j]))
        m[i, j] = applied
        tau[i, j] = rods.torque_B(applied, fields[i].B_B)
    return m, tau


def recorded_dipoles(ctx: Any) -> dict[int, tuple[float, ...]]:
    """Return ``{stamp ns: effort}`` of ``magnetorquer_state``, the first message of a stamp."""
    return {ns: tuple(m.effort) for ns, m in measured(ctx.rec, ROD_STATE)}


def applied_dipole_checks(ctx: Any, inputs: Any) -> list[Check]:
    """
    Check ``magnetorquer_state`` = the last valid command through ``max_dipole``, exactly.

    At ``t_i+1`` the published dipoles are those of the interval's last integrator step in
    the replay (:func:`rod_steps`); at the first sample, zero. No rounding is involved (a
    clamp or the command itself), so the tolerance is 0. The second row: no rod beyond its
    ``max_dipole``.
    """
    c = ctx.config
    if not c.magnetorquers:
        return []
    s = ctx.s
    rods = Rods(c.magnetorquers)
    published = recorded_dipoles(ctx)
    want = np.vstack([np.zeros((1, rods.n)), inputs.rod_dipoles[:, -1, :]]) if len(s.t) > 1 \
        else np.zeros((len(s.t), rods.n))
    missing, worst = 0, 0.0
    got = np.zeros_like(want)
    for i, t in enumerate(s.t):
        m = published.get(contract.time_ns(float(t)))
        if m is None or len(m) != rods.n:
            missing += 1
            continue
        got[i] = m
        worst = max(worst, float(np.max(np.abs(np.subtract(m, want[i])))))
    name = f'applied dipole = last valid {ROD_CMD} through max_dipole (A m^2)'
    if missing:
        out = [holds(name, EQ_RODS, f'{ROD_STATE} at every sample', f'{missing} missing',
                     False, 'law')]
    else:
        out = [Check(name, EQ_RODS, '0', f'{worst:.3e}', worst, 0.0, worst <= 0.0, 'law')]
    over = float(np.max(np.abs(got) - np.array(rods.max_dipole))) if got.size else 0.0
    out.append(Check('no rod beyond max_dipole (largest |m| - max_dipole, A m^2)', EQ_RODS,
                     '<= 0', f'{over:.3g}', max(over, 0.0), 0.0, over <= 0.0, 'law'))
    return out


def magnetometer_model(ctx: Any) -> Magnetometer:
    """Return the recorded magnetometer's model (no random stream: expectations only)."""
    c = ctx.config.magnetometer
    return Magnetometer(c.noise, c.bias, c.scale_factor, c.misalignment, c.quantization,
                        c.coupling, None)


def magnetometer_residuals(ctx: Any) -> tuple[NDArray[np.float64], NDArray[np.float64], float]:
    """
    Return (times s, residuals (N, 3) T, field scale T) of ``sensors/magnetometer``.

    The residual is the reading minus the model's expectation
    (:meth:`~attitude_sim.dynamics.magnetometer.Magnetometer.expected`) of the field
    recomputed from the recorded attitude at the reading's stamp and of the dipoles
    ``magnetorquer_state`` published at that stamp (zero without rods); readings on stamps
    without a recorded sample are left out.
    """
    model = magnetometer_model(ctx)
    index = {contract.time_ns(float(t)): i for i, t in enumerate(ctx.s.t)}
    fields = environment_checks.states(ctx)
    dipoles = recorded_dipoles(ctx) if ctx.config.magnetorquers else {}
    zero = (0.0,) * len(ctx.config.magnetorquers)
    t, res = [], []
    scale = 0.0
    for ns, m in measured(ctx.rec, MAGNETOMETER):
        i = index.get(ns)
        if i is None:
            continue
        B = fields[i].B_B
        x = model.expected(B, dipoles.get(ns, zero))
        b = m.magnetic_field
        t.append(ns * 1e-9)
        res.append((b.x - x[0], b.y - x[1], b.z - x[2]))
        scale = max(scale, math.hypot(*B))
    return np.array(t), np.array(res, dtype=float).reshape(-1, 3), scale


def _row(name: str, eq: str, expected: str, measured_: str, error: float, tol: float,
         ok: bool | np.bool_) -> Check:
    return Check(name, eq, expected, measured_, float(error), float(tol), bool(ok), 'sensors')


def magnetometer_checks(ctx: Any) -> list[Check]:
    """
    Hold ``sensors/magnetometer`` to its model (none without a magnetometer).

    Rows: the readings on truth stamps (>= :data:`MIN_SAMPLES`, else not judged when the
    session is too short); the published covariance (the model's variance, 1e-12
    relative); then, with noise, per axis the residual mean (|mean| <= z sigma_e / sqrt(N),
    z = isf(ALPHA / 2), sigma_e^2 = noise^2 + q^2/12, Sheppard's correction) and the residual
    variance about that mean ((N - 1) s^2 / sigma_e^2 inside the chi-square(N - 1) bounds at
    ALPHA); without noise, |residual| <= q/2 plus the recomputed field's rounding
    (:data:`REL` of its scale). A quantization coarser than twice the noise leaves the
    statistics not judged (its error is then not the q^2/12 white noise).
    """
    from scipy import stats
    c = ctx.config.magnetometer
    if c is None:
        return []
    t, r, scale = magnetometer_residuals(ctx)
    n = len(t)
    count = _row(f'{MAGNETOMETER} samples on truth stamps', SAMPLED,
                 f'>= {MIN_SAMPLES} at {c.period:g} s', str(n), 0.0 if n >= MIN_SAMPLES else 1.0,
                 0.0, n >= MIN_SAMPLES)
    if n < MIN_SAMPLES:
        return [samples_row(ctx, count, n, c.period)]
    out = [count]
    model = magnetometer_model(ctx)
    cov = [m.magnetic_field_covariance for _, m in measured(ctx.rec, MAGNETOMETER)[:1]]
    if cov:
        v = model.variance
        err = max(abs(cov[0][0] - v), abs(cov[0][4] - v), abs(cov[0][8] - v),
                  max(abs(x) for j, x in enumerate(cov[0]) if j not in (0, 4, 8)))
        out.append(_row(f'{MAGNETOMETER} magnetic_field_covariance', 'noise^2 + q^2/12 on the '
                        'diagonal', f'{v:.6g}', f'{cov[0][0]:.6g}', err, 1e-12 * v,
                        err <= 1e-12 * v))
    q = c.quantization
    if c.noise == 0.0:
        worst = float(np.max(np.abs(r)))
        tol = q / 2.0 + REL * max(scale, 1e-300)
        out.append(_row('magnetometer residual (noise off)', EQ_METER, f'<= q/2 = {q / 2:.3g} T',
                        f'{worst:.3e} T', worst, tol, worst <= tol))
        return out
    if q > 2.0 * c.noise:
        out.append(not_judged(
            _row('magnetometer quantization fine enough for the statistics', 'Sheppard',
                 f'q <= 2 noise = {2 * c.noise:.3g} T', f'{q:.3g} T', 1.0, 0.0, False),
            'the quantization is coarser than twice the noise: its error is not the q^2/12 '
            'white noise, the residual mean and variance are not judged'))
        return out
    sigma = math.sqrt(c.noise ** 2 + q * q / 12.0)
    z = float(stats.norm.isf(ALPHA / 2.0))
    lo, hi = stats.chi2.ppf(ALPHA / 2.0, n - 1), stats.chi2.ppf(1.0 - ALPHA / 2.0, n - 1)
    for axis, lab in enumerate('xyz'):
        mean = float(np.mean(r[:, axis]))
        bound = z * sigma / math.sqrt(n)
        out.append(_row(f'magnetometer {lab} residual mean (T)', EQ_METER + ', N(0, sigma^2/N)',
                        f'|mean| <= {bound:.3g} ({n} samples)', f'{mean:.3e}', abs(mean), bound,
                        abs(mean) <= bound))
        chi = float(np.sum((r[:, axis] - mean) ** 2)) / (sigma * sigma)
        ratio = chi / (n - 1)
        out.append(_row(f'magnetometer {lab} residual variance / (noise^2 + q^2/12)',
                        EQ_METER + ', chi2(N - 1)',
                        f'[{lo / (n - 1):.4f}, {hi / (n - 1):.4f}] ({n - 1} dof)',
                        f'{ratio:.4f}', abs(ratio - 1.0),
                        max(hi / (n - 1) - 1.0, 1.0 - lo / (n - 1)), lo <= chi <= hi))
    return out
