"""The built book in a real browser, held to what a reader needs on every page.

Needs the built site in ``_build/html`` (``make book``) and ``/usr/bin/chromium``.
Run alone with ``pytest -p no:randomly tests/browser``.

Each page of the book is opened once (the session fixture ``page_reports``); the tests below then
assert, page by page:

* on every page: no console error and no uncaught exception, no request to a host other than
  127.0.0.1 (the ``visit`` fixture aborts and reports them), every image loaded; every figure image
  (inline figures, every frame of every static slider, video posters) with its smallest text at
  least :data:`scara.viz.style.MIN_TEXT_PX` CSS px as shown, from the figure's own PNG text metadata;
  every video with a poster that loads, is not blank and shows before play;
* on every page not listed in :data:`PENDING_PAGES`, also: no raw ``$``, ``\\begin`` or ``\\frac``
  outside code; no visible test marker (``NBVAL_...``); no display equation, table or code block wider
  than the content column; every figure with a numbered caption; every visible widget control changes
  something it controls (an image or a widget's text) on the static page.

No scroll container is accepted for wide content: a code block that scrolls sideways, or an equation
that MathJax would have to scroll, counts as too wide. A reader on a laptop should never have to
scroll sideways to read a line, and every case met so far could be broken into lines instead.
"""

from __future__ import annotations

import base64
import io
import json
import os
import re
from html.parser import HTMLParser
from pathlib import Path

import pytest
import yaml
from PIL import Image
from playwright.sync_api import TimeoutError as PlaywrightTimeoutError

from scara.viz.style import DPI_KEY, MIN_FONT_KEY, MIN_TEXT_PX

# the full edition unless SCARA_SITE names another build (as in tests/browser/conftest.py)
SITE = (Path(__file__).resolve().parents[2] / os.environ.get("SCARA_SITE", "_build/html")).resolve()

pytestmark = pytest.mark.browser

INTRO = "book/intro.html"
MODEL = "notebooks/00_model.html"
WIDGET_STATE = "application/vnd.jupyter.widget-state+json"
WIDGET_VIEW = ".widget-slider, .jupyter-widgets"

PENDING_PAGES: dict[str, str] = {}
"""Pages not yet held to the content checks (raw TeX, markers, widths, captions, controls), with why.

Every other page of the book is. Remove a page from here when it has been brought to the standard; a
new chapter is held to it from the start. Console errors, requests and images are checked everywhere.
"""

RAW_TEX = re.compile(r"\$[^$\s][^$]*\$|\$\$|\\begin\{|\\frac|\\dot\{?\\|\\mathrm\{")
MARKER = re.compile(r"NBVAL_[A-Z_]+")


def _pages(pattern: str) -> list[str]:
    return sorted(p.relative_to(SITE).as_posix() for p in SITE.glob(pattern))


def book_pages() -> list[str]:
    """Every page a reader reaches from the table of contents, plus the index."""
    return ["index.html"] + _pages("book/*.html") + _pages("notebooks/*.html")


def _widget_pages() -> list[str]:
    """Built pages that carry ipywidgets state (and so load the widget manager)."""
    return [page for page in book_pages() if WIDGET_STATE in (SITE / page).read_text(encoding="utf-8")]


# --- what one page visit collects, in the page ------------------------------------------------------

_IMAGES_JS = """imgs => Promise.all(imgs.map(img => (img.complete ? Promise.resolve()
      : new Promise(done => { img.onload = done; img.onerror = done; }))
    .then(() => ({src: img.currentSrc || img.src, width: img.naturalWidth}))))"""

