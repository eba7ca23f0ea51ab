"""Drive the notebooks in a real JupyterLab from headless Chromium and time their live widgets.

Used by ``benchmarks/bench_live.py`` (timings) and ``tests/browser/test_lab.py`` (behaviour, not timed).

* :class:`LabServer` starts JupyterLab on 127.0.0.1 at a free port with a random token, the shared
  local-only configuration of ``.jupyter/`` (``JUPYTER_CONFIG_DIR``: no news feed, no update check, no
  extension listing), kernels with ``PYTHONPATH`` set to the repository, ``--allow-root`` when run as
  root; it stops the server (and so its kernels) on exit, whatever happens.
* :class:`LabBrowser` opens Debian's Chromium through Playwright with a route handler that lets through
  only requests to 127.0.0.1 (or inline ``data:``/``blob:`` URLs) and records every other one, opens a
  notebook, runs its cells (all, or all but the static page's media: :func:`media_cells`), opens a
  notebook to read without running it (:meth:`LabBrowser.view`), finds its live widgets and moves their
  sliders.

A live widget is found in the page, never named here:

* ``contract``: an element of class ``scara-live`` (ipywidgets container); its figure is the ipympl
  canvas inside the element of class ``scara-live-figure``, its messages the element of class
  ``scara-live-message``. A repaint is a change of the canvas pixels.
* ``legacy`` (for comparison with the older widgets): an ipywidgets ``VBox`` that holds sliders and an
  ``Output`` area with a PNG ``<img>``; a repaint is a new, decoded ``<img>`` in that area.

A move drags the slider's handle (mouse down, move, up). The time of the release is taken in the page
(``performance.now()`` in a capturing ``pointerup`` listener); a ``requestAnimationFrame`` loop then
samples the figure every frame. The move is over when the kernel is idle and the figure has not changed
for :data:`QUIET_MS`; its latency is the time from the release to the frame that showed the last
change (the figure of the released value). Every frame also checks that a figure is shown (a canvas with
more than one colour, or a decoded image): a frame without one counts as blank.

The windowing mode matters to a latency. A slider's drag sets the page body's ``cursor`` style when it
starts and clears it when it ends (noUiSlider, inside ipywidgets); ``cursor`` is inherited, so each of
the two changes restyles every element attached to the page. With every cell attached (windowing
``"none"``, the tests' default) that is about 10,900 elements in the motion-control notebook and about
200 ms of the main thread per change, during which no kernel message is handled (measured with
Chromium's timeline, 2026-12-20). JupyterLab's default, ``"contentVisibility"``, skips the off-screen
cells' styles: the benchmark measures that, what a reader gets, and can measure the others.
"""

from __future__ import annotations

import ast
import json
import os
import re
import secrets
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
import urllib.error
import urllib.request
from pathlib import Path
from typing import Self
from urllib.parse import quote, urlsplit

ROOT = Path(__file__).resolve().parents[2]
CONFIG_DIR = ROOT / ".jupyter"
CHROMIUM = Path("/usr/bin/chromium")
CHROMIUM_ARGS = [  # also the built site's browser (tests/browser/conftest.py)
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
]
LOCAL_HOST = "127.0.0.1"
LOCAL_SCHEMES = {"data", "blob", "about"}
WINDOWING_MODES = (None, "none", "defer", "full", "contentVisibility")
"""Values of :class:`LabServer`'s ``windowing``: JupyterLab's default (``None``) or one of its modes."""

QUIET_MS = 500
"""A move is over once the kernel is idle and the figure has not changed for this long, ms."""


def is_local(url: str) -> bool:
    """True if loading ``url`` cannot leave the machine (served by 127.0.0.1, or inline)."""
    parts = urlsplit(url)
    if parts.scheme in LOCAL_SCHEMES:
        return True
    return parts.scheme in {"http", "https", "ws", "wss"} and parts.hostname == LOCAL_HOST


def free_port() -> int:
    """A TCP port on 127.0.0.1 that nothing listens on now."""
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as sock:
        sock.bind((LOCAL_HOST, 0))
        return sock.getsockname()[1]


def lab_command(port: int, token: str, root_dir: Path, settings_dir: Path, workspaces_dir: Path) -> list[str]:
    """The command line of the JupyterLab server (the settings of ``.jupyter/`` come on top)."""
    cmd = [
        sys.executable, "-m", "jupyterlab",
        "--no-browser",
        f"--ServerApp.ip={LOCAL_HOST}",
        f"--ServerApp.port={port}",
        "--ServerApp.port_retries=0",
        f"--ServerApp.root_dir={root_dir}",
        f"--IdentityProvider.token={token}",
        f"--LabApp.user_settings_dir={settings_dir}",
        f"--LabApp.workspaces_dir={workspaces_dir}",
        "--LabApp.expose_app_in_browser=True",  # window.jupyterapp: run all, kernel status
    ]
    if hasattr(os, "geteuid") and os.geteuid() == 0:
        cmd.append("--allow-root")
    return cmd


