"""Copy the browser assets the book needs from ``node_modules`` into ``book/_vendor``.

The book must work with no network: the ipywidgets HTML manager (which renders
widget views on the static pages) and MathJax 3 (which typesets the equations)
are installed from the pinned ``package.json`` / ``package-lock.json`` with
``npm ci`` and copied here.  ``_config.yml`` lists ``book/_vendor`` in Sphinx's
``html_extra_path``, so its content lands at the root of the built site::

    _build/html/assets/html-manager/embed.js       (+ the font files it loads)
    _build/html/assets/mathjax/tex-chtml.js        (+ input, output, ui, a11y, sre)
    _build/html/assets/mathjax-hub-shim.js         (written here, see MATHJAX_HUB_SHIM)

Usage (from the repository root, after ``npm ci``)::

    python book/vendor.py

Only the standard library is used.  The script exits non-zero with a message
if an expected file is missing (e.g. ``npm ci`` was not run).
"""

from __future__ import annotations

import shutil
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
NODE_MODULES = ROOT / "node_modules"
DEST = Path(__file__).resolve().parent / "_vendor" / "assets"

# (source relative to node_modules, destination relative to DEST).
# A directory is copied whole; a file is copied alone.
HTML_MANAGER = "@jupyter-widgets/html-manager/dist"
MATHJAX = "mathjax/es5"
ITEMS: list[tuple[str, str]] = [
    # The standalone widget manager bundle.  It includes @jupyter-widgets/base,
    # controls and output, needs no AMD loader (no require.js) and finds the
    # font files it references next to itself (webpack "auto" public path).
    (f"{HTML_MANAGER}/embed.js", "html-manager/embed.js"),
    (f"{HTML_MANAGER}/embed.js.LICENSE.txt", "html-manager/embed.js.LICENSE.txt"),
    # MathJax 3: the combined TeX + CommonHTML component, and the folders it
    # loads lazily at run time (TeX extensions, CHTML fonts, menu, a11y, speech).
    (f"{MATHJAX}/tex-chtml.js", "mathjax/tex-chtml.js"),
    (f"{MATHJAX}/input", "mathjax/input"),
    (f"{MATHJAX}/output", "mathjax/output"),
    (f"{MATHJAX}/ui", "mathjax/ui"),
    (f"{MATHJAX}/a11y", "mathjax/a11y"),
    (f"{MATHJAX}/sre", "mathjax/sre"),
    ("mathjax/LICENSE", "mathjax/LICENSE"),
]
# embed.js (html-manager 1.0.x) typesets widget descriptions with MathJax 2's API,
# ``MathJax.Hub.Queue(["Typeset", MathJax.Hub, element])``, whenever ``window.MathJax``
# exists. The site loads MathJax 3, which has no ``Hub``: every widget page threw
# "Cannot read properties of undefined (reading 'Queue')". This shim, loaded before
# embed.js, gives whatever object is (or later becomes) ``window.MathJax`` a ``Hub``
# whose ``Queue`` typesets the element with MathJax 3 once MathJax 3 has started.
# Before MathJax 3 is ready there is nothing to do: its start-up typesets the page.
MATHJAX_HUB_SHIM = """\
/* MathJax 2 -> 3 bridge for the ipywidgets HTML manager (written by book/vendor.py). */
(function () {
  "use strict";
  function typeset(element) {
    var mj = window.MathJax;
    if (!mj || !mj.startup || !mj.startup.promise || typeof mj.typesetPromise !== "function") {
      return;
    }
    mj.startup.promise
      .then(function () { return mj.typesetPromise(element ? [element] : undefined); })
      .catch(function (err) { console.warn("MathJax typeset of a widget failed:", err); });
  }
  var hub = {
    Queue: function () {
      for (var i = 0; i < arguments.length; i++) {
        var job = arguments[i];
        if (Array.isArray(job) && job[0] === "Typeset") { typeset(job[2]); }
        else if (typeof job === "function") { job(); }
      }
    }
  };
  function withHub(mj) {
    if (mj && typeof mj === "object" && !Object.prototype.hasOwnProperty.call(mj, "Hub")) {
      Object.defineProperty(mj, "Hub", { value: hub, enumerable: false, configurable: true });
    }
    return mj;
  }
  var current = withHub(window.MathJax);
  Object.defineProperty(window, "MathJax", {
    configurable: true,
    enumerable: true,
    get: function () { return current; },
    set: function (value) { current = withHub(value); }
  });
})();
"""

# Font files of the widget bundle (Font Awesome, used by buttons and icons).
FONT_SUFFIXES = (".woff2", ".woff", ".ttf", ".eot", ".svg")


def _copy(src: Path, dst: Path) -> None:
    if not src.exists():
        sys.exit(f"vendor.py: missing {src} (run `npm ci` at the repository root first)")
    dst.parent.mkdir(parents=True, exist_ok=True)
    if src.is_dir():
        shutil.copytree(src, dst)
    else:
        shutil.copy2(src, dst)


def main() -> int:
    if DEST.exists():
        shutil.rmtree(DEST)
    for src, dst in ITEMS:
        _copy(NODE_MODULES / src, DEST / dst)
    (DEST / "mathjax-hub-shim.js").write_text(MATHJAX_HUB_SHIM, encoding="utf-8")
    fonts = [p for p in (NODE_MODULES / HTML_MANAGER).iterdir() if p.suffix in FONT_SUFFIXES]
    for font in fonts:
        _copy(font, DEST / "html-manager" / font.name)
    n_files = sum(1 for p in DEST.rglob("*") if p.is_file())
    print(f"vendor.py: copied {n_files} files into {DEST.relative_to(ROOT)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
