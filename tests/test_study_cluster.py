"""Where a study runs: the local cluster a study starts itself, and a scheduler and workers started apart
(``dask scheduler``, ``dask worker``) reached by its address, given as ``client=`` or in SCARA_DASK_SCHEDULER."""

import json
import os
import pathlib
import subprocess
import sys
import time

import pytest
from study_support import ramp, serial_metrics

from scara import study

METRICS = ["position_rms", "position_max", "position_max_all", "torque_peak", "torque_rms", "joint_error_max"]
TABLE = [{"a": 0.0005 * (i + 1), "b": 0.5 + 0.1 * i, "n": 1001 + 10 * i} for i in range(50)]
TESTS = pathlib.Path(__file__).resolve().parent
ROOT = TESTS.parent
DASK = pathlib.Path(sys.executable).parent / "dask"


def _check(result, table):
    assert result.index.tolist() == list(range(len(table)))  # every row once, in order
    assert result[["a", "b", "n"]].to_dict(orient="records") == table
    assert result["outcome"].eq("ok").all()
    # the same code on the same inputs, here and on the workers: equal to the last bit
    assert result[METRICS].to_dict(orient="records") == serial_metrics(ramp, table, METRICS)


def test_the_default_local_cluster_runs_every_row_once_in_order(monkeypatch):
    monkeypatch.delenv(study.ENV_SCHEDULER, raising=False)
    _check(study.run_study(ramp, TABLE, METRICS), TABLE)


@pytest.fixture(scope="module")
def scheduler(tmp_path_factory):
    """A scheduler and two workers of one thread each, started apart on 127.0.0.1; its address."""
    where = tmp_path_factory.mktemp("scheduler")
    file = where / "scheduler.json"
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(ROOT), str(TESTS), os.environ.get("PYTHONPATH", "")]))
    log = open(where / "log.txt", "w")
    procs = []
    try:
        scheduler = [str(DASK), "scheduler", "--host", "127.0.0.1", "--port", "0", "--no-dashboard",
                     "--dashboard-address", "127.0.0.1:0", "--scheduler-file", str(file)]
        procs.append(subprocess.Popen(scheduler, env=env, stdout=log, stderr=log, cwd=where))
        end = time.monotonic() + 120
        while not (file.exists() and file.stat().st_size) and time.monotonic() < end:
            time.sleep(0.1)
        for _ in range(2):
            procs.append(subprocess.Popen([str(DASK), "worker", "--scheduler-file", str(file), "--nworkers", "1",
                                           "--nthreads", "1", "--no-dashboard", "--host", "127.0.0.1",
                                           "--dashboard-address", "127.0.0.1:0"],
                                          env=env, stdout=log, stderr=log, cwd=where))
        address = json.loads(file.read_text())["address"]
        from distributed import Client

        with Client(address, set_as_default=False) as c:
            c.wait_for_workers(2, timeout=120)
        yield address, [p.pid for p in procs]
    finally:
        for p in reversed(procs):
            p.terminate()
        for p in reversed(procs):
            try:
                p.wait(30)
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait()
        log.close()


def listening(pids):
    """The addresses the processes ``pids`` and their children listen on (TCP)."""
    import psutil

    procs = [psutil.Process(p) for p in pids]
    procs += [c for p in list(procs) for c in p.children(recursive=True)]
    return [c.laddr for p in procs for c in p.net_connections(kind="tcp") if c.status == psutil.CONN_LISTEN]


def test_a_separately_started_scheduler_by_its_address(scheduler):
    address, pids = scheduler
    assert address.startswith("tcp://127.0.0.1:")
    _check(study.run_study(ramp, TABLE, METRICS, client=address), TABLE)
    addresses = listening(pids)
    assert len(addresses) >= 5 and {a.ip for a in addresses} == {"127.0.0.1"}  # scheduler, nannies, workers


def test_a_separately_started_scheduler_from_the_environment(scheduler, monkeypatch):
    address, _ = scheduler
    monkeypatch.setenv(study.ENV_SCHEDULER, address)
    table = TABLE[:20]
    _check(study.run_study(ramp, table, METRICS, batch=3), table)
    from distributed import Client

    with Client(address, set_as_default=False) as c:  # the study ran there, on both workers
        assert len(c.scheduler_info(n_workers=-1)["workers"]) == 2
        assert c.run(lambda: "study_support" in sys.modules) == dict.fromkeys(c.run(lambda: 0), True)
