# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
An integer given for a double parameter is accepted and converted exactly, wherever it is given.

Params files (integers and doubles mixed in one sequence too), ``-p``, in-process overrides, a
run-time SetParameters call (the parameter stays a double) and campaign files; an integer a
double cannot hold (beyond 2**53) and a value of another type are refused with one line naming
the parameter.
"""

import os
import pathlib
import signal
import subprocess
import sys
import time

from attitude_sim import config as cfg
from attitude_sim.campaign import case as case_mod
from attitude_sim.campaign import spec
from attitude_sim.check import reader
from attitude_sim.node.sim_node import AttitudeSimNode
from node_cmd import node_cmd
import pytest
import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.parameter import Parameter
from rclpy.parameter_client import AsyncParameterClient
import yaml

ROOT = pathlib.Path(__file__).resolve().parents[2]
PRINCIPAL = ROOT / 'config' / 'scenarios' / 'principal_axes.yaml'
BEYOND = 2 ** 53 + 1
# the principal_axes scenario, its numbers written as integers where they are whole
INTEGER_FILE = """\
/**:
  ros__parameters:
    scenario: principal_axes
    inertia: [1500, 0, -1000, 0, 2700.0, 0, -1000, 0, 3000]
    gravity_gradient: false
    orbit:
      altitude: 400000
    initial:
      frame: eci
      rate_frame: eci
      body_rate: [0.01, 0.02, -0.015]
      quaternion: [0, 0, 0, 1]
    integrator:
      dt: 0.1
    publish_rate: 10
    rate_factor: 0
    stop_after: 3
"""


def one_line(p):
    """Return the non-empty lines of a process's stderr (a refusal is exactly one)."""
    return [ln for ln in p.stderr.splitlines() if ln.strip()]


def test_as_double_is_exact_up_to_2_53():
    """Every integer up to 2**53 is a double; one beyond is refused, as are bools and strings."""
    assert cfg.as_double('stop_after', 2 ** 53) == 9007199254740992.0
    assert cfg.as_double('stop_after', -(2 ** 53)) == -9007199254740992.0
    assert type(cfg.as_double('stop_after', 10)) is float
    for bad, rule in ((BEYOND, 'the integer 9007199254740993 is not exactly a double'),
                      (-BEYOND, 'the integer -9007199254740993 is not exactly a double'),
                      (True, 'must be of type double (got the bool True)'),
                      ('10', "must be of type double (got the string '10')")):
        with pytest.raises(cfg.ConfigError) as e:
            cfg.as_double('stop_after', bad)
        assert str(e.value).startswith(f"parameter 'stop_after': {rule}")
    c = cfg.build_config({'inertia': [1500, 0, -1000, 0, 2700, 0, -1000, 0, 3000],
                          'publish_rate': 10, 'stop_after': 3, 'integrator.dt': 0.1})
    assert c.inertia[0] == 1500.0 and type(c.publish_rate) is float and c.stop_after == 3.0


@pytest.mark.ros
def test_params_file_with_integers_runs_on_doubles(tmp_path):
    """publish_rate: 10, stop_after: 3, ints and doubles mixed in inertia: exit 0, doubles."""
    f = tmp_path / 'ints.yaml'
    f.write_text(INTEGER_FILE)
    tmp = tmp_path / 'tmp'
    tmp.mkdir()
    p = subprocess.run(node_cmd(f'record.path:={tmp_path / "bag"}', params_file=f),
                       capture_output=True,
                       text=True, timeout=120, env=dict(os.environ, TMPDIR=str(tmp)))
    assert p.returncode == 0, p.stderr
    rec = reader.read(str(tmp_path / 'bag'))
    params = rec.parameters     # the values the node declared, as recorded (JSON)
    assert params['inertia'] == [1500.0, 0.0, -1000.0, 0.0, 2700.0, 0.0, -1000.0, 0.0, 3000.0]
    for name, value in (('publish_rate', 10.0), ('stop_after', 3.0), ('rate_factor', 0.0),
                        ('orbit.altitude', 400000.0)):
        assert params[name] == value and type(params[name]) is float, name
    assert all(type(x) is float for x in params['inertia'] + params['initial.quaternion'])
    assert len(rec.topic('attitude')) == 31     # 3 s at 10 Hz
    assert list(tmp.iterdir()) == []            # rcl's copy of the file is gone


@pytest.mark.ros
@pytest.mark.parametrize('text,name', [
    ('inertia: [1500, 0, -1000, 0, 2700.0, 0, -1000, 0, 9007199254740993]', 'inertia'),
    ('publish_rate: 9007199254740993', 'publish_rate'),
])
def test_params_file_integer_beyond_2_53_is_refused(tmp_path, text, name):
    """An integer no double holds, alone or in a sequence with doubles: exit 2, one line."""
    key = text.split(':')[0]
    lines = [ln if not ln.strip().startswith(f'{key}:') else f'    {text}'
             for ln in INTEGER_FILE.splitlines()]
    f = tmp_path / 'beyond.yaml'
    f.write_text('\n'.join(lines) + '\n')
    p = subprocess.run(node_cmd(params_file=f), capture_output=True, text=True, timeout=60)
    assert p.returncode == 2
    assert one_line(p) == [f"attitude_sim: invalid parameters: parameter '{name}': the integer "
                           '9007199254740993 is not exactly a double (|n| > 2**53 = '
                           '9007199254740992): write it as a double']


def _wait(executor, future, timeout=20.0):
    t0 = time.monotonic()
    while not future.done():
        executor.spin_once(timeout_sec=0.05)
        assert time.monotonic() - t0 < timeout, 'no answer from the node'
    return future.result()


@pytest.mark.ros
def test_command_line_and_run_time_integers_are_doubles(ros):
    """
    ``-p`` integers start the node as doubles; a SetParameters call with an integer is taken.

    The node runs as a process (lockstep, waiting for commands); a client node reads its
    parameters' types and sets rate_factor over the parameter services, as ``ros2 param``
    does: an integer is accepted and reads back as a double, a string is refused with one
    line naming the parameter, and the value stays.
    """
    proc = subprocess.Popen(node_cmd('publish_rate:=5', 'rate_factor:=2', 'lockstep:=true',
                                     'inertia:=[1500, 0, -1000, 0, 2700, 0, -1000, 0, 3000.0]',
                                     params_file=PRINCIPAL),
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    node = rclpy.create_node('integer_probe')
    ex = SingleThreadedExecutor()
    ex.add_node(node)
    try:
        client = AsyncParameterClient(node, 'attitude_sim')
        assert client.wait_for_services(timeout_sec=30.0), 'the node never came up'
        names = ['publish_rate', 'rate_factor', 'inertia', 'stop_after']
        got = _wait(ex, client.get_parameters(names)).values
        assert [v.type for v in got] == [Parameter.Type.DOUBLE.value] * 2 + [
            Parameter.Type.DOUBLE_ARRAY.value, Parameter.Type.DOUBLE.value]
        assert (got[0].double_value, got[1].double_value) == (5.0, 2.0)
        assert list(got[2].double_array_value) == [1500.0, 0.0, -1000.0, 0.0, 2700.0, 0.0,
                                                   -1000.0, 0.0, 3000.0]

        def set_and_get(value):
            res = _wait(ex, client.set_parameters([Parameter('rate_factor', value=value)]))
            now = _wait(ex, client.get_parameters(['rate_factor'])).values[0]
            return res.results[0], now

        res, now = set_and_get(3)
        assert res.successful, res.reason
        assert now.type == Parameter.Type.DOUBLE.value and now.double_value == 3.0
        for bad, rule in (('fast', "must be of type double (got the string 'fast')"),
                          (BEYOND, 'the integer 9007199254740993 is not exactly a double')):
            res, now = set_and_get(bad)
            assert not res.successful
            assert res.reason.startswith(f"parameter 'rate_factor': {rule}"), res.reason
            assert '\n' not in res.reason
            assert now.type == Parameter.Type.DOUBLE.value and now.double_value == 3.0
    finally:
        node.destroy_node()
        proc.send_signal(signal.SIGINT)
        _, err = proc.communicate(timeout=30)
    assert proc.returncode == 0, err


@pytest.mark.ros
def test_command_line_integer_beyond_2_53_is_refused():
    """``-p stop_after:=9007199254740993``: exit 2, one line naming stop_after."""
    p = subprocess.run(node_cmd(f'stop_after:={BEYOND}', params_file=PRINCIPAL),
                       capture_output=True,
                       text=True, timeout=60)
    assert p.returncode == 2
    assert len(one_line(p)) == 1 and "parameter 'stop_after': the integer" in p.stderr


@pytest.mark.ros
def test_in_process_integers_and_run_time_sets(ros):
    """parameter_overrides with ints, then set_parameters: doubles; wrong types refused."""
    node = AttitudeSimNode(parameter_overrides=[
        Parameter('inertia', value=[1500, 0, -1000, 0, 2700, 0, -1000, 0, 3000]),
        Parameter('publish_rate', value=10), Parameter('stop_after', value=60),
        Parameter('lockstep', value=True)])
    try:
        for name in ('publish_rate', 'stop_after', 'inertia'):
            assert node.get_parameter(name).type_ in (Parameter.Type.DOUBLE,
                                                      Parameter.Type.DOUBLE_ARRAY), name
        assert node.config.publish_rate == 10.0 and node.config.stop_after == 60.0
        res = node.set_parameters([Parameter('rate_factor', value=4),
                                   Parameter('initial.body_rate', value=[0, 1, 0])])
        assert all(r.successful for r in res), res
        assert node.get_parameter('rate_factor').value == 4.0 and node.rate_factor == 4.0
        assert list(node.get_parameter('initial.body_rate').value) == [0.0, 1.0, 0.0]
        assert node.config.initial_body_rate == (0.0, 1.0, 0.0)
        for name, value, rule in (
                ('initial.body_rate', 'fast', "must be of type double[] (got the string 'fast')"),
                ('initial.frame', 3, 'must be of type string (got the integer 3)'),
                ('rate_factor', True, 'must be of type double (got the bool True)')):
            before = node.get_parameter(name).value
            res = node.set_parameters([Parameter(name, value=value)])[0]
            assert not res.successful and res.reason == f"parameter '{name}': {rule}"
            after = node.get_parameter(name).value
            assert (list(after) if name == 'initial.body_rate' else after) == (
                list(before) if name == 'initial.body_rate' else before)
        # read-only stays read-only, whatever the type
        assert not node.set_parameters([Parameter('publish_rate', value=5)])[0].successful
    finally:
        node.destroy_node()


def _campaign(tmp_path, parameters, dispersions):
    """Write a campaign file with integers (test FSW: test/campaign_fsw.py); its path."""
    text = f"""\
name: integers
scenario: leo_gyrostat
parameters: {parameters}
cases: 2
seed: 3
dispersions: {dispersions}
fsw:
  executable: {sys.executable}
  args: [{pathlib.Path(__file__).resolve().parents[1] / 'campaign_fsw.py'}]
  parameters: {{kp: 0.25, kd: 9.0, max_torque: 0.2}}
stop: {{after: 10, timeout: 120}}
metrics: {{peak_wheel_torque: {{max: 1}}}}
domains: [62, 89]
"""
    path = tmp_path / 'integers.yaml'
    path.write_text(text)
    return path


def test_campaign_integers_are_doubles_or_refused(tmp_path):
    """Overrides and dispersion bounds given as integers resolve to doubles; 2**53 + 1 errs."""
    s = spec.load(_campaign(
        tmp_path, '{scenario: custom, publish_rate: 2, body_torque: [0, 0, 0]}',
        '{inertia: {normal: {sigma: [5, 6, 4]}}, orbit.altitude: {uniform: {low: 400000, '
        'high: 600000}}, command_timeout: {list: {values: [0, 30]}}}'))
    assert s['base']['publish_rate'] == 2.0 and type(s['base']['publish_rate']) is float
    assert s['base']['body_torque'] == [0.0, 0.0, 0.0]
    d = {x['name']: x for x in s['dispersions']}
    assert d['inertia']['sigma'][:5] == [5.0, 0.0, 0.0, 0.0, 6.0]
    assert (d['orbit.altitude']['low'], d['orbit.altitude']['high']) == ([400000.0],
                                                                         [600000.0])
    assert d['command_timeout']['values'] == [0.0, 30.0]
    assert all(type(x) is float for x in d['command_timeout']['values'])
    for parameters, dispersions, key, rule in (
            (f'{{publish_rate: {BEYOND}}}', '{}', 'parameters.publish_rate',
             'the integer 9007199254740993 is not exactly a double'),
            ('{publish_rate: fast}', '{}', 'parameters.publish_rate',
             "must be of type double (got the string 'fast')"),
            ('{}', f'{{orbit.altitude: {{normal: {{sigma: {BEYOND}}}}}}}',
             'dispersions.orbit.altitude.sigma', 'the integer 9007199254740993'),
            ('{}', f'{{command_timeout: {{list: {{values: [1, {BEYOND}]}}}}}}',
             'dispersions.command_timeout.values', 'the integer 9007199254740993')):
        with pytest.raises(spec.CampaignError) as e:
            spec.load(_campaign(tmp_path, parameters, dispersions))
        assert str(e.value).startswith(f"campaign key '{key}': {rule}"), str(e.value)


@pytest.mark.ros
def test_campaign_case_with_integers_runs(tmp_path):
    """A case of a campaign written with integers: the node takes its params file, passes."""
    s = spec.load(_campaign(tmp_path, '{scenario: custom, publish_rate: 2}',
                            '{inertia: {normal: {sigma: [5, 6, 4]}}}'))
    row = case_mod.run_case(s, 0, str(tmp_path / 'out'))
    assert row['status'] == 'ok', row['error']
    assert row['checker_passed'], row['checker_failures']
    assert row['samples'] == 21                 # 10 s at 2 Hz
    p = yaml.safe_load((tmp_path / 'out' / 'cases' / '0' / 'params.yaml').read_text())
    assert p['/**']['ros__parameters']['publish_rate'] == 2.0
