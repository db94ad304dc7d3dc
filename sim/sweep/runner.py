"""Running the points of a sweep on local processes or a dask.distributed cluster.

Points are independent; each finished point goes to the `SweepStore` at once, in completion order.
The model travels to the workers as its JSON record, so it is identified (or read from cache) once.
"""

from __future__ import annotations

import multiprocessing
import os
import select
import sys
import threading
import time
from collections.abc import Callable, Iterable, Iterator
from concurrent.futures import ProcessPoolExecutor, as_completed
from typing import Any

from tqdm import tqdm

from sloshtray.errors import InputError
from sloshtray.sim.sweep.grid import SweepPoint
from sloshtray.sim.sweep.point import SweepOptions, evaluate_point
from sloshtray.sim.sweep.store import SweepStore
from sloshtray.threads import one_blas_thread

DASK_TIMEOUT = 5  # [s] to connect to a scheduler


def _single_threaded() -> None:
    """Worker initialiser: the sweep is parallel over points, so each process uses one BLAS thread
    (threaded BLAS on the planner's small matrices is 100x slower on a loaded machine)."""
    one_blas_thread()  # the limit holds from here on: this worker never leaves it


def _local_worker(caller: int) -> None:
    """Initialiser of a local worker process: one BLAS thread, and death with the sweep's process
    (``caller``), so a SIGKILLed sweep leaves no worker holding the caller's pipes."""
    _single_threaded()
    threading.Thread(target=_exit_after, args=(caller,), daemon=True).start()


def _exit_after(caller: int) -> None:
    """Exit this process when ``caller`` ends: woken by its pidfd (Linux), else polled each 0.2 s.

    (The parent of a worker is the forkserver, which itself waits for its workers, so the parent-death
    signal of Linux would never fire.)"""
    try:
        select.select([os.pidfd_open(caller)], [], [])
    except ProcessLookupError:
        pass
    except (AttributeError, OSError):
        while _alive(caller):
            time.sleep(0.2)
    os._exit(1)


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def _worker_context() -> multiprocessing.context.BaseContext:
    """Workers forked from a forkserver that has imported the sweep's code once: a fresh
    single-threaded interpreter (a fork of this process, with its threads - a dask client, gmsh's
    lock, BLAS pools - could inherit a held lock and hang), and no import per worker, nor per sweep
    of the same process (the forkserver lives as long as its caller)."""
    if "forkserver" not in multiprocessing.get_all_start_methods():
        return multiprocessing.get_context("spawn")
    context = multiprocessing.get_context("forkserver")
    context.set_forkserver_preload([evaluate_point.__module__])
    return context


def _local_results(
    model_record: dict[str, Any], points: list[SweepPoint], options: SweepOptions, workers: int
) -> Iterator[dict[str, Any]]:
    if workers == 1:
        with one_blas_thread():
            for point in points:
                yield evaluate_point(model_record, point, options)
        return
    with ProcessPoolExecutor(
        workers, mp_context=_worker_context(), initializer=_local_worker, initargs=(os.getpid(),)
    ) as pool:
        futures = [pool.submit(evaluate_point, model_record, p, options) for p in points]
        try:
            for future in as_completed(futures):
                yield future.result()
        except BaseException:
            for future in futures:
                future.cancel()
            raise


def _dask_results(
    model_record: dict[str, Any], points: list[SweepPoint], options: SweepOptions, address: Any
) -> Iterator[dict[str, Any]]:
    from distributed import Client
    from distributed import as_completed as dask_as_completed

    try:
        client = Client(address, timeout=DASK_TIMEOUT)
    except (OSError, TimeoutError) as exc:
        raise InputError(
            f"Cannot reach the dask scheduler at {address!r} within {DASK_TIMEOUT} s ({exc})."
        ) from None
    with client:
        client.run(_single_threaded)
        record = client.scatter(model_record, broadcast=True)
        futures = [client.submit(evaluate_point, record, p, options, pure=False) for p in points]
        for future in dask_as_completed(futures):
            yield future.result()


def run_sweep(
    model_record: dict[str, Any],
    points: Iterable[SweepPoint],
    store: SweepStore,
    options: SweepOptions,
    *,
    workers: int = 1,
    dask_address: Any = None,
    progress: bool | None = None,
    on_row: Callable[[dict[str, Any]], None] | None = None,
) -> tuple[int, int]:
    """Compute the points the store does not hold yet; returns (computed, skipped).

    ``dask_address`` is a scheduler address or a ``distributed.LocalCluster``; otherwise the points
    run on ``workers`` local processes (1 = in this process).
    """
    points = list(points)
    todo = [p for p in points if not store.is_done(p)]
    skipped = len(points) - len(todo)
    if not todo:
        return 0, skipped
    if dask_address is not None:
        results = _dask_results(model_record, todo, options, dask_address)
    else:
        results = _local_results(model_record, todo, options, workers)
    show = sys.stderr.isatty() if progress is None else progress
    with tqdm(total=len(todo), desc="sweep", unit="pt", disable=not show, file=sys.stderr) as bar:
        for row in results:
            store.append(row)
            if on_row is not None:
                on_row(row)
            bar.update()
    return len(todo), skipped
