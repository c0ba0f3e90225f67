"""A scripted demonstrator: free-floating hands perform a task's ``script:`` in the physics world.

``demonstrate(task, seed)`` returns one labelled :class:`~sparta_bt.demo.Demonstration`;
``generate(task, n, seed, out_dir)`` writes ``n`` of them. What varies with the seed:

- the initial layout, uniformly within each object's ``random`` ranges (x, y, yaw), without
  overlaps (rejection sampling);
- hand motion: minimum-jerk segments with random durations and pauses, and a random hand
  entry point;
- static distractors (``clutter_k`` blocks at free spots) and, with probability
  ``demos.distractor_pick``, an unnecessary manipulation: a distractor lifted and put back;
- the order of the step groups marked ``unordered``;
- tracking noise (``demos.noise_pos`` m, ``demos.noise_rot_deg`` degrees, Gaussian, per
  frame) and occlusion gaps (with probability ``demos.occlusions`` per object, one gap of
  0.3-0.8 s).

Physics stays on: objects are rigid bodies that fall, rest and are carried through fixed
constraints to the hand (the hands themselves do not collide: they stand for a person's
hand, which only holds). Labels come from what the demonstrator did: a grasp adds the
grasped object and everything resting on it (found by contact, recursively) to the hand;
a second hand on an already held object is a merge, letting go of it while the other hand
holds on is a split, and the last release adds the objects to the world.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from scipy.spatial.transform import Rotation, Slerp

from .. import geometry
from ..demo import Demonstration, write_csv
from ..events import WORLD, Event
from ..task import Part, SceneObject, Task, sample_layout
from .physics import DEMONSTRATION
from .world import World

HOVER = 0.12  # m above the grasp point before descending
TRANSPORT = 0.18  # m of clearance above the higher of start and goal while carrying
HAND_HEIGHT = 0.03  # m from an object's top to the hand frame at a top grasp
REST = np.array([0.35, -0.55, 1.15])


def _yaw(T) -> float:
    return float(Rotation.from_matrix(T[:3, :3]).as_euler("xyz")[2])


def _pose(xyz, yaw=0.0, rpy=None) -> np.ndarray:
    T = np.eye(4)
    T[:3, :3] = Rotation.from_euler("xyz", rpy if rpy is not None else [0, 0, yaw]).as_matrix()
    T[:3, 3] = xyz
    return T


def add_clutter(task: Task, poses: dict, rng, count: int) -> list[SceneObject]:
    """``count`` static distractor blocks at free spots of the table."""
    cx, cy = task.table["center"]
    sx, sy, h = task.table["size"]
    out: list[SceneObject] = []
    for k in range(count):
        for _ in range(200):
            xy = np.array([cx + rng.uniform(-0.4, 0.4) * sx, cy + rng.uniform(-0.4, 0.4) * sy])
            if all(
                np.linalg.norm(xy - T[:2, 3]) > o.footprint + 0.06
                for o, T in [(o, poses[o.name]) for o in task.objects + out]
            ):
                size = tuple(rng.uniform(0.04, 0.06, 3))
                o = SceneObject(
                    f"clutter_{k + 1}",
                    "clutter",
                    [Part("box", size, _pose([0, 0, size[2] / 2]))],
                    0.1,
                    (0.45, 0.5, 0.6, 1.0),
                    _pose([*xy, h], rng.uniform(-np.pi, np.pi)),
                    {},
                    {},
                    True,
                )
                poses[o.name] = o.pose
                out.append(o)
                break
    return out


class _Recorder:
    """Steps the world and records every object's and hand's pose at ``rate``."""

    def __init__(self, world: World, names, rate: float):
        self.world, self.names, self.rate = world, names, rate
        self.every = max(1, int(round(1.0 / (rate * world.dt))))
        self.frames: list[np.ndarray] = []
        self.count = 0

    @property
    def t(self) -> float:
        return len(self.frames) / self.rate

    def step(self, n=1):
        for _ in range(n):
            self.world.step()
            self.count += 1
            if self.count % self.every == 0:
                self.frames.append(np.stack([self.pose(n) for n in self.names]))

    def pose(self, name):
        return self.world.hand_pose(name) if name in self.world.hands else self.world.object_pose(name)

    def seconds(self, s):
        self.step(int(round(s / self.world.dt)))


class Demonstrator:
    """Performs ``task``'s script once with free-floating hands, everything that varies drawn from ``seed``.

    :meth:`run` returns the labelled demonstration.
    """

    def __init__(self, task: Task, seed: int):
        self.task = task
        self.seed = seed
        self.rng = np.random.default_rng(seed)
        hands = set()
        for step in self._flat(task.script):
            h = step.get("hand", "right_hand")
            hands.update(h if isinstance(h, list) else [h])
        self.hand_names = sorted(hands) or ["right_hand"]

    @staticmethod
    def _flat(script):
        for s in script:
            if "unordered" in s:
                for g in s["unordered"]:
                    yield from Demonstrator._flat(g)
            else:
                yield s

    def _steps(self) -> list[dict]:
        out = []
        for s in self.task.script:
            if "unordered" in s:
                groups = [list(g) for g in s["unordered"]]
                for k in self.rng.permutation(len(groups)):
                    out += groups[k]
            else:
                out.append(s)
        return out

    # ---- motion -----------------------------------------------------------------------------
    def _move(self, targets: dict[str, np.ndarray], speed: float = 0.45):
        """Minimum-jerk motion of hands to target poses (duration from distance and a random speed)."""
        starts = {h: self.world.hand_pose(h) for h in targets}
        dist = max(np.linalg.norm(targets[h][:3, 3] - starts[h][:3, 3]) for h in targets)
        ang = max(
            np.linalg.norm(Rotation.from_matrix(starts[h][:3, :3].T @ targets[h][:3, :3]).as_rotvec()) for h in targets
        )
        v = speed * self.rng.uniform(0.7, 1.3)
        duration = max(0.4, dist / v * 1.875, ang / 2.0)
        n = int(round(duration / self.world.dt))
        slerps = {
            h: Slerp([0, 1], Rotation.from_matrix(np.stack([starts[h][:3, :3], targets[h][:3, :3]]))) for h in targets
        }
        for k in range(1, n + 1):
            s = k / n
            s = 10 * s**3 - 15 * s**4 + 6 * s**5
            for h in targets:
                T = np.eye(4)
                T[:3, :3] = slerps[h](s).as_matrix()
                T[:3, 3] = starts[h][:3, 3] + s * (targets[h][:3, 3] - starts[h][:3, 3])
                self.world.move_hand(h, T)
            self.rec.step()

    def _pause(self, lo=0.15, hi=0.5):
        self.rec.seconds(self.rng.uniform(lo, hi))

    def _top(self, obj: str, hand: str, both: bool) -> bool:
        """Whether ``hand`` grasps ``obj`` from above: alone, or with two hands where the object's
        ``grasp: hands`` gives this hand's place."""
        return not both or hand in (self.objects[obj].grasp or {}).get("hands", {})

    def _grasp_frame(self, obj: str, hand: str, both: bool) -> np.ndarray:
        """obj_T_hand for a grasp: on top (one hand, or two at the places ``grasp: hands`` names), or on
        the object's sides (two hands)."""
        o = self.objects[obj]
        g = o.grasp or {}
        if not self._top(obj, hand, both):
            half = float(g.get("half_width", 0.12))
            side = -1.0 if hand == "right_hand" else 1.0
            return _pose([0, side * half, o.height * 0.6], rpy=[side * np.pi / 2, 0, 0])
        off = g["hands"][hand] if hand in g.get("hands", {}) else g.get("offset", [0.0, 0.0, 0.0])
        return _pose([off[0], off[1], o.height + HAND_HEIGHT + off[2]], rpy=[np.pi, 0, -float(g.get("yaw", 0.0))])

    def _riders(self, obj: str) -> set[str]:
        """Objects resting on ``obj``, recursively (they will move with it)."""
        p, w = self.world.p, self.world
        out, todo = set(), [obj]
        while todo:
            base = todo.pop()
            for name, body in w.bodies.items():
                if name in out or name == obj:
                    continue
                contacts = p.getContactPoints(body, w.bodies[base], **w.kw)
                if contacts and w.object_pose(name)[2, 3] > w.object_pose(base)[2, 3] + 0.002:
                    out.add(name)
                    todo.append(name)
        return out

    # ---- steps ------------------------------------------------------------------------------
    def grasp(self, obj: str, hands: list[str]):
        """Bring ``hands`` to ``obj`` and grip it and what rests on it: from above with one hand, its sides with two.

        Labels an ``add`` of the group to the first hand, and a ``merge`` when a second hand joins one that holds it.
        """
        w = self.world
        T_obj = w.object_pose(obj)
        yaw_obj = Rotation.from_euler("z", _yaw(T_obj)).as_matrix()
        targets, hovers = {}, {}
        for h in hands:
            G = self._grasp_frame(obj, h, len(hands) > 1)
            T = T_obj.copy()
            T[:3, :3] = yaw_obj if self._top(obj, h, len(hands) > 1) else T_obj[:3, :3]
            targets[h] = T @ G
            hovers[h] = targets[h].copy()
            hovers[h][2, 3] += HOVER
        group = {obj} | self._riders(obj)
        for h in hands:  # with two hands, one after the other: the second joins the first
            self._move({h: hovers[h]})
            self._move({h: targets[h]}, speed=0.2)
            self._pause(0.2, 0.5)
            others = [k for k, held in self.held.items() if obj in held and k != h]
            self.constraints[h] = w.hand_attach(h, obj)
            self.held[h] = group
            if others:
                self.labels.append(Event("merge", manipulators=frozenset([others[0], h]), t=self.rec.t))
            else:
                self.labels.append(Event("add", frozenset(group), h, t=self.rec.t))
        self._pause(0.1, 0.3)

    def _target(self, obj: str, step: dict) -> np.ndarray:
        w = self.world
        jitter = step.get("jitter", [0.02, 0.02, 0.2])
        dx, dy, dyaw = (self.rng.uniform(-1, 1) * np.array(jitter, float)).tolist()
        if "on" in step:
            base = step["on"]
            off = step.get("offset", [0.0, 0.0])
            if base == "table":
                Tb = _pose([*self.task.table["center"], self.task.table["height"]])
                z = 0.0
            else:
                Tb = w.object_pose(base)
                z = self.objects[base].height
            T = Tb @ _pose([off[0] + dx, off[1] + dy, z + 0.004], _yaw(np.eye(4)) + dyaw)
            T[:3, :3] = (
                Rotation.from_euler("z", _yaw(Tb) + dyaw).as_matrix() @ w.object_pose(obj)[:3, :3]
                if step.get("keep_yaw", False)
                else Rotation.from_euler("z", _yaw(Tb) + dyaw).as_matrix()
            )
            return T
        at = step["at"]
        if at["relative_to"] == "table":  # the table's centre, on its top
            Tb = _pose([*self.task.table["center"], self.task.table["height"]])
        else:
            Tb = w.object_pose(at["relative_to"])
        xyz = np.array(at.get("xyz", [0, 0, 0]), float) + [dx, dy, 0.004]
        return Tb @ _pose(xyz, float(at.get("yaw", 0.0)) + dyaw * 0.25)

    def place(self, obj: str, step: dict):
        """Carry ``obj`` with the hands that hold it to the step's target, set it down, let go and retreat.

        Labels a ``split`` for a hand that lets go while another holds on, and an ``add`` to the world for the last.
        """
        w = self.world
        hands = [h for h, held in self.held.items() if obj in held]
        goal = self._target(obj, step)
        T_obj = w.object_pose(obj)
        rel = {h: geometry.relative(T_obj, w.hand_pose(h)) for h in hands}
        lift_z = max(T_obj[2, 3], goal[2, 3]) + TRANSPORT
        up = {h: w.hand_pose(h) for h in hands}
        for h in hands:
            up[h][2, 3] += lift_z - T_obj[2, 3]
        self._move(up)
        over = {h: (goal @ rel[h]) for h in hands}
        for h in hands:
            over[h][2, 3] += lift_z - goal[2, 3]
        self._move(over)
        down = {h: goal @ rel[h] for h in hands}
        self._move(down, speed=0.15)
        self._pause(0.2, 0.4)
        group = self.held[hands[0]]
        for _, h in enumerate(sorted(hands, reverse=len(hands) > 1)):
            w.hand_release(self.constraints.pop(h))
            del self.held[h]
            rest = [o for o in self.held if obj in self.held[o]]
            if rest:
                self.labels.append(Event("split", manipulators=frozenset([rest[0], h]), t=self.rec.t))
                self._retreat([h])
            else:
                self.labels.append(Event("add", frozenset(group), WORLD, t=self.rec.t))
        self._pause(0.2, 0.5)
        self._retreat(hands)

    def carry(self, obj: str, step: dict):
        """Lift ``obj`` with the hands that hold it and carry it to the step's target, holding on."""
        w = self.world
        hands = [h for h, held in self.held.items() if obj in held]
        goal = self._target(obj, step)
        T_obj = w.object_pose(obj)
        rel = {h: geometry.relative(T_obj, w.hand_pose(h)) for h in hands}
        up = {h: w.hand_pose(h) for h in hands}
        for h in hands:
            up[h][2, 3] += TRANSPORT
        self._move(up)
        self._move({h: goal @ rel[h] for h in hands})
        self._pause(0.2, 0.5)

    def release(self, obj: str, hand: str):
        """``hand`` lets go of ``obj`` and backs off: a ``split`` while another hand holds it, else an ``add`` to the world."""
        if hand not in self.constraints or obj not in self.held.get(hand, ()):
            raise ValueError(f"release: {hand} does not hold {obj}")
        group = self.held[hand]
        self.world.hand_release(self.constraints.pop(hand))
        del self.held[hand]
        rest = [h for h in self.held if obj in self.held[h]]
        if rest:
            self.labels.append(Event("split", manipulators=frozenset([rest[0], hand]), t=self.rec.t))
        else:
            self.labels.append(Event("add", frozenset(group), WORLD, t=self.rec.t))
        self._pause(0.1, 0.3)
        self._retreat([hand])
        self._pause(0.1, 0.3)

    def _retreat(self, hands):
        away = {}
        for h in hands:
            T = self.world.hand_pose(h)
            T[2, 3] += HOVER
            away[h] = T
        self._move(away)

    def tilt(self, obj: str, step: dict):
        """Tilt the held ``obj`` by the step's ``angle`` (degrees, +-10 %) about a horizontal axis through the
        hand, its top towards the ``over`` object (or the world's x axis), and back.

        With ``over``, the hands first move above that object (by ``offset``, 15 cm above its top);
        the tilt is held for 0.5-1 s, so what the object holds pours out.
        """
        hands = [h for h, held in self.held.items() if obj in held]
        angle = np.radians(float(step.get("angle", 100))) * self.rng.uniform(0.9, 1.1)
        over = step.get("over")
        w = self.world
        if over:
            T = {h: w.hand_pose(h) for h in hands}
            Tb = w.object_pose(over)
            for h in hands:
                T[h][:2, 3] = Tb[:2, 3] + np.array(step.get("offset", [0.0, -0.08]))
                T[h][2, 3] = (
                    Tb[2, 3] + self.objects[over].height + 0.15 + (w.hand_pose(h)[2, 3] - w.object_pose(obj)[2, 3])
                )
            self._move(T)
        start = {h: w.hand_pose(h) for h in hands}
        toward = np.array([1.0, 0.0])
        if over:
            d = w.object_pose(over)[:2, 3] - w.object_pose(obj)[:2, 3]
            toward = d / np.linalg.norm(d) if np.linalg.norm(d) > 1e-3 else toward
        axis = np.cross([0.0, 0.0, 1.0], [*toward, 0.0])  # turning about it takes the object's top towards ``over``
        R = Rotation.from_rotvec(axis * angle).as_matrix()
        tilted = {}
        for h in hands:
            tilted[h] = start[h].copy()
            tilted[h][:3, :3] = R @ start[h][:3, :3]
        self._move(tilted)
        self._pause(0.5, 1.0)
        self._move(start)

    # ---- the demonstration --------------------------------------------------------------------
    def run(self) -> Demonstration:
        """Perform the demonstration in a new world and return it, with tracking noise and occlusion gaps added.

        Samples the layout and clutter, maybe picks and puts back a distractor, performs the script's steps and brings
        the hands back to rest.
        """
        task, rng = self.task, self.rng
        poses = sample_layout(task, rng)
        clutter = add_clutter(task, poses, rng, int(rng.integers(1, 3)))
        scene = Task(**{**task.__dict__, "objects": task.objects + clutter})
        self.objects = {o.name: o for o in scene.objects}
        self.world = World(
            scene, with_robot=False, hands=tuple(self.hand_names), initial_poses=poses, physics=DEMONSTRATION
        )
        try:
            for h in self.hand_names:
                side = -1.0 if h == "right_hand" else 1.0
                start = REST * [1, -side, 1] + [rng.uniform(-0.05, 0.05), rng.uniform(-0.05, 0.05), 0]
                start[1] = side * abs(REST[1])
                self.world.teleport_hand(h, _pose(start, rpy=[np.pi, 0, 0]))
            self.world.settle(0.5)
            names = [o.name for o in scene.objects] + self.hand_names
            self.rec = _Recorder(self.world, names, task.demos["rate"])
            self.held: dict[str, set] = {}
            self.constraints: dict[str, int] = {}
            self.labels: list[Event] = []
            self.rec.seconds(rng.uniform(0.4, 0.8))
            if clutter and rng.uniform() < task.demos["distractor_pick"]:
                c = clutter[int(rng.integers(len(clutter)))].name
                self.grasp(c, ["right_hand"] if "right_hand" in self.hand_names else self.hand_names[:1])
                self.place(
                    c, {"at": {"relative_to": c, "xyz": [rng.uniform(-0.04, 0.04), rng.uniform(-0.04, 0.04), 0]}}
                )
            for step in self._steps():
                self._do(step)
            for h in self.hand_names:
                self._move({h: _pose(REST * [1, 1 if h == "right_hand" else -1, 1], rpy=[np.pi, 0, 0])})
            self.rec.seconds(rng.uniform(0.4, 0.8))
        finally:
            self.world.close()
        return self._demonstration(names)

    def _do(self, step):
        hands = step.get("hand", "right_hand")
        hands = hands if isinstance(hands, list) else [hands]
        if "wait" in step:
            self.rec.seconds(float(step["wait"]))
        elif "grasp" in step:
            self.grasp(step["grasp"], hands)
        elif "place" in step:
            self.place(step["place"], step)
        elif "pick_place" in step:
            self.grasp(step["pick_place"], hands)
            self.place(step["pick_place"], step)
        elif "carry" in step:
            self.carry(step["carry"], step)
        elif "release" in step:
            self.release(step["release"], hands[0])
        elif "tilt" in step:
            self.tilt(step["tilt"], step)

    def _demonstration(self, names) -> Demonstration:
        task, rng = self.task, self.rng
        P = np.stack(self.rec.frames)  # (T, O, 4, 4)
        T, O = P.shape[:2]
        P[..., :3, 3] += rng.normal(0, task.demos["noise_pos"], (T, O, 3))
        dR = Rotation.from_rotvec(rng.normal(0, np.radians(task.demos["noise_rot_deg"]), (T * O, 3))).as_matrix()
        P[..., :3, :3] = np.einsum("toij,tojk->toik", P[..., :3, :3], dR.reshape(T, O, 3, 3))
        t = np.arange(T) / task.demos["rate"]
        visible = np.ones((T, O), bool)
        for k in range(O):
            if rng.uniform() < task.demos["occlusions"]:
                length = rng.uniform(0.3, 0.8)
                start = rng.uniform(0, max(t[-1] - length, 0.1))
                visible[(t >= start) & (t < start + length), k] = False
        manip = np.array([n in self.hand_names for n in names])
        return Demonstration(tuple(names), manip, t, P, visible, events=tuple(self.labels))


