# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
The checker's sun sensor and star tracker exclusion checks (family ``sensors``).

The truth of each sample is recomputed from the recording: the Sun's direction in body axes
and the shadow fraction from the recorded time and attitude (:func:`.environment_checks.states`,
the environment's one definition), the heads' geometry from the recorded parameters. The
model's own code (:mod:`attitude_sim.dynamics.sun_sensor`, :mod:`attitude_sim.dynamics.exclusion`)
is not called: the readings, the least squares and the angles are computed here again with
numpy (``lstsq``, ``arccos``), and only the documented thresholds are shared.

Sun sensor, for the samples on truth stamps:

- the heads that see the Sun clear of the clamp at zero (ideal reading ``nu n_i . s >=
  CLEAR_SIGMAS sigma_e + q``, ``sigma_e^2 = sigma^2 + q^2/12``): the residual reading - ideal
  against ``sigma_e`` (chi-square, one degree of freedom each); noise off: ``|residual| <= q/2``;
- the dark heads (ideal 0: outside the field of view, facing away, umbra): the mean square
  reading against ``E[max(0, Q(sigma N))^2]``, summed exactly over the quantization's bins (a
  normal bound on the mean of n squares, its variance from the fourth moment); noise off: 0;
- ``sensors/sun`` is the normalised least squares of the published ``sensors/sun_heads``
  readings over the heads that see the Sun (rounding: ``64 eps heads / lambda_min``), and the
  zero vector exactly when the model says none is solved (``nu < NU_MIN``, fewer than three
  heads, normals not spanning: ``lambda_min(N^T N) < MIN_EIGENVALUE``), a unit vector otherwise;
- the measured vector within its noise of the true one: ``sum e^T C^+ e`` over the samples
  clear of the clamp, ``C = sigma_e^2 / nu^2 P (N^T N)^-1 P`` (rank 2), against chi-square with
  two degrees of freedom a sample; noise off: ``|e| <= 2 |pinv(N)| (q/2) sqrt(m) / nu``.

Samples whose recomputed geometry lies within :data:`TIE` of a threshold (a head at the edge of
its field of view, ``nu`` at ``NU_MIN``) are left out of the rows they could flip: the recorded
attitude differs from the engine's by a few ulps.

Star tracker exclusions: at every due instant (``t = 0, T, 2T, ...`` of the recorded samples)
a measurement is published exactly when the boresight is outside both exclusions, recomputed
from the recorded attitude and the environment (the Sun not in umbra, the Earth's limb
``angle(b, nadir) - asin(R_earth / |r|)``); dropouts are no failures of the star tracker's
statistics, which read the published samples only.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

from attitude_sim import contract
from attitude_sim.check import environment_checks
from attitude_sim.check.sensor_checks import ALPHA, expected_samples, measured, MIN_SAMPLES
from attitude_sim.check.verdict import Check, not_judged
from attitude_sim.dynamics import sun_sensor
from attitude_sim.environment.sun import R_EARTH
from attitude_sim.kinematics import quaternion as quat
import numpy as np
from numpy.typing import NDArray

if TYPE_CHECKING:
    from attitude_sim.check.sensor_checks import SessionContext
    from attitude_sim.config import StarTrackerConfig, SunSensorConfig

SUN_TOPIC = 'sensors/sun'
HEADS_TOPIC = 'sensors/sun_heads'
STAR_TOPIC = 'sensors/star_tracker'
TIE = 1e-9
"""Distance (rad, or of nu) from a threshold within which a sample is not judged on it."""
CLEAR_SIGMAS = 5.0
"""Ideal readings at least this many sigma_e (plus q) above zero: the clamp does not act
(probability below Phi(-5) = 2.9e-7 a reading)."""
FIRST_ORDER = 0.05
"""Largest sigma_e / (nu sqrt(lambda_min)) of a sample in the vector's noise row: its
covariance is first order in that ratio (second-order terms of relative size ~0.25 %)."""
EQ = 'docs/sensors.md#sun-sensors'


def _check(name: str, expected: str, measured_: str, error: float, tol: float,
           ok: bool | np.bool_, eq: str = EQ) -> Check:
    return Check(name, eq, expected, measured_, float(error), float(tol), bool(ok), 'sensors')


