# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
The documentation holds: README.md and docs/ say what the code does, and cite only themselves.

- every relative link and anchor of README.md and docs/*.md resolves; every anchor of
  ``docs/conventions.md`` the code cites exists; no citation of documents users do not have;
- docs/interfaces.md lists exactly the parameters the node declares (name, type, default,
  range, writable), the console scripts of setup.py, the example controller's parameters, and,
  from a node built here, its topics (type, direction, QoS), services and /diagnostics keys;
- the code blocks a user copies run (docs/testing.md's tests pass under pytest), the campaign
  excerpt is the shipped file's, and the repository paths the pages name exist.
"""

import ast
import pathlib
import re
import subprocess
import sys

from attitude_sim import config as cfg
import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
DOCS = ROOT / 'docs'
CONVENTIONS = DOCS / 'conventions.md'
INTERFACES = DOCS / 'interfaces.md'
TESTING = DOCS / 'testing.md'
PRODUCT = ('attitude_sim', 'config', 'bench', 'examples')
PAGES = [ROOT / 'README.md'] + sorted(DOCS.glob('*.md'))
RCLPY_OWN = {'use_sim_time', 'start_type_description_service'}
"""Parameters every rclpy node declares itself (not the simulator's)."""


def _product_files():
    for part in PRODUCT:
        for f in sorted((ROOT / part).rglob('*')):
            if f.is_file() and f.suffix in ('.py', '.yaml', '.md', '.xml', '.txt'):
                yield f


def _prose(markdown):
    """Return the lines of a Markdown text outside fenced code blocks."""
    out, fenced = [], False
    for line in markdown.splitlines():
        if line.lstrip().startswith('```'):
            fenced = not fenced
            continue
        if not fenced:
            out.append(line)
    return out


def _blocks(markdown, lang):
    """Return the fenced code blocks of a language (```python ... ```), in order."""
    return re.findall(rf'^```{lang}\n(.*?)^```', markdown, re.S | re.M)


def _anchors(markdown):
    """Return the anchors of a Markdown file's headings, as GitHub makes them."""
    out, seen = set(), {}
    for line in _prose(markdown):
        m = re.match(r'#+ (.*)', line)
        if m:
            text = re.sub(r'[^\w\- ]', '', m.group(1).strip().lower()).replace(' ', '-')
            n = seen.get(text, 0)
            seen[text] = n + 1
            out.add(text if n == 0 else f'{text}-{n}')
    return out


def _links(markdown):
    """Yield the targets of the Markdown links outside code blocks and code spans."""
    for line in _prose(markdown):
        line = re.sub(r'`[^`]*`', '', line)
        yield from re.findall(r'\[[^\]]*\]\(([^)\s]+)\)', line)


def _cells(line):
    """Return the cells of a Markdown table row (an escaped pipe is no separator)."""
    return [c.strip().replace('\\|', '|') for c in re.split(r'(?<!\\)\|', line.strip())[1:-1]]


def _table(markdown, heading):
    """Return the body rows (lists of cells) of the first table after the line ``heading``."""
    lines = markdown.splitlines()
    start = lines.index(heading)
    rows, inside = [], False
    for line in lines[start + 1:]:
        if line.startswith('|'):
            inside = True
            rows.append(_cells(line))
        elif inside:
            break
        elif line.startswith('#'):
            break
    assert len(rows) > 2, f'no table under {heading!r}'
    return rows[2:]   # the header and its --- line


def _code(cell):
    """Return the text of a cell that is one code span (`x`), else the cell."""
    m = re.fullmatch(r'`([^`]*)`', cell)
    return m.group(1) if m else cell


# --- links, anchors, citations -------------------------------------------------------------

def test_every_cited_anchor_of_the_conventions_exists():
    """Each ``docs/conventions.md#anchor`` the code cites is a heading of that page."""
    anchors = _anchors(CONVENTIONS.read_text())
    cited = {}
    for f in _product_files():
        for a in re.findall(r'docs/conventions\.md#([\w-]+)', f.read_text()):
            cited.setdefault(a, f.relative_to(ROOT))
    assert cited, 'no citation of docs/conventions.md found'
    missing = {a: str(f) for a, f in cited.items() if a not in anchors}
    assert not missing, missing


def test_the_checker_cites_anchors_of_the_conventions():
    """The anchors the checker's output cites (its equation column) stay where they are."""
    anchors = _anchors(CONVENTIONS.read_text())
    assert {'units', 'frames', 'orbit', 'quaternions', 'euler-angles', 'body-rate', 'inertia',
            'wheels', 'limits', 'time-and-stamps'} <= anchors


def test_no_citation_of_documents_users_do_not_have():
    """No "SPEC 1", "SPEC section 3" or issue numbers in the code, configs, benches, docs."""
    pattern = re.compile(r'\bSPEC\b(?!S)|\b[Ii]ssue [0-9]|\bissue #?[0-9]|#[0-9]+\b')
    bad = []
    for f in list(_product_files()) + PAGES:
        for i, line in enumerate(f.read_text().splitlines(), 1):
            hit = pattern.search(line)
            # '#<digits>' only in the pages (code has colours, comments such as '# 1')
            if hit and (hit.group(0)[0] != '#' or f in PAGES):
                bad.append(f'{f.relative_to(ROOT)}:{i}: {line.strip()}')
    assert not bad, bad


def test_every_relative_link_and_anchor_resolves():
    """Every link of README.md and docs/*.md to a file of the repository, or an anchor, exists."""
    bad = []
    for page in PAGES:
        for target in _links(page.read_text()):
            if re.match(r'[a-z]+:', target):
                continue  # https:, mailto:: not ours
            path, _, anchor = target.partition('#')
            dest = (page.parent / path).resolve() if path else page
            if not dest.exists():
                bad.append(f'{page.relative_to(ROOT)}: {target}: no such file')
            elif anchor:
                if dest.suffix != '.md':
                    bad.append(f'{page.relative_to(ROOT)}: {target}: anchor into a non-page')
                elif anchor not in _anchors(dest.read_text()):
                    bad.append(f'{page.relative_to(ROOT)}: {target}: no such heading')
    assert not bad, bad


def test_the_readme_links_every_page():
    """The README's "where to read on" reaches every page of docs/."""
    linked = {(ROOT / t.partition('#')[0]).resolve()
              for t in _links((ROOT / 'README.md').read_text()) if t.startswith('docs/')}
    missing = [p.name for p in DOCS.glob('*.md') if p.resolve() not in linked]
    assert not missing, missing


def test_the_repository_paths_the_pages_name_exist():
    """A path in a code span (`attitude_sim/...`, `test/...`, `config/...`) is in the tree."""
    tops = ('attitude_sim', 'config', 'test', 'bench', 'examples', 'docs')
    bad = []
    for page in PAGES:
        for span in re.findall(r'`([^`\s]+)`', '\n'.join(_prose(page.read_text()))):
            path = span.split('#')[0].rstrip('.,:;)')
            if path.split('/')[0] in tops and '/' in path and not re.search(r'[<>*{}$]', path):
                if not (ROOT / path).exists():
                    bad.append(f'{page.relative_to(ROOT)}: {path}')
    assert not bad, bad


# --- docs/interfaces.md against the code ----------------------------------------------------

def _default(p):
    d = p.default
    if d is None:
        return 'required'
    if isinstance(d, bool):
        return '`true`' if d else '`false`'
    if isinstance(d, str):
        return f'`{d}`' if d else "`''`"
    if isinstance(d, list):
        return '`[' + ', '.join(repr(x) for x in d) + ']`'
    return f'`{d!r}`'


def _range(p):
    return '—' if p.low is None else f'[{p.low:g}, {p.high:g}]'


def parameter_rows():
    """Return {name: (type, default, range, set)} of the parameter table of interfaces.md."""
    rows = _table(INTERFACES.read_text(), '## Parameters')
    out = {}
    for r in rows:
        name = _code(r[0])
        assert name not in out, f'{name} listed twice'
        out[name] = tuple(r[1:5])
    return out


def test_the_parameter_table_is_the_code_s():
    """Every parameter of config.PARAMETERS is in interfaces.md, as declared, and no other."""
    table = parameter_rows()
    declared = {p.name: (p.type, _default(p), _range(p), '' if p.read_only else 'yes')
                for p in cfg.PARAMETERS}
    assert sorted(table) == sorted(declared), (
        f'missing: {sorted(set(declared) - set(table))}, '
        f'not declared: {sorted(set(table) - set(declared))}')
    wrong = {n: (table[n], declared[n]) for n in declared if table[n] != declared[n]}
    assert not wrong, wrong


def _console_scripts():
    """Return {name: module} of setup.py's console_scripts (read from its source)."""
    tree = ast.parse((ROOT / 'setup.py').read_text())
    for node in ast.walk(tree):
        if isinstance(node, ast.Dict):
            for k, v in zip(node.keys, node.values):
                if isinstance(k, ast.Constant) and k.value == 'console_scripts':
                    entries = [e.value for e in v.elts]
                    return {e.split('=')[0].strip(): e.split('=')[1].split(':')[0].strip()
                            for e in entries}
    raise AssertionError('no console_scripts in setup.py')


def test_every_console_script_is_in_the_executables_table():
    """The executables table lists each console script of setup.py with its module, no other."""
    rows = _table(INTERFACES.read_text(), '## Executables')
    table = {_code(r[0]): _code(r[1]) for r in rows}
    assert table == _console_scripts()


def test_the_example_controller_table_is_its_parameters():
    """The example controller's parameter table: its PARAMETERS, names and defaults."""
    # read from the source, not imported: the module imports rclpy, this test needs no ROS
    src = ROOT / 'attitude_sim' / 'node' / 'example_controller.py'
    declared = next(ast.literal_eval(n.value) for n in ast.parse(src.read_text()).body
                    if isinstance(n, ast.Assign)
                    and getattr(n.targets[0], 'id', '') == 'PARAMETERS')
    rows = _table(INTERFACES.read_text(), '## Example controller')
    table = {_code(r[0]): _code(r[1]) for r in rows}
    assert table == {name: repr(default) for name, default, _ in declared}


def test_the_adcs_table_is_its_parameters():
    """The reference ADCS's parameter table: adcs.controller.PARAMETERS and the node's own."""
    from attitude_sim.adcs.controller import PARAMETERS
    rows = _table(INTERFACES.read_text(), '### ADCS parameters')
    table = {_code(r[0]): _code(r[1]) for r in rows if _code(r[0]) in {
        p[0] for p in PARAMETERS} | {'mode_log'}}
    assert table == {**{name: repr(default) for name, default, _ in PARAMETERS},
                     'mode_log': "''"}


def _qos(profile):
    return (f'{profile.reliability.name.lower().replace("_", " ")}, '
            f'{profile.durability.name.lower().replace("_", " ")}, depth {profile.depth}')


def _type_name(cls):
    kind = cls.__module__.split('.')
    return f'{kind[0]}/{kind[1]}/{cls.__name__}'


@pytest.fixture(scope='module')
def node():
    """Build a simulator node with every topic it can have: wheels, rods, sensors, environment."""
    import rclpy
    from rclpy.parameter import Parameter
    from attitude_sim.node.sim_node import AttitudeSimNode
    params = cfg.read_params_file(ROOT / 'config' / 'scenarios' / 'leo_sensors.yaml')
    params['publish_clock'] = True
    # the environment with the field and every disturbance term (one plate suffices)
    params.update({'orbit.epoch': '2026-03-20T12:00:00Z', 'environment.magnetic_field': 'igrf',
                   'disturbances.residual_dipole': [0.0, 0.0, 0.1], 'disturbances.drag': True,
                   'disturbances.srp': True, 'facets.names': ['plate'], 'facets.area': [1.0],
                   'facets.normals': [1.0, 0.0, 0.0], 'facets.centers': [0.1, 0.0, 0.0]})
    # the magnetorquers (their command and state topics) and the magnetometer
    params.update({'magnetorquers.names': ['rod'], 'magnetorquers.axes': [1.0, 0.0, 0.0],
                   'magnetorquers.max_dipole': [0.2], 'sensors.magnetometer.rate': 10.0})
    params['sensors.sun.rate'] = 1.0   # the sun sensor's two topics
    context = rclpy.Context()
    rclpy.init(context=context)
    n = AttitudeSimNode(context=context, parameter_overrides=[
        Parameter(k, value=cfg.parameter_value(k, v)) for k, v in params.items()])
    try:
        yield n
    finally:
        n.destroy_node()
        rclpy.shutdown(context=context)


@pytest.mark.ros
def test_the_parameter_table_is_what_the_node_declares(node):
    """The names of the parameter table are the parameters a running node has, rclpy's aside."""
    declared = {name for name in node.get_parameters_by_prefix('')
                if name not in RCLPY_OWN and not name.startswith('qos_overrides.')}
    assert sorted(parameter_rows()) == sorted(declared)


@pytest.mark.ros
def test_the_topic_table_is_what_the_node_publishes_and_subscribes(node):
    """Topic, type, direction and QoS of every row are the node's, and every topic has a row."""
    rows = _table(INTERFACES.read_text(), '## Topics')
    table = {}
    for r in rows:
        name = _code(r[0])
        table['/' + name.lstrip('/')] = (_code(r[1]), r[2], r[3])
    ours = {}
    for pub in node.publishers:
        if pub.topic_name not in ('/rosout', '/parameter_events'):
            ours[pub.topic_name] = (_type_name(pub.msg_type), 'pub', _qos(pub.qos_profile))
    for sub in node.subscriptions:
        ours[sub.topic_name] = (_type_name(sub.msg_type), 'sub', _qos(sub.qos_profile))
    assert table == ours


@pytest.mark.ros
def test_the_service_table_is_what_the_node_serves(node):
    """The node's own services (not rclpy's parameter services) are the table's."""
    rows = _table(INTERFACES.read_text(), '## Services')
    table = {node.resolve_service_name(_code(r[0])): _code(r[1]) for r in rows}
    ours = {node.resolve_service_name(s.srv_name): _type_name(s.srv_type) for s in node.services
            if not _type_name(s.srv_type).startswith(('rcl_interfaces/',
                                                      'type_description_interfaces/'))}
    assert table == ours


@pytest.mark.ros
def test_the_diagnostics_table_is_what_the_node_reports(node):
    """The keys of the /diagnostics table are the keys of the node's status, in its order."""
    pub = next(p for p in node.publishers if p.topic_name == '/diagnostics')
    sent = []
    pub.publish = sent.append   # this publisher only: catch the message the node builds
    try:
        node.publish_diagnostics()
    finally:
        del pub.publish
    keys = [kv.key for kv in sent[0].status[0].values]
    rows = _table(INTERFACES.read_text(), '## Diagnostics')
    assert [_code(r[0]) for r in rows] == keys


# --- code a user copies ------------------------------------------------------------------------

@pytest.mark.ros
@pytest.mark.parametrize('index', range(len(_blocks(TESTING.read_text(), 'python'))))
def test_the_tests_of_testing_md_pass_as_copied(tmp_path, index):
    """Each python block of docs/testing.md, saved as a test file, passes under pytest."""
    block = _blocks(TESTING.read_text(), 'python')[index]
    f = tmp_path / f'test_copied_from_docs_{index}.py'
    f.write_text(block)
    p = subprocess.run([sys.executable, '-m', 'pytest', '-q', '-p', 'no:cacheprovider', str(f)],
                       capture_output=True, text=True, timeout=300, cwd=tmp_path)
    assert p.returncode == 0, p.stdout + p.stderr
    assert re.search(r'\b[1-9]\d* passed', p.stdout) and 'failed' not in p.stdout, p.stdout


def test_the_campaign_excerpt_is_the_shipped_file():
    """Every line of docs/campaigns.md's YAML block but those with '...' is in the file."""
    def lines(text):
        return [ln.split('#')[0].rstrip() for ln in text.splitlines()
                if ln.split('#')[0].strip()]
    shipped = set(lines((ROOT / 'config' / 'campaigns' / 'slew_dispersions.yaml').read_text()))
    block = _blocks((DOCS / 'campaigns.md').read_text(), 'yaml')[0]
    excerpt = [ln for ln in lines(block) if '...' not in ln]
    assert excerpt
    missing = [ln for ln in excerpt if ln not in shipped]
    assert not missing, missing
