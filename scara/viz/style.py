"""The book's look in one place: colours, figure sizes, font sizes and slider settings.

Colours are the Okabe-Ito palette (distinguishable with the common colour-vision deficiencies);
no distinction in the book rests on a red/green pair alone. The robot is drawn in a neutral dark
grey, never in the colour of an ellipsoid.

Sizes: the book's content column is about :data:`COLUMN_PX` pixels wide and images wider than that
are scaled down to it. A font of ``f`` points in a figure ``W`` inches wide saved at ``d`` dots per
inch shows at ``f d / 72 * min(1, COLUMN_PX / (W d))`` pixels; :func:`shown_px` computes it, and the
widths and fonts below keep every text at or above :data:`MIN_TEXT_PX`.
"""

__all__ = [
    "OKABE_ITO", "METHOD_COLORS", "CONTROLLER_COLORS", "ELLIPSOID_COLORS", "ROBOT_COLOR", "DESIRED_COLOR",
    "REFERENCE_COLOR", "ACCENT_COLOR", "PATH_COLOR", "ADVANCE_COLOR", "CENTRE_COLOR", "XYZ_COLORS", "COLUMN_PX",
    "MIN_TEXT_PX", "DPI", "LIVE_DPI", "WIDTH", "LIVE_FIGSIZE", "LIVE_POINTS", "FONT", "SMALL_FONT", "TICK_FONT",
    "SLIDER_STYLE", "STATIC_SLIDER_WIDTH", "LIVE_SLIDER_WIDTH", "RC", "figsize", "shown_px", "slider_layout",
    "apply",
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

MIN_TEXT_PX = 9.0
"""No figure text smaller than this, in CSS pixels, at the width it is shown in the book."""

DPI = 96
"""Resolution of the book's images (static sliders, animations), dots per inch."""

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

    Parameters
    ----------
    points : float
        Font size, pt.
    width : float
        Width of the saved figure, inches.
    dpi : float
        Resolution of the saved image.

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
    """Set the book's rcParams (fonts, resolution, the Okabe-Ito colour cycle) for the session."""
    import matplotlib as mpl
    from cycler import cycler

    rc = dict(RC)
    order = ("blue", "vermillion", "bluish_green", "reddish_purple", "orange", "sky_blue", "black", "yellow")
    rc["axes.prop_cycle"] = cycler(color=[OKABE_ITO[k] for k in order])
    mpl.rcParams.update(rc)
