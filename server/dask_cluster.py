"""Where ensembles and sweeps run: a Dask cluster, local by default, a scheduler by address.

With no scheduler address a ``LocalCluster`` of worker processes (one thread each: the numeric
core holds the GIL) sized to the machine is started on first use. ``tcp://host:port`` connects
to an existing scheduler instead (the docker-compose deployment's). Workers import the project
as installed packages and compile the numeric core into the same numba cache as the server (the
digest-named directory under ``NUMBA_CACHE_DIR``, default ``~/.cache/glidestation/numba``), so
only the first worker on a machine ever compiles.

``TaskBatch`` submits one task per member or point and yields results as they finish; a task
that raised comes back as its failure record, not as the end of the batch; ``cancel`` drops
what is left.
"""

from __future__ import annotations

import logging
import os
import threading
from collections.abc import Iterator

from distributed import Client, LocalCluster, as_completed

from .batch_tasks import Record, Work

log = logging.getLogger("glidestation.dask")


def default_workers() -> int:
    return os.cpu_count() or 1


def connect(scheduler: str | None = None, workers: int | None = None) -> Client:
    """A client of the scheduler at ``scheduler``, or of a new local cluster of processes."""
    if scheduler:
        return Client(scheduler, timeout="20s")
    cluster = LocalCluster(
        n_workers=workers or default_workers(),
        threads_per_worker=1,
        processes=True,
        dashboard_address=None,
        host="127.0.0.1",
    )
    return Client(cluster)


def close(client: Client) -> None:
    """Close the client, and the local cluster if it made one."""
    cluster = client.cluster
    client.close()
    if cluster is not None:
        cluster.close()


class ClusterHandle:
    """One client for the server, made when the first job needs it (starting a local cluster
    takes seconds, the server's start should not)."""

    def __init__(self, scheduler: str | None, workers: int | None) -> None:
        self.scheduler = scheduler
        self.workers = workers
        self._client: Client | None = None
        self._lock = threading.Lock()

    def client(self) -> Client:
        with self._lock:
            if self._client is None:
                self._client = connect(self.scheduler, self.workers)
                log.info("Dask cluster: %s", self._client.scheduler.address)
            return self._client

    def close(self) -> None:
        with self._lock:
            if self._client is not None:
                close(self._client)
                self._client = None


class TaskBatch:
    """The tasks of ``work`` on the cluster; its shared arguments are scattered once."""

    def __init__(self, client: Client, work: Work, prefix: str) -> None:
        self.client = client
        self.work = work
        self.cancelled = threading.Event()
        shared = client.scatter(list(work.shared)) if work.shared else []
        # pure=False: a task with the same arguments is still its own task (keys are unique)
        self.futures = {
            client.submit(work.fn, *shared, *args, key=f"{prefix}-{key}", pure=False): key
            for key, args in work.tasks
        }

    def results(self) -> Iterator[tuple[int, Record]]:
        """(key, record) as each task finishes; a task that raised gives its failure record."""
        for future in as_completed(list(self.futures)):
            if self.cancelled.is_set():
                break
            key = self.futures[future]
            if future.status == "error":
                error = future.exception()
                yield key, self.work.failed(key, self.work.args(key), error)
            elif future.status == "finished":
                yield key, future.result()
            future.release()

    def cancel(self) -> None:
        self.cancelled.set()
        self.client.cancel(list(self.futures))
