"""A cold numba cache is announced, a warm one is not (``scara._numba_cache.NOTICE``).

Two fresh processes share an empty ``NUMBA_CACHE_DIR`` and compile one small kernel
(``scara.compiled.fkine``, about a second), then end the notice as ``experiments.warm_up`` does: the
first compiles and must print the notice and the time it took (to stderr: not a Jupyter kernel), the
second loads the kernel from the cache and must print nothing.
"""

import json
import os
import subprocess
import sys

import scara
from scara import _numba_cache

PROBE = r"""
import json
import numpy as np
import scara
from scara import _numba_cache, compiled
compiled.fkine(np.zeros(4), scara.Scara().P, np.empty((4, 4)))
elapsed = _numba_cache.end_compile_notice()
stats = compiled.fkine.stats
print(json.dumps({"elapsed": elapsed, "again": _numba_cache.end_compile_notice(),
                  "hits": sum(stats.cache_hits.values()), "misses": sum(stats.cache_misses.values())}))
"""


def _run(cache_dir):
    env = dict(os.environ, NUMBA_CACHE_DIR=str(cache_dir), PYTHONPATH=os.path.dirname(os.path.dirname(scara.__file__)))
    out = subprocess.run([sys.executable, "-c", PROBE], capture_output=True, text=True, env=env, timeout=300)
    assert out.returncode == 0, out.stderr[-3000:]
    result = json.loads(out.stdout)  # nothing but the result on stdout
    ours = [line for line in out.stderr.splitlines() if line == _numba_cache.NOTICE or line.startswith("compiled in")]
    return ours, result


def test_cold_cache_is_announced_and_warm_cache_is_silent(tmp_path):
    printed, cold = _run(tmp_path)
    assert cold["misses"] == 1 and cold["hits"] == 0, cold  # it did compile
    assert printed[0] == _numba_cache.NOTICE
    assert len(printed) == 2 and printed[1] == f"compiled in {cold['elapsed']:.0f} s.", printed
    assert cold["elapsed"] > 0 and cold["again"] is None  # the notice ends once

    printed, warm = _run(tmp_path)
    assert warm["misses"] == 0 and warm["hits"] == 1, warm  # loaded from the cache written above
    assert printed == [] and warm["elapsed"] is None