def _chi2(df: float) -> tuple[float, float]:
    from scipy import stats
    return stats.chi2.ppf(ALPHA / 2, df) / df, stats.chi2.ppf(1 - ALPHA / 2, df) / df


def _z() -> float:
    from scipy import stats
    return float(stats.norm.ppf(1 - ALPHA / 2))


def checks(ctx: SessionContext) -> list[Check]:
    """Return the sun sensor and exclusion checks that apply to the recording (maybe none)."""
    sc = ctx.config.sensors
    out: list[Check] = []
    if sc is not None and sc.sun is not None:
        out += sun_sensor_checks(ctx, sc.sun)
    if sc is not None and sc.star_tracker is not None and sc.star_tracker.excludes:
        out += exclusion_checks(ctx, sc.star_tracker)
    return out


# --- sun sensor ------------------------------------------------------------------------------

class _Samples:
    """The published sun sensor samples with the truth recomputed at their stamps."""

    def __init__(self, ctx: SessionContext, sun: SunSensorConfig) -> None:
        index = {contract.time_ns(t): i for i, t in enumerate(ctx.s.t)}
        states = environment_checks.states(ctx)
        vectors = dict(measured(ctx.rec, SUN_TOPIC))
        rows = []
        for ns, m in measured(ctx.rec, HEADS_TOPIC):
            i = index.get(ns)
            v = vectors.get(ns)
            if i is None or v is None:
                continue
            e = states[i]
            rows.append((ns, list(m.effort), (v.vector.x, v.vector.y, v.vector.z), e.sun_B,
                         1.0 - e.s.shadow))
        self.count = len(rows)
        self.heads = len(sun.normals)
        self.unpaired = abs(len(measured(ctx.rec, HEADS_TOPIC)) - len(vectors))
        n = np.array(sun.normals, dtype=float).reshape(-1, 3)
        self.normals = n
        self.reading = np.array([r[1] for r in rows], dtype=float).reshape(-1, self.heads)
        self.s_meas = np.array([r[2] for r in rows], dtype=float).reshape(-1, 3)
        self.s_true = np.array([r[3] for r in rows], dtype=float).reshape(-1, 3)
        self.nu = np.array([r[4] for r in rows], dtype=float)
        cos = np.clip(self.s_true @ n.T, -1.0, 1.0)          # (samples, heads)
        ang = np.arccos(cos)
        fov = np.array(sun.field_of_view, dtype=float)
        self.seen = ang <= fov
        self.edge = np.abs(ang - fov) < TIE
        self.ideal = np.where(self.seen, self.nu[:, None] * np.maximum(cos, 0.0), 0.0)
        self.variance = sun.noise ** 2 + sun.quantization ** 2 / 12.0
        # per sample: the seeing heads' smallest eigenvalue of N^T N, and the model's verdict
        self.lam = np.array([_smallest(n[s]) for s in self.seen])
        self.solvable = ((self.nu >= sun_sensor.NU_MIN)
                         & (self.seen.sum(axis=1) >= sun_sensor.MIN_HEADS)
                         & (self.lam >= sun_sensor.MIN_EIGENVALUE))
        self.tied = (self.edge.any(axis=1) | (np.abs(self.nu - sun_sensor.NU_MIN) < TIE)
                     | (np.abs(self.lam - sun_sensor.MIN_EIGENVALUE) < TIE))


def _smallest(rows: NDArray[np.float64]) -> float:
    return float(np.linalg.eigvalsh(rows.T @ rows)[0]) if len(rows) else 0.0


def sun_sensor_checks(ctx: SessionContext, sun: SunSensorConfig) -> list[Check]:
    """Return the sun sensor's rows (module docstring)."""
    d = _Samples(ctx, sun)
    count = _check('sun sensor samples on truth stamps (sensors/sun_heads with sensors/sun)',
                   f'>= {MIN_SAMPLES} at {sun.period:g} s, paired', f'{d.count}, {d.unpaired} '
                   'unpaired', 0.0 if d.count >= MIN_SAMPLES and not d.unpaired else 1.0, 0.0,
                   d.count >= MIN_SAMPLES and not d.unpaired, 't = 0, T, 2T, ... (T = 1 / rate)')
    if d.count < MIN_SAMPLES:
        want = expected_samples(ctx, sun.period)
        if want < MIN_SAMPLES and d.count >= want:
            return [not_judged(count, f'session too short: {want} samples at {1 / sun.period:g} '
                                      f'Hz, the statistics need {MIN_SAMPLES}')]
        return [count]
    return [count, _lit_heads(d, sun), _dark_heads(d, sun), _least_squares(d),
            _zero_rule(d), _vector_noise(d, sun)]


