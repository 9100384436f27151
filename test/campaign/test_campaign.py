# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
Monte Carlo campaigns (docs/campaigns.md): draws, metrics, the case runner and the Dask engine.

The campaigns run 8 short lockstep cases (60 s simulated at 2 Hz) of a deterministic test FSW
(``test/campaign_fsw.py``) on ROS domains 62..89, on a LocalCluster of 2 workers and on a
scheduler and workers started as separate processes.
"""

import json
import math
import os
import pathlib
import signal
import subprocess
import sys
import time

from attitude_sim import domains
from attitude_sim.campaign import case as case_mod
from attitude_sim.campaign import draws, metrics, report, results, run, spec
from attitude_sim.kinematics import quaternion as quat
import numpy as np
import pyarrow.parquet as pq
import pytest
import yaml

ROOT = pathlib.Path(__file__).resolve().parents[2]
FSW = pathlib.Path(__file__).resolve().parents[1] / 'campaign_fsw.py'
DOMAINS = [62, 89]
N = 8


def campaign_doc(**changes):
    """Return the test campaign: 8 cases; case 7 has an integrator.dt the node refuses."""
    doc = {
        'name': 'test_campaign',
        'scenario': 'leo_gyrostat',
        'parameters': {'scenario': 'custom', 'publish_rate': 2.0,
                       'initial.quaternion': list(quat.from_axis_angle((1.0, 1.0, 0.5),
                                                                       math.radians(30.0)))},
        'cases': N,
        'seed': 7,
        'dispersions': {
            'inertia': {'normal': {'sigma': [5.0, 6.0, 4.0]}},
            'initial.quaternion': {'rotation': {'sigma_deg': 3.0}},
            'initial.body_rate': {'normal': {'sigma': 0.0005}},
            # dt 0.3 s does not divide the 0.5 s publish period: case 7 is refused (exit 2)
            'integrator.dt': {'list': {'values': [0.1] * 7 + [0.3], 'mode': 'cycle'}},
        },
        'fsw': {'executable': sys.executable, 'args': [str(FSW)],
                'parameters': {'kp': 0.25, 'kd': 9.0, 'max_torque': 0.2}},
        'stop': {'after': 60.0, 'timeout': 120.0},
        'metrics': {'final_attitude_error': {'max': 30.0},
                    'settling_time': {'threshold': 15.0, 'max': 60.0},
                    'final_rate_error': {'max': 1.0},
                    'peak_wheel_momentum': {'max': 5.0},
                    'peak_wheel_torque': {'max': 0.2},
                    'saturation_time': {'max': 60.0}},
        'domains': DOMAINS,
    }
    doc.update(changes)
    return doc


def resolved(**changes):
    """Return the test campaign, resolved."""
    return spec.resolve(campaign_doc(**changes), ROOT)


def write_campaign(path, **changes):
    """Write the test campaign as a YAML file; return its path."""
    path.write_text(yaml.safe_dump(campaign_doc(**changes)))
    return str(path)


def table(out):
    """results.parquet as {column: list}."""
    return pq.read_table(str(pathlib.Path(out) / 'results.parquet')).to_pydict()


def deterministic(cols):
    """Keep the columns that must not depend on scheduling (NaN as 'nan': equal compares)."""
    def same(x):
        return 'nan' if isinstance(x, float) and math.isnan(x) else x
    return {k: [same(x) for x in v] for k, v in cols.items() if k not in results.NONDETERMINISTIC}


# --- draws -----------------------------------------------------------------------------------

def test_shipped_campaigns_resolve():
    """Every file of config/campaigns/ is valid: its scenario, parameter and metric names."""
    files = sorted((ROOT / 'config' / 'campaigns').glob('*.yaml'))
    assert files
    for f in files:
        s = spec.load(f)
        assert s['cases'] >= 1 and s['dispersions']
        draws.draw_case(s, 0)


def test_draws_depend_only_on_seed_and_case():
    """Case i's draws are the same in any order, alone, and with another dispersion added."""
    s = resolved()
    forward = [draws.draw_case(s, i) for i in range(N)]
    backward = [draws.draw_case(s, i) for i in reversed(range(N))][::-1]
    assert forward == backward
    assert draws.draw_case(s, 5) == forward[5]
    more = resolved(dispersions=dict(campaign_doc()['dispersions'],
                                     **{'orbit.altitude': {'uniform': {'half_width': 1e4}}}))
    for i in range(N):
        a, b = forward[i][2], draws.draw_case(more, i)[2]
        assert {k: v for k, v in b.items() if k != 'orbit.altitude'} == a
    other_seed = resolved(seed=8)
    assert draws.draw_case(other_seed, 0)[2] != forward[0][2]


