"""Episodes: the same task run on many seeds (``sparta-bt eval-run``), one scene per seed."""

from __future__ import annotations

from pathlib import Path
from typing import Callable, Iterable

from ..skeleton import TaskSkeleton
from ..task import Task
from .loop import execute
from .prepare import learn_task, prepare
from .report import Report


def run_episodes(
    task: Task,
    seeds: Iterable[int],
    runs_dir,
    skeleton: TaskSkeleton | None = None,
    tree_file=None,
    on_done: Callable[[Report], None] | None = None,
) -> list[Report]:
    """Run ``task`` in simulation once per seed, into ``runs_dir/TASK_SEED/``; the reports in seed order.

    The skeleton is learned once (unless given) and shared by every episode; ``tree_file``
    runs that tree instead of the compiled one. ``on_done(report)`` follows each episode.
    """
    if skeleton is None and tree_file is None:
        skeleton = learn_task(task)
    reports = []
    for seed in seeds:
        with prepare(
            task, seed=seed, skeleton=skeleton, tree_file=tree_file, out_dir=Path(runs_dir) / f"{task.name}_{seed}"
        ) as run:
            report = execute(run)
        reports.append(report)
        if on_done is not None:
            on_done(report)
    return reports
