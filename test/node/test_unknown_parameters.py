# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""A parameter name the node does not declare stops it at start (exit 2), naming the closest."""

import pathlib
import subprocess
import sys

from attitude_sim import config as cfg
from attitude_sim.node.sim_node import AttitudeSimNode
import pytest
import rclpy
from rclpy.parameter import Parameter
import yaml

pytestmark = pytest.mark.ros

ROOT = pathlib.Path(__file__).resolve().parents[2]
SCENARIO = ROOT / 'config' / 'scenarios' / 'principal_axes.yaml'
INERTIA = Parameter('inertia', value=[120.0, 0.0, 0.0, 0.0, 100.0, 0.0, 0.0, 0.0, 80.0])


def run_node(*args):
    """Run the node on principal_axes.yaml (as fast as possible, 1 s) plus ``args``."""
    cmd = [sys.executable, '-m', 'attitude_sim.node.sim_node', '--ros-args', '--params-file',
           str(SCENARIO), '-p', 'stop_after:=1.0', '-p', 'rate_factor:=0.0', *args]
    return subprocess.run(cmd, capture_output=True, text=True, timeout=120)


def test_misspelled_command_line_override_exits_2_naming_the_closest():
    """``-p stop_afer:=10.0``: one line naming it and 'stop_after'; nothing runs."""
    p = run_node('-p', 'stop_afer:=10.0')
    assert p.returncode == 2, p.stderr
    lines = p.stderr.strip().splitlines()
    assert lines == ["attitude_sim: invalid parameters: parameter 'stop_afer': no such "
                     "parameter; closest declared name: 'stop_after'"]


def test_misspelled_params_file_key_exits_2(tmp_path):
    """A nested key of a params file (orbit.altitde) is refused the same way."""
    doc = yaml.safe_load(SCENARIO.read_text())
    doc['/**']['ros__parameters'].setdefault('orbit', {})['altitde'] = 400000.0
    bad = tmp_path / 'bad.yaml'
    bad.write_text(yaml.safe_dump(doc))
    p = run_node('--params-file', str(bad))
    assert p.returncode == 2, p.stderr
    assert "parameter 'orbit.altitde'" in p.stderr
    assert "closest declared name: 'orbit.altitude'" in p.stderr


def test_rclpy_parameters_and_other_nodes_entries_are_legal(tmp_path):
    """use_sim_time, start_type_description_service, qos_overrides.*, other nodes' sections."""
    other = tmp_path / 'other.yaml'
    other.write_text(yaml.safe_dump({'example_controller': {'ros__parameters': {'kp': 1.0}}}))
    p = run_node('-p', 'use_sim_time:=false', '-p', 'start_type_description_service:=false',
                 '-p', 'qos_overrides./attitude.publisher.depth:=5', '--params-file', str(other))
    assert p.returncode == 0, p.stderr


def test_in_process_parameter_overrides_raise_config_error():
    """Constructed with parameter_overrides: ConfigError (the exit-2 path of main)."""
    rclpy.init()
    try:
        with pytest.raises(cfg.ConfigError) as e:
            AttitudeSimNode(parameter_overrides=[INERTIA, Parameter('wheels.max_torqe',
                                                                    value=[0.1])])
        assert e.value.name == 'wheels.max_torqe'
        assert "closest declared name: 'wheels.max_torque'" in str(e.value)
        node = AttitudeSimNode(parameter_overrides=[INERTIA, Parameter('use_sim_time',
                                                                       value=False)])
        node.destroy_node()
    finally:
        rclpy.shutdown()


def test_check_known_names_every_unknown_on_one_line():
    """Several unknown names: the first (sorted) is the error's name, all are in the line."""
    declared = [p.name for p in cfg.PARAMETERS] + ['use_sim_time']
    with pytest.raises(cfg.ConfigError) as e:
        cfg.check_known(['publish_rat', 'stop_after', 'gravity_gradiant'], declared)
    assert e.value.name == 'gravity_gradiant'
    msg = str(e.value)
    assert '\n' not in msg
    assert "closest declared name: 'gravity_gradient'" in msg
    assert "'publish_rat' (closest 'publish_rate')" in msg
    cfg.check_known(['stop_after', 'use_sim_time', 'qos_overrides./x.publisher.depth'],
                    declared)


def test_shipped_params_files_name_only_declared_parameters():
    """Every key of config/ and config/scenarios/ is a declared parameter (campaigns: apart)."""
    names = {p.name for p in cfg.PARAMETERS}

    def flat(d, prefix=''):
        for k, v in d.items():
            if isinstance(v, dict):
                yield from flat(v, f'{prefix}{k}.')
            else:
                yield prefix + k
    # config/campaigns/ holds campaign files, not params files: test_campaign.py resolves them,
    # which refuses any parameter name that is not declared
    files = sorted(f for f in (ROOT / 'config').rglob('*.yaml') if 'campaigns' not in f.parts)
    assert files
    for f in files:
        for section in yaml.safe_load(f.read_text()).values():
            unknown = set(flat(section['ros__parameters'])) - names
            assert not unknown, (f.name, unknown)
