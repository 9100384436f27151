# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
The disturbance laws against closed forms, and facet drag and SRP against Basilisk.

Closed forms: the dipole torque m x B; the Vallado Table 8-4 density at its bases and within
its bands; a plate normal to the flow or the Sun, edge-on, turned away; a cube; an offset
plate; the SRP plate formula written out again here with numpy. The ``tools`` test runs
Basilisk's own effectors (bsk 2.12.1, in a Python named by ``ATTITUDE_SIM_BSK_PYTHON``, default
``/tmp/bsk-venv/bin/python``, or this one if it imports Basilisk) on one case of each.
"""

import importlib.util
import json
import math
import os
import pathlib
import subprocess
import sys

from attitude_sim.environment import disturbances as dist
import numpy as np
import pytest

TABLE = dist.VALLADO_TABLE_8_4
P1 = dist.SOLAR_PRESSURE_1AU


def unit(v):
    """Return v / |v| as a tuple."""
    v = np.asarray(v, dtype=float)
    return tuple(v / np.linalg.norm(v))


# --- residual magnetic dipole -------------------------------------------------------------

def test_dipole_torque_closed_forms():
    """M = m x B: b3 dipole in a b1 field: M along b2; |M| = m B if perpendicular; parallel 0."""
    b0 = 3.0e-5
    assert dist.magnetic_dipole_torque((0.0, 0.0, 2.0), (b0, 0.0, 0.0)) == (0.0, 2.0 * b0, 0.0)
    m, b = (0.3, -0.4, 0.0), (0.0, 0.0, b0)  # perpendicular: |M| = |m| |B|
    assert math.isclose(np.linalg.norm(dist.magnetic_dipole_torque(m, b)), 0.5 * b0, rel_tol=1e-15)
    parallel = tuple(x * 2.0 ** -15 for x in (1.0, 2.0, 3.0))  # 3e-5 T, the products exact
    assert dist.magnetic_dipole_torque((1.0, 2.0, 3.0), parallel) == (0.0, 0.0, 0.0)
    m, b = (0.1, -0.7, 0.25), (1.2e-5, -3.4e-5, 2.2e-5)
    np.testing.assert_allclose(dist.magnetic_dipole_torque(m, b), np.cross(m, b), rtol=1e-15)


# --- density ------------------------------------------------------------------------------

def test_density_at_the_bases_is_the_table():
    """At each base altitude the density is the table's nominal density, exactly."""
    for h0, rho0, _ in TABLE:
        assert dist.density(h0 * 1e3) == rho0
    assert TABLE[0] == (0.0, 1.225, 7.249) and TABLE[-1] == (1000.0, 3.019e-15, 268.00)
    assert len(TABLE) == 28
    rho_420 = 3.725e-12 * math.exp(-20.0 / 58.515)
    assert dist.density(420e3) == pytest.approx(rho_420, rel=1e-14)
    assert dist.density(1500e3) == pytest.approx(3.019e-15 * math.exp(-500.0 / 268.0), rel=1e-14)


def test_density_continuous_and_decreasing():
    """Each band is rho0 exp(-(h - h0)/H), decreasing; the bands join within the table's digits."""
    for (h0, rho0, scale), nxt in zip(TABLE, TABLE[1:] + ((1500.0, 0.0, 0.0),)):
        h = np.linspace(h0, nxt[0], 201)[:-1]
        rho = np.array([dist.density(x * 1e3) for x in h])
        np.testing.assert_allclose(rho, rho0 * np.exp(-(h - h0) / scale), rtol=1e-13)
        assert np.all(np.diff(rho) < 0.0)
        end = dist.density((nxt[0] - 1e-9) * 1e3)  # the band's value just below the next base
        assert end == pytest.approx(rho0 * math.exp(-(nxt[0] - h0) / scale), rel=1e-9)
    jumps = dict(zip((row[0] for row in TABLE[1:]), dist.band_jumps()))
    assert abs(jumps.pop(25.0)) < 1.5e-3
    assert max(abs(j) for j in jumps.values()) < 1e-4
    rho = np.array([dist.density(h) for h in np.arange(0.0, 1500e3, 100.0)])
    assert np.all(np.diff(rho) < 0.0)  # on a 100 m grid the density decreases everywhere


def test_density_refuses_what_the_table_does_not_hold():
    """Below 0 m or not finite: ValueError."""
    for bad in (-1.0, math.nan, math.inf):
        with pytest.raises(ValueError, match='altitude'):
            dist.density(bad)


