# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
The environment topics on the node: bytes, values, recording, lockstep, orbit description.

With an epoch, IGRF, a residual dipole and facets with drag and SRP, a lockstep session (the
example controller with a raw tap, test/tap_fsw.py, in attitude_sim.testing) is recorded; the
recording is read with outside readers (``mcap_ros2``, ``rosbags``) and every published value
recomputed from the recorded attitude with the environment model itself. Without an epoch no
environment topic exists and the orbit description is the one of before.
"""

import math
import pathlib
import struct
import subprocess
import time

from attitude_sim import config as cfg
from attitude_sim.cdr import exact as cdr
from attitude_sim.contract import stamp_ns, stamp_of
from attitude_sim.engine import Simulator
from attitude_sim.engine.surroundings import EnvironmentState, evaluate
from attitude_sim.environment import time_frames
from attitude_sim.environment.model import Environment, Surroundings
from attitude_sim.environment.torque_terms import terms_of
from attitude_sim.kinematics import quaternion as quat
from attitude_sim.node import environment_messages as em
from attitude_sim.node import messages as msgs
from attitude_sim.node.messages import STATE_QOS
from attitude_sim.node.sim_node import AttitudeSimNode
from attitude_sim.orbit.circular import MU_EARTH, R_EARTH
from attitude_sim.recording import bag as bagmod
from attitude_sim.recording import msgdefs
from attitude_sim.testing import Simulation
from builtin_interfaces.msg import Time
from geometry_msgs.msg import PointStamped, Vector3Stamped
from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory
from node_cmd import node_cmd
import pytest
import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.qos import QoSProfile
from rclpy.serialization import deserialize_message, serialize_message
from rosbags.highlevel import AnyReader
from sensor_msgs.msg import MagneticField
from std_msgs.msg import Float64, Float64MultiArray
import tap_fsw
import yaml

pytestmark = pytest.mark.ros

ROOT = pathlib.Path(__file__).resolve().parents[2]
SCENARIO = 'leo_gyrostat'
EPOCH = '2026-03-20T12:00:00Z'
FACETS = {
    'facets.names': ['px', 'mx', 'py', 'my', 'pz', 'mz'],
    'facets.area': [1.2, 1.2, 0.8, 0.8, 1.0, 1.0],
    'facets.normals': [1.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0, 1.0, 0.0,
                       0.0, -1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, -1.0],
    'facets.centers': [0.5, 0.02, 0.0, -0.5, 0.02, 0.0, 0.03, 0.5, 0.0,
                       0.03, -0.5, 0.0, 0.0, 0.04, 0.6, 0.0, 0.04, -0.6],
    'facets.specular': [0.1, 0.1, 0.2, 0.2, 0.0, 0.0],
    'facets.diffuse': [0.2, 0.2, 0.1, 0.1, 0.3, 0.3],
}
ENV = dict(FACETS, **{
    'orbit.epoch': EPOCH, 'environment.magnetic_field': 'igrf',
    'disturbances.residual_dipole': [0.2, -0.1, 0.3],
    'disturbances.drag': True, 'disturbances.srp': True,
})
SECONDS = 12.0
TERMS = ('residual_dipole', 'drag', 'srp')
ORBIT_KEYS = ['rate', 'radius', 'altitude', 'period', 'inclination', 'raan', 'arg_latitude',
              'r_earth', 'mu']


def scenario_config(**overrides):
    """Return the validated config of the scenario with ``overrides`` (ROS-free)."""
    values = cfg.read_params_file(ROOT / 'config' / 'scenarios' / f'{SCENARIO}.yaml')
    values.update(overrides)
    return cfg.build_config(values)


def _header(t, frame):
    sec, nanosec = stamp_of(t)
    return Time(sec=sec, nanosec=nanosec), frame


def expected_messages(t, e, topics):
    """Return the rclpy messages of an EnvironmentState, built field by field."""
    out = {}
    for topic, cls in topics.items():
        m = cls()
        if cls is Float64:
            m.data = e.s.shadow
            out[topic] = m
            continue
        m.header.stamp, m.header.frame_id = _header(t, em.frame_of(topic))
        if topic == em.FIELD:
            v = m.magnetic_field
            v.x, v.y, v.z = e.B_B
        elif cls is PointStamped:
            p = m.point
            p.x, p.y, p.z = e.s.r_N if topic == em.POSITION else e.s.r_E
        else:
            if topic == em.SUN:
                value = e.sun_B
            elif topic == em.TOTAL:
                value = e.tau_B
            else:
                value = e.terms[e.names.index(topic[len(em.TORQUES):])]
            m.vector.x, m.vector.y, m.vector.z = value
        out[topic] = m
    return out


# --- bytes -----------------------------------------------------------------------------------

def _states():
    """Return environment states of the full configuration: the engine's, one with odd values."""
    config = scenario_config(**ENV)
    sim = Simulator(config)
    for _ in range(37):
        sim.advance_period()
    real = sim.environment()
    s = Surroundings(123456.789, (-0.0, 7.0e6, -1.5), (0.0, -0.0, 7.6e3), 1.25,
                     (-0.0, 2.5e-5, -3.0e-5), (1.4e11, -0.0, 6.0e10), 0.375, 1e-12)
    odd = EnvironmentState(s, (0.1, -0.2, 0.3, 0.9273618495495704), (-0.0, 1e-300, -2e-7),
                           TERMS, ((-0.0, 0.0, 1.0), (5e-324, -1.0, 2.0), (0.0, -0.0, -0.0)))
    return config, [(sim.t, real), (s.t, odd)]


