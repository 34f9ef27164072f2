"""The Monte Carlo on a real Dask cluster (design/montecarlo/engines.py): a ``LocalCluster`` of a
scheduler and two worker processes on 127.0.0.1, each worker under a nanny that restarts it.

* The rows equal the serial run's bit for bit.
* One worker is killed (SIGKILL) while the run is in the middle: the run completes, and the file
  and the result hold every sample exactly once, equal to the serial run.
* A task that kills every worker it is given is a ``ClusterError`` (exit code 4 at the
  command line), not a traceback.
* An address where no scheduler answers is a named input error, before anything is written.
"""

from __future__ import annotations

import csv
import os
import signal
import sys

import pytest
from limstab.design.case import parse_penetration_case
from limstab.design.montecarlo import run_montecarlo
from limstab.design.montecarlo.engines import ClusterError, run_tasks
from limstab.models.errors import InputError

from .impact_cases import MONTECARLO_CASE as CASE

try:
    import tomllib
except ModuleNotFoundError:  # pragma: no cover - Python < 3.11
    import tomli as tomllib

import distributed  # noqa: E402  (a declared test dependency: a plain import, never a skip)

pytestmark = pytest.mark.slow


SAMPLES, SEED = 10, 9


@pytest.fixture(scope="module")
def case():
    return parse_penetration_case(tomllib.loads(CASE))


@pytest.fixture(scope="module")
def serial(case):
    return run_montecarlo(case, SAMPLES, seed=SEED, workers=1, batch=1)


def _local_cluster():
    """Two workers; a task whose worker dies is run again once (``allowed-failures = 1``), so
    one kill is survived and a task that kills every worker it is given fails fast."""
    import dask

    with dask.config.set({"distributed.scheduler.allowed-failures": 1}), \
            distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                     host="127.0.0.1", dashboard_address=None,
                                     silence_logs=50) as c:
        yield c


@pytest.fixture(scope="module")
def cluster():
    """The cluster the runs share."""
    yield from _local_cluster()


@pytest.fixture()
def doomed_cluster():
    """A cluster of its own for the test that kills every worker: whether (and when) the
    nannies bring the workers back is the cluster's business, and no other test waits on it
    (a CI run once saw a nanny close for good after the second kill)."""
    yield from _local_cluster()


def _die(shared, task):
    """A task that kills the worker process running it."""
    os._exit(1)


def _file_rows(path):
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


def test_cluster_rows_equal_the_serial_run(case, serial, cluster, tmp_path):
    out = str(tmp_path / "mc.csv")
    mc = run_montecarlo(case, SAMPLES, seed=SEED, batch=2, out=out,
                        scheduler=cluster.scheduler_address)
    assert mc.rows == serial.rows  # floats compared exactly
    assert sorted(int(r["sample"]) for r in _file_rows(out)) == list(range(SAMPLES))


def test_a_killed_worker_loses_no_sample_and_repeats_none(case, serial, cluster, tmp_path):
    """After the first result arrives (both workers are then busy: ten one-sample tasks on
    two workers), one worker process is killed; its task runs again on the other worker or
    on the restarted one."""
    out = str(tmp_path / "mc.csv")
    with distributed.Client(cluster.scheduler_address) as watcher:
        pids = watcher.run(os.getpid)  # worker address -> process id
    killed = []

    def progress(done, total):
        if done >= 1 and not killed:
            # a worker with a task in hand (the scheduler runs in this process: read its state)
            busy = [a for a, ws in list(cluster.scheduler.workers.items()) if ws.processing]
            assert busy, "no worker was running a task"
            os.kill(pids[busy[0]], signal.SIGKILL)
            killed.append(pids[busy[0]])

    mc = run_montecarlo(case, SAMPLES, seed=SEED, batch=1, out=out, progress=progress,
                        scheduler=cluster.scheduler_address)
    assert killed
    with distributed.Client(cluster.scheduler_address) as watcher:
        assert killed[0] not in watcher.run(os.getpid).values()  # it did die
    assert mc.rows == serial.rows
    samples = [int(r["sample"]) for r in _file_rows(out)]
    assert sorted(samples) == list(range(SAMPLES))  # each exactly once


def test_a_task_lost_on_every_worker_is_a_cluster_error(doomed_cluster):
    """The task is lost twice (the allowed failures plus one): a ClusterError saying what
    failed, not a traceback of the cluster's internals; the results before it stand."""
    import cloudpickle

    cloudpickle.register_pickle_by_value(sys.modules[__name__])  # the workers cannot import it
    with distributed.Client(doomed_cluster.scheduler_address) as client:
        # KilledWorker, or a cancellation where the scheduler gave up on the task first
        with pytest.raises(ClusterError, match=r"the Dask cluster at tcp://127\.0\.0\.1:\d+ "
                                               "could not run a task"):
            list(run_tasks(_die, None, [0], client=client))


def test_no_scheduler_there_is_a_named_input_error(case, tmp_path):
    out = tmp_path / "mc.csv"
    with pytest.raises(InputError, match=r"--scheduler = 'tcp://127.0.0.1:1'"):
        run_montecarlo(case, 2, scheduler="tcp://127.0.0.1:1", out=str(out))
    assert not out.exists()  # nothing written
