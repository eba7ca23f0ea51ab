"""JupyterLab for this book, local only: ``make lab`` and the browser benchmark both read this file
(``JUPYTER_CONFIG_DIR=.jupyter``).

Nothing here lets the server or the page reach the internet: no news feed, no update check, no
extension listing from PyPI; the server listens on 127.0.0.1 only.
"""

c = get_config()  # noqa: F821 - provided by the Jupyter config loader

c.ServerApp.ip = "127.0.0.1"
c.ServerApp.open_browser = False
c.ServerApp.allow_remote_access = False
c.LabApp.news_url = None
c.LabApp.check_for_updates_class = "jupyterlab.NeverCheckForUpdate"
c.LabApp.extension_manager = "readonly"
