"""Throughput of the Monte Carlo (issue 12). Run with the others by
``python tests/benchmarks/run.py`` or alone: ``python tests/benchmarks/run.py montecarlo``
(optional: the number of samples per engine, default 8: ``... montecarlo 16``).

Prints, in one run, on the embedded default Monte Carlo case (the default impact case with
scattered speed, obliquity, angle of attack and soil strength), with the compiled code cached
(a warm-up sample in this process and one in each worker first):

(j) samples per second on 1 local worker (this process), on 2 local worker processes, and
    on a Dask ``LocalCluster`` of 2 worker processes on 127.0.0.1; the speed-up from 1 to 2
    workers (goal 1.8x) and the Dask overhead per sample against the local processes (the
    same samples, so the same work: the difference is the engine's);
(k) the time of a 1000-sample run estimated from the 2-worker rate, and the spread of the
    per-sample times (the slowest samples bound the speed-up of a short run).
"""

from __future__ import annotations

import os
import statistics
import sys
import time

from limstab.design.case import load_penetration_case
from limstab.design.montecarlo import run_montecarlo, run_sample

SEED = 0


def main(samples: int = 8) -> None:
    from importlib.resources import files

    case = load_penetration_case(str(files("limstab.design.cases") / "montecarlo_default.toml"))
    print(f"\n(j) Monte Carlo throughput, default case, {samples} samples per engine "
          f"(seed {SEED}), {os.cpu_count()} cores")
    t0 = time.perf_counter()
    run_sample(case, SEED, samples + 1)  # warm-up: loads (or compiles) the code in this process
    print(f"warm-up sample in this process: {time.perf_counter() - t0:.1f} s")

    per = []
    t0 = time.perf_counter()
    for i in range(samples):
        t = time.perf_counter()
        run_sample(case, SEED, i)
        per.append(time.perf_counter() - t)
    t_one = time.perf_counter() - t0

    # the pool's workers load the code on their first sample: a warm-up run of 2 samples first
    run_montecarlo(case, 2, seed=SEED + 1, workers=2, batch=1)
    t0 = time.perf_counter()
    two = run_montecarlo(case, samples, seed=SEED, workers=2, batch=1)
    t_two = time.perf_counter() - t0

    t_dask = None
    try:
        import distributed
    except ImportError:
        print("dask.distributed is not installed: no Dask row (pip install 'limstab[cluster]')")
    else:
        with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                      host="127.0.0.1", dashboard_address=None,
                                      silence_logs=50) as cluster:
            addr = cluster.scheduler_address
            run_montecarlo(case, 2, seed=SEED + 1, batch=1, scheduler=addr)  # warm-up
            t0 = time.perf_counter()
            dask = run_montecarlo(case, samples, seed=SEED, batch=1, scheduler=addr)
            t_dask = time.perf_counter() - t0
        assert dask.rows == two.rows  # the same rows, bit for bit

    print(f"{'engine':34s} {'wall s':>8s} {'samples/s':>10s} {'per worker/s':>13s}")
    print(f"{'1 worker (this process)':34s} {t_one:8.1f} {samples / t_one:10.3f} "
          f"{samples / t_one:13.3f}")
    print(f"{'2 local worker processes':34s} {t_two:8.1f} {samples / t_two:10.3f} "
          f"{samples / t_two / 2:13.3f}")
    if t_dask is not None:
        print(f"{'Dask LocalCluster, 2 workers':34s} {t_dask:8.1f} {samples / t_dask:10.3f} "
              f"{samples / t_dask / 2:13.3f}")
    print(f"speed-up 1 -> 2 local workers: {t_one / t_two:.2f}x (goal 1.8x)")
    if t_dask is not None:
        print(f"Dask overhead per sample against local processes: "
              f"{(t_dask - t_two) / samples * 1e3:+.0f} ms ({t_dask / t_two:.3f}x the wall time)")
    print(f"\n(k) per-sample time on 1 worker: median {statistics.median(per):.1f} s, "
          f"min {min(per):.1f} s, max {max(per):.1f} s")
    print(f"estimated 1000-sample run on 2 local workers: {1000 * t_two / samples / 60:.0f} min")


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 8)
