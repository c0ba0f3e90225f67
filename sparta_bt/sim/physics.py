"""The physics a :class:`~sparta_bt.sim.world.World` steps with: time step, solver iterations, contact friction.

Two settings, each chosen by measurement (docs/performance.md, "The simulation"):

- :data:`ROBOT` for the robot's world (``run --sim``, ``bridge serve --sim``, ``bench sim``):
  steps of 1/240 s with pyramid friction, and rolling and spinning friction only on objects with
  a round part. (Steps of 1/120 s cost half as much and lose thin grasps and riders: toast and
  set_table 18/20 where these settings give 20/20.)
- :data:`DEMONSTRATION` for the scripted demonstrations and their playback, as the shipped
  demonstrations were recorded (they regenerate byte for byte): PyBullet's implicit cone
  friction, rolling and spinning friction on every object.

One example::

    from sparta_bt.sim.physics import Physics
    from sparta_bt.sim.world import World

    World(task, physics=Physics(dt=1 / 120))   # coarser steps than ROBOT's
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

    dt: float = 1.0 / 240.0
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


ROBOT = Physics()
DEMONSTRATION = Physics(cone_friction=True, rolling_friction="all")