_CONTENT_JS = r"""() => {
  const article = document.querySelector('article.bd-article') || document.querySelector('main');
  const style = getComputedStyle(article);
  const column = article.clientWidth - parseFloat(style.paddingLeft) - parseFloat(style.paddingRight);
  const label = el => (el.textContent || el.getAttribute('src') || '').replace(/\s+/g, ' ').trim().slice(0, 70);
  const wide = [];
  for (const el of article.querySelectorAll('mjx-container[display="true"]')) {
    const w = Math.max(el.scrollWidth, el.firstElementChild ? el.firstElementChild.getBoundingClientRect().width : 0);
    if (w > column + 1) wide.push(['equation', Math.round(w), label(el)]);
  }
  for (const el of article.querySelectorAll('table')) {
    const w = el.getBoundingClientRect().width;
    if (w > column + 1 || el.parentElement.scrollWidth > el.parentElement.clientWidth + 1)
      wide.push(['table', Math.round(w), label(el)]);
  }
  for (const el of article.querySelectorAll('pre')) {
    if (el.offsetParent === null) continue;  // folded away (a closed dropdown)
    if (el.scrollWidth > el.clientWidth + 1 || el.getBoundingClientRect().width > column + 1)
      wide.push(['code', Math.round(el.scrollWidth), label(el)]);
  }
  for (const el of article.querySelectorAll('img')) {
    if (el.getBoundingClientRect().width > column + 1) wide.push(['image', Math.round(el.getBoundingClientRect().width), label(el)]);
  }
  // text outside code and typeset math
  const skip = 'pre, code, script, style, textarea, mjx-container, .highlight, .math, .MathJax';
  const walker = document.createTreeWalker(article, NodeFilter.SHOW_TEXT);
  const texts = [];
  for (let n = walker.nextNode(); n; n = walker.nextNode()) {
    const p = n.parentElement;
    if (!p || p.closest(skip) || p.offsetParent === null) continue;
    texts.push(n.textContent);
  }
  // figures: every image outside a widget sits in a <figure> with a numbered caption; a widget
  // view showing images has a numbered caption in its cell or right after it
  const uncaptioned = [];
  for (const img of article.querySelectorAll('img')) {
    if (img.closest('.jupyter-widgets')) continue;
    const fig = img.closest('figure');
    if (!fig || !fig.querySelector('figcaption .caption-number')) uncaptioned.push(img.getAttribute('src'));
  }
  for (const view of article.querySelectorAll('.cell_output .jupyter-widgets')) {
    if (view.parentElement.closest('.jupyter-widgets') || !view.querySelector('img')) continue;
    const cell = view.closest('.cell') || view;
    const next = cell.nextElementSibling;
    if (!cell.querySelector('.caption-number') && !(next && next.querySelector('.caption-number')))
      uncaptioned.push('widget: ' + label(view));
  }
  return {column, wide, texts, uncaptioned, body: document.body.innerText};
}"""


# Every figure image shown: its CSS width as laid out (getBoundingClientRect), its natural width and the
# head of its bytes (the PNG text chunks come before the image data), for the figure-text check; every
# video: its poster loaded, its colours, whether it shows before play.
_FIGURES_JS = r"""async widgetsOnly => {
  const article = document.querySelector('article.bd-article') || document.querySelector('main');
  const head = async url => {
    try {
      const bytes = new Uint8Array(await (await fetch(url)).arrayBuffer()).subarray(0, 16384);
      let s = ''; for (const b of bytes) s += String.fromCharCode(b);
      return btoa(s);
    } catch (e) { return ''; }
  };
  const name = (el, i, kind) => {
    const fig = el.closest('figure');
    const number = fig && fig.querySelector('.caption-number');
    const cell = el.closest('.cell');
    return [kind, number ? number.textContent.trim() : '', fig && fig.id ? '#' + fig.id : '',
            el.getAttribute('alt') || '', cell && cell.id ? 'cell ' + cell.id : '', 'index ' + i]
      .filter(Boolean).join(' ');
  };
  const out = [];
  const imgs = [...article.querySelectorAll(widgetsOnly ? '.jupyter-widgets img' : 'img')]
    .filter(i => i.offsetParent !== null);
  for (const [i, img] of imgs.entries()) {
    if (!img.complete) await new Promise(done => { img.onload = done; img.onerror = done; });
    const src = img.currentSrc || img.src;
    out.push({kind: img.closest('.jupyter-widgets') ? 'slider frame' : 'figure', src: src.slice(0, 200),
              label: name(img, i, img.closest('.jupyter-widgets') ? 'slider frame' : 'figure'),
              shown: img.getBoundingClientRect().width, natural: img.naturalWidth, head: await head(src)});
  }
  for (const [i, video] of [...article.querySelectorAll(widgetsOnly ? 'no-video' : 'video')].entries()) {
    const url = video.getAttribute('poster') || '';
    const entry = {kind: 'video poster', src: url.slice(0, 200), label: name(video, i, 'video'),
                   shown: video.getBoundingClientRect().width, natural: 0, head: '', colours: 0,
                   before_play: video.paused && video.currentTime === 0 && !video.autoplay};
    if (url) {
      const poster = new Image();
      await new Promise(done => { poster.onload = done; poster.onerror = done; poster.src = url; });
      entry.natural = poster.naturalWidth;
      if (poster.naturalWidth > 0) {
        const canvas = document.createElement('canvas');
        canvas.width = poster.naturalWidth; canvas.height = poster.naturalHeight;
        const ctx = canvas.getContext('2d'); ctx.drawImage(poster, 0, 0);
        const px = ctx.getImageData(0, 0, canvas.width, canvas.height).data;
        const seen = new Set();
        for (let k = 0; k < px.length && seen.size < 16; k += 4 * 97)
          seen.add(px[k] << 16 | px[k + 1] << 8 | px[k + 2]);
        entry.colours = seen.size;
      }
      entry.head = await head(url);
    }
    out.push(entry);
  }
  return out;
}"""


