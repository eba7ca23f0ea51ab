"""The map of the course: which chapter needs which, drawn from the chapters' own *What you need* boxes.

The chapters stand in a column in book order, coloured by their part of the book; an arc on the left
runs from a chapter to each chapter that needs it, its arrowhead at the one that needs it. An arc that
goes up the column (a chapter that uses a later chapter's result, which it can take as given) is dashed.
A chapter whose box links to no other chapter, or that has no box, is drawn with a dashed outline.

The edges come from :func:`scara.course.dependencies`; this module only draws them. Each arc carries
the ``gid`` ``"need:A->B"`` (chapter B needs chapter A) and each box ``"chapter:N"``, so that a test can
read the drawn map back from the figure.
"""

import textwrap

from . import style

__all__ = ["PART_COLORS", "course_map", "drawn_edges"]

PART_COLORS = {
    "Model": style.OKABE_ITO["sky_blue"], "Kinematics": style.OKABE_ITO["bluish_green"],
    "Dynamics": style.OKABE_ITO["orange"], "Interaction and planning": style.OKABE_ITO["reddish_purple"],
    "Implementation": style.OKABE_ITO["yellow"],
}
"""The fill of a chapter's box by its part of the book (other parts are light grey)."""

_ROW = 0.42    # inches per chapter
_LEFT = 1.6    # inches of room for the arcs, left of the boxes
_BOX = 4.9     # width of a box, inches
_RAD = 0.55    # bulge of an arc over its length


def _light(color, amount=0.6):
    """``color`` mixed with white (``amount`` of white), for a box that black text reads on."""
    from matplotlib.colors import to_rgb

    return tuple(c + (1.0 - c) * amount for c in to_rgb(color))


def course_map(book_chapters, edges, width=_LEFT + _BOX + 0.2):
    """Draw the map of the course.

    Parameters
    ----------
    book_chapters : list of scara.course.Chapter
        The chapters to draw, in book order (e.g. the notebooks of :func:`scara.course.chapters`).
    edges : list of (int, int)
        ``(a, b)`` when chapter ``b`` needs chapter ``a`` (:func:`scara.course.dependencies`); edges to
        chapters not drawn are left out.
    width : float
        Figure width, inches.

    Returns
    -------
    matplotlib.figure.Figure
    """
    import matplotlib.pyplot as plt
    from matplotlib.patches import FancyArrowPatch, FancyBboxPatch

    rows = {c.number: i for i, c in enumerate(book_chapters)}
    n = len(book_chapters)
    height = _ROW * n + 0.3
    fig = plt.figure(figsize=(width, height), dpi=style.DPI)
    ax = fig.add_axes((0, 0, 1, 1))
    ax.set_xlim(-_LEFT, width - _LEFT)
    ax.set_ylim(-height + 0.15, 0.15)
    ax.set_axis_off()
    linked = {b for a, b in edges if a in rows and b in rows} | {a for a, b in edges if a in rows and b in rows}
    for chapter in book_chapters:
        y = -_ROW * rows[chapter.number] - _ROW / 2
        box = FancyBboxPatch((0.0, y - 0.15), _BOX, 0.30, boxstyle="round,pad=0.02,rounding_size=0.06",
                             facecolor=_light(PART_COLORS.get(chapter.part, "0.8")), edgecolor=style.ROBOT_COLOR,
                             linewidth=1.0, linestyle="-" if chapter.number in linked else "--", zorder=3)
        box.set_gid(f"chapter:{chapter.number}")
        ax.add_patch(box)
        title = textwrap.shorten(chapter.title, width=60, placeholder="…")
        ax.text(0.1, y, f"{chapter.number}   {title}", va="center", ha="left", fontsize=style.FONT, zorder=4)
    for a, b in sorted(edges):
        if a not in rows or b not in rows:
            continue
        ya, yb = -_ROW * rows[a] - _ROW / 2, -_ROW * rows[b] - _ROW / 2
        later = rows[a] > rows[b]
        arrow = FancyArrowPatch((-0.02, ya - 0.05), (-0.02, yb + 0.05),
                                connectionstyle=f"arc3,rad={-_RAD if later else _RAD}",
                                arrowstyle="-|>,head_length=5,head_width=3", mutation_scale=1.0,
                                color=style.ROBOT_COLOR, linewidth=0.9, linestyle="--" if later else "-",
                                shrinkA=0, shrinkB=1, zorder=2)
        arrow.set_gid(f"need:{a}->{b}")
        ax.add_patch(arrow)
    return fig


def drawn_edges(fig):
    """The edges a map drawn by :func:`course_map` shows, read back from its arcs.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        A figure of :func:`course_map`.

    Returns
    -------
    list of (int, int)
        ``(a, b)`` for every arc from chapter ``a`` to chapter ``b``, sorted.
    """
    out = []
    for ax in fig.axes:
        for patch in ax.patches:
            gid = patch.get_gid() or ""
            if gid.startswith("need:"):
                a, b = gid[len("need:"):].split("->")
                out.append((int(a), int(b)))
    return sorted(out)
