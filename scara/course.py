"""The course read from its own sources: its chapters, what each needs, and how long each takes.

The book's front matter ("How to use this course") shows a map of the chapters and a time estimate per
chapter. Both are computed here from the sources, so they follow the chapters as they change:

* the chapters, numbered as the book numbers them, come from ``_toc.yml`` (the parts marked
  ``numbered: true`` count on from one another);
* what a chapter needs comes from its *What you need* box (a ``{admonition} What you need`` fence in a
  markdown cell): each link to another chapter in it is a need, except in a sentence that says what
  this chapter builds for others (one that contains the words "built here"), where each link names a
  chapter that needs this one;
* the time estimate counts the chapter's prose, display equations, code cells, live widgets and
  exercises and applies the rates of :data:`RATES` (see :func:`time_estimate`).

Only the standard library is used: the table of contents is read line by line (it is a plain list of
``- file:`` entries under ``- caption:`` parts), the notebooks as JSON.
"""

import json
import re
from dataclasses import dataclass
from pathlib import Path

from .errors import ScaraValueError

__all__ = ["Chapter", "RATES", "chapters", "needs_box", "links", "dependencies", "counts", "time_estimate"]

RATES = {
    "words_per_minute": 100.0,
    "minutes_per_equation": 1.0,
    "minutes_per_code_cell": 1.0,
    "minutes_per_live_widget": 5.0,
    "minutes_per_exercise": 15.0,
}
"""The rule of the time estimate: prose read at 100 words a minute (a technical text, read with care),
one more minute per display equation, one minute to run and read each code cell, five to try each live
widget (a cell tagged ``skip-execution``) and fifteen per exercise, its hint and solution included."""

_BOX = re.compile(r"^(?P<fence>:{3,})\{admonition\}\s*What you need\s*\n(?P<body>.*?)^(?P=fence)\s*$", re.S | re.M)
_LINK = re.compile(r"\]\((?:\.\./notebooks/|\./)?(?P<target>\d\d_[A-Za-z0-9_]+)\.ipynb(?:#[^)]*)?\)")
_SENTENCE_END = re.compile(r"(?<=[.;])\s+(?=[A-Z\[])")
_BUILT_HERE = re.compile(r"\bbuilt here\b", re.I)


@dataclass(frozen=True)
class Chapter:
    """One numbered chapter of the book.

    Parameters
    ----------
    number : int
        The book's chapter number (1 for the first numbered chapter).
    file : str
        Its entry in ``_toc.yml``, without suffix (e.g. ``"notebooks/00_model"``).
    path : pathlib.Path
        The source file (``.ipynb`` or ``.md``).
    title : str
        The first level-one heading of the source.
    part : str
        The caption of its part in ``_toc.yml`` (e.g. ``"Kinematics"``).
    """

    number: int
    file: str
    path: Path
    title: str
    part: str = ""

    @property
    def stem(self):
        """The file name without folder and suffix (``"00_model"``), as chapters link to each other.

        Returns
        -------
        str
        """
        return Path(self.file).name

    @property
    def is_notebook(self):
        """Whether the chapter is a Jupyter notebook (``.ipynb``).

        Returns
        -------
        bool
        """
        return self.path.suffix == ".ipynb"


def _markdown_cells(path):
    """The markdown sources of a chapter: a notebook's markdown cells, or a page's whole text."""
    text = Path(path).read_text(encoding="utf-8")
    if Path(path).suffix != ".ipynb":
        return [text]
    cells = json.loads(text)["cells"]
    return ["".join(c["source"]) for c in cells if c["cell_type"] == "markdown"]


def _title(path):
    for source in _markdown_cells(path):
        match = re.search(r"^# (.+)$", source, re.M)
        if match:
            return match.group(1).strip()
    return Path(path).stem


def _source_of(root, file):
    for suffix in (".ipynb", ".md"):
        if (root / (file + suffix)).is_file():
            return root / (file + suffix)
    raise ScaraValueError(f"file {file!r} of _toc.yml has no .ipynb or .md source under {str(root)!r}")


def chapters(root):
    """The numbered chapters of the book, in order.

    Parameters
    ----------
    root : str or pathlib.Path
        The repository root, holding ``_toc.yml``.

    Returns
    -------
    list of Chapter
        Numbered from 1 across the parts marked ``numbered: true``.

    Raises
    ------
    ScaraValueError
        If ``root`` holds no ``_toc.yml`` or an entry of it has no source file.
    """
    root = Path(root)
    toc = root / "_toc.yml"
    if not toc.is_file():
        raise ScaraValueError(f"root must hold _toc.yml, got {str(root)!r}")
    parts, numbered = [], False
    for line in toc.read_text(encoding="utf-8").splitlines():
        line = line.split("#", 1)[0].rstrip()
        if match := re.match(r"^\s*- caption:\s*(.*)$", line):
            parts.append((match.group(1).strip(), []))
            numbered = False
        elif re.match(r"^\s*numbered:\s*true\s*$", line):
            numbered = True
        elif parts and numbered and (match := re.match(r"^\s*- file:\s*(\S+)\s*$", line)):
            parts[-1][1].append(match.group(1))
    files = [(f, caption) for caption, part in parts for f in part]
    out = []
    for number, (file, caption) in enumerate(files, start=1):
        path = _source_of(root, file)
        out.append(Chapter(number, file, path, _title(path), caption))
    return out


