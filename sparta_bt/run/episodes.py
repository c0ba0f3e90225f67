"""Episodes: the same task run on many seeds (``sparta-bt eval-run``), one scene per seed.

Each episode is its own run folder ``runs_dir/TASK_SEED/``; with ``workers`` or a
``scheduler`` the episodes run in parallel processes or on a Dask cluster
(:mod:`.pool`), each in its own process, and give the same reports as one after another.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Iterable

from ..skeleton import TaskSkeleton
from ..task import Task
from .loop import execute
from .pool import Failed, run_all
from .prepare import learn_task, prepare
from .report import Report


@dataclass(frozen=True)
class Episode:
    """One episode to run: the task, its seed, the skeleton (or a tree file) and its run folder."""

    task: Task
    seed: int
    out_dir: str
    skeleton: TaskSkeleton | None = None
    tree_file: str | None = None


def run_episode(ep: Episode) -> Report:
    """Run one episode in simulation (in whatever process calls it)."""
    with prepare(ep.task, seed=ep.seed, skeleton=ep.skeleton, tree_file=ep.tree_file, out_dir=ep.out_dir) as run:
        return execute(run)


def run_episodes(
    task: Task,
    seeds: Iterable[int],
    runs_dir,
    skeleton: TaskSkeleton | None = None,
    tree_file=None,
    on_done: Callable[[Report], None] | None = None,
    workers: int | None = 1,
    scheduler: str | None = None,
) -> list[Report]:
    """Run ``task`` in simulation once per seed, into ``runs_dir/TASK_SEED/``; the reports in seed order.

    The skeleton is learned once (unless given) and shared by every episode; ``tree_file``
    runs that tree instead of the compiled one. ``on_done(report)`` follows each episode, as it
    finishes. ``workers`` (1: one after another, here) and ``scheduler`` as in
    :func:`.pool.run_all`; an episode that gives no result (its process died twice, or it
    raised) is a report that says so (``tree_status`` ``error``).
    """
    if skeleton is None and tree_file is None:
        skeleton = learn_task(task)
    seeds = list(seeds)
    eps = [
        Episode(task, s, str(Path(runs_dir) / f"{task.name}_{s}"), skeleton, str(tree_file) if tree_file else None)
        for s in seeds
    ]
    out: list[Report | None] = [None] * len(eps)

    def done(i, r):
        if isinstance(r, Failed):
            r = Report(task.name, seeds[i], tree_status="error", reason=f"no result: {r.error}")
        out[i] = r
        if on_done is not None:
            on_done(r)

    run_all(run_episode, eps, workers=workers, scheduler=scheduler, on_result=done)
    return [r for r in out if r is not None]
