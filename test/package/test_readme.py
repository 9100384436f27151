# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""The README is a short tour, and the code a user copies from it runs as written."""

import pathlib
import subprocess
import sys

import pytest

README = pathlib.Path(__file__).resolve().parents[2] / 'README.md'
MAX_LINES = 150
"""The README is a tour; reference and rationale live in docs/ (test_docs.py holds them)."""


def _python_block(section):
    text = README.read_text()
    start = text.index(section)
    return text[start:].split('```python\n', 1)[1].split('```', 1)[0]


@pytest.mark.ros
def test_the_fsw_test_of_testing_your_flight_software_passes_as_copied(tmp_path):
    """The snippet of "Testing your flight software", saved as a file, passes under pytest."""
    f = tmp_path / 'test_copied_from_readme.py'
    f.write_text(_python_block('## Testing your flight software'))
    p = subprocess.run([sys.executable, '-m', 'pytest', '-q', '-p', 'no:cacheprovider', str(f)],
                       capture_output=True, text=True, timeout=300, cwd=tmp_path)
    assert p.returncode == 0, p.stdout + p.stderr
    assert '1 passed' in p.stdout


def test_the_readme_stays_a_short_tour():
    """At most MAX_LINES lines: what grows goes to a page of docs/."""
    n = len(README.read_text().splitlines())
    assert n <= MAX_LINES, f'README.md has {n} lines'
