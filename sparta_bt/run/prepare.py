"""Preparing a run: the robot, the skeleton bound to the scene, the tree, and the backend, from a task.

:func:`prepare` checks everything a run needs before anything is replaced in its output
folder (a bad ``--tree`` file leaves the last run's files alone), then writes the skeleton
and the tree the run executes to ``runs/NAME/``.
"""

from __future__ import annotations

import contextlib
import os
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import py_trees

from .. import learn
from ..backend import Backend
from ..files import atomic_write, check_output, read_text
from ..robot import RobotModel, load_robot
from ..skeleton import TaskSkeleton
from ..task import Task
from ..tree import xml as tree_xml
from ..tree.compile import compile_skeleton


def learn_task(task: Task, progress=None) -> TaskSkeleton:
    """The skeleton the task's learner (with its parameters) fits to the task's demonstrations."""
    learner = learn.create(task.learner, **task.learner_params)
    return learner.fit(task.load_demos(), progress=progress)


def bind_to_scene(skeleton: TaskSkeleton, task: Task) -> TaskSkeleton:
    """The skeleton with its objects renamed to the task's scene objects, matched by features.

    Scene objects' features come from the task file (``features:``) or, as for
    demonstrations without a sidecar, from their names.
    """
    from ..features import NameFeatures

    names = [o.name for o in task.objects]
    given = [o.features for o in task.objects]
    if all(given) and len({len(f) for f in given}) == 1:
        feats = np.array(given, float)
    else:
        feats = NameFeatures()(names)
    return skeleton.renamed(skeleton.bind(names, feats))


def _sha(data: bytes) -> str:
    import hashlib

    return hashlib.sha256(data).hexdigest()


def stamp(tree: Path) -> None:
    """Remember what sparta-bt wrote as ``tree`` (its SHA-256 in ``tree.sha256``), to tell a user's edit later."""
    atomic_write(tree.with_suffix(".sha256"), _sha(tree.read_bytes()) + "\n")


def keep_edited_tree(tree: Path, new_text: str, tree_file) -> str | None:
    """Before ``tree`` is replaced: if it was edited since sparta-bt wrote it (or nothing says who wrote it)
    and the new text differs, move it aside to ``tree.edited.xml`` (``.2``, ...) and say so."""
    if not tree.exists() or (tree_file is not None and Path(tree_file).resolve() == tree.resolve()):
        return None
    current = tree.read_bytes()
    mark = tree.with_suffix(".sha256")
    written = mark.read_text().strip() if mark.exists() else None
    if _sha(current) == written or current == new_text.encode("utf-8"):
        return None
    k = 1
    while (kept := tree.with_name(f"{tree.stem}.edited{'' if k == 1 else f'.{k}'}{tree.suffix}")).exists():
        k += 1
    os.replace(tree, kept)
    return f"{tree} was edited since sparta-bt wrote it: kept the edit as {kept}"


@dataclass
class Prepared:
    """Everything a run needs, ready to tick; closing it closes the backend it made (not one it was given)."""

    task: Task
    seed: int
    robot: RobotModel
    skeleton: TaskSkeleton
    root: py_trees.behaviour.Behaviour
    out: Path
    backend: Backend
    record_dir: Path | None = None
    started: float = field(default_factory=time.perf_counter)
    """When the run began (``perf_counter``): its wall time includes learning and compiling."""
    _owned: contextlib.ExitStack = field(default_factory=contextlib.ExitStack, repr=False)
    notes: list[str] = field(default_factory=list)
    """What the preparation did that a user should hear of (an edited tree kept beside the new one)."""

    def close(self) -> None:
        """Release the backend if this preparation made it."""
        self._owned.close()

    def __enter__(self) -> Prepared:
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def prepare(
    task: Task,
    seed: int = 0,
    skeleton: TaskSkeleton | None = None,
    tree_file=None,
    out_dir=None,
    backend: Backend | None = None,
    gui: bool = False,
    record_dir=None,
    gui_hold: bool = False,
) -> Prepared:
    """A run of ``task`` made ready: learned (unless ``skeleton``), compiled (unless ``tree_file``), on a backend.

    Without a ``backend`` the run is simulated: the scene of ``seed`` in PyBullet (``gui``
    opens a window, ``gui_hold`` keeps it after the run). Writes ``out_dir`` (default ``runs/TASK``) ``/skeleton.yaml`` and
    ``/tree.xml``; every input is checked first, so an error leaves that folder as it was.
    """
    started = time.perf_counter()
    out = check_output(out_dir or Path("runs") / task.name, folder=True)
    if record_dir is not None:
        record_dir = check_output(record_dir, folder=True)
    robot = load_robot(task.robot_config)
    objects = {o.name for o in task.objects}
    if tree_file is not None:  # checked before anything in ``out`` is replaced
        root = tree_xml.load(tree_file, objects)
        text = read_text(tree_file, "tree file", tree_xml.TreeFileError, xml=True)
    if skeleton is None:
        skeleton = learn_task(task)
    skeleton = bind_to_scene(skeleton, task)
    if tree_file is None:
        text = compile_skeleton(skeleton, robot, task.name)
        root = tree_xml.loads(text, out / "tree.xml", objects)
    out.mkdir(parents=True, exist_ok=True)
    notes = [note] if (note := keep_edited_tree(out / "tree.xml", text, tree_file)) else []
    skeleton.save(out / "skeleton.yaml")
    tree_xml.save(text, out / "tree.xml")
    if tree_file is None:
        stamp(out / "tree.xml")
    else:  # the user's tree: not what sparta-bt wrote, so a later compile keeps it aside (tree.edited.xml)
        (out / "tree.sha256").unlink(missing_ok=True)
    owned = contextlib.ExitStack()
    if backend is None:
        from ..sim.backend import make_sim

        # the arms the tree does not name hold still as part of the torso: the physics pays for the others only
        # (a tree that names none, an empty one, gets every arm: the robot as it is)
        arms = tree_xml.arms_used(text, out / "tree.xml") or None
        backend = make_sim(task, robot, seed, gui=gui, hold=gui_hold, arms=arms)
        owned.callback(backend.close)
    return Prepared(task, seed, robot, skeleton, root, out, backend, record_dir, started, owned, notes)
