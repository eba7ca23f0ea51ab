"""Repaint a live figure by redrawing only what changes (blitting), when its axes stay the same.

Most of the cost of redrawing a small matplotlib figure is not its curves but its frame: tick labels,
axis labels and legends are laid out and rasterised again on every ``draw``. When a live figure's
update changes only line data, collections and texts while every axes keeps its view limits, the
frame of the new image is the frame of the old one. :class:`Blitter` keeps that frame as a background
and, on such an update, restores it and draws the changing artists over it (matplotlib's blitting:
``copy_from_bbox``, ``restore_region``, ``Axes.draw_artist``). On an ipympl canvas ``blit`` then sends
the difference image at once, without the round trip through the browser that ``draw_idle`` makes.

Which artists change: every line, collection, patch, image and text of each axes, its titles and
legend, and the figure's own texts and legends other than its title; the axes frame, grid, ticks and
labels are the background. These artists are marked ``animated`` (those an update adds, when it is
repainted): a full ``draw`` (the browser's first request, a resize, or an update that changed
limits, scales or labels) skips them, and the ``draw_event`` handler then saves the background and
draws them on top, so every image shows the whole figure. Figures with 3-D axes are always drawn
in full (their artists are ordered by depth at draw time).

The difference from a full draw is only the stacking order with the frame: the changing artists are
drawn over the ticks and spines instead of under them (``tests/test_viz_widgets.py`` compares the two
images).

Every blit is sent to the browser as a whole image, never as a difference image. A webagg canvas
(ipympl's) sends, by default, only the pixels that changed since the image it sent last, and the
browser paints them over what it shows; but the browser decodes each image asynchronously and a new
one replaces the one still decoding (ipympl 0.10 sets the same ``Image``'s ``src`` again), so under
load, when a drag's timer blits every 40 ms, some difference images are never painted. The kernel's
record of what the browser shows is then wrong for good: an arm, a hand's dot or a title painted by a
lost image's predecessor stays on the canvas (a ghost) through every later blit, until a full image.
A whole image that is dropped is replaced by the next one, which is complete. It costs little: the PNG
of the whole figure is encoded either way (measured: 27 ms against 23 ms for a 480 x 422 px figure on
the book's machine, with a loaded CPU). ``tests/browser/test_lab_force.py`` and
``test_lab_potentials.py`` compare the canvas after a drag with a full draw.

A figure is repainted from more than one thread. In JupyterLab 4.4 and later the widgets' messages are
handled on a kernel subshell, a thread of its own, and so are the timers they start (a drag's): a
JupyterLab trace of a drag and a slider move counted 40 repaints on the subshell's thread and one on
the main thread. Two repaints that interleave (one restores the background, the other restores it and
draws, the first draws) paint the changing artists twice: the text of the drag figure came out bold in
the canvas, and stayed so (1 of 4 runs of ``test_drag_leaves_no_ghost`` under load). So every repaint,
the canvas's full ``draw`` included, holds the :class:`Blitter`'s lock.
"""

import math
import threading

from ..errors import ScaraValueError

__all__ = ["Blitter", "steady_limits"]


def _changing(fig):
    """The artists of ``fig`` that an update may change, in drawing order (per axes, by zorder)."""
    out = []
    for ax in fig.axes:
        arts = [*ax.lines, *ax.collections, *ax.patches, *ax.images, *ax.texts, ax.title, ax._left_title,
                ax._right_title]
        if ax.legend_ is not None:
            arts.append(ax.legend_)
        out.extend(sorted(arts, key=lambda a: a.get_zorder()))
    title = getattr(fig, "_suptitle", None)
    out.extend(t for t in fig.texts if t is not title)
    out.extend(fig.legends)
    return out


def _send_whole(canvas):
    """Make a webagg canvas (ipympl) send its next image whole, not as a difference (module docstring)."""
    if hasattr(canvas, "_force_full"):
        canvas._force_full = True


def _frame(fig):
    """What the background depends on: size, and per axes its view, scales, labels and visibility."""
    frame = [tuple(fig.bbox.bounds), fig.dpi]
    for ax in fig.axes:
        frame.append((tuple(ax.viewLim.bounds), tuple(ax.get_position().bounds), ax.get_xscale(), ax.get_yscale(),
                      ax.get_xlabel(), ax.get_ylabel(), ax.get_visible(), ax.xaxis.get_visible(),
                      ax.yaxis.get_visible()))
    return frame


