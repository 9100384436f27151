# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
