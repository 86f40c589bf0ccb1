"""Where a sweep's trials run: local processes, or a Ray cluster (docs/sweeps.md).

A backend maps a picklable function over the trials and yields the results as they
complete, in any order; the sweep (:func:`motiontree.sweep.run_sweep`) stores them. Neither
backend schedules anything itself: :class:`LocalBackend` hands the trials to a
:class:`concurrent.futures.ProcessPoolExecutor`, :class:`RayBackend` submits each as a Ray
task with its resource request (one CPU) and Ray's own retries (a worker that dies is
replaced and its trial run again, ``max_retries`` times).

Example::

    with RayBackend(num_cpus=2) as ray_backend:          # a local Ray instance on 127.0.0.1
        run_sweep(sweep, out="out/sweeps/table2", backend=ray_backend)
"""

from __future__ import annotations

import logging
import os
import signal
import sys
import time
from collections.abc import Callable, Iterable, Iterator
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from pathlib import Path
from typing import Any

from motiontree.sweep.spec import SweepSpecError

BACKENDS = ("local", "ray")
LOOPBACK_ENV = "RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER"
"""Ray's switch between a single-machine instance on 127.0.0.1 (``0``) and a node other
machines can join (its default on Linux)."""


class SweepBackendError(SweepSpecError):
    """A backend cannot be used (Ray not installed, no cluster at the address, ...)."""


def _ignore_sigint() -> None:
    """Workers leave Ctrl-C to the sweep, which stops them (the terminal sends SIGINT to the
    whole process group). A forked worker inherits its parent's Python signal handlers: an
    e-stop handler (``handle_signals``) or a recorder's SIGTERM handling would make the
    SIGTERM that ends a stopped sweep's running trial a no-op, so the worker gets the
    default SIGTERM / SIGUSR1 back."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    for sig in (signal.SIGTERM, signal.SIGUSR1):
        signal.signal(sig, signal.SIG_DFL)


class LocalBackend:
    """``workers`` processes on this machine (1: in this process, no pool — a debugger and
    a profiler see the trials). Nothing to start."""

    name = "local"

    def __init__(self, workers: int = 2) -> None:
        if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
            raise SweepBackendError(f"must be >= 1, got {workers!r}", field="workers")
        self.workers = workers
        self.startup_s = 0.0

    def start(self) -> float:
        return 0.0

    def close(self) -> None:
        return None

    def map_unordered(self, fn: Callable[[Any], Any], items: Iterable[Any]) -> Iterator[Any]:
        """``fn(item)`` for every item, yielded as each completes. Closing the iterator
        (Ctrl-C in the loop over it) cancels what has not run and ends the workers."""
        if self.workers == 1:
            for item in items:
                yield fn(item)
            return
        pool = ProcessPoolExecutor(max_workers=self.workers, initializer=_ignore_sigint)
        pending: set[Future[Any]] = set()
        try:
            pending = {pool.submit(fn, item) for item in items}
            while pending:
                done, pending = wait(pending, return_when=FIRST_COMPLETED)
                for f in done:
                    yield f.result()
        finally:
            for f in pending:
                f.cancel()
            if pending:
                _terminate(pool)
            pool.shutdown(wait=True, cancel_futures=True)

    def __enter__(self) -> LocalBackend:
        self.start()
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


TERMINATE_GRACE_S = 2.0
"""How long a stopped sweep's worker has to end on SIGTERM before it is killed."""


def _terminate(pool: ProcessPoolExecutor) -> None:
    """End the running trials of a stopped sweep (they are not stored; a re-run resumes):
    Python 3.14 has ``terminate_workers``, before it the pool's processes are ended one by
    one."""
    stop = getattr(pool, "terminate_workers", None)
    if stop is not None:
        stop()
        return
    processes = list((getattr(pool, "_processes", None) or {}).values())
    for p in processes:
        p.terminate()
    for p in processes:  # a worker that survives SIGTERM (a handler of its own) is killed
        p.join(TERMINATE_GRACE_S)
        if p.is_alive():
            p.kill()


def worker_env() -> dict[str, str]:
    """What a local Ray instance's workers need to import the motiontree this process runs:
    its source directory on ``PYTHONPATH`` when it is a checkout (not an installed
    package), with the rest of this process's ``PYTHONPATH`` made absolute."""
    import motiontree

    src = Path(motiontree.__file__).resolve().parents[1]
    paths = [] if src.name in ("site-packages", "dist-packages") else [str(src)]
    for p in os.environ.get("PYTHONPATH", "").split(os.pathsep):
        if p and str(Path(p).resolve()) not in paths:
            paths.append(str(Path(p).resolve()))
    return {"PYTHONPATH": os.pathsep.join(paths)} if paths else {}


def _call(fn: Callable[[Any], Any], item: Any) -> Any:
    return fn(item)


def _warm() -> int:
    """Import what a trial needs (MuJoCo, the runtime, the sweep's rows) in a Ray worker;
    returns its pid."""
    import motiontree.sweep.runner  # noqa: F401

    return os.getpid()


