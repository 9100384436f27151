# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
The campaign file: loaded once, validated, resolved into one plain, picklable dictionary.

A campaign file (YAML) names a base scenario, fixed parameter overrides, the number of cases, a
seed, the dispersions, the flight software (FSW) under test, the stop condition and the metrics
with their pass criteria (format in docs/campaigns.md#the-campaign-file). Everything a
worker needs travels in the resolved spec (the base scenario's parameters included), so that a
worker on another machine needs the package but not the files.
Every rule violated raises :class:`CampaignError` naming the key.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
import copy
import hashlib
import importlib.util
import json
import math
import os
import pathlib
import shutil
from typing import Any, NotRequired, TypedDict

from attitude_sim import config as cfg
import yaml

DISTRIBUTIONS = ('normal', 'uniform', 'list', 'rotation')
METRICS = {
    'final_attitude_error': 'deg: angle between the final attitude and the target',
    'max_attitude_error': 'deg: largest angle between the attitude and the target',
    'settling_time': 's: first time after which the error stays <= threshold (deg)',
    'final_rate_error': 'deg/s: |omega^{B/A}| at the end',
    'peak_wheel_momentum': 'N m s: largest |h_i| over wheels and time',
    'peak_wheel_torque': 'N m: largest applied |u_i| over wheels and time',
    'saturation_time': 's: simulated time with any wheel at its torque or momentum limit',
    'detumble_time': 's: first time after which |omega^{B/N}| stays <= threshold (deg/s)',
}
PACKAGE_EXECUTABLES = {
    'attitude_sim_example_controller': 'attitude_sim.node.example_controller',
    'attitude_sim_adcs': 'attitude_sim.node.adcs_node',
    'attitude_sim_node': 'attitude_sim.node.sim_node',
}
"""Console scripts of this package, run as ``python -m module`` (no PATH needed)."""


Dispersion = dict[str, Any]
"""One resolved dispersion: name, target, param, kind, vector and the distribution's settings."""


class FswSpec(TypedDict):
    """The resolved ``fsw`` block: ``executable`` and ``args``, or ``python``; the parameters."""

    mode: str
    parameters: dict[str, Any]
    executable: NotRequired[str]
    args: NotRequired[list[str]]
    python: NotRequired[str]


class CampaignSpec(TypedDict):
    """The resolved campaign (:func:`resolve`): a plain, picklable dictionary."""

    name: str
    description: str
    source: str
    scenario: str
    base: dict[str, Any]
    cases: int
    seed: int
    dispersions: list[Dispersion]
    fsw: FswSpec
    stop_after: float
    timeout: float
    target: list[float]
    metrics: dict[str, dict[str, float]]
    domains: list[int]


class CampaignError(ValueError):
    """An invalid campaign file: ``str()`` names the key and the rule."""

    def __init__(self, key: str, rule: str) -> None:
        super().__init__(f"campaign key '{key}': {rule}")
        self.key = key


def read_params_file(path: str | os.PathLike[str]) -> dict[str, object]:
    """Return the flat parameters of a params file (:func:`config.read_params_file`)."""
    try:
        return cfg.read_params_file(path)
    except ValueError as e:
        raise CampaignError('scenario', str(e)) from None


def params_yaml(flat: Mapping[str, object]) -> str:
    """Text of a ROS params file (``/**: ros__parameters:``) holding ``flat``."""
    return yaml.safe_dump({'/**': {'ros__parameters': cfg.unflatten(flat)}}, sort_keys=True,
                          default_flow_style=None, width=10000)


def _scenario_path(name: str, base_dir: str | os.PathLike[str]) -> pathlib.Path:
    from attitude_sim.processes import scenario_path
    p = pathlib.Path(name)
    if p.suffix in ('.yaml', '.yml'):
        p = p if p.is_absolute() else pathlib.Path(base_dir) / p
        if not p.exists():
            raise CampaignError('scenario', f'no params file {p}')
        return p
    try:
        return scenario_path(name)
    except FileNotFoundError as e:
        raise CampaignError('scenario', str(e)) from None


def _double(key: str, x: object) -> float:
    """Return a number as a float, an integer exactly (:func:`config.as_double`)."""
    try:
        return cfg.as_double(key, x)
    except cfg.ConfigError as e:
        raise CampaignError(key, e.rule) from None


def _number_list(key: str, v: object, n: int) -> list[float]:
    """Return a scalar (broadcast to n) or a list of n numbers as n floats."""
    if isinstance(v, (int, float)) and not isinstance(v, bool):
        return [_double(key, v)] * n
    if isinstance(v, list) and len(v) == n and all(
            isinstance(x, (int, float)) and not isinstance(x, bool) for x in v):
        return [_double(key, x) for x in v]
    raise CampaignError(key, f'must be a number or a list of {n} numbers, got {v!r}')


def _as_declared(flat: Mapping[str, Any], key: Callable[[str], str],
                 named: bool = False) -> dict[str, Any]:
    """
    Return node parameters with integers for double (array) parameters as exact floats.

    What the node would do with them (:func:`config.declared_value`), done once here, so that
    every case's params file holds doubles and an integer beyond 2**53 (or a string for a
    double) is refused at once, under the campaign key ``key(name)`` (``named``: the rule
    names the parameter too).
    """
    out = dict(flat)
    for name, v in flat.items():
        spec = cfg.SPECS.get(name)
        if spec is not None and spec.type in ('double', 'double[]') and v is not None:
            try:
                out[name] = cfg.declared_value(name, v)
            except cfg.ConfigError as e:
                raise CampaignError(key(name), str(e) if named else e.rule) from None
    return out


def _base_value(name: str, base: Mapping[str, Any]) -> Any:
    if name in base:
        return base[name]
    spec = cfg.SPECS[name]
    if spec.default is None:
        raise CampaignError(f'dispersions.{name}', 'the base scenario does not set it')
    return copy.deepcopy(spec.default)


def _dispersion(name: str, d: object, base: Mapping[str, Any],
                fsw_params: Mapping[str, Any]) -> Dispersion:
    """Validate one dispersion; return its normalised form."""
    key = f'dispersions.{name}'
    if not isinstance(d, dict) or len(d) != 1 or next(iter(d)) not in DISTRIBUTIONS:
        raise CampaignError(key, f'must be one of {", ".join(DISTRIBUTIONS)} with its '
                                 f'settings, e.g. {{normal: {{sigma: 0.1}}}}, got {d!r}')
    kind, opts = next(iter(d.items()))
    opts = dict(opts or {})
    if name.startswith('fsw.'):
        target, pname = 'fsw', name[4:]
        if pname not in fsw_params:
            raise CampaignError(key, f"fsw.parameters has no '{pname}' to disperse about")
        value = fsw_params[pname]
    else:
        target, pname = 'node', name
        if name not in cfg.SPECS:
            raise CampaignError(key, 'not a parameter of attitude_sim_node (FSW parameters: '
                                     "'fsw.<name>')")
        value = _base_value(name, base)
        kinds = {'normal': ('double', 'double[]'), 'uniform': ('double', 'double[]'),
                 'rotation': ('double[]',), 'list': None}[kind]
        if kinds and cfg.SPECS[name].type not in kinds:
            raise CampaignError(key, f'{kind} needs a double parameter, {name} is '
                                     f'{cfg.SPECS[name].type}')
    out = {'name': name, 'target': target, 'param': pname, 'kind': kind}
    vector = isinstance(value, list)
    n = len(value) if vector else 1
    if kind == 'rotation':
        if name != 'initial.quaternion' and not (vector and n == 4):
            raise CampaignError(key, 'rotation applies to a quaternion (initial.quaternion)')
        if set(opts) != {'sigma_deg'}:
            raise CampaignError(key, 'rotation takes sigma_deg: one angle (random axis) or 3 '
                                     '(rotation vector per body axis)')
        s = opts['sigma_deg']
        sig = [float(s)] if isinstance(s, (int, float)) and not isinstance(s, bool) else \
            _number_list(key + '.sigma_deg', s, 3)
        if any(x < 0 or not math.isfinite(x) for x in sig):
            raise CampaignError(key + '.sigma_deg', 'must be finite and >= 0')
        out['sigma_deg'] = sig
        out['base'] = [float(x) for x in value]
    elif kind == 'normal':
        if not set(opts) <= {'sigma', 'mean'} or 'sigma' not in opts:
            raise CampaignError(key, 'normal takes sigma (and optionally mean; default: the '
                                     'base value)')
        if name == 'inertia' and isinstance(opts['sigma'], list) and len(opts['sigma']) == 3:
            s = opts['sigma']
            opts['sigma'] = [s[0], 0.0, 0.0, 0.0, s[1], 0.0, 0.0, 0.0, s[2]]
        out['sigma'] = _number_list(key + '.sigma', opts['sigma'], n)
        out['mean'] = (_number_list(key + '.mean', opts['mean'], n) if 'mean' in opts
                       else (list(map(float, value)) if vector else [float(value)]))
        if any(x < 0 or not math.isfinite(x) for x in out['sigma']):
            raise CampaignError(key + '.sigma', 'must be finite and >= 0')
    elif kind == 'uniform':
        if set(opts) == {'low', 'high'}:
            out['low'] = _number_list(key + '.low', opts['low'], n)
            out['high'] = _number_list(key + '.high', opts['high'], n)
        elif set(opts) == {'half_width'}:
            w = _number_list(key + '.half_width', opts['half_width'], n)
            b = list(map(float, value)) if vector else [float(value)]
            out['low'] = [c - x for c, x in zip(b, w)]
            out['high'] = [c + x for c, x in zip(b, w)]
        else:
            raise CampaignError(key, 'uniform takes low and high, or half_width (about the '
                                     'base value)')
        if any(not (lo <= hi) for lo, hi in zip(out['low'], out['high'])):
            raise CampaignError(key, 'needs low <= high on every axis')
    else:  # list
        if not set(opts) <= {'values', 'mode'} or not isinstance(opts.get('values'), list) \
                or not opts['values']:
            raise CampaignError(key, 'list takes values: [v1, v2, ...] and optionally mode: '
                                     'random (default) or cycle (case i takes values[i % n])')
        if opts.get('mode', 'random') not in ('random', 'cycle'):
            raise CampaignError(key + '.mode', "must be 'random' or 'cycle'")
        out['values'] = opts['values']
        if target == 'node':
            out['values'] = [_as_declared({name: v}, lambda _: key + '.values')[name]
                             for v in opts['values']]
        out['mode'] = opts.get('mode', 'random')
    if kind == 'normal' and name == 'inertia':
        s = out['sigma']
        if any(s[3 * r + c] != s[3 * c + r] for r in range(3) for c in range(3)):
            raise CampaignError(key + '.sigma', 'must be symmetric (J is): each product of '
                                                'inertia is drawn once and mirrored')
    out['vector'] = vector
    return out


def _metrics(m: object) -> dict[str, dict[str, float]]:
    if not isinstance(m, dict) or not m:
        raise CampaignError('metrics', f'must map metric names ({", ".join(METRICS)}) to '
                                       'criteria, e.g. {final_attitude_error: {max: 0.1}}')
    out = {}
    for name, crit in m.items():
        if name not in METRICS:
            raise CampaignError(f'metrics.{name}', f'unknown metric; known: {", ".join(METRICS)}')
        crit = dict(crit or {})
        timed = name in ('settling_time', 'detumble_time')
        allowed = {'max', 'min'} | ({'threshold'} if timed else set())
        if not set(crit) <= allowed:
            raise CampaignError(f'metrics.{name}', f'takes {", ".join(sorted(allowed))}')
        if timed and 'threshold' not in crit:
            unit = 'deg' if name == 'settling_time' else 'deg/s'
            raise CampaignError(f'metrics.{name}', f'needs threshold ({unit})')
        for k, v in crit.items():
            if not isinstance(v, (int, float)) or isinstance(v, bool) or not math.isfinite(v):
                raise CampaignError(f'metrics.{name}.{k}', f'must be a finite number, got {v!r}')
        out[name] = {k: float(v) for k, v in crit.items()}
    return out


def _fsw(f: object, base_dir: str | os.PathLike[str]) -> FswSpec:
    if not isinstance(f, dict):
        raise CampaignError('fsw', 'must be a mapping with executable (+ args) or python')
    modes = [k for k in ('executable', 'python') if k in f]
    if len(modes) != 1:
        raise CampaignError('fsw', 'needs exactly one of executable (a program with args) or '
                                   'python (module:function, run in-process)')
    extra = set(f) - {'executable', 'python', 'args', 'parameters'}
    if extra:
        raise CampaignError('fsw', f'unknown keys {sorted(extra)}')
    params = cfg.flatten(f.get('parameters') or {})
    out: FswSpec = {'mode': modes[0], 'parameters': params}
    if modes[0] == 'executable':
        args = f.get('args') or []
        if not isinstance(args, list) or not all(isinstance(a, (str, int, float)) for a in args):
            raise CampaignError('fsw.args', 'must be a list of strings')
        exe = str(f['executable'])
        if exe not in PACKAGE_EXECUTABLES and shutil.which(exe) is None and \
                not os.path.exists(os.path.join(base_dir, exe)):
            raise CampaignError('fsw.executable', f"'{exe}' is not on PATH")
        out['executable'] = exe
        out['args'] = [str(a) for a in args]
    else:
        if 'args' in f:
            raise CampaignError('fsw.args', 'only for executable (python takes parameters)')
        entry = str(f['python'])
        if ':' not in entry:
            raise CampaignError('fsw.python', f"must be 'module:function', got {entry!r}")
        out['python'] = entry
    return out


def python_mode_available() -> bool:
    """Whether ``attitude_sim.testing`` is installed: the in-process FSW mode."""
    return importlib.util.find_spec('attitude_sim.testing') is not None


def load(path: str | os.PathLike[str], cases: int | None = None) -> CampaignSpec:
    """Read and validate a campaign file; return the resolved spec (a plain dict)."""
    path = pathlib.Path(path)
    try:
        with open(path) as f:
            doc = yaml.safe_load(f)
    except (OSError, yaml.YAMLError) as e:
        raise CampaignError('file', f'{path}: {e}') from None
    return resolve(doc, path.parent, cases=cases, source=str(path))


def resolve(doc: object, base_dir: str | os.PathLike[str] = '.', cases: int | None = None,
            source: str = '<dict>') -> CampaignSpec:
    """Validate a campaign document (already parsed); see :func:`load`."""
    if not isinstance(doc, dict):
        raise CampaignError('file', 'must be a YAML mapping')
    known = {'name', 'description', 'scenario', 'parameters', 'cases', 'seed', 'dispersions',
             'fsw', 'stop', 'target', 'metrics', 'domains'}
    extra = set(doc) - known
    if extra:
        raise CampaignError(sorted(extra)[0], f'unknown key; known: {", ".join(sorted(known))}')
    for k in ('scenario', 'seed', 'fsw', 'stop', 'metrics'):
        if k not in doc:
            raise CampaignError(k, 'required')
    base = _as_declared(read_params_file(_scenario_path(str(doc['scenario']), base_dir)),
                        lambda name: 'scenario', named=True)
    overrides = cfg.flatten(doc.get('parameters') or {})
    for k in overrides:
        if k not in cfg.SPECS:
            raise CampaignError(f'parameters.{k}', 'not a parameter of attitude_sim_node')
    overrides = _as_declared(overrides, lambda name: f'parameters.{name}')
    for k in ('lockstep', 'stop_after', 'record.path'):
        if k in overrides:
            raise CampaignError(f'parameters.{k}', 'set by the campaign (lockstep, stop.after, '
                                                   'DIR/cases/<i>/bag)')
    base.update(overrides)
    n = doc.get('cases', 1) if cases is None else cases
    if not isinstance(n, int) or isinstance(n, bool) or n < 1:
        raise CampaignError('cases', f'must be an integer >= 1, got {n!r}')
    seed = doc['seed']
    if not isinstance(seed, int) or isinstance(seed, bool) or seed < 0:
        raise CampaignError('seed', f'must be an integer >= 0, got {seed!r}')
    fsw = _fsw(doc['fsw'], base_dir)
    disp = doc.get('dispersions') or {}
    if not isinstance(disp, dict):
        raise CampaignError('dispersions', 'must map parameter names to distributions')
    dispersions = [_dispersion(k, v, base, fsw['parameters']) for k, v in disp.items()]
    stop = doc['stop']
    if not isinstance(stop, dict) or 'after' not in stop:
        raise CampaignError('stop', "needs after (simulated s, the node's stop_after) and "
                                    'optionally timeout (wall s)')
    after = float(stop['after'])
    timeout = float(stop.get('timeout', 600.0))
    if not (after > 0 and math.isfinite(after)):
        raise CampaignError('stop.after', 'must be > 0 (simulated s)')
    if not timeout > 0:
        raise CampaignError('stop.timeout', 'must be > 0 (wall s)')
    target = doc.get('target') or {}
    tq = target.get('quaternion', [0.0, 0.0, 0.0, 1.0])
    tq = _number_list('target.quaternion', tq, 4)
    norm = math.sqrt(sum(x * x for x in tq))
    if not norm > 0:
        raise CampaignError('target.quaternion', 'must be non-zero')
    domains = doc.get('domains', [1, 101])
    if not (isinstance(domains, list) and len(domains) == 2
            and all(isinstance(x, int) for x in domains) and 0 <= domains[0] <= domains[1] <= 232):
        raise CampaignError('domains', 'must be [first, last] ROS domain ids within 0..232')
    spec: CampaignSpec = {
        'name': str(doc.get('name', pathlib.Path(source).stem)),
        'description': str(doc.get('description', '')).strip(),
        'source': source,
        'scenario': str(doc['scenario']),
        'base': base,
        'cases': n,
        'seed': seed,
        'dispersions': dispersions,
        'fsw': fsw,
        'stop_after': after,
        'timeout': timeout,
        'target': [x / norm for x in tq],
        'metrics': _metrics(doc['metrics']),
        'domains': domains,
    }
    return spec


def fingerprint(spec: CampaignSpec) -> str:
    """Hash of what decides a case's result (not ``cases``, ``domains``, ``timeout``, paths)."""
    keep = {k: v for k, v in spec.items() if k not in ('cases', 'domains', 'source', 'timeout')}
    return hashlib.sha256(json.dumps(keep, sort_keys=True).encode()).hexdigest()[:16]
