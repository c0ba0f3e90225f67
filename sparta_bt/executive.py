"""The executive: learn (or load) a skeleton, compile (or load) a tree, tick it, report.

``run_task`` writes ``runs/NAME/{skeleton.yaml, tree.xml, trace.jsonl, report.json}``:
the skeleton it executed, the tree (edit it and run it again with ``--tree``), a JSON line
per node status change, and the report (``docs/formats.md``). The tree is ticked once per
control period against the backend, which then advances one period; the run ends when the
root finishes or the task's time limit (simulated seconds) passes.
"""
from __future__ import annotations

import contextlib
import json
import time
from pathlib import Path

import numpy as np
import py_trees
from py_trees.common import Status

from . import learn, predicates
from .files import atomic_write, check_output, read_text
from .bridge.client import BridgeError, BridgeLost
from .robot import load_robot
from .skeleton import TaskSkeleton
from .tree import xml as tree_xml
from .tree.compile import compile_skeleton
from .tree.xml import short_name
from .tree.nodes import Context


def learn_task(task, progress=None) -> TaskSkeleton:
    """The skeleton the task's learner (with its parameters) fits to the task's demonstrations."""
    learner = learn.create(task.learner, **task.learner_params)
    return learner.fit(task.load_demos(), progress=progress)


def bind_to_scene(skeleton: TaskSkeleton, task) -> TaskSkeleton:
    """The skeleton with its objects renamed to the task's scene objects, matched by features.

    Scene objects' features come from the task file (``features:``) or, as for
    demonstrations without a sidecar, from their names.
    """
    from .features import NameFeatures

    names = [o.name for o in task.objects]
    given = [o.features for o in task.objects]
    if all(given) and len({len(f) for f in given}) == 1:
        feats = np.array(given, float)
    else:
        feats = NameFeatures()(names)
    return skeleton.renamed(skeleton.bind(names, feats))


def run_task(task, seed: int = 0, skeleton: TaskSkeleton | None = None, tree_file=None, out_dir=None,
             gui: bool = False, record_dir=None, on_tick=None, backend=None, resume_wait: float = 0.0) -> dict:
    """Run ``task``; in simulation unless a ``backend`` (a BridgeBackend) is given.

    Through a bridge, a lost robot side halts the tree at once (no more ticks, so the robot
    side's watchdog stops the arms); with ``resume_wait`` the executive waits that long for it
    to come back and then goes on ticking where it stopped.
    """
    from .sim.backend import SimBackend
    from .sim.demonstrator import sample_layout
    from .sim.world import World

    wall0 = time.perf_counter()
    out = check_output(out_dir or Path("runs") / task.name, folder=True)
    if record_dir is not None:
        check_output(record_dir, folder=True)
    robot = load_robot(task.robot_config)
    objects = {o.name for o in task.objects}
    if tree_file is not None:           # checked before anything in ``out`` is replaced
        root = tree_xml.load(tree_file, objects)
        text = read_text(tree_file, "tree file", tree_xml.TreeFileError, xml=True)
    if skeleton is None:
        skeleton = learn_task(task)
    skeleton = bind_to_scene(skeleton, task)
    if tree_file is None:
        text = compile_skeleton(skeleton, robot, task.name)
        root = tree_xml.loads(text, out / "tree.xml", objects)
    out.mkdir(parents=True, exist_ok=True)
    skeleton.save(out / "skeleton.yaml")
    tree_xml.save(text, out / "tree.xml")
    world = None
    if backend is None:
        poses = sample_layout(task, np.random.default_rng(seed))
        world = World(task, gui=gui, robot=robot, initial_poses=poses)
    with contextlib.ExitStack() as stack:
        if world is not None:
            stack.callback(world.close)
            world.settle(0.3)
            backend = SimBackend(world)
        ctx = Context(backend, robot, objects, robot.demo_hand_in_tool,
                      config=_controller_config(robot, backend.control_dt),
                      heights={o.name: o.height for o in task.objects})
        tree = py_trees.trees.BehaviourTree(root)
        tree.setup(timeout=5.0, context=ctx)
        last: dict[str, str] = {}
        starts: dict[str, float] = {}
        steps: list = []
        trace = Trace(out / "trace.jsonl")
        stack.callback(trace.close)
        frames = 0
        lost = ""
        report = {"task": task.name, "seed": seed, "success": False, "tree_status": "running",
                  "reason": "interrupted before the run ended", "predicates": {}, "steps": steps}
        stack.push(lambda kind, exc, tb: _report_on_exit(out, report, backend, wall0, exc))
        while True:
            ctx.publish_poses()
            tree.tick()
            t = backend.time()
            for node in root.iterate():
                st = node.status.name
                if last.get(node.name) != st:
                    last[node.name] = st
                    trace.write({"t": round(t, 3), "node": short_name(node.name), "type": type(node).__name__,
                                 "status": st, "message": node.feedback_message})
                    if node.parent is root:
                        if st == "RUNNING":
                            starts[node.name] = t
                        elif st in ("SUCCESS", "FAILURE") and node.name in starts:
                            steps.append({"name": short_name(node.name), "status": st.lower(),
                                          "duration_s": round(t - starts.pop(node.name), 3),
                                          "reason": _failure_reason(node) if st == "FAILURE" else ""})
            if on_tick:
                on_tick(t, tree.tip())
            if world is not None and record_dir is not None and int(t * 10) > frames:   # 10 frames per second
                frames += 1
                world.save_image(Path(record_dir) / f"frame_{frames:05d}.png", width=320, height=240, shadow=False)
            if root.status != Status.RUNNING or t > task.time_limit:
                break
            try:
                backend.step()
            except BridgeError as exc:
                trace.write({"t": round(t, 3), "event": "halted", "message": str(exc),
                             "wall": round(time.perf_counter() - wall0, 3)})
                if resume_wait > 0 and isinstance(exc, BridgeLost) and backend.reconnect(resume_wait):
                    trace.write({"t": round(backend.time(), 3), "event": "resumed",
                                 "wall": round(time.perf_counter() - wall0, 3)})
                    continue
                lost = str(exc)
                break
        final = backend.object_poses()
        preds = predicates.evaluate(task, final)
        if lost:
            reason = f"halted: {lost}"
        elif root.status == Status.RUNNING:
            reason = f"time limit of {task.time_limit:.0f} s reached"
        elif root.status == Status.FAILURE:
            reason = _failure_reason(root)
        else:
            reason = ""
        report.update({"success": bool(root.status == Status.SUCCESS and all(preds.values())),
                       "tree_status": root.status.name.lower(), "reason": reason, "predicates": preds,
                       "nodes": dict(ctx.blackboard.results)})
        return _write_report(out, report, backend, wall0)


