# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
Monte Carlo campaigns of closed-loop sessions on Dask (``attitude_sim_campaign``).

:mod:`.spec` the campaign file, :mod:`.draws` the dispersions (a function of (seed, case)),
:mod:`.case` one lockstep session recorded, checked and measured, :mod:`.metrics` the per-case
metrics, :mod:`.domains` ROS domain ids per running case, :mod:`.results` the results table,
:mod:`.run` the Dask engine and the command line, :mod:`.report` ``report.md``.
"""
