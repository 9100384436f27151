# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""The sun sensor and the star tracker's exclusions in the engine, against closed forms."""

import math

from attitude_sim import config as cfg
from attitude_sim.engine import Simulator
from attitude_sim.environment.model import Environment
from attitude_sim.kinematics import quaternion as quat
from attitude_sim.orbit.circular import R_EARTH
import numpy as np
import pytest

EPOCH = '2026-03-20T12:00:00Z'
EPS = np.finfo(float).eps
RIGID = {'inertia': [100.0, 0.0, 0.0, 0.0, 120.0, 0.0, 0.0, 0.0, 80.0],
         'gravity_gradient': False, 'initial.rate_frame': 'eci', 'initial.frame': 'eci',
         'orbit.epoch': EPOCH, 'publish_rate': 10.0, 'integrator.dt': 0.1}


def sun_from_spacecraft_N(p, t=0.0):
    """Return the unit vector from the spacecraft to the Sun (ECI) at t, from the environment."""
    c = cfg.build_config(p)
    d = np.array(Environment(c.environment, c.orbit).at(t).sun_from_spacecraft_N)
    return d / np.linalg.norm(d)


def attitude_seeing(p, s_B):
    """Return q_NB (x, y, z, w) under which the Sun is at the unit vector s_B in body axes."""
    s_N = sun_from_spacecraft_N(p)
    s_B = np.asarray(s_B, dtype=float)
    # the rotation taking s_B onto s_N about their common normal
    axis = np.cross(s_B, s_N)
    angle = math.atan2(np.linalg.norm(axis), float(s_B @ s_N))
    return quat.from_axis_angle(tuple(axis / np.linalg.norm(axis)), angle)


def test_six_heads_at_a_known_attitude_read_the_cosines():
    """
    The attitude that puts the Sun at s_B = (0.36, -0.48, 0.8): readings max(0, +-s_i).

    Noise off, lit (shadow 0 at t = 0 in this orbit): the readings are the components of the
    environment's s_B, which is the chosen s_B to rounding (the rotation: 8 ulp), and so is
    the measured vector.
    """
    s = (0.36, -0.48, 0.8)
    p = dict(RIGID, **{'sensors.sun.rate': 10.0})
    p['initial.quaternion'] = list(attitude_seeing(p, s))
    sim = Simulator(cfg.build_config(p))
    assert sim.environment().s.shadow == 0.0
    r = sim.read_sensors()['sun']
    np.testing.assert_allclose(r.readings, (s[0], 0.0, 0.0, -s[1], s[2], 0.0), rtol=0,
                               atol=8 * EPS)
    np.testing.assert_allclose(r.s_B, s, rtol=0, atol=8 * EPS)
    # and exactly the model of the environment's own s_B
    e = sim.environment().sun_B
    assert r.readings == (max(0.0, e[0]), max(0.0, -e[0]), max(0.0, e[1]), max(0.0, -e[1]),
                          max(0.0, e[2]), max(0.0, -e[2]))


def test_in_umbra_every_head_reads_zero_and_no_vector():
    """
    Equatorial orbit at the equinox, behind the Earth (u = 180 deg): shadow 1, readings 0.

    On 2026-03-20 the Sun is within 0.1 deg of the equator and of the ECI x axis: from 500 km
    at u = 180 deg the Earth's disc (68 deg radius) covers it.
    """
    p = dict(RIGID, **{'sensors.sun.rate': 10.0, 'orbit.arg_latitude': math.pi})
    sim = Simulator(cfg.build_config(p))
    assert sim.environment().s.shadow == 1.0
    r = sim.read_sensors()['sun']
    assert r.readings == (0.0,) * 6 and r.s_B == (0.0, 0.0, 0.0)