class Trace:
    """``trace.jsonl``, one JSON line per event, on disk as each tick ends (a killed run keeps its trace)."""

    def __init__(self, path: Path):
        self.fh = open(path, "w", encoding="utf-8")

    def write(self, record: dict) -> None:
        self.fh.write(json.dumps(record) + "\n")
        self.fh.flush()

    def close(self) -> None:
        self.fh.close()


def _report_on_exit(out: Path, report: dict, backend, wall0: float, exc) -> bool:
    """On a run that ends by an exception (Ctrl-C, a lost bridge, a fault), still write report.json."""
    if exc is not None and report.get("wall_time_s") is None:
        if not isinstance(exc, KeyboardInterrupt):
            report["reason"] = f"stopped by an error: {type(exc).__name__}: {exc}"
        report.setdefault("nodes", {})
        try:
            _write_report(out, report, backend, wall0)
        except Exception:          # the original exception matters more than a second one
            pass
    return False


def _write_report(out: Path, report: dict, backend, wall0: float) -> dict:
    """Complete ``report`` with the times and write ``report.json`` (atomically)."""
    report.update({"sim_time_s": round(backend.time(), 3) if backend is not None else 0.0,
                   "wall_time_s": round(time.perf_counter() - wall0, 3)})
    atomic_write(out / "report.json", json.dumps(report, indent=2) + "\n")
    return report


def _failure_reason(node) -> str:
    """The last failure a sparta-bt node reported under ``node`` (composites' messages say less)."""
    from .tree.nodes import NODE_TYPES

    best = node.feedback_message or ""
    for n in node.iterate():
        if type(n).__name__ in NODE_TYPES and n.status == Status.FAILURE and n.feedback_message:
            best = n.feedback_message.rsplit(".", 1)[-1] if "." in n.feedback_message.split(":")[0] else n.feedback_message
    return best


def _controller_config(robot, dt):
    from .control.qp import ControllerConfig

    return ControllerConfig(dt=dt, velocity_scale=dict(robot.sim_velocity_scale), anneal_window=30,
                            tool_linear_speed=0.3, tool_angular_speed=1.2)