@pytest.mark.parametrize('overrides, expected', [
    (ENV, [em.FIELD, em.SUN, em.ECLIPSE, em.POSITION, em.POSITION_ECEF]
     + [em.TORQUES + n for n in TERMS] + [em.TOTAL]),
    ({'orbit.epoch': EPOCH}, [em.SUN, em.ECLIPSE, em.POSITION, em.POSITION_ECEF]),
    ({'orbit.epoch': EPOCH, 'environment.magnetic_field': 'dipole',
      'disturbances.residual_dipole': [0.0, 0.0, 1.0]},
     [em.FIELD, em.SUN, em.ECLIPSE, em.POSITION, em.POSITION_ECEF,
      em.TORQUES + 'residual_dipole', em.TOTAL]),
    ({}, []),
])
def test_topics_of_a_configuration(overrides, expected):
    """Which topics a configuration has, in publication order (none without an epoch)."""
    config = scenario_config(**overrides)
    names = [t.name for t in terms_of(config.environment)] if config.environment.enabled else []
    assert list(em.EnvironmentMessages(config.environment, names).topics) == expected


def test_packed_bytes_are_rclpy_s_serialization():
    """Each packed message is serialize_message of the same rclpy message, byte for byte."""
    config, states = _states()
    env = em.EnvironmentMessages(config.environment, TERMS)
    assert len(env.topics) == 9
    for t, e in states:
        packed = dict(zip(env.topics, env.pack(t, e)))
        for topic, m in expected_messages(t, e, env.topics).items():
            data = packed[topic]
            # rclpy leaves its alignment padding uninitialised: zeroed, as the recorder does
            assert data == cdr.exact(serialize_message(m), m), topic
            assert deserialize_message(data, type(m)) == m, topic
            assert len(data) == cdr.payload_length(m), topic
    mf = deserialize_message(packed[em.FIELD], MagneticField)
    assert list(mf.magnetic_field_covariance) == [0.0] * 9


# --- a recorded lockstep session with every model on -----------------------------------------

@pytest.fixture(scope='module')
def session(tmp_path_factory):
    """Run and record a lockstep run of the example controller with a raw tap; keep its output."""
    from attitude_sim.node.example_controller import parameters_for
    bag = tmp_path_factory.mktemp('environment') / 'bag'
    overrides = dict(ENV, stop_after=0.0)
    with Simulation(SCENARIO, overrides=overrides, record=bag) as sim:
        params = parameters_for(sim.config)
        fsw = sim.add_node(lambda context: tap_fsw.TappedController(
            context=context, parameter_overrides=params))
        sim.run_until(SECONDS, timeout=120.0)
        topics = sim.node.environment_topics
        history = {k: sim.history(k) for k in topics + ('environment', 'attitude_inertial')}
        publishers = sorted(p.topic_name for p in sim.node.publishers)
        acked = {p.topic_name for p in sim.node._data_pubs}
        config = sim.config
        node_name = sim.node.get_fully_qualified_name()
        sim.finish()
        tapped = {topic: dict(by_t) for topic, by_t in fsw.received.items()}
    return {'bag': bag, 'topics': topics, 'history': history, 'publishers': publishers,
            'acked': acked, 'config': config, 'tapped': tapped, 'node': node_name}


