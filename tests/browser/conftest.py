"""Fixtures of the browser test: the built site served on 127.0.0.1 and headless Chromium, and one
JupyterLab server with its own headless Chromium page for every test of the live widgets.

The site must already be built (``make book``; ``make test`` builds it first).
Chromium is the Debian package at ``/usr/bin/chromium``, driven by Playwright
for Python; Playwright's own browser downloads are never used.

Each notebook runs once in JupyterLab: a test module about one notebook's widget (one that names it in
``NOTEBOOK``, e.g. ``test_lab_force.py``) runs right before ``test_lab.py``'s repaint test of that notebook,
on a fresh run with the book's defaults; one that leaves the notebook open (``test_lab_force.py``, when it
passes) has the repaint test check the same run (``LabBrowser.run_once``) instead of running every cell
again. ``test_lab_potentials.py`` shuts its kernel down (the chase is left settled), so 08 runs again.
"""

from __future__ import annotations

import functools
import http.server
import os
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


def pytest_collection_modifyitems(session, config, items):
    """Move the tests of a module that names its notebook in ``NOTEBOOK`` to right before the repaint test
    of that notebook (when it is selected), so the notebook runs once for both."""
    by_notebook: dict[str, list] = {}
    for item in items:
        notebook = getattr(getattr(item, "module", None), "NOTEBOOK", None)
        if notebook:
            by_notebook.setdefault(notebook, []).append(item)

    def repainted(item):
        callspec = getattr(item, "callspec", None)
        if getattr(item, "originalname", None) == REPAINT_TEST and callspec is not None:
            return callspec.params.get("path")
        return None

    targets = {repainted(item) for item in items} - {None}
    moved = {item.nodeid for notebook, group in by_notebook.items() if notebook in targets for item in group}
    ordered = []
    for item in items:
        if item.nodeid in moved:
            continue
        ordered.extend(by_notebook.get(repainted(item), []) if repainted(item) in targets else [])
        ordered.append(item)
    items[:] = ordered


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
