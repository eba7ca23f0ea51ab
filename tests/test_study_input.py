"""scara.study without a cluster: the marker, the metrics against hand computations, the table's checks,
the batching rule and bad input (every check runs before a cluster is started or reached)."""

import math
import os

import numpy as np
import pandas as pd
import pytest
from study_support import counted, ramp, ramp_metrics, synthetic_result

from scara import study
from scara.errors import ScaraValueError
from scara.study import batching
from scara.study.table import check_table, rows, table_hash
from scara.study.tasks import diverged_row, metric_row


def test_the_marker_records_name_parameters_returns_and_warm_up():
    info = study.experiment_info(counted)
    assert info.name == "study_support.counted"
    assert info.parameters == ("x", "log", "fail_at", "stop_file")
    assert info.returns == ("square", "cube")
    assert study.experiment_info(ramp).returns is None and study.experiment_info(ramp).warm is None
    assert study.is_experiment(ramp) and not study.is_experiment(np.sin) and not study.is_experiment("ramp")


@pytest.mark.parametrize("bad", [lambda x=1.0: x, np.sin, "study_support.ramp", synthetic_result])
def test_a_function_that_is_not_an_experiment_is_refused_naming_experiment(bad):
    with pytest.raises(ScaraValueError, match=r"^experiment must be a function marked with @scara\.study\.experiment"):
        study.run_study(bad, {"a": [1.0]}, ["duration"])
    with pytest.raises(ScaraValueError, match=r"^experiment must be"):
        study.run_many(bad, {"a": [1.0]})


def test_only_module_level_functions_can_be_marked():
    with pytest.raises(ScaraValueError, match="experiment must be a function defined at the top level"):
        study.experiment(lambda x=1.0: x)

    def nested(x=1.0):
        return x

    with pytest.raises(ScaraValueError, match="<locals>"):
        study.experiment(nested)
    with pytest.raises(ScaraValueError, match="experiment must be a Python function, got <ufunc 'sin'>"):
        study.experiment(np.sin)
    for returns in ("square", (), ("a", "a"), ("a", 1)):
        with pytest.raises(ScaraValueError, match="^returns must be"):
            study.experiment(returns=returns)
    with pytest.raises(ScaraValueError, match="^warm must be"):
        study.experiment(warm=3)


@pytest.mark.parametrize("name", sorted(study.METRICS))
def test_each_metric_against_its_hand_computation(name):
    a, b, n = 0.003, 1.5, 1601
    result = synthetic_result(a, b, n)
    expected = ramp_metrics(a, b, n)[name]
    # sums of n squares of equal numbers: exact but for the rounding of a mean and a square root
    assert study.METRICS[name].function(result) == pytest.approx(expected, rel=1e-14, abs=0.0)
    assert study.METRICS[name].name == name and study.METRICS[name].unit in ("m", "N m", "N", "rad", "s")


def test_metrics_cover_what_the_contract_lists():
    want = {"position_rms", "position_max", "position_max_all", "torque_peak", "torque_rms", "joint_error_max",
            "duration"} | {f"torque_peak_{i}" for i in range(1, 5)}
    assert want <= set(study.METRICS) and study.SETTLE == 1.0 and study.TASK_SECONDS == 0.5
    assert study.ENV_SCHEDULER == "SCARA_DASK_SCHEDULER"


def test_a_diverged_run_gets_nan_but_its_duration():
    partial = synthetic_result(0.01, 2.0, 500, status="diverged")
    row, outcome = metric_row(partial, ("position_max_all", "duration"), None)
    assert outcome == "diverged" and math.isnan(row["position_max_all"]) and row["duration"] == 0.5
    assert diverged_row(("square",), ("square",), None) == {"square": pytest.approx(math.nan, nan_ok=True)}


def test_a_run_shorter_than_settle_is_refused_by_the_settled_metrics():
    short = synthetic_result(0.01, 2.0, 900)
    with pytest.raises(ScaraValueError, match="less than study.SETTLE"):
        study.METRICS["joint_error_max"].function(short)
    assert study.METRICS["position_max_all"].function(short) == pytest.approx(0.02, rel=1e-15)


