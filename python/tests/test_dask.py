"""hydroservo.dask.batch on a LocalCluster (threads and processes): the same DataFrame as
hydroservo.batch, in chunks; a worker killed mid-batch loses and duplicates nothing."""

import os
import signal

import pandas as pd
import pytest

distributed = pytest.importorskip("distributed")
from distributed import Client, LocalCluster  # noqa: E402

import hydroservo as hs  # noqa: E402
import hydroservo.dask  # noqa: E402

# Rows 39 and 40 are refused (stiction over its range): their messages name their rows in the
# whole table, whatever chunk they were in.
ROWS = [{"coulomb": 0.01 * k, "stiction": 0.026 * k} for k in range(1, 41)]
BASE = hs.Scenario.preset("default").with_run(cycles=1)


@pytest.mark.parametrize("processes", [False, True])
def test_dask_batch_equals_the_local_batch(processes):
    expected = hs.batch(ROWS, base=BASE)
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=processes, dashboard_address=None) as cluster, \
            Client(cluster) as client:
        got = hydroservo.dask.batch(client, ROWS, base=BASE, chunk=7)
        pd.testing.assert_frame_equal(got, expected)
        assert list(got["status"][-2:]) == ["refused", "refused"] and got["message"][39].startswith("row 40: ")
        scenarios = [BASE.with_params(**r) for r in ROWS[:9]]
        pd.testing.assert_frame_equal(hydroservo.dask.batch(client, scenarios, chunk=4), hs.batch(scenarios))


def test_a_worker_killed_mid_batch_loses_nothing():
    rows = [{"mass": 1 + k / 50} for k in range(60)]
    base = hs.Scenario.preset("default").with_run(cycles=3)
    expected = hs.batch(rows, base=base)
    killed = []
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster, \
            Client(cluster) as client:
        pids = client.run(os.getpid)

        def progress(done, total):
            # After the first chunk comes back, a worker process dies (the nanny starts another).
            if not killed:
                pid = sorted(pids.values())[0]
                os.kill(pid, signal.SIGKILL)
                killed.append(pid)
        got = hydroservo.dask.batch(client, rows, base=base, chunk=3, progress=progress)
    assert killed
    pd.testing.assert_frame_equal(got, expected)
    assert got["status"].eq("ok").all() and len(got) == len(rows)
