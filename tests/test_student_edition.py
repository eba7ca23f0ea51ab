"""The student edition: the same book without the exercises' solutions, hints kept.

``book/student_edition.py`` strips every solution block from the pages the full build rendered and builds
the result into ``_build/student/html`` (``make student``; ``make test`` builds both editions first).
The first tests check the stripping on small examples. The others read both built editions and check,
for every solution and every hint of the sources (notebooks and prose pages):

* each solution's text is in the full edition's HTML and in no file of the student edition (pages,
  ``searchindex.js``, ``_sources``, the ``.ipynb`` and ``.md`` downloads: every file of the folder);
* each hint's text is in both editions;
* both editions have the same pages, the student edition says what it is, keeps the widget state
  (the static sliders) of every page and carries the vendored browser assets (it works offline).

A solution's text is looked for as a run of plain words from it (no math, code or punctuation that the
HTML would render differently) that occurs nowhere in the student edition's sources, so finding it in a
student file can only mean that the solution leaked. Those tests are skipped, saying why, when the
editions are not built.
"""

from __future__ import annotations

import html
import importlib.util
import json
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
FULL = ROOT / "_build" / "html"
STUDENT = ROOT / "_build" / "student" / "html"
FULL_STAMP = FULL / ".book-stamp"
STUDENT_STAMP = STUDENT / ".student-stamp"
WIDGET_STATE = re.compile(r'<script type="application/vnd\.jupyter\.widget-state\+json">(.*?)</script>', re.S)

_spec = importlib.util.spec_from_file_location("student_edition", ROOT / "book" / "student_edition.py")
se = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(se)


# --- the stripping, on small examples ----------------------------------------------------------------

EXAMPLE = """1. **One.** Why?

   :::{dropdown} Hint
   Look at the poles.
   :::

   :::{dropdown} Solution
   Because the poles are stable.
   :::

2. **Two.** How much?

   ::::{dropdown} Solution to exercise 2
   Forty-two, since
   :::{note}
   a nested note closes with three colons
   :::
   and the outer fence with four.
   ::::

::::{dropdown} Hint
A hint holding a solution:
:::{dropdown} Solution
the nested answer
:::
::::

<details><summary>Solution</summary>
an HTML answer
</details>
The end."""


def test_solutions_go_and_hints_stay():
    out = se.strip_solutions(EXAMPLE)
    for gone in ("Because the poles", "Forty-two", "a nested note", "and the outer fence", "the nested answer",
                 "an HTML answer", "Solution"):
        assert gone not in out
    for kept in ("Look at the poles.", "A hint holding a solution:", "1. **One.** Why?", "2. **Two.** How much?",
                 "The end."):
        assert kept in out
    # the kept hint's fences still pair up, and no blank line is left doubled where a block went
    assert re.findall(r"(?m)^\s*(:+)\{dropdown\} Hint", out) == [":::", "::::"]
    assert re.findall(r"(?m)^\s*(:+)\s*$", out) == [":::", "::::"]
    assert "\n\n\n" not in out
    assert se.strip_solutions(out) == out


def test_the_blocks_found_include_nested_ones():
    titles = [title for title, _ in se.folded_blocks(EXAMPLE)]
    assert titles == ["Hint", "Solution", "Solution to exercise 2", "Hint", "Solution", "Solution"]
    assert se.is_solution("Solution to exercise 2") and not se.is_solution("Solutions are elsewhere: hint")


def test_an_unclosed_fence_is_an_error():
    with pytest.raises(ValueError, match="line 2 is never closed"):
        se.strip_solutions("text\n:::{dropdown} Solution\nno end\n")
    with pytest.raises(ValueError, match="never closed"):
        se.strip_solutions("<details><summary>Solution</summary>\nno end\n")


def test_a_notebook_keeps_its_code_outputs_and_widget_state():
    nb = {"cells": [
        {"cell_type": "markdown", "id": "a", "metadata": {}, "source": ["Text\n", "\n", ":::{dropdown} Solution\n",
                                                                        "x\n", ":::\n"]},
        {"cell_type": "markdown", "id": "b", "metadata": {}, "source": ":::{dropdown} Solution\nonly\n:::"},
        {"cell_type": "code", "id": "c", "metadata": {}, "source": "1", "outputs": [{"output_type": "stream"}],
         "execution_count": 1},
    ], "metadata": {"widgets": {"state": {"m": 1}}}, "nbformat": 4, "nbformat_minor": 5}
    out = se.strip_notebook(nb)
    assert [c["id"] for c in out["cells"]] == ["a", "c"]
    assert "".join(out["cells"][0]["source"]) == "Text\n"
    assert out["cells"][1] == nb["cells"][2] and out["metadata"] == nb["metadata"]


