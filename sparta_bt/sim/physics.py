"""The physics a :class:`~sparta_bt.sim.world.World` steps with: time step, solver iterations, contact friction.

Two settings, each chosen by measurement (docs/performance.md, "The simulation"):

- :func:`robot_physics` for the robot's world (``run --sim``, ``bridge serve --sim``, ``bench sim``):
  steps of 1/120 s with pyramid friction, and rolling and spinning friction only on objects with
  a round part. A scene with poured contents (beads) steps at 1/240 s: at 1/120 s a bead falling
  from a tilted cup passes through a bowl's 1 cm floor.
- :data:`DEMONSTRATION` for the scripted demonstrations and their playback, as the shipped
  demonstrations were recorded (they regenerate byte for byte): steps of 1/240 s, PyBullet's
  implicit cone friction, rolling and spinning friction on every object.

One example::

    from sparta_bt.sim.world import World
    from sparta_bt.sim.physics import Physics

    World(task, physics=Physics(dt=1 / 240))   # finer steps than robot_physics(task) gives
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Physics:
    """How a world steps: ``dt`` seconds per step, ``solver_iterations`` of PyBullet's constraint solver,
    ``cone_friction`` (PyBullet's implicit friction cone; False: the pyramid of two directions, the
    common approximation), and ``rolling_friction``: on ``"all"`` objects or only on ``"round"`` ones
    (with a cylinder or sphere part: a curved surface resting on a line or a point has no other
    resistance to rolling or spinning; a flat face resting on several contact points has it from the
    points' own friction)."""

    dt: float = 1.0 / 120.0
    solver_iterations: int = 60
    cone_friction: bool = False
    rolling_friction: str = "round"

    def __post_init__(self):
        if not self.dt > 0:
            raise ValueError(f"Physics.dt: expected a positive time step in seconds, got {self.dt!r}")
        if self.rolling_friction not in ("all", "round"):
            raise ValueError(f"Physics.rolling_friction: expected 'all' or 'round', got {self.rolling_friction!r}")

    def rolls(self, shapes) -> bool:
        """Whether an object made of parts of these ``shapes`` gets rolling and spinning friction."""
        return self.rolling_friction == "all" or any(s in ("cylinder", "sphere") for s in shapes)


DEMONSTRATION = Physics(dt=1.0 / 240.0, solver_iterations=60, cone_friction=True, rolling_friction="all")


def robot_physics(task) -> Physics:
    """The physics of ``task``'s robot world: 1/120 s steps, or 1/240 s where an object holds beads."""
    if any(o.contents for o in task.objects):
        return Physics(dt=1.0 / 240.0)
    return Physics()
