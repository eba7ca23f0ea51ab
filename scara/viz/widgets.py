"""Widgets for the notebooks: live figures in Jupyter and precomputed sliders for the static book.

* :func:`static_slider` draws one figure per slider value ahead of time and stacks the images in an
  ipywidgets ``Stack`` whose ``selected_index`` is linked in the browser (``jslink``) to the slider's
  ``index``. The link lives in the page's JavaScript, so the slider keeps working on the static HTML
  page with no kernel behind it. Its outer container has the CSS class ``scara-static``.
* :func:`live_figure` is the one live-figure helper (it needs a kernel): an ``ipympl`` canvas made
  once, whose artists are updated in place on every change of the controls. Outer container
  ``scara-live``, canvas ``scara-live-figure``, message line ``scara-live-message``.

How a live figure stays fast. The figure is a plain ``matplotlib.figure.Figure`` given its own
ipympl ``Canvas`` (no ``pyplot``, so the global backend stays inline). A change records the latest
values; if no run is in progress, one starts: ``compute`` runs in a worker thread while the kernel's
event loop goes on receiving widget messages, which only overwrite the recorded values. When the
run ends, its result updates the artists (``update``) and the figure is repainted (the layout is
computed once, when the figure is made, and kept): when every axes kept its limits, only the changing
artists are redrawn over the saved frame and the image sent at once (:class:`~scara.viz.blitting.Blitter`),
otherwise ``draw_idle`` asks the browser for a new full image. If the values moved meanwhile exactly
one more run follows with the latest ones. With no
running event loop (a script, a test) each change runs at once. A failure of ``compute`` (our
:class:`~scara.errors.ScaraValueError`, a diverged simulation) goes to the message line; the figure keeps
the last good result.
"""

import itertools
import threading

from ..errors import ScaraValueError
from .blitting import Blitter

__all__ = ["static_slider", "figure_png", "live_figure", "LiveFigure"]

_NUMBERS = itertools.count(10_000)  # figure numbers outside pyplot's, for ipympl's manager


def figure_png(fig, dpi=None):
    """PNG bytes of a matplotlib figure at twice the pixel density, with its text metadata; the figure
    is then closed.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
    dpi : int, optional
        CSS pixels per inch the image is meant to be shown at (default :data:`scara.viz.style.DPI`); the
        PNG holds :data:`scara.viz.style.PIXEL_RATIO` times as many pixels each way
        (:func:`scara.viz.style.save_png`).

    Returns
    -------
    bytes
        The PNG image, with the text chunks :data:`~scara.viz.style.MIN_FONT_KEY` and
        :data:`~scara.viz.style.DPI_KEY`.
    """
    import matplotlib.pyplot as plt

    from . import style

    data = style.save_png(fig, dpi=dpi or style.DPI)
    plt.close(fig)
    return data


def _frame(data):
    """An ``Image`` widget showing a :func:`figure_png` image at its CSS size (width: pixels over the ratio)."""
    import ipywidgets as widgets

    from . import style

    width, _ = style.png_size(data)
    return widgets.Image(value=data, format="png", width=f"{width / style.PIXEL_RATIO:g}")


def static_slider(values, draw, description="", fmt="{:.3g}", dpi=None, initial=0):
    """A slider over precomputed figures that works on a static page.

    Parameters
    ----------
    values : sequence
        The slider's values (numbers or labels), at least 2; one figure is drawn for each.
    draw : callable
        ``draw(value) -> matplotlib.figure.Figure``.
    description : str
        Label shown before the slider.
    fmt : str
        Format of each value's label on the slider.
    dpi : int, optional
        CSS pixels per inch of the images on the page (default :data:`scara.viz.style.DPI`); each holds
        twice the pixels each way (:func:`figure_png`) and is shown at that CSS width.
    initial : int
        Index of the value shown first.

    Returns
    -------
    ipywidgets.VBox
        ``children == (slider, stack)``: a ``SelectionSlider`` and a ``Stack`` of ``Image`` widgets
        (their ``width`` the CSS width, half the PNG's); CSS class ``scara-static``.

    Raises
    ------
    scara.errors.ScaraValueError
        If ``values`` holds fewer than 2 entries, ``initial`` is not an index into it, or ``fmt`` gives
        duplicate labels.
    """
    import ipywidgets as widgets

    from . import style

    values = list(values)
    if len(values) < 2:
        raise ScaraValueError(f"values must hold at least 2 entries for a slider, got {len(values)}")
    if not 0 <= initial < len(values):
        raise ScaraValueError(f"initial must be an index into values (0..{len(values) - 1}), got {initial!r}")
    labels = [fmt.format(v) if not isinstance(v, str) else v for v in values]
    if len(set(labels)) != len(labels):
        raise ScaraValueError(f"fmt {fmt!r} gives duplicate slider labels {labels}: use more digits")
    images = [_frame(figure_png(draw(v), dpi=dpi)) for v in values]
    stack = widgets.Stack(images, selected_index=initial)
    slider = widgets.SelectionSlider(
        options=labels, index=initial, description=description, continuous_update=True,
        style=style.SLIDER_STYLE, layout=widgets.Layout(width=style.STATIC_SLIDER_WIDTH),
    )
    widgets.jslink((slider, "index"), (stack, "selected_index"))
    box = widgets.VBox([slider, stack])
    box.add_class("scara-static")
    return box


