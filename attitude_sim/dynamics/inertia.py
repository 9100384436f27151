# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
Inertia matrices: validation (Problem 6.2), principal axes (6.31)-(6.36), parallel axes (6.26).

Inertia matrices are 3x3 (kg m^2) about the centre of mass in body axes, given as a sequence of
rows or a flat row-major sequence of 9 numbers.
"""

import numpy as np


class InertiaError(ValueError):
    """An inertia matrix that no rigid body can have; the message names the violated rule."""


def as_matrix(inertia):
    """Return a float 3x3 numpy array from 9 row-major numbers or 3 rows."""
    a = np.asarray(inertia, dtype=float)
    if a.shape == (9,):
        a = a.reshape(3, 3)
    if a.shape != (3, 3):
        raise InertiaError(f'inertia must have 9 elements (3x3), got shape {a.shape}')
    return a


def validate(inertia, *, rtol=1e-9):
    """
    Check that J can be a rigid body's inertia; return it as a 3x3 array.

    Rules, in the order checked (Wie Problem 6.2): finite; symmetric ``J = J^T`` (to ``rtol``
    of the largest element); positive definite (all eigenvalues > 0); triangle inequalities
    ``J11 + J22 >= J33`` and cyclic, for the principal moments (equality allowed: a flat plate).
    Raises InertiaError with the violated rule.
    """
    j = as_matrix(inertia)
    if not np.all(np.isfinite(j)):
        raise InertiaError('inertia must be finite (no NaN/Inf)')
    scale = float(np.max(np.abs(j)))
    if scale == 0.0:
        raise InertiaError('inertia must be positive definite (it is all zeros)')
    asym = float(np.max(np.abs(j - j.T)))
    if asym > rtol * scale:
        raise InertiaError(f'inertia must be symmetric (J = J^T); largest |J - J^T| is {asym:g}')
    eig = np.linalg.eigvalsh(0.5 * (j + j.T))
    if eig[0] <= 0.0:
        raise InertiaError(
            f'inertia must be positive definite; smallest eigenvalue is {eig[0]:g} kg m^2')
    j1, j2, j3 = eig
    tol = rtol * scale
    for a, b, c, name in ((j1, j2, j3, 'J1 + J2 >= J3'), (j2, j3, j1, 'J2 + J3 >= J1'),
                          (j3, j1, j2, 'J3 + J1 >= J2')):
        if a + b < c - tol:
            raise InertiaError(
                f'inertia violates the triangle inequality {name} of the principal moments '
                f'({a:g} + {b:g} < {c:g}; Wie Problem 6.2)')
    diag = np.diag(j)
    for (a, b, c), name in (((0, 1, 2), 'J11 + J22 >= J33'), ((1, 2, 0), 'J22 + J33 >= J11'),
                            ((2, 0, 1), 'J33 + J11 >= J22')):
        if diag[a] + diag[b] < diag[c] - tol:
            raise InertiaError(f'inertia violates the triangle inequality {name} (Problem 6.2)')
    return j


def principal_axes(inertia):
    """
    Principal moments and the DCM ``C = C^{B'/B}`` of (6.31)-(6.36).

    Ordering: moments ascending (``J1 <= J2 <= J3``: minor, intermediate, major). Row i of C is
    the unit eigenvector e_i (components in B) of moment J_i, so ``C J C^T = diag(J1, J2, J3)``
    (6.36). Sign convention: each row's largest-magnitude component is positive, and if that
    leaves ``det C = -1`` the third row is negated so that C is a proper rotation.
    For the 6.3 example this gives the book's C.
    """
    j = validate(inertia)
    moments, vecs = np.linalg.eigh(j)
    c = vecs.T.copy()
    for i in range(3):
        k = int(np.argmax(np.abs(c[i])))
        if c[i, k] < 0.0:
            c[i] = -c[i]
    if np.linalg.det(c) < 0.0:
        c[2] = -c[2]
    return moments, c


def parallel_axis(inertia_cm, mass, r_c):
    """
    Inertia about a point O from the one about the centre of mass (6.26).

    ``J' = J + m (|r_c|^2 I - r_c r_c^T)``, with ``r_c`` (m) the centre of mass seen from O.
    """
    j = as_matrix(inertia_cm)
    r = np.asarray(r_c, dtype=float)
    return j + mass * (float(r @ r) * np.eye(3) - np.outer(r, r))