def _slider_frames(page) -> list[dict]:
    """Step every static slider of the page through all its values; the frames shown on the way (each
    image once, told apart by its bytes)."""
    frames = {}
    handles = page.locator(".jupyter-widgets .widget-slider .noUi-handle")
    for i in range(handles.count()):
        handle = handles.nth(i)
        handle.focus()
        handle.press("Home")
        for _ in range(40):
            for entry in page.evaluate(_FIGURES_JS, True):
                frames.setdefault(entry["head"], entry | {"label": f"{entry['label']} (slider {i})"})
            before = handle.get_attribute("aria-valuenow")
            handle.press("ArrowRight")
            try:
                page.wait_for_function("([h, v]) => h.getAttribute('aria-valuenow') !== v",
                                       arg=[handle.element_handle(), before], timeout=1_000)
            except PlaywrightTimeoutError:
                break
            page.wait_for_timeout(100)
    return list(frames.values())


def _smallest_text_px(entry: dict) -> tuple[float | None, str]:
    """CSS px of the figure's smallest text as shown: ``pt * dpi / 72 * shown / natural`` (from the PNG's
    text chunks, read with Pillow); None and why when it cannot be known."""
    try:
        info = Image.open(io.BytesIO(base64.b64decode(entry["head"]))).info
    except Exception as exc:  # not a PNG (an SVG, a JPEG) or not read: such an image escapes no check
        return None, f"not a readable PNG ({type(exc).__name__})"
    if MIN_FONT_KEY not in info or DPI_KEY not in info:
        return None, f"no {MIN_FONT_KEY}/{DPI_KEY} text metadata"
    if not entry["natural"]:
        return None, "not loaded"
    pt, dpi = float(info[MIN_FONT_KEY]), float(info[DPI_KEY])
    how = f"{pt:g} pt at {dpi:g} dpi, {entry['natural']} px shown at {entry['shown']:.0f} CSS px"
    return pt * dpi / 72.0 * entry["shown"] / entry["natural"], how


def _dead_controls(page) -> list[str]:
    """Visible widget controls that change nothing on the static page when used."""
    dead = []
    controls = page.locator(
        ".jupyter-widgets .noUi-handle:visible, .jupyter-widgets select:visible, "
        ".jupyter-widgets button:visible, .jupyter-widgets input[type=checkbox]:visible"
    )
    for i in range(controls.count()):
        control = controls.nth(i)
        before = page.evaluate("() => window.__state()")
        tag = control.evaluate("e => e.tagName.toLowerCase() + (e.className ? '.' + e.className : '')")
        try:
            if tag.startswith("select"):
                options = control.locator("option")
                if options.count() < 2:
                    continue
                current = control.input_value()
                values = [options.nth(k).get_attribute("value") for k in range(options.count())]
                control.select_option(next(v for v in values if v != current))
            elif "noUi-handle" in tag:
                control.focus()
                control.press("ArrowRight")
            else:
                control.click(timeout=3_000)
            page.wait_for_function("before => window.__state() !== before", arg=before, timeout=3_000)
        except PlaywrightTimeoutError:
            dead.append(tag[:60])
    return dead


