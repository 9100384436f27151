# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""attitude_sim_sweep --dask: the batch cut into Dask tasks gives the one-process result."""

from attitude_sim import sweep
import numpy as np
import pytest

pytestmark = pytest.mark.slow  # Dask clusters and batches of thousands of runs


def test_chunked_gg_stability_equals_one_process_exactly():
    """1000 random (k1, k3) in chunks of 137 on 2 workers: bit-identical growth and analysis."""
    rng = np.random.default_rng(3)
    k1 = rng.uniform(-0.95, 0.95, 1000)
    k3 = rng.uniform(-0.95, 0.95, 1000)
    one = sweep.gg_chunk(k1, k3, 1.0, 60.0)
    # exact: each spacecraft's arithmetic is element-wise, whatever the length of its batch
    many = sweep.chunked(sweep.gg_chunk, (k1, k3), 137, 1.0, 60.0, workers=2)
    for a, b in zip(one, many):
        np.testing.assert_array_equal(a, b)
    assert np.ptp(one[0]) > 1.0  # not a constant: bounded and diverging points both present


def test_chunked_fuel_slug_and_command_line_equal_one_process(capsys):
    """The Problem 6.8 map chunked equals one batch; the CLI's --dask run gives the same map."""
    w1 = np.linspace(0.1, 0.15, 101)
    one = sweep.fuel_slug_map(w1, 50.0, 0.02)
    many = sweep.chunked(sweep.fuel_slug_map, (w1,), 13, 50.0, 0.02, workers=2)
    np.testing.assert_array_equal(one, many)
    args = ['fuel-slug', '--points', '21', '--t-end', '600', '--verbose']
    rc1 = sweep.main(args)
    out1 = capsys.readouterr().out
    rc2 = sweep.main(args + ['--dask', '--chunk', '5', '--workers', '2'])
    out2 = capsys.readouterr().out
    assert rc1 == rc2
    # the per-point lines are identical; only the timing line differs
    assert [ln for ln in out1.splitlines() if ln.startswith('w1(0)')] == \
        [ln for ln in out2.splitlines() if ln.startswith('w1(0)')]
