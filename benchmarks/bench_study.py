"""Throughput of a study (`scara.study.run_study`) on a local Dask cluster of 1 worker and of 2, in one run.

The study: computed torque along the report's 30 s path at 1 kHz (`scara.sim.simulate`, the reference
computed once per worker), one run per payload of a table of RUNS payloads in [0, 8] kg, keeping the
position and torque metrics. Each cluster is started first and warmed by a small study (the workers
import scara and load the compiled kernels from numba's cache), then the timed study runs with the
automatic batching.

Printed, as a markdown table: the wall time of the study, the runs per second, the speed-up of 2
workers over 1 (aim: >= 1.8 on two cores), and the scheduling overhead per task

    overhead = (workers * wall - sum of the runs' compute seconds) / tasks

(the worker-time not spent computing, per task: for one worker, wall minus compute over tasks), also as
a fraction of the compute time (aim: < 5 %). Then the same for a study of empty runs, one per task
(`batch=1`): what a task costs by itself.

    PYTHONPATH=$PWD python benchmarks/bench_study.py      # about 1-2 minutes
"""

import functools
import os
import time

import numpy as np

from scara import study
from scara.study import batching

RUNS = 240
"""Runs of the timed study."""
EMPTY = 400
"""Tasks of the study of empty runs."""


@functools.lru_cache(maxsize=1)
def _reference():
    from scara.sim import joint_reference

    return joint_reference()


def warm():
    """Load the engine and computed torque's law from numba's cache, and build the reference, once a worker."""
    from scara.control import computed_torque
    from scara.sim import simulate

    simulate(computed_torque.controller(), reference=_reference(), duration=0.01)


@study.experiment(warm=warm)
def tracking(payload=4.0):
    """Computed torque along the report's path with ``payload`` kg at the end-effector."""
    from scara.control import computed_torque
    from scara.sim import Plant, simulate

    return simulate(computed_torque.controller(), Plant(payload=payload), reference=_reference())


@study.experiment(returns=("zero",))
def empty(i=0):
    """Nothing: a task's cost by itself."""
    return {"zero": 0.0}


def _client(workers):
    from distributed import Client

    from scara.study.cluster import local_cluster

    cluster = local_cluster(workers)
    return cluster, Client(cluster, set_as_default=False)


def _timed(client, experiment, table, metrics, workers, batch=None):
    start = time.perf_counter()
    result = study.run_study(experiment, table, metrics, client=client, batch=batch, progress=False)
    wall = time.perf_counter() - start
    n = len(result)
    tasks = batching.task_count(n, workers, run_seconds=result["seconds"].iloc[0], batch=batch)
    compute = float(result["seconds"].sum())
    overhead = (workers * wall - compute) / tasks
    return {"wall": wall, "runs/s": n / wall, "tasks": tasks, "compute": compute, "overhead": overhead,
            "fraction": (workers * wall - compute) / compute if compute > 0 else float("nan"), "result": result}


def _measure(workers):
    cluster, client = _client(workers)
    try:
        study.run_study(tracking, {"payload": [1.0, 2.0, 3.0, 4.0]}, ["duration"], client=client, batch=1,
                        progress=False)  # warm every worker (imports, caches, the reference)
        table = {"payload": np.linspace(0.0, 8.0, RUNS).tolist()}
        real = _timed(client, tracking, table, ["position_rms", "torque_peak"], workers)
        idle = _timed(client, empty, {"i": list(range(EMPTY))}, ["zero"], workers, batch=1)
        return real, idle
    finally:
        client.close()
        cluster.close()


def main():
    print(f"load (uptime): {os.getloadavg()[0]:.2f} {os.getloadavg()[1]:.2f} {os.getloadavg()[2]:.2f}; "
          f"{os.cpu_count()} cores")
    rows = {w: _measure(w) for w in (1, 2)}
    one, two = rows[1][0], rows[2][0]
    assert one["result"][["position_rms", "torque_peak"]].equals(two["result"][["position_rms", "torque_peak"]])
    print(f"\nstudy: {RUNS} runs of computed torque, 30 s at 1 kHz each "
          f"(mean compute {one['compute'] / RUNS * 1e3:.1f} ms per run on 1 worker)\n")
    print("| workers | study | wall s | runs/s | tasks | compute s | overhead per task ms | overhead / compute |")
    print("|---:|---|---:|---:|---:|---:|---:|---:|")
    for w, (real, idle) in rows.items():
        for name, m in (("tracking", real), (f"empty, batch=1 ({EMPTY})", idle)):
            print(f"| {w} | {name} | {m['wall']:.2f} | {m['runs/s']:.1f} | {m['tasks']} | {m['compute']:.2f} | "
                  f"{m['overhead'] * 1e3:.2f} | {100 * m['fraction']:.1f} % |")
    print(f"\nspeed-up of 2 workers over 1 (wall of the tracking study): {one['wall'] / two['wall']:.2f}")
    print(f"load (uptime) after: {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    main()
