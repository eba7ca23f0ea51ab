"""The worker plugin that warms each worker of a study once: :class:`WarmUp`.

Kept apart from :mod:`scara.study.cluster` because it imports ``distributed`` when imported
(about a second), which a study only needs once it runs.
"""

from distributed.diagnostics.plugin import WorkerPlugin

__all__ = ["WarmUp", "plugin_name"]


def plugin_name(warm):
    """The name a warm-up's plugin has on a cluster: ``"scara-warm-up-" + module.qualname``.

    Parameters
    ----------
    warm : callable
        A module-level function of no argument.

    Returns
    -------
    str
        The plugin's name; the same for the same function in every process.
    """
    return f"scara-warm-up-{getattr(warm, '__module__', '')}.{getattr(warm, '__qualname__', repr(warm))}"


class WarmUp(WorkerPlugin):
    """A worker plugin running ``warm()`` once on every worker (and on workers that join later).

    Registered a second time under the same name (the next study with the same warm-up on the same
    cluster), it is kept as it is and not run again.

    Parameters
    ----------
    warm : callable
        A module-level function of no argument (pickled by reference).

    Attributes
    ----------
    name : str
        :func:`plugin_name` of ``warm``.
    idempotent : bool
        ``True``: a plugin of the same name already registered is kept.
    """

    idempotent = True

    def __init__(self, warm):
        self.warm = warm
        self.name = plugin_name(warm)

    def setup(self, worker):
        """Run the warm-up (Dask calls this on each worker).

        Parameters
        ----------
        worker : distributed.Worker
            The worker.
        """
        self.warm()