@pytest.mark.slow
def test_normal_uniform_list_statistics():
    """Sample mean and std of 4000 cases within 4 standard errors of what the file asks."""
    s = resolved(dispersions={
        'inertia': {'normal': {'sigma': [5.0, 1.0, 0.0, 1.0, 6.0, 0.0, 0.0, 0.0, 4.0]}},
        'initial.body_rate': {'uniform': {'low': [-1e-3, 0.0, 2e-3], 'high': [1e-3, 0.0, 4e-3]}},
        'orbit.altitude': {'list': {'values': [4e5, 5e5, 6e5, 7e5]}}})
    m = 4000
    J = np.array([draws.draw_case(s, i)[0]['inertia'] for i in range(m)]).reshape(m, 3, 3)
    np.testing.assert_array_equal(J, J.transpose(0, 2, 1))  # products drawn once, mirrored
    base = np.array([100.0, 120.0, 80.0])
    for k, sig in enumerate((5.0, 6.0, 4.0)):
        x = J[:, k, k]
        # standard error of the mean sig/sqrt(m), of the std about sig/sqrt(2m)
        assert abs(x.mean() - base[k]) < 4 * sig / math.sqrt(m)
        assert abs(x.std(ddof=1) - sig) < 4 * sig / math.sqrt(2 * m)
    assert abs(J[:, 0, 1].std(ddof=1) - 1.0) < 4 / math.sqrt(2 * m)
    assert np.all(J[:, 0, 2] == 0.0)
    w = np.array([draws.draw_case(s, i)[0]['initial.body_rate'] for i in range(m)])
    assert w[:, 0].min() >= -1e-3 and w[:, 0].max() <= 1e-3 and np.all(w[:, 1] == 0.0)
    # uniform on [2e-3, 4e-3]: mean 3e-3, std 2e-3/sqrt(12)
    assert abs(w[:, 2].mean() - 3e-3) < 4 * (2e-3 / math.sqrt(12)) / math.sqrt(m)
    alt = [draws.draw_case(s, i)[0]['orbit.altitude'] for i in range(m)]
    counts = np.array([alt.count(v) for v in (4e5, 5e5, 6e5, 7e5)])
    assert counts.sum() == m and np.all(np.abs(counts - m / 4) < 4 * math.sqrt(m * 3 / 16))


@pytest.mark.slow
def test_rotation_dispersion_rms_angle_and_axes():
    """One sigma: RMS angle sigma, isotropic axis; three sigmas: per-axis rotation vector."""
    m = 4000
    base = quat.from_axis_angle((0.0, 0.0, 1.0), 0.5)
    s = resolved(parameters={'initial.quaternion': list(base)},
                 dispersions={'initial.quaternion': {'rotation': {'sigma_deg': 2.0}}})
    rows = [draws.draw_case(s, i) for i in range(m)]
    ang = np.array([math.degrees(quat.angle_between(base, tuple(r[0]['initial.quaternion'])))
                    for r in rows])
    np.testing.assert_allclose(ang, [r[2]['initial.quaternion.angle_deg'] for r in rows],
                               atol=1e-9)
    # E[angle^2] = sigma^2; the std of angle^2 is sqrt(2) sigma^2 (chi-square, 1 dof)
    assert abs(np.mean(ang ** 2) - 4.0) < 4 * math.sqrt(2) * 4.0 / math.sqrt(m)
    axes = np.array([[r[2][f'initial.quaternion.rot_{a}_deg'] for a in 'xyz'] for r in rows])
    axes /= np.linalg.norm(axes, axis=1)[:, None]
    assert np.all(np.abs(axes.mean(axis=0)) < 4 / math.sqrt(3 * m))  # uniform on the sphere
    s3 = resolved(dispersions={'initial.quaternion': {'rotation': {'sigma_deg': [1.0, 0.0,
                                                                                 3.0]}}})
    rv = np.array([[draws.draw_case(s3, i)[2][f'initial.quaternion.rot_{a}_deg'] for a in 'xyz']
                   for i in range(m)])
    assert np.all(rv[:, 1] == 0.0)
    for k, sig in ((0, 1.0), (2, 3.0)):
        assert abs(rv[:, k].std(ddof=1) - sig) < 4 * sig / math.sqrt(2 * m)


