"""scara.study on a local cluster of two workers: outcomes, batching, progress, the warm-up, run_many,
a failing run, resuming an interrupted study, and a worker killed in the middle of one."""

import math
import os
import signal
import threading
import time

import numpy as np
import pandas as pd
import pytest
from study_support import (
    counted,
    local_client,
    ramp,
    ramp_metrics,
    serial_metrics,
    tracking,
    wait_idle,
    warmed,
)

from scara import study
from scara.errors import ScaraValueError, SimulationDiverged, StudyError
from scara.study import batching

METRICS = ["position_rms", "position_max_all", "torque_peak_2", "torque_rms", "duration"]


@pytest.fixture(scope="module")
def warm_dir(tmp_path_factory):
    where = tmp_path_factory.mktemp("warm")
    os.environ["SCARA_TEST_WARM_DIR"] = str(where)  # inherited by the workers started next
    yield where
    os.environ.pop("SCARA_TEST_WARM_DIR", None)


@pytest.fixture(scope="module")
def client(warm_dir):
    with local_client(2) as c:
        yield c


def _parts(path):
    return sorted(f for f in os.listdir(path) if f.startswith("part-"))


def test_the_local_cluster_listens_on_127_0_0_1_only(client):
    import psutil

    pids = [os.getpid(), *client.run(os.getpid).values()]  # the scheduler and nannies run in this process
    found = [c.laddr for p in pids for c in psutil.Process(p).net_connections(kind="tcp")
             if c.status == psutil.CONN_LISTEN]
    assert len(found) >= 5 and {a.ip for a in found} == {"127.0.0.1"}


def test_diverged_runs_get_nan_metrics_and_the_others_ok(client):
    table = [{"a": 0.001 * (i + 1), "diverge": i % 3 == 1, "stop": i == 5} for i in range(9)]
    result = study.run_study(ramp, table, METRICS, client=client, batch=2)
    diverged = [i % 3 == 1 or i == 5 for i in range(9)]
    assert result["outcome"].tolist() == ["diverged" if d else "ok" for d in diverged]
    for i, d in enumerate(diverged):
        row = result.loc[i]
        if d:
            assert all(math.isnan(row[m]) for m in METRICS if m != "duration")
            # raised at 0.5 s (500 samples of 1 ms), or the run returned with 1501 samples and a bad status
            assert row["duration"] == pytest.approx(1.501 if i == 5 else 0.5, abs=1e-12)
        else:
            exact = ramp_metrics(table[i]["a"], 2.0, 1501)
            assert [row[m] for m in METRICS] == pytest.approx([exact[m] for m in METRICS], rel=1e-14, abs=0.0)
            assert [row[m] for m in METRICS] == [study.METRICS[m].function(ramp(a=table[i]["a"])) for m in METRICS]
    assert list(result.columns) == ["a", "diverge", "stop", *METRICS, "outcome", "seconds"]
    assert (result["seconds"] >= 0).all() and result["seconds"].dtype == np.float64


def test_a_real_simulation_on_the_workers_equals_the_same_run_here(client):
    """Computed torque with six payloads: the compiled engine on the workers, warmed by the experiment's
    warm-up, gives the numbers of the same runs in this process to the last bit."""
    table = [{"payload": p} for p in (0.0, 1.5, 3.0, 4.5, 6.0, 8.0)]
    metrics = ["position_max_all", "torque_peak", "torque_peak_3", "torque_rms", "duration"]
    result = study.run_study(tracking, table, metrics, client=client)
    assert result[metrics].to_dict(orient="records") == serial_metrics(tracking, table, metrics)
    assert result["outcome"].eq("ok").all() and (result["duration"] == 0.2).all()
    assert result["torque_peak_3"].is_monotonic_increasing  # the vertical joint carries the payload's weight


