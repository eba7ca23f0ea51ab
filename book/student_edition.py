"""Build the student edition of the book: the same pages, without the exercises' solutions.

The full edition (``make book``) executes every notebook and leaves the executed copies in
``_build/jupyter_execute``. This script builds the student edition from those copies, without executing
anything again:

1. it writes a source tree, ``_build/student/src``: the table of contents, the book's configuration
   with execution off, the title and a banner saying "Student edition", the files of ``book/``, and
   every page of the table of contents with each folded solution removed (a page that the full build
   executed, a notebook or a MyST-markdown page with code cells, is taken from its executed copy, so
   its outputs and its widget state, which the static sliders need, come along);
2. it builds that tree with Sphinx into ``_build/student/html``, a site that works offline like the
   full edition (the same vendored browser assets of ``book/_vendor``), and makes each notebook's
   ``.ipynb`` download the repository's notebook without its solutions (no outputs, as in the full
   edition; Sphinx would offer the executed copy).

Links to a MyST-markdown page taken from its executed copy (``book/intro``, ``book/how_to_use``) are
pointed at the ``.ipynb`` it became.

A solution is a ``{dropdown}`` fence whose title starts with "Solution" (``:::{dropdown} Solution``,
with any number of colons or backticks, indented or not, as MyST writes it) or an HTML
``<details>`` block whose ``<summary>`` starts with "Solution". Hints (``{dropdown} Hint``) stay.
A fence ends at the first later line of only the same fence character, at least as many of them as
opened it: the rule of MyST's colon fences, so an outer fence of four colons holds inner fences of
three.

Usage, from the repository root (``make student`` runs it)::

    python book/student_edition.py            # build into _build/student/html
    python book/student_edition.py --src-only # only write the source tree
"""

from __future__ import annotations

import argparse
import json
import re
import shutil
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
BUILD = ROOT / "_build"
EXECUTED = BUILD / "jupyter_execute"
OUT = BUILD / "student"
TITLE_SUFFIX = " (student edition)"
BANNER = "Student edition: the exercises keep their hints; their solutions are left out."

_FENCE_OPEN = re.compile(r"^(?P<indent>[ \t]*)(?P<fence>:{3,}|`{3,}|~{3,})\{dropdown\}[ \t]*(?P<title>.*?)[ \t]*$")
_DETAILS_OPEN = re.compile(r"^[ \t]*<details\b[^>]*>", re.I)
_DETAILS_CLOSE = re.compile(r"</details\s*>", re.I)
_SUMMARY = re.compile(r"<summary\b[^>]*>\s*(?P<title>.*?)\s*</summary>", re.I | re.S)


def is_solution(title: str) -> bool:
    """Whether a folded block with this title is a solution ("Solution", "Solution to 2", ...)."""
    return re.match(r"(?i)solution\b", title.strip()) is not None


def _fence_end(lines: list[str], start: int, fence: str) -> int:
    """Index of the line that closes the fence opened at ``start`` (MyST's rule), else ValueError."""
    closing = re.compile(rf"^[ \t]*{re.escape(fence[0])}{{{len(fence)},}}[ \t]*$")
    for i in range(start + 1, len(lines)):
        if closing.match(lines[i]):
            return i
    raise ValueError(f"the {fence}{{dropdown}} fence opened on line {start + 1} is never closed")


def _details_end(lines: list[str], start: int) -> int:
    """Index of the line holding the ``</details>`` that closes the block opened at ``start``."""
    depth = 0
    for i in range(start, len(lines)):
        depth += len(_DETAILS_OPEN.findall(lines[i])) if i > start else 1
        depth -= len(_DETAILS_CLOSE.findall(lines[i]))
        if depth <= 0:
            return i
    raise ValueError(f"the <details> block opened on line {start + 1} is never closed")