@pytest.mark.parametrize('changes,key', [
    ({'dispersions': {'inertai': {'normal': {'sigma': 1.0}}}}, 'dispersions.inertai'),
    ({'dispersions': {'inertia': {'gauss': {'sigma': 1.0}}}}, 'dispersions.inertia'),
    ({'dispersions': {'inertia': {'normal': {'sigma': [1.0, 2.0]}}}}, 'dispersions.inertia.sigma'),
    # an asymmetric sigma would make J asymmetric
    ({'dispersions': {'inertia': {'normal': {'sigma': [1.0, 1.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0,
                                                       1.0]}}}}, 'dispersions.inertia.sigma'),
    ({'dispersions': {'orbit.altitude': {'uniform': {'low': 2.0, 'high': 1.0}}}},
     'dispersions.orbit.altitude'),
    ({'dispersions': {'fsw.gain': {'normal': {'sigma': 1.0}}}}, 'dispersions.fsw.gain'),
    ({'parameters': {'lockstep': False}}, 'parameters.lockstep'),
    ({'metrics': {'settling_time': {'max': 1.0}}}, 'metrics.settling_time'),
    ({'metrics': {'pointing': {'max': 1.0}}}, 'metrics.pointing'),
    ({'fsw': {'executable': 'no_such_program_13'}}, 'fsw.executable'),
    ({'fsw': {'python': 'nomodule'}}, 'fsw.python'),
    ({'seed': -1}, 'seed'),
    ({'stop': {'after': 0.0}}, 'stop.after'),
    ({'scenario': 'no_such_scenario'}, 'scenario'),
    ({'scenario': 'no_such_file.yaml'}, 'scenario'),
])
def test_invalid_campaign_names_the_key(changes, key):
    """Each broken rule is a CampaignError naming the key."""
    with pytest.raises(spec.CampaignError) as e:
        resolved(**changes)
    assert e.value.key == key, str(e.value)


# --- metrics ---------------------------------------------------------------------------------

class _Series:
    def __init__(self, **kw):
        self.__dict__.update(kw)


def test_metrics_on_constructed_samples():
    """Settling, saturation, peaks and errors of a constructed history, exact by construction."""
    t = np.arange(0.0, 10.5, 0.5)
    angle = np.radians(np.where(t < 4.0, 10.0 - 2.0 * t, 0.5))  # above 1 deg until t = 4.0
    angle[6] = np.radians(1.5)  # t = 3.0 still above; 3 deg at t = 3.5, 0.5 from t = 4.0
    q = np.array([quat.from_axis_angle((0.0, 1.0, 0.0), a) for a in angle])
    n = 0.001
    # omega^{B/N} = R(q_AB)^T omega^{A/N}: the body at rest in LVLH, rate error 0
    omega = np.array([quat.rotate_inverse(tuple(qq), (0.0, -n, 0.0)) for qq in q])
    h = np.zeros((len(t), 2))
    h[:, 0] = np.linspace(0.0, 3.0, len(t))  # reaches max_momentum 3.0 at the last sample
    u = np.zeros((len(t), 2))
    u[3:6, 1] = -0.2  # at the torque limit over 3 intervals ending at t = 1.5, 2.0, 2.5
    s = _Series(t=t, q_AB=q, omega=omega, h=h, effort=u)
    timed = ('settling_time', 'detumble_time')
    wanted = {m: {'threshold': 1.0} if m in timed else {} for m in spec.METRICS}
    wanted['detumble_time'] = {'threshold': math.degrees(n) * 1.000001}
    v = metrics.compute(s, n, [0.2, 0.2], [3.0, 3.0], (0.0, 0.0, 0.0, 1.0), wanted)
    assert v['settling_time'] == 4.0
    # |omega^{B/N}| = n at every sample (at rest in LVLH): below n (1 + 1e-6) from the start
    assert v['detumble_time'] == 0.0
    fast = _Series(t=t, q_AB=q, omega=omega * np.where(t < 6.0, 10.0, 1.0)[:, None], h=h,
                   effort=u)
    assert metrics.compute(fast, n, [0.2, 0.2], [3.0, 3.0], (0.0, 0.0, 0.0, 1.0),
                           {'detumble_time': wanted['detumble_time']})['detumble_time'] == 6.0
    assert v['final_attitude_error'] == pytest.approx(0.5, abs=1e-12)
    assert v['max_attitude_error'] == pytest.approx(10.0, abs=1e-12)
    assert v['final_rate_error'] == pytest.approx(0.0, abs=1e-15)
    assert v['peak_wheel_momentum'] == 3.0 and v['peak_wheel_torque'] == 0.2
    assert v['saturation_time'] == pytest.approx(3 * 0.5 + 0.5, abs=1e-15)
    assert metrics.settling_time(t, np.zeros_like(t), 1.0) == 0.0
    assert metrics.settling_time(t, np.ones_like(t) * 2, 1.0) == math.inf
    ok = metrics.judge({'a': 1.0, 'b': float('nan'), 'c': 5.0},
                       {'a': {'max': 1.0}, 'b': {'max': 1.0}, 'c': {'min': 6.0}})
    assert ok == {'a': True, 'b': False, 'c': False}


