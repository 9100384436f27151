# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
The command schedule (attitude_sim.engine.commands) against cases computed by hand.

Hold, latency, timeout (with its slack), the queue of delayed commands and the plausibility
limits; then the engine and the checker's replay of a recording, which both ask the schedule,
on one case worked out step by step. ROS-free.
"""

from collections import deque
import math
import pathlib
from types import SimpleNamespace

from attitude_sim import config as cfg
from attitude_sim.check import laws
from attitude_sim.engine import commands, Simulator
from attitude_sim.engine.commands import CommandRejected, Schedule, SLACK
import numpy as np
import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
V = (0.01, 0.0, 0.0)
ZERO = (0.0, 0.0, 0.0)


# --- hold ------------------------------------------------------------------------------------

def test_without_a_timeout_a_command_is_held_until_the_next():
    """Timeout 0 means none: a command acting from t = 0 still acts a million seconds later."""
    s = Schedule(dt=0.1, timeout=0.0)
    assert s.held(V, 0.0, 1e6, ZERO) == V
    assert s.in_force(1e6, 0.0)


def test_before_any_command_the_input_is_zero():
    """No command received (since None): zero, whatever the time and the timeout."""
    for timeout in (0.0, 0.5):
        s = Schedule(dt=0.1, timeout=timeout)
        assert s.held(V, None, 0.0, ZERO) == ZERO
        assert not s.in_force(0.0, None)


# --- timeout ---------------------------------------------------------------------------------

def test_a_timeout_of_5_steps_holds_a_command_for_5_steps():
    """
    Timeout 0.5 s at dt 0.1 s, acting from step 2 (t_act = 0.2): held at 2..6, zero at 7.

    At step 6, t - t_act = 0.6000000000000001 - 0.2, about 0.4 < 0.5; at step 7,
    0.7000000000000001 - 0.2 = 0.5 (rounded), >= 0.5 - SLACK.
    """
    s = Schedule(dt=0.1, timeout=0.5)
    since = 2 * 0.1
    held = [s.held(V, since, n * 0.1, ZERO) for n in range(2, 9)]
    assert held == [V] * 5 + [ZERO] * 2


def test_the_slack_makes_the_step_at_t_act_plus_timeout_time_out_despite_rounding():
    """
    Acting from step 38 (t_act = 38 x 0.1 = 3.8000000000000003), timeout 0.5 s.

    At step 43 (t = 4.3) t - t_act rounds to 0.49999999999999956, below 0.5: without the
    slack the command would act for 6 steps instead of 5; within SLACK of T it has timed out.
    """
    s = Schedule(dt=0.1, timeout=0.5)
    t_act, t = 38 * 0.1, 43 * 0.1
    assert t - t_act < 0.5 and t - t_act >= 0.5 - SLACK
    assert s.in_force(42 * 0.1, t_act)
    assert not s.in_force(t, t_act)


def test_may_time_out_within_a_period():
    """
    Timeout 0.5 s from t_act = 0: a period [t, end) may see it time out iff t < 0.5 <= end.

    [0.3, 0.6): 0.3 < 0.5 <= 0.6, yes; [0.0, 0.3): it is still held at the end, no;
    [0.6, 0.9): it had timed out before, no; no timeout or no command: no.
    """
    s = Schedule(dt=0.1, timeout=0.5)
    assert s.may_time_out(0.0, 0.3, 0.6)
    assert not s.may_time_out(0.0, 0.0, 0.3)
    assert not s.may_time_out(0.0, 0.6, 0.9)
    assert not s.may_time_out(None, 0.3, 0.6)
    assert not Schedule(dt=0.1).may_time_out(0.0, 0.3, 0.6)


# --- latency ---------------------------------------------------------------------------------

def test_latency_in_steps_is_rounded_not_truncated():
    """command_latency 0.3 s at dt 0.1 s: 0.3 / 0.1 = 2.9999999999999996, so 3 steps (not 2)."""
    c = SimpleNamespace(dt=0.1, command_latency=0.3, command_timeout=0.5)
    s = Schedule.of(c)
    assert 0.3 / 0.1 < 3.0
    assert s == Schedule(0.1, 3, 0.5)


def test_a_delayed_command_is_due_latency_steps_after_receipt_and_times_out_from_then():
    """
    Latency 5 steps at dt 0.01 s: received at step 12, due at 17.

    Taken up at 17 it counts its timeout from 17 x 0.01 = 0.17 s, taken up at a DOP853 period
    start (step 20) from 0.2 s; without latency from its receipt (0.12 s).
    """
    s = Schedule(dt=0.01, latency_steps=5, timeout=1.0)
    assert s.due(12) == 17
    assert s.since(12, 17) == 17 * 0.01
    assert s.since(12, 20) == 20 * 0.01
    assert Schedule(dt=0.01).since(12, 12) == 12 * 0.01


def test_take_due_returns_the_due_entries_in_order_and_keeps_the_rest():
    """
    Due at 17, 18, 25: nothing is due at 16; at 18 the first two; the one due at 25 stays.

    The two come in order of receipt: the last one, due at 18, is the one to hold.
    """
    q = deque([(17, 'a'), (18, 'b'), (25, 'c')])
    assert commands.take_due(q, 16) == []
    assert commands.take_due(q, 18) == [(17, 'a'), (18, 'b')]
    assert list(q) == [(25, 'c')]


# --- limits ----------------------------------------------------------------------------------

WHEELS = (SimpleNamespace(name='w1', max_torque=0.0), SimpleNamespace(name='w2', max_torque=0.5))


def test_wheel_command_limits():
    """
    Plausibility limit 2 N m: |u| <= 2 on w1 (no max_torque), any finite u on w2.

    2.0 itself passes (only above is rejected); w2 has max_torque 0.5, which clamps its
    command later instead. NaN and a wrong length are rejected.
    """
    assert commands.wheel_command([2.0, 3.0], WHEELS, 2.0) == (2.0, 3.0)
    assert commands.wheel_command([-2.0, -1e9], WHEELS, 2.0) == (-2.0, -1e9)
    with pytest.raises(CommandRejected, match='w1'):
        commands.wheel_command([2.0000001, 0.0], WHEELS, 2.0)
    with pytest.raises(CommandRejected, match='non-finite'):
        commands.wheel_command([0.0, math.nan], WHEELS, 2.0)
    with pytest.raises(CommandRejected, match='1 elements, expected 2'):
        commands.wheel_command([0.0], WHEELS, 2.0)


def test_body_torque_limit_is_on_the_norm():
    """(1.2, 1.6, 0) has norm 2: at the 2 N m limit, passes; (1.2, 1.6, 0.1): 2.0025, rejected."""
    assert commands.body_torque_command([1.2, 1.6, 0.0], 2.0) == (1.2, 1.6, 0.0)
    with pytest.raises(CommandRejected, match='plausibility'):
        commands.body_torque_command([1.2, 1.6, 0.1], 2.0)


# --- the engine and the checker's replay, one case -------------------------------------------

def _config(**changes):
    values = cfg.read_params_file(ROOT / 'config' / 'scenarios' / 'leo_gyrostat.yaml')
    values.update({'publish_rate': 1.0, 'command_latency': 0.2, 'command_timeout': 0.5})
    values.update(changes)
    return cfg.build_config(values)


EXPECTED = [0.0, 0.0] + [0.01] * 5 + [0.0] * 3
"""
Wheel x torque at steps 10..19: received at step 10 (t = 1 s), latency 0.2 s = 2 steps, so due
at 12; timeout 0.5 s from 12 x 0.1: acts at steps 12..16, at step 17 1.7000000000000002 -
1.2000000000000002 = 0.5 >= 0.5 - SLACK.
"""


def test_the_engine_applies_the_schedule_step_by_step():
    """At dt 0.1 s, 10 steps a period: a period, a wheel command, then step by step: EXPECTED."""
    sim = Simulator(_config())
    sim.advance_period()
    assert sim.steps == 10
    sim.set_wheel_command(list(V))
    acted = []
    for _ in range(10):
        sim.step()
        acted.append(sim.u_applied[0])
    assert acted == EXPECTED
    assert sim.held_wheel_command() == ZERO


def test_the_checkers_replay_gives_the_same_schedule():
    """laws.Inputs on the recorded log time of the same command: EXPECTED in period [1, 2)."""
    c = _config()
    replay = SimpleNamespace(k=c.steps_per_publish, schedule=Schedule.of(c), _receipt=[],
                             _due=[])
    msgs = [(1_000_000_000, V)]
    out = laws.Inputs._steps_schedule(replay, msgs, np.array([0.0, 1.0, 2.0, 3.0]), 3,
                                      lambda m: m, c)
    assert out.shape == (3, 10, 3)
    assert out[1, :, 0].tolist() == EXPECTED
    assert not np.any(out[0]) and not np.any(out[2])
    assert replay._receipt == [10] and replay._due == [12]
