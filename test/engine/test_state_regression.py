# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
Every scenario's state trajectory is bit-identical to main before the laws were gathered.

The reference SHA-256 per case (``test/fixtures/state_hashes.json``) was computed by
``test/fixtures/state_hashes.py`` on main at 2a824df, before the laws were gathered in one
module: 1000 publish periods of each file in ``config/scenarios/`` (50 for the DOP853 case),
the state after every period hashed. A refactor of the equations that changes any bit of any
state fails here; the message gives the largest difference of the final state, to tell
rounding from a changed law.
"""

import importlib.util
import json
import pathlib

import pytest

FIXTURES = pathlib.Path(__file__).resolve().parents[1] / 'fixtures'
# loaded from its file: a script of the fixtures directory, not an installed module
_spec = importlib.util.spec_from_file_location('state_hashes', FIXTURES / 'state_hashes.py')
state_hashes = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(state_hashes)

REFERENCE = json.loads((FIXTURES / 'state_hashes.json').read_text())


def test_reference_covers_every_scenario():
    """A scenario file added later needs its reference (recompute it on the commit before)."""
    assert sorted(REFERENCE) == sorted(state_hashes.cases())


@pytest.mark.slow
@pytest.mark.parametrize('case', sorted(state_hashes.cases()))
def test_state_trajectory_bit_identical(case):
    """SHA-256 of the state after every period equals the pre-refactor one."""
    scen, over, cmd, periods = state_hashes.cases()[case]
    ref = REFERENCE[case]
    assert ref['periods'] == periods
    digest, y = state_hashes.run_case(scen, over, cmd, periods)
    diff = max(abs(a - b) for a, b in zip(y, ref['final_state']))
    assert digest == ref['sha256'], f'{case}: final state differs by up to {diff:.3g}'