def test_report_statistics():
    """Clopper-Pearson bounds in closed form at the edges; Spearman of a monotonic map is 1."""
    lo, hi = report.clopper_pearson(4, 4)
    assert hi == 1.0 and lo == pytest.approx(0.025 ** 0.25, rel=1e-9)  # lo^n = alpha/2
    lo, hi = report.clopper_pearson(0, 10)
    assert lo == 0.0 and hi == pytest.approx(1 - 0.025 ** 0.1, rel=1e-9)
    x = np.array([0.3, 0.1, 0.9, 0.5])
    assert report.spearman(x, np.exp(-x)) == pytest.approx(-1.0)
    assert math.isnan(report.spearman(x, np.ones(4)))


def test_domain_leases_never_collide(tmp_path):
    """Two leases on a range of two take both ids; a third waits, then fails clearly."""
    with domains.DomainLease(70, 71, directory=str(tmp_path)) as a, \
            domains.DomainLease(70, 71, directory=str(tmp_path)) as b:
        assert {a.domain_id, b.domain_id} == {70, 71}
        with pytest.raises(domains.NoFreeDomain, match='70..71'):
            domains.DomainLease(70, 71, wait=0.3, directory=str(tmp_path)).acquire()
    with domains.DomainLease(70, 71, directory=str(tmp_path)) as c:
        assert c.domain_id == 70


# --- one case --------------------------------------------------------------------------------

@pytest.mark.ros
def test_case_failures_are_rows_with_reasons(tmp_path):
    """An FSW crash and a timeout are failed rows with their reasons, never exceptions."""
    crash = resolved(dispersions={}, fsw=dict(campaign_doc()['fsw'], parameters={
        'crash_at': 10.0}))
    row = case_mod.run_case(crash, 0, str(tmp_path / 'crash'))
    assert row['status'] == 'failed'
    assert 'FSW exited with code 3' in row['error'] and 'on purpose' in row['error']
    hang = resolved(dispersions={}, stop={'after': 60.0, 'timeout': 4.0},
                    fsw={'executable': sys.executable,
                         'args': ['-c', 'import time; time.sleep(600)']})
    t0 = time.monotonic()
    row = case_mod.run_case(hang, 0, str(tmp_path / 'hang'))
    assert row['status'] == 'failed' and row['error'].startswith('timeout'), row['error']
    assert time.monotonic() - t0 < 30


@pytest.mark.ros
def test_python_entry_point_mode(tmp_path, capsys):
    """In process through attitude_sim.testing where installed; else a clear refusal."""
    entry = {'python': 'attitude_sim.campaign.fsw:example_controller',
             'parameters': {'inertia': [100.0, 0.0, 0.0, 0.0, 120.0, 0.0, 0.0, 0.0, 80.0]}}
    s = resolved(fsw=entry)
    row = case_mod.run_case(s, 1, str(tmp_path / 'py'))
    if not spec.python_mode_available():
        assert row['status'] == 'failed'
        assert 'attitude_sim.testing (the launch-free FSW test API)' in row['error']
        rc = run.main([write_campaign(tmp_path / 'py.yaml', fsw=entry), '--out',
                       str(tmp_path / 'out')])
        assert rc == 2 and 'attitude_sim.testing' in capsys.readouterr().err
        return
    assert row['status'] == 'ok', row['error']
    assert row['checker_passed'] and row['samples'] == 121
    # the same draws as the executable mode: the case's params file holds them
    p = yaml.safe_load((tmp_path / 'py' / 'cases' / '1' / 'params.yaml').read_text())
    assert p['/**']['ros__parameters']['inertia'][0] == row['inertia[0]']
    missing = resolved(fsw={'python': 'attitude_sim.campaign.fsw:no_such_entry'})
    row = case_mod.run_case(missing, 0, str(tmp_path / 'missing'))
    assert row['status'] == 'failed' and 'no_such_entry' in row['error']


