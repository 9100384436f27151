# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
pytest plugin (entry point ``pytest11``): the ``attitude_sim`` fixture.

::

    def test_my_fsw(attitude_sim):
        sim = attitude_sim('leo_slew', overrides={'stop_after': 0.0})
        sim.add_node(lambda context: MyFsw(context=context))
        sim.run_until(120.0, timeout=60.0)
        assert sim.check().passed

The fixture is a factory with the signature of :class:`attitude_sim.testing.Simulation`;
every simulation it made is closed when the test ends, passed or failed. Nothing is imported
from ROS until the fixture is used.
"""

import pytest


@pytest.fixture
def attitude_sim():
    """Return a factory of :class:`attitude_sim.testing.Simulation`, closed after the test."""
    from attitude_sim.testing import Simulation
    made = []

    def factory(scenario, overrides=None, record=None, namespace=None):
        sim = Simulation(scenario, overrides=overrides, record=record, namespace=namespace)
        made.append(sim)
        return sim
    yield factory
    errors = []
    for sim in reversed(made):
        try:
            sim.close()
        except Exception as e:  # noqa: B902 - close the others, then report
            errors.append(e)
    if errors:
        raise errors[0]
