# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""A recording with what the checks read of it: its configuration, plant and arrays."""

from __future__ import annotations

from typing import Any

from attitude_sim import config as cfg
from attitude_sim.check import reader
from attitude_sim.engine import plant_of
import numpy as np
from numpy.typing import NDArray


class Context:
    """A recording with its configuration, plant (model, layout, wheels) and arrays."""

    notes: list[str]
    """Lines printed before the table (set by :func:`.checker.run_checks`)."""
    invariant_tol: float
    """The scenario's tolerance of the invariant's drift (set by :func:`.checker.run_checks`)."""

    def __init__(self, rec: reader.Recording) -> None:
        self.rec = rec
        self.params: dict[str, Any] = rec.parameters
        self.config = cfg.build_config({k: v for k, v in self.params.items()
                                        if k in cfg.SPECS})
        self.plant = plant_of(self.config)
        self.model = self.plant.model
        self.orbit = self.config.orbit
        self.s = reader.series(rec)
        self.J: NDArray[np.float64] = np.array(self.config.inertia).reshape(3, 3)

    def state(self, i: int) -> list[float]:
        """Model state at sample i (whole: q, w, h, wheel angles; else q, w only)."""
        s = self.s
        y = list(s.q_NB[i]) + list(s.omega[i])
        if self.plant.state_recorded:
            y += list(s.h[i]) + list(s.wheel_angle[i])
        return y

    def principal(self) -> NDArray[np.float64]:
        """Principal moments of the recorded inertia in the body axes (must be diagonal)."""
        return np.diag(self.J)

    @property
    def externally_driven(self) -> bool | int | np.bool_:
        """Tell whether an external torque (body, disturbance, rods) or a wheel torque acted."""
        return (any(self.config.body_torque) or bool(self.rec.topic('body_torque_cmd'))
                or bool(self.rec.topic('magnetorquer_cmd'))
                or self.config.environment.has_torques
                or (self.s.effort.size and np.any(self.s.effort != 0.0)))
