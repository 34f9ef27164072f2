"""Where batches of independent work run: in this process, on local worker processes, or on a
Dask distributed cluster. Each engine calls ``fn(shared, task)`` for every task and yields the
results as they finish (in any order); the caller writes them as they arrive.

* **Serial** (one worker, or one task): in this process.
* **Local processes** (``workers > 1``): a ``spawn`` process pool; a worker imports limstab
  once and loads each compiled library once (the compile cache is shared and locked,
  :mod:`limstab.models.util.jit`), then runs many tasks.
* **Dask** (``scheduler = "tcp://host:port"``): the tasks are submitted to the cluster's
  scheduler through a ``dask.distributed.Client``, each with its copy of ``shared``.
  The workers need the same limstab installed (they import ``fn`` by name). A worker that dies
  takes its running task with it, and the scheduler runs the task again elsewhere: a result is
  yielded once per task (its future completes once), so a lost worker loses no task and
  repeats none in the output.
"""

from __future__ import annotations

import multiprocessing
import os
import pickle
import socket
from concurrent.futures import ProcessPoolExecutor, as_completed
from concurrent.futures.process import BrokenProcessPool

from limstab.models.errors import InputError, one_line

__all__ = ["ClusterError", "connect", "run_tasks"]

CONNECT_TIMEOUT = "20s"
"""How long :func:`connect` waits for a scheduler that accepted the connection to answer."""
PROBE_TIMEOUT = 5.0
"""s: how long :func:`connect` waits for a TCP scheduler's port to accept a connection."""


class ClusterError(RuntimeError):
    """The workers could not run the work (a Dask scheduler went away, a task was lost on every
    worker it was given to, a local worker process died): what failed; the results already
    yielded stand. Exit code 4."""


def one_thread_per_worker() -> None:
    """A local worker process's initializer: its mapped evaluations run on one thread
    (:data:`limstab.models.util.jit.THREADS_ENV`), as the worker processes fill the cores."""
    from limstab.models.util.jit import THREADS_ENV

    os.environ[THREADS_ENV] = "1"


def run_tasks(fn, shared, tasks: list, workers: int = 1, client=None):
    """Yield ``fn(shared, task)`` for each of ``tasks`` as they finish (module docstring): on
    the Dask cluster of ``client`` (:func:`connect`), else on ``workers`` local processes."""
    if client is not None:
        yield from _dask(fn, shared, tasks, client)
    elif workers > 1 and len(tasks) > 1:
        ctx = multiprocessing.get_context("spawn")
        pool = ProcessPoolExecutor(min(workers, len(tasks)), mp_context=ctx,
                                   initializer=one_thread_per_worker)
        try:
            futures = [pool.submit(fn, shared, t) for t in tasks]
            for f in as_completed(futures):
                try:
                    result = f.result()
                except BrokenProcessPool as e:  # a worker killed (out of memory, a signal)
                    raise ClusterError(f"a local worker process died ({one_line(e)}); the "
                                       "results written so far stand: run the same command "
                                       "again to resume, with fewer --workers if memory ran "
                                       "out") from None
                yield result
        finally:  # on an error or an abandoned run, do not wait for the queued tasks
            pool.shutdown(wait=False, cancel_futures=True)
    else:
        for t in tasks:
            yield fn(shared, t)


def connect(scheduler: str):
    """A ``dask.distributed.Client`` of the scheduler at ``scheduler`` (``tcp://host:port``);
    an :class:`InputError` naming ``--scheduler`` where dask is not installed or nothing
    answers there."""
    try:
        from distributed import Client
    except ImportError:
        raise InputError(f"--scheduler = {scheduler!r} needs dask.distributed, which is not "
                         "installed: pip install 'limstab[cluster]'") from None
    from distributed.comm import parse_address, parse_host_port

    def bad(why):
        return InputError(f"--scheduler = {scheduler!r}: {why}; give the address the scheduler "
                          "prints, e.g. tcp://10.0.0.5:8786")

    try:
        scheme, location = parse_address(scheduler)
        if scheme == "tcp":  # a refused or unanswered port, told in a second, not a timeout
            with socket.create_connection(parse_host_port(location), timeout=PROBE_TIMEOUT):
                pass
    except (OSError, ValueError, TypeError) as e:
        raise bad(f"no Dask scheduler answers there ({one_line(e)})") from None
    try:
        return Client(scheduler, timeout=CONNECT_TIMEOUT)
    except (OSError, TimeoutError, ValueError) as e:
        raise bad(f"no Dask scheduler answers there ({one_line(e)})") from None


def _cluster_failures() -> tuple:
    """The exceptions by which a Dask cluster fails to run a task (not the task's own)."""
    from concurrent.futures import CancelledError

    from distributed import KilledWorker
    from distributed.client import ClosedClientError

    # ImportError, UnpicklingError: a worker without limstab (or another version of it)
    return (KilledWorker, CancelledError, ClosedClientError, OSError, TimeoutError, ImportError,
            pickle.UnpicklingError)


def _dask(fn, shared, tasks, client):
    from distributed import as_completed as completed

    failures = _cluster_failures()
    if not tasks:
        return
    # ``shared`` goes with each task (a case is a few kB): scattered data lost with the
    # workers that held it would fail every task still to run
    futures = [client.submit(fn, shared, t, pure=False) for t in tasks]
    address = client.scheduler.address
    try:
        done = completed(futures)
        while True:
            try:
                f = next(done, None)
                result = None if f is None else f.result()
            except failures as e:  # a task lost on every worker it was given, a lost scheduler
                hint = (" (do the workers have the same limstab installed?)"
                        if isinstance(e, (ImportError, pickle.UnpicklingError)) else "")
                raise ClusterError(f"the Dask cluster at {address} could not run a task "
                                   f"({type(e).__name__}: {one_line(e)}){hint}; the results "
                                   "written so far stand: run the same command again to "
                                   "resume") from None
            if f is None:
                return
            f.release()
            yield result
    finally:
        for g in futures:  # on an error or an abandoned generator, free the cluster
            g.cancel()