@pytest.fixture(scope="session")
def page_reports(browser, base_url, site):
    """Open every page once; return ``{page: report}`` with what the tests below assert on."""
    reports = {}
    context = browser.new_context(viewport={"width": 1280, "height": 900})
    try:
        for path in book_pages():
            page = context.new_page()
            errors, requests = [], []
            page.on("console", lambda m, e=errors: e.append(m.text) if m.type == "error" else None)
            page.on("pageerror", lambda exc, e=errors: e.append(f"uncaught: {exc}"))
            page.on("request", lambda r, q=requests: q.append(r.url))
            page.route(
                "**/*",
                lambda route: (
                    route.continue_()
                    if route.request.url.startswith(base_url)
                    or route.request.url.split(":", 1)[0] in {"data", "blob", "about"}
                    else route.abort("blockedbyclient")
                ),
            )
            response = page.goto(base_url + path, wait_until="networkidle", timeout=120_000)
            math = page.locator("div.math, span.math").count()
            if math:
                page.wait_for_selector("mjx-container", state="attached", timeout=20_000)
                page.evaluate(
                    "() => (window.MathJax && MathJax.startup ? MathJax.startup.promise.then(() => true) : true)"
                )
            if (SITE / path).read_text(encoding="utf-8").count(WIDGET_STATE):
                page.wait_for_selector(WIDGET_VIEW, state="attached", timeout=20_000)
            try:
                page.wait_for_load_state("networkidle", timeout=20_000)
            except PlaywrightTimeoutError:
                page.wait_for_timeout(2_000)
            report = page.evaluate(_CONTENT_JS)
            report["status"] = response.status if response else None
            report["math"] = page.locator("mjx-container").count() if math else 0
            report["tex_errors"] = page.locator("mjx-merror").count()
            report["widget_views"] = page.locator(WIDGET_VIEW).count()
            report["images"] = page.eval_on_selector_all("img", _IMAGES_JS)
            page.evaluate(
                "() => { window.__state = () => JSON.stringify(["
                "[...document.querySelectorAll('.jupyter-widgets img')].filter(i => i.offsetParent !== null)"
                ".map(i => i.src), [...document.querySelectorAll('.widget-output, .widget-html-content,"
                " .widget-label')].filter(e => e.offsetParent !== null).map(e => e.textContent)]); }"
            )
            report["figures"] = page.evaluate(_FIGURES_JS, False)
            report["dead_controls"] = [] if path in PENDING_PAGES else _dead_controls(page)
            if '"StackModel"' in (SITE / path).read_text(encoding="utf-8"):  # every frame, not only the first
                report["figures"] = [e for e in report["figures"] if e["kind"] != "slider frame"]
                report["figures"] += _slider_frames(page)
            report["errors"] = errors
            report["external"] = sorted(
                {
                    u
                    for u in requests
                    if not u.startswith(base_url) and u.split(":", 1)[0] not in {"data", "blob", "about"}
                }
            )
            reports[path] = report
            page.close()
    finally:
        context.close()
    widths = {p: len(r["wide"]) for p, r in reports.items()}
    print("\nbrowser check, content column and too-wide elements per page:")
    for p, r in reports.items():
        print(f"  {p}: column {r['column']:.0f} px, {widths[p]} too wide, {len(r['errors'])} console errors")
    return reports


def _held(reports) -> dict:
    return {p: r for p, r in reports.items() if p not in PENDING_PAGES}


def _fail_listing(found: dict, what: str):
    found = {p: v for p, v in found.items() if v}
    assert not found, f"{what}:\n" + "\n".join(f"{p}: {v}" for p, v in found.items())


def test_every_page_loads(page_reports):
    assert len(page_reports) >= 5, f"only {sorted(page_reports)} were built"
    _fail_listing({p: r["status"] != 200 and r["status"] for p, r in page_reports.items()}, "pages not served")


def test_pending_pages_exist(site: Path):
    """A page listed as pending must still exist (so the list cannot hide a renamed page)."""
    missing = [p for p in PENDING_PAGES if not (site / p).is_file()]
    assert not missing, f"PENDING_PAGES lists pages that were not built: {missing}"


