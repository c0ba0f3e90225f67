"""A demonstration played back in PyBullet: its objects and hands where it recorded them, its events as they happen.

``sparta-bt demos play DEMO [-o video.mp4]``. The objects take their shapes and colours from
the task (``--task``, or the task file beside the demonstration's folder: ``tasks/NAME.yaml``
for ``tasks/NAME/demos/*.csv``); an object the task does not have is drawn as a 6 cm box of
its own colour, and a hand as a small skin-coloured box. Without a task, a table is laid
under the objects' lowest starting height. Nothing is simulated: every frame puts each
object where the recording has it (out of sight while the recording has it hidden).

Over the picture run two event lines: the **labelled** events (the demonstration's labels,
what EDS measures against) and the **generated** ones (the learner's segmentation), each
shown from the moment it happens; an event without a partner on the other line (a miss or
an extra, as :func:`sparta_bt.metrics.event_matching` pairs them) is marked ``(missed)``
or ``(extra)``.
"""

from __future__ import annotations

import dataclasses
import time
from pathlib import Path

import numpy as np

from .. import geometry
from ..task.schema import Part, SceneObject, Task
from .camera import Camera, caption
from .physics import DEMONSTRATION
from .world import World

BOX = 0.06  # m: the side of the box drawn for an object the task does not describe
HIDDEN = np.array([0.0, 0.0, -10.0])  # where a hidden object waits, out of sight below the floor
PALETTE = [(0.12, 0.47, 0.71), (1.0, 0.5, 0.05), (0.17, 0.63, 0.17), (0.84, 0.15, 0.16), (0.58, 0.4, 0.74)]
SHOWN_S = 2.5  # seconds an event stays highlighted after it happens


def task_beside(demo_path) -> Path | None:
    """The task file of a demonstration in a task's folder (``tasks/NAME/demos/x.csv`` -> ``tasks/NAME.yaml``)."""
    path = Path(demo_path).resolve()
    for folder in path.parents[:3]:
        candidate = folder.parent / f"{folder.name}.yaml"
        if candidate.is_file():
            return candidate
    return None


def _first_pose(demo, i: int) -> np.ndarray | None:
    seen = np.flatnonzero(demo.visible[:, i])
    return None if len(seen) == 0 else np.asarray(demo.poses[seen[0], i])


def playback_scene(demo, task: Task | None = None) -> Task:
    """The scene of ``demo``: its non-manipulator objects shaped as ``task`` has them (or boxes), on ``task``'s table
    (or one laid under them), no robot."""
    objects = []
    known = {o.name: o for o in task.objects} if task is not None else {}
    starts = []
    for i, name in enumerate(demo.names):
        if demo.manipulator[i]:
            continue
        pose = _first_pose(demo, i)
        pose = pose if pose is not None else geometry.from_xyz_quat(HIDDEN, np.array([0, 0, 0, 1.0]))
        starts.append(pose[:3, 3])
        if name in known:
            objects.append(dataclasses.replace(known[name], pose=pose, random={}, contents={}))
        else:
            colour = (*PALETTE[len(objects) % len(PALETTE)], 1.0)
            offset = np.eye(4)
            offset[2, 3] = BOX / 2
            objects.append(SceneObject(name, "box", [Part("box", (BOX, BOX, BOX), offset)], 0.1, colour, pose, {}, {}))
    if task is not None:
        table = dict(task.table)
    else:
        pts = np.array([s for s in starts if s[2] > HIDDEN[2] + 1]) if starts else np.zeros((1, 3))
        lo, hi = pts.min(axis=0), pts.max(axis=0)
        table = {
            "size": [float(hi[0] - lo[0] + 0.4), float(hi[1] - lo[1] + 0.4), float(max(lo[2], 0.05))],
            "center": [float((lo[0] + hi[0]) / 2), float((lo[1] + hi[1]) / 2)],
            "height": float(max(lo[2], 0.05)),
        }
    table.setdefault("height", table["size"][2])
    return Task(
        path=Path(demo.source or "demo"),
        name=Path(demo.source).stem if demo.source else "demonstration",
        description="playback",
        table=table,
        objects=objects,
        robot={},
        demos={},
        script=[],
        learner="",
        learner_params={},
        success=[],
        reference=None,
        time_limit=float(demo.duration),
    )