def decoded(bag):
    """Return ``{topic: [(log_time_ns, message)]}`` decoded by mcap_ros2 (not ours)."""
    out = {}
    with open(next(bag.glob('*.mcap')), 'rb') as f:
        for _, ch, m, d in make_reader(f, decoder_factories=[DecoderFactory()]) \
                .iter_decoded_messages():
            out.setdefault(ch.topic, []).append((m.log_time, d))
    return out


def raw(bag):
    """Return ``{topic: [(log_time_ns, bytes)]}`` of the recording."""
    out = {}
    with open(next(bag.glob('*.mcap')), 'rb') as f:
        reader = make_reader(f)
        channels = reader.get_summary().channels
        for _, ch, m in reader.iter_messages():
            out.setdefault(channels[ch.id].topic, []).append((m.log_time, m.data))
    return out


def _stamp(m):
    return stamp_ns(m.header.stamp.sec, m.header.stamp.nanosec)


def _vec(v):
    return (v.x, v.y, v.z)


def _close(a, b, rel):
    """Tell whether |a - b| <= rel |b| (vectors)."""
    d = math.sqrt(sum((x - y) ** 2 for x, y in zip(a, b)))
    return d <= rel * math.sqrt(sum(y * y for y in b))


def test_every_topic_at_every_sample_with_its_jazzy_schema_and_qos(session):
    """Each environment topic: a publisher, in the acknowledgement set, one record a sample."""
    topics = session['topics']
    assert topics == tuple([em.FIELD, em.SUN, em.ECLIPSE, em.POSITION, em.POSITION_ECEF]
                           + [em.TORQUES + n for n in TERMS] + [em.TOTAL])
    assert {'/' + t for t in topics} <= set(session['publishers'])
    assert {'/' + t for t in topics} <= session['acked']
    n = round(SECONDS * 10) + 1
    types = dict(em.TOPICS, **{em.TORQUES + k: Vector3Stamped for k in TERMS + ('total',)})
    with open(next(session['bag'].glob('*.mcap')), 'rb') as f:
        summary = make_reader(f).get_summary()
    channels = {c.topic: c for c in summary.channels.values()}
    counts = summary.statistics.channel_message_counts
    for topic in topics:
        ch = channels['/' + topic]
        schema = summary.schemas[ch.schema_id]
        assert schema.name == msgdefs.type_name(types[topic]), topic
        assert schema.data.decode() == msgdefs.full_definition(schema.name), topic
        assert yaml.safe_load(ch.metadata['offered_qos_profiles']) == [
            bagmod.offered_qos(STATE_QOS)]
        assert counts[ch.id] == n, topic
    info = yaml.safe_load((session['bag'] / 'metadata.yaml').read_text())
    listed = {t['topic_metadata']['name']: (t['topic_metadata']['type'], t['message_count'])
              for t in info['rosbag2_bagfile_information']['topics_with_message_count']}
    for topic in topics:
        assert listed['/' + topic] == (msgdefs.type_name(types[topic]), n)