def test_no_console_error_or_uncaught_exception(page_reports):
    _fail_listing({p: r["errors"] for p, r in page_reports.items()}, "console errors")


def test_no_request_leaves_localhost(page_reports):
    _fail_listing({p: r["external"] for p, r in page_reports.items()}, "requests to hosts other than 127.0.0.1")


def test_every_image_loads(page_reports):
    broken = {p: [i["src"] for i in r["images"] if i["width"] <= 0] for p, r in page_reports.items()}
    _fail_listing(broken, "images that did not load")
    assert sum(len(r["images"]) for r in page_reports.values()) > 0, "no page shows an image"


def test_figure_text_is_at_least_min_text_px(page_reports):
    """Every figure image, every static-slider frame and every video poster: its smallest text, as the
    page shows it at 1280 px, is at least ``MIN_TEXT_PX`` CSS px. An image without the text metadata
    fails (no figure escapes the check). The failures are listed whole, page by page."""
    failures, checked = [], 0
    for page, report in page_reports.items():
        for entry in report["figures"]:
            px, how = _smallest_text_px(entry)
            checked += 1
            if px is None or px < MIN_TEXT_PX - 1e-6:
                size = "unknown" if px is None else f"{px:.1f} CSS px"
                failures.append(f"{page}: {entry['label']}: smallest text {size} ({how})")
    print(f"\nfigure text: {checked} images checked, {len(failures)} under {MIN_TEXT_PX:g} CSS px")
    assert checked > 0, "no figure image found on any page"
    if failures:
        listing = "\n".join(failures)
        pytest.fail(f"{len(failures)} figure images with text under {MIN_TEXT_PX:g} CSS px:\n{listing}", pytrace=False)


def test_every_video_has_a_poster_shown_before_play(page_reports):
    """Each <video> has a poster that loads, is not one flat colour and is what the page shows before
    play (paused at 0, no autoplay): never a black box."""
    videos = {p: [e for e in r["figures"] if e["kind"] == "video poster"] for p, r in page_reports.items()}
    assert any(videos.values()), "no page shows a video"
    bad = {
        p: [f"{e['label']}: poster {'loads' if e['natural'] else 'missing or not loaded'}, {e['colours']} colours,"
            f" {'shown' if e['before_play'] else 'not shown'} before play"
            for e in v if not (e["natural"] > 0 and e["colours"] > 1 and e["before_play"])]
        for p, v in videos.items()
    }
    _fail_listing(bad, "videos without a poster shown before play")


def test_no_raw_tex_outside_code(page_reports):
    raw = {p: [t.strip()[:80] for t in r["texts"] if RAW_TEX.search(t)] for p, r in _held(page_reports).items()}
    _fail_listing(raw, "LaTeX left as text")


def test_no_test_marker_visible(page_reports):
    _fail_listing({p: MARKER.findall(r["body"]) for p, r in _held(page_reports).items()}, "test markers shown")


def test_nothing_wider_than_the_column(page_reports):
    _fail_listing({p: r["wide"] for p, r in _held(page_reports).items()}, "elements wider than the column")


def test_every_figure_has_a_numbered_caption(page_reports):
    _fail_listing({p: r["uncaptioned"] for p, r in _held(page_reports).items()}, "figures without a numbered caption")


def test_every_visible_control_works(page_reports):
    _fail_listing(
        {p: r["dead_controls"] for p, r in _held(page_reports).items()},
        "controls that change nothing on the static page",
    )


def test_model_page_math_is_typeset(page_reports):
    """The model page's math typeset (``page_reports`` waits for MathJax on every page with math), without a
    TeX error there or on any other page."""
    assert page_reports[MODEL]["math"], f"{MODEL}: no typeset math"
    _fail_listing({p: r["tex_errors"] for p, r in page_reports.items()}, "MathJax TeX errors")


def test_intro_and_model_show_the_robot_drawing(page_reports):
    for page in (INTRO, MODEL):
        body = page_reports[page]["body"]
        assert re.search(r"Fig\. [\d.]+\s*The SCARA", body), f"{page}: no numbered drawing of the robot"