# --- facet drag ---------------------------------------------------------------------------

RHO, SPEED = 3.0e-12, 7.6e3


def test_plate_normal_to_the_flow():
    """F = 1/2 rho v^2 Cd A against the motion; a plate turned away or edge-on: no force."""
    plate = dist.Plate(1.5, (1.0, 0.0, 0.0), drag_coefficient=2.2)
    force, torque = dist.facet_drag([plate], RHO, (SPEED, 0.0, 0.0))
    assert force == (-0.5 * RHO * SPEED ** 2 * 2.2 * 1.5, 0.0, 0.0)
    assert torque == (0.0, 0.0, 0.0)
    assert dist.facet_drag([plate], RHO, (-SPEED, 0.0, 0.0)) == ((0.0,) * 3, (0.0,) * 3)
    assert dist.facet_drag([plate], RHO, (0.0, SPEED, 0.0)) == ((0.0,) * 3, (0.0,) * 3)
    assert dist.facet_drag([plate], RHO, (0.0, 0.0, 0.0)) == ((0.0,) * 3, (0.0,) * 3)


def test_inclined_plate():
    """At angle a from the normal the force is cos(a) of the normal one, along -v_hat."""
    a = math.radians(35.0)
    v = (SPEED * math.cos(a), SPEED * math.sin(a), 0.0)
    force, _ = dist.facet_drag([dist.Plate(2.0, (1.0, 0.0, 0.0), drag_coefficient=2.0)], RHO, v)
    expect = -0.5 * RHO * SPEED ** 2 * 2.0 * 2.0 * math.cos(a) * np.asarray(v) / SPEED
    np.testing.assert_allclose(force, expect, rtol=1e-14)


def cube(side, at_faces, **optics):
    """Return the six faces of a cube of side ``side`` centred on the centre of mass."""
    plates = []
    for axis in range(3):
        for sign in (1.0, -1.0):
            n = [0.0, 0.0, 0.0]
            n[axis] = sign
            r = tuple(0.5 * side * x for x in n) if at_faces else (0.0, 0.0, 0.0)
            plates.append(dist.Plate(side * side, tuple(n), r, **optics))
    return plates


@pytest.mark.parametrize('at_faces', [False, True])
def test_cube_about_its_centre_has_no_torque(at_faces):
    """A cube centred on the centre of mass: no drag torque in any flow; force = its projection."""
    v = (3.0e3, -5.5e3, 4.1e3)
    force, torque = dist.facet_drag(cube(2.0, at_faces), RHO, v)
    speed = np.linalg.norm(v)
    scale = 0.5 * RHO * speed ** 2 * 2.2 * 4.0 * 1.0  # one face's force times the half side
    np.testing.assert_allclose(torque, 0.0, atol=1e-15 * scale)
    projected = 4.0 * np.abs(np.asarray(v)).sum() / speed  # sum of |cos| over the lit faces
    np.testing.assert_allclose(force, -0.5 * RHO * speed * 2.2 * projected * np.asarray(v),
                               rtol=1e-14)


def test_offset_plate_torque_is_r_cross_f():
    """One plate at r from the centre of mass: tau = r x F."""
    r = (0.4, -1.3, 0.8)
    plate = dist.Plate(0.7, unit((1.0, 1.0, 0.0)), r, drag_coefficient=2.4)
    force, torque = dist.facet_drag([plate], RHO, (SPEED, 2.0e3, -1.0e3))
    assert np.linalg.norm(force) > 0.0
    np.testing.assert_allclose(torque, np.cross(r, force), rtol=1e-14)


def test_air_relative_velocity():
    """The co-rotating air moves at omega_E x r; without co-rotation the air is at rest."""
    r, v = (7.0e6, 0.0, 0.0), (0.0, 7.5e3, 1.0e3)
    assert dist.air_relative_velocity_N(r, v) == (0.0, 7.5e3 - dist.OMEGA_EARTH * 7.0e6, 1.0e3)
    assert dist.air_relative_velocity_N(r, v, corotating=False) == v
    r = (1.0e6, 2.0e6, 6.0e6)
    np.testing.assert_allclose(dist.air_relative_velocity_N(r, v),
                               np.subtract(v, np.cross((0.0, 0.0, dist.OMEGA_EARTH), r)),
                               rtol=1e-15)