def test_sun_sensor_rate_and_its_own_stream():
    """
    At 2 Hz (publish 10 Hz) the sun sensor reads at t = 0, 0.5, 1, ...; the gyro is unchanged.

    Its stream ('sensors.sun') is its own: the gyro's readings with the sun sensor on are
    those without it, bit for bit; the same seed gives the same sun readings.
    """
    gyro = {'sensors.gyro.rate': 10.0, 'sensors.gyro.arw': 1e-4, 'sensors.seed': 4,
            'initial.body_rate': [0.01, -0.02, 0.03]}
    on = dict(RIGID, **gyro, **{'sensors.sun.rate': 2.0, 'sensors.sun.noise': 0.01})

    def run(p):
        sim = Simulator(cfg.build_config(p))
        out = []
        for _ in range(21):
            out.append((sim.t, sim.read_sensors()))
            sim.advance_period()
        return out
    a, b, off = run(on), run(on), run(dict(RIGID, **gyro))
    assert [round(t, 9) for t, r in a if 'sun' in r] == [0.0, 0.5, 1.0, 1.5, 2.0]
    assert [r['gyro'] for _, r in a] == [r['gyro'] for _, r in off]
    assert a == b


def _spinning_past_the_sun(omega, phi0, extra):
    """
    Parameters of a body spinning at omega about +y with the Sun at s_B(0) = (cos, 0, sin) phi0.

    Torque-free about a principal axis the spin stays about +y exactly; an inertial vector
    then turns in body axes about -y: s_B(t) = (cos(phi0 + w t), 0, sin(phi0 + w t)), so the
    boresight +x is |phi0 + w t| from the Sun (the Sun's drift and parallax over the run:
    below 3e-5 rad).
    """
    p = dict(RIGID, **extra)
    s = (math.cos(phi0), 0.0, math.sin(phi0))
    p['initial.quaternion'] = list(attitude_seeing(p, s))
    p['initial.body_rate'] = [0.0, omega, 0.0]
    return p


def test_a_boresight_swept_past_the_sun_drops_exactly_the_closed_form_interval():
    """
    Boresight +x swept at 0.01 rad/s past the Sun (phi0 = -0.5 rad), Sun exclusion 10 deg.

    Dropped exactly while |w t - 0.5| < 10 deg: t in (32.5467, 67.4533) s, i.e. the 10 Hz
    samples t = 32.6 ... 67.4 (349 samples); each edge is 0.047 s = 4.7e-4 rad from the
    nearest sample, beyond the closed form's 3e-5 rad. The spacecraft is lit throughout.
    """
    excl = math.radians(10.0)
    p = _spinning_past_the_sun(0.01, -0.5, {
        'sensors.star_tracker.rate': 10.0, 'sensors.star_tracker.boresight': [1.0, 0.0, 0.0],
        'sensors.star_tracker.sun_exclusion': 10.0})
    sim = Simulator(cfg.build_config(p))
    dropped = []
    for k in range(1001):
        e = sim.environment()
        assert e.s.shadow == 0.0
        angle = math.acos(max(-1.0, min(1.0, e.sun_B[0])))
        assert angle == pytest.approx(abs(0.01 * sim.t - 0.5), abs=3e-5)
        if 'star_tracker' not in sim.read_sensors():
            dropped.append(k)
        sim.advance_period()
    lo, hi = (0.5 - excl) / 0.01, (0.5 + excl) / 0.01
    assert (lo, hi) == pytest.approx((32.5467, 67.4533), abs=1e-4)
    assert dropped == list(range(326, 675)) and len(dropped) == 349


def test_an_inertial_boresight_meets_the_earth_limb_at_the_closed_form_times():
    """
    Inertially fixed boresight in the orbit plane at -(cos b P + sin b Q), b = 2 rad; 1 Hz.

    The nadir -r_hat turns at the orbital rate n, so the boresight is |u(t) - b| from nadir
    (u = n t) and |n t - b| - asin(R/r) from the limb. Earth exclusion 10 deg: dropped exactly
    for |n t - b| < 10 deg + asin(R/r), t in ((b - x)/n, (b + x)/n); samples within 0.01 s of
    an edge are not asserted (there are none at this n).
    """
    p = dict(RIGID, **{'publish_rate': 1.0, 'sensors.star_tracker.rate': 1.0,
                       'sensors.star_tracker.earth_exclusion': 10.0})
    c = cfg.build_config(p)
    pp, qq, _ = c.orbit.plane_axes()
    b = 2.0
    b_N = -(math.cos(b) * np.array(pp) + math.sin(b) * np.array(qq))
    z = np.array([0.0, 0.0, 1.0])
    axis = np.cross(z, b_N)
    q = quat.from_axis_angle(tuple(axis / np.linalg.norm(axis)),
                             math.atan2(np.linalg.norm(axis), float(z @ b_N)))
    sim = Simulator(cfg.build_config(dict(p, **{'initial.quaternion': list(q)})))
    n, r = c.orbit.rate, c.orbit.radius
    x = math.radians(10.0) + math.asin(R_EARTH / r)
    lo, hi = (b - x) / n, (b + x) / n
    dropped, edges = [], 0
    for k in range(int(hi) + 200):
        if min(abs(k - lo), abs(k - hi)) < 0.01:
            edges += 1
        if 'star_tracker' not in sim.read_sensors():
            dropped.append(k)
        sim.advance_period()
    assert edges == 0 and 500 < lo < 700
    assert dropped == [k for k in range(int(hi) + 200) if lo < k < hi]


