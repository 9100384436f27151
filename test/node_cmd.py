# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""The command line of ``attitude_sim_node``, for the tests that start it as a process."""

import pathlib
import sys

ROOT = pathlib.Path(__file__).resolve().parents[1]
DEFAULTS = ROOT / 'config' / 'attitude_sim.yaml'


def node_cmd(*params, params_file=DEFAULTS, ns=None):
    """Command line of attitude_sim_node with a params file and -p overrides."""
    cmd = [sys.executable, '-m', 'attitude_sim.node.sim_node', '--ros-args',
           '--params-file', str(params_file)]
    for p in params:
        cmd += ['-p', p]
    if ns:
        cmd += ['-r', f'__ns:={ns}']
    return cmd
