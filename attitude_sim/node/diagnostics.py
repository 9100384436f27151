# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""The node's ``/diagnostics`` status (:class:`Diagnostics`): drift, RTF, overruns, rejections."""

import time
from typing import Optional

from attitude_sim.node import messages as msgs


class Diagnostics:
    """
    The ``/diagnostics`` status of :class:`attitude_sim.node.sim_node.AttitudeSimNode`.

    A part of the node (a base class of it), not a node of its own: the node calls
    :meth:`_init_diagnostics` once it is built and :meth:`publish_diagnostics` from a timer;
    the status reads the node's ``sim``, ``config``, ``recorder`` and counters (pacing's
    included) and is published and recorded through the node's ``_emit``.
    """

    def _init_diagnostics(self):
        """Start the real-time factor's window now; no rejected period reported yet."""
        self._diag_rejected_periods = 0
        self._rtf_window = (time.monotonic(), 0.0)
        self.real_time_factor = float('nan')

    def publish_diagnostics(self) -> None:
        """Publish the /diagnostics status: invariant drift, RTF, overruns, rejections."""
        now = time.monotonic()
        w0, s0 = self._rtf_window
        if now > w0:
            self.real_time_factor = (self.sim.t - s0) / (now - w0)
        self._rtf_window = (now, self.sim.t)
        drift = self.sim.invariant_drift()
        sat = [n for n, s in zip(self.sim.wheel_names, self.sim.saturated) if s]
        warnings = []
        if self.overruns:
            warnings.append(f'{self.overruns} real-time overruns')
        if sat:
            warnings.append('saturated wheels: ' + ','.join(sat))
        if self.rejected_commands:
            warnings.append(f'{self.rejected_commands} commands rejected')
        if 1e-6 < drift <= 1e-3:
            warnings.append(f'invariant drift {drift:.1e} above 1e-6')
        if self.lockstep_timeouts:
            warnings.append(f'not reproducible: lockstep_timeout advanced '
                            f'{self.lockstep_timeouts} periods')
        errors = []
        if drift > 1e-3:
            errors.append(f'invariant drift {drift:.1e} above 1e-3')
        if self.sim.rejected_periods > self._diag_rejected_periods:
            errors.append('a held command was rejected: ' + self.sim.last_rejection)
            self._diag_rejected_periods = self.sim.rejected_periods
        if self.recording_error is not None:
            errors.append(f'recording failed: {self.recording_error}')
        level, summary = msgs.OK, 'ok'
        if errors:
            level, summary = msgs.ERROR, '; '.join(errors + warnings)
        elif warnings:
            level, summary = msgs.WARN, '; '.join(warnings)
        values = [('sim_time', f'{self.sim.t:.6f}'),
                  ('real_time_factor', f'{self.real_time_factor:.3f}'),
                  ('overruns', self.overruns),
                  ('received_commands', self.received_commands),
                  ('rejected_commands', self.rejected_commands),
                  ('rejected_periods', self.sim.rejected_periods),
                  ('saturated_wheels', ','.join(sat)),
                  ('invariant', self.sim.invariant_name()),
                  ('invariant_relative_drift', f'{drift:.3e}'),
                  ('resets', self.sim.resets),
                  ('paused', self.paused),
                  ('lockstep_heartbeats', self.heartbeats),
                  ('lockstep_timeouts', self.lockstep_timeouts),
                  ('lockstep_fsw', self.config.lockstep_fsw if self.config.lockstep else ''),
                  ('deterministic', self.determinism()),
                  ('recording', self.recording_status())]
        m = msgs.diagnostics_message(self.sim.t, self.get_fully_qualified_name(), level,
                                     summary, values)
        self._emit({'/diagnostics': m}, self.sim.t)

    def determinism(self) -> str:
        """``yes``, or ``no: <why>`` (the diagnostics value; the recording has it too)."""
        if not self.config.lockstep:
            return 'no: not in lockstep (paced by the wall clock)'
        if self.config.lockstep_timeout > 0.0:
            return (f'no: lockstep_timeout {self.config.lockstep_timeout:g} s (wall clock), '
                    f'{self.lockstep_timeouts} periods advanced by it')
        return 'yes'

    @property
    def recording_error(self) -> Optional[str]:
        """Why the recording stopped (a sentence), or None."""
        return None if self.recorder is None else self.recorder.error

    def recording_status(self) -> str:
        """``off``, ``ok`` or ``failed: ...`` (the diagnostics value)."""
        if self.recorder is None:
            return 'off'
        error = self.recorder.error
        return 'ok' if error is None else f'failed: {error}'
