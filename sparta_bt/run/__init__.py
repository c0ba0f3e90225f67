"""Running a task: prepare it, tick its tree against a backend, trace and report.

One example::

    from sparta_bt.run import run_task
    from sparta_bt.task import load_task

    report = run_task(load_task("tasks/toast.yaml"), seed=7)     # learn, compile, simulate
    print(report.success, report.reason)                          # also runs/toast/report.json

The parts, each in its module: :func:`prepare` (robot, skeleton bound to the scene, tree and
backend, from a task), :func:`execute` (the tick loop, returning a :class:`Report`),
:class:`TraceWriter` (``trace.jsonl`` as it happens) and :func:`run_episodes` (many seeds).
"""

from __future__ import annotations

from ..backend import Backend
from ..skeleton import TaskSkeleton
from ..task import Task
from .episodes import run_episodes
from .loop import controller_config, execute
from .prepare import Prepared, bind_to_scene, learn_task, prepare
from .report import Report, failure_reason
from .trace import TraceWriter, read_motion, read_trace


def run_task(
    task: Task,
    seed: int = 0,
    skeleton: TaskSkeleton | None = None,
    tree_file=None,
    out_dir=None,
    gui: bool = False,
    record_dir=None,
    on_tick=None,
    backend: Backend | None = None,
    resume_wait: float = 0.0,
    groot2: int | None = None,
    monitor=None,
    gui_hold: bool = False,
) -> Report:
    """Run ``task`` once: :func:`prepare` it, then :func:`execute` it; in simulation unless a ``backend`` is given.

    Through a bridge, a lost robot side halts the tree at once (no more ticks, so the robot
    side's watchdog stops the arms); with ``resume_wait`` the run waits that long for it to
    come back and then goes on ticking where it stopped. With ``groot2`` (a port) Groot2 can
    watch the tree live (:class:`~.groot2.Groot2Publisher`); ``monitor`` (a port, or a
    ``callable(url)`` told where the page is, served on a free port) serves the live web view
    (:class:`~.monitor.Monitor`). ``gui`` shows the simulation in PyBullet's window at real time,
    and ``gui_hold`` keeps that window open after the run until the user closes it.
    """
    with prepare(
        task,
        seed=seed,
        skeleton=skeleton,
        tree_file=tree_file,
        out_dir=out_dir,
        backend=backend,
        gui=gui,
        gui_hold=gui_hold,
        record_dir=record_dir,
    ) as run:
        return execute(run, on_tick=on_tick, resume_wait=resume_wait, groot2=groot2, monitor=monitor)


__all__ = [
    "Prepared",
    "Report",
    "TraceWriter",
    "bind_to_scene",
    "controller_config",
    "execute",
    "failure_reason",
    "learn_task",
    "prepare",
    "read_motion",
    "read_trace",
    "run_episodes",
    "run_task",
]