@pytest.mark.ros
def test_case_without_shared_disk_returns_its_files(tmp_path):
    """A worker that cannot see DIR runs in a temporary directory and returns the files."""
    out = tmp_path / 'out'
    out.mkdir()
    (out / case_mod.TOKEN_FILE).write_text('the campaign token')
    s = resolved(dispersions={})
    row = case_mod.run_case(s, 0, str(out), token='another machine')
    assert row['status'] == 'ok', row['error']
    assert not (out / 'cases').exists()
    files = row.pop('_files')
    assert {'params.yaml', 'check.txt', 'bag/metadata.yaml'} <= set(files)
    run._write_row(str(out), dict(row, _files=files))
    assert case_mod.check_and_measure(s, out / 'cases' / '0' / 'bag')['samples'] == 121


# --- campaigns on Dask -----------------------------------------------------------------------

@pytest.fixture(scope='module')
def first(tmp_path_factory):
    """Run the 8-case campaign on a LocalCluster of 2 workers: (out dir, table, exit code)."""
    d = tmp_path_factory.mktemp('campaign')
    rc = run.main([write_campaign(d / 'c.yaml'), '--out', str(d / 'a'), '--workers', '2'])
    return d, table(d / 'a'), rc


@pytest.mark.ros
def test_campaign_table_report_and_failed_case(first):
    """8 cases: 7 ran, passed the checker and criteria; case 7 failed with the node's reason."""
    d, cols, rc = first
    assert rc == 1  # one case did not run
    assert cols['case'] == list(range(N))
    assert cols['status'] == ['ok'] * 7 + ['failed']
    assert 'node refused its parameters' in cols['error'][7]
    assert 'integrator.dt' in cols['error'][7]
    assert cols['passed'] == [True] * 7 + [False]
    assert all(cols['checker_passed'][:7])
    assert cols['samples'][:7] == [121] * 7  # 60 s at 2 Hz, t = 0 included
    assert cols['integrator.dt'] == [0.1] * 7 + [0.3]
    assert set(cols['domain_id'][:7]) <= set(range(62, 90))
    for k in ('inertia[0]', 'inertia[4]', 'inertia[8]', 'initial.quaternion.angle_deg',
              'initial.body_rate[2]', 'final_attitude_error', 'settling_time_ok'):
        assert k in cols
    # the recorded parameters are the drawn ones
    params = yaml.safe_load((d / 'a' / 'cases' / '3' / 'params.yaml').read_text())
    p = params['/**']['ros__parameters']
    assert p['inertia'][0] == cols['inertia[0]'][3] and p['lockstep'] is True
    # the slew converges: the test FSW (wn 0.05 rad/s, zeta 0.9) is below 15 deg by 60 s
    assert max(cols['final_attitude_error'][:7]) < 15.0
    csv = (d / 'a' / 'results.csv').read_text().splitlines()
    assert len(csv) == N + 1 and csv[0].startswith('"case","status","passed"')
    rep = (d / 'a' / 'report.md').read_text()
    assert '**passed: 7 / 8**' in rep and 'Spearman' in rep
    for m in ('final_attitude_error', 'settling_time', 'peak_wheel_torque'):
        assert (d / 'a' / 'report' / f'hist_{m}.png').stat().st_size > 1000
        assert f'report/scatter_{m}.png' in rep
    assert '| 7 | failed | node refused its parameters' in rep


@pytest.mark.ros
def test_same_seed_twice_identical_table(first):
    """A second run (another directory) gives the same table apart from wall time and worker."""
    d, cols, _ = first
    run.main([write_campaign(d / 'c.yaml'), '--out', str(d / 'b'), '--workers', '2'])
    assert deterministic(table(d / 'b')) == deterministic(cols)


@pytest.mark.ros
def test_resumed_campaign(first, capsys):
    """4 cases, then 8 into the same DIR: only 4 more run; the table equals the full run's."""
    d, cols, _ = first
    c = write_campaign(d / 'c.yaml')
    run.main([c, '--out', str(d / 'r'), '--workers', '2', '--cases', '4'])
    assert len(table(d / 'r')['case']) == 4
    capsys.readouterr()
    run.main([c, '--out', str(d / 'r'), '--workers', '2'])
    assert '8 cases, 4 finished before, 4 to run' in capsys.readouterr().out
    assert deterministic(table(d / 'r')) == deterministic(cols)
    run.main([c, '--out', str(d / 'r'), '--workers', '2'])
    assert '8 finished before, 0 to run' in capsys.readouterr().out
    # another campaign into the same DIR is refused, nothing lost
    rc = run.main([write_campaign(d / 'other.yaml', seed=99), '--out', str(d / 'r')])
    assert rc == 2 and 'different campaign' in capsys.readouterr().err
    assert deterministic(table(d / 'r')) == deterministic(cols)