def test_chapters_are_numbered(page_reports):
    """The intro is not numbered, the chapters are (the navigation shows "1. The SCARA model")."""
    nav = page_reports[INTRO]["body"]
    assert re.search(r"^\s*1\. The SCARA model", nav, re.MULTILINE), "chapter 1 is not numbered in the navigation"
    assert not re.search(r"^\s*\d+\. Robot control with a SCARA", nav, re.MULTILINE), "the intro is numbered"


def test_download_button_serves_the_notebook(visit, site: Path):
    """The theme's download button points at a copy of the notebook on this site."""
    visit.goto(MODEL)
    href = visit.page.get_attribute("a.btn-download-source-button", "href")
    assert href and href.endswith(".ipynb"), f"download link {href!r}"
    response = visit.page.request.get(visit.page.url.rsplit("/", 1)[0] + "/" + href)
    assert response.status == 200, f"{href}: {response.status}"
    nb = json.loads(response.text())
    assert nb["nbformat"] == 4 and len(nb["cells"]) > 10


def test_widgets_render(page_reports):
    """Every page with widget state shows widget views (``page_reports`` waits for the first one)."""
    pages = _widget_pages()
    assert pages, f"no built page contains widget state ({WIDGET_STATE})"
    _fail_listing({p: page_reports[p]["widget_views"] == 0 for p in pages}, "pages where no widget view rendered")


def _visible_image_sources(visit) -> list[str]:
    return visit.page.eval_on_selector_all(
        ".jupyter-widgets img",
        "imgs => imgs.filter(i => i.offsetParent !== null && i.naturalWidth > 0).map(i => i.src)",
    )


def test_static_sliders_switch_images(visit, site: Path):
    """On every page, each Stack of precomputed images has a slider (jslink) that shows another image
    when moved, on the static page with no kernel."""
    pages = {
        page: text.count('"model_name": "StackModel"')
        for page in _widget_pages()
        if '"StackModel"' in (text := (SITE / page).read_text(encoding="utf-8"))
    }
    assert pages, "no built page holds a widget Stack of precomputed images"
    failures = []
    for page, n_stacks in pages.items():
        visit.goto(page)
        visit.page.wait_for_selector(".widget-slider .noUi-handle", timeout=20_000)
        visit.page.wait_for_function(
            "() => [...document.querySelectorAll('.jupyter-widgets img')]"
            ".some(i => i.offsetParent !== null && i.naturalWidth > 0)",
            timeout=20_000,
        )
        working = 0
        handles = visit.page.locator(".widget-slider .noUi-handle")
        for i in range(handles.count()):
            before = _visible_image_sources(visit)
            handles.nth(i).focus()
            handles.nth(i).press("ArrowRight")
            try:
                visit.page.wait_for_function(
                    "before => { const now = [...document.querySelectorAll('.jupyter-widgets img')]"
                    ".filter(i => i.offsetParent !== null && i.naturalWidth > 0).map(i => i.src);"
                    " return now.length > 0 && JSON.stringify(now) !== JSON.stringify(before); }",
                    arg=before,
                    timeout=3_000,
                )
                working += 1
            except PlaywrightTimeoutError:  # a live widget's slider: it needs a kernel
                continue
        if working < n_stacks:
            failures.append(f"{page}: {n_stacks} image stacks, {working} sliders change an image")
    assert not failures, "static sliders that do not work:\n" + "\n".join(failures)


def test_markdown_tables_render_as_tables(page_reports):
    """A table a code cell prints as Markdown must arrive as a <table>, not as pipes in a paragraph
    (such cells need the metadata ``mystnb: {markdown_format: myst}``)."""
    raw = {
        p: [t[:80] for t in r["texts"] if re.search(r"\|\s*:?[-\u2013\u2014]{3,}:?\s*\|", t)]
        for p, r in page_reports.items()
    }
    _fail_listing(raw, "Markdown tables left as text")


# --- the API reference: one page per subpackage, every cross-reference a link -----------------------

API_PAGES = ("core", "symbolic", "sim", "study", "control", "planning", "experiments", "viz")
"""The API reference's pages under ``book/api/`` (``book/api.md`` is their index), one per subpackage."""


