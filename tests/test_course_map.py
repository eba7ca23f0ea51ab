"""The course's front matter: the map of the chapters and the time estimate, against the chapters' sources.

The map's arcs are read back from the drawn figure (:func:`scara.viz.course_map.drawn_edges`) and compared
with the links of every chapter's *What you need* box, found here with a parser of its own (line by line,
not the package's regular expressions), so the figure cannot drift from what the chapters say.
"""

import json
import re
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import pytest
from matplotlib.text import Text

from scara import course
from scara.errors import ScaraValueError
from scara.viz import course_map, style

ROOT = Path(__file__).resolve().parents[1]
MIN_PX = 11.0
"""The map's text at page scale, CSS pixels (it is read at a glance: larger than the book's 9 px floor)."""


def _box_lines(nb_path):
    """The lines of a notebook's *What you need* box, or None."""
    for cell in json.loads(nb_path.read_text(encoding="utf-8"))["cells"]:
        if cell["cell_type"] != "markdown":
            continue
        lines = "".join(cell["source"]).split("\n")
        for i, line in enumerate(lines):
            if line.startswith(":::") and "{admonition} What you need" in line:
                fence = line[: len(line) - len(line.lstrip(":"))]
                body = []
                for later in lines[i + 1:]:
                    if later.strip() == fence:
                        return body
                    body.append(later)
    return None


def _expected_edges(chapters):
    """``(a, b)``: b needs a, from each box's links; a sentence with "built here" points the other way."""
    number = {Path(c.file).name: c.number for c in chapters}
    edges = set()
    for c in chapters:
        lines = _box_lines(c.path)
        if lines is None:
            continue
        for sentence in " ".join(lines).split(". "):
            for target in re.findall(r"\]\(([^)#]+?)\.ipynb", sentence):
                other = number.get(Path(target).name)
                if other is None or other == c.number:
                    continue
                edges.add((c.number, other) if "built here" in sentence else (other, c.number))
    return sorted(edges)


@pytest.fixture(scope="module")
def notebooks():
    return [c for c in course.chapters(ROOT) if c.is_notebook]


@pytest.fixture(scope="module")
def drawn(notebooks):
    style.apply()
    return course_map.course_map(notebooks, course.dependencies(notebooks))


def test_the_map_draws_exactly_the_links_of_the_boxes(notebooks, drawn):
    expected = _expected_edges(notebooks)
    assert expected, "no chapter links to another one: the parser or the boxes are broken"
    assert course_map.drawn_edges(drawn) == expected
    # the model is needed by every chapter whose box links to it, and trajectory planning feeds CLIK
    number = {Path(c.file).name: c.number for c in notebooks}
    assert (number["00_model"], number["03_inverse_kinematics"]) in expected
    assert (number["02_trajectory"], number["03_inverse_kinematics"]) in expected
    assert (number["03_inverse_kinematics"], number["02_trajectory"]) not in expected


def test_every_notebook_chapter_has_its_box_on_the_map(notebooks, drawn):
    gids = sorted(p.get_gid() for ax in drawn.axes for p in ax.patches if (p.get_gid() or "").startswith("chapter:"))
    assert gids == sorted(f"chapter:{c.number}" for c in notebooks)
    numbers = [c.number for c in course.chapters(ROOT)]
    assert numbers == list(range(1, len(numbers) + 1))


def test_the_map_is_legible_at_page_scale(drawn):
    width = drawn.get_size_inches()[0]
    assert width * style.DPI <= style.COLUMN_PX, "the map would be scaled down on the page"
    texts = [t for t in drawn.findobj(Text) if t.get_visible() and t.get_text().strip()]
    assert texts
    small = [(t.get_text(), style.shown_px(t.get_fontsize(), width)) for t in texts
             if style.shown_px(t.get_fontsize(), width) < MIN_PX]
    assert not small, f"map text under {MIN_PX} px on the page: {small}"


