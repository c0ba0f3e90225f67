"""Success predicates on the final scene: on(a, b), inside(a, b), near(a, b, d), upright(a).

- ``on(a, b)``: a's centre over b (within b's footprint radius in the horizontal plane) and
  a's bottom above b's base and at most 3 cm above b's top (so a cup standing inside a tray's
  rim is on the tray).
- ``inside(a, b)``: a's centre within b's footprint and a's bottom below b's top.
- ``near(a, b, d)``: the horizontal distance of their origins is at most d.
- ``upright(a)``: a's z axis within 15 degrees of vertical.
- ``poured(a, b, f)``: at least the fraction f of the beads a held at the start (its
  ``contents``, tracked as ``a:bead0``, ...) lie inside b: within the box that covers b's
  parts in b's frame, between its base and its top. Beads nobody tracks (a real robot's
  scene) make it false, and its explanation says so.
Object origins are at the bottom centre of each object (see ``docs/tasks.md``).
"""

from __future__ import annotations

import numpy as np

from . import geometry


def holds(pred, task, poses: dict) -> bool:
    """Whether predicate ``pred`` holds for the task's objects at ``poses`` (name -> 4x4 world pose)."""
    objs = {o.name: o for o in task.objects}
    a = pred.args[0]
    Ta = poses[a]
    if pred.name == "upright":
        return bool(Ta[2, 2] >= np.cos(np.radians(15.0)))
    b = pred.args[1]
    Tb = poses[b]
    if pred.name == "poured":
        inside, total = poured(a, objs[b], Tb, poses)
        return bool(total and inside / total >= float(pred.args[2]))
    horiz = float(np.linalg.norm(Ta[:2, 3] - Tb[:2, 3]))
    if pred.name == "near":
        return horiz <= float(pred.args[2])
    top_b = Tb[2, 3] + objs[b].height
    if pred.name == "on":  # resting on b: over it, bottom between b's base (a tray's floor) and 3 cm above its top
        return bool(horiz <= objs[b].footprint and Tb[2, 3] + 0.002 <= Ta[2, 3] <= top_b + 0.03)
    if pred.name == "inside":
        return bool(horiz <= objs[b].footprint and Ta[2, 3] < top_b)
    raise ValueError(f"unknown predicate {pred.name!r}")


def poured(a: str, b, Tb: np.ndarray, poses: dict) -> tuple[int, int]:
    """How many of ``a``'s beads lie inside the object ``b`` (a scene object at pose ``Tb``), of how many tracked."""
    beads = np.array([T[:3, 3] for name, T in poses.items() if name.startswith(f"{a}:bead")]).reshape(-1, 3)
    if not len(beads):
        return 0, 0
    lo, hi = b.bounds
    local = (geometry.inverse(Tb) @ np.c_[beads, np.ones(len(beads))].T).T[:, :3]
    return int(np.all((local >= lo) & (local <= hi), axis=1).sum()), len(beads)


def evaluate(task, poses: dict) -> dict[str, bool]:
    """Each of the task's success predicates (as text) and whether it holds at ``poses``."""
    return {str(p): holds(p, task, poses) for p in task.success}


def explain(pred, task, poses: dict) -> str:
    """What was measured for ``pred`` at ``poses``, in words with numbers (why it holds or not)."""
    objs = {o.name: o for o in task.objects}
    a = pred.args[0]
    Ta = poses[a]
    if pred.name == "upright":
        tilt = float(np.degrees(np.arccos(np.clip(Ta[2, 2], -1.0, 1.0))))
        return f"{a} is tilted {tilt:.0f} deg from vertical (at most 15)"
    b = pred.args[1]
    Tb = poses[b]
    if pred.name == "poured":
        inside, total = poured(a, objs[b], Tb, poses)
        if not total:
            return f"no bead of {a} is tracked (beads are simulated only)"
        return f"{inside} of {a}'s {total} beads are in {b} (at least {float(pred.args[2]):.0%} must be)"
    horiz = float(np.linalg.norm(Ta[:2, 3] - Tb[:2, 3]))
    if pred.name == "near":
        return f"{a} is {horiz * 100:.1f} cm from {b} (at most {float(pred.args[2]) * 100:.1f})"
    over = f"{a}'s centre is {horiz * 100:.1f} cm from {b}'s (within {objs[b].footprint * 100:.1f})"
    above = (Ta[2, 3] - (Tb[2, 3] + objs[b].height)) * 100
    if pred.name == "on":
        return f"{over}; its bottom {above:+.1f} cm from {b}'s top (between {b}'s base and +3.0)"
    return f"{over}; its bottom {above:+.1f} cm from {b}'s top (below it)"