def _blocks(lines: list[str]):
    """``(start, end, title)`` of every top-level folded block (fence or ``<details>``), in order."""
    i = 0
    while i < len(lines):
        fence = _FENCE_OPEN.match(lines[i])
        if fence:
            end = _fence_end(lines, i, fence.group("fence"))
            yield i, end, fence.group("title")
            i = end + 1
            continue
        if _DETAILS_OPEN.match(lines[i]):
            end = _details_end(lines, i)
            summary = _SUMMARY.search("\n".join(lines[i:end + 1]))
            yield i, end, summary.group("title") if summary else ""
            i = end + 1
            continue
        i += 1


def folded_blocks(markdown: str) -> list[tuple[str, str]]:
    """Every folded block of a markdown text, nested ones included, as ``(title, body)``.

    The body is the text between the opening and the closing line.
    """
    lines = markdown.split("\n")
    out = []
    for start, end, title in _blocks(lines):
        body = "\n".join(lines[start + 1:end])
        out.append((title, body))
        out.extend(folded_blocks(body))
    return out


def strip_solutions(markdown: str) -> str:
    """The markdown text without its solution blocks (hints and every other block kept).

    A removed block takes with it one blank line before it, so a list item keeps its spacing. Blocks
    nested in a kept block are stripped too.
    """
    lines = markdown.split("\n")
    out: list[str] = []
    last = 0
    for start, end, title in _blocks(lines):
        out.extend(lines[last:start])
        if is_solution(title):
            if out and not out[-1].strip():
                out.pop()
        else:
            inner = strip_solutions("\n".join(lines[start + 1:end]))
            out.append(lines[start])
            out.extend(inner.split("\n") if lines[start + 1:end] else [])
            out.append(lines[end])
        last = end + 1
    out.extend(lines[last:])
    return "\n".join(out)


def _cell_source(cell) -> str:
    source = cell.get("source", "")
    return "".join(source) if isinstance(source, list) else source


def relink(markdown: str, renamed: set[str]) -> str:
    """Links to the ``.md`` pages named in ``renamed`` (file names without suffix) pointed at their ``.ipynb``.

    A MyST-markdown page with code cells is taken from its executed copy, a notebook: the links of
    other pages to it must name the notebook.
    """
    if not renamed:
        return markdown
    names = "|".join(re.escape(n) for n in sorted(renamed))
    return re.sub(rf"(\]\((?:[^)\s]*/)?(?:{names}))\.md(?=[#)])", r"\1.ipynb", markdown)


def strip_notebook(nb: dict, renamed: set[str] = frozenset()) -> dict:
    """A notebook (nbformat dict) with the solutions removed from its markdown cells.

    A markdown cell left empty is dropped; code cells, outputs and metadata (the widget state) are kept.
    Links to the pages of ``renamed`` are pointed at their notebooks (:func:`relink`).
    """
    cells = []
    for cell in nb["cells"]:
        if cell["cell_type"] == "markdown":
            text = relink(strip_solutions(_cell_source(cell)), renamed)
            if not text.strip():
                continue
            cell = dict(cell, source=text.splitlines(keepends=True))
        cells.append(cell)
    return dict(nb, cells=cells)


def toc_files(root: Path = ROOT) -> list[str]:
    """The files the table of contents lists (``root`` and every ``file:`` entry), without suffix."""
    text = (root / "_toc.yml").read_text(encoding="utf-8")
    return re.findall(r"^\s*(?:root|-\s*file):\s*(\S+)\s*$", text, re.M)


def _page_source(root: Path, file: str) -> Path:
    """The page as the full edition rendered it: its executed copy if the build executed it."""
    executed = EXECUTED / (file + ".ipynb")
    source = next((root / (file + s) for s in (".ipynb", ".md") if (root / (file + s)).is_file()), None)
    if source is None:
        raise FileNotFoundError(f"{file}: no .ipynb or .md source")
    if executed.is_file():
        return executed
    if source.suffix == ".ipynb" or "```{code-cell}" in source.read_text(encoding="utf-8"):
        raise FileNotFoundError(f"{executed} is missing: build the full edition first (make book)")
    return source


