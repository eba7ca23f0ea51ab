"""The Sphinx extension of ``book/figure_links.py`` on a two-page project built in a temporary folder: a
figure link ``[Fig. 1.1](#fig-a)`` becomes the numbered reference a ``{numref}`` role makes (same HTML), and
a link whose written number is not the figure's still shows Sphinx's number, with a warning naming both.
"""

import base64
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PNG = base64.b64decode(
    "iVBORw0KGgoAAAANSUhEUgAAAAEAAAABCAYAAAAfFcSJAAAADUlEQVR42mNk+M9QDwADhgGAWjR9awAAAABJRU5ErkJggg=="
)
CHAPTER = """# A chapter

```{{figure}} dot.png
:name: fig-a

The first figure.
```

```{{figure}} dot.png
:name: fig-b

The second figure.
```

{refs}
"""
REF = re.compile(r'<a class="reference internal" href="#(fig-[ab])"><span class="[^"]*">[^<]*</span></a>')


def _build(tmp_path: Path, refs: str) -> tuple[str, str]:
    sphinx = pytest.importorskip("sphinx.application")
    src = tmp_path / "src"
    src.mkdir(parents=True)
    (src / "conf.py").write_text(
        f"import sys\nsys.path.insert(0, {str(ROOT / 'book')!r})\n"
        "extensions = ['myst_parser', 'figure_links']\nnumfig = True\n"
    )
    (src / "index.md").write_text("# Book\n\n```{toctree}\n:numbered:\nchapter\n```\n")
    (src / "chapter.md").write_text(CHAPTER.format(refs=refs))
    (src / "dot.png").write_bytes(PNG)
    warnings = tmp_path / "warnings.txt"
    with open(warnings, "w") as stream:
        app = sphinx.Sphinx(str(src), str(src), str(tmp_path / "out"), str(tmp_path / "doctrees"), "html",
                            status=None, warning=stream, freshenv=True)
        app.build()
    return (tmp_path / "out" / "chapter.html").read_text(encoding="utf-8"), warnings.read_text()


def test_figure_links_are_numbered_like_numref(tmp_path):
    html, warnings = _build(tmp_path / "links", "See [Fig. 1.2](#fig-b) and [Fig. 1.1](#fig-a).")
    numref, _ = _build(tmp_path / "roles", "See {numref}`fig-b` and {numref}`fig-a`.")
    assert REF.findall(html) == ["fig-b", "fig-a"], html
    assert [m[0] for m in REF.finditer(html)] == [m[0] for m in REF.finditer(numref)]  # the same HTML
    assert 'std-numref">Fig. 1.2</span>' in html
    assert "figure link" not in warnings, warnings


def test_a_stale_number_is_shown_right_and_warned(tmp_path):
    html, warnings = _build(tmp_path, "See [Fig. 1.7](#fig-b).")
    assert 'href="#fig-b"><span class="std std-numref">Fig. 1.2</span></a>' in html
    assert "figure link 'Fig. 1.7' to fig-b: Sphinx numbers it 1.2" in warnings, warnings
