# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""The README's code a user copies runs as written."""

import pathlib
import subprocess
import sys

import pytest

README = pathlib.Path(__file__).resolve().parents[2] / 'README.md'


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