def test_published_values_recomputed_from_the_recorded_attitude(session):
    """Field, Sun, eclipse, positions and torques: the model at the recorded time and q_NB."""
    config = session['config']
    rec = decoded(session['bag'])
    environment = Environment(config.environment, config.orbit)
    terms = terms_of(config.environment)
    q_NB = {t: (m.quaternion.x, m.quaternion.y, m.quaternion.z, m.quaternion.w)
            for t, m in rec['/attitude_inertial']}
    assert len(q_NB) == round(SECONDS * 10) + 1
    fields = {_stamp(m): _vec(m.magnetic_field) for _, m in rec['/' + em.FIELD]}
    suns = {_stamp(m): _vec(m.vector) for _, m in rec['/' + em.SUN]}
    shadows = {t: m.data for t, m in rec['/' + em.ECLIPSE]}   # unstamped: the log time
    r_N = {_stamp(m): _vec(m.point) for _, m in rec['/' + em.POSITION]}
    r_E = {_stamp(m): _vec(m.point) for _, m in rec['/' + em.POSITION_ECEF]}
    torques = {k: {_stamp(m): _vec(m.vector) for _, m in rec['/' + em.TORQUES + k]}
               for k in TERMS + ('total',)}
    for m in (rec['/' + em.POSITION_ECEF][0][1], rec['/' + em.FIELD][0][1]):
        assert m.header.frame_id == ('earth' if hasattr(m, 'point') else 'body')
    dt = config.dt
    for ns, q in q_NB.items():
        # the engine's time is whole steps times dt; the stamp is it rounded to the ns
        t = round(ns * 1e-9 / dt) * dt
        assert stamp_ns(*stamp_of(t)) == ns
        s = environment.at(t)
        B_B = quat.rotate_inverse(q, s.B_N)
        assert _close(fields[ns], B_B, 1e-12), t
        d = quat.rotate_inverse(q, s.sun_from_spacecraft_N)
        norm = math.sqrt(sum(x * x for x in d))
        assert _close(suns[ns], [x / norm for x in d], 1e-12), t
        assert abs(math.sqrt(sum(x * x for x in suns[ns])) - 1.0) < 1e-15, t
        assert 0.0 <= shadows[ns] <= 1.0 and shadows[ns] == s.shadow, t
        assert r_N[ns] == s.r_N and r_E[ns] == s.r_E, t     # functions of t alone: exact
        e = evaluate(environment, terms, t, q)
        total, each = e.tau_B, e.terms
        for k, tau in zip(TERMS, each):
            assert _close(torques[k][ns], tau, 1e-12), (k, t)
        assert _close(torques['total'][ns], total, 1e-12), t
        # the total is the sum of the published terms, summed in their order
        x = y = z = 0.0
        for k in TERMS:
            a = torques[k][ns]
            x, y, z = x + a[0], y + a[1], z + a[2]
        assert torques['total'][ns] == (x, y, z), t


def test_rosbags_reads_what_mcap_ros2_reads(session):
    """Through metadata.yaml, rosbags deserializes each environment topic to the same values."""
    ours = decoded(session['bag'])
    with AnyReader([session['bag']]) as rd:
        theirs = {}
        for con, ts, data in rd.messages():
            if con.topic.startswith('/environment/'):
                theirs.setdefault(con.topic, []).append((ts, rd.deserialize(data, con.msgtype)))
    assert set(theirs) == {'/' + t for t in session['topics']}

    def values(m):
        for name in ('magnetic_field', 'vector', 'point'):
            if hasattr(m, name):
                return _vec(getattr(m, name)), _stamp(m), m.header.frame_id
        return (m.data,)
    for topic, got in theirs.items():
        assert [(t, values(m)) for t, m in got] == [(t, values(m)) for t, m in ours[topic]]


def test_the_fsw_receives_the_recorded_bytes(session):
    """What the tapped FSW got at each stamp is one payload, the recorded one."""
    recorded = raw(session['bag'])
    for topic in tap_fsw.ENVIRONMENT_TAPPED:
        by_stamp = {stamp_ns(*struct.unpack_from('<iI', data, 4)): data
                    for _, data in recorded['/' + topic]}
        got = session['tapped'][topic]
        assert got, topic
        # the last sample's messages may still be on their way when the session ends
        assert set(got) <= set(by_stamp) and len(got) >= len(by_stamp) - 1, topic
        for t, payloads in got.items():
            assert payloads == [by_stamp[t]], (topic, t)


def test_history_is_what_was_published(session):
    """Simulation.history of each environment topic: the recorded values, bit for bit."""
    rec = decoded(session['bag'])
    h = session['history']
    n = round(SECONDS * 10) + 1
    assert len(h[em.FIELD]) == n
    assert [stamp_ns(*stamp_of(t)) for t in h[em.FIELD]['t']] == [
        ns for ns, _ in rec['/attitude_inertial']]
    assert [tuple(v) for v in h[em.FIELD]['B']] == [_vec(m.magnetic_field)
                                                    for _, m in rec['/' + em.FIELD]]
    assert [tuple(v) for v in h[em.SUN]['sun']] == [_vec(m.vector) for _, m in rec['/' + em.SUN]]
    assert list(h[em.ECLIPSE]['shadow']) == [m.data for _, m in rec['/' + em.ECLIPSE]]
    assert [tuple(v) for v in h[em.POSITION]['r']] == [_vec(m.point)
                                                       for _, m in rec['/' + em.POSITION]]
    assert [tuple(v) for v in h[em.POSITION_ECEF]['r']] == [
        _vec(m.point) for _, m in rec['/' + em.POSITION_ECEF]]
    for k in TERMS + ('total',):
        assert [tuple(v) for v in h[em.TORQUES + k]['torque']] == [
            _vec(m.vector) for _, m in rec['/' + em.TORQUES + k]], k
    whole = h['environment']
    assert whole.dtype.names == ('t', 'B', 'sun', 'shadow', 'r_N', 'r_E', 'torque')
    assert (whole['B'] == h[em.FIELD]['B']).all()
    assert (whole['torque'] == h[em.TOTAL]['torque']).all()
    assert (whole['t'] == h['attitude_inertial']['t']).all()


