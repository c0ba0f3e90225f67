"""Tasks: the task file (:mod:`.schema`: scene, robot, demonstrations, learner, success) and its scenes (:mod:`.scene`).

One example::

    from sparta_bt.task import load_task, sample_layout
    task = load_task("tasks/toast.yaml")            # a TaskError names file, line and field otherwise
    poses = sample_layout(task, np.random.default_rng(7))   # the initial scene of seed 7
"""

from .scene import sample_layout
from .schema import (
    PREDICATES,
    SHAPES,
    DemoSetFile,
    Part,
    Predicate,
    SceneObject,
    Task,
    TaskError,
    is_set_file,
    load_any_task,
    load_set,
    load_task,
)

__all__ = [
    "PREDICATES",
    "SHAPES",
    "DemoSetFile",
    "Part",
    "Predicate",
    "SceneObject",
    "Task",
    "TaskError",
    "is_set_file",
    "load_any_task",
    "load_set",
    "load_task",
    "sample_layout",
]
