"""Throughput of a study (`scara.study.run_study`) on a local Dask cluster of 1 worker and of 2, in one run.

The study: computed torque along the report's 30 s path at 1 kHz (`scara.sim.simulate`, the reference
computed once per worker), one run per payload of a table of RUNS payloads in [0, 8] kg, keeping the
position and torque metrics. Each cluster is started first and warmed by a small study (the workers
import scara and load the compiled kernels from numba's cache), then the timed study runs with the
automatic batching, three times on each cluster, alternating (the machine's load, shared, changes
between the two otherwise).

Printed, as a markdown table: the wall time of the study (its fastest round), the runs per second,
the speed-up of 2 workers over 1 in each round (aim: >= 1.8 on two cores), and the scheduling overhead per task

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

RUNS = 160
"""Runs of the timed study."""
ROUNDS = 3
"""Rounds of the timed study on each cluster, alternated."""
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


def _warm(client):
    """A small study first: every worker imports scara, loads the kernels and builds the reference."""
    study.run_study(tracking, {"payload": [1.0, 2.0, 3.0, 4.0]}, ["duration"], client=client, batch=1, progress=False)


def main():
    print(f"load (uptime) before: {' '.join(f'{v:.2f}' for v in os.getloadavg())}; {os.cpu_count()} cores")
    clusters = {w: _client(w) for w in (1, 2)}
    try:
        for _, client in clusters.values():
            _warm(client)
        table = {"payload": np.linspace(0.0, 8.0, RUNS).tolist()}
        metrics = ["position_rms", "torque_peak"]
        rounds = {1: [], 2: []}
        for _ in range(ROUNDS):  # alternated, so that a change of the machine's load hits both alike
            for w, (_, client) in clusters.items():
                rounds[w].append(_timed(client, tracking, table, metrics, w))
        idle = {w: _timed(client, empty, {"i": list(range(EMPTY))}, ["zero"], w, batch=1)
                for w, (_, client) in clusters.items()}
    finally:
        for cluster, client in clusters.values():
            client.close()
            cluster.close()
    _report(rounds, idle)


def _report(rounds, idle):
    results = [m["result"][["position_rms", "torque_peak"]] for w in rounds for m in rounds[w]]
    assert all(r.equals(results[0]) for r in results)  # the same numbers on 1 and 2 workers
    ratios = [a["wall"] / b["wall"] for a, b in zip(rounds[1], rounds[2])]
    per_run = np.median([m["compute"] / RUNS for m in rounds[1]])
    print(f"\nstudy: {RUNS} runs of computed torque along the report's path, 30 s at 1 kHz each (median "
          f"compute {per_run * 1e3:.1f} ms per run on 1 worker), {ROUNDS} rounds alternating 1 and 2 workers\n")
    print("| workers | study | wall s | runs/s | tasks | compute s | overhead per task ms | overhead / compute |")
    print("|---:|---|---:|---:|---:|---:|---:|---:|")
    for w in (1, 2):
        best = min(rounds[w], key=lambda m: m["wall"])
        for name, m in (("tracking (fastest round)", best), (f"empty, batch=1 ({EMPTY} tasks)", idle[w])):
            fraction = f"{100 * m['fraction']:.1f} %" if m["compute"] > 0.01 * m["wall"] else "-"
            print(f"| {w} | {name} | {m['wall']:.2f} | {m['runs/s']:.1f} | {m['tasks']} | {m['compute']:.2f} | "
                  f"{m['overhead'] * 1e3:.2f} | {fraction} |")
    print(f"\nspeed-up of 2 workers over 1, per round: {', '.join(f'{r:.2f}' for r in ratios)} "
          f"(median {np.median(ratios):.2f})")
    print(f"load (uptime) after: {' '.join(f'{v:.2f}' for v in os.getloadavg())}")


if __name__ == "__main__":
    main()