def test_the_orbit_description_names_the_epoch_and_the_earth_rotation(session):
    """The latched orbit: the keys of before, in order, then the epoch and Earth rotation."""
    rec = decoded(session['bag'])
    (t, orbit), = rec['/orbit']
    status = orbit.status[0]
    keys = [kv.key for kv in status.values]
    assert keys == ORBIT_KEYS + ['epoch', 'epoch_days_j2000', 'earth_rotation',
                                 'gmst_at_epoch', 'magnetic_field']
    kv = {v.key: v.value for v in status.values}
    days = time_frames.epoch_days(EPOCH)
    assert kv['epoch'] == EPOCH and float(kv['epoch_days_j2000']) == days
    assert kv['earth_rotation'] == 'GMST IAU 1982 (Vallado eq. 3-47), ECEF = R3(gmst) ECI'
    assert float(kv['gmst_at_epoch']) == time_frames.gmst(days)
    assert kv['magnetic_field'] == 'igrf'
    # the ECEF position is R3(gmst) of the ECI one at t = 0
    r_N = rec['/' + em.POSITION][0][1].point
    r_E = rec['/' + em.POSITION_ECEF][0][1].point
    g = float(kv['gmst_at_epoch'])
    assert r_E.x == pytest.approx(math.cos(g) * r_N.x + math.sin(g) * r_N.y, abs=1e-6)
    assert r_E.y == pytest.approx(-math.sin(g) * r_N.x + math.cos(g) * r_N.y, abs=1e-6)


# --- without an epoch ------------------------------------------------------------------------

def test_without_an_epoch_no_environment_topic_and_the_orbit_description_of_before(tmp_path):
    """No environment topic, publisher, channel or history; the orbit message's bytes as before."""
    with Simulation(SCENARIO, overrides={'stop_after': 0.0}, record=tmp_path / 'bag') as sim:
        sim.run_until(1.0, timeout=60.0)
        assert sim.node.environment_topics == ()
        assert not [p for p in sim.node.publishers if '/environment' in p.topic_name]
        with pytest.raises(KeyError, match='no history'):
            sim.history(em.SUN)
        with pytest.raises(KeyError, match='no history'):
            sim.history('environment')
        config, name = sim.config, sim.node.get_fully_qualified_name()
        sim.finish()
    recorded = raw(tmp_path / 'bag')
    assert not [t for t in recorded if t.startswith('/environment')]
    before = msgs.orbit_message(config.orbit, name, R_EARTH, MU_EARTH)
    assert [kv.key for kv in before.status[0].values] == ORBIT_KEYS
    (_, data), = recorded['/orbit']
    assert data == cdr.exact(serialize_message(before), before)


def test_an_epoch_alone_publishes_sun_eclipse_and_positions(ros):
    """An epoch without field or disturbances: Sun, eclipse and positions, no field or torque."""
    context = rclpy.Context()
    rclpy.init(context=context)
    try:
        values = cfg.read_params_file(ROOT / 'config' / 'scenarios' / f'{SCENARIO}.yaml')
        values['orbit.epoch'] = EPOCH
        node = AttitudeSimNode(context=context, parameter_overrides=[
            Parameter(k, value=cfg.parameter_value(k, v)) for k, v in values.items()])
        try:
            assert node.environment_topics == (em.SUN, em.ECLIPSE, em.POSITION, em.POSITION_ECEF)
        finally:
            node.destroy_node()
    finally:
        rclpy.shutdown(context=context)


# --- lockstep --------------------------------------------------------------------------------

