"""A robot model: joints and links from its URDF (parsed with yourdfpy) plus its YAML config.

The URDF gives the kinematics (origins, axes, types, limits, velocity limits, mimic
relations); the YAML (``robots/NAME/NAME.yaml``) gives what planning needs on top: joint
groups, arms with their tool frames and grippers, and a home pose. Joints are always looked
up by name: yourdfpy lists them in file order, which is not chain order on the PR2.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..files import LocatedError

ROBOTS_DIR = Path(__file__).resolve().parents[2] / "robots"


class RobotConfigError(LocatedError):
    """A robot description that cannot be used; names the file and the field."""


@dataclass(frozen=True)
class Joint:
    """One URDF joint: kinematics (origin, axis, type, mimic) and limits (m or rad; m/s or rad/s; N or Nm).

    ``soft_lower`` / ``soft_upper`` are the limits planning keeps to: the URDF safety
    controller's, or the hard limits less the config's ``soft_limit_margin``.
    """

    name: str
    type: str  # revolute, continuous, prismatic, fixed
    parent: str
    child: str
    origin: np.ndarray  # 4x4, parent link -> joint frame
    axis: np.ndarray  # (3,) in the joint frame
    lower: float  # -inf / inf for continuous joints
    upper: float
    velocity: float
    effort: float
    soft_lower: float
    soft_upper: float
    mimic: tuple[str, float, float] | None  # (source joint, multiplier, offset)

    @property
    def movable(self) -> bool:
        """Whether the joint moves (revolute, continuous or prismatic), not fixed."""
        return self.type in ("revolute", "continuous", "prismatic")


@dataclass(frozen=True)
class Arm:
    """An arm of the config: its joint group, tool frame (a link) and gripper, by name."""

    name: str
    group: str
    tool_frame: str
    gripper: str


@dataclass(frozen=True)
class Gripper:
    """A gripper of the config: its driving joint and mimic joints, open and closed joint values, finger links."""

    name: str
    joint: str
    mimics: tuple[str, ...]
    open: float
    closed: float
    fingers: tuple[str, ...]
    force: float = 50.0  # N the fingers squeeze with when closed
    friction: float = 1.0  # between the finger pads and an object

    @property
    def holding_force(self) -> float:
        """The largest force (N) the closed fingers hold an object against: friction on both pads."""
        return 2.0 * self.friction * self.force


class RobotModel:
    """Joints, links, groups, arms, grippers and the home pose of one robot."""

    def __init__(self, urdf_path, config: dict, config_path="<config>"):
        import yourdfpy

        self.urdf_path = Path(urdf_path)
        self.config_path = str(config_path)
        try:
            urdf = yourdfpy.URDF.load(
                str(self.urdf_path),
                load_meshes=False,
                build_scene_graph=False,
                build_collision_scene_graph=False,
                load_collision_meshes=False,
            )
        except Exception as exc:
            raise RobotConfigError(self.urdf_path, None, f"not a URDF yourdfpy can read ({exc})") from None
        self.base_link = config.get("base_link", urdf.base_link)
        self.joints: dict[str, Joint] = {}
        margin = float(config.get("soft_limit_margin", 0.0))
        for name, j in urdf.joint_map.items():
            origin = np.eye(4) if j.origin is None else np.asarray(j.origin, float)
            axis = np.array([1.0, 0, 0]) if j.axis is None else np.asarray(j.axis, float)
            lim = j.limit
            cont = j.type == "continuous"
            lower = -np.inf if cont or lim is None or lim.lower is None else float(lim.lower)
            upper = np.inf if cont or lim is None or lim.upper is None else float(lim.upper)
            sc = j.safety_controller
            if sc is not None and sc.soft_lower_limit is not None and np.isfinite(lower):
                sl, su = max(lower, float(sc.soft_lower_limit)), min(upper, float(sc.soft_upper_limit))
            else:
                sl, su = lower + margin, upper - margin
            mimic = (j.mimic.joint, float(j.mimic.multiplier or 1.0), float(j.mimic.offset or 0.0)) if j.mimic else None
            self.joints[name] = Joint(
                name,
                j.type,
                j.parent,
                j.child,
                origin,
                axis / np.linalg.norm(axis),
                lower,
                upper,
                float(lim.velocity) if lim is not None and lim.velocity else np.inf,
                float(lim.effort) if lim is not None and lim.effort else np.inf,
                sl,
                su,
                mimic,
            )
        self.links = set(urdf.link_map)
        self.parent_joint = {j.child: j for j in self.joints.values()}
        self.groups: dict[str, tuple[str, ...]] = {}
        for g, names in (config.get("groups") or {}).items():
            for n in names:
                if n not in self.joints:
                    raise RobotConfigError(config_path, None, f"groups.{g}: unknown joint {n!r}")
            self.groups[g] = tuple(names)
        self.grippers = {}
        for g, c in (config.get("grippers") or {}).items():
            for n in [c.get("joint"), *c.get("mimics", [])]:
                if n not in self.joints:
                    raise RobotConfigError(config_path, None, f"grippers.{g}: unknown joint {n!r}")
            self.grippers[g] = Gripper(
                g,
                c["joint"],
                tuple(c.get("mimics", [])),
                float(c["open"]),
                float(c["closed"]),
                tuple(c.get("fingers", [])),
                float(c.get("force", 50.0)),
                float(c.get("friction", 1.0)),
            )
        self.arms = {}
        for a, c in (config.get("arms") or {}).items():
            if c.get("group") not in self.groups:
                raise RobotConfigError(config_path, None, f"arms.{a}.group: unknown group {c.get('group')!r}")
            if c.get("tool_frame") not in self.links:
                raise RobotConfigError(config_path, None, f"arms.{a}.tool_frame: unknown link {c.get('tool_frame')!r}")
            if c.get("gripper") not in self.grippers:
                raise RobotConfigError(config_path, None, f"arms.{a}.gripper: unknown gripper {c.get('gripper')!r}")
            self.arms[a] = Arm(a, c["group"], c["tool_frame"], c["gripper"])
        self.home = {}
        for n, v in (config.get("home") or {}).items():
            if n not in self.joints:
                raise RobotConfigError(config_path, None, f"home: unknown joint {n!r}")
            self.home[n] = float(v)
        self.sim_velocity_scale = {k: float(v) for k, v in (config.get("sim_velocity_scale") or {}).items()}
        self.motion_limits: dict[str, dict[str, float]] = {}
        for kind in ("acceleration", "jerk"):
            given = (config.get("motion_limits") or {}).get(kind) or {}
            for n, v in given.items():
                if n != "default" and n not in self.joints:
                    raise RobotConfigError(config_path, None, f"motion_limits.{kind}: unknown joint {n!r}")
                if not isinstance(v, (int, float)) or not np.isfinite(v) or v <= 0:
                    raise RobotConfigError(
                        config_path, None, f"motion_limits.{kind}.{n}: expected a positive number, got {v!r}"
                    )
            self.motion_limits[kind] = {k: float(v) for k, v in given.items()}
        self.demo_hands = dict(config.get("demo_hands") or {})
        for hand, arm in self.demo_hands.items():
            if arm not in self.arms:
                raise RobotConfigError(config_path, None, f"demo_hands.{hand}: unknown arm {arm!r}")
        h = config.get("demo_hand_in_tool") or {}
        from scipy.spatial.transform import Rotation

        self.demo_hand_in_tool = np.eye(4)
        self.demo_hand_in_tool[:3, :3] = Rotation.from_euler("xyz", h.get("rpy", [0, 0, 0])).as_matrix()
        self.demo_hand_in_tool[:3, 3] = h.get("xyz", [0, 0, 0])

    @property
    def movable_joints(self) -> list[str]:
        """Names of the joints that move on their own (movable, not mimic), in URDF order."""
        return [n for n, j in self.joints.items() if j.movable and j.mimic is None]

    def path_to(self, link: str) -> list[Joint]:
        """The joints from the base link to ``link``, in chain order."""
        if link not in self.links:
            raise KeyError(f"no link {link!r} in {self.urdf_path.name}")
        path = []
        while link != self.base_link:
            j = self.parent_joint.get(link)
            if j is None:
                raise KeyError(f"link {link!r} is not below {self.base_link!r}")
            path.append(j)
            link = j.parent
        return path[::-1]

    def limits(self, joints, soft: bool = True) -> tuple[np.ndarray, np.ndarray]:
        """Lower and upper position limits of ``joints`` (names), the soft ones unless ``soft`` is False."""
        lo = np.array([self.joints[n].soft_lower if soft else self.joints[n].lower for n in joints])
        hi = np.array([self.joints[n].soft_upper if soft else self.joints[n].upper for n in joints])
        return lo, hi

    def velocity_limits(self, joints) -> np.ndarray:
        """Velocity limits (rad/s or m/s; inf where the URDF gives none) of ``joints`` (names)."""
        return np.array([self.joints[n].velocity for n in joints])

    def acceleration_limits(self, joints) -> np.ndarray:
        """Acceleration limits (rad/s^2 or m/s^2) of ``joints``: ``motion_limits.acceleration`` of the robot YAML."""
        return self._motion_limit("acceleration", joints, 2.0)

    def jerk_limits(self, joints) -> np.ndarray:
        """Jerk limits (rad/s^3 or m/s^3) of ``joints``: ``motion_limits.jerk`` of the robot YAML."""
        return self._motion_limit("jerk", joints, 60.0)

    def _motion_limit(self, kind: str, joints, fallback: float) -> np.ndarray:
        given = self.motion_limits.get(kind, {})
        return np.array([given.get(n, given.get("default", fallback)) for n in joints])

    def home_vector(self, joints) -> np.ndarray:
        """The home pose's values of ``joints`` (names), 0 for joints it does not name."""
        return np.array([self.home.get(n, 0.0) for n in joints])

    def chain(self, group_or_joints, tip: str, fixed: dict | None = None, engine: str = "auto"):
        """A :class:`~.chain.KinematicChain` of a group (by name) or of joints (names) to link ``tip``.

        Joints on the path that are not in the chain hold ``fixed`` values (default the home pose, else 0);
        ``engine`` picks the chain's kinematics (Pinocchio where installed, or numpy).
        """
        from .chain import KinematicChain

        joints = self.groups[group_or_joints] if isinstance(group_or_joints, str) else tuple(group_or_joints)
        return KinematicChain(self, joints, tip, fixed, engine)


def load_robot(path="pr2") -> RobotModel:
    """A robot from its YAML config (``robots/NAME/NAME.yaml``), or by name from ``robots/``."""
    path = Path(path)
    if path.suffix not in (".yaml", ".yml"):
        path = ROBOTS_DIR / str(path) / f"{path.name}.yaml"
    from ..files import load_yaml

    cfg = load_yaml(path, "robot description", RobotConfigError)
    if not isinstance(cfg, dict) or "urdf" not in cfg:
        raise RobotConfigError(path, None, "expected a mapping with a 'urdf' field")
    return RobotModel(path.parent / cfg["urdf"], cfg, path)