def _lit_heads(d: _Samples, sun: SunSensorConfig) -> Check:
    """Hold the heads that see the Sun clear of zero to sigma_e (residual reading - ideal)."""
    sigma, q = sun.noise, sun.quantization
    clear = d.seen & ~d.edge & (d.ideal >= CLEAR_SIGMAS * math.sqrt(d.variance) + q)
    r = (d.reading - d.ideal)[clear]
    name = f'sun sensor lit heads: reading - nu max(0, n.s) ({r.size} readings)'
    eq = 'I = max(0, Q(nu n.s + sigma N))'
    if not r.size:
        return not_judged(_check(name, 'readings clear of zero', '0', 1.0, 0.0, False, eq),
                          'no head saw the Sun clear of zero')
    if sigma == 0.0:
        worst = float(np.max(np.abs(r)))
        tol = q / 2.0 + 1e-12   # + the ideal from the recorded attitude: a few ulps of 1
        return _check(name + ', noise off', f'<= q/2 = {tol:.3g}', f'{worst:.3e}', worst, tol,
                      worst <= tol, eq)
    if q > 2.0 * sigma:
        return not_judged(_check(name, f'q <= 2 sigma = {2 * sigma:.3g}', f'q = {q:.3g}', 1.0,
                                 0.0, False, eq),
                          'the quantization is coarser than twice the noise: its error is not '
                          "the q^2/12 white noise of Sheppard's correction")
    lo, hi = _chi2(r.size)
    ratio = float(np.mean(r * r)) / d.variance
    sig = math.sqrt(d.variance)
    return _check(name, f'sigma {sig:.4g} (chi2 [{math.sqrt(lo):.3f}, {math.sqrt(hi):.3f}] x)',
                  f'{math.sqrt(ratio) * sig:.4g}', abs(math.sqrt(ratio) - 1.0),
                  math.sqrt(hi) - 1.0, lo <= ratio <= hi, eq)


def clamped_moments(sigma: float, q: float) -> tuple[float, float]:
    """
    Return ``(E[I^2], E[I^4])`` of a dark head's reading ``I = max(0, Q(sigma N))``.

    q = 0: ``sigma^2 / 2`` and ``3 sigma^4 / 2`` (half the normal's moments). q > 0: the sum
    over the bins k >= 1 of ``(k q)^p (Phi((k + 1/2) q / sigma) - Phi((k - 1/2) q / sigma))``
    to 12 sigma beyond zero (the rest below 1e-32 of it).
    """
    if q <= 0.0:
        return sigma * sigma / 2.0, 1.5 * sigma ** 4
    from scipy import stats
    k = np.arange(1, int(12.0 * sigma / q) + 3, dtype=float)
    p = stats.norm.cdf((k + 0.5) * q / sigma) - stats.norm.cdf((k - 0.5) * q / sigma)
    v = k * q
    return float(np.sum(v ** 2 * p)), float(np.sum(v ** 4 * p))


def _dark_heads(d: _Samples, sun: SunSensorConfig) -> Check:
    """Hold the dark heads' mean square reading to the clamped noise's."""
    dark = (d.ideal == 0.0) & ~d.edge
    x = d.reading[dark]
    name = f'sun sensor dark heads: mean reading^2 = E[max(0, Q(sigma N))^2] ({x.size} readings)'
    eq = 'I = max(0, Q(sigma N)) (ideal 0)'
    if not x.size:
        return not_judged(_check(name, 'dark readings', '0', 1.0, 0.0, False, eq),
                          'every head saw the Sun at every sample')
    if sun.noise == 0.0:
        worst = float(np.max(x))
        return _check(name + ', noise off', '0', f'{worst:.3e}', worst, 0.0, worst == 0.0, eq)
    m2, m4 = clamped_moments(sun.noise, sun.quantization)
    mean = float(np.mean(x * x))
    tol = _z() * math.sqrt(max(m4 - m2 * m2, 0.0) / x.size)
    return _check(name, f'{m2:.4g} +- {tol:.2g} (normal, {1 - ALPHA:.4f})', f'{mean:.4g}',
                  abs(mean - m2), tol, abs(mean - m2) <= tol, eq)