class RayBackend:
    """Trials as Ray tasks, one CPU each (``cpus_per_trial``), retried by Ray when a worker
    dies (``max_retries``).

    ``address``: an existing cluster (``ray://host:10001``, ``host:6379`` or ``auto``);
    without it a local instance is started on 127.0.0.1 with ``num_cpus`` CPUs (default: all)
    and shut down by :meth:`close`. A Ray already initialised in this process is used as it
    is and left running. ``runtime_env`` is passed to ``ray.init`` (a local instance gets
    :func:`worker_env` by default). ``warm``: :meth:`start` has every worker import what a
    trial needs (one task per CPU), so the start-up is counted apart from the sweep.
    """

    name = "ray"

    def __init__(
        self,
        *,
        address: str | None = None,
        num_cpus: int | None = None,
        cpus_per_trial: float = 1.0,
        max_retries: int = 3,
        runtime_env: dict[str, Any] | None = None,
        warm: bool = True,
    ) -> None:
        if num_cpus is not None and (isinstance(num_cpus, bool) or num_cpus < 1):
            raise SweepBackendError(f"must be >= 1, got {num_cpus!r}", field="workers")
        self.address = address
        self.num_cpus = num_cpus
        self.cpus_per_trial = cpus_per_trial
        self.max_retries = max_retries
        self.runtime_env = runtime_env
        self.warm = warm
        self.startup_s = 0.0
        self._started = False

    def ray_module(self) -> Any:
        """The ``ray`` module (imported here the first time: see :data:`LOOPBACK_ENV`)."""
        if self.address is None and "ray" not in sys.modules:
            # a local instance stays on the loopback interface: Ray then takes 127.0.0.1 as
            # the node's address (as it does on macOS and Windows) instead of the address
            # other machines reach it by; read when Ray is imported, inherited by its
            # processes
            os.environ.setdefault(LOOPBACK_ENV, "0")
        try:
            import ray
        except ImportError:
            raise SweepBackendError(
                "the ray backend needs Ray: pip install 'motiontree[ray]'", field="backend"
            ) from None
        return ray

    def start(self) -> float:
        """Connect to the cluster or start the local instance (and warm its workers);
        returns the seconds it took (also ``startup_s``)."""
        ray = self.ray_module()
        if ray.is_initialized():
            return 0.0
        t0 = time.perf_counter()
        kw: dict[str, Any] = {"logging_level": logging.WARNING, "log_to_driver": True}
        if self.address is None:
            env = self.runtime_env if self.runtime_env is not None else {"env_vars": worker_env()}
            kw.update(
                num_cpus=self.num_cpus,
                include_dashboard=False,
                runtime_env=env,
            )
        else:
            kw.update(address=self.address, runtime_env=self.runtime_env)
        try:
            ray.init(**kw)
        except (ConnectionError, RuntimeError, ValueError) as e:
            raise SweepBackendError(f"cannot start or reach Ray: {e}", field="address") from None
        self._started = True
        if self.warm:
            # one task per CPU, at once: every worker imports what a trial needs now, not
            # in its first trial (a local pool's workers fork with it imported)
            n = max(1, int(ray.cluster_resources().get("CPU", 1) // self.cpus_per_trial))
            warm = ray.remote(_warm).options(num_cpus=self.cpus_per_trial)
            ray.get([warm.remote() for _ in range(n)])
        self.startup_s = time.perf_counter() - t0
        if self.address is None:
            where = {n["NodeManagerAddress"] for n in ray.nodes()}
            if where != {"127.0.0.1"}:
                print(
                    f"motiontree sweep: the local Ray instance listens on {sorted(where)}, not "
                    f"only 127.0.0.1 (Ray was imported before the backend; set {LOOPBACK_ENV}=0 "
                    "before importing it)",
                    file=sys.stderr,
                )
        return self.startup_s

    @property
    def workers(self) -> int:
        ray = self.ray_module()
        if not ray.is_initialized():
            return self.num_cpus or os.cpu_count() or 1
        return int(ray.cluster_resources().get("CPU", 1) // self.cpus_per_trial)

    def close(self) -> None:
        if self._started:
            self.ray_module().shutdown()
            self._started = False

    def map_unordered(self, fn: Callable[[Any], Any], items: Iterable[Any]) -> Iterator[Any]:
        """``fn(item)`` as Ray tasks, yielded as each completes; closing the iterator
        cancels the tasks still queued or running."""
        ray = self.ray_module()
        self.start()
        task = ray.remote(_call).options(
            num_cpus=self.cpus_per_trial, max_retries=self.max_retries, retry_exceptions=False
        )
        fn_ref = ray.put(fn)
        pending = [task.remote(fn_ref, item) for item in items]
        try:
            while pending:
                ready, pending = ray.wait(pending, num_returns=1)
                # everything else already finished comes along: one wait per batch, not
                # per trial, over thousands of refs
                more: list[Any] = []
                if pending:
                    more, pending = ray.wait(pending, num_returns=len(pending), timeout=0)
                for ref in [*ready, *more]:
                    yield ray.get(ref)
        finally:
            for ref in pending:
                ray.cancel(ref, force=True)

    def __enter__(self) -> RayBackend:
        self.start()
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def make_backend(name: str, *, workers: int | None = None, address: str | None = None) -> Any:
    """A backend by name (``local`` or ``ray``), as the command line asks for one."""
    if name == "local":
        if address is not None:
            raise SweepBackendError("--address is for the ray backend", field="address")
        return LocalBackend(workers if workers is not None else min(2, os.cpu_count() or 1))
    if name == "ray":
        if address is not None and workers is not None:
            print("motiontree sweep: --workers is ignored with --address", file=sys.stderr)
        return RayBackend(address=address, num_cpus=workers if address is None else None)
    raise SweepBackendError(
        f"unknown backend {name!r}; known: {', '.join(BACKENDS)}", field="backend"
    )
