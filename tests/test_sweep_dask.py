"""The same sweep on a Dask cluster (a 2-worker LocalCluster): the same table, and a
worker killed midway loses no point."""

from __future__ import annotations

import os
import signal
import threading
import time

import pytest

from flightopt import sweep
from sweep_helpers import same_rows, write_sweep

distributed = pytest.importorskip("distributed")

GRID = """
[grid]
"initial.altitude" = { start = 1000, stop = 20000, num = 12 }
"initial.velocity" = { values = [-100, 0, 10] }
"solver.method" = { values = ["shooting"] }
"""


@pytest.fixture(scope="module")
def cluster():
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    ) as c:
        yield c


def test_dask_cluster_gives_the_same_table(tmp_path, cluster):
    spec = sweep.load(write_sweep(tmp_path, GRID))
    inline = sweep.run(spec, chunk_size=4)
    on_dask = sweep.run(spec, scheduler=cluster.scheduler_address, chunk_size=4)
    assert same_rows(inline, on_dask)


def test_a_killed_worker_loses_no_points(tmp_path, cluster):
    spec = sweep.load(write_sweep(tmp_path, GRID))
    with distributed.Client(cluster.scheduler_address) as client:
        client.wait_for_workers(2, timeout=60)
        pids = client.run(os.getpid)
        killed = []

        def kill_one():
            # Wait until the cluster is busy with the sweep, then kill -9 one worker.
            deadline = time.monotonic() + 30
            while time.monotonic() < deadline:
                if any(client.processing().values()):
                    break
                time.sleep(0.01)
            time.sleep(0.2)
            victim = next(iter(pids.values()))
            os.kill(victim, signal.SIGKILL)
            killed.append(victim)

        killer = threading.Thread(target=kill_one)
        killer.start()
        table = sweep.run(spec, scheduler=cluster.scheduler_address, chunk_size=1)
        killer.join()
    assert killed, "no worker was killed"
    assert table["point"].to_pylist() == list(range(spec.size))
    assert set(table["status"].to_pylist()) == {"success"}
    assert same_rows(table, sweep.run(spec, chunk_size=12))
