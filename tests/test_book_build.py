"""The book's parallel build: ``book/parallel_read.py`` marks exactly the extensions it vouches for and
forgets the source modules nothing links to, and
``book/build.py`` refuses a number of processes that is not at least one."""

import os
import sys
from pathlib import Path
from types import SimpleNamespace

import pytest

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "book"))
import build  # noqa: E402 - after the sys.path entry above
import parallel_read  # noqa: E402


def _app(*names):
    return SimpleNamespace(extensions={n: SimpleNamespace(name=n, parallel_read_safe=None) for n in names})


def test_declare_marks_the_vouched_extensions_that_are_loaded_and_no_other():
    app = _app("sphinx_multitoc_numbering", "some_other_extension")
    assert parallel_read.declare(app) == ["sphinx_multitoc_numbering"]
    assert app.extensions["sphinx_multitoc_numbering"].parallel_read_safe is True
    assert app.extensions["some_other_extension"].parallel_read_safe is None


def test_unlinked_source_modules_are_forgotten_as_a_serial_read_forgets_them():
    linked = ("code", {}, {"scara.f": "book/api/core"}, "scara")
    env = SimpleNamespace(_viewcode_modules={"scara": linked, "pathlib": ("code", {}, {}, "pathlib"),
                                             "broken": False})
    assert parallel_read.drop_unlinked_sources(None, env) == []
    assert env._viewcode_modules == {"scara": linked, "broken": False}


def test_the_book_lists_parallel_read_after_the_extensions_it_vouches_for():
    import yaml

    config = yaml.safe_load((ROOT / "_config.yml").read_text(encoding="utf-8"))["sphinx"]
    extensions = config["config"]["extensions"]
    assert "parallel_read" in extensions and config["local_extensions"]["parallel_read"] == "book/"
    assert extensions.index("sphinx_multitoc_numbering") < extensions.index("parallel_read")


@pytest.mark.parametrize("jobs", ["0", "-2"])
def test_build_refuses_fewer_than_one_process(jobs, capsys):
    with pytest.raises(SystemExit) as exc:
        build.main(["--jobs", jobs, "--all", "."])
    assert exc.value.code == 2 and f"--jobs must be at least 1, got {jobs}" in capsys.readouterr().err



def test_the_builds_cluster_is_named_to_the_kernels_while_it_runs_and_forgotten_after(monkeypatch):
    """The notebooks' studies find the build's cluster in SCARA_DASK_SCHEDULER: a long one runs there, a short one
    in the kernel."""
    from study_support import where

    from scara import study

    monkeypatch.setenv(study.ENV_SCHEDULER, "tcp://127.0.0.1:9")  # what was there before comes back after
    with build.study_cluster() as cluster:
        address = cluster.scheduler_address
        assert address.startswith("tcp://127.0.0.1:") and os.environ[study.ENV_SCHEDULER] == address
        workers = {w.process.pid for w in cluster.workers.values()}
        sleep = 1.5 * study.IN_PROCESS_SECONDS / 5
        r = study.run_study(where, {"x": list(range(6))}, ["pid"], fixed={"sleep": sleep}, progress=False)
        assert r["pid"].iloc[0] == os.getpid()  # the first run, made here, says the rest is long
        assert set(r["pid"].iloc[1:].astype(int)) <= workers and len(workers) == (os.cpu_count() or 1)
        short = study.run_study(where, {"x": [1, 2]}, ["pid"], progress=False)
        assert short["pid"].eq(os.getpid()).all()
    assert os.environ[study.ENV_SCHEDULER] == "tcp://127.0.0.1:9"