class _UnlinkedXrefs(HTMLParser):
    """The text of every ``<code class="xref ...">`` outside an ``<a>``: a cross-reference Sphinx could
    not resolve (it renders the target as code and links nothing)."""

    def __init__(self):
        super().__init__(convert_charrefs=True)
        self.open_links = 0
        self.code_depth = 0
        self.text: list[str] = []
        self.found: list[tuple[str, str]] = []

    def handle_starttag(self, tag, attrs):
        classes = (dict(attrs).get("class") or "").split()
        if tag == "a":
            self.open_links += 1
        elif tag == "code" and self.code_depth:
            self.code_depth += 1
        elif tag == "code" and "xref" in classes and not self.open_links:
            self.code_depth, self.text = 1, []
            self.role = next((c[3:] for c in classes if c.startswith("py-")), "?")

    def handle_endtag(self, tag):
        if tag == "a":
            self.open_links = max(0, self.open_links - 1)
        elif tag == "code" and self.code_depth:
            self.code_depth -= 1
            if not self.code_depth:
                self.found.append((self.role, "".join(self.text).strip()))

    def handle_data(self, data):
        if self.code_depth:
            self.text.append(data)


def unlinked_xrefs(html: str) -> list[tuple[str, str]]:
    """``(role, text)`` of every unresolved cross-reference of a built page (``role`` as ``class``, ``func``)."""
    parser = _UnlinkedXrefs()
    parser.feed(html)
    return parser.found


def _api_ignores() -> list[tuple[str, re.Pattern]]:
    """The unlinked references the book accepts: ``nitpick_ignore_regex`` of ``_config.yml``."""
    config = yaml.safe_load((Path(__file__).resolve().parents[2] / "_config.yml").read_text(encoding="utf-8"))
    entries = config["sphinx"]["config"].get("nitpick_ignore_regex", [])
    return [(role, re.compile(target)) for role, target in entries]


def test_unlinked_xref_finder():
    html = (
        '<p><a class="reference internal" href="#x"><code class="xref py py-func docutils literal">'
        '<span class="pre">run()</span></code></a> and <code class="xref py py-data docutils literal">'
        '<span class="pre">LIMIT</span></code>, <code class="docutils literal">plain</code></p>'
    )
    assert unlinked_xrefs(html) == [("data", "LIMIT")]


def test_api_cross_references_resolve(site: Path):
    """The API reference is split by subpackage, and every cross-reference on it links somewhere.

    An unresolved ``:func:``/``:data:``/``:class:`` target shows as code that links nothing; the only
    ones accepted are listed in ``_config.yml`` (``nitpick_ignore_regex``, Python's own classes).
    """
    pages = ["book/api.html"] + [f"book/api/{name}.html" for name in API_PAGES]
    missing = [page for page in pages if not (site / page).is_file()]
    assert not missing, f"API pages not built: {missing}"
    index = (site / "book/api.html").read_text(encoding="utf-8")
    assert all(f'href="api/{name}.html' in index for name in API_PAGES), "the API index does not link every page"
    ignores = _api_ignores()
    unlinked = {}
    for page in pages:
        found = unlinked_xrefs((site / page).read_text(encoding="utf-8"))
        left = [f"{role}:{text}" for role, text in found
                if not any(r == f"py:{role}" and pattern.fullmatch(text) for r, pattern in ignores)]
        if left:
            unlinked[page] = left
    assert not unlinked, "unresolved cross-references (role:target) on the API pages:\n" + "\n".join(
        f"{page}: {', '.join(items)}" for page, items in unlinked.items()
    )


def test_api_formulas_are_typeset_math(site: Path):
    """The governing equations the docstrings state (the plant, the engine, the control laws) are math on
    the API pages, typeset by MathJax, not code: each page below shows some, and the controllers' page
    no longer shows a law such as ``tau = ...`` or ``u = ...`` as code."""
    for page in ("book/api/sim.html", "book/api/control.html", "book/api/symbolic.html"):
        html = (site / page).read_text(encoding="utf-8")
        assert 'class="math' in html, f"{page} shows no formula as math"
    html = (site / "book/api/control.html").read_text(encoding="utf-8")
    as_code = re.findall(r'<code[^>]*><span class="pre">(?:tau|qdd|u|y|V)</span>\s*<span class="pre">=</span>', html)
    assert not as_code, f"book/api/control.html: {len(as_code)} control laws still shown as code"
