"""The robot: its URDF model (through yourdfpy), fast kinematic chains and its configuration."""

from .chain import ChainUnion, KinematicChain
from .model import RobotModel, load_robot

__all__ = ["ChainUnion", "KinematicChain", "RobotModel", "load_robot"]
