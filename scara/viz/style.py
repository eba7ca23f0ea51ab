"""The book's look in one place: colours, figure sizes, font sizes and slider settings.

Colours are the Okabe-Ito palette (distinguishable with the common colour-vision deficiencies);
no distinction in the book rests on a red/green pair alone. The robot is drawn in a neutral dark
grey, never in the colour of an ellipsoid.

Sizes: the book's content column is about :data:`COLUMN_PX` pixels wide and images wider than that
are scaled down to it. A font of ``f`` points in a figure ``W`` inches wide saved at ``d`` dots per
inch shows at ``f d / 72 * min(1, COLUMN_PX / (W d))`` pixels; :func:`shown_px` computes it, and the
widths and fonts below keep every text at or above :data:`MIN_TEXT_PX`.

Density: a figure's ``dpi`` is its size on the page (CSS pixels per inch); its PNG holds
:data:`PIXEL_RATIO` times as many pixels each way and is shown at the CSS size, so it stays sharp on
high-density screens. Every PNG of the book (inline figures, static-slider frames, video posters)
carries two text chunks, :data:`MIN_FONT_KEY` (the smallest font of the figure's visible texts, pt, from
:func:`smallest_font_pt`) and :data:`DPI_KEY` (the dots per inch it was saved at), from which the browser
test computes the size of the smallest text on the page. In IPython, the PNG formatter of figures is
replaced by :func:`inline_png` (registered when this module is imported and by :func:`apply`).
"""

import math
import struct

__all__ = [
    "OKABE_ITO", "METHOD_COLORS", "CONTROLLER_COLORS", "ELLIPSOID_COLORS", "ROBOT_COLOR", "DESIRED_COLOR",
    "REFERENCE_COLOR", "ACCENT_COLOR", "PATH_COLOR", "ADVANCE_COLOR", "CENTRE_COLOR", "XYZ_COLORS", "COLUMN_PX",
    "MIN_TEXT_PX", "DPI", "PIXEL_RATIO", "MIN_FONT_KEY", "DPI_KEY", "LIVE_DPI", "WIDTH", "LIVE_FIGSIZE", "LIVE_POINTS",
    "FONT", "SMALL_FONT", "TICK_FONT",
    "SLIDER_STYLE", "STATIC_SLIDER_WIDTH", "LIVE_SLIDER_WIDTH", "RC", "figsize", "shown_px", "slider_layout",
    "apply", "smallest_font_pt", "png_metadata", "png_size", "save_png", "inline_png",
]

OKABE_ITO = {
    "black": "#000000", "orange": "#E69F00", "sky_blue": "#56B4E9", "bluish_green": "#009E73",
    "yellow": "#F0E442", "blue": "#0072B2", "vermillion": "#D55E00", "reddish_purple": "#CC79A7",
}
"""The eight colours of Okabe and Ito's colour-blind-safe palette."""

METHOD_COLORS = {
    "inverse": OKABE_ITO["blue"], "transpose": OKABE_ITO["vermillion"], "pseudoinverse": OKABE_ITO["bluish_green"],
    "dls": OKABE_ITO["reddish_purple"], "second_order": OKABE_ITO["orange"],
}
"""One colour per CLIK method (:data:`scara.clik.METHODS`)."""

CONTROLLER_COLORS = {
    "robust": OKABE_ITO["blue"], "adaptive": OKABE_ITO["vermillion"], "impedance": OKABE_ITO["bluish_green"],
    "force": OKABE_ITO["reddish_purple"], "parallel": OKABE_ITO["orange"],
}
"""One colour per controller family of ``scara.control``."""

ELLIPSOID_COLORS = {"velocity": OKABE_ITO["vermillion"], "force": OKABE_ITO["sky_blue"], "dynamic": "#CC79A7"}
"""One colour per kind of manipulability ellipsoid (none is the robot's)."""

ROBOT_COLOR = "#3a3a3a"
"""The robot's links (dark grey)."""

DESIRED_COLOR = "0.55"
"""Desired paths and references, drawn wide and light under the actual ones."""

REFERENCE_COLOR = OKABE_ITO["black"]
"""Models and predictions laid over simulations."""

ACCENT_COLOR = OKABE_ITO["sky_blue"]
"""A second model or a marker set apart from the data."""

PATH_COLOR = OKABE_ITO["blue"]
"""A planned path."""

ADVANCE_COLOR = OKABE_ITO["vermillion"]
"""A path as planned with via advances, against the one without."""

CENTRE_COLOR = OKABE_ITO["bluish_green"]
"""Circle centres and the circles of the planner."""

XYZ_COLORS = (OKABE_ITO["blue"], OKABE_ITO["orange"], OKABE_ITO["bluish_green"])
"""The coordinates x, y and z of one quantity."""

