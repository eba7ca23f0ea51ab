"""The book's parallel build: ``book/parallel_read.py`` marks exactly the extensions it vouches for and
forgets the source modules nothing links to, and
``book/build.py`` refuses a number of processes that is not at least one."""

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
