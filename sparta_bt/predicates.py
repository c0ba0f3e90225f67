"""Success predicates on the final scene: on(a, b), inside(a, b), near(a, b, d), upright(a).

- ``on(a, b)``: a's centre over b (within b's footprint radius in the horizontal plane) and
  a's bottom above b's base and at most 3 cm above b's top (so a cup standing inside a tray's
  rim is on the tray).
- ``inside(a, b)``: a's centre within b's footprint and a's bottom below b's top.
- ``near(a, b, d)``: the horizontal distance of their origins is at most d.
- ``upright(a)``: a's z axis within 15 degrees of vertical.
Object origins are at the bottom centre of each object (see ``docs/tasks.md``).
"""

from __future__ import annotations

import numpy as np


def holds(pred, task, poses: dict) -> bool:
    """Whether predicate ``pred`` holds for the task's objects at ``poses`` (name -> 4x4 world pose)."""
    objs = {o.name: o for o in task.objects}
    a = pred.args[0]
    Ta = poses[a]
    if pred.name == "upright":
        return bool(Ta[2, 2] >= np.cos(np.radians(15.0)))
    b = pred.args[1]
    Tb = poses[b]
    horiz = float(np.linalg.norm(Ta[:2, 3] - Tb[:2, 3]))
    if pred.name == "near":
        return horiz <= float(pred.args[2])
    top_b = Tb[2, 3] + objs[b].height
    if pred.name == "on":  # resting on b: over it, bottom between b's base (a tray's floor) and 3 cm above its top
        return bool(horiz <= objs[b].footprint and Tb[2, 3] + 0.002 <= Ta[2, 3] <= top_b + 0.03)
    if pred.name == "inside":
        return bool(horiz <= objs[b].footprint and Ta[2, 3] < top_b)
    raise ValueError(f"unknown predicate {pred.name!r}")


def evaluate(task, poses: dict) -> dict[str, bool]:
    """Each of the task's success predicates (as text) and whether it holds at ``poses``."""
    return {str(p): holds(p, task, poses) for p in task.success}
