"""The progress bar of a long study: tqdm's text bar in a terminal, its widget in a notebook.

``progress="auto"`` shows a bar when someone can see it: in a Jupyter kernel (the notebook bar of
``tqdm.notebook``) or when stderr is a terminal (the text bar), and only for a study of more than
one task; ``True`` always shows one (the text bar outside a kernel), ``False`` never.
The bar counts runs, from those a resumed study found saved.
"""

import sys

from ..validate import choice

__all__ = ["PROGRESS", "check_progress", "progress_bar", "NoBar"]

PROGRESS = ("auto", True, False)
"""The values of a study's ``progress`` argument."""


def check_progress(progress):
    """``progress`` checked: one of ``"auto"``, ``True``, ``False``.

    Parameters
    ----------
    progress : str or bool
        The study's ``progress`` argument.

    Returns
    -------
    str or bool
        ``progress`` as given.

    Raises
    ------
    scara.errors.ScaraValueError
        If ``progress`` is none of the three.
    """
    return choice(progress, "progress", PROGRESS)


def _in_kernel():
    shell = sys.modules.get("IPython")
    if shell is None or "ipykernel" not in sys.modules:
        return False
    ip = shell.get_ipython()
    return ip is not None and type(ip).__name__ == "ZMQInteractiveShell"


class NoBar:
    """A bar that shows nothing (``progress=False``, or nobody to see it)."""

    def update(self, n):
        """Count ``n`` more runs (nothing shown).

        Parameters
        ----------
        n : int
            Runs finished.
        """

    def close(self):
        """Nothing to close."""


def progress_bar(progress, total, done, tasks, name):
    """A bar counting a study's runs, or a :class:`NoBar`.

    Parameters
    ----------
    progress : str or bool
        ``"auto"``, ``True`` or ``False`` (checked by :func:`check_progress`).
    total : int
        Runs in the study.
    done : int
        Runs already saved (a resumed study), where the bar starts.
    tasks : int
        Tasks the study submits (``"auto"`` shows no bar for one task).
    name : str
        The bar's label (the experiment's name).

    Returns
    -------
    tqdm.tqdm or NoBar
        An object with ``update(n)`` and ``close()``.
    """
    kernel = _in_kernel()
    isatty = getattr(sys.stderr, "isatty", None)
    terminal = bool(isatty is not None and isatty())
    if progress is False or progress == "auto" and (tasks <= 1 or not (kernel or terminal)):
        return NoBar()
    if kernel:
        try:
            from tqdm.notebook import tqdm
            return tqdm(total=total, initial=done, desc=name, unit="run")
        except ImportError:  # no ipywidgets: the text bar
            pass
    from tqdm import tqdm

    return tqdm(total=total, initial=done, desc=name, unit="run", file=sys.stderr, dynamic_ncols=True)
