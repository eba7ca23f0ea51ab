"""Fixtures of the browser test: the built site served on 127.0.0.1 and headless Chromium, and one
JupyterLab server with its own headless Chromium page for every test of the live widgets.

The site must already be built (``make book``; ``make test`` builds it first).
Chromium is the Debian package at ``/usr/bin/chromium``, driven by Playwright
for Python; Playwright's own browser downloads are never used.

Each notebook runs once in JupyterLab, for all the tests about it, which run one after another: a test
module about one notebook's widget (one that names it in ``NOTEBOOK``, e.g. ``test_lab_force.py``) first, on
a fresh run with the book's defaults, then ``test_lab.py``'s markdown test and repaint test of that notebook;
one that leaves the notebook open (``test_lab_force.py``, when it passes) has the next tests check the same run
(``LabBrowser.run_once``) instead of running every cell again. ``test_lab_potentials.py`` shuts its kernel
down (the chase is left settled), so 09 runs again.

With pytest-xdist (``make test`` runs ``-n 2``) every worker has its own JupyterLab server, Chromium and
kernel (session fixtures), and the scheduler of this file (``pytest_xdist_make_scheduler``: xdist's
``loadscope`` with a notebook as the scope) sends all the tests of one notebook to one worker, in order, so
that the notebook still runs once for them. (``--dist loadgroup`` with ``xdist_group`` marks would say the
same, but pytest-xdist 3.8 groups by rewriting ``item._nodeid``, which pytest 9 no longer reads: the marks
are silently ignored.) The notebooks are put in the order of their expected cost, those with a drag test
first, then by their number of widgets and animations, so that the longest ones start first and the two
workers finish close together. The built site's tests are one more scope (one worker opens every page
once for all of them), after the notebooks with a drag test.
"""

from __future__ import annotations

import functools
import http.server
import json
import os
import re
import threading
from pathlib import Path

import pytest
from lab import (  # one definition, shared with the JupyterLab harness
    CHROMIUM,
    CHROMIUM_ARGS,
    LOCAL_HOST,
    LabBrowser,
    LabServer,
    is_local,
)

ROOT = Path(__file__).resolve().parents[2]
# the site under test: the full edition, or another build of the book (make test checks the student
# edition's static sliders with SCARA_SITE=_build/student/html); relative to the repository root
SITE = (ROOT / os.environ.get("SCARA_SITE", "_build/html")).resolve()
LAB_ROOT = Path(os.environ.get("SCARA_LAB_ROOT", ROOT)).resolve()
REPAINT_TEST = "test_live_widgets_repaint"


SITE_GROUP = "site"
MARKDOWN_TEST = "test_markdown_renders_as_myst"
NOTEBOOK_TESTS = (MARKDOWN_TEST, REPAINT_TEST)
"""The tests of ``test_lab.py`` parametrized by ``path``, in the order they run for one notebook."""


def _notebook_of(item):
    """The notebook ``item`` is about (its module's ``NOTEBOOK`` or its ``path`` parameter), or None."""
    notebook = getattr(getattr(item, "module", None), "NOTEBOOK", None)
    if notebook:
        return notebook
    callspec = getattr(item, "callspec", None)
    if getattr(item, "originalname", None) in NOTEBOOK_TESTS and callspec is not None:
        return callspec.params.get("path")
    return None


WIDGET_CALL = re.compile(r"\b\w+_(?:live|slider)\(|\banimat")
"""What makes a notebook slow to run in Lab: live widgets, precomputed static sweeps, animations."""


def _cost(notebook: str, group: list) -> tuple:
    """Sort key of a notebook's tests, the more expensive first: a drag test, then more widgets and
    animations (measured: these, not the number of cells, set how long a notebook runs in Lab)."""
    try:
        cells = json.loads((LAB_ROOT / notebook).read_text(encoding="utf-8"))["cells"]
        widgets = sum(len(WIDGET_CALL.findall("".join(c["source"]))) for c in cells if c["cell_type"] == "code")
    except (OSError, ValueError):
        widgets = 0
    drags = sum(getattr(getattr(item, "module", None), "NOTEBOOK", None) is not None for item in group)
    return (-drags, -widgets, notebook)


def pytest_collection_modifyitems(session, config, items):
    """Put the tests of each notebook together (its own modules' tests, then the markdown and the repaint
    test) and order the notebooks most expensive first; the other tests (the built site's, in their order)
    come after the notebooks with a drag test (together about as long as one of them)."""
    groups: dict[str, list] = {}
    others = []
    for item in items:
        notebook = _notebook_of(item)
        (groups.setdefault(notebook, []) if notebook else others).append(item)

    def rank(item):
        if getattr(getattr(item, "module", None), "NOTEBOOK", None):
            return 0
        return 1 + NOTEBOOK_TESTS.index(item.originalname)

    ranked = sorted(groups.items(), key=lambda kv: _cost(*kv))
    dragged = sum(_cost(*kv)[0] < 0 for kv in ranked)
    ordered = []
    for k, (_notebook, group) in enumerate(ranked):
        if k == dragged:
            ordered.extend(others)
        group.sort(key=rank)  # stable: a module's own order stays
        ordered.extend(group)
    if dragged >= len(ranked):
        ordered.extend(others)
    items[:] = ordered


