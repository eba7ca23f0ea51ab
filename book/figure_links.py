"""Figure references that read as references both on the book's pages and in JupyterLab.

A figure of a notebook is the output of a code cell, numbered and captioned by myst-nb from the cell's
``mystnb: figure:`` metadata. Sphinx numbers it ("Fig. 6.2"), but JupyterLab's MyST renderer
(``jupyterlab-myst``) reads only the markdown cells: a ``{numref}`` role to such a figure finds no target
there and shows the bare label with a "Cross Reference Not Found" mark. So the notebooks write a figure
reference as a plain markdown link with the number as its text, which both renderers understand::

    [Fig. 6.2](#fig-robust-gains)

* In JupyterLab it is a link that reads "Fig. 6.2".
* In the book this module's Sphinx extension (``sphinx.local_extensions`` in ``_config.yml``) turns every
  such link into the node a ``{numref}`` role makes, so Sphinx numbers it as before; it warns when the
  written number is not the one Sphinx assigns.

The written numbers follow the table of contents (the chapter's number) and the order of the figures in
the notebook. After chapters are inserted, moved or renumbered, or figures added, rewrite them with::

    python book/figure_links.py            # rewrites notebooks/*.ipynb in place (also {numref} roles)
    python book/figure_links.py --check    # exits non-zero, listing every link whose number is stale

``tests/test_figure_links.py`` runs the check. Only the standard library and PyYAML are used.
"""

from __future__ import annotations

import json
import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
NOTEBOOKS = ROOT / "notebooks"
TOC = ROOT / "_toc.yml"
FIG_TEXT = "Fig. {}"
"""Sphinx's default ``numfig_format`` for figures, which the book keeps."""

NUMREF = re.compile(r"\{numref\}`(?P<label>[\w-]+)`")
"""A ``{numref}`` role with an implicit title (the only kind the notebooks used)."""
LINK = re.compile(r"\[Fig\. (?P<number>\d+(?:\.\d+)*)\]\(#(?P<label>[\w-]+)\)")
"""A figure link as this module writes it."""
_LINK_TEXT = re.compile(r"^Fig\. (\d+(?:\.\d+)*)$")
_FIGURE_DIRECTIVE = re.compile(r"^[ \t]*(?:`{3,}|:{3,})\{figure\}[^\n]*\n((?:[ \t]*:[\w-]+:[^\n]*\n)*)", re.M)
"""A ``{figure}`` directive of a markdown cell, with its option lines (group 1)."""
_NAME_OPTION = re.compile(r":name:[ \t]*(\S+)")


def chapter_numbers(toc: Path = TOC) -> dict[str, int]:
    """The number of every numbered chapter of the book.

    Parameters
    ----------
    toc : pathlib.Path
        The Jupyter Book table of contents (``_toc.yml``): its parts with ``numbered: true`` count on from
        one another (``html.use_multitoc_numbering``).

    Returns
    -------
    dict of str to int
        Chapter file (as in the toc, without suffix, e.g. ``notebooks/06_robust_control``) to its number.
    """
    import yaml

    data = yaml.safe_load(toc.read_text(encoding="utf-8"))
    numbers: dict[str, int] = {}
    for part in data.get("parts", []):
        if not part.get("numbered"):
            continue
        for chapter in part.get("chapters", []):
            numbers[chapter["file"]] = len(numbers) + 1
    return numbers


def figure_labels(nb: dict) -> list[str]:
    """The labels of a notebook's numbered figures, in the order Sphinx numbers them.

    Parameters
    ----------
    nb : dict
        The notebook (nbformat 4 JSON).

    Returns
    -------
    list of str
        The ``name`` of every code cell's ``mystnb: figure:`` metadata and of every named ``{figure}``
        directive of a markdown cell, in cell order (a figure without a name still takes a number: its
        place holds ``""``).
    """
    labels = []
    for cell in nb["cells"]:
        if cell["cell_type"] == "code":
            figure = cell.get("metadata", {}).get("mystnb", {}).get("figure")
            if isinstance(figure, dict):
                labels.append(str(figure.get("name", "")))
        elif cell["cell_type"] == "markdown":
            for options in _FIGURE_DIRECTIVE.findall("".join(cell["source"])):
                name = _NAME_OPTION.search(options)
                labels.append(name[1] if name else "")
    return labels


def figure_numbers(nb: dict, chapter: int) -> dict[str, str]:
    """The number Sphinx gives each named figure of a notebook, e.g. ``"6.2"``.

    Parameters
    ----------
    nb : dict
        The notebook (nbformat 4 JSON).
    chapter : int
        Its chapter number.

    Returns
    -------
    dict of str to str
        Figure label to its number.
    """
    return {label: f"{chapter}.{k}" for k, label in enumerate(figure_labels(nb), start=1) if label}


