"""Sliders of the interaction chapter's live figures: gains on a log or linear scale, and the lines they draw.

Shared by :mod:`scara.viz.impedance`, :mod:`scara.viz.force` and :mod:`scara.viz.drag`.
"""

import numpy as np

from . import style

__all__ = ["gain_slider", "impedance_sliders", "decimate"]


def gain_slider(kind, description, value, lo, hi, step=None):
    """A slider laid out as the live figures' (:func:`scara.viz.style.slider_layout`).

    Parameters
    ----------
    kind : {"log", "lin"}
        A ``FloatLogSlider`` (decades) or a ``FloatSlider``.
    description : str
        Its label, with the unit.
    value : float
        Its initial value, in the unit of the label.
    lo, hi : float
        Its range, in the unit of the label (``lo > 0`` on a log scale).
    step : float, optional
        The step of a linear slider.

    Returns
    -------
    ipywidgets.FloatLogSlider or ipywidgets.FloatSlider
        The slider.
    """
    import ipywidgets as widgets

    kw = style.slider_layout()
    if kind == "log":
        return widgets.FloatLogSlider(value=value, min=np.log10(lo), max=np.log10(hi), description=description,
                                      readout_format=".3g", **kw)
    return widgets.FloatSlider(value=value, min=lo, max=hi, step=step, description=description, readout_format=".3f",
                               **kw)


def impedance_sliders(K_P_min=100.0):
    """The sliders of the impedance ``M_d``, ``K_D``, ``K_P`` at the book's defaults (``impedance.Gains``).

    Parameters
    ----------
    K_P_min : float
        The lower end of the ``K_P`` slider, N/m.

    Returns
    -------
    dict
        ``{"M_d": ..., "K_D": ..., "K_P": ...}``, the keywords of the impedance's gains.
    """
    from ..control import impedance

    g = impedance.Gains()
    return {
        "M_d": gain_slider("log", "M_d [kg]", g.M_d, 1.0, 100.0),
        "K_D": gain_slider("log", "K_D [N s/m]", g.K_D, 10.0, 3000.0),
        "K_P": gain_slider("log", "K_P [N/m]", g.K_P, K_P_min, 20000.0),
    }


def decimate(t, y):
    """Every k-th sample of a live line, so that at most about ``style.LIVE_POINTS`` are drawn.

    Parameters
    ----------
    t : (n,) array
        Times, s.
    y : (n,) array
        Values.

    Returns
    -------
    t, y : ndarray
        Every k-th sample of each.
    """
    k = max(1, len(t) // style.LIVE_POINTS)
    return t[::k], y[::k]
