"""Size budgets of the built site: the whole site under 80 MB, no page over 8 MB.

A page's weight is its HTML (widget state and inline animations included) plus the files of this site
that it alone points at (its figures and videos under ``_images/`` or next to it); the shared theme,
MathJax and widget-manager assets are counted once, in the site total. The sizes are printed, so the
README and the closing note can quote them. Needs the built site (``make book``); no browser.
"""

from __future__ import annotations

import re
from pathlib import Path
from urllib.parse import unquote

import pytest

SITE = Path(__file__).resolve().parents[2] / "_build" / "html"
SITE_BUDGET_MB = 80.0
PAGE_BUDGET_MB = 8.0
SHARED = ("_static/", "assets/", "_sphinx_design_static/")
LINK = re.compile(r"""(?:src|href)\s*=\s*["']([^"'#?]+)""")

MB = 1024 * 1024


def _site_or_fail() -> Path:
    if not (SITE / "index.html").is_file():
        pytest.fail(f"the book is not built ({SITE / 'index.html'} missing): run `make book`", pytrace=False)
    return SITE


def page_weight(page: Path, site: Path) -> int:
    """Bytes of ``page`` plus the non-shared local files it references (images, videos)."""
    total = page.stat().st_size
    seen = set()
    for link in LINK.findall(page.read_text(encoding="utf-8", errors="replace")):
        if "://" in link or link.startswith(("data:", "mailto:")):
            continue
        target = (page.parent / unquote(link)).resolve()
        try:
            rel = target.relative_to(site.resolve()).as_posix()
        except ValueError:
            continue
        if rel.startswith(SHARED) or rel.endswith(".html") or target in seen or not target.is_file():
            continue
        seen.add(target)
        total += target.stat().st_size
    return total


def test_site_and_page_sizes():
    site = _site_or_fail()
    total = sum(p.stat().st_size for p in site.rglob("*") if p.is_file())
    pages = {p.relative_to(site).as_posix(): page_weight(p, site) for p in site.rglob("*.html")}
    largest = max(pages, key=pages.get)
    print(
        f"\nsite: {total / MB:.1f} MB in {sum(1 for p in site.rglob('*') if p.is_file())} files "
        f"(budget {SITE_BUDGET_MB:.0f} MB)"
    )
    for name, size in sorted(pages.items(), key=lambda kv: -kv[1])[:5]:
        print(f"  {name}: {size / MB:.2f} MB")
    print(f"largest page: {largest}, {pages[largest] / MB:.2f} MB (budget {PAGE_BUDGET_MB:.0f} MB)")
    assert total < SITE_BUDGET_MB * MB, f"the site is {total / MB:.1f} MB, over {SITE_BUDGET_MB} MB"
    over = {k: round(v / MB, 2) for k, v in pages.items() if v >= PAGE_BUDGET_MB * MB}
    assert not over, f"pages over {PAGE_BUDGET_MB} MB: {over}"
    assert pages[largest] > 10_000, "page weights look wrong: the largest page is under 10 kB"
