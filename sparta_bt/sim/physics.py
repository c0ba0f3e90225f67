"""The physics a :class:`~sparta_bt.sim.world.World` steps with: time step, solver iterations, contact friction.

Two settings, each chosen by measurement (docs/performance.md, "The simulation"):

- :data:`ROBOT` for the robot's world (``run --sim``, ``bridge serve --sim``, ``bench sim``):
  the scene's objects as rigid bodies, steps of 1/240 s with pyramid friction, spinning friction
  only on objects with a round part, rolling friction only on objects with a sphere part, and
  contacts that persist 1 cm apart. (Steps of 1/120 s cost half as much and lose thin grasps
  and riders: toast and set_table 18/20 where these settings give 20/20.)
- :data:`DEMONSTRATION` for the scripted demonstrations and their playback, as the shipped
  demonstrations were recorded (they regenerate byte for byte): PyBullet's implicit cone
  friction, rolling and spinning friction on every object, PyBullet's 2 cm contact distance.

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
    common approximation), ``spinning_friction`` (about a contact's normal) on ``"all"`` objects or
    only on ``"round"`` ones (with a cylinder or sphere part), and ``rolling_friction`` on ``"all"``
    objects, on ``"round"`` ones or only on ``"spheres"`` (with a sphere part), ``contact_breaking``: how far apart (m)
    two bodies' contact points persist, and how far their bounding boxes reach beyond their shapes, and
    ``rigid_bodies``: whether the scene's single-body things (objects, beads, table, floor; a demonstrator's
    hands stay multibodies, as PyBullet fixes no rigid body to the world by a constraint) are
    Bullet's rigid bodies (``useMaximalCoordinates``) rather than one-link multibodies.

    A one-link multibody is the same rigid body, but each of its contacts goes through
    the multibody solver's setup (a Jacobian row per contact and friction direction): the
    resting toast scene's step costs 0.15 ms so, against 0.10 ms with rigid bodies.
    The robot stays a multibody (its joints), and its links meet rigid bodies in the same solver.

    A flat face resting on several contact points resists spinning and rolling through the
    points' own friction, and the extra rows PyBullet adds for it bound the same motion again:
    its solver never converges on them, and runs every iteration over every body of their
    island (the robot too, when its links come near). A sphere rests on a point, so nothing
    else resists its rolling; a cylinder standing on an end face rests on several points, and
    lying on its side it rolls on a line, as a real one nearly freely does.

    PyBullet's 2 cm contact distance keeps points of bodies that are 2 cm apart as rows of its
    solver, and joins bodies whose boxes come within 2 cm into one island; 1 cm is more than
    anything here moves in a step of 1/240 s (a fall from 30 cm; the tool moves at most 2 mm)."""

    dt: float = 1.0 / 240.0
    solver_iterations: int = 60
    cone_friction: bool = False
    spinning_friction: str = "round"
    rolling_friction: str = "spheres"
    contact_breaking: float = 0.01
    rigid_bodies: bool = True

    def __post_init__(self):
        if not self.dt > 0:
            raise ValueError(f"Physics.dt: expected a positive time step in seconds, got {self.dt!r}")
        if not self.contact_breaking > 0:
            raise ValueError(
                f"Physics.contact_breaking: expected a positive distance in m, got {self.contact_breaking!r}"
            )
        if self.spinning_friction not in ("all", "round"):
            raise ValueError(f"Physics.spinning_friction: expected 'all' or 'round', got {self.spinning_friction!r}")
        if self.rolling_friction not in ("all", "round", "spheres"):
            raise ValueError(
                f"Physics.rolling_friction: expected 'all', 'round' or 'spheres', got {self.rolling_friction!r}"
            )

    def spins(self, shapes) -> bool:
        """Whether an object made of parts of these ``shapes`` gets spinning friction."""
        return self.spinning_friction == "all" or any(s in ("cylinder", "sphere") for s in shapes)

    def rolls(self, shapes) -> bool:
        """Whether an object made of parts of these ``shapes`` gets rolling friction."""
        if self.rolling_friction == "round":
            return any(s in ("cylinder", "sphere") for s in shapes)
        return self.rolling_friction == "all" or "sphere" in shapes


ROBOT = Physics()
DEMONSTRATION = Physics(
    cone_friction=True, spinning_friction="all", rolling_friction="all", contact_breaking=0.02, rigid_bodies=False
)
