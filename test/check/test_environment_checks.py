# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
The checker on leo_environment: every disturbance in the balance laws, tampered copies failing.

One recording of the scenario (the node as a process, 1200 s at 1 Hz, every environment model
on), then copies with one thing changed: a field message, a torque message, the disturbances
removed from the recorded parameters, the residual dipole 1 % larger. Each must fail the
check that reads it, and the original passes every check.
"""

import json
import pathlib
import subprocess
import sys

from attitude_sim.check import checker
from node_cmd import node_cmd
import pytest
import tamper

pytestmark = pytest.mark.ros

ROOT = pathlib.Path(__file__).resolve().parents[2]
SCENARIO = ROOT / 'config' / 'scenarios' / 'leo_environment.yaml'


@pytest.fixture(scope='module')
def recording(tmp_path_factory):
    """Record leo_environment for 1200 s (about a fifth of an orbit, an eclipse entry)."""
    out = tmp_path_factory.mktemp('leo_env') / 'bag'
    p = subprocess.run(node_cmd('stop_after:=1200.0', f'record.path:={out}',
                                params_file=SCENARIO),
                       capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, p.stderr[-2000:]
    return out


def rows(path):
    """Return the checker's rows of a recording as dicts (its --json output)."""
    res = pathlib.Path(str(path) + '.json')
    c = subprocess.run([sys.executable, '-m', 'attitude_sim.check.checker', str(path),
                        '--json', str(res)], capture_output=True, text=True, timeout=600)
    assert c.returncode in (0, 1), c.stdout + c.stderr
    return json.loads(res.read_text())['checks']


def failed(checks):
    """Return the names of the failed rows."""
    return [x['name'] for x in checks if x['result'] == 'FAIL']


def test_every_check_passes_with_every_torque(recording):
    """The balances include M_env; the truth topics equal the model; the effect is seen."""
    checks = rows(recording)
    assert not failed(checks), failed(checks)
    names = {x['name']: x for x in checks}
    balance = names['angular momentum balance: H_N(t) - H_N(0) - int M_N dt (N m s)']
    assert 'M_env' in balance['expected']
    for topic in ('environment/magnetic_field', 'environment/sun_direction',
                  'environment/eclipse', 'environment/torques/residual_dipole',
                  'environment/torques/drag', 'environment/torques/srp',
                  'environment/torques/total'):
        assert any(n.startswith(topic + ' = ') and x['passed'] for n, x in names.items()), topic
    seen = [x for n, x in names.items() if n.startswith('disturbance momentum')]
    assert seen and seen[0]['passed']


def _scaled(topic_name, index, factor):
    def transform(topic, i, t, m):
        if topic.endswith(topic_name) and i == index:
            v = m.magnetic_field if hasattr(m, 'magnetic_field') else m.vector
            v.x *= factor
        return t, m
    return transform


def test_a_tampered_field_message_fails(recording, tmp_path):
    """One field message off by 1e-6 of its x component fails the field's row only."""
    bad = tamper.rewrite(recording, tmp_path / 'field',
                         _scaled('environment/magnetic_field', 300, 1.0 + 1e-6))
    assert failed(rows(bad)) == [
        'environment/magnetic_field = igrf field R(q)^T B_N recomputed from the recorded '
        'state (T)']


def test_a_tampered_torque_message_fails(recording, tmp_path):
    """One SRP torque message changed fails the SRP row."""
    bad = tamper.rewrite(recording, tmp_path / 'srp',
                         _scaled('environment/torques/srp', 100, 1.01))
    names = failed(rows(bad))
    assert any(n.startswith('environment/torques/srp = ') for n in names), names


def test_disturbances_hidden_from_the_parameters_fail_the_balance(recording, tmp_path):
    """The torques' effects left in the state, the models removed: the momentum balance fails."""
    bad = tamper.rewrite(recording, tmp_path / 'hidden', params={
        'disturbances.residual_dipole': [0.0, 0.0, 0.0], 'disturbances.drag': False,
        'disturbances.srp': False})
    names = failed(rows(bad))
    assert 'angular momentum balance: H_N(t) - H_N(0) - int M_N dt (N m s)' in names, names


def test_a_residual_dipole_one_percent_off_fails_the_balance(recording, tmp_path):
    """The recorded dipole 1 % larger than the one that acted: the momentum balance fails."""
    bad = tamper.rewrite(recording, tmp_path / 'dipole', params={
        'disturbances.residual_dipole': [0.0101, 0.0, 0.0202]})
    names = failed(rows(bad))
    assert 'angular momentum balance: H_N(t) - H_N(0) - int M_N dt (N m s)' in names, names


def test_the_checker_module_judges_in_process(recording):
    """check_recording gives the same verdict in-process (the API a test suite calls)."""
    _, checks = checker.check_recording(str(recording))
    assert not [c.name for c in checks if c.failed]