def test_plate_refuses_impossible_values():
    """A non-unit normal, a negative area, reflectivities summing above 1: ValueError."""
    with pytest.raises(ValueError, match='unit'):
        dist.Plate(1.0, (1.0, 1.0, 0.0))
    with pytest.raises(ValueError, match='area'):
        dist.Plate(-1.0, (1.0, 0.0, 0.0))
    with pytest.raises(ValueError, match='reflectivities'):
        dist.Plate(1.0, (1.0, 0.0, 0.0), specular=0.7, diffuse=0.4)


# --- facet SRP ----------------------------------------------------------------------------

def srp_formula(area, n, s_hat, rho_s, rho_d, pressure):
    """Return the plate model's force written out again, from the three fractions of light."""
    n, s_hat = np.asarray(n), np.asarray(s_hat)
    c = float(n @ s_hat)
    if c <= 0.0:
        return np.zeros(3)
    # the incident light split three ways (Wertz, Section 17.2): absorbed, it pushes along s_hat;
    # mirrored, incidence and reflection together push 2 c along n; diffused (Lambertian), it
    # pushes along s_hat and re-emits 2/3 along n
    absorbed = (1.0 - rho_s - rho_d) * s_hat
    specular = rho_s * 2.0 * c * n
    diffuse = rho_d * (s_hat + 2.0 / 3.0 * n)
    return -pressure * area * c * (absorbed + specular + diffuse)


def test_srp_absorbing_and_specular_plates_facing_the_sun():
    """Absorbing: F = P A along -s_hat; a mirror: 2 P A along -n; diffuse: (1 + 2/3) P A."""
    n, s = (0.0, 1.0, 0.0), (0.0, dist.AU, 0.0)
    force, torque = dist.facet_srp([dist.Plate(3.0, n)], s)
    assert force == (0.0, -P1 * 3.0, 0.0) and torque == (0.0, 0.0, 0.0)
    force, _ = dist.facet_srp([dist.Plate(3.0, n, specular=1.0)], s)
    assert force == (0.0, -2.0 * P1 * 3.0, 0.0)
    force, _ = dist.facet_srp([dist.Plate(3.0, n, diffuse=1.0)], s)
    assert force == pytest.approx((0.0, -(1.0 + 2.0 / 3.0) * P1 * 3.0, 0.0), rel=1e-15)


def test_srp_mirror_pushes_along_its_normal():
    """A mirror lit at 50 deg: F = 2 P A cos^2 along -n, not along -s_hat."""
    t = math.radians(50.0)
    s_hat = (math.sin(t), math.cos(t), 0.0)
    force, _ = dist.facet_srp([dist.Plate(1.0, (0.0, 1.0, 0.0), specular=1.0)],
                              tuple(dist.AU * x for x in s_hat))
    np.testing.assert_allclose(force, (0.0, -2.0 * P1 * math.cos(t) ** 2, 0.0), atol=1e-22)


@pytest.mark.parametrize('rho_s,rho_d', [(0.0, 0.0), (0.9, 0.1), (0.3, 0.5), (0.0, 0.8)])
def test_srp_inclined_plates_against_the_formula(rho_s, rho_d):
    """Plates at several angles (some turned away) against the formula written out here."""
    s_hat = unit((0.3, 0.8, -0.5))
    d = 1.3 * dist.AU
    rng = np.random.default_rng(7)
    plates = [dist.Plate(float(rng.uniform(0.1, 4.0)), unit(rng.normal(size=3)),
                         tuple(rng.normal(size=3)), specular=rho_s, diffuse=rho_d)
              for _ in range(8)]
    force, torque = dist.facet_srp(plates, tuple(d * x for x in s_hat), nu=0.6)
    pressure = 0.6 * P1 / 1.3 ** 2
    each = [srp_formula(p.area, p.normal_B, s_hat, rho_s, rho_d, pressure) for p in plates]
    assert sum(np.any(f != 0.0) for f in each) not in (0, len(plates))  # lit and unlit plates
    np.testing.assert_allclose(force, np.sum(each, axis=0), rtol=1e-13)
    np.testing.assert_allclose(torque, np.sum([np.cross(p.r_B, f)
                                               for p, f in zip(plates, each)], axis=0),
                               rtol=1e-12)