def test_auto_batching_follows_the_rule(client, tmp_path):
    """200 runs of 5 ms: a pilot of one run, then batches of the rule's size; one Parquet file per task."""
    path = tmp_path / "batched.parquet"
    result = study.run_study(ramp, {"sleep": [0.005] * 200, "n": [1101] * 200}, ["duration"], client=client,
                             path=path, progress=False)
    pilot = result.loc[0, "seconds"]
    size = batching.batch_size(pilot, 199, 2)
    assert size > 1
    parts = _parts(path)
    tail = 2 * size  # the last round of the two workers, in tasks of a quarter
    assert len(parts) == batching.task_count(200, 2, run_seconds=pilot)
    assert len(parts) == 1 + math.ceil((199 - tail) / size) + math.ceil(tail / max(1, size // 4))
    sizes = sorted(len(pd.read_parquet(path / f)) for f in parts)
    assert sizes == sorted([1] + [len(b) for b in batching.batches(list(range(1, 200)), size, workers=2)])
    assert (result["duration"] == 1.1).all() and result["outcome"].eq("ok").all()


def test_a_fixed_batch_gives_that_many_runs_per_task(client, tmp_path):
    path = tmp_path / "fixed.parquet"
    study.run_study(counted, {"x": list(range(10))}, ["square"], client=client, path=path, batch=4)
    assert [len(pd.read_parquet(path / f)) for f in _parts(path)] == [4, 4, 2]


def test_the_text_bar_reaches_n_of_n(client, capsys):
    study.run_study(counted, {"x": list(range(12))}, ["cube"], client=client, batch=3, progress=True)
    err = capsys.readouterr().err
    assert "12/12" in err and "study_support.counted" in err


def test_auto_shows_no_bar_when_stderr_is_not_a_terminal(client, capsys):
    result = study.run_study(counted, {"x": list(range(12))}, ["cube"], client=client, batch=3)
    assert capsys.readouterr().err == ""
    assert result["cube"].tolist() == [float(x**3) for x in range(12)]


def test_each_worker_warms_once_and_a_second_study_does_not_again(client, warm_dir):
    for _ in range(2):
        result = study.run_study(warmed, {"x": [1.0, 2.0, 3.0]}, ["value"], client=client, batch=1)
        assert result["value"].tolist() == [1.0, 2.0, 3.0]
    warmed_pids = [int(f.split("-")[1]) for f in os.listdir(warm_dir)]
    assert len(warmed_pids) == len(set(warmed_pids))  # no worker warmed twice
    assert set(client.run(os.getpid).values()) <= set(warmed_pids)  # and each of the two did


def test_run_many_returns_every_run_in_order(client):
    table = [{"a": 0.001 * i, "diverge": i == 3} for i in range(1, 8)]
    with pytest.raises(SimulationDiverged, match=r"^run 2 of the study \(.*\) stopped at t = 0.499 s: diverg") as info:
        study.run_many(ramp, table, client=client, batch=2)
    assert len(info.value.result.t) == 500 and info.value.time == 0.499
    runs = study.run_many(ramp, table, client=client, batch=2, partial=True)
    assert [len(r.t) for r in runs] == [500 if i == 3 else 1501 for i in range(1, 8)]
    assert runs[2].status.startswith("diverged")
    for row, r in zip(table, runs):
        if not row["diverge"]:
            np.testing.assert_array_equal(r.x, ramp(a=row["a"]).x)  # the same code on the same inputs
    assert study.run_many(counted, {"x": [2, 3]}, client=client) == [counted(x=2), counted(x=3)]


def test_another_error_stops_the_study_naming_the_run_after_saving_the_rows_before(client, tmp_path):
    stop = tmp_path / "stop"
    stop.touch()
    path = tmp_path / "failing.parquet"
    table = {"x": list(range(10)), "fail_at": [6] * 10, "stop_file": [str(stop)] * 10}
    with pytest.raises(StudyError, match=r"^run 6 with parameters \{'x': 6, 'fail_at': 6, 'stop_file': '.*'\} "
                                         r"raised RuntimeError: asked to fail at x = 6") as info:
        study.run_study(counted, table, ["square"], client=client, path=path, batch=10)
    assert info.value.run == 6 and info.value.parameters["x"] == 6 and "asked to fail" in info.value.traceback
    saved = study.read_study(path)  # one task of ten runs: the six before the failure are kept
    assert saved.index.tolist() == [0, 1, 2, 3, 4, 5] and saved["square"].tolist() == [0.0, 1, 4, 9, 16, 25]


def test_an_interrupted_study_resumes_without_recomputing_or_duplicating(client, tmp_path):
    log, stop = tmp_path / "calls", tmp_path / "stop"
    log.mkdir()
    stop.touch()
    path = tmp_path / "resumed.parquet"
    n = 30
    table = {"x": list(range(n)), "log": [str(log)] * n, "fail_at": [17] * n, "stop_file": [str(stop)] * n}
    with pytest.raises(StudyError, match="^run 17 "):
        study.run_study(counted, table, ["square", "cube"], client=client, path=path, batch=3)
    wait_idle(client)  # runs of the cancelled tasks still running on the workers finish
    count, stable = -1, 0
    while stable < 5:  # and no call file appears for 0.25 s
        time.sleep(0.05)
        now = len(list(log.iterdir()))
        stable, count = (stable + 1, count) if now == count else (0, now)
    saved = set(study.read_study(path).index)
    first = {f.name for f in log.iterdir()}
    assert 17 not in saved and saved and len(saved) < n
    stop.unlink()
    result = study.run_study(counted, table, ["square", "cube"], client=client, path=path)
    again = sorted(int(f.name.split("-")[0]) for f in log.iterdir() if f.name not in first)
    assert again == sorted(set(range(n)) - saved)  # each row not saved ran once more, no saved row again
    assert result.index.tolist() == list(range(n))
    assert result["square"].tolist() == [float(x * x) for x in range(n)]
    pd.testing.assert_frame_equal(study.read_study(path), result)
    assert pd.read_parquet(path).index.sort_values().tolist() == list(range(n))  # each row on disk once
    calls = len(list(log.iterdir()))
    study.run_study(counted, table, ["square", "cube"], client=client, path=path)  # complete: nothing runs
    assert len(list(log.iterdir())) == calls


def test_a_different_study_in_the_same_path_is_refused_naming_path(client, tmp_path):
    path = tmp_path / "one.parquet"
    study.run_study(counted, {"x": [1, 2, 3]}, ["square"], client=client, path=path)
    with pytest.raises(ScaraValueError, match=r"^path '.*one.parquet' holds a different study: its table differs"):
        study.run_study(counted, {"x": [1, 2, 4]}, ["square"], client=client, path=path)
    with pytest.raises(ScaraValueError, match=r"^path .* its table differs \(rows 3 there, 4 here\)"):
        study.run_study(counted, {"x": [1, 2, 3, 4]}, ["square"], client=client, path=path)
    with pytest.raises(ScaraValueError, match=r"^path .* its metrics differ \(metrics \['square'\] there, "):
        study.run_study(counted, {"x": [1, 2, 3]}, ["square", "cube"], client=client, path=path)
    with pytest.raises(ScaraValueError, match=r"^path .* its fixed arguments differ \(fixed \{\} there, "):
        study.run_study(counted, {"x": [1, 2, 3]}, ["square"], fixed={"fail_at": 9}, client=client, path=path)
    with pytest.raises(ScaraValueError, match=r"^path .* its experiment differs"):
        study.run_study(warmed, {"x": [1, 2, 3]}, ["value"], client=client, path=path)
    (tmp_path / "other").mkdir()
    (tmp_path / "other" / "notes.txt").write_text("mine")
    with pytest.raises(ScaraValueError, match=r"^path '.*other' is a non-empty directory that holds no study"):
        study.run_study(counted, {"x": [1]}, ["square"], client=client, path=tmp_path / "other")
    with pytest.raises(ScaraValueError, match=r"^path must be a directory .*, got the file '.*notes.txt'"):
        study.run_study(counted, {"x": [1]}, ["square"], client=client, path=tmp_path / "other" / "notes.txt")


def test_a_worker_killed_mid_study_loses_no_row_and_duplicates_none(client, tmp_path):
    """Runs of 0.2 s, two per task; one worker process killed (SIGKILL) once a few rows are saved."""
    path = tmp_path / "killed.parquet"
    table = [{"a": 0.001 * (i + 1), "b": 1.0 + i, "sleep": 0.2} for i in range(24)]
    pids = client.run(os.getpid)
    outcome = {}

    def run():
        try:
            outcome["result"] = study.run_study(ramp, table, METRICS, client=client, path=path, batch=2)
        except BaseException as e:  # noqa: B036 - reported to the test below
            outcome["error"] = e

    thread = threading.Thread(target=run)
    thread.start()
    end = time.monotonic() + 60
    while not (path.is_dir() and len(_parts(path)) >= 2) and time.monotonic() < end:
        time.sleep(0.02)
    assert thread.is_alive() and len(_parts(path)) < 12, "the study ended before a worker could be killed"
    os.kill(next(iter(pids.values())), signal.SIGKILL)
    thread.join(120)
    assert not thread.is_alive() and "error" not in outcome, outcome.get("error")
    assert set(client.run(os.getpid).values()) != set(pids.values())  # the killed worker was replaced
    result = outcome["result"]
    assert result.index.tolist() == list(range(24))
    on_disk = pd.read_parquet(path)
    assert sorted(on_disk.index.tolist()) == list(range(24))  # every run once on disk
    pd.testing.assert_frame_equal(on_disk.sort_index(), result)
    serial = serial_metrics(ramp, [dict(r, sleep=0.0) for r in table], METRICS)
    assert result[METRICS].to_dict(orient="records") == serial
