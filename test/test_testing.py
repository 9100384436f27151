# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""attitude_sim.testing: isolation, stepping, commands, history, saturation, timeouts, spawn."""

import json
import os
import subprocess
import sys
import threading

from attitude_sim import config as cfg
from attitude_sim import testing
from attitude_sim.check import identical
from attitude_sim.testing import Simulation, SimulationError, SimulationTimeout
import numpy as np
import pytest
from rclpy.node import Node
from std_msgs.msg import Float64MultiArray

pytestmark = pytest.mark.ros

RIGID = {'stop_after': 0.0}


def test_domains_are_exclusive_and_released(tmp_path, monkeypatch):
    """Two leases never share an id; a released id can be taken again; a full range errs."""
    monkeypatch.setenv(testing.LOCK_DIR_ENV, str(tmp_path))
    monkeypatch.setenv(testing.DOMAINS_ENV, '120-121')
    a, b = testing.reserve_domain(), testing.reserve_domain()
    assert {a.domain_id, b.domain_id} == {120, 121}
    with pytest.raises(SimulationError, match='every ROS domain id 120-121 is taken'):
        testing.reserve_domain()
    a.release()
    c = testing.reserve_domain()
    assert c.domain_id == a.domain_id
    b.release()
    c.release()
    monkeypatch.setenv(testing.DOMAINS_ENV, 'x')
    with pytest.raises(SimulationError, match='expected LO-HI'):
        testing.reserve_domain()


def test_step_command_history_and_saturation(attitude_sim):
    """No FSW: command_wheels advances one lockstep period each; history has the fields."""
    sim = attitude_sim('leo_slew', overrides=RIGID)
    assert sim.t == 0.0
    sim.command_wheels([0.5, 0.0, 0.0, 0.0])      # above max_torque (0.2 N m)
    sim.command_wheels([0.5, 0.0, 0.0, 0.0])
    assert sim.t == pytest.approx(0.2)
    sim.step(3)                                    # held command, three more periods
    assert sim.t == pytest.approx(0.5)
    ws = sim.history('wheel_state')
    assert ws.dtype.names == ('t', 'angle', 'speed', 'u_applied')
    assert ws['u_applied'].shape == (6, 4)
    assert np.all(ws['u_applied'][1:, 0] == 0.2)   # clipped to the limit
    h = sim.history('wheel_momentum')['h'][:, 0]
    assert h[-1] == pytest.approx(0.2 * 0.5, rel=1e-12)
    assert [tuple(e) for e in sim.saturation_events()] == [('wheel_1', 0.1, 'max_torque')]
    cmds = sim.history('wheel_torque_cmd')
    assert cmds['t'].tolist() == [0.0, pytest.approx(0.1)] and cmds['u'][0, 0] == 0.5
    assert sim.latest('attitude')['t'] == pytest.approx(0.5)
    st = sim.history('state')
    assert st['q_NB'].shape == (6, 4) and st['saturated'].dtype == bool
    with pytest.raises(KeyError, match='available'):
        sim.history('no_such_topic')
    result = sim.check()
    assert result.passed, str(result)
    with pytest.raises(SimulationError, match='has ended'):
        sim.step()


def test_run_until_time_without_fsw_steps_itself(attitude_sim):
    """run_until(t) with nothing attached advances with the held commands."""
    sim = attitude_sim('leo_slew', overrides=RIGID)
    assert sim.run_until(2.0) == pytest.approx(2.0)
    assert len(sim.history('attitude')) == 21


def test_free_running_simulation_paces_itself(attitude_sim):
    """lockstep: false (rate_factor 0): run_until lets the node advance as fast as possible."""
    sim = attitude_sim('leo_slew', overrides={'stop_after': 0.0, 'lockstep': False})
    sim.command_wheels([0.1, 0.0, 0.0, 0.0])      # held, no period advanced by it
    assert sim.history('wheel_torque_cmd')['t'].tolist() == [0.0]
    assert sim.run_until(3.0) == pytest.approx(3.0)
    h = sim.history('wheel_momentum')['h'][:, 0]
    assert h[-1] == pytest.approx(0.1 * sim.t, rel=1e-12)


def test_stop_after_ends_run_until_with_a_clear_error(attitude_sim):
    """A run that reaches stop_after before its goal says so."""
    sim = attitude_sim('leo_slew', overrides={'stop_after': 1.0})
    with pytest.raises(SimulationError, match=r'stop_after \(1 s\) ended the run'):
        sim.run_until(5.0)