def _least_squares(d: _Samples) -> Check:
    """Hold the published vector to the normalised least squares of the published readings."""
    worst, ratio, judged = 0.0, 0.0, 0
    for k in np.flatnonzero(d.solvable & ~d.tied):
        s = d.seen[k]
        x = np.linalg.lstsq(d.normals[s], d.reading[k][s], rcond=None)[0]
        size = float(np.linalg.norm(x))
        if not size > 0.0:
            continue
        err = float(np.max(np.abs(x / size - d.s_meas[k])))
        tol = 64 * np.finfo(float).eps * d.heads / d.lam[k]
        judged += 1
        if err / tol > ratio:
            worst, ratio = err, err / tol
    name = 'sensors/sun = normalised least squares of sensors/sun_heads (seeing heads)'
    eq = 's = x / norm(x), x = (N^T N)^-1 N^T I'
    if not judged:
        return not_judged(_check(name, 'solvable samples', '0', 1.0, 0.0, False, eq),
                          'no sample had a solvable Sun vector')
    return _check(name, f'<= 64 eps heads / lambda_min ({judged} samples)', f'{worst:.3e}',
                  ratio, 1.0, ratio <= 1.0, eq)


def _zero_rule(d: _Samples) -> Check:
    """Hold the vector to zero exactly when none is solved, to a unit vector otherwise."""
    size = np.linalg.norm(d.s_meas, axis=1)
    zero = size == 0.0
    unit = np.abs(size - 1.0) <= 1e-12   # a normalised vector: |s| = 1 to rounding
    wrong = ~d.tied & ((d.solvable & ~unit) | (~d.solvable & ~zero))
    n = int(np.count_nonzero(wrong))
    judged = int(np.count_nonzero(~d.tied))
    none = int(np.count_nonzero(~d.solvable & ~d.tied))
    return _check(f'sensors/sun zero exactly when no vector is solved ({none} of {judged} '
                  'samples)', '0 samples wrong', f'{n} wrong', n, 0.0, n == 0,
                  f'zero if nu < {sun_sensor.NU_MIN:g}, < {sun_sensor.MIN_HEADS} heads or '
                  f'lambda_min < {sun_sensor.MIN_EIGENVALUE:g}')


def _vector_noise(d: _Samples, sun: SunSensorConfig) -> Check:
    """Hold the measured vector to its stated noise about the true one."""
    name = 'sensors/sun vs the true s_B: sum e^T C^+ e'
    eq = 'C = sigma_e^2/nu^2 P (N^T N)^-1 P'
    sig = math.sqrt(d.variance)
    clear = np.all(~d.seen | (d.ideal >= CLEAR_SIGMAS * sig + sun.quantization), axis=1)
    use = d.solvable & ~d.tied & clear
    if sun.noise == 0.0:
        worst, ratio, n = 0.0, 0.0, 0
        for k in np.flatnonzero(d.solvable & ~d.tied):
            a = d.normals[d.seen[k]]
            tol = (2.0 * float(np.linalg.norm(np.linalg.pinv(a), 2)) * sun.quantization / 2.0
                   * math.sqrt(len(a)) / d.nu[k] + 1e-12)   # 1e-12: the recorded attitude
            err = float(np.linalg.norm(d.s_meas[k] - d.s_true[k]))
            n += 1
            if err / tol > ratio:
                worst, ratio = err, err / tol
        return _check(f'{name}, noise off: norm(e) <= 2 norm(pinv N) (q/2) sqrt(m) / nu ({n} '
                      'samples)', '<= bound', f'{worst:.3e}', ratio, 1.0, ratio <= 1.0, eq)
    if sun.quantization > 2.0 * sun.noise:
        return not_judged(_check(name, 'q <= 2 sigma', f'q = {sun.quantization:.3g}', 1.0, 0.0,
                                 False, eq), 'the quantization is coarser than twice the noise')
    use &= sig <= FIRST_ORDER * d.nu * np.sqrt(np.maximum(d.lam, 0.0))
    total, n = 0.0, 0
    for k in np.flatnonzero(use):
        a = d.normals[d.seen[k]]
        s = d.s_true[k]
        p = np.eye(3) - np.outer(s, s)
        c = d.variance / d.nu[k] ** 2 * (p @ np.linalg.inv(a.T @ a) @ p)
        e = d.s_meas[k] - s
        total += float(e @ np.linalg.pinv(c, rcond=1e-10, hermitian=True) @ e)
        n += 1
    if n < MIN_SAMPLES:
        return not_judged(_check(name, f'>= {MIN_SAMPLES} samples', str(n), 1.0, 0.0, False,
                                 eq), f'only {n} samples lit clear of the clamp with '
                                      f'sigma_e / (nu sqrt(lambda_min)) <= {FIRST_ORDER:g}')
    lo, hi = _chi2(2 * n)
    ratio = total / (2 * n)
    return _check(f'{name} ({n} samples, 2 dof each)', f'1 (chi2 [{lo:.3f}, {hi:.3f}])',
                  f'{ratio:.4f}', abs(ratio - 1.0), max(hi - 1.0, 1.0 - lo), lo <= ratio <= hi,
                  eq)


