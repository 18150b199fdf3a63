#!/usr/bin/env python3
"""The Python module's figures, side by side in one process (docs/performance.md, issue 22):

1. overhead per run: hydroservo.run() against the same runs made by runScenario() in C++ in this
   process (_core.bench_cpp_runs), on a short run (so the fixed cost shows), interleaved rounds;
2. a batch of 1,000 default runs on 2 threads against 1;
3. hydroservo.dask.batch on a LocalCluster of 2 worker processes (1 thread each) against the serial
   hydroservo.batch (threads=1), 10,000 default runs;
4. resident memory after every 1,000 of 10,000 runs made one by one in this process.

    PYTHONPATH=build/python /usr/bin/python3 bench/python_batch.py [--quick]
"""

import os
import sys
import time

import hydroservo as hs
import hydroservo.dask
from hydroservo import _core


def rss_mib():
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE") / 2**20


def best_of(rounds, f):
    return min(f() for _ in range(rounds))


def main():
    quick = "--quick" in sys.argv
    print("load average at start: %.2f %.2f %.2f" % os.getloadavg())

    # 1. Per-run overhead on a short run (20 output samples).
    short = hs.Scenario.preset("default").with_run(duration=3, output_step=0.15)
    n = 200 if quick else 2000
    py_runs, cpp_runs = [], []
    for _ in range(5):
        t = time.perf_counter()
        for _ in range(n):
            hs.run(short)
        py_runs.append((time.perf_counter() - t) / n)
        cpp_runs.append(_core.bench_cpp_runs(short._c, n) / n)
    py, cpp = min(py_runs), min(cpp_runs)
    print("1. per run (best of 5 x %d, %d samples each): hydroservo.run %.1f us, C++ runScenario %.1f us, "
          "overhead %.1f us" % (n, len(hs.run(short).samples), py * 1e6, cpp * 1e6, (py - cpp) * 1e6))

    # 2. 1,000 default runs, 2 threads against 1.
    rows = [{"mass": 1 + k / 1000} for k in range(200 if quick else 1000)]
    one = best_of(3, lambda: timed(lambda: hs.batch(rows, base="default", threads=1)))
    two = best_of(3, lambda: timed(lambda: hs.batch(rows, base="default", threads=2)))
    print("2. batch of %d default runs: 1 thread %.2f s, 2 threads %.2f s, speed-up %.2fx" % (len(rows), one, two,
                                                                                              one / two))

    # 3. Dask LocalCluster of 2 processes against the serial batch.
    from distributed import Client, LocalCluster
    big = [{"mass": 1 + k / 10000} for k in range(1000 if quick else 10000)]
    serial = timed(lambda: hs.batch(big, base="default", threads=1))
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster, \
            Client(cluster) as client:
        client.run(lambda: __import__("hydroservo").run("default"))   # import and warm each worker
        dask = timed(lambda: hydroservo.dask.batch(client, big, base="default", chunk=256))
    print("3. %d default runs: serial batch %.2f s, Dask 2 workers %.2f s, speed-up %.2fx" % (len(big), serial, dask,
                                                                                              serial / dask))

    # 4. Memory after many runs in one process.
    marks = []
    s = hs.Scenario.preset("default")
    for k in range(1000 if quick else 10000):
        hs.run(s)
        if (k + 1) % (100 if quick else 1000) == 0:
            marks.append(rss_mib())
    print("4. resident memory after each tenth of %d runs (MiB): %s" % (1000 if quick else 10000,
                                                                       " ".join("%.1f" % m for m in marks)))
    print("load average at end: %.2f %.2f %.2f" % os.getloadavg())


def timed(f):
    t = time.perf_counter()
    f()
    return time.perf_counter() - t


if __name__ == "__main__":
    main()