def test_the_three_forms_of_a_table_give_the_same_frame():
    info = study.experiment_info(ramp)
    forms = [{"a": [0.1, 0.2], "n": [1001, 2001], "diverge": [False, True]},
             [{"a": 0.1, "n": 1001, "diverge": False}, {"a": 0.2, "n": 2001, "diverge": True}],
             pd.DataFrame({"a": [0.1, 0.2], "n": [1001, 2001], "diverge": [False, True]}, index=[7, 3])]
    frames = [check_table(f, info.parameters) for f in forms]
    for f in frames:
        pd.testing.assert_frame_equal(f, frames[0])
    assert list(frames[0].index) == [0, 1] and frames[0].index.name == "run"
    assert [str(t) for t in frames[0].dtypes] == ["float64", "int64", "bool"]
    assert rows(frames[0]) == [{"a": 0.1, "n": 1001, "diverge": False}, {"a": 0.2, "n": 2001, "diverge": True}]
    assert all(type(v) in (float, int, bool) for r in rows(frames[0]) for v in r.values())
    assert table_hash(frames[0]) == table_hash(frames[2])
    assert table_hash(frames[0]) != table_hash(check_table({"a": [0.1, 0.2000000000000001]}, info.parameters))
    mixed = check_table({"a": [1, 0.5]}, info.parameters)
    assert str(mixed["a"].dtype) == "float64" and rows(mixed) == [{"a": 1.0}, {"a": 0.5}]


@pytest.mark.parametrize("table, message", [
    ([], "table must have at least one row"),
    ({}, "table must have at least one row"),
    ({"a": []}, "table must have at least one row"),
    (pd.DataFrame(), "table must have at least one row"),
    (pd.DataFrame({"a": []}), "table must have at least one row"),
    ({"a": [0.1, float("nan")]}, r"table's column 'a' must hold numbers, bools or strings \(never NaN or None\), "
                                 r"got nan in row 1"),
    (pd.DataFrame({"a": [0.1, np.nan]}), "got nan in row 1"),
    ({"a": [0.1, None]}, "got None in row 1"),
    ({"a": [0.1, [1.0]]}, r"got \[1.0\] in row 1"),
    ({"a": [0.1, "x"]}, r"table's column 'a' must hold one kind of value, got \['float', 'str'\]"),
    ({"mass": [1.0]}, r"table's column 'mass' is not a parameter of the experiment, whose parameters are "
                      r"\['a', 'b', 'n', 'sleep', 'diverge', 'stop'\]"),
    ([{"a": 1.0}, {"b": 1.0}], "table's rows must all have the same keys"),
    ({"a": [1.0], "b": [1.0, 2.0]}, "table's columns must have equal lengths"),
    ({"a": 1.0}, "table must map each column name to a sequence of values"),
    ("a", "table must be a pandas DataFrame, a list of dicts or a dict of columns"),
    (3.0, "table must be a pandas DataFrame"),
    ([1.0, 2.0], "table must be a list of dicts, got 1.0 as row 0"),
])
def test_bad_tables_are_refused_naming_table(table, message):
    with pytest.raises(ScaraValueError, match=f"^{message}" if message.startswith("table") else message):
        study.run_study(ramp, table, ["duration"])


@pytest.mark.parametrize("metrics, message", [
    (["wobble"], r"metrics names the unknown metric 'wobble'; the known ones are \['position_rms'"),
    ([], "metrics must be a non-empty list of metric names"),
    ("duration", "metrics must be a non-empty list of metric names"),
    (["duration", "duration"], "metrics names a metric twice"),
    ([3], "metrics names the unknown metric 3"),
])
def test_bad_metrics_are_refused_naming_metrics(metrics, message):
    with pytest.raises(ScaraValueError, match=f"^{message}"):
        study.run_study(ramp, {"a": [1.0]}, metrics)


def test_a_row_experiments_metrics_are_its_returns():
    with pytest.raises(ScaraValueError, match=r"unknown metric 'duration'; the known ones are \['square', 'cube'\]"):
        study.run_study(counted, {"x": [1]}, ["duration"])
    with pytest.raises(ScaraValueError, match=r"unknown metric 'other'"):  # returned, but not declared
        study.run_study(counted, {"x": [1]}, ["other"])


@pytest.mark.parametrize("batch", [0, -1, 1.5, True, "x", 2.0])
def test_bad_batch_is_refused_naming_batch(batch):
    with pytest.raises(ScaraValueError, match="^batch must be an integer"):
        study.run_study(ramp, {"a": [1.0]}, ["duration"], batch=batch)
    with pytest.raises(ScaraValueError, match="^batch must be an integer"):
        study.run_many(ramp, {"a": [1.0]}, batch=batch)


@pytest.mark.parametrize("progress", ["yes", 1, 0, None, "Auto"])
def test_bad_progress_is_refused_naming_progress(progress):
    with pytest.raises(ScaraValueError, match=r"^progress must be one of \('auto', True, False\)"):
        study.run_study(ramp, {"a": [1.0]}, ["duration"], progress=progress)