COLUMN_PX = 688
"""Width of the book's content column, CSS pixels."""

MIN_TEXT_PX = 11.0
"""No figure text smaller than this, in CSS pixels, at the width it is shown in the book."""

DPI = 96
"""Size of the book's figures on the page (inline figures, static sliders), CSS pixels per inch."""

PIXEL_RATIO = 2
"""Image pixels per CSS pixel of the book's PNG figures: saved at ``PIXEL_RATIO * dpi``, shown at ``dpi``."""

MIN_FONT_KEY = "scara-min-font-pt"
"""PNG text chunk: the smallest font size of the figure's visible texts, points (``inf`` if it has none)."""

DPI_KEY = "scara-dpi"
"""PNG text chunk: the dots per inch the image was saved at."""

LIVE_DPI = 96
"""Resolution of live (ipympl) figures, dots per inch."""

WIDTH = 7.0
"""Width of a full-column figure, inches (672 px at :data:`DPI`, within the column)."""

FONT = 10.0
"""Axis labels and titles, points."""

SMALL_FONT = 8.5
"""Legends and annotations, points."""

TICK_FONT = 8.5
"""Tick labels, points."""

LIVE_POINTS = 3000
"""Samples per line of a live figure (a 30 s run has 30 001): keeps each redraw short."""

LIVE_FIGSIZE = (WIDTH, 3.0)
"""Default size of a live figure, inches."""

SLIDER_STYLE = {"description_width": "initial"}
"""ipywidgets ``style`` of every slider (the description is never cut)."""

STATIC_SLIDER_WIDTH = "60%"
"""Width of a static slider."""

LIVE_SLIDER_WIDTH = "32%"
"""Width of each control of a live figure (three in a row)."""

RC = {
    "font.size": FONT, "axes.titlesize": FONT, "axes.labelsize": FONT, "xtick.labelsize": TICK_FONT,
    "ytick.labelsize": TICK_FONT, "legend.fontsize": SMALL_FONT, "figure.titlesize": FONT + 1,
    "figure.dpi": DPI, "savefig.dpi": DPI, "lines.linewidth": 1.3, "axes.grid": False,
    "axes.prop_cycle": None,  # filled below with the Okabe-Ito colours
}
"""matplotlib rcParams of the book (:func:`apply` sets them)."""


def figsize(aspect=0.45, width=WIDTH):
    """A figure size for the book: ``(width, aspect * width)`` inches.

    Parameters
    ----------
    aspect : float
        Height over width.
    width : float
        Inches; at most :data:`WIDTH` keeps text at its nominal size.

    Returns
    -------
    (float, float)
    """
    return (float(width), float(aspect) * float(width))


def shown_px(points, width, dpi=DPI):
    """Height in CSS pixels of a ``points`` font in a figure ``width`` inches wide, as the book shows it.

    The figure is shown ``width * dpi`` CSS pixels wide (at most :data:`COLUMN_PX`) whatever its pixel
    density: a PNG saved at ``PIXEL_RATIO * dpi`` dots per inch is shown at the size of one saved at ``dpi``.

    Parameters
    ----------
    points : float
        Font size, pt.
    width : float
        Width of the saved figure, inches.
    dpi : float
        The figure's CSS pixels per inch (its ``Figure.dpi``; not the saved image's, which is
        :data:`PIXEL_RATIO` times it).

    Returns
    -------
    float
    """
    return points * dpi / 72.0 * min(1.0, COLUMN_PX / (width * dpi))


def slider_layout(width=LIVE_SLIDER_WIDTH):
    """Keyword arguments for a slider of a live figure: released-only updates, style and width.

    Parameters
    ----------
    width : str
        CSS width.

    Returns
    -------
    dict
    """
    import ipywidgets as widgets

    return {"continuous_update": False, "style": dict(SLIDER_STYLE), "layout": widgets.Layout(width=width)}


def apply():
    """Set the book's rcParams (fonts, resolution, the Okabe-Ito colour cycle) for the session, and in
    IPython show figures through :func:`inline_png` (twice the pixel density, text metadata)."""
    import matplotlib as mpl
    from cycler import cycler

    rc = dict(RC)
    order = ("blue", "vermillion", "bluish_green", "reddish_purple", "orange", "sky_blue", "black", "yellow")
    rc["axes.prop_cycle"] = cycler(color=[OKABE_ITO[k] for k in order])
    mpl.rcParams.update(rc)
    _register_inline_png()