def _event_lines(labelled, generated, pairing, t: float) -> list[str]:
    """The caption's two event lines at time ``t``: the latest labelled and generated events so far."""
    paired = {j for j in pairing if j is not None}

    def latest(events, mark) -> str:
        past = [(k, e) for k, e in enumerate(events) if e.t is not None and e.t <= t]
        if not past:
            return "-"
        k, e = past[-1]
        new = "  <" if t - float(e.t) < SHOWN_S else ""
        return f"{e}{mark(k)}{new}   ({len(past)}/{len(events)})"

    return [
        "labelled:  " + latest(labelled, lambda k: "" if pairing[k] is not None else " (missed)"),
        "generated: " + latest(generated, lambda k: "" if k in paired else " (extra)"),
    ]


class Playback:
    """``demo`` in PyBullet (see the module): :meth:`frame` poses the scene at a time and draws it."""

    def __init__(self, demo, task: Task | None = None, generated=(), gui: bool = False):
        from ..metrics import event_matching

        self.demo = demo
        self.scene = playback_scene(demo, task)
        self.labelled = [e for e in demo.events if e.t is not None]
        self.generated = [e for e in generated if e.t is not None]
        self.pairing = event_matching(self.labelled, self.generated) if self.labelled else []
        if not self.labelled:
            self.pairing = []
        hands = tuple(n for i, n in enumerate(demo.names) if demo.manipulator[i])
        poses = {o.name: o.pose for o in self.scene.objects}
        self.world = World(
            self.scene, with_robot=False, hands=hands, initial_poses=poses, gui=gui, physics=DEMONSTRATION
        )
        seen = demo.poses[demo.visible][:, :3, 3]
        self.points = seen if len(seen) else np.zeros((1, 3))

    def camera(self, width: int = 640, height: int = 480) -> Camera:
        """The table and everything the demonstration moves, in the picture."""
        pts = self.points[:: max(1, len(self.points) // 400)]
        return Camera.for_task(self.scene, width=width, height=height, robot_points=pts, top=0.2)  # under the caption

    def pose_at(self, t: float) -> None:
        """Put every object and hand where the recording has it at time ``t`` (its last frame at or before ``t``)."""
        demo, p, w = self.demo, self.world.p, self.world
        k = int(np.clip(np.searchsorted(demo.t, t, side="right") - 1, 0, demo.n_frames - 1))
        for i, name in enumerate(demo.names):
            body = w.bodies.get(name, w.hands.get(name))
            if body is None:
                continue
            if demo.visible[k, i]:
                xyz, q = geometry.to_xyz_quat(demo.poses[k, i])
            else:
                xyz, q = HIDDEN, np.array([0, 0, 0, 1.0])
            p.resetBasePositionAndOrientation(body, xyz.tolist(), q.tolist(), **w.kw)
        w.t = t

    def lines(self, t: float) -> list[str]:
        """The caption at time ``t``: the demonstration and the time, then the two event lines."""
        name = Path(self.demo.source).name if self.demo.source else "demonstration"
        head = f"{name}   t = {t:5.2f} s of {self.demo.duration:.2f}"
        return [head, *_event_lines(self.labelled, self.generated, self.pairing, t)]

    def frame(self, t: float, camera: Camera, labels: bool = True) -> np.ndarray:
        """The picture at time ``t``."""
        self.pose_at(t)
        image = self.world.render(camera, labels=labels, shadow=False)
        return caption(image, self.lines(t))

    def times(self, fps: float, speed: float = 1.0) -> np.ndarray:
        """The frame times over the demonstration, ``fps`` frames per second of playback at ``speed`` times its pace."""
        t0, t1 = float(self.demo.t[0]), float(self.demo.t[-1])
        step = speed / fps
        return t0 + np.arange(int(np.floor((t1 - t0) / step + 1e-9)) + 1) * step

    def play_window(self, fps: float = 30.0, speed: float = 1.0) -> None:
        """Show the demonstration in the window at ``speed`` times its own pace, until it ends or the user closes
        the window."""
        viewer = self.world.viewer
        assert viewer is not None
        start = time.perf_counter()
        t0 = float(self.demo.t[0])
        for t in self.times(fps, speed):
            if not viewer.open():
                return
            self.pose_at(t)
            self.world.status_text = " | ".join(self.lines(t))
            self.world._show()
            ahead = (t - t0) / speed - (time.perf_counter() - start)
            if ahead > 0:
                time.sleep(ahead)

    def close(self) -> None:
        """Release the scene (and its window)."""
        self.world.close()


__all__ = ["Playback", "playback_scene", "task_beside"]
