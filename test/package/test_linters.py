# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
The ament linters (flake8, pep257 from PyPI) plus copyright and package.xml checks.

flake8 and pep257 run in a child interpreter: flake8 forks worker processes, and a fork of
this process after an rclpy test has started its threads (DDS, executors) can deadlock or
abort; in a child the suite passes in any order.
"""

import pathlib
import subprocess
import sys
import xml.etree.ElementTree as ET

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
SOURCES = [ROOT / d for d in ('attitude_sim', 'test', 'bench', 'examples')] + [ROOT / 'setup.py']


def run_linter(code):
    """Run ``code`` (Python, with ``argv`` the sources) in a child interpreter."""
    p = subprocess.run([sys.executable, '-c', code, *map(str, SOURCES)], cwd=ROOT,
                       capture_output=True, text=True, timeout=600)
    return p.returncode, p.stdout + p.stderr


@pytest.mark.tools
def test_flake8():
    """Ament's flake8 settings: 99 columns, single quotes, Google import order."""
    rc, out = run_linter('import sys\n'
                         'from ament_flake8.main import main_with_errors\n'
                         'rc, errors = main_with_errors(argv=sys.argv[1:])\n'
                         'print("\\n".join(errors))\n'
                         'sys.exit(rc)\n')
    assert rc == 0, 'code style errors / warnings:\n' + out


@pytest.mark.tools
def test_pep257():
    """Docstring conventions as ament_pep257 checks them."""
    rc, out = run_linter('import sys\n'
                         'from ament_pep257.main import main\n'
                         'sys.exit(main(argv=sys.argv[1:]))\n')
    assert rc == 0, 'docstring errors:\n' + out


@pytest.mark.tools
def test_copyright():
    """Every Python file starts with the copyright and SPDX licence header."""
    missing = []
    for base in SOURCES:
        for f in ([base] if base.is_file() else sorted(base.rglob('*.py'))):
            head = f.read_text().splitlines()[:2]
            if len(head) < 2 or not head[0].startswith('# Copyright') or \
                    'SPDX-License-Identifier: Apache-2.0' not in head[1]:
                missing.append(str(f.relative_to(ROOT)))
    assert not missing, f'files without the copyright header: {missing}'


@pytest.mark.tools
def test_package_xml():
    """package.xml is well formed, format 3, and declares what the code imports."""
    root = ET.parse(ROOT / 'package.xml').getroot()
    assert root.tag == 'package' and root.get('format') == '3'
    assert root.findtext('name') == 'attitude_sim'
    import attitude_sim
    assert root.findtext('version') == attitude_sim.__version__
    deps = {e.text for e in root.iter() if e.tag.endswith('depend')}
    for dep in ('rclpy', 'geometry_msgs', 'std_msgs', 'sensor_msgs', 'rosgraph_msgs',
                'diagnostic_msgs', 'std_srvs', 'python3-numpy', 'python3-scipy'):
        assert dep in deps, f'package.xml lacks {dep}'
    assert root.find('export/build_type').text == 'ament_python'