class Mute(Node):
    """An FSW that subscribes and never answers."""

    def __init__(self, context):
        super().__init__('mute_fsw', context=context)
        self.create_publisher(Float64MultiArray, 'wheel_torque_cmd', 10)


def test_timeout_names_what_was_awaited(attitude_sim):
    """An FSW that never answers: the timeout says what was awaited and what arrived."""
    sim = attitude_sim('leo_slew', overrides=RIGID)
    sim.add_node(Mute)
    with pytest.raises(SimulationTimeout) as e:
        sim.run_until(10.0, timeout=1.5)
    msg = str(e.value)
    assert 'waiting for simulated time 10 s' in msg
    assert 'no wheel_torque_cmd has arrived' in msg and 'mute_fsw' in msg


def test_invalid_override_is_a_config_error():
    """A bad parameter raises ConfigError naming it; nothing is left running."""
    with pytest.raises(cfg.ConfigError, match='inertia'):
        Simulation('leo_slew', overrides={'inertia': [1.0, 0.0, 0.0, 0.0, 1.0, 0.0,
                                                      0.0, 0.0, 5.0]})
    with pytest.raises(FileNotFoundError, match='known: .*leo_slew'):
        Simulation('no_such_scenario')


def test_two_simulations_side_by_side_do_not_hear_each_other(attitude_sim):
    """Two simulations in one process: different domains, each sees only its own commands."""
    a = attitude_sim('leo_slew', overrides=RIGID)
    b = attitude_sim('leo_slew', overrides=RIGID, namespace='/sc2')
    assert a.domain_id != b.domain_id
    a.command_wheels([0.1, 0.0, 0.0, 0.0])
    b.command_wheels([0.0, -0.1, 0.0, 0.0])
    b.command_wheels([0.0, -0.1, 0.0, 0.0])
    assert a.node.received_commands == 1 and b.node.received_commands == 2
    assert b.node.get_namespace() == '/sc2'
    assert len(b.history('/sc2/attitude')) == len(b.history('attitude')) == 3
    assert a.history('wheel_momentum')['h'][-1, 0] > 0.0
    assert b.history('wheel_momentum')['h'][-1, 0] == 0.0


def test_simulation_in_a_worker_thread_twice():
    """A Simulation is usable from a thread (no signal handlers), several times in a process."""
    out = []

    def work():
        for _ in range(2):
            with Simulation('leo_slew', overrides=RIGID) as sim:
                sim.run_until(1.0)
                out.append(sim.history('body_rate')['omega'][-1].tolist())
    th = threading.Thread(target=work)
    th.start()
    th.join(120)
    assert len(out) == 2 and out[0] == out[1]


def test_spawned_fsw_process_drives_the_lockstep(attitude_sim):
    """sim.spawn: the example controller in another process reaches this simulation."""
    sim = attitude_sim('leo_slew', overrides=RIGID, namespace='/sc1')
    c = sim.config
    argv = [sys.executable, '-m', 'attitude_sim.node.example_controller', '--ros-args',
            '-p', f'inertia:={list(c.inertia)}',
            '-p', f'wheel_axes:={[a for w in c.wheels for a in w.axis]}',
            '-p', f'orbit_rate:={c.orbit.rate!r}']
    sim.spawn(argv)
    sim.run_until(5.0, timeout=60.0)
    u = sim.history('wheel_torque_cmd')['u']
    assert len(u) == 50 and np.any(u != 0.0)
    # the same controller in process answers the same samples with the same commands, bit
    # for bit (its parameters crossed the command line as repr() of the doubles)
    from attitude_sim.node.example_controller import ExampleController, parameters_for
    ref = attitude_sim('leo_slew', overrides=RIGID)
    ref.add_node(lambda context: ExampleController(context=context,
                                                   parameter_overrides=parameters_for(c)))
    ref.run_until(5.0, timeout=60.0)
    assert np.array_equal(ref.history('wheel_torque_cmd')['u'], u)


