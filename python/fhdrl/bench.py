"""Benchmarks from Python: the trial list of ``fhdrl_bench``, run on local threads or on a Dask cluster.

``run(maps, methods, seeds, out=DIR)`` writes ``DIR/trials.csv`` with the same rows as ``fhdrl_bench
--maps ... --methods ... --seeds ... --out DIR`` (all but ``wall_s``; rows are appended as trials
finish) and each trial's files under ``DIR/trials/<map>/<method>/seed_<n>/``. A rerun into the same
DIR skips what is recorded, as fhdrl_bench does, and both hold the same lock on ``DIR/.lock``.

With ``client=`` a ``distributed.Client``, each trial is one Dask task. A task sends back its row
and its trial files, so workers need no shared file system — but they read the maps and weights by
path, so those paths must exist on every worker (install the package there, or use a shared
folder). A worker lost mid-trial loses nothing: the scheduler reruns its task elsewhere, and a row
is recorded only when its trial has finished. To use a real cluster::

    from distributed import Client
    client = Client("tcp://scheduler-host:8786")   # workers started with `dask worker tcp://...`
    fhdrl.bench.run(maps, ["nf", "tour"], 10, out="runs/cluster", client=client)
"""
from __future__ import annotations

import fcntl
import os
import shutil
import sys
import tempfile
from concurrent.futures import ThreadPoolExecutor, as_completed
from pathlib import Path
from typing import Callable, Iterable, List, Optional, Sequence, Union

from . import _core
from ._errors import file_error, parameter_error
from .config import config_to_yaml, exploration_config, shipped_weights


def _seed_list(seeds: Union[int, Iterable[int]]) -> List[int]:
    if isinstance(seeds, int):
        if seeds < 1:
            raise parameter_error("seeds", f"must be >= 1 (seeds 1..N) or a list of seeds, got {seeds}")
        return list(range(1, seeds + 1))
    out = [int(s) for s in seeds]
    if not out or any(s < 0 for s in out):
        raise parameter_error("seeds", f"must be non-negative seeds, got {out!r}")
    return out


def _method_list(methods: Union[str, Sequence[str]]) -> List[str]:
    return [m for m in (methods.split(",") if isinstance(methods, str) else methods) if m]


class _RunLock:
    """The lock fhdrl_bench holds on DIR/.lock: two writers of one trials.csv would record trials twice."""

    def __init__(self, out: Path):
        self._file = open(out / ".lock", "a+")
        try:
            fcntl.flock(self._file, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            self._file.close()
            raise file_error(str(out), "another fhdrl_bench is writing this folder; wait for it or use another out")

    def close(self):
        self._file.close()


def _remote_trial(map_name: str, map_path: str, method: str, seed: int, config_yaml: str, weights: str):
    """One trial on a Dask worker: its trials.csv line and its files, read back from a private folder."""
    from fhdrl import _core as core

    config = core.ExplorationConfig.load(None, config_yaml)
    job = next(j for j in core.plan_trials([map_path], [method], [seed]))
    tmp = tempfile.mkdtemp(prefix="fhdrl-trial-")
    try:
        row = core.run_trial_job(job, config, tmp, weights)
        folder = Path(core.trial_dir(tmp, job.map, job.method, job.seed))
        files = {p.name: p.read_bytes() for p in folder.iterdir()} if folder.is_dir() else {}
        return row.csv_line(), files
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def _write_trial_files(out: Path, job, files: dict) -> None:
    """Writes a trial's files as a set: a temporary folder renamed into place."""
    final = Path(_core.trial_dir(str(out), job.map, job.method, job.seed))
    final.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=".incoming-", dir=final.parent))
    for name, data in files.items():
        (tmp / name).write_bytes(data)
    if final.exists():
        shutil.rmtree(final)
    os.replace(tmp, final)


def _report(progress, done: int, total: int, row) -> None:
    if progress is True:
        state = "failed: " + row.error if row.failed else f"{row.exploration_rate:.1f} % in {row.time_s:.0f} s"
        print(f"[{done}/{total}] {row.map} {row.method} seed {row.seed}: {state}", file=sys.stderr, flush=True)
    elif callable(progress):
        progress(done, total, row)


def run(maps: Sequence[Union[str, os.PathLike]], methods: Union[str, Sequence[str]], seeds: Union[int, Iterable[int]],
        out: Union[str, os.PathLike], client=None, config_path: Optional[Union[str, os.PathLike]] = None,
        time_limit_s: Optional[float] = None, jobs: Optional[int] = None, weights: Optional[str] = None,
        progress: Union[bool, Callable] = True) -> list:
    """Runs every (map, method, seed) not yet in ``out/trials.csv`` and returns all its rows.

    ``seeds``: N for seeds 1..N (fhdrl_bench's ``--seeds N``) or a list. ``config_path`` and
    ``time_limit_s`` as fhdrl_bench's ``--config`` and ``--time-limit``; ``weights`` the TD3 actor for
    ``*-td3`` methods (default: the shipped one). ``jobs``: local threads (default: one per core);
    ignored with a ``client``. ``progress``: True prints a line per trial to stderr, a callable gets
    (done, total, row)."""
    out = Path(out)
    config = exploration_config(config_path)
    if time_limit_s is not None:
        config.time_limit_s = float(time_limit_s)
        config.validate()
    planned = _core.plan_trials([str(m) for m in maps], _method_list(methods), _seed_list(seeds))
    uses_td3 = any(j.controller == "td3" for j in planned)
    if uses_td3 and not weights:
        weights = shipped_weights()
    weights = weights or ""
    out.mkdir(parents=True, exist_ok=True)
    lock = _RunLock(out)
    try:
        _core.check_run_settings(str(out), _core.run_settings_text(str(config_path or ""), config.time_limit_s,
                                                                   weights if uses_td3 else ""))
        csv_path = out / "trials.csv"
        done = {r.key for r in _core.read_trials_csv(str(csv_path))} if csv_path.exists() else set()
        todo = [j for j in planned if j.key not in done]
        writer = _core.TrialsCsvWriter(str(csv_path))
        if client is None:
            _run_local(todo, config, out, weights, jobs or os.cpu_count() or 1, writer, progress)
        else:
            _run_dask(todo, config, out, weights, client, writer, progress)
        return _core.read_trials_csv(str(csv_path))
    finally:
        lock.close()


def _run_local(todo, config, out: Path, weights: str, jobs: int, writer, progress) -> None:
    with ThreadPoolExecutor(max_workers=max(1, int(jobs))) as pool:
        futures = [pool.submit(_core.run_trial_job, job, config, str(out), weights) for job in todo]
        for done, future in enumerate(as_completed(futures), 1):
            row = future.result()
            writer.append(row)
            _report(progress, done, len(todo), row)


def _run_dask(todo, config, out: Path, weights: str, client, writer, progress) -> None:
    from distributed import as_completed as dask_completed

    config_yaml = config_to_yaml(config)
    jobs_by_key, futures = {}, []
    for job in todo:
        future = client.submit(_remote_trial, job.map, job.map_path, job.method, job.seed, config_yaml, weights,
                               pure=False)
        jobs_by_key[future.key] = job
        futures.append(future)
    for done, future in enumerate(dask_completed(futures), 1):
        line, files = future.result()
        job = jobs_by_key[future.key]
        _write_trial_files(out, job, files)
        row = _core.parse_trial_csv_line(line)
        writer.append(row)
        _report(progress, done, len(todo), row)