class LabServer:
    """JupyterLab on 127.0.0.1 for one ``with`` block.

    Parameters
    ----------
    root_dir : path-like
        The server's root (notebooks are opened relative to it); the repository by default.
    pythonpath : path-like, optional
        ``PYTHONPATH`` of the server and its kernels; ``root_dir`` by default, so the kernels import
        that copy of ``scara``.
    start_timeout : float
        Seconds to wait for the server to answer, s.
    windowing : str or None
        The notebooks' windowing mode (a value of JupyterLab's ``windowingMode`` setting). The tests'
        default, ``"none"``, attaches every cell to the page, so that widgets far down a notebook render
        and repaint as they would once scrolled to; it is also the slowest to restyle (``lab.py``'s
        module docstring). ``None`` keeps JupyterLab's own default (``"contentVisibility"``), what a
        reader gets.
    """

    def __init__(self, root_dir=ROOT, pythonpath=None, start_timeout: float = 90.0, windowing: str | None = "none"):
        if windowing not in WINDOWING_MODES:
            raise ValueError(f"windowing must be one of {WINDOWING_MODES}, got {windowing!r}")
        self.windowing = windowing
        self.root_dir = Path(root_dir).resolve()
        self.pythonpath = str(pythonpath or self.root_dir)
        self.start_timeout = start_timeout
        self.token = secrets.token_hex(24)
        self.port = None
        self.proc = None
        self._tmp = None
        self._log = None

    @property
    def url(self) -> str:
        return f"http://{LOCAL_HOST}:{self.port}"

    def __enter__(self) -> Self:
        try:
            self.start()
        except BaseException:
            self.stop()
            raise
        return self

    def __exit__(self, *exc) -> None:
        self.stop()

    def start(self) -> None:
        self._tmp = Path(tempfile.mkdtemp(prefix="scara-lab-"))
        settings = self._tmp / "user-settings"
        shared = CONFIG_DIR / "lab" / "user-settings"
        if shared.is_dir():
            shutil.copytree(shared, settings)
        if self.windowing is not None:
            tracker = settings / "@jupyterlab" / "notebook-extension" / "tracker.jupyterlab-settings"
            tracker.parent.mkdir(parents=True, exist_ok=True)
            tracker.write_text(json.dumps({"windowingMode": self.windowing}))
        docmanager = settings / "@jupyterlab" / "docmanager-extension" / "plugin.jupyterlab-settings"
        docmanager.parent.mkdir(parents=True, exist_ok=True)
        docmanager.write_text(json.dumps({"autosave": False}))  # the notebooks on disk stay without outputs
        env = dict(os.environ)
        env.update(
            JUPYTER_CONFIG_DIR=str(CONFIG_DIR),
            JUPYTER_RUNTIME_DIR=str(self._tmp / "runtime"),
            PYTHONPATH=self.pythonpath,
            PYTHONUNBUFFERED="1",
        )
        env.pop("MPLBACKEND", None)
        self.port = free_port()
        self._log = open(self._tmp / "server.log", "w+b")  # closed in stop()
        self.proc = subprocess.Popen(
            lab_command(self.port, self.token, self.root_dir, settings, self._tmp / "workspaces"),
            cwd=self.root_dir, env=env, stdin=subprocess.DEVNULL, stdout=self._log, stderr=subprocess.STDOUT,
            start_new_session=True,  # its own process group: stop() reaches the kernels too
        )
        deadline = time.monotonic() + self.start_timeout
        status = f"{self.url}/api/status?token={self.token}"
        while True:
            if self.proc.poll() is not None:
                raise RuntimeError(f"JupyterLab exited with {self.proc.returncode}:\n{self.log_tail()}")
            try:
                with urllib.request.urlopen(status, timeout=5) as response:
                    if response.status == 200:
                        return
            except (urllib.error.URLError, ConnectionError, TimeoutError):
                pass
            if time.monotonic() > deadline:
                raise TimeoutError(f"JupyterLab did not answer within {self.start_timeout:g} s:\n{self.log_tail()}")
            time.sleep(0.25)

    def log_tail(self, n: int = 40) -> str:
        """The last ``n`` lines the server wrote."""
        if self._log is None or self._log.closed:
            return ""
        self._log.flush()
        self._log.seek(0)
        lines = self._log.read().decode(errors="replace").splitlines()
        return "\n".join(lines[-n:])

    def stop(self) -> None:
        """Stop the server and its kernels (SIGTERM to the process group, SIGKILL after 15 s)."""
        if self.proc is not None and self.proc.poll() is None:
            for sig, wait in ((signal.SIGTERM, 15), (signal.SIGKILL, 5)):
                try:
                    os.killpg(self.proc.pid, sig)
                except ProcessLookupError:
                    break
                try:
                    self.proc.wait(timeout=wait)
                    break
                except subprocess.TimeoutExpired:
                    continue
        if self.proc is not None:  # kernels left in the group after the server itself exited
            try:
                os.killpg(self.proc.pid, signal.SIGKILL)
            except (ProcessLookupError, PermissionError):
                pass
        if self._log is not None and not self._log.closed:
            self._log.close()
        if self._tmp is not None:
            shutil.rmtree(self._tmp, ignore_errors=True)
            self._tmp = None


