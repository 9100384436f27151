# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
The type checker on the annotated modules: mypy with the repository's ``mypy.ini``.

``mypy.ini`` lists the modules (``files``) and their settings; mypy (pinned in
``requirements-test.txt``) runs in a child interpreter from the repository root, so that it
checks this tree, not an installed copy, and caches in ``.cache/mypy``.
"""

import configparser
import importlib.util
import os
import pathlib
import re
import subprocess
import sys

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
CONFIG = ROOT / 'mypy.ini'


def typed_files():
    """Return the files ``mypy.ini`` has mypy check."""
    ini = configparser.ConfigParser()
    ini.read(CONFIG)
    return [f.strip() for f in ini['mypy']['files'].split(',') if f.strip()]


def test_typed_files_exist_and_ship_the_marker():
    """Every file of mypy.ini exists, and the package declares its hints (PEP 561 py.typed)."""
    missing = [f for f in typed_files() if not (ROOT / f).is_file()]
    assert not missing, f'mypy.ini lists files that do not exist: {missing}'
    assert (ROOT / 'attitude_sim' / 'py.typed').is_file()
    assert 'py.typed' in (ROOT / 'setup.py').read_text()   # package_data: shipped


@pytest.mark.tools
def test_mypy():
    """The annotated modules type-check: mypy reports no error in any of them."""
    if importlib.util.find_spec('mypy') is None:
        pytest.skip('mypy is not installed: pip install -r requirements-test.txt')
    env = dict(os.environ)
    env['PYTHONPATH'] = os.pathsep.join([str(ROOT)] + [p for p in [env.get('PYTHONPATH')] if p])
    p = subprocess.run([sys.executable, '-m', 'mypy', '--config-file', str(CONFIG)], cwd=ROOT,
                       env=env, capture_output=True, text=True, timeout=600)
    out = p.stdout + p.stderr
    assert p.returncode == 0, 'mypy found type errors:\n' + out
    checked = re.search(r'no issues found in (\d+) source files', out)
    assert checked and int(checked.group(1)) == len(typed_files()), out
