# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
CDR (XCDR1, little endian) of the recorded and published messages, used by node and recorder.

:mod:`.fastcdr` packs the state messages directly; :mod:`.exact` cuts rclpy's serialized
output to its exact length with zeroed padding.
"""