# ---------------------------------------------------------------------------------------------------------
# JavaScript run in the page

_JS_NOTEBOOK_READY = """async (path) => {
  const app = window.jupyterapp;
  const widget = await app.commands.execute('docmanager:open', {path, factory: 'Notebook'});
  await widget.context.ready;
  await widget.sessionContext.ready;
  app.shell.activateById(widget.id);
  window.__labNotebook = widget;
  return widget.id;
}"""

_JS_KERNEL_STATE = """() => {
  const w = window.__labNotebook;
  const kernel = w && w.sessionContext && w.sessionContext.session && w.sessionContext.session.kernel;
  const skip = new Set(window.__labSkip || []);  // indices (among all cells) of cells not run
  const cells = w && w.content ? w.content.widgets.filter(c => c.model.type === 'code') : [];
  const run = w && w.content ? w.content.widgets.filter((c, i) => c.model.type === 'code' && !skip.has(i)) : [];
  const errors = [];
  cells.forEach((c, i) => {
    const outputs = c.model.outputs;
    for (let k = 0; k < outputs.length; k++) {
      const o = outputs.get(k).toJSON();
      if (o.output_type === 'error') errors.push(`code cell ${i + 1}: ${o.ename}: ${o.evalue}`);
    }
  });
  return {status: kernel ? kernel.status : 'none',
          pending: run.filter(c => c.model.executionCount === null || c.model.executionState === 'running').length,
          cells: cells.length, errors};
}"""

# Runs the code cells in order, one at a time, except those of `skip` (indices among all cells), and
# returns at once: the caller polls the kernel state. A failed cell stops the run (as run-all does).
_JS_RUN_EXCEPT = """(skip) => {
  const app = window.jupyterapp, w = window.__labNotebook, nb = w.content;
  window.__labSkip = skip;
  app.shell.activateById(w.id);
  window.__labRun = (async () => {
    for (let i = 0; i < nb.widgets.length; i++) {
      if (nb.widgets[i].model.type !== 'code' || skip.includes(i)) continue;
      nb.activeCellIndex = i;
      nb.deselectAll();
      const ok = await app.commands.execute('notebook:run-cell');
      if (ok === false) return;
    }
  })();
}"""

_JS_DISCOVER = """() => {
  const root = window.__labNotebook.node;
  document.querySelectorAll('[data-lab-live]').forEach(el => { delete el.dataset.labLive; });
  const found = [];
  const label = el => { const l = el.querySelector('.widget-label'); return l ? l.textContent.trim() : ''; };
  const sliders = el => [...el.querySelectorAll('.widget-slider')].filter(s => s.querySelector('.noUi-handle'));
  root.querySelectorAll('.scara-live').forEach(el => found.push({el, kind: 'contract'}));
  root.querySelectorAll('.widget-vbox').forEach(el => {
    if (el.closest('.scara-live, .scara-static') || found.some(f => f.el.contains(el))) return;
    const out = [...el.children].find(c => c.classList.contains('widget-output'));
    if (out && sliders(el).length) found.push({el, kind: 'legacy'});
  });
  return found.map((f, i) => {
    f.el.dataset.labLive = String(i);
    const cell = f.el.closest('.jp-Cell');
    const cells = [...root.querySelectorAll('.jp-Cell')];
    return {index: i, kind: f.kind, cell: cells.indexOf(cell),
            sliders: sliders(f.el).map(s => ({label: label(s),
                                              disabled: s.querySelector('.noUi-target').hasAttribute('disabled')}))};
  });
}"""