_MODULE_NOTEBOOK = re.compile(r'^NOTEBOOK\s*=\s*"([^"]+)"', re.M)


@functools.cache
def _module_notebook(module: str) -> str | None:
    """The ``NOTEBOOK`` a test module names (read from its source: the controller does not import tests)."""
    try:
        found = _MODULE_NOTEBOOK.search((ROOT / module).read_text(encoding="utf-8"))
    except OSError:
        return None
    return found[1] if found else None


def notebook_scope(nodeid: str) -> str:
    """The scheduling scope of a test: the stem of the notebook it is about, or ``SITE_GROUP``."""
    module, _, rest = nodeid.partition("::")
    notebook = _module_notebook(module)
    if notebook is None and rest.split("[", 1)[0] in NOTEBOOK_TESTS and "[" in rest:
        notebook = rest.split("[", 1)[1].rstrip("]")
    return Path(notebook).stem if notebook else SITE_GROUP


def pytest_xdist_make_scheduler(config, log):
    """xdist's ``loadscope`` scheduling with one notebook's tests (or the built site's) as the scope."""
    from xdist.scheduler import LoadScopeScheduling

    class NotebookScheduling(LoadScopeScheduling):
        def _split_scope(self, nodeid: str) -> str:
            return notebook_scope(nodeid)

    return NotebookScheduling(config, log)


@pytest.fixture(scope="session")
def lab_browser(playwright):
    """One JupyterLab server on 127.0.0.1 (``SCARA_LAB_ROOT``, the repository by default) and one headless
    Chromium page on it, for every JupyterLab test of the session."""
    with LabServer(root_dir=LAB_ROOT) as server, LabBrowser(server, playwright=playwright) as browser:
        yield browser


class _QuietHandler(http.server.SimpleHTTPRequestHandler):
    def log_message(self, format, *args):
        pass


@pytest.fixture(scope="session")
def site() -> Path:
    """The directory of the built book; fails (not skips) when it has not been built."""
    if not (SITE / "index.html").is_file():
        pytest.fail(
            f"the book is not built: {SITE / 'index.html'} does not exist. "
            "Run `make book` first (`make test` does it for you).",
            pytrace=False,
        )
    return SITE


@pytest.fixture(scope="session")
def base_url(site: Path):
    """Serve the built site with http.server on 127.0.0.1 at a free port, in a background thread."""
    handler = functools.partial(_QuietHandler, directory=str(site))
    server = http.server.ThreadingHTTPServer((LOCAL_HOST, 0), handler)
    thread = threading.Thread(target=server.serve_forever, name="site-server", daemon=True)
    thread.start()
    try:
        yield f"http://{LOCAL_HOST}:{server.server_address[1]}/"
    finally:
        server.shutdown()
        server.server_close()
        thread.join(timeout=5)


@pytest.fixture(scope="session")
def playwright():
    """Playwright's sync API, once for the session (a process can run only one): the built site's browser
    and the JupyterLab tests' browser are both launched from it."""
    if not CHROMIUM.exists():
        pytest.fail(
            f"{CHROMIUM} is missing: install the Debian package `chromium` (`make chromium`).",
            pytrace=False,
        )
    from playwright.sync_api import sync_playwright

    with sync_playwright() as pw:
        yield pw


@pytest.fixture(scope="session")
def browser(playwright):
    """Headless Debian Chromium driven by Playwright's sync API."""
    chromium = playwright.chromium.launch(executable_path=str(CHROMIUM), headless=True, args=CHROMIUM_ARGS)
    try:
        yield chromium
    finally:
        chromium.close()


class Visit:
    """One browser page that records every request and aborts any that would leave the machine."""

    def __init__(self, page, base_url: str):
        self.page = page
        self.base_url = base_url
        self.requests: list[str] = []
        self.console_errors: list[str] = []
        page.on("request", lambda request: self.requests.append(request.url))
        page.on(
            "console",
            lambda msg: self.console_errors.append(msg.text) if msg.type == "error" else None,
        )
        page.route("**/*", self._route)

    @staticmethod
    def _route(route):
        if is_local(route.request.url):
            route.continue_()
        else:
            route.abort("blockedbyclient")

    def goto(self, path: str):
        """Open ``path`` (relative to the site root), wait until the network is idle, return the response."""
        # generous timeout: CI runs notebooks beside it
        return self.page.goto(self.base_url + path, wait_until="networkidle", timeout=120_000)

    def external_requests(self) -> list[str]:
        return sorted({url for url in self.requests if not is_local(url)})


@pytest.fixture()
def visit(browser, base_url):
    """A fresh browser context and page; after the test, asserts that no request left 127.0.0.1."""
    context = browser.new_context(viewport={"width": 1280, "height": 900})
    try:
        page = context.new_page()
        visitor = Visit(page, base_url)
        yield visitor
        external = visitor.external_requests()
        assert not external, "requests to hosts other than 127.0.0.1:\n" + "\n".join(external)
    finally:
        context.close()