def _texts(artist, Axes, Axis, Text):
    """The visible, non-empty texts under ``artist`` that a draw paints (the classes come in as arguments)."""
    if not artist.get_visible():
        return []
    if isinstance(artist, Text):
        return [artist] if artist.get_text().strip() else []
    children = artist.get_children()
    if isinstance(artist, Axes) and not artist.axison:
        children = [c for c in children if not isinstance(c, Axis)]
    elif isinstance(artist, Axis):
        lo, hi = sorted(artist.get_view_interval())
        tol = 1e-9 * max(abs(hi - lo), abs(hi), abs(lo), 1e-300)
        ticks = set(artist.get_major_ticks() + artist.get_minor_ticks())
        children = [c for c in children if c not in ticks or lo - tol <= c.get_loc() <= hi + tol]
    return [t for c in children for t in _texts(c, Axes, Axis, Text)]


def smallest_font_pt(fig):
    """The smallest font size among the texts a draw of ``fig`` paints: titles, axis labels, tick labels
    (of ticks within the axes' limits), legends, annotations, colour-bar labels.

    Invisible texts, empty ones and those of axes drawn without axes (``axis("off")``) do not count.
    The figure is laid out first (without rendering) so that tick labels hold their final text.

    Parameters
    ----------
    fig : matplotlib.figure.Figure

    Returns
    -------
    float
        Points; ``inf`` when the figure paints no text.
    """
    from matplotlib.axes import Axes
    from matplotlib.axis import Axis
    from matplotlib.text import Text

    fig.draw_without_rendering()
    sizes = [t.get_fontsize() for t in _texts(fig, Axes, Axis, Text)]
    return float(min(sizes)) if sizes else math.inf


def png_metadata(fig, dpi):
    """The PNG text chunks of a figure saved at ``dpi``: :data:`MIN_FONT_KEY` and :data:`DPI_KEY`.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
    dpi : float
        Dots per inch of the saved image.

    Returns
    -------
    dict
        ``{MIN_FONT_KEY: "8.5", DPI_KEY: "192"}`` (strings), for ``savefig(metadata=...)``.
    """
    return {MIN_FONT_KEY: f"{smallest_font_pt(fig):g}", DPI_KEY: f"{float(dpi):g}"}


def png_size(data):
    """Width and height of a PNG image from its header.

    Parameters
    ----------
    data : bytes
        The PNG file.

    Returns
    -------
    (int, int)
        Pixels.
    """
    width, height = struct.unpack(">II", data[16:24])
    return int(width), int(height)


def save_png(fig, dpi=None, **kwargs):
    """PNG bytes of ``fig`` at :data:`PIXEL_RATIO` times ``dpi``, tight, with the text metadata.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
    dpi : float, optional
        CSS pixels per inch the image is shown at (default: the figure's own ``dpi``).
    **kwargs
        Passed to ``savefig`` (``facecolor``, ...).

    Returns
    -------
    bytes
        The PNG image, ``PIXEL_RATIO * dpi`` dots per inch.
    """
    import io

    saved = PIXEL_RATIO * float(dpi if dpi is not None else fig.dpi)
    buf = io.BytesIO()
    options = {"format": "png", "dpi": saved, "bbox_inches": "tight", "metadata": png_metadata(fig, saved)}
    fig.savefig(buf, **{**options, **kwargs})
    return buf.getvalue()


def inline_png(fig):
    """IPython's PNG formatter for figures: :func:`save_png` and the CSS width as output metadata.

    myst-nb writes the width into the page's ``<img>``, so the image shows at the figure's size while
    holding :data:`PIXEL_RATIO` times the pixels.

    Parameters
    ----------
    fig : matplotlib.figure.Figure

    Returns
    -------
    (str, dict) or None
        The base64 PNG and ``{"width": css_px}``; None for an empty figure (nothing is shown).
    """
    import base64

    if not fig.axes and not fig.lines:
        return None
    data = save_png(fig, facecolor=fig.get_facecolor(), edgecolor=fig.get_edgecolor())
    width, _ = png_size(data)
    return base64.b64encode(data).decode("ascii"), {"width": width / PIXEL_RATIO}


def _register_inline_png():
    """In an IPython shell, show figures through :func:`inline_png` (after the inline backend, which resets
    the figure formatters when it loads, has loaded)."""
    import sys

    if "IPython" not in sys.modules:
        return
    shell = sys.modules["IPython"].get_ipython()
    if shell is None or not hasattr(shell, "display_formatter"):
        return
    import matplotlib

    if "inline" in str(matplotlib.rcParams["backend"]).lower():
        import matplotlib_inline.backend_inline  # noqa: F401  (its import selects the inline formats)
    from matplotlib.figure import Figure

    shell.display_formatter.formatters["image/png"].for_type(Figure, inline_png)


_register_inline_png()
