# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
Run one campaign case: a lockstep closed-loop session, recorded, checked, measured.

:func:`run_case` is what a Dask task calls (also usable alone). It never raises for a case
that goes wrong: an FSW crash, a timeout, a node refusing its parameters, an unreadable
recording or a checker error make a row with ``status = 'failed'`` and the reason in
``error``.

FSW modes:

- ``executable``: ``attitude_sim_node`` and the FSW program run as two processes on their own
  ROS domain (:mod:`attitude_sim.domains`), localhost discovery only. The node gets one
  self-contained params file, ``DIR/cases/<i>/params.yaml`` (base scenario + overrides + draws,
  ``lockstep: true``, ``stop_after``, ``record.path``), the FSW its ``args`` and, if the
  campaign gives FSW parameters, ``--ros-args --params-file DIR/cases/<i>/fsw_params.yaml``.
  Logs go to ``node.log`` and ``fsw.log`` beside them.
- ``python``: a ``module:function`` entry point run in-process through
  ``attitude_sim.testing`` (the launch-free FSW test API; :mod:`.fsw` has the example
  controller's), called as ``function(sim, **fsw.parameters)``. Where ``attitude_sim.testing``
  is not installed such a case fails with a clear reason (and ``attitude_sim_campaign``
  refuses the file at start).

Afterwards the offline checker (:mod:`attitude_sim.check.checker`) judges the bag
(``check.txt``) and :mod:`.metrics` measures it; ``result.json`` is written by the campaign.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
import importlib
import os
import pathlib
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
import traceback
from typing import Any, TYPE_CHECKING

from attitude_sim.campaign import draws
from attitude_sim.campaign import metrics as metrics_mod
from attitude_sim.campaign.spec import PACKAGE_EXECUTABLES, params_yaml
from attitude_sim.domains import DomainLease

if TYPE_CHECKING:
    from attitude_sim.campaign.spec import CampaignSpec, FswSpec

TOKEN_FILE = '.campaign_token'
"""Written by the campaign in DIR: a worker that reads the same token shares DIR's disk."""
LOG_TAIL = 600
"""Characters of a process's log quoted in a failure reason."""


class CaseFailed(Exception):
    """The case did not produce a checked recording; ``str()`` is the reason."""


def _worker_name() -> str:
    try:
        from distributed import get_worker
        return str(get_worker().name)
    except (ImportError, ValueError):
        return f'{socket.gethostname()}:{os.getpid()}'


_LAUNCHER = """
import ctypes, os, signal, sys
try:
    ctypes.CDLL(None).prctl(1, signal.SIGTERM)  # PR_SET_PDEATHSIG (Linux)
except (OSError, AttributeError):
    pass
if os.getppid() != int(sys.argv[1]):
    sys.exit(70)  # the launching worker died already
os.execvp(sys.argv[2], sys.argv[2:])
"""


def _launch(cmd: Sequence[object], **kwargs: Any) -> subprocess.Popen[bytes]:
    """
    Start ``cmd`` in a new session; it gets SIGTERM if this worker dies (Linux).

    A tiny launcher sets PR_SET_PDEATHSIG and execs the command (a ``preexec_fn`` would run
    Python between fork and exec, unsafe in a threaded Dask worker), so that a killed worker
    leaves no simulator waiting in lockstep for ever.
    """
    return subprocess.Popen([sys.executable, '-S', '-c', _LAUNCHER, str(os.getpid())]
                            + [str(c) for c in cmd], start_new_session=True, **kwargs)


def _tail(path: str | os.PathLike[str]) -> str:
    try:
        text = pathlib.Path(path).read_text(errors='replace').strip()
    except OSError:
        return ''
    lines = [ln for ln in text.splitlines() if ln.strip()]
    out = ' | '.join(lines[-4:])
    return out[-LOG_TAIL:]


def _stop(proc: subprocess.Popen[bytes] | None, grace: float = 5.0) -> int | None:
    """SIGINT the process group, then SIGKILL after ``grace`` s; return the exit code."""
    if proc is None:
        return None
    if proc.poll() is None:
        try:
            os.killpg(proc.pid, signal.SIGINT)
        except ProcessLookupError:
            pass
        try:
            proc.wait(timeout=grace)
        except subprocess.TimeoutExpired:
            try:
                os.killpg(proc.pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
            proc.wait()
    return proc.returncode


def fsw_command(fsw: FswSpec, fsw_params_file: str | os.PathLike[str] | None) -> list[str]:
    """Command line of the FSW under test (executable mode)."""
    exe = fsw['executable']
    if exe in PACKAGE_EXECUTABLES:
        cmd = [sys.executable, '-m', PACKAGE_EXECUTABLES[exe]]
    else:
        found = shutil.which(exe)
        if found is None:
            raise CaseFailed(f"FSW executable '{exe}' not found on this worker's PATH")
        cmd = [found]
    cmd += list(fsw['args'])
    if fsw_params_file is not None:
        if '--ros-args' not in cmd:
            cmd.append('--ros-args')
        cmd += ['--params-file', str(fsw_params_file)]
    return cmd


def node_command(params_file: str | os.PathLike[str]) -> list[str]:
    """Command line of the simulator with the case's self-contained params file."""
    return [sys.executable, '-m', 'attitude_sim.node.sim_node', '--ros-args', '--params-file',
            str(params_file)]


def _run_executable(spec: CampaignSpec, case_dir: pathlib.Path, node_params: Mapping[str, object],
                    fsw_params: Mapping[str, object], domains: Sequence[int], timeout: float,
                    used: dict[str, int]) -> None:
    """Run node + FSW processes until the node stops; ``used['domain_id']`` = the id."""
    node_file = case_dir / 'params.yaml'
    node_file.write_text(params_yaml(node_params))
    fsw_file = None
    if fsw_params:
        fsw_file = case_dir / 'fsw_params.yaml'
        fsw_file.write_text(params_yaml(fsw_params))
    fsw_cmd = fsw_command(spec['fsw'], fsw_file)
    with DomainLease(*domains) as lease:
        used['domain_id'] = lease.domain_id
        env = dict(os.environ, ROS_DOMAIN_ID=str(lease.domain_id),
                   ROS_AUTOMATIC_DISCOVERY_RANGE='LOCALHOST', PYTHONUNBUFFERED='1')
        node = fsw = None
        with open(case_dir / 'node.log', 'w') as nlog, open(case_dir / 'fsw.log', 'w') as flog:
            try:
                t0 = time.monotonic()
                node = _launch(node_command(node_file), stdout=nlog,
                               stderr=subprocess.STDOUT, env=env, cwd=case_dir)
                fsw = _launch(fsw_cmd, stdout=flog, stderr=subprocess.STDOUT, env=env,
                              cwd=case_dir)
                while node.poll() is None:
                    if fsw.poll() is not None:
                        raise CaseFailed(f'FSW exited with code {fsw.returncode} before the '
                                         f'end of the session: {_tail(case_dir / "fsw.log")}')
                    if time.monotonic() - t0 > timeout:
                        raise CaseFailed(f'timeout: the session did not end within {timeout:g} '
                                         f's of wall time (stop.timeout)')
                    time.sleep(0.05)
            finally:
                _stop(node)
                _stop(fsw)
        rc = node.returncode
        if rc == 2:
            raise CaseFailed(f'node refused its parameters: {_tail(case_dir / "node.log")}')
        if rc != 0:
            raise CaseFailed(f'node exited with code {rc}: {_tail(case_dir / "node.log")}')


def _entry_point(text: str) -> Callable[..., object]:
    module, _, name = text.partition(':')
    try:
        return getattr(importlib.import_module(module), name)
    except (ImportError, AttributeError) as e:
        raise CaseFailed(f"FSW entry point '{text}' cannot be loaded on this worker: "
                         f'{type(e).__name__}: {e}') from None


def _run_python(spec: CampaignSpec, case_dir: pathlib.Path, node_params: Mapping[str, object],
                fsw_params: Mapping[str, Any], domains: Sequence[int], timeout: float,
                used: dict[str, int]) -> None:
    """
    Run the FSW entry point in this process through ``attitude_sim.testing.Simulation``.

    The simulation reads the case's params file, records into ``bag/`` and takes its ROS
    domain from the campaign's range (``ATTITUDE_SIM_DOMAINS``, same lock files as
    :mod:`attitude_sim.domains`); the entry point attaches the FSW, then the session runs to
    stop.after.
    """
    try:
        from attitude_sim import testing
    except ImportError:
        raise CaseFailed("FSW mode 'python' needs attitude_sim.testing (the launch-free FSW "
                         'test API), which this installation does not have; use '
                         'fsw.executable') from None
    from attitude_sim import config as cfg
    entry = _entry_point(spec['fsw']['python'])
    params_file = case_dir / 'params.yaml'
    params_file.write_text(params_yaml(node_params))
    keys = ('ATTITUDE_SIM_DOMAINS', 'ROS_AUTOMATIC_DISCOVERY_RANGE')
    saved = {k: os.environ.get(k) for k in keys}
    os.environ['ATTITUDE_SIM_DOMAINS'] = f'{domains[0]}-{domains[1]}'
    os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
    try:
        with testing.Simulation(str(params_file), record=str(case_dir / 'bag')) as sim:
            used['domain_id'] = sim.domain_id
            entry(sim, **fsw_params)
            sim.run_until(float(spec['stop_after']), timeout=timeout)
            sim.finish()
    except testing.SimulationTimeout as e:
        raise CaseFailed(f'timeout: {e}') from None
    except testing.SimulationError as e:
        raise CaseFailed(f'simulation error: {e}') from None
    except cfg.ConfigError as e:
        raise CaseFailed(f'node refused its parameters: {e}') from None
    finally:
        for k, v in saved.items():
            if v is None:
                os.environ.pop(k, None)
            else:
                os.environ[k] = v


def check_and_measure(spec: CampaignSpec, bag: str | os.PathLike[str]) -> dict[str, Any]:
    """Run the offline checker on a bag and extract the metrics; return a partial row."""
    from attitude_sim.check import checker, reader
    try:
        # the checker's own verdict, as attitude_sim_check gives it (DOP853 reference included
        # for commanded sessions)
        ctx, checks = checker.check_recording(str(bag))
    except Exception as e:  # noqa: B902 (any checker error is the case's failure, not ours)
        rec = reader.read(str(bag)) if pathlib.Path(bag).exists() else None
        if rec is None or not rec.topic('attitude'):
            why = rec.error or 'empty' if rec is not None else 'missing'
            raise CaseFailed(f'recording {bag} has no attitude samples ({why})') from None
        raise CaseFailed(f'checker error: {type(e).__name__}: {e}') from None
    rec = ctx.rec
    notes = list(getattr(ctx, 'notes', []))
    (pathlib.Path(bag).parent / 'check.txt').write_text(
        '\n'.join(notes + [checker.format_table(checks)]) + '\n')
    failed = [c.name for c in checks if c.failed]
    if not rec.complete:
        failed.append(f'recording unfinished ({rec.error or "no footer"})')
    wheels = ctx.config.wheels
    values = metrics_mod.compute(ctx.s, ctx.orbit.rate, [w.max_torque for w in wheels],
                                 [w.max_momentum for w in wheels], spec['target'],
                                 spec['metrics'])
    return {'checker_passed': not failed, 'checker_failures': '; '.join(failed),
            'samples': int(len(ctx.s.t)), 'sim_time': float(ctx.s.t[-1] - ctx.s.t[0]),
            **values}


def _collect(case_dir: pathlib.Path) -> dict[str, bytes]:
    return {str(p.relative_to(case_dir)): p.read_bytes()
            for p in sorted(case_dir.rglob('*')) if p.is_file()}


def run_case(spec: CampaignSpec, case: int, out_dir: str | os.PathLike[str],
             token: str | None = None) -> dict[str, Any]:
    """
    Run case ``case`` of a resolved campaign spec with its artefacts in ``out_dir/cases/<i>``.

    If ``out_dir`` is not this machine's view of the campaign's directory (its token file does
    not hold ``token``), the case runs in a temporary directory and the row carries its files
    under ``'_files'`` for the campaign to write. Returns the row (a dict).
    """
    t0 = time.perf_counter()
    shared = token is None or _read(pathlib.Path(out_dir) / TOKEN_FILE) == token
    tmp = None
    if shared:
        case_dir = pathlib.Path(out_dir) / 'cases' / str(case)
    else:
        tmp = tempfile.mkdtemp(prefix=f'attitude_sim_case{case}_')
        case_dir = pathlib.Path(tmp) / str(case)
    done = case_dir / 'result.json'
    if shared and done.exists():
        # finished and recorded by the campaign already (a task run twice by the cluster):
        # keep it, never rewrite a finished case's directory
        import json
        return dict(json.loads(done.read_text()), _duplicate=True)
    if case_dir.exists():
        shutil.rmtree(case_dir)  # an earlier, unfinished attempt
    case_dir.mkdir(parents=True)
    row = {'case': int(case), 'status': 'ok', 'error': ''}
    node_params, fsw_params, columns = draws.draw_case(spec, case)
    row.update(columns)
    node_params.update({'lockstep': True, 'stop_after': float(spec['stop_after']),
                        'record.path': str(case_dir / 'bag')})
    used = {'domain_id': -1}
    try:
        run = _run_executable if spec['fsw']['mode'] == 'executable' else _run_python
        run(spec, case_dir, node_params, fsw_params, spec['domains'], spec['timeout'], used)
        row.update(check_and_measure(spec, case_dir / 'bag'))
    except CaseFailed as e:
        row.update(status='failed', error=str(e))
    except Exception as e:  # noqa: B902 (a bug must not stop the campaign: recorded, traced)
        row.update(status='failed', error=f'{type(e).__name__}: {e}')
        (case_dir / 'traceback.txt').write_text(traceback.format_exc())
    row['wall_time'] = time.perf_counter() - t0
    row['domain_id'] = used['domain_id']
    row['worker'] = _worker_name()
    if tmp is not None:   # not shared
        row['_files'] = _collect(case_dir)
        shutil.rmtree(tmp, ignore_errors=True)
    return row


def _read(path: pathlib.Path) -> str | None:
    try:
        return path.read_text()
    except OSError:
        return None
