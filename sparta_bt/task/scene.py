"""Scenes of a task: where its objects start, drawn from the ranges the task file allows."""

from __future__ import annotations

import numpy as np
from scipy.spatial.transform import Rotation

from .schema import Task

MAX_TRIES = 500


def sample_layout(task: Task, rng: np.random.Generator) -> dict[str, np.ndarray]:
    """Initial world poses (4x4) by object: each within its ``random`` ranges, no two footprints overlapping.

    Objects that start on one another (a cup on a tray: different heights) may overlap.
    The same ``rng`` state always gives the same scene, which is what makes a seed an episode.
    """
    for _ in range(MAX_TRIES):
        poses = {}
        for o in task.objects:
            T = o.pose.copy()
            T[0, 3] += rng.uniform(-1, 1) * o.random.get("x", 0.0)
            T[1, 3] += rng.uniform(-1, 1) * o.random.get("y", 0.0)
            yaw = rng.uniform(-1, 1) * o.random.get("yaw", 0.0)
            T[:3, :3] = Rotation.from_euler("z", yaw).as_matrix() @ T[:3, :3]
            poses[o.name] = T
        if not _overlapping(task, poses):
            return poses
    raise RuntimeError(f"{task.path}: no non-overlapping layout found in {MAX_TRIES} tries; reduce the random ranges")


def _overlapping(task: Task, poses: dict[str, np.ndarray]) -> bool:
    """Whether two objects at the same height are closer than their footprints allow (1 cm clearance)."""
    placed = [(o, poses[o.name]) for o in task.objects]
    for a in range(len(placed)):
        for b in range(a + 1, len(placed)):
            (oa, Ta), (ob, Tb) = placed[a], placed[b]
            stacked = abs(Ta[2, 3] - Tb[2, 3]) > 0.005  # one starts on the other (a cup on a tray)
            if not stacked and np.linalg.norm(Ta[:2, 3] - Tb[:2, 3]) < oa.footprint + ob.footprint + 0.01:
                return True
    return False