def _ipympl():
    """ipympl's ``backend_nbagg`` module, imported without switching matplotlib's backend.

    The ``ipympl`` package's ``__init__`` calls ``matplotlib.use("module://ipympl.backend_nbagg")``
    when matplotlib is already imported; it is imported here with matplotlib out of sight for that
    moment, so the notebook's backend (inline) stays what it was.
    """
    import sys

    if "ipympl" not in sys.modules:
        hidden = {k: sys.modules.pop(k) for k in [k for k in sys.modules if k == "matplotlib"]}
        try:
            import ipympl  # noqa: F401
        finally:
            sys.modules.update(hidden)
    from ipympl import backend_nbagg

    return backend_nbagg


def _canvas(fig):
    """An ipympl canvas for ``fig`` without switching matplotlib's backend (no pyplot registration).

    Nothing may draw into the canvas (``canvas.draw()``, which sends an image) before the browser's model
    has sent its ``initialized`` message. Until then ipympl 0.10's ``Canvas.send_binary`` (while
    ``syncing_data_url``) sends the raw RGBA buffer, not the PNG, as the image: the browser's image goes
    to the 'broken' state, the ``drawImage`` in its ``_size`` and ``resize`` handlers throws, and the
    canvas is never sized (0x0). A pyplot figure does not meet this because pyplot only calls
    ``draw_idle``; here the first image is the one the browser asks for (``refresh`` -> ``draw``), and
    every later one follows a ``draw_idle``.
    """
    nbagg = _ipympl()
    Canvas, FigureManager = nbagg.Canvas, nbagg.FigureManager

    canvas = Canvas(fig)  # sets fig.canvas
    FigureManager(canvas, next(_NUMBERS))  # the canvas's messages go through its manager
    canvas.toolbar_visible = False
    canvas.header_visible = False
    canvas.footer_visible = False
    canvas.resizable = False
    canvas.add_class("scara-live-figure")
    return canvas


def _event_loop():
    import asyncio

    try:
        return asyncio.get_running_loop()
    except RuntimeError:
        return None


