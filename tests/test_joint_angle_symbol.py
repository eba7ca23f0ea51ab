"""One symbol for the joint angles: theta (``θ``, ``\\theta``), as the report and the package write it.

The variant vartheta (``ϑ``, ``\\vartheta``) must not appear anywhere the reader sees: in a notebook
(markdown, code, captions in metadata, saved outputs), in a page of the book, or in the package's
sources, which hold the figures' labels (``scara/viz``), the tables' symbol names and the docstrings
of the API reference.
"""

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
VARIANT = re.compile(r"\\vartheta|ϑ|\\u03[dD]1")  # no IGNORECASE: ϑ folds to θ
SOURCES = sorted(
    [*(ROOT / "notebooks").glob("[0-9][0-9]_*.ipynb"), *(ROOT / "book").glob("**/*.md"),
     *(ROOT / "scara").glob("**/*.py")]
)


def _hits(path):
    text = path.read_text(encoding="utf-8")
    return [(n, line.strip()[:80]) for n, line in enumerate(text.splitlines(), 1) if VARIANT.search(line)]


def test_the_scan_covers_notebooks_pages_and_viz_labels():
    names = {p.relative_to(ROOT).as_posix() for p in SOURCES}
    assert {"notebooks/00_model.ipynb", "book/intro.md", "scara/viz/schematic.py", "scara/viz/tables.py"} <= names


def test_the_pattern_finds_every_spelling_of_vartheta():
    for text in (r"$\vartheta_1$", "ϑ₁", r'"$\\vartheta_2$"', r'"\u03d1"'):
        assert VARIANT.search(text), text
    assert not VARIANT.search(r"$\theta_1$, θ₂, \\theta_4")


@pytest.mark.parametrize("path", SOURCES, ids=lambda p: p.relative_to(ROOT).as_posix())
def test_joint_angles_are_written_theta(path):
    hits = _hits(path)
    assert not hits, f"vartheta where the book writes theta (line, text): {hits}"