# Installs window.__labMove for one move of widget `index`: samples the figure at every animation frame
# from now on; `release` is stamped by a capturing pointerup listener.
_JS_ARM = """([index, quietMs, timeoutMs]) => {
  const box = window.__labNotebook.node.querySelector(`[data-lab-live="${index}"]`);
  const contract = box.classList.contains('scara-live');
  const fig = contract ? box.querySelector('.scara-live-figure') : null;
  const canvasOf = () => {
    if (!fig) return null;
    const all = [...fig.querySelectorAll('canvas')].filter(c => c.width > 0 && c.height > 0);
    return all.length ? all.reduce((a, b) => (b.width * b.height > a.width * a.height ? b : a)) : null;
  };
  const messageOf = () => { const m = box.querySelector('.scara-live-message'); return m ? m.textContent : null; };
  const sample = () => {
    if (contract) {
      const c = canvasOf();
      if (!c) return {sig: 'none', shown: false};
      const data = new Uint32Array(c.getContext('2d').getImageData(0, 0, c.width, c.height).data.buffer);
      let h = 2166136261 >>> 0, varied = false;
      const first = data[0];
      for (let k = 0; k < data.length; k++) {
        const v = data[k];
        if (v !== first) varied = true;
        h = Math.imul(h ^ v, 16777619) >>> 0;
      }
      return {sig: `${c.width}x${c.height}:${h}`, shown: varied && first !== undefined};
    }
    const out = [...box.children].find(c => c.classList.contains('widget-output'));
    const imgs = out ? [...out.querySelectorAll('img')] : [];
    const ready = imgs.filter(i => i.complete && i.naturalWidth > 0);
    imgs.forEach(i => {
      if (i.dataset.labId === undefined) i.dataset.labId = String(window.__labImg = (window.__labImg || 0) + 1);
    });
    return {sig: ready.map(i => i.dataset.labId).join(','), shown: ready.length > 0};
  };
  const kernelIdle = () => {
    const w = window.__labNotebook;
    const k = w && w.sessionContext.session && w.sessionContext.session.kernel;
    return k && k.status === 'idle';
  };
  const start = sample();
  const state = {release: null, before: start.sig, sig: start.sig, changes: 0, first: null, last: null,
                 blankFrames: 0, frames: 0, message0: messageOf(), message: null, messageAt: null,
                 done: false, timedOut: false, shownBefore: start.shown};
  window.__labMove = state;
  if (!window.__labPointerUp) {
    window.__labPointerUp = true;
    window.addEventListener('pointerup', () => {
      const m = window.__labMove;
      if (m && m.release === null) m.release = performance.now();
    }, true);
  }
  const frame = (now) => {
    if (state.done) return;
    const s = sample();
    state.frames += 1;
    if (state.release !== null) {
      if (!s.shown) state.blankFrames += 1;
      if (s.sig !== state.sig) {
        state.sig = s.sig;
        state.changes += 1;
        state.last = now;
        if (state.first === null) state.first = now;
      }
      const msg = messageOf();
      if (msg !== state.message0 && state.messageAt === null) { state.messageAt = now; }
      state.message = msg;
      const since = now - (state.last === null ? state.release : state.last);
      if (kernelIdle() && state.changes > 0 && since > quietMs) state.done = true;
      if (now - state.release > timeoutMs) { state.done = true; state.timedOut = true; }
    }
    if (!state.done) requestAnimationFrame(frame);
  };
  requestAnimationFrame(frame);
  return {kind: contract ? 'contract' : 'legacy', shown: start.shown};
}"""


