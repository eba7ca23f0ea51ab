"""Figure references of the notebooks read "Fig. 6.2" in JupyterLab as on the book's pages
(``book/figure_links.py``): written as markdown links whose text is the number Sphinx gives the figure,
with no ``{numref}`` role left (JupyterLab's MyST renderer cannot resolve one to a code cell's figure).
"""

import importlib.util
import json
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
_spec = importlib.util.spec_from_file_location("figure_links", ROOT / "book" / "figure_links.py")
figure_links = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(figure_links)

CHAPTERS = figure_links.chapter_numbers()
NOTEBOOKS = [p for p in sorted((ROOT / "notebooks").glob("[0-9][0-9]_*.ipynb")) if f"notebooks/{p.stem}" in CHAPTERS]


def _markdown(path):
    nb = json.loads(path.read_text(encoding="utf-8"))
    return nb, ["".join(c["source"]) for c in nb["cells"] if c["cell_type"] == "markdown"]


def test_chapter_numbers_follow_the_toc():
    assert CHAPTERS["notebooks/00_model"] == 1
    assert CHAPTERS["notebooks/01_manipulability"] == 2
    numbers = sorted(CHAPTERS.values())
    assert numbers == list(range(1, len(numbers) + 1))
    assert "book/intro" not in CHAPTERS and "book/errata" not in CHAPTERS  # unnumbered parts


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.stem)
def test_figure_links_carry_the_figure_number(path):
    nb, cells = _markdown(path)
    numbers = figure_links.figure_numbers(nb, CHAPTERS[f"notebooks/{path.stem}"])
    roles = [m[0] for text in cells for m in figure_links.NUMREF.finditer(text)]
    assert not roles, f"{{numref}} roles left (run `python book/figure_links.py`): {roles}"
    wrong = [(m["label"], m["number"], numbers.get(m["label"])) for text in cells
             for m in figure_links.LINK.finditer(text) if numbers.get(m["label"]) != m["number"]]
    assert not wrong, f"(label, written, actual) of stale figure links (run `python book/figure_links.py`): {wrong}"


def test_the_rewrite_is_what_the_notebooks_hold():
    """The script, run on the committed notebooks, changes nothing (and so also reports no stray label)."""
    assert figure_links.main(["--check"]) == 0


def test_every_figure_takes_a_number_in_cell_order():
    """Code cells' figures and markdown {figure} directives, named or not, numbered in the order of the cells."""
    nb = {"cells": [
        {"cell_type": "markdown", "source": ["```{figure} a.png\n", ":name: fig-m\n", ":width: 50%\n", "\n",
                                             "cap\n", "```\n", "\n", ":::{figure} b.png\n", "c\n", ":::\n"]},
        {"cell_type": "code", "metadata": {"mystnb": {"figure": {"name": "fig-c", "caption": "x"}}}, "source": []},
        {"cell_type": "code", "metadata": {}, "source": []},
    ]}
    assert figure_links.figure_labels(nb) == ["fig-m", "", "fig-c"]
    assert figure_links.figure_numbers(nb, 3) == {"fig-m": "3.1", "fig-c": "3.3"}


def test_rewrite_turns_roles_into_links_and_renumbers():
    text = "See {numref}`fig-a` and [Fig. 9.9](#fig-b); {numref}`fig-z` is elsewhere."
    problems = []
    out = figure_links._rewrite(text, {"fig-a": "3.1", "fig-b": "3.2"}, problems, "here")
    assert out == "See [Fig. 3.1](#fig-a) and [Fig. 3.2](#fig-b); {numref}`fig-z` is elsewhere."
    assert problems == ["here: {numref}`fig-z` names no figure of this notebook"]
