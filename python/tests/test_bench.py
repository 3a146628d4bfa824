"""fhdrl.bench.run: the same trials.csv rows as fhdrl_bench, locally and on Dask with a worker killed."""
from __future__ import annotations

import os
import signal
import subprocess
import threading
import time

import pytest

import fhdrl
import fhdrl.bench


def _rows_without_wall(path) -> list:
    header = fhdrl._core.trial_csv_header().strip().split(",")
    wall = header.index("wall_s")
    lines = path.read_text().splitlines()
    assert lines[0].split(",") == header
    rows = [line.split(",") for line in lines[1:]]
    return sorted((",".join(r[:wall] + r[wall + 1:]) for r in rows))


def test_local_run_writes_the_rows_fhdrl_bench_writes(scenario1, build_dir, tmp_path):
    fhdrl.bench.run([scenario1], ["nf", "fh"], 2, out=tmp_path / "py", jobs=2, progress=False)
    subprocess.run([str(build_dir / "fhdrl_bench"), "--maps", scenario1, "--methods", "nf,fh", "--seeds", "2",
                    "--out", str(tmp_path / "cpp"), "--no-figures"], check=True, capture_output=True)
    assert _rows_without_wall(tmp_path / "py" / "trials.csv") == _rows_without_wall(tmp_path / "cpp" / "trials.csv")
    summary = tmp_path / "py" / "trials" / "scenario1" / "nf" / "seed_1" / "summary.json"
    assert summary.exists()


def test_rerun_skips_recorded_trials(scenario1, tmp_path):
    seen = []
    fhdrl.bench.run([scenario1], ["nf"], 1, out=tmp_path, progress=lambda d, t, r: seen.append(r.key))
    fhdrl.bench.run([scenario1], ["nf"], 2, out=tmp_path, progress=lambda d, t, r: seen.append(r.key))
    assert seen == [("scenario1", "nf", 1), ("scenario1", "nf", 2)]
    assert len((tmp_path / "trials.csv").read_text().splitlines()) == 3


def test_unknown_method_is_a_parameter_error(scenario1, tmp_path):
    with pytest.raises(fhdrl.ParameterError, match="--methods"):
        fhdrl.bench.run([scenario1], ["nearest"], 1, out=tmp_path)


def test_dask_run_survives_a_killed_worker(tmp_path):
    distributed = pytest.importorskip("distributed")
    scenario2 = fhdrl.shipped_map("scenario2")
    fhdrl.bench.run([scenario2], ["nf"], 4, out=tmp_path / "local", jobs=2, progress=False)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None,
                                  silence_logs=40) as cluster, distributed.Client(cluster) as client:
        pids = client.run(os.getpid)
        killed = []

        def kill_a_busy_worker():
            deadline = time.time() + 60
            while time.time() < deadline and not killed:
                busy = [w for w, tasks in client.processing().items() if tasks]
                if busy:
                    time.sleep(0.3)  # well inside a trial of ~1 s
                    if client.processing().get(busy[0]):
                        os.kill(pids[busy[0]], signal.SIGKILL)
                        killed.append(busy[0])
                time.sleep(0.05)

        killer = threading.Thread(target=kill_a_busy_worker)
        killer.start()
        rows = fhdrl.bench.run([scenario2], ["nf"], 4, out=tmp_path / "dask", client=client, progress=False)
        killer.join()
    assert killed, "no worker was busy to kill"
    assert len(rows) == 4 and not any(r.failed for r in rows)
    assert _rows_without_wall(tmp_path / "dask" / "trials.csv") == _rows_without_wall(tmp_path / "local" / "trials.csv")
    for seed in range(1, 5):
        assert (tmp_path / "dask" / "trials" / "scenario2" / "nf" / f"seed_{seed}" / "summary.json").exists()