class LabBrowser:
    """Headless Chromium on one JupyterLab server; every request not to 127.0.0.1 is aborted and recorded.

    Parameters
    ----------
    server : LabServer
        A running server.
    viewport : tuple of int
        Width and height of the page, px.
    playwright : playwright.sync_api.Playwright, optional
        A running Playwright to launch Chromium with (one process holds only one of the sync API: the
        browser tests share theirs); by default one is started here and stopped on exit.
    """

    def __init__(self, server: LabServer, viewport=(1400, 1000), playwright=None):
        self.server = server
        self.viewport = viewport
        self._shared_pw = playwright
        self.requests: list[str] = []
        self.blocked: list[str] = []
        self.console_errors: list[str] = []
        self._pw = None
        self._browser = None
        self.page = None
        self.path = None
        """The notebook open now, run by :meth:`open_and_run` (None once its kernel is shut down)."""
        self.live_only = False
        """Whether that run ran only the cells the live widgets need (:func:`live_cells`)."""

    def __enter__(self) -> Self:
        try:
            self.start()
        except BaseException:
            self.stop()
            raise
        return self

    def __exit__(self, *exc) -> None:
        self.stop()

    def start(self) -> None:
        if not CHROMIUM.exists():
            raise FileNotFoundError(f"{CHROMIUM} is missing: install the Debian package `chromium` (`make chromium`)")
        from playwright.sync_api import sync_playwright

        self._pw = self._shared_pw or sync_playwright().start()
        self._browser = self._pw.chromium.launch(executable_path=str(CHROMIUM), headless=True, args=CHROMIUM_ARGS)
        context = self._browser.new_context(viewport={"width": self.viewport[0], "height": self.viewport[1]})
        context.route("**/*", self._route)
        self.page = context.new_page()
        self.page.on("request", lambda request: self.requests.append(request.url))
        self.page.on("websocket", lambda ws: self.requests.append(ws.url))
        self.page.on("console", lambda msg: self.console_errors.append(msg.text) if msg.type == "error" else None)
        self.page.goto(f"{self.server.url}/lab?token={self.server.token}&reset", timeout=120_000)
        self.page.wait_for_function(
            "() => window.jupyterapp && window.jupyterapp.shell && document.querySelector('.jp-LabShell')",
            timeout=120_000,
        )
        self.page.wait_for_function(
            "() => window.jupyterapp.commands.hasCommand('notebook:run-all-cells')", timeout=60_000
        )

    def _route(self, route) -> None:
        url = route.request.url
        if is_local(url):
            route.continue_()
        else:
            self.blocked.append(url)
            route.abort("blockedbyclient")

    def external_requests(self) -> list[str]:
        """Every URL the page tried to load that is not 127.0.0.1 (sorted, once each)."""
        return sorted({u for u in self.requests + self.blocked if not is_local(u)})

    def stop(self) -> None:
        try:
            if self._browser is not None:
                self._browser.close()
        finally:
            self._browser = None
            if self._pw is not None and self._pw is not self._shared_pw:
                self._pw.stop()
            self._pw = None

    # -- notebooks -----------------------------------------------------------------------------------------

    def kernel_state(self) -> dict:
        return self.page.evaluate(_JS_KERNEL_STATE)

    def open_and_run(self, path: str, timeout: float = 300.0, skip_media: bool = True,
                     live_only: bool = False) -> float:
        """Open ``path`` (relative to the server root), run its cells, wait until every cell has run and the
        kernel is idle. Returns the seconds it took; raises if a cell failed or the time ran out.

        With ``skip_media`` the cells that only render media for the static page (:func:`media_cells`:
        videos and precomputed static sliders, which the book build executes and the site's tests check)
        are not run, and the others run one by one in order; without, the notebook runs whole
        (``notebook:run-all-cells``). With ``live_only`` only the cells the live widgets need run
        (:func:`live_cells`), one by one in order."""
        page = self.page
        self.shutdown_kernel()  # the notebook opened before, if any
        cells = json.loads((self.server.root_dir / path).read_text(encoding="utf-8"))["cells"]
        if live_only:
            keep = set(live_cells(cells))
            skip = [i for i, c in enumerate(cells) if c["cell_type"] == "code" and i not in keep]
        else:
            skip = media_cells(cells) if skip_media else []
        page.evaluate(_JS_NOTEBOOK_READY, path)
        try:
            page.wait_for_function(
                "() => { const w = window.__labNotebook; const k = w && w.sessionContext.session"
                " && w.sessionContext.session.kernel; return k && k.status === 'idle'; }",
                timeout=120_000,
            )
        except Exception as exc:
            raise TimeoutError(
                f"{path}: the kernel did not start: {self.kernel_state()}, dialogs: "
                f"{page.locator('.jp-Dialog').all_inner_texts()}"
            ) from exc
        t0 = time.monotonic()
        if skip:
            page.evaluate(_JS_RUN_EXCEPT, skip)
        else:
            page.evaluate(
                "() => { window.__labSkip = []; window.jupyterapp.shell.activateById(window.__labNotebook.id);"
                " window.jupyterapp.commands.execute('notebook:run-all-cells'); }"
            )
        idle_since = None
        while True:
            state = self.kernel_state()
            if state["errors"]:
                raise RuntimeError(f"{path}: " + "; ".join(state["errors"]))
            if state["status"] == "idle" and state["pending"] == 0:
                idle_since = idle_since or time.monotonic()
                if time.monotonic() - idle_since > 1.0:  # widget views render after the last reply
                    break
            else:
                idle_since = None
            if time.monotonic() - t0 > timeout:
                raise TimeoutError(f"{path}: cells still running after {timeout:g} s ({state})")
            time.sleep(0.25)
        self.path = path
        self.live_only = live_only
        return time.monotonic() - t0

    def run_once(self, path: str, timeout: float = 300.0, live_only: bool = False) -> None:
        """Make ``path`` the open notebook, run: :meth:`open_and_run` (all but the media cells, or with
        ``live_only`` what the live widgets need), unless it is the notebook open now (run by an earlier
        caller that left its kernel running) and that run covered this one's cells: they are not run again."""
        if self.path != path or (self.live_only and not live_only):
            self.open_and_run(path, timeout=timeout, live_only=live_only)

    def view(self, path: str, script: str, timeout: float = 120.0):
        """Open ``path`` beside the open notebook, wait until all its markdown cells are rendered, evaluate
        ``script`` (a JavaScript function of the notebook widget) on it, close it, and return the result.
        Nothing is run (its kernel is shut down unused); the open notebook and its kernel stay as they were.
        """
        page = self.page
        page.evaluate(
            """async (path) => {
              const app = window.jupyterapp;
              const w = await app.commands.execute('docmanager:open', {path, factory: 'Notebook',
                                                                      options: {mode: 'split-right'}});
              await w.context.ready;
              app.shell.activateById(w.id);
              window.__labView = w; }""",
            path,
        )
        try:
            page.wait_for_function(
                """() => { const w = window.__labView;
                  const md = w.content.widgets.filter(c => c.model.type === 'markdown');
                  return md.length > 0
                    && md.every(c => c.rendered && c.node.querySelector('.jp-InputArea .myst')); }""",
                timeout=timeout * 1000,
            )
            return page.evaluate(f"() => ({script})(window.__labView)")
        finally:
            page.evaluate(
                """async () => { const w = window.__labView;
                    window.__labView = null;
                    if (!w) return;
                    await w.sessionContext.shutdown();
                    w.context.model.dirty = false;
                    w.dispose();
                    if (window.__labNotebook) window.jupyterapp.shell.activateById(window.__labNotebook.id); }"""
            )

    def shutdown_kernel(self) -> None:
        """Shut down the kernel of the open notebook and close it unsaved (frees the CPU for the next one)."""
        self.path = None
        self.page.evaluate(
            """async () => { const w = window.__labNotebook;
                window.__labNotebook = null;
                if (!w) return;
                await w.sessionContext.shutdown();
                w.context.model.dirty = false;  // close without the 'save your work?' dialog
                w.dispose(); }"""
        )

    def live_widgets(self) -> list[dict]:
        """The live widgets of the page: ``index``, ``kind`` (contract or legacy), ``cell``, ``sliders``."""
        return self.page.evaluate(_JS_DISCOVER)

    def wait_for_figures(self, timeout: float = 60.0) -> None:
        """Wait until every live widget shows a figure (a canvas with content or a decoded image)."""
        deadline = time.monotonic() + timeout
        while True:
            widgets = self.live_widgets()
            shown = [self.page.evaluate(_JS_ARM + "", [w["index"], QUIET_MS, 1])["shown"] for w in widgets]
            self.page.evaluate("() => { if (window.__labMove) window.__labMove.done = true; }")
            if all(shown):
                return
            if time.monotonic() > deadline:
                missing = [w["index"] for w, s in zip(widgets, shown, strict=True) if not s]
                raise TimeoutError(
                    f"live widgets {missing} show no figure after {timeout:g} s; last console errors: "
                    f"{self.console_errors[-3:]}"
                )
            time.sleep(0.5)

    # -- moves -----------------------------------------------------------------------------------------------

    def _slider(self, widget: int, slider: int):
        return self.page.locator(f'[data-lab-live="{widget}"] .widget-slider').nth(slider)

    def handle_position(self, widget: int, slider: int) -> float:
        """Where the slider's handle sits on its track, 0 (left) to 1 (right)."""
        s = self._slider(widget, slider)
        s.scroll_into_view_if_needed()
        track = s.locator(".noUi-target").bounding_box()
        handle = s.locator(".noUi-handle").bounding_box()
        return (handle["x"] + handle["width"] / 2 - track["x"]) / track["width"]

    def move(self, widget: int, slider: int, fraction: float, timeout_ms: float = 20_000) -> dict:
        """Drag the handle of slider ``slider`` of live widget ``widget`` by ``fraction`` of its track (signed),
        release it, and wait until the figure has settled.

        Returns a dict: ``latency_ms`` (release to the frame showing the last change of the figure),
        ``first_ms`` (release to the first change), ``changes``, ``blank_frames`` (frames without a figure
        after the release), ``frames``, ``message`` (text of the message element after the move, contract
        widgets only), ``message_ms``, ``timed_out``.
        """
        dialogs = self.page.locator(".jp-Dialog").all_inner_texts()
        if dialogs:
            raise RuntimeError(f"a dialog covers the page: {dialogs}")
        s = self._slider(widget, slider)
        s.scroll_into_view_if_needed()
        track = s.locator(".noUi-target").bounding_box()
        handle = s.locator(".noUi-handle").bounding_box()
        x0 = handle["x"] + handle["width"] / 2
        y0 = handle["y"] + handle["height"] / 2
        x1 = min(max(x0 + fraction * track["width"], track["x"] + 1), track["x"] + track["width"] - 1)
        page = self.page
        page.evaluate(_JS_ARM, [widget, QUIET_MS, timeout_ms])
        page.mouse.move(x0, y0)
        page.mouse.down()
        page.mouse.move(x1, y0, steps=4)
        page.mouse.up()
        page.wait_for_function(
            "() => window.__labMove && window.__labMove.done", timeout=timeout_ms + 10_000, polling=100
        )
        st = page.evaluate("() => window.__labMove")
        if st["release"] is None:
            raise RuntimeError(f"widget {widget} slider {slider}: the release was not seen")

        def since(t):
            return None if t is None else t - st["release"]

        return {
            "latency_ms": since(st["last"]),
            "first_ms": since(st["first"]),
            "changes": st["changes"],
            "blank_frames": st["blankFrames"],
            "frames": st["frames"],
            "message": st["message"],
            "message_ms": since(st["messageAt"]),
            "timed_out": st["timedOut"],
        }