def test_links_follow_a_page_that_became_a_notebook():
    text = "[use](how_to_use.md), [intro](../book/intro.md#the-course), [errata](errata.md), [x](not_intro.md)"
    assert se.relink(text, {"how_to_use", "intro"}) == (
        "[use](how_to_use.ipynb), [intro](../book/intro.ipynb#the-course), [errata](errata.md), [x](not_intro.md)")
    assert se.relink(text, set()) == text


# --- the two built editions --------------------------------------------------------------------------

def _normal(text: str) -> str:
    return re.sub(r"\s+", " ", text).strip()


def _sources() -> list[str]:
    """The markdown of every page of the book's sources (notebooks' markdown cells, prose pages)."""
    out = []
    for file in se.toc_files(ROOT):
        for suffix in (".ipynb", ".md"):
            path = ROOT / (file + suffix)
            if path.is_file():
                break
        if path.suffix == ".ipynb":
            cells = json.loads(path.read_text(encoding="utf-8"))["cells"]
            out += ["".join(c["source"]) for c in cells if c["cell_type"] == "markdown"]
        else:
            out.append(path.read_text(encoding="utf-8"))
    return out


def _runs(body: str, words: int) -> list[str]:
    """Runs of at least ``words`` plain words of a markdown text, longest first."""
    body = re.sub(r"\$\$.*?\$\$|\$[^$]*\$|`[^`]*`|\{[a-z]+\}", " | ", body, flags=re.S)
    runs = [_normal(r) for r in re.split(r"[^A-Za-z0-9 ,;\n]+", body)]
    return sorted({r.strip(" ,;") for r in runs if len(r.split()) >= words}, key=len, reverse=True)


def _needle(body: str, forbidden: str) -> str:
    """A run of plain words from ``body`` that does not occur in ``forbidden``; for a block of formulas
    only, its longest formula (the HTML keeps the TeX for MathJax to typeset in the browser)."""
    for words in (5, 3):
        for run in _runs(body, words):
            if run not in forbidden:
                return run
    for formula in sorted(re.findall(r"\$([^$]{12,})\$", body), key=len, reverse=True):
        if _normal(formula) not in forbidden:
            return _normal(formula)
    raise AssertionError(f"no distinctive plain text to look for in the block: {body[:200]!r}")


@pytest.fixture(scope="module")
def blocks():
    """``{"solution": [...], "hint": [...]}``: the body of every folded block of the sources."""
    out = {"solution": [], "hint": []}
    for source in _sources():
        for title, body in se.folded_blocks(source):
            if se.is_solution(title):
                out["solution"].append(body)
            elif title.strip().lower().startswith("hint"):
                out["hint"].append(body)
    assert out["solution"] and out["hint"], "the sources hold no solution or hint: the collection is broken"
    return out


def _text_of(path: Path) -> str:
    raw = path.read_text(encoding="utf-8", errors="replace")
    if path.suffix == ".ipynb":
        try:
            cells = json.loads(raw)["cells"]
            raw = "\n".join("".join(c["source"]) for c in cells) + "\n" + raw
        except (ValueError, KeyError, TypeError):
            pass
    return _normal(html.unescape(re.sub(r"<[^>]+>", " ", raw)))


@pytest.fixture(scope="module")
def editions():
    if not FULL_STAMP.is_file():
        pytest.skip("the full edition is not built (make book)")
    if not STUDENT_STAMP.is_file():
        pytest.skip("the student edition is not built (make student)")
    if STUDENT_STAMP.stat().st_mtime < FULL_STAMP.stat().st_mtime:
        pytest.fail("the student edition is older than the full edition: run `make student`", pytrace=False)
    full = {p.relative_to(FULL).as_posix(): _text_of(p) for p in FULL.rglob("*.html")}
    student = {p.relative_to(STUDENT).as_posix(): _text_of(p) for p in STUDENT.rglob("*") if p.is_file()
               and p.suffix not in (".png", ".jpg", ".svg", ".woff", ".woff2", ".ttf", ".eot", ".gif", ".mp4")}
    return full, student


