"""Many independent items at once (episodes, learner sweeps): local processes, or a Dask cluster.

One example::

    from sparta_bt.run.pool import run_all

    results = run_all(square, range(10), workers=2)          # each item in its own process
    results = run_all(square, range(10), scheduler="tcp://10.0.0.5:8786")   # on a Dask cluster

``fn`` is a module-level function (it is pickled to the processes); a script that calls
:func:`run_all` with ``workers`` > 1 does so under ``if __name__ == "__main__":`` (the
processes are spawned, and import the script again). The results come back in
item order; an item whose ``fn`` raised, or whose process died twice, is a :class:`Failed`
in its place, never dropped. ``on_result(index, result)`` is called as each item finishes (so
a caller can write what is done, and resume from it after an interruption).

- ``workers=1`` without a scheduler runs the items one after another in this process: the
  serial run that the others equal, item for item.
- Otherwise, locally: every item runs in a fresh process (``spawn``; PyBullet keeps its
  state per process, and a crash or a kill takes only its own item down), at most
  ``workers`` at once (default: the machine's cores). A process that dies without a
  result is started again once (``retries``), then its item is a :class:`Failed`.
- With ``scheduler`` (a Dask ``distributed`` scheduler's address): the same items as Dask
  futures, ``retries`` passed to Dask, which also reschedules the items of a worker that
  dies. Use workers with one thread each (``dask worker --nthreads 1``): one simulation
  per process at a time.
"""

from __future__ import annotations

import multiprocessing as mp
import os
import time
from dataclasses import dataclass
from typing import Any, Callable, Iterable


@dataclass
class Failed:
    """An item that gave no result: what went wrong, in one line."""

    error: str


def run_all(
    fn: Callable[[Any], Any],
    items: Iterable,
    workers: int | None = None,
    scheduler: str | None = None,
    on_result: Callable[[int, Any], None] | None = None,
    retries: int = 1,
) -> list:
    """``fn(item)`` for every item, in item order (see the module docstring)."""
    items = list(items)
    done = on_result or (lambda i, r: None)
    if scheduler is not None:
        return _dask(fn, items, scheduler, done, retries)
    workers = workers or os.cpu_count() or 1
    if workers == 1:
        out = []
        for i, item in enumerate(items):
            try:
                r = fn(item)
            except Exception as exc:  # the item's own error, as a worker would report it
                r = Failed(f"{type(exc).__name__}: {exc}")
            out.append(r)
            done(i, r)
        return out
    return _processes(fn, items, workers, done, retries)


def _child(fn, item, conn) -> None:
    try:
        conn.send((True, fn(item)))
    except Exception as exc:
        conn.send((False, f"{type(exc).__name__}: {exc}"))
    finally:
        conn.close()


def _processes(fn, items, workers, done, retries) -> list:
    ctx = mp.get_context("spawn")
    out: list = [None] * len(items)
    tries = [0] * len(items)
    todo = list(range(len(items)))
    running: dict[int, tuple] = {}
    while todo or running:
        while todo and len(running) < workers:
            i = todo.pop(0)
            recv, send = ctx.Pipe(duplex=False)
            p = ctx.Process(target=_child, args=(fn, items[i], send), daemon=True)
            p.start()
            send.close()
            tries[i] += 1
            running[i] = (p, recv)
        time.sleep(0.02)
        for i, (p, recv) in list(running.items()):
            got = None
            try:
                if recv.poll():
                    got = recv.recv()
            except (EOFError, OSError):
                got = None
            if got is None and p.is_alive():
                continue
            p.join(timeout=5.0)
            recv.close()
            del running[i]
            if got is not None:
                ok, value = got
                out[i] = value if ok else Failed(value)
            elif tries[i] <= retries:
                todo.insert(0, i)  # the process died without a result: once more
                continue
            else:
                out[i] = Failed(f"its worker process died {tries[i]} times (last exit code {p.exitcode})")
            done(i, out[i])
    return out


def _dask(fn, items, scheduler, done, retries) -> list:
    from distributed import Client, as_completed

    out: list = [None] * len(items)
    with Client(scheduler) as client:
        futures = [client.submit(fn, item, retries=retries, pure=False) for item in items]
        index = {f.key: i for i, f in enumerate(futures)}
        for fut in as_completed(futures):
            i = index[fut.key]
            try:
                out[i] = fut.result()
            except Exception as exc:
                out[i] = Failed(f"{type(exc).__name__}: {exc}")
            done(i, out[i])
    return out