MEDIA_CALL = re.compile(r"(?:^|\.)(?:animate_\w+|\w+_animation|\w+_slider)$")
"""A function that renders media for the static page: a video (``animate_*``, ``*_animation``) or a
precomputed static slider (``*_slider``; the live widgets are ``*_live``)."""


def media_cells(cells: list[dict]) -> list[int]:
    """Indices (among all ``cells`` of a notebook's JSON) of the code cells that only render media for the
    static page: a cell whose code is one call of a :data:`MEDIA_CALL` function, with no assignment, so
    that not running it changes nothing the later cells see (``tests/test_notebook_conventions.py`` keeps
    every such call alone in its cell)."""
    out = []
    for i, cell in enumerate(cells):
        if cell["cell_type"] != "code":
            continue
        try:
            body = ast.parse("".join(cell["source"])).body
        except SyntaxError:
            continue
        if len(body) == 1 and isinstance(body[0], ast.Expr) and isinstance(body[0].value, ast.Call) \
                and MEDIA_CALL.search(ast.unparse(body[0].value.func)):
            out.append(i)
    return out


LIVE_TAG = "skip-execution"
"""The tag of a live cell: a cell that shows a live widget, which the book build does not run
(``tests/test_notebook_conventions.py``)."""


def _bound_and_read(source: str):
    """Names a cell's code binds and names it reads; ``None`` when it is not plain Python (a magic)."""
    try:
        tree = ast.parse(source)
    except SyntaxError:
        return None
    bound, read = set(), set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Name):
            (bound if isinstance(node.ctx, (ast.Store, ast.Del)) else read).add(node.id)
        elif isinstance(node, (ast.Import, ast.ImportFrom)):
            bound.update((a.asname or a.name).split(".")[0] for a in node.names)
        elif isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
            bound.add(node.name)
    return bound, read