# --- star tracker exclusions -----------------------------------------------------------------

def exclusion_geometry(ctx: SessionContext, st: StarTrackerConfig
                       ) -> tuple[NDArray[np.int64], NDArray[np.bool_], NDArray[np.bool_]]:
    """
    Return ``(stamps ns, dropped, tied)`` of the star tracker's due instants, recomputed.

    Due: the recorded samples at integrator steps that are multiples of the sensor's period
    (``t = 0, T, 2T, ...``). ``dropped``: inside an exclusion (module docstring); ``tied``:
    within :data:`TIE` rad of an exclusion's edge.
    """
    c = ctx.config
    every = c.steps_per_publish * int(round(st.period * c.publish_rate))
    states = environment_checks.states(ctx)
    b = np.array(st.boresight, dtype=float)
    ns_out, dropped, tied = [], [], []
    for i, t in enumerate(ctx.s.t):
        if int(round(float(t) / c.dt)) % every:
            continue
        e = states[i]
        r = np.array(e.s.r_N, dtype=float)
        radius = float(np.linalg.norm(r))
        nadir_B = np.array(quat.rotate_inverse(tuple(ctx.s.q_NB[i]), tuple(-r / radius)))
        sun_angle = math.acos(max(-1.0, min(1.0, float(b @ np.array(e.sun_B)))))
        limb = (math.acos(max(-1.0, min(1.0, float(b @ nadir_B))))
                - math.asin(R_EARTH / radius))
        lit = e.s.shadow < 1.0
        by_sun = st.sun_exclusion > 0.0 and lit
        by_earth = st.earth_exclusion > 0.0
        dropped.append((by_sun and sun_angle < st.sun_exclusion)
                       or (by_earth and limb < st.earth_exclusion))
        tied.append((by_sun and abs(sun_angle - st.sun_exclusion) < TIE)
                    or (by_earth and abs(limb - st.earth_exclusion) < TIE))
        ns_out.append(contract.time_ns(float(t)))
    return (np.array(ns_out, dtype=np.int64), np.array(dropped, dtype=bool),
            np.array(tied, dtype=bool))


def exclusion_checks(ctx: SessionContext, st: StarTrackerConfig) -> list[Check]:
    """Hold each due star tracker sample: published exactly when outside the exclusions."""
    ns, dropped, tied = exclusion_geometry(ctx, st)
    published = {n for n, _ in measured(ctx.rec, STAR_TOPIC)}
    due = {int(n) for n in ns}
    pub = np.array([int(n) in published for n in ns], dtype=bool)
    wrong = ~tied & (pub == dropped)
    off = len(published - due)
    n = int(np.count_nonzero(wrong)) + off
    return [_check(f'star tracker published exactly outside the exclusions ({len(ns)} due, '
                   f'{int(np.count_nonzero(dropped))} dropped, sun '
                   f'{math.degrees(st.sun_exclusion):g} deg, earth limb '
                   f'{math.degrees(st.earth_exclusion):g} deg)', '0 samples wrong',
                   f'{n} wrong ({off} off schedule, {int(np.count_nonzero(tied))} at an edge)', n,
                   0.0, n == 0, 'angle(b, s) < sun_exclusion (lit) or angle(b, nadir) - '
                   'asin(R/r) < earth_exclusion')]