def _children(pid):
    """Return the child process ids (pgrep)."""
    p = subprocess.run(['pgrep', '-P', str(pid)], capture_output=True, text=True)
    return [int(x) for x in p.stdout.split()]


def _cmdline(pid):
    try:
        return pathlib.Path(f'/proc/{pid}/cmdline').read_bytes().replace(b'\0', b' ').decode()
    except OSError:
        return ''


def _alive(pid):
    """Tell whether a process runs (and is not a zombie)."""
    try:
        return pathlib.Path(f'/proc/{pid}/stat').read_text().rsplit(')', 1)[1].split()[0] != 'Z'
    except OSError:
        return False


@pytest.mark.ros
def test_worker_killed_mid_case_campaign_completes(tmp_path):
    """SIGKILL of a worker running a case: its case runs again elsewhere, nothing is lost."""
    import threading
    out = tmp_path / 'killed'
    killed, orphans = [], []

    def kill_a_busy_worker():
        deadline = time.monotonic() + 120
        while time.monotonic() < deadline and not killed:
            if len(list(out.glob('cases/*/result.json'))) >= 1:
                for w in _children(os.getpid()):
                    kids = _children(w)
                    if any('attitude_sim.node.sim_node' in _cmdline(k) for k in kids):
                        orphans.extend(kids)  # the case's simulator and FSW
                        os.kill(w, signal.SIGKILL)  # our own LocalCluster's worker process
                        killed.append(w)
                        return
            time.sleep(0.1)

    t = threading.Thread(target=kill_a_busy_worker)
    t.start()
    rc = run.main([write_campaign(tmp_path / 'c.yaml', cases=5, dispersions={}), '--out',
                   str(out), '--workers', '2'])
    t.join()
    assert killed, 'no worker was busy with a case'
    cols = table(out)
    assert rc == 0 and cols['status'] == ['ok'] * 5 and cols['case'] == list(range(5))
    # the killed worker's simulator and FSW got SIGTERM (PR_SET_PDEATHSIG) and are gone
    time.sleep(1.0)
    assert not [p for p in orphans if _alive(p)]


@pytest.mark.ros
def test_campaign_on_separate_scheduler_and_workers(first, tmp_path):
    """``dask scheduler`` and ``dask worker`` as processes on localhost: same rows."""
    d, cols, _ = first
    sched_file = tmp_path / 'scheduler.json'
    env = dict(os.environ, PYTHONUNBUFFERED='1')
    procs = [subprocess.Popen([sys.executable, '-m', 'distributed.cli.dask_scheduler', '--host',
                               '127.0.0.1', '--port', '0', '--no-dashboard', '--scheduler-file',
                               str(sched_file)], env=env, stdout=subprocess.DEVNULL,
                              stderr=subprocess.DEVNULL)]
    try:
        t0 = time.monotonic()
        while not sched_file.exists() and time.monotonic() - t0 < 60:
            time.sleep(0.2)
        time.sleep(0.2)
        address = json.loads(sched_file.read_text())['address']
        procs.append(subprocess.Popen(
            [sys.executable, '-m', 'distributed.cli.dask_worker', address, '--nworkers', '2',
             '--nthreads', '1', '--no-dashboard', '--name', 'remote', '--local-directory',
             str(tmp_path / 'workers')], env=env, stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL))
        from distributed import Client
        with Client(address, timeout='30s') as client:
            client.wait_for_workers(2, timeout=120)
        out = tmp_path / 'remote'
        rc = run.main([write_campaign(tmp_path / 'c.yaml', cases=4), '--out', str(out),
                       '--scheduler', address])
        assert rc == 0
        got = table(out)
        assert set(got['worker']) <= {'remote-0', 'remote-1'}
        assert deterministic(got) == {k: v[:4] for k, v in deterministic(cols).items()}
    finally:
        for p in reversed(procs):
            p.send_signal(signal.SIGTERM)
            try:
                p.wait(timeout=30)
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait()
