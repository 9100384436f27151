# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""The ``--help`` text of ``attitude_sim_node``: its usage and the table of its parameters."""

import textwrap

from attitude_sim import config as cfg

USAGE = """usage: attitude_sim_node [-h] [--ros-args [--params-file FILE] [-p NAME:=VALUE ...]
                         [-r __ns:=/NAMESPACE]]

The attitude_sim simulator node (node name attitude_sim): a rigid body or gyrostat in a
circular orbit on ROS 2 topics. Exit 0 on stop_after, SIGINT or SIGTERM; 2 on invalid
parameters (one line naming the parameter and the rule); 1 if the recording failed.

example:
  attitude_sim_node --ros-args --params-file config/scenarios/leo_gyrostat.yaml \\
      -p stop_after:=600.0 -p record.path:=out/leo

parameters (* = writable at run time):
"""


def usage() -> str:
    """Return the ``--help`` text: the usage, then :data:`attitude_sim.config.PARAMETERS`."""
    lines = [USAGE]
    for p in cfg.PARAMETERS:
        default = 'required' if p.default is None else repr(p.default)
        rng = '' if p.low is None else f' Range [{p.low:g}, {p.high:g}].'
        star = '' if p.read_only else ' *'
        lines.append(f'  {p.name}{star} ({p.type}, default {default})')
        lines.append(textwrap.fill(f'{p.description}.{rng}', 95, initial_indent=' ' * 6,
                                   subsequent_indent=' ' * 6))
    return '\n'.join(lines) + '\n'