def test_the_test_run_holds_a_domain_of_its_own():
    """
    The test run's ROS_DOMAIN_ID is leased (conftest), not taken from the shell.

    Another process cannot lock it: no simulation, campaign case or other test run on this
    machine gets it while this run lasts.
    """
    from attitude_sim import domains
    domain = int(os.environ['ROS_DOMAIN_ID'])
    lo, hi = domains.domain_range()
    assert lo <= domain <= hi
    probe = ('import fcntl, os, sys\n'
             'fd = os.open(sys.argv[1], os.O_RDWR)\n'
             'try:\n'
             '    fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)\n'
             'except OSError:\n'
             '    sys.exit(3)\n')
    path = os.path.join(domains.lock_dir(), f'{domain}.lock')
    assert subprocess.run([sys.executable, '-c', probe, path]).returncode == 3


# --- the FSW test runs the deployed path ----------------------------------------------------

BYTES_SCENARIO = 'leo_sensors'    # state and sensor topics, noise, friction, command latency
BYTES_SECONDS = 10.0


def _tapped_hex(node):
    return {topic: {int(t): ps for t, ps in by_t.items()}
            for topic, by_t in node.as_json().items()}


def test_an_fsw_test_receives_the_bytes_of_a_plain_node_run(tmp_path):
    """
    The same FSW, in Simulation and against the node as a process: the same bytes, every one.

    The FSW (the example controller with a raw tap, test/tap_fsw.py) flies leo_sensors in
    lockstep for 10 s twice: in this process through attitude_sim.testing, and as a process of
    its own against ``attitude_sim_node`` started from the command line. Every stamped topic
    it receives carries, at every stamp, one payload, the same in both runs; the two
    recordings agree message for message (``/diagnostics`` aside: wall-clock figures).
    """
    sys.path.insert(0, os.path.dirname(__file__))
    import tap_fsw
    from attitude_sim.node.example_controller import parameters_for

    end = {'stop_after': BYTES_SECONDS}
    with Simulation(BYTES_SCENARIO, overrides=end, record=tmp_path / 'in_test') as sim:
        params = parameters_for(sim.config)
        fsw = sim.add_node(lambda context: tap_fsw.TappedController(
            context=context, parameter_overrides=params))
        sim.run_until(BYTES_SECONDS, timeout=120.0)
        sim.finish()
        in_test = _tapped_hex(fsw)

    lease = testing.reserve_domain()
    env = dict(os.environ, ROS_DOMAIN_ID=str(lease.domain_id))
    ros_params = [a for p in params for a in ('-p', f'{p.name}:={json.dumps(p.value)}')]
    out = tmp_path / 'received.json'
    try:
        fsw_proc = subprocess.Popen([sys.executable, tap_fsw.__file__, '--out', str(out),
                                     '--ros-args', *ros_params], env=env,
                                    stderr=subprocess.PIPE, text=True)
        node = subprocess.run(
            [sys.executable, '-m', 'attitude_sim.node.sim_node', '--ros-args', '--params-file',
             str(testing.scenario_path(BYTES_SCENARIO)), '-p', 'lockstep:=true',
             '-p', 'publish_clock:=true', '-p', 'rate_factor:=0.0',
             '-p', f'stop_after:={BYTES_SECONDS}', '-p', f'record.path:={tmp_path / "plain"}'],
            env=env, capture_output=True, text=True, timeout=300)
        assert node.returncode == 0, node.stderr
        assert testing.stop_process(fsw_proc) == 0, fsw_proc.stderr.read()
    finally:
        if fsw_proc.poll() is None:
            fsw_proc.kill()
        lease.release()
    plain = {topic: {int(t): ps for t, ps in by_t.items()}
             for topic, by_t in json.loads(out.read_text()).items()}

    # the node process publishes t = 0 .. 10 s before it exits; run_until returns once the
    # sample of t = 10 s is published, which the FSW in this process may not have taken yet
    last = round(BYTES_SECONDS * 1e9)
    for topic in tap_fsw.TAPPED:
        assert set(in_test[topic]) | {last} == set(plain[topic]) | {last}, topic
        for t, payloads in in_test[topic].items():
            assert len(payloads) == 1 and payloads == plain[topic][t], (topic, t)
        assert len(plain[topic][last]) == 1
    assert len(plain['attitude']) == round(BYTES_SECONDS * sim.config.publish_rate) + 1
    assert len(plain['sensors/star_tracker']) == round(BYTES_SECONDS * 5.0) + 1  # at 5 Hz
    recorded = [identical.messages(tmp_path / run) for run in ('in_test', 'plain')]
    assert identical.first_difference(*recorded) is None, [len(r) for r in recorded]
