# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""Every console script answers ``--help`` with its usage and exits 0, without starting ROS."""

import pathlib
import re
import subprocess
import sys

from attitude_sim import config as cfg
import pytest

# each test runs a console script, which loads rclpy (and refuses rclpy.init)
pytestmark = pytest.mark.ros

ROOT = pathlib.Path(__file__).resolve().parents[2]
# every console script of setup.py (new ones are covered as soon as they are declared)
SCRIPTS = re.findall(r"'(\w+) = ([\w.]+):(\w+)'", (ROOT / 'setup.py').read_text())

# rclpy.init (and so any node, DDS participant or wait) is replaced by an error: a script that
# starts ROS for --help fails with exit 3 instead of hanging or printing
_RUN = """
import sys
import rclpy

def _refuse(*args, **kwargs):
    print('rclpy.init called for --help', file=sys.stderr)
    sys.exit(3)

rclpy.init = _refuse
from {module} import {func}
sys.argv = [{name!r}, {flag!r}]
sys.exit({func}())
"""


def test_setup_declares_the_documented_executables():
    """The documented executables are all console scripts (so the table below is not empty)."""
    names = {name for name, _, _ in SCRIPTS}
    assert {'attitude_sim_node', 'attitude_sim_check', 'attitude_sim_replay',
            'attitude_sim_example_controller', 'attitude_sim_sweep',
            'attitude_sim_demo'} <= names


@pytest.mark.parametrize('flag', ['--help', '-h'])
@pytest.mark.parametrize('name,module,func', SCRIPTS, ids=[s[0] for s in SCRIPTS])
def test_help_exits_zero_with_usage_without_ros(name, module, func, flag, help_env):
    """``NAME --help``: usage on stdout, exit 0, rclpy never initialised, within 60 s."""
    p = subprocess.run([sys.executable, '-c', _RUN.format(module=module, func=func,
                                                          name=name, flag=flag)],
                       capture_output=True, text=True, timeout=60, env=help_env)
    assert p.returncode == 0, p.stderr
    assert 'usage:' in p.stdout and name in p.stdout, p.stdout


def test_node_help_lists_every_parameter(help_env):
    """attitude_sim_node --help carries the parameter table of config.PARAMETERS."""
    code = _RUN.format(module='attitude_sim.node.sim_node', func='main',
                       name='attitude_sim_node', flag='--help')
    p = subprocess.run([sys.executable, '-c', code], capture_output=True, text=True,
                       timeout=60, env=help_env)
    assert p.returncode == 0, p.stderr
    for spec in cfg.PARAMETERS:
        assert f'\n  {spec.name} ' in p.stdout, spec.name
    assert 'initial.quaternion *' in p.stdout and 'inertia (double[], default required)' in \
        p.stdout
