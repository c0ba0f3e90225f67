"""The robot: its URDF model (through yourdfpy), fast kinematic chains and its configuration."""

from .chain import KinematicChain
from .model import RobotModel, load_robot

__all__ = ["KinematicChain", "RobotModel", "load_robot"]
