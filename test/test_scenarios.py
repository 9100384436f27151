# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
The scenario catalogue (docs/models.md#scenario-catalogue).

Each file, run by the node and recorded, passes the check.
"""

import json
import pathlib
import subprocess
import sys

from attitude_sim.check.checker import SCENARIOS as CHECKS
import pytest
import yaml

pytestmark = pytest.mark.ros

ROOT = pathlib.Path(__file__).resolve().parents[1]
DIR = ROOT / 'config' / 'scenarios'
BOOK_FILES = [
    'principal_axes', 'axisymmetric_torque_free', 'asymmetric_torque_free', 'spin_major_axis',
    'spin_minor_axis', 'spin_intermediate_axis', 'fuel_slug_6_8e', 'fuel_slug_6_8f',
    'spinning_rocket_6_9a', 'spinning_rocket_6_9b', 'constant_torque_major_axis',
    'constant_torque_intermediate_axis', 'gravity_gradient_pitch', 'gravity_gradient_roll_yaw',
    'gravity_gradient_unstable', 'gyrostat_bias_momentum', 'dual_spinner_damper',
    'leo_gyrostat',
]
CLOSED_LOOP = ['leo_slew', 'cubesat_detumble', 'cubesat_adcs']
"""Scenarios for a flight-software node in lockstep (make demo); no book checks of their own."""
# scenarios beyond the book's (the sensor and actuator models): checked by the sensor and
# friction checks
MODEL_FILES = ['leo_sensors']
# the space environment (docs/environment.md): checked by the environment's checks
ENVIRONMENT_FILES = ['leo_environment']


def test_catalogue_matches_the_files():
    """The book's files, the closed loop and the model files, each with scenario, stop_after."""
    assert sorted(p.stem for p in DIR.glob('*.yaml')) == sorted(
        BOOK_FILES + CLOSED_LOOP + MODEL_FILES + ENVIRONMENT_FILES)
    assert sorted(CHECKS) == sorted(BOOK_FILES + MODEL_FILES + ENVIRONMENT_FILES)
    for name in CLOSED_LOOP:
        params = yaml.safe_load((DIR / f'{name}.yaml').read_text())['/**']['ros__parameters']
        assert params['lockstep'] is True
        assert params.get('wheels', {}).get('names') or params['magnetorquers']['names']
    for name in BOOK_FILES + CLOSED_LOOP + MODEL_FILES + ENVIRONMENT_FILES:
        text = (DIR / f'{name}.yaml').read_text()
        params = yaml.safe_load(text)['/**']['ros__parameters']
        assert params['scenario'] == name
        assert params['stop_after'] > 0.0
        assert params['rate_factor'] == 0.0
        assert 'Wie' in text.splitlines()[0]


@pytest.mark.parametrize('name', BOOK_FILES + MODEL_FILES + ENVIRONMENT_FILES)
def test_scenario_passes_the_checker(name, tmp_path):
    """Run the scenario as fast as possible with recording; attitude_sim_check exits 0."""
    out = tmp_path / name
    p = subprocess.run([sys.executable, '-m', 'attitude_sim.node.sim_node', '--ros-args',
                        '--params-file', str(DIR / f'{name}.yaml'), '-p',
                        f'record.path:={out}'], capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, p.stderr[-2000:]
    res = tmp_path / 'result.json'
    c = subprocess.run([sys.executable, '-m', 'attitude_sim.check.checker', str(out),
                        '--json', str(res)], capture_output=True, text=True, timeout=600)
    assert c.returncode == 0, c.stdout + c.stderr
    result = json.loads(res.read_text())
    family = ('sensors' if name in MODEL_FILES else
              'environment' if name in ENVIRONMENT_FILES else 'book')
    book = [x for x in result['checks'] if x['family'] == family]
    assert book and all(x['result'] != 'FAIL' for x in result['checks'])
    assert all(x['passed'] for x in book)  # the book checks are judged
    assert result['complete']