def test_srp_shadow_and_distance():
    """No force at nu = 0; nu scales linearly; the pressure falls as 1/d^2; unlit side: 0."""
    plates = cube(1.0, True, specular=0.4, diffuse=0.2)
    s_hat = unit((1.0, -2.0, 0.5))

    def at(d_au, nu=1.0):
        return np.array(dist.facet_srp(plates, tuple(d_au * dist.AU * x for x in s_hat), nu))

    assert np.all(at(1.0, 0.0) == 0.0)
    np.testing.assert_allclose(at(1.0, 0.25), 0.25 * at(1.0), rtol=1e-15)
    np.testing.assert_allclose(at(2.0), at(1.0) / 4.0, rtol=1e-14)
    np.testing.assert_allclose(at(0.7), at(1.0) / 0.49, rtol=1e-14)
    back = dist.Plate(1.0, tuple(-x for x in s_hat))
    assert dist.facet_srp([back], tuple(dist.AU * x for x in s_hat)) == ((0.0,) * 3, (0.0,) * 3)
    with pytest.raises(ValueError, match='nu'):
        dist.facet_srp(plates, (dist.AU, 0.0, 0.0), nu=1.5)


# --- Basilisk -----------------------------------------------------------------------------

FIXTURE = pathlib.Path(__file__).resolve().parents[1] / 'fixtures' / 'basilisk_facets.py'


def basilisk_python():
    """Return a Python that imports Basilisk, or None."""
    if importlib.util.find_spec('Basilisk') is not None:
        return sys.executable
    exe = os.environ.get('ATTITUDE_SIM_BSK_PYTHON', '/tmp/bsk-venv/bin/python')
    if pathlib.Path(exe).exists() and subprocess.run(
            [exe, '-c', 'import Basilisk.simulation.facetSRPDynamicEffector'],
            capture_output=True, timeout=60).returncode == 0:
        return exe
    return None


@pytest.mark.tools
def test_facets_match_basilisk():
    """One facet-drag and one facet-SRP case against Basilisk's effectors (bsk 2.12.1)."""
    exe = basilisk_python()
    if exe is None:
        pytest.skip('Basilisk (bsk) is not importable here nor in $ATTITUDE_SIM_BSK_PYTHON '
                    '(default /tmp/bsk-venv/bin/python): pip install --no-deps bsk==2.12.1 '
                    'numpy matplotlib colorama tqdm')
    rng = np.random.default_rng(11)
    drag = [dist.Plate(float(rng.uniform(0.2, 3.0)), unit(rng.normal(size=3)),
                       tuple(rng.normal(size=3)), drag_coefficient=float(rng.uniform(2.0, 2.6)))
            for _ in range(6)]
    srp = [dist.Plate(float(rng.uniform(0.2, 3.0)), unit(rng.normal(size=3)),
                      tuple(rng.normal(size=3)), specular=s, diffuse=d)
           for s, d in ((0.9, 0.1), (0.0, 0.0), (0.3, 0.5), (0.5, 0.2), (1.0, 0.0), (0.0, 1.0))]
    case = {
        'sigma_BN': [0.1, -0.2, 0.3], 'r_BN_N': [6.9e6, 1.2e6, -0.4e6],
        'v_BN_N': [-0.9e3, 7.2e3, 2.1e3], 'density': 3.1e-12,
        'r_SN_N': [1.2e11, -0.8e11, 0.3e11], 'illumination': 0.7,
        'drag': [[p.area, p.drag_coefficient, list(p.normal_B), list(p.r_B)] for p in drag],
        'srp': [[p.area, list(p.normal_B), list(p.r_B), p.diffuse, p.specular] for p in srp],
    }
    run = subprocess.run([exe, str(FIXTURE)], input=json.dumps(case), capture_output=True,
                         text=True, timeout=120)
    assert run.returncode == 0, run.stderr[-2000:]
    bsk = json.loads(run.stdout)
    c_bn = np.array(bsk['C_BN'])
    v_B = tuple(c_bn @ np.array(case['v_BN_N']))
    s_B = tuple(c_bn @ (np.array(case['r_SN_N']) - np.array(case['r_BN_N'])))
    ours = {'drag': dist.facet_drag(drag, case['density'], v_B),
            'srp': dist.facet_srp(srp, s_B, case['illumination'],
                                  pressure_1au=1368.0 / 299792458.0)}  # Basilisk's constants
    for name in ('drag', 'srp'):
        for mine, theirs in zip(ours[name], bsk[name]):
            assert np.linalg.norm(theirs) > 0.0
            err = np.linalg.norm(np.subtract(mine, theirs)) / np.linalg.norm(theirs)
            print(f'{name}: |ours - Basilisk| / |Basilisk| = {err:.2e}')
            assert err < 1e-12, (name, mine, theirs)
