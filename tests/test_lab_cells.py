"""Which cells the JupyterLab tests run: ``lab.live_cells`` on small notebooks of known dependencies, and on
the book's notebooks (every live cell, and every name a needed cell reads bound by a needed cell or built in)."""

import builtins
import json
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests" / "browser"))
import lab  # noqa: E402 - after the sys.path entry above


def _code(source, tags=()):
    return {"cell_type": "code", "source": source, "metadata": {"tags": list(tags)}}


def _md(text):
    return {"cell_type": "markdown", "source": text, "metadata": {}}


def test_live_cells_follow_the_names_a_live_cell_reads_back_to_their_last_binding():
    cells = [
        _md("# title"),
        _code("import numpy as np\nfrom scara import experiments\nexperiments.warm_up()"),  # 1: always
        _code("robot = make()\nspeed = 2.0"),                        # 2: binds robot (read by 6 via 5)
        _code("figure(np.sin(1.0))"),                                # 3: reads only, binds nothing needed
        _code("robot = np.array([1.0])"),                            # 4: the later binding of robot: wins
        _code("pose = robot * 2\nunused = 3"),                       # 5: binds pose, read by the live cell
        _code("vp.pose_live(pose, n=speed)", tags=["skip-execution"]),  # 6: live
        _code("later = pose"),                                       # 7: after the live cell: not needed
    ]
    assert lab.live_cells(cells) == [1, 2, 4, 5, 6]


def test_a_magic_cell_runs_when_it_comes_before_a_needed_cell():
    cells = [_code("import x"), _code("%matplotlib widget"), _code("x.live()", tags=["skip-execution"]),
             _code("%timeit x")]
    assert lab.live_cells(cells) == [0, 1, 2]


def test_a_notebook_without_live_cells_runs_its_first_code_cell_only():
    assert lab.live_cells([_md("text"), _code("import a"), _code("a.plot()")]) == [1]


def test_every_name_the_needed_cells_of_the_book_read_is_bound_by_a_needed_cell():
    for path in sorted((ROOT / "notebooks").glob("*.ipynb")):
        cells = json.loads(path.read_text(encoding="utf-8"))["cells"]
        keep = lab.live_cells(cells)
        live = [i for i, c in enumerate(cells) if "skip-execution" in c["metadata"].get("tags", [])]
        assert set(live) <= set(keep), path.name
        bound = set(dir(builtins))
        for i in keep:
            names = lab._bound_and_read("".join(cells[i]["source"]))
            assert names is not None, f"{path.name} cell {i} is not plain Python"
            missing = names[1] - bound - names[0]
            assert not missing, f"{path.name} cell {i} reads {sorted(missing)}, bound by no cell run before it"
            bound |= names[0]
