# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
Sensor error models: rate gyro, star tracker, wheel speed sensor (friction: :mod:`torques`).

ROS-free; SI units (rad, s, N m). Every random stream is a numpy ``Generator`` made by
:func:`stream` from one seed and the stream's name, so that streams are independent and
enabling one sensor does not change another's noise.

Gyro (IEEE Std 952-1997, Annex B/C; Farrenkopf, "Analytic steady-state accuracy solutions for
two common spacecraft attitude estimators", J. Guidance Control 1(4), 1978). Continuous model,
per axis::

    omega_meas(t) = omega(t) + beta(t) + eta_v(t),    d beta/dt = eta_u(t)

with ``eta_v``, ``eta_u`` white, spectral densities ``sigma_v^2`` (ARW, rad/s^(1/2)) and
``sigma_u^2`` (RRW, rad/s^(3/2)). A gyro that outputs the mean rate over its sample period
``T`` has the exact discrete form used to simulate gyros for attitude estimators (Crassidis &
Junkins, *Optimal Estimation of Dynamic Systems*, 2nd ed. 2012, attitude-estimation chapter;
Markley & Crassidis, *Fundamentals of Spacecraft Attitude Determination and Control* 2014,
gyro models)::

    beta_{k+1} = beta_k + sigma_u T^(1/2) N_u
    omega_meas_{k+1} = omega_{k+1} + (beta_k + beta_{k+1}) / 2
                       + (sigma_v^2 / T + sigma_u^2 T / 12)^(1/2) N_v

``N_u``, ``N_v`` independent standard normal: the trapezoid and the ``T/12`` term are the mean
and the variance of the bias's Brownian bridge over the period, so the noise samples have
exactly the interval means' joint distribution and the Allan variance of ``omega_meas - omega``
is exactly ``sigma_v^2 / tau + sigma_u^2 tau / 3`` at every ``tau = n T`` (IEEE 952 Annex C,
tested). Scale factor ``s`` and small-angle misalignment ``theta`` (rotation vector of the gyro
axes relative to the body axes) act on the true rate first: ``(I + diag(s)) (I - [theta x])
omega``; quantization rounds the output to multiples of ``q`` (a rounding error of variance
``q^2 / 12``).

Star tracker: ``q_meas = q_NB (x) exp(dtheta / 2)`` with ``dtheta`` (body axes) of 1-sigma
``noise_cross`` along the two axes perpendicular to the boresight and ``noise_about`` about it.
"""

import math
import zlib

from attitude_sim.kinematics import quaternion as quat
import numpy as np


def stream(seed, name):
    """
    Return the random stream ``name`` of ``seed``: ``Generator(PCG64(SeedSequence(seed, key)))``.

    The spawn key is the CRC-32 of the name, so each stream depends only on (seed, name).
    """
    ss = np.random.SeedSequence(entropy=int(seed), spawn_key=(zlib.crc32(name.encode()),))
    return np.random.Generator(np.random.PCG64(ss))


def quantize(x, q):
    """Round ``x`` to a multiple of ``q`` (q <= 0: unchanged)."""
    if q <= 0.0:
        return float(x)
    return float(q * round(x / q))


def allan_variance_model(arw, rrw, tau):
    """IEEE 952 Allan variance ``arw^2 / tau + rrw^2 tau / 3`` (rad^2/s^2) at tau (s)."""
    tau = np.asarray(tau, dtype=float)
    return arw * arw / tau + rrw * rrw * tau / 3.0


def allan_variance(x, n):
    """
    Non-overlapping Allan variance of samples ``x`` (1-d) at cluster size ``n``.

    ``1 / (2 M) sum (xbar_{j+1} - xbar_j)^2`` over the ``K = len(x) // n`` cluster means,
    ``M = K - 1``. Returns (avar, M).
    """
    x = np.asarray(x, dtype=float)
    k = len(x) // n
    means = x[:k * n].reshape(k, n).mean(axis=1)
    d = np.diff(means)
    return float(np.mean(d * d) / 2.0) if len(d) else float('nan'), len(d)


def allan_discrete(arw, rrw, period, n, white_extra=0.0):
    """
    Covariance of the cluster differences of the discrete gyro model at cluster size ``n``.

    The differences ``D_j`` of consecutive cluster means are stationary and correlated only
    with their neighbours: returns ``(c0, c1)`` = ``(Var D_j, Cov(D_j, D_{j+1}))``, so that the
    expected Allan variance is ``c0 / 2``. ``white_extra`` is an extra white variance per
    sample (quantization: ``q^2 / 12``). Computed from the model's weights, not sampled.
    """
    white = arw * arw / period + rrw * rrw * period / 12.0 + white_extra
    c0 = 2.0 * white / n
    c1 = -white / n
    qv = rrw * rrw * period  # variance of one bias increment
    if qv > 0.0:
        # sample k (1-based) holds (beta_{k-1} + beta_k) / 2: weight of increment e_i is
        # 1 (i < k), 1/2 (i = k), 0 (i > k)
        i = np.arange(1, 3 * n + 1, dtype=float)

        def cluster(j):
            # mean weight over the samples k = lo..hi of cluster j
            lo, hi = j * n + 1, (j + 1) * n
            above = np.maximum(0.0, hi - np.maximum(i, lo - 1))
            inside = (i >= lo) & (i <= hi)
            return (above + 0.5 * inside) / n
        w0 = cluster(1) - cluster(0)
        w1 = cluster(2) - cluster(1)
        c0 += qv * float(w0 @ w0)
        c1 += qv * float(w0 @ w1)
    return c0, c1


def allan_edf(c0, c1, m):
    """
    Equivalent degrees of freedom of the Allan variance estimate from ``m`` differences.

    Satterthwaite: ``edf = tr(C)^2 / tr(C^2)`` for the tridiagonal Toeplitz covariance C of
    the differences (``c0`` diagonal, ``c1`` off-diagonal).
    """
    tr = m * c0
    tr2 = m * c0 * c0 + 2.0 * (m - 1) * c1 * c1
    return tr * tr / tr2


def error_matrix(scale_factor, misalignment):
    """Return ``(I + diag s)(I - [theta x])`` (rows): a sensor's scale-factor and misalignment."""
    s = [1.0 + float(x) for x in scale_factor]
    tx, ty, tz = (float(x) for x in misalignment)
    m = ((1.0, tz, -ty), (-tz, 1.0, tx), (ty, -tx, 1.0))  # I - [theta x]
    return tuple(tuple(s[i] * m[i][k] for k in range(3)) for i in range(3))


class Gyro:
    """
    Three-axis rate gyro (module doc): ``measure(omega_BN_B)`` once per sample period.

    ``period`` s; ``arw`` rad/s^(1/2); ``rrw`` rad/s^(3/2); ``bias`` (3, rad/s) the initial
    bias; ``scale_factor`` (3, dimensionless); ``misalignment`` (3, rad, small angles);
    ``quantization`` rad/s; ``rng`` a numpy Generator.
    """

    def __init__(self, period, arw, rrw, bias, scale_factor, misalignment, quantization, rng):
        self.period = float(period)
        self.arw = float(arw)
        self.rrw = float(rrw)
        self.bias0 = tuple(float(b) for b in bias)
        self.quantization = float(quantization)
        self.rng = rng
        self.matrix = error_matrix(scale_factor, misalignment)
        self.sigma_white = math.sqrt(self.arw ** 2 / self.period
                                     + self.rrw ** 2 * self.period / 12.0)
        self.sigma_walk = self.rrw * math.sqrt(self.period)
        self.variance = self.sigma_white ** 2 + self.quantization ** 2 / 12.0
        self.bias = self.bias0

    def reset(self):
        """Back to the initial bias (the random stream goes on)."""
        self.bias = self.bias0

    def ideal(self, omega_BN_B):
        """Scale factor and misalignment applied to the true rate (no noise), rad/s."""
        m = self.matrix
        w = omega_BN_B
        return tuple(m[i][0] * w[0] + m[i][1] * w[1] + m[i][2] * w[2] for i in range(3))

    def measure(self, omega_BN_B):
        """One output sample (rad/s, gyro = body axes) for the true rate at its instant."""
        walk = self.rng.standard_normal(3)
        white = self.rng.standard_normal(3)
        old = self.bias
        new = tuple(old[i] + self.sigma_walk * float(walk[i]) for i in range(3))
        self.bias = new
        w = self.ideal(omega_BN_B)
        q = self.quantization
        return tuple(quantize(w[i] + 0.5 * (old[i] + new[i]) + self.sigma_white * float(white[i]),
                              q) for i in range(3))


def boresight_axes(boresight):
    """Return unit vectors ``(e1, e2, b)`` (body): two across the boresight, the boresight."""
    b = np.asarray(boresight, dtype=float)
    b = b / np.linalg.norm(b)
    trial = np.eye(3)[int(np.argmin(np.abs(b)))]
    e1 = np.cross(b, trial)
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(b, e1)
    return tuple(float(x) for x in e1), tuple(float(x) for x in e2), tuple(float(x) for x in b)


class StarTracker:
    """Star tracker (module doc): ``measure(q_NB)`` returns the measured q_NB (w >= 0)."""

    def __init__(self, boresight, noise_cross, noise_about, rng):
        self.axes = boresight_axes(boresight)
        self.noise_cross = float(noise_cross)
        self.noise_about = float(noise_about)
        self.rng = rng

    def measure(self, q_NB):
        """Measured attitude: the truth times the error rotation exp(dtheta / 2)."""
        n = self.rng.standard_normal(3)
        e1, e2, b = self.axes
        s = (self.noise_cross * float(n[0]), self.noise_cross * float(n[1]),
             self.noise_about * float(n[2]))
        d = tuple(s[0] * e1[i] + s[1] * e2[i] + s[2] * b[i] for i in range(3))
        return quat.canonical(quat.multiply(q_NB, quat.from_rotation_vector(d)))


class WheelSpeedSensor:
    """Wheel speed (tachometer): ``Omega + noise N``, rounded to ``quantization`` (rad/s)."""

    def __init__(self, n_wheels, noise, quantization, rng):
        self.n = int(n_wheels)
        self.noise = float(noise)
        self.quantization = float(quantization)
        self.rng = rng

    def measure(self, speeds):
        """Measured speeds relative to the body, rad/s."""
        e = self.rng.standard_normal(self.n)
        return tuple(quantize(speeds[i] + self.noise * float(e[i]), self.quantization)
                     for i in range(self.n))