@pytest.mark.parametrize("client", [3, b"tcp://127.0.0.1:8786", object(), ["tcp://127.0.0.1:8786"]])
def test_a_client_of_a_wrong_type_is_refused_naming_client(client):
    with pytest.raises(ScaraValueError, match="^client must be None, a scheduler address"):
        study.run_study(ramp, {"a": [1.0]}, ["duration"], client=client)
    with pytest.raises(ScaraValueError, match="^client must be None"):
        study.run_many(ramp, {"a": [1.0]}, client=client)


def test_an_address_where_no_scheduler_listens_is_refused_naming_client(monkeypatch):
    monkeypatch.setattr("scara.study.cluster.CONNECT_TIMEOUT", 2.0)
    with pytest.raises(ScaraValueError, match=r"^client = 'tcp://127.0.0.1:9': no Dask scheduler could be reached"):
        study.run_study(ramp, {"a": [1.0]}, ["duration"], client="tcp://127.0.0.1:9")


def test_the_batching_rule():
    # T / t_run = 100 runs per task, but 4 tasks per worker on 2 workers bound it at 199 // 8 = 24
    assert batching.batch_size(0.005, 199, 2) == 24
    assert batching.batch_size(0.05, 10_000, 2) == 10        # T / t_run
    assert batching.batch_size(0.0, 10_000, 4) == 625        # an untimeable run: the load bound
    assert batching.batch_size(2.0, 10_000, 2) == 1          # a run longer than T: one per task
    assert batching.batch_size(0.01, 7, 2) == 1              # too few runs for 4 tasks per worker
    # the pilot, 151 runs in tasks of 24, the last 2 x 24 runs in tasks of 24 // 4 = 6
    assert batching.task_count(200, 2, run_seconds=0.005) == 1 + math.ceil(151 / 24) + 48 // 6 == 16
    assert batching.task_count(200, 2, batch=7) == 29 and batching.task_count(1, 2, run_seconds=1.0) == 1
    assert batching.batches([0, 1, 2, 3, 4], 2) == [[0, 1], [2, 3], [4]]  # a fixed batch: no taper
    tapered = batching.batches(list(range(20)), 4, workers=2)
    assert [len(b) for b in tapered] == [4, 4, 4] + [1] * 8 and sum(tapered, []) == list(range(20))
    assert [len(b) for b in batching.batches(list(range(5)), 8, workers=2)] == [2, 2, 1]  # all in the tail
    assert batching.tail_size(3) == 1 and batching.tail_size(24) == 6


def test_importing_scara_study_loads_neither_dask_nor_pandas():
    """The heavy packages (about 2.5 s to import) load when a study runs, not when the package is imported."""
    import subprocess
    import sys

    code = ("import sys, scara.study; print(sorted(m for m in ('distributed', 'dask', 'pandas', 'pyarrow', 'tqdm') "
            "if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=600)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip().splitlines()[-1] == "[]"


def _store(path, **change):
    from scara.study.store import StudyStore

    manifest = {"experiment": "m.f", "metrics": ["y"], "columns": ["x"], "rows": 2, "table_hash": "0" * 64,
                "version": "0.1.0"}
    return StudyStore(path, manifest | change)


def test_the_store_refuses_another_version_and_a_run_saved_twice(tmp_path):
    path = tmp_path / "s.parquet"
    store = _store(path)
    assert store.saved is None and store.saved_runs() == set()
    with pytest.raises(ScaraValueError, match="it was saved by another version of scara"):
        _store(path, version="0.0.9")
    part = pd.DataFrame({"x": [1.0], "y": [2.0], "outcome": ["ok"], "seconds": [0.1]},
                        index=pd.Index([1], name="run"))
    store.write(part)
    (path / ".part-0000000.parquet.abc.tmp").write_bytes(b"half a file")  # left by a study killed while writing
    again = _store(path)
    assert again.saved_runs() == {1} and not [f for f in os.listdir(path) if f.endswith(".tmp")]
    pd.testing.assert_frame_equal(again.saved, part)
    os.replace(path / "part-0000001.parquet", path / "part-0000000.parquet")
    store.write(part)  # the same run in a second file: never done by a study, caught when reading
    with pytest.raises(ScaraValueError, match=r"holds runs saved twice: \[1\]"):
        study.read_study(path)
    with pytest.raises(ScaraValueError, match="is not a study's directory"):
        study.read_study(tmp_path)