def test_every_solution_is_in_the_full_edition_and_nowhere_in_the_student_one(blocks, editions):
    full, student = editions
    stripped = _normal(" ".join(se.strip_solutions(s) for s in _sources()))
    full_text, missing, leaked = " ".join(full.values()), [], []
    for body in blocks["solution"]:
        needle = _needle(body, stripped)
        if needle not in full_text:
            missing.append(needle)
        leaked += [f"{name}: {needle!r}" for name, text in student.items() if needle in text]
    assert not missing, f"solutions not found in the full edition's HTML: {missing}"
    assert not leaked, "solutions in the student edition:\n" + "\n".join(leaked)
    assert len(blocks["solution"]) >= 20


def test_every_hint_is_in_both_editions(blocks, editions):
    full, student = editions
    full_text, student_text = " ".join(full.values()), " ".join(student.values())
    missing = []
    for body in blocks["hint"]:
        needle = _needle(body, "")
        missing += [f"{edition}: {needle!r}" for edition, text in (("full", full_text), ("student", student_text))
                    if needle not in text]
    assert not missing, "hints missing:\n" + "\n".join(missing)


def test_the_folded_blocks_as_rendered(blocks):
    if not (FULL_STAMP.is_file() and STUDENT_STAMP.is_file()):
        pytest.skip("the editions are not built (make book, make student)")

    def count(site, title):
        # a sphinx-design dropdown's title, or the summary of a raw <details> block
        pattern = re.compile(rf'(?:sd-summary-text">|<summary[^>]*>)\s*{title}\b')
        return sum(len(pattern.findall(p.read_text(encoding="utf-8"))) for p in site.rglob("*.html"))

    assert count(FULL, "Solution") == len(blocks["solution"]) and count(STUDENT, "Solution") == 0
    assert count(STUDENT, "Hint") == count(FULL, "Hint") == len(blocks["hint"])


def test_both_editions_have_the_same_pages_and_the_student_one_says_so(editions):
    full, student = editions
    student_pages = sorted(name for name in student if name.endswith(".html"))
    assert student_pages == sorted(full)
    for page in ("book/intro.html", "notebooks/00_model.html", "book/how_to_use.html"):
        assert se.BANNER in student[page] and se.TITLE_SUFFIX.strip() in student[page], page
        assert se.BANNER not in full[page]


def test_the_student_edition_keeps_the_widget_state_and_works_offline():
    if not (FULL_STAMP.is_file() and STUDENT_STAMP.is_file()):
        pytest.skip("the editions are not built (make book, make student)")
    pages = 0
    for page in sorted(FULL.rglob("*.html")):
        full_state = WIDGET_STATE.findall(page.read_text(encoding="utf-8"))
        student_page = STUDENT / page.relative_to(FULL)
        student_state = WIDGET_STATE.findall(student_page.read_text(encoding="utf-8"))
        assert [json.loads(s) for s in student_state] == [json.loads(s) for s in full_state], page.name
        pages += bool(full_state)
    assert pages >= 5, "the full edition has hardly any widget state: the comparison would prove nothing"
    for asset in ("assets/mathjax/tex-chtml.js", "assets/html-manager/embed.js"):
        assert (STUDENT / asset).is_file(), f"{asset} not in the student edition"
    intro = (STUDENT / "book" / "intro.html").read_text(encoding="utf-8")
    assert not re.search(r'(src|href)="(https?:)?//', intro), "the student edition links another host"


def test_the_notebook_downloads_are_the_repository_notebooks_without_solutions():
    if not (FULL_STAMP.is_file() and STUDENT_STAMP.is_file()):
        pytest.skip("the editions are not built (make book, make student)")
    notebooks = sorted((ROOT / "notebooks").glob("[0-9][0-9]_*.ipynb"))
    assert notebooks
    for nb in notebooks:
        download = STUDENT / "_sources" / "notebooks" / nb.name
        want = se.strip_notebook(json.loads(nb.read_text(encoding="utf-8")))
        assert json.loads(download.read_text(encoding="utf-8")) == want, download