def live_cells(cells: list[dict]) -> list[int]:
    """Indices (among all ``cells`` of a notebook's JSON) of the code cells its live widgets need, in order:
    the first code cell (the imports and ``warm_up()``), every live cell (tag :data:`LIVE_TAG`), and, for
    every name one of these reads, the last cell before it that binds the name, and so on for what that
    cell reads. A cell that is not plain Python (a magic) runs whenever it comes before a needed one.

    So the repaint and drag tests run a notebook's widgets without the figures, tables and sweeps of its
    text, which the book build runs (and fails on) already.
    """
    code = [i for i, c in enumerate(cells) if c["cell_type"] == "code"]
    info = {i: _bound_and_read("".join(cells[i]["source"])) for i in code}
    need = set(code[:1]) | {i for i in code if LIVE_TAG in cells[i].get("metadata", {}).get("tags", [])}
    todo = sorted(need)
    while todo:
        i = todo.pop()
        names = info[i][1] if info[i] else set()
        for name in names:
            for j in reversed([j for j in code if j < i]):
                if info[j] is not None and name in info[j][0]:
                    if j not in need:
                        need.add(j)
                        todo.append(j)
                    break
    last = max(need) if need else -1
    need |= {i for i in code if info[i] is None and i < last}
    return sorted(need)


def notebook_paths(root_dir=ROOT) -> list[str]:
    """The notebooks under ``notebooks/`` of ``root_dir``, relative to it, sorted."""
    root = Path(root_dir)
    return sorted(p.relative_to(root).as_posix() for p in (root / "notebooks").glob("*.ipynb"))


def lab_url(server: LabServer, path: str) -> str:
    """The URL that opens ``path`` in the server's JupyterLab, token included."""
    return f"{server.url}/lab/tree/{quote(path)}?token={server.token}"


# -- canvas pixels and full redraws (the drag tests' ghost check) ------------------------------------------------

_JS_CANVAS_PNG = """(selector) => {
  const fig = window.__labNotebook.node.querySelector(selector);
  if (!fig) return null;
  const all = [...fig.querySelectorAll('canvas')].filter(c => c.width > 0 && c.height > 0);
  if (!all.length) return null;
  const c = all.reduce((a, b) => (b.width * b.height > a.width * a.height ? b : a));
  return c.toDataURL('image/png');
}"""

