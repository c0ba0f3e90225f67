"""Kinematic demonstrations built by script, for tests and benchmarks (no physics).

A :class:`Script` moves free-floating hands with minimum-jerk profiles; a grasped object
follows its hand rigidly; every grasp and release is recorded as a label. Tracking noise,
occlusions and static distractors are options. This is not the physics demonstrator of
``sparta_bt.sim``: it is a small, exact tool for checking what the learner finds.

    s = Script(seed=0)
    s.add("toast", [0.5, 0, 0.8]); s.add_hand("right_hand", [0.3, -0.3, 1.0])
    s.move("right_hand", [0.5, 0, 0.85], 1.0); s.grasp("right_hand", "toast")
    s.move("right_hand", [0.7, 0.2, 0.95], 1.0); s.release("right_hand")
    demo = s.demonstration()
"""
from __future__ import annotations

import numpy as np
from scipy.spatial.transform import Rotation, Slerp

from .demo import Demonstration
from .events import WORLD, Event


def pose(xyz, rotvec=(0.0, 0.0, 0.0)) -> np.ndarray:
    T = np.eye(4)
    T[:3, :3] = Rotation.from_rotvec(rotvec).as_matrix()
    T[:3, 3] = xyz
    return T


class Script:
    def __init__(self, rate: float = 30.0, noise_pos: float = 0.0, noise_rot: float = 0.0, seed: int = 0):
        self.rate = rate
        self.noise_pos, self.noise_rot = noise_pos, noise_rot
        self.rng = np.random.default_rng(seed)
        self.names: list[str] = []
        self.manip: list[bool] = []
        self.current: dict[str, np.ndarray] = {}
        self.frames: list[dict[str, np.ndarray]] = []
        self.hidden: list[tuple[str, float, float]] = []
        self.held: dict[str, dict[str, np.ndarray]] = {}   # hand -> {object: hand_T_object}
        self.labels: list[Event] = []

    # -- scene ------------------------------------------------------------------------------
    def add(self, name, xyz, rotvec=(0, 0, 0)):
        self.names.append(name)
        self.manip.append(False)
        self.current[name] = pose(xyz, rotvec)
        return self

    def add_hand(self, name, xyz, rotvec=(0, 0, 0)):
        self.add(name, xyz, rotvec)
        self.manip[-1] = True
        self.held[name] = {}
        return self

    @property
    def t(self) -> float:
        return len(self.frames) / self.rate

    def _record(self):
        self.frames.append({k: v.copy() for k, v in self.current.items()})

    # -- actions -----------------------------------------------------------------------------
    def wait(self, duration: float):
        for _ in range(int(round(duration * self.rate))):
            self._record()
        return self

    def move(self, hand, xyz, duration: float, rotvec=None):
        """Minimum-jerk motion of ``hand`` (and what it holds) to ``xyz`` (and ``rotvec``)."""
        start = self.current[hand].copy()
        goal = pose(xyz, Rotation.from_matrix(start[:3, :3]).as_rotvec() if rotvec is None else rotvec)
        n = max(1, int(round(duration * self.rate)))
        slerp = Slerp([0, 1], Rotation.from_matrix(np.stack([start[:3, :3], goal[:3, :3]])))
        for k in range(1, n + 1):
            s = k / n
            s = 10 * s**3 - 15 * s**4 + 6 * s**5
            T = np.eye(4)
            T[:3, :3] = slerp(s).as_matrix()
            T[:3, 3] = start[:3, 3] + s * (goal[:3, 3] - start[:3, 3])
            self._set(hand, T)
            self._record()
        return self

    def _set(self, hand, T):
        self.current[hand] = T
        for obj, rel in self.held[hand].items():
            self.current[obj] = T @ rel

    def holder(self, obj):
        return [h for h, objs in self.held.items() if obj in objs]

    def grasp(self, hand, obj):
        others = self.holder(obj)
        self.held[hand][obj] = np.linalg.inv(self.current[hand]) @ self.current[obj]
        if others:
            self.labels.append(Event("merge", manipulators=frozenset([others[0], hand]), t=self.t))
        else:
            self.labels.append(Event("add", frozenset([obj]), hand, t=self.t))
        return self

    def release(self, hand, obj=None):
        objs = [obj] if obj else list(self.held[hand])
        for o in objs:
            del self.held[hand][o]
            others = self.holder(o)
            if others:
                self.labels.append(Event("split", manipulators=frozenset([others[0], hand]), t=self.t))
            else:
                self.labels.append(Event("add", frozenset([o]), WORLD, t=self.t))
        return self

    def hide(self, name, t0: float, t1: float):
        self.hidden.append((name, t0, t1))
        return self

    # -- result -------------------------------------------------------------------------------
    def demonstration(self, labels: bool = True) -> Demonstration:
        T, O = len(self.frames), len(self.names)
        poses = np.stack([np.stack([f[n] for n in self.names]) for f in self.frames])
        if self.noise_pos:
            poses[..., :3, 3] += self.rng.normal(0, self.noise_pos, (T, O, 3))
        if self.noise_rot:
            dR = Rotation.from_rotvec(self.rng.normal(0, self.noise_rot, (T * O, 3))).as_matrix()
            poses[..., :3, :3] = np.einsum("toij,tojk->toik", poses[..., :3, :3], dR.reshape(T, O, 3, 3))
        t = np.arange(T) / self.rate
        visible = np.ones((T, O), bool)
        for name, t0, t1 in self.hidden:
            visible[(t >= t0) & (t < t1), self.names.index(name)] = False
        return Demonstration(tuple(self.names), np.array(self.manip), t, poses, visible,
                             events=tuple(self.labels) if labels else ())