class _TimerFsw(Node):
    """A timer FSW on sim time reading the environment: counts ticks without their sample."""

    TOPICS = {em.FIELD: MagneticField, em.SUN: Vector3Stamped,
              em.POSITION_ECEF: PointStamped, em.TOTAL: Vector3Stamped}

    def __init__(self, context):
        super().__init__('environment_timer_fsw', context=context, parameter_overrides=[
            Parameter('use_sim_time', value=True)])
        self.newest = {}
        qos = QoSProfile(depth=10)
        for topic, cls in self.TOPICS.items():
            self.create_subscription(cls, topic, self._on(topic), qos)
        self.cmd = self.create_publisher(Float64MultiArray, 'wheel_torque_cmd', qos)
        self.ticks = 0
        self.stale = []
        self.create_timer(0.1, self._tick)

    def _on(self, topic):
        def take(m):
            self.newest[topic] = _stamp(m)
        return take

    def _tick(self):
        now = self.get_clock().now().nanoseconds
        self.ticks += 1
        if any(self.newest.get(k) != now for k in self.TOPICS):
            self.stale.append(now)
        self.cmd.publish(Float64MultiArray(data=[0.0, 0.0, 0.0]))


def test_a_timer_fsw_has_the_environment_of_its_tick_before_clock():
    """lockstep_fsw timer: every tick finds the environment topics stamped with its time."""
    overrides = dict(ENV, stop_after=0.0, lockstep_fsw='timer')
    with Simulation(SCENARIO, overrides=overrides) as sim:
        fsw = sim.add_node(lambda context: _TimerFsw(context))
        assert sim.run_until(3.0, timeout=60.0) == pytest.approx(3.0)
        assert fsw.ticks >= 29 and fsw.stale == []


def test_a_heartbeat_republishes_the_environment_unrecorded(ros, tmp_path, monkeypatch):
    """Lockstep with nobody answering: the t = 0 environment again, same bytes, recorded once."""
    from attitude_sim.check import reader
    from attitude_sim.node import pacing
    monkeypatch.setattr(pacing, 'LOCKSTEP_HEARTBEAT', 0.05)
    values = cfg.read_params_file(ROOT / 'config' / 'scenarios' / f'{SCENARIO}.yaml')
    values.update(ENV, lockstep=True, stop_after=0.0, **{'record.path': str(tmp_path / 'hb')})
    node = AttitudeSimNode(parameter_overrides=[
        Parameter(k, value=cfg.parameter_value(k, v)) for k, v in values.items()])
    client = rclpy.create_node('environment_client')
    got = {topic: [] for topic in node.environment_topics}
    for topic in got:
        client.create_subscription(node._env_msgs.topics[topic], topic, got[topic].append,
                                   QoSProfile(depth=100), raw=True)
    ex = SingleThreadedExecutor()
    ex.add_node(node)
    ex.add_node(client)
    try:
        t0 = time.monotonic()
        while time.monotonic() - t0 < 1.0:
            ex.spin_once(timeout_sec=0.01)
            node.update()
        assert node.heartbeats >= 5 and node.sim.t == 0.0
        end = time.monotonic() + 0.5
        while time.monotonic() < end and min(len(v) for v in got.values()) < 5:
            ex.spin_once(timeout_sec=0.01)
    finally:
        node.finish()
        ex.remove_node(client)
        ex.remove_node(node)
        client.destroy_node()
        node.destroy_node()
    rec = reader.read(str(tmp_path / 'hb'), decoder=reader.RAW)
    for topic, payloads in got.items():
        assert len(payloads) >= 5, topic
        (t, data), = rec.messages['/' + topic]
        assert t == 0 and {bytes(p) for p in payloads} == {data}, topic


# --- invalid ---------------------------------------------------------------------------------

@pytest.mark.parametrize('param, rule', [
    ('orbit.epoch:=2026-13-01T00:00:00Z', 'ISO 8601 UTC'),
    ('orbit.epoch:=yesterday', 'ISO 8601 UTC'),
])
def test_a_bad_epoch_stops_the_node_with_one_line(param, rule):
    """An invalid epoch: exit 2 and one line naming orbit.epoch and its rule, no traceback."""
    p = subprocess.run(node_cmd(param), capture_output=True, text=True, timeout=60)
    assert p.returncode == 2, p.stderr
    lines = [ln for ln in p.stderr.splitlines() if ln.strip()]
    assert len(lines) == 1, p.stderr
    assert "'orbit.epoch'" in lines[0] and rule in lines[0] and 'Traceback' not in p.stderr
