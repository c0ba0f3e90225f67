"""The tick loop: the tree is ticked once per control period against the backend, until it ends.

The run ends when the root finishes, when the task's time limit (simulated seconds) passes,
or when the backend is lost: then no more commands go out (a robot side's watchdog stops the
arms) and, with ``resume_wait``, the loop waits that long for the backend to come back and
goes on where it stopped. A loss during a tick (a joint a node needs is not measured) is
never waited out: the tick stopped half-way. Whatever ends it (Ctrl-C and errors included), ``report.json`` is
written before :func:`execute` returns or raises, and the trace is on disk up to the last tick.
"""

from __future__ import annotations

import contextlib
import threading
import time
from pathlib import Path
from typing import Callable

import numpy as np
import py_trees
from py_trees.common import Status

from .. import predicates
from ..backend import BackendLost
from ..control.qp import ControllerConfig
from ..tree.nodes import Context
from .prepare import Prepared
from .report import INTERRUPTED, Report, failure_reason
from .trace import TraceWriter

STATUS_S = 0.25  # simulated seconds between updates of a window's status line


def _status_line(t: float, tip) -> str:
    """``t = 12.3 s   grasp_toast (running)``: the run's time and its active node."""
    node = tip.name.rsplit(".", 1)[-1] if tip is not None else "-"
    return f"t = {t:5.1f} s   {node} ({tip.status.name.lower() if tip is not None else ''})"


def controller_config(robot, backend) -> ControllerConfig:
    """The QP controller's settings for ``robot`` on ``backend``: ticked every control period, each joint's
    velocity limit the backend's (a simulated torso may be faster than the URDF's, a robot side's may be slower)."""
    limits = backend.velocity_limits()
    scale = {}
    for n, v in limits.items():
        urdf = robot.joints[n].velocity if n in robot.joints else np.inf
        if np.isfinite(urdf) and urdf > 0 and np.isfinite(v) and v != urdf:
            scale[n] = float(v / urdf)
    return ControllerConfig(
        dt=backend.control_dt,
        velocity_scale=scale,
        anneal_window=30,
        tool_linear_speed=0.3,
        tool_angular_speed=1.2,
    )


def execute(
    run: Prepared,
    on_tick: Callable | None = None,
    resume_wait: float = 0.0,
    groot2: int | None = None,
    monitor=None,
) -> Report:
    """Tick ``run``'s tree to its end and return the :class:`Report` (also in ``run.out/report.json``).

    ``on_tick(t, tip)`` is called after every tick with the run's time and the tree's tip; with
    ``groot2`` (a port on 127.0.0.1) the tree's statuses are served to Groot2 as the run ticks; with
    ``monitor`` (a port, or ``callable(url)`` for a free one) to a web page (:mod:`.monitor`).
    """
    import ruckig  # noqa: F401  loaded before the first tick: a robot is not left waiting on an import (toppra: seconds)
    import toppra  # noqa: F401

    from ..robot.pinocchio_chain import available

    available()  # Pinocchio, where installed: the first tick builds the arms' chains (its import: half a second)

    task, backend, root = run.task, run.backend, run.root
    report = Report(task=task.name, seed=run.seed, notes=list(run.notes))
    trace = publisher = page = recording = None
    try:
        if run.record_dir is not None and hasattr(backend, "render"):
            from .recording import Recording

            recording = Recording(run.record_dir, backend, title=f"{task.name}  seed {run.seed}")
        ctx = Context(
            backend,
            run.robot,
            {o.name for o in task.objects},
            run.robot.demo_hand_in_tool,
            config=controller_config(run.robot, backend),
            heights={o.name: o.height for o in task.objects},
            footprints={o.name: o.footprint for o in task.objects},
        )
        tree = py_trees.trees.BehaviourTree(root)
        # py_trees times setup out with a signal, which only the main thread may use (a Dask worker
        # runs episodes in its threads); the nodes' setup only takes the context
        main = threading.current_thread() is threading.main_thread()
        tree.setup(timeout=5.0 if main else py_trees.common.Duration.INFINITE, context=ctx)
        trace = TraceWriter(run.out / "trace.jsonl", root, backend.time)
        ctx.log = trace.motion
        tree.visitors.append(trace)
        if groot2 is not None:
            from .groot2 import Groot2Publisher

            publisher = Groot2Publisher(root, port=groot2, tree_id=task.name)
            tree.add_post_tick_handler(publisher.update)
        if monitor is not None:
            from .monitor import Monitor

            page = Monitor(root, port=0 if callable(monitor) else int(monitor), clock=backend.time)
            tree.add_post_tick_handler(page.update)
            if callable(monitor):
                monitor(page.url)
        lost = _tick_until_done(run, tree, ctx, trace, on_tick, resume_wait, recording)
        preds = predicates.evaluate(task, backend.object_poses())
        if lost:
            reason = f"halted: {lost}"
        elif root.status == Status.RUNNING:
            reason = f"time limit of {task.time_limit:.0f} s reached"
        elif root.status == Status.FAILURE:
            reason = failure_reason(root)
        else:
            poses = backend.object_poses()
            false = [p for p in task.success if not preds[str(p)]]
            reason = "; ".join(f"{p} is false: {predicates.explain(p, task, poses)}" for p in false)
        report.success = bool(root.status == Status.SUCCESS and all(preds.values()))
        if hasattr(backend, "finish"):  # the window's last word (and a held window may now be held)
            verdict = "task achieved" if report.success else "task not achieved"
            backend.finish(f"t = {backend.time():5.1f} s   finished: {verdict}")
        report.tree_status, report.reason, report.predicates = root.status.name.lower(), reason, preds
        report.nodes = dict(ctx.blackboard.results)
    except BaseException as exc:
        if not isinstance(exc, KeyboardInterrupt):
            report.reason = f"stopped by an error: {type(exc).__name__}: {exc}"
        _close_recording(recording, report)
        recording = None
        with contextlib.suppress(Exception):  # the first error matters more than a second one
            _finish(report, run, trace)
        raise
    finally:
        _close_recording(recording, report)
        if publisher is not None:
            publisher.close()
        if page is not None:
            with contextlib.suppress(Exception):  # a lost backend's clock: the page keeps its last state
                page.update(done=True)
            page.close()
    _finish(report, run, trace)
    return report


