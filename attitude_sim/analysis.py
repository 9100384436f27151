# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
Measuring simulated time series: frequencies, growth rates, amplitudes (numpy/scipy only).

Used by the tests and by the offline checker to compare a simulation with the book's roots.
"""

import numpy as np
from scipy import optimize


def dominant_frequency(t, x):
    """
    Angular frequency (rad/s) of the strongest oscillation in a uniformly sampled series.

    FFT peak (zero-padded, Hann window) refined by a least-squares fit of
    ``a sin(w t) + b cos(w t) + c``; accuracy limited by the fit, not by the bin width.
    """
    t = np.asarray(t, dtype=float)
    x = np.asarray(x, dtype=float) - np.mean(x)
    dt = t[1] - t[0]
    n = 8 * len(x)
    spec = np.abs(np.fft.rfft(x * np.hanning(len(x)), n))
    spec[0] = 0.0
    k = int(np.argmax(spec))
    w0 = 2.0 * np.pi * k / (n * dt)
    return fit_sinusoid(t, x, w0)[0]


def fit_sinusoid(t, x, w0):
    """Least-squares ``x ~ a sin(w t) + b cos(w t) + c`` from a first guess w0: (w, amplitude)."""
    t = np.asarray(t, dtype=float)
    x = np.asarray(x, dtype=float)

    def resid(p):
        w, a, b, c = p
        return a * np.sin(w * t) + b * np.cos(w * t) + c - x

    a0 = 2.0 * np.std(x)
    sol = optimize.least_squares(resid, [w0, a0, 0.0, 0.0], x_scale='jac')
    w, a, b, _ = sol.x
    return abs(w), float(np.hypot(a, b))


def fit_two_tone(t, z, w_guess):
    """
    Fit ``z(t) = c + sum_k A_k exp(i w_k t + i p_k)`` (complex series, two tones).

    Returns ``[(w_k, |A_k|), ...]`` for the tones in ``w_guess`` order; used for the
    epicycloid of (6.104), where ``theta1 + i theta2`` is a sum of two rotating phasors.
    """
    t = np.asarray(t, dtype=float)
    z = np.asarray(z, dtype=complex)

    def model(p):
        out = np.full(t.shape, p[0] + 1j * p[1])
        for k in range(len(w_guess)):
            w, a, b = p[2 + 3 * k: 5 + 3 * k]
            out = out + (a + 1j * b) * np.exp(1j * w * t)
        return out

    def resid(p):
        d = model(p) - z
        return np.concatenate([d.real, d.imag])

    p0 = [0.0, 0.0]
    for w in w_guess:
        ph = np.exp(-1j * w * t)
        amp = np.mean((z - np.mean(z)) * ph)
        p0 += [w, amp.real, amp.imag]
    sol = optimize.least_squares(resid, p0, x_scale='jac')
    out = []
    for k in range(len(w_guess)):
        w, a, b = sol.x[2 + 3 * k: 5 + 3 * k]
        out.append((float(w), float(np.hypot(a, b))))
    return out


def growth_rate(t, x):
    """Exponential growth rate (1/s): slope of ``log|x|`` fitted over the series."""
    t = np.asarray(t, dtype=float)
    y = np.log(np.abs(np.asarray(x, dtype=float)))
    return float(np.polyfit(t, y, 1)[0])


def relative_drift(values):
    """Largest ``|v - v0| / |v0|`` over a series (or its absolute value if v0 == 0)."""
    v = np.asarray(values, dtype=float)
    scale = np.max(np.abs(v[0])) if np.ndim(v[0]) else abs(v[0])
    d = np.max(np.abs(v - v[0]))
    return float(d / scale) if scale > 0 else float(d)


def lvlh_linearization(model, orbit, state_extra=(), tau=None, eps=1e-6, dt=None, t0=0.0):
    """
    Eigenvalues (1/s) of the attitude motion linearised about the LVLH-aligned equilibrium.

    Independent of the book's linear equations: the nonlinear ``model`` is propagated with RK4
    over ``tau`` (default 1/20 orbit) from states perturbed by ``eps`` in the coordinates
    (rotation vector of ``q_AB``, ``omega^{B/A}`` in B); the finite-difference transition
    matrix Phi gives ``lambda = log(eig Phi) / tau``. The linear system in LVLH is
    time-invariant, so these are the roots of (6.157), (6.167) or (6.174)-(6.176).
    ``state_extra`` is the rest of the state (wheel momenta and angles), held at its value.
    Frequencies must satisfy ``|Im lambda| tau < pi`` (the logarithm's branch): pass a shorter
    ``tau`` for fast modes such as the nutation of a bias-momentum gyrostat.
    """
    from attitude_sim.dynamics import integrators
    from attitude_sim.dynamics.state import OMEGA_BN_B, Q_NB
    from attitude_sim.kinematics import quaternion as quat

    n = orbit.rate
    tau = (orbit.period / 20.0) if tau is None else tau
    dt = tau / 200.0 if dt is None else dt
    steps = int(round(tau / dt))
    tau = steps * dt
    w_AN_A = orbit.omega_AN_A()

    def to_state(x, t):
        q_AB = quat.from_rotation_vector(x[:3])
        w_AN_B = quat.rotate_inverse(q_AB, w_AN_A)
        q_NB = quat.multiply(orbit.q_NA(t), q_AB)
        return list(q_NB) + [x[3 + i] + w_AN_B[i] for i in range(3)] + list(state_extra)

    def from_state(y, t):
        q_AB = quat.multiply(quat.conjugate(orbit.q_NA(t)), y[Q_NB])
        w_AN_B = quat.rotate_inverse(q_AB, w_AN_A)
        w = y[OMEGA_BN_B]
        return np.array(list(quat.to_rotation_vector(q_AB)) + [w[i] - w_AN_B[i] for i in range(3)])

    def propagate(x):
        _, y = integrators.rk4(model.rhs, t0, to_state(x, t0), dt, steps)
        return from_state(y, t0 + tau)

    phi = np.zeros((6, 6))
    for j in range(6):
        dx = np.zeros(6)
        dx[j] = eps if j < 3 else eps * n
        phi[:, j] = (propagate(dx) - propagate(-dx)) / (2.0 * dx[j])
    return np.log(np.linalg.eigvals(phi).astype(complex)) / tau


def dominant_frequencies(t, x, k=2, min_separation=None):
    """
    Return the ``k`` strongest angular frequencies (rad/s, ascending) of a sampled series.

    Peaks of a zero-padded Hann-windowed FFT (at least ``min_separation`` rad/s apart, default
    four bins of the unpadded transform), refined jointly by a least-squares fit of
    ``c + sum_j a_j sin(w_j t) + b_j cos(w_j t)``.
    """
    t = np.asarray(t, dtype=float)
    x = np.asarray(x, dtype=float) - np.mean(x)
    dt = t[1] - t[0]
    npad = 8 * len(x)
    spec = np.abs(np.fft.rfft(x * np.hanning(len(x)), npad))
    w = 2.0 * np.pi * np.fft.rfftfreq(npad, dt)
    sep = 4.0 * 2.0 * np.pi / (len(x) * dt) if min_separation is None else min_separation
    peaks = [i for i in range(1, len(spec) - 1) if spec[i] >= spec[i - 1] and
             spec[i] >= spec[i + 1]]
    peaks.sort(key=lambda i: -spec[i])
    chosen = []
    for i in peaks:
        if all(abs(w[i] - w[j]) >= sep for j in chosen):
            chosen.append(i)
        if len(chosen) == k:
            break
    guess = [w[i] for i in chosen]

    def resid(p):
        out = np.full(t.shape, p[0])
        for j in range(len(guess)):
            wj, a, b = p[1 + 3 * j: 4 + 3 * j]
            out = out + a * np.sin(wj * t) + b * np.cos(wj * t)
        return out - x

    p0 = [0.0]
    for g in guess:
        p0 += [g, np.std(x), 0.0]
    sol = optimize.least_squares(resid, p0, x_scale='jac')
    return sorted(abs(sol.x[1 + 3 * j]) for j in range(len(guess)))
