"""Sphinx extension: let the book's sources be read in parallel (``sphinx -j``, ``book/build.py``).

Sphinx reads in parallel only when every extension declares that it may. Two of the book's return
nothing from their ``setup``, so Sphinx assumes they may not and reads the sources one after another,
each notebook executed in turn. Both are safe to read in parallel, and this extension says so:

* ``sphinx_multitoc_numbering`` (the numbering of chapters across parts) only replaces
  ``TocTreeCollector.assign_section_numbers``, which Sphinx calls in the main process once every source
  is read and the workers' environments are merged; it keeps no state of its own.
* ``sphinx_jupyterbook_latex`` adds transforms that edit each document's own tree (the root document's
  sections and toctrees, for the LaTeX builder) and node classes; what it keeps in the environment it
  sets in the main process, and only for a LaTeX build (its ``builder-inited`` handler).

One difference a parallel read makes is undone here. ``sphinx.ext.viewcode`` records, for every module
it analyses, which documented objects link to its source, and forgets a module none links to each
time a document is purged before it is read (``env-purge-doc``): one after another, so an unlinked
module never survives. Read in parallel, the workers' records are merged after their documents were
purged, and the unlinked modules stay: the book got source pages of ``pathlib`` and of a numba module
that nothing links to (a module-level ``Path`` of the package, a numba object), pages the serial
student edition did not have. :func:`drop_unlinked_sources` forgets them once the environment is
merged (``env-updated``), as a serial read would have.

Writing stays serial (``sphinx_jupyterbook_latex``'s post-transforms are not declared for it, and
writing is not what takes the time). Jupyter Book loads ``sphinx_jupyterbook_latex`` after the listed
extensions, so the declaration is made once every extension is loaded (``builder-inited``), before
Sphinx decides how to read.
"""

READ_SAFE = ("sphinx_multitoc_numbering", "sphinx_jupyterbook_latex")
"""The extensions declared safe for parallel reading here (module docstring: why)."""


def declare(app):
    """Mark those of :data:`READ_SAFE` that are loaded as safe for parallel reading (``builder-inited``).

    Parameters
    ----------
    app : sphinx.application.Sphinx

    Returns
    -------
    list of str
        The extensions marked.
    """
    marked = [name for name in READ_SAFE if name in app.extensions]
    for name in marked:
        app.extensions[name].parallel_read_safe = True
    return marked


def drop_unlinked_sources(app, env):
    """Forget the modules ``sphinx.ext.viewcode`` analysed but no documented object links to
    (``env-updated``; module docstring).

    Parameters
    ----------
    app : sphinx.application.Sphinx
    env : sphinx.environment.BuildEnvironment

    Returns
    -------
    list
        No document to write again (empty).
    """
    modules = getattr(env, "_viewcode_modules", {})
    for name, entry in list(modules.items()):
        if entry is not False and not entry[2]:
            del modules[name]
    return []


def setup(app):
    """Connect :func:`declare` to ``builder-inited`` and :func:`drop_unlinked_sources` to ``env-updated``
    (Sphinx entry point).

    Parameters
    ----------
    app : sphinx.application.Sphinx

    Returns
    -------
    dict
        This extension's own parallel safety.
    """
    app.connect("builder-inited", declare)
    app.connect("env-updated", drop_unlinked_sources)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