def _tick_until_done(
    run: Prepared, tree, ctx: Context, trace: TraceWriter, on_tick, resume_wait: float, recording=None
) -> str:
    """Tick until the root ends or time runs out; the reason the backend was lost, or ``""``."""
    backend = run.backend
    status, shown = getattr(backend, "status", None), -1.0
    while True:
        ctx.publish_poses()
        try:
            tree.tick()
        except BackendLost as exc:  # a node needs what the robot no longer gives (a joint it does not measure)
            trace.finalise()  # the nodes as the tick left them, before the halt (py_trees' post-tick did not run)
            trace.event({"t": round(trace.now, 3), "event": "halted", "message": str(exc), "wall": _wall(run)})
            return str(exc)  # never resumed: the tick stopped half-way
        t = backend.time()
        if on_tick:
            on_tick(t, tree.tip())
        if recording is not None:
            recording.tick(t, tree.tip())
        if status is not None and t - shown >= STATUS_S:
            shown = t
            status(_status_line(t, tree.tip()))
        if run.root.status != Status.RUNNING or t > run.task.time_limit:
            return ""
        try:
            backend.step()
        except BackendLost as exc:
            trace.event({"t": round(t, 3), "event": "halted", "message": str(exc), "wall": _wall(run)})
            if resume_wait > 0 and exc.recoverable and backend.reconnect(resume_wait):
                trace.event({"t": round(backend.time(), 3), "event": "resumed", "wall": _wall(run)})
                continue
            return str(exc)


def _wall(run: Prepared) -> float:
    """Wall-clock seconds since the run started, for the trace."""
    return round(time.perf_counter() - run.started, 3)


def _close_recording(recording, report: Report) -> None:
    """Finish ``recording``'s video (if any) and put its absolute path in ``report``; a failure becomes a note."""
    if recording is None:
        return
    try:
        video = recording.close()
        report.video = str(Path(video).resolve()) if video is not None else None
    except Exception as exc:  # a video cut short still leaves the run's report
        report.notes.append(f"the recording failed: {type(exc).__name__}: {exc}")


def _finish(report: Report, run: Prepared, trace: TraceWriter | None) -> None:
    """Halt what still runs, close the trace, add the steps and the times to ``report`` and write ``report.json``."""
    if run.root.status == Status.RUNNING:  # halted, out of time or interrupted: each running node's terminate()
        try:  # runs, so a skill under way writes its motion so far, and the trace says which nodes were halted
            run.root.stop(Status.INVALID)
        except Exception as exc:  # the report is still written
            report.notes.append(f"halting the tree failed: {type(exc).__name__}: {exc}")
    if trace is not None:
        report.steps = trace.steps
        trace.close()
    try:
        report.sim_time_s = round(run.backend.time(), 3)
    except Exception:  # a lost backend may have no clock left
        report.sim_time_s = 0.0
    report.wall_time_s = round(time.perf_counter() - run.started, 3)
    if getattr(run.backend, "realtime", False):
        behind = getattr(run.backend, "behind_s", 0.0)
        report.notes.append(f"the window showed the run at real time; it fell behind the wall clock by {behind:.2f} s")
    report.write(run.out)


__all__ = ["INTERRUPTED", "controller_config", "execute"]