class Blitter:
    """Repaint ``fig`` on its Agg-based canvas, blitting when the frame is unchanged.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        A laid-out figure whose canvas has ``copy_from_bbox``, ``restore_region`` and ``blit`` (Agg,
        ipympl). Connect it after the layout: it listens to the canvas's ``draw_event``.

    Attributes
    ----------
    enabled : bool
        False for a figure with 3-D axes (every repaint is a full draw).
    blits, full_draws : int
        How many repaints took each path (for tests and benchmarks).
    lock : threading.RLock
        Held by every repaint: :meth:`refresh`, the canvas's ``draw`` (wrapped on this canvas) and the
        work after a draw (module docstring: repaints come from more than one thread).
    """

    def __init__(self, fig):
        self.figure = fig
        self.canvas = fig.canvas
        self.lock = threading.RLock()
        draw = self.canvas.draw

        def locked_draw(*args, **kwargs):
            with self.lock:
                return draw(*args, **kwargs)

        self.canvas.draw = locked_draw
        self.enabled = not any(getattr(ax, "name", "") == "3d" for ax in fig.axes)
        self.blits = 0
        self.full_draws = 0
        self._background = None
        self._frame = None
        self._marked = []
        if self.enabled:
            self._mark()
        self.canvas.mpl_connect("draw_event", self._on_draw)

    def _mark(self):
        self._marked = _changing(self.figure)
        for a in self._marked:
            a.set_animated(True)

    def _draw_changing(self):
        for a in self._marked:
            if a.get_visible():
                (a.axes or self.figure).draw_artist(a)

    def _on_draw(self, event):
        """After a full draw (which skipped the changing artists): keep the background, draw them on top.

        Every full draw is sent whole too (module docstring): a draw sent as a difference would keep the
        ghosts of a lost image.
        """
        with self.lock:
            self._after_draw()

    def _after_draw(self):
        _send_whole(self.canvas)
        if not self.enabled:
            return
        if _changing(self.figure) != self._marked:
            # an artist was added or removed since: the new ones are in this background, so complete this
            # image, save no background, and ask for one more draw that leaves them all out of it
            self._mark()
            self._background = None
            self._draw_changing()
            self.canvas.draw_idle()
            return
        self._background = self.canvas.copy_from_bbox(self.figure.bbox)
        self._frame = _frame(self.figure)
        self._draw_changing()

    def refresh(self):
        """Show the figure's current state: a blit if only the changing artists changed, else ``draw_idle``.

        Returns
        -------
        bool
            True if it blitted.
        """
        with self.lock:
            return self._repaint()

    def _repaint(self):
        if self.enabled and _changing(self.figure) != self._marked:
            # artists replaced (a contour redrawn) or added: the saved frame holds none of the changing
            # artists, old or new, so marking the new ones is enough for the blit below to be right
            self._mark()
        if self.enabled and self._background is not None and _frame(self.figure) == self._frame:
            self.canvas.restore_region(self._background)
            self._draw_changing()
            _send_whole(self.canvas)
            self.canvas.blit(self.figure.bbox)
            self.blits += 1
            return True
        self.full_draws += 1
        self.canvas.draw_idle()
        return False


def steady_limits(ax, lo, hi, axis="y", slack=0.25, pad=0.05):
    """Set ``ax``'s view on one axis to hold ``[lo, hi]``, keeping the current view while it still fits.

    A live figure whose limits follow every run redraws its frame on every move (no blit), and the
    reader loses the scale to compare against. The view is kept when it contains the data and leaves at
    most ``slack`` of its span unused at either end (in decades on a log axis); otherwise it becomes the
    data's range widened by ``pad`` of it at each end.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    lo, hi : float
        Smallest and largest value to show, in data units (> 0 on a log axis); ``lo <= hi``.
    axis : {"x", "y"}
        Which axis.
    slack : float
        Largest unused fraction of the view at either end before it shrinks, in [0, 1).
    pad : float
        Margin added at each end when the view is reset, as a fraction of the data's span (of 1 decade
        on a log axis when the data are a single value, of 1 for a constant on a linear axis).

    Returns
    -------
    bool
        True if the limits changed.

    Raises
    ------
    scara.errors.ScaraValueError
        If ``axis`` is not ``'x'`` or ``'y'``, or ``lo``, ``hi`` are not finite with ``lo <= hi`` (``lo > 0`` on
        a log axis).
    """
    if axis not in ("x", "y"):
        raise ScaraValueError(f"axis must be 'x' or 'y', got {axis!r}")
    log = (ax.get_yscale() if axis == "y" else ax.get_xscale()) == "log"
    if not (math.isfinite(lo) and math.isfinite(hi) and lo <= hi and (lo > 0 or not log)):
        raise ScaraValueError(f"lo, hi must be finite with lo <= hi (and lo > 0 on a log axis), got {lo!r}, {hi!r}")
    get, set_ = (ax.get_ylim, ax.set_ylim) if axis == "y" else (ax.get_xlim, ax.set_xlim)
    f, inv = (math.log10, lambda v: 10.0**v) if log else (float, float)
    a, b = sorted(f(v) for v in get())
    lo, hi = f(lo), f(hi)
    span = b - a
    if a <= lo and hi <= b and lo - a <= slack * span and b - hi <= slack * span:
        return False
    margin = pad * (hi - lo) if hi > lo else pad
    set_(inv(lo - margin), inv(hi + margin))
    return True