def _rewrite(text: str, numbers: dict[str, str], problems: list[str], where: str) -> str:
    def link(m):
        label = m["label"]
        if label not in numbers:
            problems.append(f"{where}: {m[0]} names no figure of this notebook")
            return m[0]
        return f"[{FIG_TEXT.format(numbers[label])}](#{label})"

    return LINK.sub(link, NUMREF.sub(link, text))


def convert(path: Path, chapter: int) -> tuple[bool, list[str], dict]:
    """Rewrite the figure references of one notebook: ``{numref}`` roles to figure links, and the number of
    every figure link to the figure's number now.

    Parameters
    ----------
    path : pathlib.Path
        The notebook file (read, not written).
    chapter : int
        Its chapter number.

    Returns
    -------
    changed : bool
        Whether the notebook needs a change.
    problems : list of str
        References to labels that are no figure of the notebook (left as they are).
    nb : dict
        The notebook with its references rewritten.
    """
    nb = json.loads(path.read_text(encoding="utf-8"))
    numbers = figure_numbers(nb, chapter)
    problems: list[str] = []
    changed = False
    for cell in nb["cells"]:
        if cell["cell_type"] != "markdown":
            continue
        old = "".join(cell["source"])
        new = _rewrite(old, numbers, problems, f"{path.name}, cell {cell.get('id')}")
        if new != old:
            changed = True
            cell["source"] = new.splitlines(keepends=True)
    return changed, problems, nb


def main(argv: list[str]) -> int:
    """Rewrite (or with ``--check`` only list) the notebooks whose figure references are stale; 0 if none."""
    check = "--check" in argv
    chapters = chapter_numbers()
    stale, problems = [], []
    for path in sorted(NOTEBOOKS.glob("*.ipynb")):
        chapter = chapters.get(f"notebooks/{path.stem}")
        if chapter is None:
            continue  # not (yet) in the toc: no number to write
        changed, found, nb = convert(path, chapter)
        problems += found
        if changed:
            stale.append(path.name)
            if not check:
                path.write_text(json.dumps(nb, indent=1, ensure_ascii=False) + "\n", encoding="utf-8")
    for problem in problems:
        print(problem, file=sys.stderr)
    if check and stale:
        print("figure references to renumber (run `python book/figure_links.py`): " + ", ".join(stale),
              file=sys.stderr)
        return 1
    if not check:
        print("rewrote: " + (", ".join(stale) or "nothing"))
    return 1 if problems else 0


# -- the Sphinx extension -------------------------------------------------------------------------------------


def setup(app):
    """Register the transform that makes figure links numbered references (Sphinx extension entry point)."""
    from docutils import nodes
    from sphinx import addnodes
    from sphinx.transforms import SphinxTransform
    from sphinx.transforms.post_transforms import SphinxPostTransform
    from sphinx.util import logging

    logger = logging.getLogger(__name__)

    class FigureLinks(SphinxTransform):
        """``[Fig. 6.2](#fig-x)`` -> the pending numref ``{numref}`fig-x``` would make (before myst-parser
        resolves local anchors, priority 879)."""

        default_priority = 870

        def apply(self, **kwargs) -> None:
            for ref in list(self.document.findall(nodes.reference)):
                uri = ref.get("refuri", "")
                match = _LINK_TEXT.match(ref.astext())
                if not (ref.get("id_link") and uri.startswith("#") and match):
                    continue
                label = uri[1:]
                pending = addnodes.pending_xref(
                    label, refdoc=self.env.docname, refdomain="std", reftype="numref", reftarget=label.lower(),
                    refexplicit=False, refwarn=True, scara_written=match[1],
                )
                pending += nodes.inline(label, label, classes=["xref", "std", "std-numref"])
                pending.source, pending.line = ref.source, ref.line
                ref.replace_self(pending)

    class CheckFigureNumbers(SphinxPostTransform):
        """Warn when a figure link's written number is not the one Sphinx assigned (before the references
        are resolved, priority 10)."""

        default_priority = 5

        def run(self, **kwargs) -> None:
            std = self.env.get_domain("std")
            for node in self.document.findall(addnodes.pending_xref):
                written = node.get("scara_written")
                if written is None:
                    continue
                docname, labelid, _ = std.labels.get(node["reftarget"], ("", "", ""))
                number = self.env.toc_fignumbers.get(docname, {}).get("figure", {}).get(labelid)
                actual = ".".join(map(str, number)) if number else None
                if actual != written:
                    logger.warning(
                        "figure link 'Fig. %s' to %s: Sphinx numbers it %s; run `python book/figure_links.py`",
                        written, node["reftarget"], actual, location=node,
                    )

    app.add_transform(FigureLinks)
    app.add_post_transform(CheckFigureNumbers)
    return {"parallel_read_safe": True, "parallel_write_safe": True}


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