class LiveFigure:
    """The state behind :func:`live_figure`: controls, canvas, message and the coalescing runner.

    Parameters
    ----------
    compute, draw, update : callable
        As in :func:`live_figure`.
    controls : dict
        Name -> ipywidgets control.
    applies : dict, optional
        Name -> ``callable(values) -> bool`` enabling the control.
    figsize : (float, float), optional
        Inches.
    title : str, optional
        Figure title.
    threaded : bool
        Run ``compute`` in a worker thread when an event loop runs.

    Attributes
    ----------
    widget : ipywidgets.VBox
        What the notebook shows (class ``scara-live``).
    figure : matplotlib.figure.Figure
    canvas : ipympl.backend_nbagg.Canvas
    message : ipywidgets.HTML
    controls : dict
    blitter : scara.viz.blitting.Blitter
        Repaints the figure (:meth:`refresh`).
    artists : object
        What ``draw`` returned, handed to ``update``.
    runs : int
        Number of completed runs of ``compute`` (the initial one included).
    """

    def __init__(self, compute, draw, update, controls, applies=None, figsize=None, title=None, threaded=True):
        import ipywidgets as widgets
        from matplotlib.figure import Figure

        from . import style

        if not controls:
            raise ScaraValueError("controls must hold at least one ipywidgets control")
        unknown = set(applies or {}) - set(controls)
        if unknown:
            raise ScaraValueError(f"applies names controls that do not exist: {sorted(unknown)}")
        self._compute, self._update = compute, update
        self.controls = dict(controls)
        self._applies = dict(applies or {})
        self._threaded = threaded
        self._lock = threading.Lock()
        self._latest = None
        self._busy = False
        self.runs = 0
        self.figure = Figure(figsize=figsize or style.LIVE_FIGSIZE, dpi=style.LIVE_DPI, layout="constrained")
        if title:
            self.figure.suptitle(title, fontsize=style.FONT)
        self.canvas = _canvas(self.figure)
        self.message = widgets.HTML(value="")
        self.message.add_class("scara-live-message")
        for c in self.controls.values():
            if hasattr(c, "continuous_update"):
                c.continuous_update = False
        values = self.values()
        self._set_enabled(values)
        result, error = self._safe_compute(values)
        if error is not None and result is None:
            raise ScaraValueError(f"the initial values must give a figure: {error}")
        self.artists = draw(self.figure, result)
        # Lay out once (constrained), then keep that layout: redraws skip it. Not ``canvas.draw()``: that
        # would send an image before the browser's model is initialized (see :func:`_canvas`).
        self.figure.draw_without_rendering()
        self.figure.set_layout_engine("none")
        self.blitter = Blitter(self.figure)
        self._say(error)
        self.runs = 1
        self.canvas.draw_idle()
        row = widgets.HBox(list(self.controls.values()), layout=widgets.Layout(flex_flow="row wrap"))
        self.widget = widgets.VBox([row, self.message, self.canvas])
        self.widget.add_class("scara-live")
        for c in self.controls.values():
            c.observe(self._changed, names="value")

    def values(self):
        """The controls' current values, by name.

        Returns
        -------
        dict
        """
        return {name: c.value for name, c in self.controls.items()}

    def refresh(self):
        """Repaint after artists changed in place (a blit when no axes changed its frame, else a full draw).

        Returns
        -------
        bool
            True if it blitted.
        """
        return self.blitter.refresh()

    def _set_enabled(self, values):
        for name, rule in self._applies.items():
            self.controls[name].disabled = not bool(rule(values))

    def _safe_compute(self, values):
        """``(result, message)``: a failure becomes a message; a partial result may come with one."""
        try:
            out = self._compute(**values)
        except ScaraValueError as exc:
            return None, str(exc)
        if isinstance(out, tuple) and len(out) == 2 and (out[1] is None or isinstance(out[1], str)):
            return out
        return out, None

    def _say(self, text):
        import html

        self.message.value = "" if not text else f"<span>{html.escape(text)}</span>"

    def _changed(self, change):
        values = self.values()
        self._set_enabled(values)
        with self._lock:
            self._latest = values
            if self._busy:
                return  # recorded: the run in progress starts one more with these values
            self._busy = True
        self._start(values)

    def _start(self, values):
        loop = _event_loop() if self._threaded else None
        if loop is None:
            self._finish(values, lambda: self._safe_compute(values))
            return
        future = loop.run_in_executor(None, self._safe_compute, values)
        future.add_done_callback(lambda f: self._finish(values, f.result))

    def _finish(self, values, outcome):
        """Apply a run's outcome, then start the next run if the values moved meanwhile.

        ``outcome()`` returns ``(result, message)``; any other failure (a bug, not bad input) is shown
        as a message too, so the widget never stays busy.
        """
        try:
            result, error = outcome()
            if result is not None:
                self._update(self.artists, result)
        except Exception as exc:  # the message line is where the reader sees it
            error = f"{type(exc).__name__}: {exc}"
        self._say(error)
        self.runs += 1
        self.refresh()
        with self._lock:
            latest = self._latest
            if latest == values:
                self._busy = False
                return
        self._start(latest)


def live_figure(compute, draw, update, controls, *, applies=None, figsize=None, title=None, threaded=True):
    """A live figure: controls whose changes re-run ``compute`` and update a figure in place (needs a kernel).

    Parameters
    ----------
    compute : callable
        ``compute(**values) -> result`` with the controls' values by name. It may raise a
        :class:`scara.errors.ScaraValueError` (its message is shown, the figure keeps the last result), or
        return ``(result, message)`` with ``message`` a string or ``None`` (e.g. the partial result of
        a diverged run and the time it diverged).
    draw : callable
        ``draw(fig, result) -> artists``, once, on the initial values; ``fig`` is a
        ``matplotlib.figure.Figure`` of ``figsize`` inches.
    update : callable
        ``update(artists, result) -> None``: sets line data, collections, texts and limits in place.
    controls : dict
        Name -> ipywidgets control (``continuous_update`` is set to ``False``: they fire on release).
    applies : dict, optional
        Name -> ``callable(values) -> bool``; the control is disabled when it returns ``False``.
    figsize : (float, float), optional
        Inches (default :data:`scara.viz.style.LIVE_FIGSIZE`).
    title : str, optional
        Figure title.
    threaded : bool
        Run ``compute`` in a worker thread when an event loop runs (a kernel), so that the moves made
        meanwhile coalesce; ``False`` runs every change at once.

    Returns
    -------
    ipywidgets.VBox
        Class ``scara-live``; attributes ``figure``, ``message``, ``controls`` and ``live`` (the
        :class:`LiveFigure`).
    """
    live = LiveFigure(compute, draw, update, controls, applies, figsize, title, threaded)
    box = live.widget
    box.figure, box.message, box.controls, box.live = live.figure, live.message, live.controls, live
    return box