def test_links_split_needs_from_what_the_chapter_builds():
    box = ("The Jacobian of [the model](00_model.ipynb) and [poses](../notebooks/01_x.ipynb#top). "
           "The reference built here is the one [CLIK](03_ik.ipynb) follows; see also [the API](../book/api.md).")
    assert course.links(box) == (["00_model", "01_x"], ["03_ik"])
    assert course.links("No link at all.") == ([], [])


def _write_course(tmp_path, markdown_cells, code_tags):
    cells = [{"cell_type": "markdown", "id": f"m{i}", "metadata": {}, "source": s}
             for i, s in enumerate(markdown_cells)]
    cells += [{"cell_type": "code", "id": f"c{i}", "metadata": {"tags": tags}, "source": "x = 1",
               "outputs": [], "execution_count": None} for i, tags in enumerate(code_tags)]
    (tmp_path / "notebooks").mkdir()
    nb = {"cells": cells, "metadata": {}, "nbformat": 4, "nbformat_minor": 5}
    (tmp_path / "notebooks" / "00_a.ipynb").write_text(json.dumps(nb), encoding="utf-8")
    (tmp_path / "notebooks" / "01_b.ipynb").write_text(json.dumps(nb), encoding="utf-8")
    (tmp_path / "intro.md").write_text("# Intro\n", encoding="utf-8")
    (tmp_path / "_toc.yml").write_text(
        "format: jb-book\nroot: intro\nparts:\n  - caption: Start\n    chapters:\n      - file: intro\n"
        "  - caption: One\n    numbered: true\n    chapters:\n      - file: notebooks/00_a\n"
        "  - caption: Two  # a comment\n    numbered: true\n    chapters:\n      - file: notebooks/01_b\n",
        encoding="utf-8")


def test_the_time_estimate_applies_its_rule(tmp_path):
    prose = " ".join(["word"] * 200)
    markdown = [
        f"# A chapter\n\n{prose} with $x^2$ inline and `code`.\n\n$$\na = b\n$$\n",
        "## Exercises\n\n1. **One.** Do it.\n\n   :::{dropdown} Solution\n   " + " ".join(["hidden"] * 500)
        + "\n   :::\n\n2. **Two.** Again.\n",
    ]
    _write_course(tmp_path, markdown, [[], ["remove-output", "skip-execution"]])
    chapters = course.chapters(tmp_path)
    assert [(c.number, c.stem, c.title, c.part) for c in chapters] == [
        (1, "00_a", "A chapter", "One"), (2, "01_b", "A chapter", "Two")]
    n = course.counts(chapters[0])
    # 200 words, "with", "inline", "and", one word each for the inline math and code, the heading's 2, and
    # "Exercises" with the exercises' 5 (the solution's 500 and the display equation are not prose)
    assert n == {"words": 200 + 3 + 2 + 2 + 1 + 5, "equations": 1, "code_cells": 2, "live_widgets": 1, "exercises": 2}
    t = course.time_estimate(chapters[0])
    assert t["reading"] == pytest.approx(213 / 100 + 1)
    assert t["running"] == pytest.approx(2 * 1 + 1 * 5)
    assert t["exercises"] == pytest.approx(2 * 15)
    assert t["total"] == pytest.approx(t["reading"] + t["running"] + t["exercises"])
    half = course.time_estimate(chapters[0], dict(course.RATES, words_per_minute=200.0))
    assert half["reading"] == pytest.approx(213 / 200 + 1)


def test_chapters_refuses_a_folder_without_a_toc(tmp_path):
    with pytest.raises(ScaraValueError, match="root must hold _toc.yml"):
        course.chapters(tmp_path)
    (tmp_path / "_toc.yml").write_text("root: intro\nparts:\n  - caption: A\n    numbered: true\n"
                                       "    chapters:\n      - file: missing\n", encoding="utf-8")
    with pytest.raises(ScaraValueError, match="'missing'"):
        course.chapters(tmp_path)