def _config(root: Path) -> str:
    """The book's _config.yml for the student edition: no execution, the title and the banner."""
    import yaml

    config = yaml.safe_load((root / "_config.yml").read_text(encoding="utf-8"))
    config["title"] = config.get("title", "") + TITLE_SUFFIX
    config.setdefault("execute", {})["execute_notebooks"] = "off"
    config.setdefault("html", {})["announcement"] = BANNER
    sphinx = config.setdefault("sphinx", {}).setdefault("config", {})
    sphinx["html_extra_path"] = [str((root / p).resolve()) for p in sphinx.get("html_extra_path", [])]
    return "# generated by book/student_edition.py from _config.yml: do not edit\n" + yaml.safe_dump(
        config, sort_keys=False, allow_unicode=True)


def write_sources(root: Path = ROOT, src: Path = OUT / "src") -> list[Path]:
    """Write the student edition's source tree; return the pages written.

    Raises FileNotFoundError when the full edition has not been built (an executed copy is missing).
    """
    if src.exists():
        shutil.rmtree(src)
    (src / "book").mkdir(parents=True)
    for item in (root / "book").iterdir():
        if item.is_file() and item.suffix not in (".py", ".md", ".ipynb"):
            shutil.copy2(item, src / "book" / item.name)
    shutil.copy2(root / "_toc.yml", src / "_toc.yml")
    (src / "_config.yml").write_text(_config(root), encoding="utf-8")
    pages = []
    sources = {file: _page_source(root, file) for file in toc_files(root)}
    renamed = {Path(f).name for f, page in sources.items() if page.suffix == ".ipynb"
               and (root / (f + ".md")).is_file()}
    for file, page in sources.items():
        target = src / (file + page.suffix)
        target.parent.mkdir(parents=True, exist_ok=True)
        if page.suffix == ".ipynb":
            nb = strip_notebook(json.loads(page.read_text(encoding="utf-8")), renamed)
            target.write_text(json.dumps(nb, indent=1, ensure_ascii=False) + "\n", encoding="utf-8")
        else:
            target.write_text(relink(strip_solutions(page.read_text(encoding="utf-8")), renamed), encoding="utf-8")
        pages.append(target)
    return pages


def _downloads(root: Path, html: Path) -> None:
    """Make each notebook's ``.ipynb`` download the repository's notebook (no outputs), as in the full edition.

    Sphinx copies the page's source to ``_sources``; here that source is the executed copy. The full
    edition offers the notebook as it is in the repository, so the student edition offers the same,
    without its solutions.
    """
    for file in toc_files(root):
        source, target = root / (file + ".ipynb"), html / "_sources" / (file + ".ipynb")
        if source.is_file() and target.is_file():
            nb = strip_notebook(json.loads(source.read_text(encoding="utf-8")))
            target.write_text(json.dumps(nb, indent=1, ensure_ascii=False) + "\n", encoding="utf-8")


def build(src: Path = OUT / "src", html: Path = OUT / "html", root: Path = ROOT) -> None:
    """Build the source tree with Sphinx (through Jupyter Book's configuration) into ``html``."""
    from jupyter_book.sphinx import build_sphinx

    if html.exists():
        shutil.rmtree(html)
    result = build_sphinx(src, html, noconfig=True, path_config=str(src / "_config.yml"),
                          confoverrides={"external_toc_path": str(src / "_toc.yml"), "latex_individualpages": False},
                          doctreedir=html.parent / ".doctrees", freshenv=True, quiet=True)
    if result:
        raise SystemExit(f"the student edition did not build: {result}")
    _downloads(root, html)


def main(argv=None) -> int:
    """Command-line entry: write the sources and build, printing how long each step took."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--src-only", action="store_true", help="only write the source tree")
    args = parser.parse_args(argv)
    t0 = time.perf_counter()
    try:
        pages = write_sources()
    except FileNotFoundError as exc:
        print(f"student_edition.py: {exc}", file=sys.stderr)
        return 1
    print(f"student_edition.py: {len(pages)} pages without solutions in {OUT / 'src'} "
          f"({time.perf_counter() - t0:.1f} s)")
    if not args.src_only:
        t1 = time.perf_counter()
        build()
        print(f"student_edition.py: built {OUT / 'html'} in {time.perf_counter() - t1:.0f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