def test_a_boresight_on_the_sun_is_published_only_in_umbra():
    """
    Inertially fixed on the Sun for an orbit: measurements exactly while the shadow is 1.

    The Sun moves 0.06 deg in the run, far inside the 20 deg exclusion: every lit sample
    (penumbra included) is dropped, every umbra sample published (there are some: a low orbit
    at the equinox spends a third of it in umbra).
    """
    p = dict(RIGID, **{'publish_rate': 0.1, 'integrator.dt': 1.0,
                       'sensors.star_tracker.rate': 0.1,
                       'sensors.star_tracker.boresight': [0.0, 1.0, 0.0],
                       'sensors.star_tracker.sun_exclusion': 20.0})
    p['initial.quaternion'] = list(attitude_seeing(p, (0.0, 1.0, 0.0)))
    sim = Simulator(cfg.build_config(p))
    umbra, published = [], []
    for k in range(600):
        umbra.append(sim.environment().s.shadow == 1.0)
        published.append('star_tracker' in sim.read_sensors())
        sim.advance_period()
    assert published == umbra and 0.3 < sum(umbra) / len(umbra) < 0.4


def test_a_dropped_sample_still_draws_its_noise():
    """The published samples' noise is what they would have without the exclusions."""
    base = {'sensors.star_tracker.rate': 10.0, 'sensors.star_tracker.boresight': [1.0, 0.0, 0.0],
            'sensors.star_tracker.noise_cross': 1e-4, 'sensors.star_tracker.noise_about': 1e-3,
            'sensors.seed': 9}
    a = Simulator(cfg.build_config(_spinning_past_the_sun(0.01, -0.5, base)))
    b = Simulator(cfg.build_config(_spinning_past_the_sun(0.01, -0.5, dict(
        base, **{'sensors.star_tracker.sun_exclusion': 10.0}))))
    kept = 0
    for _ in range(1001):
        ra, rb = a.read_sensors(), b.read_sensors()
        if 'star_tracker' in rb:
            assert rb['star_tracker'] == ra['star_tracker']
            kept += 1
        a.advance_period()
        b.advance_period()
    assert kept == 1001 - 349


def test_zero_exclusions_and_no_sun_sensor_change_nothing():
    """Exclusions 0 and sensors.sun.rate 0 given explicitly: the same readings, bit for bit."""
    base = dict(RIGID, **{'sensors.star_tracker.rate': 10.0, 'sensors.seed': 2,
                          'sensors.star_tracker.noise_cross': 1e-4,
                          'initial.body_rate': [0.01, 0.0, 0.02]})
    zero = dict(base, **{'sensors.star_tracker.sun_exclusion': 0.0,
                         'sensors.star_tracker.earth_exclusion': 0.0, 'sensors.sun.rate': 0.0})
    a, b = Simulator(cfg.build_config(base)), Simulator(cfg.build_config(zero))
    for _ in range(50):
        assert a.read_sensors() == b.read_sensors()
        a.advance_period()
        b.advance_period()
        assert a.y == b.y


