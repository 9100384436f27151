# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
Draw one case's dispersed parameters: a function of (seed, case index, parameter name) only.

Each dispersion has its own random stream, ``numpy.random.SeedSequence([seed, i, crc32(name)])``
(PCG64), so that case i's values do not depend on which worker runs it, in which order, or on
how many cases the campaign has; and adding a dispersion leaves the others' draws unchanged.

- ``normal``: mean (default: the base value) + sigma * N(0, 1), per axis for vectors. For
  ``inertia`` each product of inertia is drawn once and mirrored (J stays symmetric).
- ``uniform``: U(low, high) per axis.
- ``list``: one of the values, uniformly at random (``mode: random``) or ``values[i % n]``
  (``mode: cycle``).
- ``rotation`` (``initial.quaternion``): q = q_base * q(delta), delta a rotation vector in body
  axes. One ``sigma_deg``: an axis uniform on the sphere and an angle |N(0, sigma)| (so that the
  RMS rotation angle is sigma); three values: delta_k ~ N(0, sigma_k) about body axis k.
"""

from __future__ import annotations

import math
from typing import Any, TYPE_CHECKING
import zlib

from attitude_sim.kinematics import quaternion as quat
import numpy as np

if TYPE_CHECKING:
    from attitude_sim.campaign.spec import CampaignSpec, Dispersion


def rng_for(seed: int, case: int, name: str) -> np.random.Generator:
    """Return the random generator of one (seed, case, dispersion name)."""
    return np.random.Generator(np.random.PCG64(
        np.random.SeedSequence([int(seed), int(case), zlib.crc32(name.encode())])))


def _draw_one(d: Dispersion, rng: np.random.Generator, case: int
              ) -> tuple[object, dict[str, float]]:
    """Return (value for the parameter, {column: drawn number})."""
    name = d['name']
    if d['kind'] == 'normal':
        mean, sigma = np.array(d['mean']), np.array(d['sigma'])
        z = rng.standard_normal(len(sigma))
        if d['param'] == 'inertia':
            z = z.reshape(3, 3)
            z = np.triu(z) + np.triu(z, 1).T
            z = z.ravel()
        v = mean + sigma * z
        cols = {f'{name}[{k}]' if d['vector'] else name: float(v[k])
                for k in range(len(v)) if sigma[k] != 0.0
                and not (d['param'] == 'inertia' and k in (3, 6, 7))}
    elif d['kind'] == 'uniform':
        lo, hi = np.array(d['low']), np.array(d['high'])
        v = lo + (hi - lo) * rng.random(len(lo))
        cols = {f'{name}[{k}]' if d['vector'] else name: float(v[k])
                for k in range(len(v)) if hi[k] != lo[k]}
    elif d['kind'] == 'list':
        n = len(d['values'])
        k = case % n if d['mode'] == 'cycle' else int(rng.integers(n))
        value = d['values'][k]
        if isinstance(value, (int, float)) and not isinstance(value, bool):
            return value, {name: float(value)}
        return value, {f'{name}#': float(k)}
    else:  # rotation
        sigma = np.radians(d['sigma_deg'])
        if len(sigma) == 1:
            axis = rng.standard_normal(3)
            axis /= np.linalg.norm(axis)
            delta = axis * abs(sigma[0] * rng.standard_normal())
        else:
            delta = sigma * rng.standard_normal(3)
        q = quat.canonical(quat.multiply(tuple(d['base']),
                                         quat.from_rotation_vector(tuple(delta))))
        deg = np.degrees(delta)
        cols = {f'{name}.angle_deg': float(math.degrees(np.linalg.norm(delta)))}
        cols.update({f'{name}.rot_{a}_deg': float(x) for a, x in zip('xyz', deg)})
        return [float(x) for x in q], cols
    return ([float(x) for x in v] if d['vector'] else float(v[0])), cols


def draw_case(spec: CampaignSpec, case: int
              ) -> tuple[dict[str, Any], dict[str, Any], dict[str, float]]:
    """
    Draw case ``case`` of a resolved campaign spec.

    Returns ``(node_parameters, fsw_parameters, columns)``: the node's full parameter set (base
    scenario + overrides + draws), the FSW's parameters, and the drawn numbers as table columns.
    """
    node = dict(spec['base'])
    fsw = dict(spec['fsw']['parameters'])
    columns: dict[str, float] = {}
    for d in spec['dispersions']:
        value, cols = _draw_one(d, rng_for(spec['seed'], case, d['name']), case)
        (fsw if d['target'] == 'fsw' else node)[d['param']] = value
        columns.update(cols)
    return node, fsw, columns