def needs_box(chapter):
    """The text of a chapter's *What you need* box.

    Parameters
    ----------
    chapter : Chapter
        A chapter of :func:`chapters`.

    Returns
    -------
    str or None
        The box's body, or None when the chapter has no such box.
    """
    for source in _markdown_cells(chapter.path):
        match = _BOX.search(source)
        if match:
            return match.group("body")
    return None


def links(box):
    """The chapters a *What you need* box links to, split by what the links mean.

    Parameters
    ----------
    box : str
        The box's text (:func:`needs_box`).

    Returns
    -------
    needed : list of str
        File stems (``"00_model"``) of the chapters this one needs, in the order of the text.
    needed_by : list of str
        File stems of the chapters the box says build on this one (links in a sentence with "built here").
    """
    needed, needed_by = [], []
    for sentence in _SENTENCE_END.split(box):
        targets = [m.group("target") for m in _LINK.finditer(sentence)]
        into = needed_by if _BUILT_HERE.search(sentence) else needed
        into.extend(t for t in targets if t not in into)
    return needed, needed_by


def dependencies(book_chapters):
    """The edges of the course map: ``(a, b)`` when chapter ``b`` needs chapter ``a``.

    Parameters
    ----------
    book_chapters : list of Chapter
        The chapters (:func:`chapters`).

    Returns
    -------
    list of (int, int)
        Chapter numbers, sorted; links to files that are not chapters of the book are left out.
    """
    number = {c.stem: c.number for c in book_chapters}
    edges = set()
    for chapter in book_chapters:
        box = needs_box(chapter)
        if box is None:
            continue
        needed, needed_by = links(box)
        edges |= {(number[s], chapter.number) for s in needed if s in number and s != chapter.stem}
        edges |= {(chapter.number, number[s]) for s in needed_by if s in number and s != chapter.stem}
    return sorted(edges)


def _prose(source):
    """A markdown source without what is not read as prose: folded blocks, math, code, fences, links."""
    source = re.sub(r"^(\s*)(:{3,})\{dropdown\}.*?^\s*\2\s*$", "", source, flags=re.S | re.M)
    source = re.sub(r"\$\$.*?\$\$", " ", source, flags=re.S)
    source = re.sub(r"```.*?```", " ", source, flags=re.S)
    source = re.sub(r"\$[^$]+\$", " x ", source)
    source = re.sub(r"`[^`]*`", " x ", source)
    source = re.sub(r"\]\([^)]*\)", "]", source)
    source = re.sub(r"^\s*:{3,}.*$", " ", source, flags=re.M)
    return source


def _exercises(source):
    """The number of exercises in a markdown source: the numbered items of its Exercises section."""
    match = re.search(r"^##\s+Exercises\s*$(.*?)(?=^##?\s|\Z)", source, re.S | re.M)
    if not match:
        return 0
    return len(re.findall(r"^\d+\.\s", match.group(1), re.M))


def counts(chapter):
    """What the time estimate counts in a chapter.

    Parameters
    ----------
    chapter : Chapter
        A chapter of :func:`chapters`.

    Returns
    -------
    dict
        ``words`` (prose without display math, code blocks and folded hints and solutions; an inline
        formula or code span counts as one word), ``equations`` (display
        math blocks), ``code_cells``, ``live_widgets`` (code cells tagged ``skip-execution``) and
        ``exercises``.
    """
    markdown = _markdown_cells(chapter.path)
    code = []
    if chapter.is_notebook:
        cells = json.loads(chapter.path.read_text(encoding="utf-8"))["cells"]
        code = [c for c in cells if c["cell_type"] == "code"]
    else:
        code = re.findall(r"^```\{code-cell\}", markdown[0], re.M)
    words = sum(len(re.findall(r"[A-Za-z][A-Za-z'’-]*", _prose(s))) for s in markdown)
    return {
        "words": words,
        "equations": sum(len(re.findall(r"\$\$.*?\$\$", s, re.S)) for s in markdown),
        "code_cells": len(code),
        "live_widgets": sum("skip-execution" in c.get("metadata", {}).get("tags", []) for c in code
                            if isinstance(c, dict)),
        "exercises": sum(_exercises(s) for s in markdown),
    }


def time_estimate(chapter, rates=None):
    """Minutes a student needs for a chapter: reading, running, exercises.

    Parameters
    ----------
    chapter : Chapter
        A chapter of :func:`chapters`.
    rates : dict or None
        The rule (:data:`RATES`, the default); keys as there.

    Returns
    -------
    dict
        ``reading`` (words over the reading speed, plus the equations), ``running`` (code cells and live
        widgets) and ``exercises``, in minutes (floats), and ``total``, their sum.
    """
    r = dict(RATES if rates is None else rates)
    n = counts(chapter)
    out = {
        "reading": n["words"] / r["words_per_minute"] + n["equations"] * r["minutes_per_equation"],
        "running": n["code_cells"] * r["minutes_per_code_cell"] + n["live_widgets"] * r["minutes_per_live_widget"],
        "exercises": n["exercises"] * r["minutes_per_exercise"],
    }
    out["total"] = sum(out.values())
    return out