def demonstrate(task: Task, seed: int) -> Demonstration:
    """One labelled demonstration of ``task``, everything that varies drawn from ``seed``."""
    return Demonstrator(task, seed).run()


def generate(task: Task, n: int, seed: int, out_dir, progress=None, force: bool = False) -> list[Path]:
    """``n`` demonstrations with seeds ``seed, seed + 1, ...`` as ``out_dir/demo_KK.csv`` (+ labels).

    A folder that already holds demonstrations is refused unless ``force``, which replaces
    them (never a mix of two runs). The set is written to a temporary folder first and moved
    into place only when complete, so an interrupted run leaves the folder as it was; the
    task, seeds and sparta-bt version are recorded in ``out_dir/generated.yaml``.
    """
    import shutil
    import tempfile

    import yaml

    from .. import __version__
    from ..demo import demo_files, sidecar_paths
    from ..files import OutputError, atomic_write

    out_dir = Path(out_dir)
    old = demo_files(out_dir) if out_dir.is_dir() else []
    if old and not force:
        raise OutputError(
            out_dir,
            None,
            f"already holds {len(old)} demonstrations ({old[0].name}, ...); pass --force "
            "to replace them, or choose another folder",
        )
    out_dir.mkdir(parents=True, exist_ok=True)
    staging = Path(tempfile.mkdtemp(prefix=".generating-", dir=out_dir))
    try:
        written = []
        for k in range(n):
            demo = demonstrate(task, seed + k)
            path = staging / f"demo_{k:02d}.csv"
            write_csv(demo, path, decimals=5, features=False)
            written.append(path)
            if progress:
                progress(path)
        for f in old:  # the complete new set replaces the old one
            for q in (f, *sidecar_paths(f)):
                q.unlink(missing_ok=True)
        for f in sorted(staging.iterdir()):
            f.replace(out_dir / f.name)
        out = [out_dir / p.name for p in written]
        manifest = {
            "task": str(task.path),
            "first_seed": seed,
            "count": n,
            "seeds": {p.name: seed + k for k, p in enumerate(out)},
            "sparta_bt": __version__,
        }
        atomic_write(out_dir / "generated.yaml", yaml.safe_dump(manifest, sort_keys=False))
        return out
    finally:
        shutil.rmtree(staging, ignore_errors=True)