@pytest.mark.parametrize('override,name,rule', [
    ({'sensors.sun.rate': 1.0, 'orbit.epoch': ''}, 'sensors.sun.rate', 'needs orbit.epoch'),
    ({'sensors.sun.rate': 3.0}, 'sensors.sun.rate', 'multiple of the publish period'),
    ({'sensors.sun.rate': 1.0, 'sensors.sun.normals': [1.0, 0.0, 0.0, 0.0, 1.0]},
     'sensors.sun.normals', '3 values per head'),
    ({'sensors.sun.rate': 1.0, 'sensors.sun.normals': [1.0, 0.0, 0.0, 0.0, 1.0, 0.0]},
     'sensors.sun.normals', 'at least 3 heads'),
    ({'sensors.sun.rate': 1.0, 'sensors.sun.normals': [1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
                                                       1.0]},
     'sensors.sun.normals', 'head 1 has zero length'),
    ({'sensors.sun.rate': 1.0, 'sensors.sun.normals': [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 1.0, 1.0,
                                                       0.0, -1.0, 0.0, 0.0]},
     'sensors.sun.normals', 'span the body axes'),
    ({'sensors.sun.rate': 1.0, 'sensors.sun.field_of_view': [0.0]},
     'sensors.sun.field_of_view', 'in (0, pi/2]'),
    ({'sensors.sun.rate': 1.0, 'sensors.sun.field_of_view': [1.6]},
     'sensors.sun.field_of_view', 'in (0, pi/2]'),
    ({'sensors.sun.rate': 1.0, 'sensors.sun.field_of_view': [1.0, 1.0]},
     'sensors.sun.field_of_view', 'one value for every head or one per head'),
    ({'sensors.sun.rate': 1.0, 'sensors.sun.noise': -0.1}, 'sensors.sun.noise', 'in [0, 1]'),
    ({'sensors.sun.rate': 1.0, 'sensors.sun.quantization': 2.0}, 'sensors.sun.quantization',
     'in [0, 1]'),
    ({'sensors.star_tracker.rate': 1.0, 'sensors.star_tracker.sun_exclusion': 30.0,
      'orbit.epoch': ''}, 'sensors.star_tracker.sun_exclusion', 'needs orbit.epoch'),
    ({'sensors.star_tracker.rate': 1.0, 'sensors.star_tracker.earth_exclusion': 30.0,
      'orbit.epoch': ''}, 'sensors.star_tracker.earth_exclusion', 'needs orbit.epoch'),
    ({'sensors.star_tracker.earth_exclusion': 181.0}, 'sensors.star_tracker.earth_exclusion',
     'in [0, 180]'),
])
def test_invalid_sun_sensor_and_exclusion_parameters_are_refused(override, name, rule):
    """Each bad value: one ConfigError line naming the parameter and the rule."""
    with pytest.raises(cfg.ConfigError) as e:
        cfg.build_config(dict(RIGID, **override))
    assert e.value.name == name and rule in e.value.rule, str(e.value)
    assert '\n' not in str(e.value)


def test_one_field_of_view_for_all_or_one_per_head():
    """One value applies to every head; six values to each; defaults: six heads, 90 deg."""
    c = cfg.build_config(dict(RIGID, **{'sensors.sun.rate': 1.0}))
    assert c.sensors.sun.field_of_view == (math.pi / 2,) * 6
    assert c.sensors.sun.normals[3] == (0.0, -1.0, 0.0)
    c = cfg.build_config(dict(RIGID, **{'sensors.sun.rate': 1.0,
                                        'sensors.sun.field_of_view': [1.0]}))
    assert c.sensors.sun.field_of_view == (1.0,) * 6
    fov = [0.1, 0.2, 0.3, 0.4, 0.5, 0.6]
    normals = [2.0, 0.0, 0.0] + list(cfg.SPECS['sensors.sun.normals'].default[3:])
    c = cfg.build_config(dict(RIGID, **{'sensors.sun.rate': 1.0,
                                        'sensors.sun.field_of_view': fov,
                                        'sensors.sun.normals': normals}))
    assert c.sensors.sun.field_of_view == tuple(fov)
    assert c.sensors.sun.normals[0] == (1.0, 0.0, 0.0)   # normalised on load
    c = cfg.build_config(dict(RIGID, **{'sensors.star_tracker.rate': 1.0,
                                        'sensors.star_tracker.sun_exclusion': 45.0}))
    assert c.sensors.star_tracker.sun_exclusion == pytest.approx(math.pi / 4, rel=1e-15)
    assert c.sensors.star_tracker.excludes
