"""The package works from a folder it cannot write to (a system-wide or container install).

Method: the package is copied to a temporary folder, its numba cache is warmed there once (as a
shipped warm cache would be), the copy is made read-only with ``chmod -R a-w``, and a subprocess
imports it and runs a short CLIK. The tests run as root, whom ``chmod`` does not stop, so the
subprocess runs as the unprivileged user ``nobody`` (``setpriv --reuid``); run as another user,
``chmod`` alone suffices. Where neither is possible the test is skipped with the reason.
"""

import json
import os
import pathlib
import shutil
import stat
import subprocess
import sys
import tempfile

import pytest

import scara

SOURCE = pathlib.Path(scara.__file__).resolve().parent
NOBODY = 65534

PROBE = r"""
import json, warnings
with warnings.catch_warnings(record=True) as caught:
    warnings.simplefilter("always")
    import scara, scara.experiments as ex
    from scara import _numba_cache as nc
    from scara import clik, compiled
    r = ex.clik(duration=0.01)
    import numpy as np
    compiled.fkine(np.zeros(4), scara.Scara().P, np.empty((4, 4)))
stats = {name: f.stats for name, f in (("clik_kernel", clik._clik_kernel), ("fkine", compiled.fkine))}
print(json.dumps({
    "file": scara.__file__, "mode": nc.MODE, "cache_dir": nc.CACHE_DIR, "e_end": float(abs(r.e[-1]).max()),
    "warnings": [str(w.message) for w in caught if issubclass(w.category, RuntimeWarning)],
    "paths": {k: s.cache_path for k, s in stats.items()},
    "hits": {k: sum(s.cache_hits.values()) for k, s in stats.items()},
    "misses": {k: sum(s.cache_misses.values()) for k, s in stats.items()},
}))
"""


PROBE_UNCACHED = r"""
import json, warnings
import numpy as np
with warnings.catch_warnings(record=True) as caught:
    warnings.simplefilter("always")
    import scara
    from scara import _numba_cache as nc
    from scara import clik
    robot = scara.Scara()
    q = np.array([0.3, 1.2, 0.5, 0.0])
    t = np.arange(11) * 1e-3
    x = np.repeat(robot.pose(q)[None, :], len(t), axis=0)
    r = clik.run_clik(robot, t, x, np.zeros_like(x), q0=q - np.array([0.0, 0.0, 0.0, 0.1]))
stats = clik._clik_kernel.stats
print(json.dumps({
    "mode": nc.MODE, "cache_dir": nc.CACHE_DIR, "e_end": float(abs(r.e[-1]).max()),
    "warnings": [str(w.message) for w in caught if issubclass(w.category, RuntimeWarning)],
    "paths": {"clik_kernel": stats.cache_path}, "hits": {"clik_kernel": sum(stats.cache_hits.values())},
}))
"""
"""What the test without a writable home runs: the CLIK kernel alone, compiled with no cache to read or write
(importing ``scara.experiments`` would compile every control law too, a minute of the test run for the
same mechanism)."""


def _runner():
    """How to run a process that cannot write to a read-only folder: a prefix list, or None."""
    if os.geteuid() != 0:
        return []
    setpriv = shutil.which("setpriv")
    if setpriv is None:
        return None
    prefix = [setpriv, f"--reuid={NOBODY}", f"--regid={NOBODY}", "--clear-groups"]
    probe = subprocess.run(prefix + [sys.executable, "-c", "import numpy, numba"], capture_output=True)
    return prefix if probe.returncode == 0 else None


def _run(prefix, pkg_parent, home, cwd, probe=PROBE):
    env = {"PATH": os.environ.get("PATH", "/usr/bin:/bin"), "HOME": str(home), "PYTHONPATH": str(pkg_parent),
           "PYTHONDONTWRITEBYTECODE": "1"}
    out = subprocess.run(prefix + [sys.executable, "-c", probe], capture_output=True, text=True, env=env, cwd=cwd,
                         timeout=600)
    assert out.returncode == 0, out.stderr[-3000:]
    return json.loads(out.stdout.strip().splitlines()[-1])


@pytest.fixture(scope="module")
def install():
    """A read-only copy of the package with a warm numba cache, and a runner that cannot write to it."""
    prefix = _runner()
    if prefix is None:
        pytest.skip("running as root without a usable setpriv: chmod cannot make a folder read-only for root")
    root = pathlib.Path(tempfile.mkdtemp(prefix="scara-ro-"))
    try:
        root.chmod(0o755)
        site = root / "site"
        shutil.copytree(SOURCE, site / "scara", ignore=shutil.ignore_patterns("viz", "*.pyc"))
        warm = _run([], site, root, root)  # as the installer: writes the cache beside the sources
        assert warm["mode"] == "package"
        for path in [site, *site.rglob("*")]:
            mode = path.stat().st_mode
            path.chmod(mode & ~(stat.S_IWUSR | stat.S_IWGRP | stat.S_IWOTH))
        yield prefix, root, site
    finally:
        for path in [root, *root.rglob("*")]:
            if not path.is_symlink():
                path.chmod(path.stat().st_mode | stat.S_IWUSR)
        shutil.rmtree(root)


def test_readonly_package_with_writable_home_uses_the_shipped_cache(install):
    prefix, root, site = install
    home = root / "home"
    home.mkdir()
    if prefix:
        os.chown(home, NOBODY, NOBODY)
    r = _run(prefix, site, home, home)
    expected = home / ".cache" / "scara-numba"
    assert pathlib.Path(r["file"]).parent == site / "scara"
    assert r["mode"] == "per-user" and r["cache_dir"] == str(expected)
    assert r["warnings"] == []
    assert abs(r["e_end"] - 0.9**10 * 0.1) < 1e-4  # the yaw error decays as (1 - K dt)^k from 0.1 rad
    for name, path in r["paths"].items():
        assert path.startswith(str(expected)), (name, path)
        assert r["hits"][name] >= 1 and r["misses"][name] == 0, (name, r)  # loaded, not recompiled
    assert any(expected.rglob("clik._clik_kernel-*.nbi"))


def test_readonly_package_without_writable_home_runs_uncached_with_one_warning(install):
    prefix, root, site = install
    home = root / "readonly-home"
    home.mkdir()
    home.chmod(0o555)
    r = _run(prefix, site, home, root, probe=PROBE_UNCACHED)
    assert r["mode"] == "off" and r["cache_dir"] is None
    assert len(r["warnings"]) == 1 and "NUMBA_CACHE_DIR" in r["warnings"][0]
    assert abs(r["e_end"] - 0.9**10 * 0.1) < 1e-4
    assert r["paths"]["clik_kernel"] is None or r["hits"]["clik_kernel"] == 0


def test_cache_subpath_follows_numba():
    from numba.core.caching import _CacheLocator

    from scara import _numba_cache

    probe = str(SOURCE / "compiled.py")
    assert _numba_cache.cache_subpath(SOURCE) == _CacheLocator.get_suitable_cache_subpath(probe)
