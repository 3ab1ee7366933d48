"""Where rollouts run: in this process, in local worker processes, or on a Ray cluster.

Every backend has ``map(fn, args_list) -> list`` (results in the order of
``args_list``) and ``close()``. Work items are pure functions of their
arguments (evolution's :func:`spinalcpg.evolution.fitness.evaluate_genome`, the
robustness table's :func:`spinalcpg.tasks.robustness.evaluate`), so every
backend returns the same numbers.
"""

from __future__ import annotations

import multiprocessing
import os
import socket
from collections.abc import Callable, Sequence
from concurrent.futures import ProcessPoolExecutor

BACKENDS = ("local", "ray")


class SerialBackend:
    """Evaluates in the calling process (``--workers 1``)."""

    workers = 1

    def map(self, fn: Callable, args_list: Sequence[tuple]) -> list:
        return [fn(*args) for args in args_list]

    def close(self) -> None:
        pass


class LocalBackend:
    """A pool of ``workers`` local processes (``spawn``: no state inherited from the parent).

    Args:
        workers: number of processes, >= 2 (use :class:`SerialBackend` for 1).
    """

    def __init__(self, workers: int) -> None:
        if workers < 2:
            raise ValueError(f"workers must be >= 2 for a process pool, got {workers!r}")
        self.workers = workers
        self._pool = ProcessPoolExecutor(max_workers=workers, mp_context=multiprocessing.get_context("spawn"))

    def map(self, fn: Callable, args_list: Sequence[tuple]) -> list:
        futures = [self._pool.submit(fn, *args) for args in args_list]
        try:
            return [f.result() for f in futures]
        except BaseException:
            for f in futures:
                f.cancel()
            raise

    def close(self) -> None:
        self._pool.shutdown(wait=True, cancel_futures=True)


class RayBackend:
    """Ray tasks on a cluster (``address``) or a local Ray instance started here (None).

    Args:
        address: a Ray cluster address (``ray://host:10001`` or ``host:6379``,
            or ``"auto"``); None starts a local instance with ``num_cpus``.
        num_cpus: CPUs of a local instance (ignored with an address); None = all.

    Raises:
        ValueError: an address that is not ``host:port``, ``ray://host:port`` or ``"auto"``.
        RuntimeError: if Ray is not installed, or nothing answers at the address.
    """

    def __init__(self, address: str | None = None, num_cpus: int | None = None) -> None:
        try:
            import ray
        except ImportError:
            raise RuntimeError("--backend ray needs Ray: pip install 'spinalcpg[ray]' (or pip install ray)") from None
        self._ray = ray
        self._started = not ray.is_initialized()
        if self._started:
            if address and address != "auto":
                check_reachable(address)
            kwargs = {"address": address} if address else {"num_cpus": num_cpus}
            ray.init(include_dashboard=False, log_to_driver=False, **kwargs)
        self.workers = int(ray.cluster_resources().get("CPU", 1))
        self._remote = {}

    def map(self, fn: Callable, args_list: Sequence[tuple]) -> list:
        remote = self._remote.get(fn)
        if remote is None:
            remote = self._remote[fn] = self._ray.remote(fn)
        refs = [remote.remote(*args) for args in args_list]
        try:
            return self._ray.get(refs)
        except BaseException:
            for ref in refs:
                self._ray.cancel(ref, force=True)
            raise

    def close(self) -> None:
        if self._started:
            self._ray.shutdown()


#: Seconds to wait for a Ray cluster's port to answer before refusing the address.
CONNECT_TIMEOUT_S = 5.0


def check_reachable(address: str) -> None:
    """Refuse in one line, within :data:`CONNECT_TIMEOUT_S`, a Ray ``address`` where no server listens
    (instead of Ray's minutes of retries and warnings).

    Raises:
        ValueError: ``address`` is not ``host:port`` or ``ray://host:port`` (port 1..65535).
        RuntimeError: nothing accepts a TCP connection there.
    """
    host, _, port = address.removeprefix("ray://").rpartition(":")
    if not host or not port.isdigit() or not 1 <= int(port) <= 65535:
        raise ValueError(f"--address must be host:port, ray://host:port or auto, got {address!r}")
    try:
        socket.create_connection((host.strip("[]"), int(port)), timeout=CONNECT_TIMEOUT_S).close()
    except OSError as exc:
        raise RuntimeError(f"--address {address}: no Ray cluster answers there "
                           f"({exc.strerror or type(exc).__name__})") from None


def make_backend(name: str, workers: int | None = None, address: str | None = None):
    """The backend for ``--backend`` / ``--workers`` / ``--address``.

    Args:
        name: ``"local"`` or ``"ray"``.
        workers: local processes (default: all cores, ``os.cpu_count()``); for
            ``ray`` without an address, the CPUs of the local Ray instance.
        address: Ray cluster address (``ray`` only).

    Raises:
        ValueError: unknown backend, workers < 1, or an address with ``local``.
    """
    if name not in BACKENDS:
        raise ValueError(f"backend must be one of {list(BACKENDS)}, got {name!r}")
    if workers is not None and workers < 1:
        raise ValueError(f"workers must be >= 1, got {workers!r}")
    if name == "ray":
        return RayBackend(address, workers)
    if address is not None:
        raise ValueError(f"address is only used with backend 'ray', got address={address!r} with 'local'")
    workers = workers or os.cpu_count() or 1
    return SerialBackend() if workers == 1 else LocalBackend(workers)