_JS_KERNEL_RUN = """async (code) => {
  const kernel = window.__labNotebook.sessionContext.session.kernel;
  const future = kernel.requestExecute({code, silent: false, store_history: false, allow_stdin: false});
  let out = '', error = null;
  future.onIOPub = msg => {
    const kind = msg.header.msg_type;
    if (kind === 'stream') out += msg.content.text;
    else if (kind === 'error') error = `${msg.content.ename}: ${msg.content.evalue}`;
  };
  const reply = await future.done;
  return {out, error, status: reply.content.status};
}"""

_PY_FULL_DRAW = """
def _lab_full_draw(canvas):
    import base64 as _b64, io as _io
    import numpy as _np
    from PIL import Image as _Image
    canvas._force_full = True  # what the browser's 'refresh' message sets: the next image is whole
    canvas.draw()
    buff = canvas._last_buff
    png = _io.BytesIO()
    _Image.fromarray(buff.view(_np.uint8).reshape((*buff.shape, 4))).save(png, format='png')
    print(_b64.b64encode(png.getvalue()).decode('ascii'))
_lab_full_draw({select})
del _lab_full_draw
"""


def _decode_png(data: bytes):
    import io

    import numpy as np
    from PIL import Image

    return np.asarray(Image.open(io.BytesIO(data)).convert("RGBA"))


def canvas_pixels(browser: LabBrowser, selector: str):
    """The RGBA pixels, ``(height, width, 4)`` uint8, of the figure canvas inside the element ``selector`` of the
    open notebook (the largest canvas there: ipympl's image canvas, not its rubber-band layer)."""
    import base64

    url = browser.page.evaluate(_JS_CANVAS_PNG, selector)
    if not url:
        raise RuntimeError(f"no canvas with content under {selector!r}")
    return _decode_png(base64.b64decode(url.split(",", 1)[1]))


def kernel_run(browser: LabBrowser, code: str) -> str:
    """Run ``code`` in the open notebook's kernel (not in a cell: nothing is added to the notebook) and return
    what it printed; raises if it failed."""
    reply = browser.page.evaluate(_JS_KERNEL_RUN, code)
    if reply["error"] or reply["status"] != "ok":
        raise RuntimeError(f"kernel code failed ({reply['status']}): {reply['error']}\n{code}")
    return reply["out"]


def kernel_full_draw(browser: LabBrowser, select: str):
    """Draw the ipympl canvas that the Python expression ``select`` names in full (``draw()``, not a blit) and
    send it to the browser whole (not as a difference image); returns the pixels the kernel drew,
    ``(height, width, 4)`` uint8."""
    import base64

    out = kernel_run(browser, _PY_FULL_DRAW.format(select=select))
    return _decode_png(base64.b64decode(out.strip()))


def wait_canvas_quiet(browser: LabBrowser, selector: str, quiet_s: float = 1.5, timeout: float = 30.0):
    """The canvas pixels under ``selector`` once they have not changed for ``quiet_s`` s (polled every 0.25 s)."""
    import numpy as np

    deadline = time.monotonic() + timeout
    last, since = canvas_pixels(browser, selector), time.monotonic()
    while time.monotonic() < deadline:
        time.sleep(0.25)
        now = canvas_pixels(browser, selector)
        if now.shape != last.shape or not np.array_equal(now, last):
            last, since = now, time.monotonic()
        elif time.monotonic() - since >= quiet_s:
            return now
    raise TimeoutError(f"the canvas under {selector!r} kept changing for {timeout:g} s")


def save_pixels(pixels, path) -> None:
    """Write ``(height, width, 4)`` uint8 pixels to the PNG file ``path`` (to look at a failed comparison)."""
    from PIL import Image

    Image.fromarray(pixels).save(path)


def ghost_pixels(shown, drawn, level: int = 2):
    """Pixels where the browser's canvas ``shown`` differs from the kernel's full draw ``drawn`` by more than
    ``level`` (of 255) in some channel: a count, and the bounding box ``(x0, y0, x1, y1)`` of them or None."""
    import numpy as np

    if shown.shape != drawn.shape:
        raise AssertionError(f"canvas {shown.shape} and full draw {drawn.shape} differ in size")
    bad = (np.abs(shown.astype(int) - drawn.astype(int)) > level).any(axis=2)
    ys, xs = np.nonzero(bad)
    box = None if not len(xs) else (int(xs.min()), int(ys.min()), int(xs.max()), int(ys.max()))
    return int(bad.sum()), box


def block_page(browser: LabBrowser, ms: float) -> None:
    """Keep the page's main thread busy for ``ms`` milliseconds, as a page busy laying out or painting does: the
    kernel's messages (a drag's images, every 40 ms) wait and are then handled one right after another."""
    browser.page.evaluate("(ms) => { const end = performance.now() + ms; while (performance.now() < end) {} }", ms)
