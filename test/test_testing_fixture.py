# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
The run_until of attitude_sim.testing cannot pass silently.

It never goes past its time, readiness is the FSW's own subscriptions, and a silent FSW raises
SimulationTimeout naming what waits.

The FSWs are the shapes of test/fsw_shapes.py, in process; the scenario is
test/fixtures/lockstep_sensors.yaml (sensors at the 10 Hz publish rate).
"""

import pathlib

from attitude_sim.testing import SimulationTimeout
import fsw_shapes
import pytest
from rclpy.node import Node
from std_msgs.msg import Float64MultiArray

pytestmark = pytest.mark.ros

SCENARIO = str(pathlib.Path(__file__).resolve().parent / 'fixtures' / 'lockstep_sensors.yaml')


def _fsw(cls, sim):
    return lambda context: cls(context=context,
                               parameter_overrides=fsw_shapes.overrides(sim.parameters))


@pytest.mark.parametrize('mode, cls', [('timer', fsw_shapes.SensorOnlyFsw),
                                       ('callback', fsw_shapes.CallbackFsw)])
def test_run_until_stops_exactly_at_its_time_with_a_sensor_only_fsw(attitude_sim, mode, cls):
    """
    A sensor-only FSW (no truth subscription) drives the run, which stops at t, not after.

    It once ran to 4333.7 s of a run_until(250.0): readiness waited for two truth topics this
    FSW never subscribes to, while the simulation went on.
    """
    sim = attitude_sim(SCENARIO, overrides={'stop_after': 0.0, 'lockstep_fsw': mode})
    fsw = sim.add_node(_fsw(cls, sim))
    assert sim.run_until(2.5, timeout=60.0) == pytest.approx(2.5)
    assert sim.history('attitude')['t'][-1] == pytest.approx(2.5)
    assert sim.run_until(4.0, timeout=60.0) == pytest.approx(4.0)   # goes on from there
    assert sim.t == pytest.approx(4.0)
    assert fsw.stale_ticks == 0
    ticks = 40 if mode == 'timer' else 41       # timer: 0.1 .. 4.0; callback: 0.0 .. 4.0
    assert fsw.ticks in (ticks - 1, ticks)      # the answer to 4.0 may still be on its way
    h = sim.history('attitude')['t']
    assert len(h) == 41 and h[-1] == pytest.approx(4.0)


def test_run_until_predicate_stops_at_the_first_sample_where_it_holds(attitude_sim):
    """The predicate is evaluated at every sample: the run ends at the first that meets it."""
    sim = attitude_sim(SCENARIO, overrides={'stop_after': 0.0, 'lockstep_fsw': 'timer'})
    sim.add_node(_fsw(fsw_shapes.TimerFsw, sim))
    t = sim.run_until(lambda s: s.t >= 1.23, timeout=60.0)
    assert t == pytest.approx(1.3)              # the first sample at or after 1.23 s


class _Silent(Node):
    """An FSW that subscribes and publishes a command topic but never answers."""

    def __init__(self, context):
        super().__init__('silent_fsw', context=context)
        self.create_publisher(Float64MultiArray, 'wheel_torque_cmd', 10)
        self.create_subscription(Float64MultiArray, 'wheel_momentum', lambda m: None, 10)


@pytest.mark.parametrize('mode, waits', [
    ('callback', 'waits for the wheel_torque_cmd answering the sample at t = 0 s'),
    ('timer', 'waits for the wheel_torque_cmd answering the sample at t = 0.1 s'),
])
def test_an_fsw_that_never_answers_raises_naming_what_waits(attitude_sim, mode, waits):
    """The wall timeout raises SimulationTimeout naming the awaited time and the command."""
    sim = attitude_sim(SCENARIO, overrides={'stop_after': 0.0, 'lockstep_fsw': mode})
    sim.add_node(lambda context: _Silent(context))
    with pytest.raises(SimulationTimeout) as e:
        sim.run_until(5.0, timeout=3.0)
    assert 'waiting for simulated time 5 s' in str(e.value)
    assert waits in str(e.value)
    assert sim.t == pytest.approx(0.0 if mode == 'callback' else 0.1)


def test_an_fsw_that_never_joins_raises_naming_what_is_missing(attitude_sim):
    """A node without a command publisher is no FSW: the timeout says what is missing."""
    sim = attitude_sim(SCENARIO, overrides={'stop_after': 0.0, 'lockstep_fsw': 'timer'})
    sim.add_node(lambda context: Node('no_commands', context=context))
    with pytest.raises(SimulationTimeout, match='waits for the FSW to join: no publisher of '
                                                '/wheel_torque_cmd'):
        sim.run_until(1.0, timeout=2.0)
    assert sim.t == 0.0


def test_multithreaded_fsw_on_its_own_executor(attitude_sim):
    """An FSW on a MultiThreadedExecutor of its own (a thread): 0 stale ticks, stops at t."""
    from rclpy.executors import MultiThreadedExecutor
    sim = attitude_sim(SCENARIO, overrides={'stop_after': 0.0, 'lockstep_fsw': 'timer'})
    fsw = sim.add_fsw_executor(lambda c: MultiThreadedExecutor(context=c),
                               _fsw(fsw_shapes.MultithreadedFsw, sim))
    assert sim.run_until(3.0, timeout=60.0) == pytest.approx(3.0)
    assert fsw.stale_ticks == 0 and fsw.ticks >= 29
