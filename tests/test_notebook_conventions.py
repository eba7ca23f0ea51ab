"""The notebooks' conventions (CONTRIBUTING.md), checked on the source without running anything.

The browser test holds the built pages to the reader's standard; these checks catch the same slips
earlier and say which cell: a live widget (it needs a kernel) must carry the cell tags
``remove-output`` and ``skip-execution`` (the build then leaves it out of the static page instead of
storing an ipympl model no page can load), nothing else may skip execution, every code line fits the
book's 76-character column, and each notebook that runs the compiled kernels (all but the model
chapter, which derives the model and runs no experiment) warms them in its first code cell, tagged
``remove-stdout``: with a cold numba cache ``warm_up`` says that it compiles and how long it took, a
word for the reader in Jupyter that the book's page leaves out. A call that renders media for the static
page (a video or a precomputed static slider: ``animate_*``, ``*_animation``, ``*_slider``) stands alone in
its cell, with no assignment, so that the JupyterLab tests can leave such cells out (``media_cells`` of
``tests/browser/lab.py``) without changing what the later cells see.
"""

import json
import re
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent / "browser"))
from lab import media_cells  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
NOTEBOOKS = sorted((ROOT / "notebooks").glob("[0-9][0-9]_*.ipynb"))
LIVE_CALL = re.compile(r"\b\w+_live\(")
LIVE_TAGS = {"remove-output", "skip-execution"}
COLUMN = 76
MEDIA_CALL = re.compile(r"\b(?:animate_\w+|\w+_animation|\w+_slider)\(")
"""A call of a function that renders media for the static page, anywhere in a cell's code."""


def _code_cells(path):
    cells = json.loads(path.read_text(encoding="utf-8"))["cells"]
    return [(i, c) for i, c in enumerate(cells) if c["cell_type"] == "code"]


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.stem)
def test_live_cells_are_tagged_and_only_they_skip_execution(path):
    wrong = []
    for i, cell in _code_cells(path):
        tags = set(cell.get("metadata", {}).get("tags", []))
        live = bool(LIVE_CALL.search("".join(cell["source"])))
        if live and not LIVE_TAGS <= tags:
            wrong.append(f"cell {i} shows a live widget without the tags {sorted(LIVE_TAGS - tags)}")
        if not live and "skip-execution" in tags:
            wrong.append(f"cell {i} skips execution but shows no live widget")
    assert not wrong, "\n".join(wrong)


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.stem)
def test_code_lines_fit_the_column(path):
    long = [(i, len(line), line.strip()[:50]) for i, cell in _code_cells(path)
            for line in "".join(cell["source"]).splitlines() if len(line) > COLUMN]
    assert not long, f"code lines over {COLUMN} characters (cell, length, start): {long}"


@pytest.mark.parametrize("path", [p for p in NOTEBOOKS if not p.stem.startswith("00_")], ids=lambda p: p.stem)
def test_first_code_cell_warms_up(path):
    i, first = _code_cells(path)[0]
    assert "warm_up()" in "".join(first["source"]), f"cell {i}, the first code cell, does not call warm_up()"
    tags = first.get("metadata", {}).get("tags", [])
    assert "remove-stdout" in tags, f"cell {i}, which calls warm_up(), lacks the tag remove-stdout (tags: {tags})"


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.stem)
def test_every_cell_has_a_unique_id(path):
    """nbformat 4.5 cell ids (the build warns on a missing one; a future nbformat will refuse it)."""
    ids = [c.get("id") for c in json.loads(path.read_text(encoding="utf-8"))["cells"]]
    missing = [i for i, v in enumerate(ids) if not v]
    repeated = len(ids) - len(set(ids))
    assert not missing and not repeated, f"cells without an id: {missing}; ids repeated: {repeated}"


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.stem)
def test_no_saved_run_state(path):
    """A committed notebook holds no saved widget state and no execution timestamps: the build makes the
    page's widget state, and a saved one only grows the file (a saved state made one notebook 300 kB)."""
    nb = json.loads(path.read_text(encoding="utf-8"))
    extra = sorted(set(nb["metadata"]) - {"kernelspec", "language_info"})
    stamped = [i for i, c in enumerate(nb["cells"]) if "execution" in c.get("metadata", {})]
    assert not extra, f"notebook metadata beyond the kernel's: {extra}"
    assert not stamped, f"cells with execution timestamps in their metadata: {stamped}"


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.stem)
def test_media_calls_stand_alone(path):
    cells = json.loads(path.read_text(encoding="utf-8"))["cells"]
    alone = set(media_cells(cells))
    mixed = [i for i, cell in _code_cells(path) if MEDIA_CALL.search("".join(cell["source"])) and i not in alone]
    assert not mixed, (f"cells {mixed} call a static-page media function (video or static slider) together "
                       "with other code: give the call a cell of its own")
