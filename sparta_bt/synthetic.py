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

Additions for stress data (all off by default; a script that does not use them gives the
same output, bit for bit, as before they existed): :meth:`Script.move_many` (several hands
at once), :meth:`Script.parallel` (one timeline of actions per hand, run concurrently),
``drift`` (empty hands that are not commanded wander slowly), :meth:`Script.brush` (a hand
sweeps past an object and nudges it, with no grasp), and the recording defects
``glitches`` (single- or two-frame jumps) and ``dropouts`` (short hidden spans) applied in
:meth:`Script.demonstration`. Their random draws come from streams of their own, spawned
from the seed, so switching one on never changes the tracking-noise draws.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from scipy.spatial.transform import Rotation, Slerp

from .demo import Demonstration
from .events import WORLD, Event


def pose(xyz, rotvec=(0.0, 0.0, 0.0)) -> np.ndarray:
    """The 4x4 pose at position ``xyz`` (m) with rotation vector ``rotvec`` (rad)."""
    T = np.eye(4)
    T[:3, :3] = Rotation.from_rotvec(rotvec).as_matrix()
    T[:3, 3] = xyz
    return T


def _rotvec_matrix(w) -> np.ndarray:
    """Rodrigues' formula (small, frequent rotations: faster than a scipy Rotation)."""
    a = float(np.sqrt(w @ w))
    if a < 1e-15:
        return np.eye(3)
    k = w / a
    K = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + np.sin(a) * K + (1 - np.cos(a)) * (K @ K)


class Script:
    """A scripted demonstration: place objects and hands, then move, grasp and release, frame by frame.

    Every action records frames at ``rate`` (Hz) and returns the script, so actions chain;
    grasps and releases record their labels. :meth:`demonstration` returns the recording,
    with tracking noise (``noise_pos`` in m, ``noise_rot`` in rad, standard deviations),
    hidden spans and recording defects; ``seed`` makes it reproducible.
    """

    def __init__(
        self,
        rate: float = 30.0,
        noise_pos: float = 0.0,
        noise_rot: float = 0.0,
        seed: int = 0,
        drift: float = 0.0,
        glitches: float = 0.0,
        dropouts: float = 0.0,
    ):
        """``drift``: about the peak speed (m/s) of the slow wander of idle, empty hands (a smooth
        sum of slow sinusoids in velocity, 0.08-0.3 Hz, easing in over 0.8 s); ``glitches`` and
        ``dropouts``: mean number per second of recording of tracking jumps and of short
        hidden spans, over all objects (see :meth:`demonstration`)."""
        self.rate = rate
        self.noise_pos, self.noise_rot = noise_pos, noise_rot
        self.rng = np.random.default_rng(seed)
        # streams of their own for drift, glitches and dropouts; none of them touches self.rng
        drift_seq, glitch_seq, dropout_seq = np.random.SeedSequence(seed).spawn(3)
        self.drift_rng = np.random.default_rng(drift_seq)
        self.glitch_rng = np.random.default_rng(glitch_seq)
        self.dropout_rng = np.random.default_rng(dropout_seq)
        self.drift = float(drift)
        self.glitches, self.dropouts = float(glitches), float(dropouts)
        self._drifts: dict[str, dict] = {}
        self._last_active: set[str] = set()
        self.defects: dict[str, list] = {"glitches": [], "dropouts": []}
        self.names: list[str] = []
        self.manip: list[bool] = []
        self.current: dict[str, np.ndarray] = {}
        self.frames: list[dict[str, np.ndarray]] = []
        self.hidden: list[tuple[str, float, float]] = []
        self.held: dict[str, dict[str, np.ndarray]] = {}  # hand -> {object: hand_T_object}
        self.labels: list[Event] = []

    # -- scene ------------------------------------------------------------------------------
    def add(self, name, xyz, rotvec=(0, 0, 0)):
        """Put object ``name`` in the scene at ``xyz`` (m), turned by ``rotvec`` (rad)."""
        self.names.append(name)
        self.manip.append(False)
        self.current[name] = pose(xyz, rotvec)
        return self

    def add_hand(self, name, xyz, rotvec=(0, 0, 0)):
        """Put manipulator (hand) ``name`` in the scene at ``xyz`` (m), turned by ``rotvec`` (rad)."""
        self.add(name, xyz, rotvec)
        self.manip[-1] = True
        self.held[name] = {}
        if self.drift > 0:
            self._drifts[name] = self._drift_params()
        return self

    @property
    def t(self) -> float:
        """The time (s) of the next frame: frames recorded so far over the rate."""
        return len(self.frames) / self.rate

    def _record(self):
        self.frames.append({k: v.copy() for k, v in self.current.items()})

    # -- actions -----------------------------------------------------------------------------
    def wait(self, duration: float):
        """Stand still; with ``drift``, empty hands other than the last ones commanded wander."""
        for _ in range(int(round(duration * self.rate))):
            self._drift_frame(self._last_active)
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
            self._drift_frame({hand})
            self._record()
        self._last_active = {hand}
        return self

    def _set(self, hand, T):
        self.current[hand] = T
        for obj, rel in self.held[hand].items():
            self.current[obj] = T @ rel

    def holder(self, obj):
        """The hands that hold ``obj`` now (a list, empty when it rests)."""
        return [h for h, objs in self.held.items() if obj in objs]

    def grasp(self, hand, obj):
        """``hand`` takes ``obj`` rigidly where it is; labelled an Add, or a Merge if another hand holds it."""
        others = self.holder(obj)
        self.held[hand][obj] = np.linalg.inv(self.current[hand]) @ self.current[obj]
        if others:
            self.labels.append(Event("merge", manipulators=frozenset([others[0], hand]), t=self.t))
        else:
            self.labels.append(Event("add", frozenset([obj]), hand, t=self.t))
        return self

    def release(self, hand, obj=None):
        """``hand`` lets go of ``obj`` (default all it holds); labelled an Add to the world, or a Split."""
        objs = [obj] if obj else list(self.held[hand])
        for o in objs:
            del self.held[hand][o]
            others = self.holder(o)
            if others:
                self.labels.append(Event("split", manipulators=frozenset([others[0], hand]), t=self.t))
            else:
                self.labels.append(Event("add", frozenset([o]), WORLD, t=self.t))
        return self

    # -- several hands, drift, brushing ------------------------------------------------------
    @staticmethod
    def _target(target) -> tuple[np.ndarray, Any]:
        """``xyz`` or ``(xyz, rotvec)`` -> (xyz, rotvec or None)."""
        if len(target) == 2 and np.ndim(target[0]) == 1:
            return np.asarray(target[0], float), target[1]
        return np.asarray(target, float), None

    def _plan(self, hand, xyz, rotvec, n: int):
        """The pose of ``hand`` at step k = 1..n of a minimum-jerk move (the arithmetic of :meth:`move`,
        evaluated for all steps at once)."""
        start = self.current[hand].copy()
        goal = pose(xyz, Rotation.from_matrix(start[:3, :3]).as_rotvec() if rotvec is None else rotvec)
        slerp = Slerp([0, 1], Rotation.from_matrix(np.stack([start[:3, :3], goal[:3, :3]])))
        s = np.array([10 * (k / n) ** 3 - 15 * (k / n) ** 4 + 6 * (k / n) ** 5 for k in range(1, n + 1)])
        R = slerp(s).as_matrix()
        P = start[:3, 3] + s[:, None] * (goal[:3, 3] - start[:3, 3])

        def at(k):
            T = np.eye(4)
            T[:3, :3] = R[k - 1]
            T[:3, 3] = P[k - 1]
            return T

        return at

    def move_many(self, targets: dict, duration: float):
        """Move several hands at once: ``{hand: xyz or (xyz, rotvec)}``, each minimum-jerk over
        the same ``duration``, each carrying what it holds. (An object held by two moving
        hands follows the one named last.)"""
        n = max(1, int(round(duration * self.rate)))
        plans = {h: self._plan(h, *self._target(tgt), n) for h, tgt in targets.items()}
        for k in range(1, n + 1):
            for h, at in plans.items():
                self._set(h, at(k))
            self._drift_frame(set(plans))
            self._record()
        self._last_active = set(plans)
        return self

    def parallel(self, tracks: dict):
        """Run one list of actions per hand concurrently on the frame grid.

        Actions: ``("move", target, duration)`` with ``target`` as in :meth:`move_many` or a
        callable ``f(script) -> target`` evaluated when the move starts; ``("wait", d)``
        (stand still); ``("idle", d)`` (stand by; drifts with ``drift``); ``("grasp", obj)``;
        ``("release",)`` or ``("release", obj)``. Grasps and releases happen between frames,
        at the time the hand's previous action ended, hands in the order given; a hand whose
        list has ended is idle until every list has.
        """
        queues = {h: list(actions) for h, actions in tracks.items()}
        current: dict[str, list] = {}  # hand -> [kind, plan, k, n]
        last_kind: dict[str, str] = {}

        def start_next(h):
            while queues[h]:
                a = queues[h].pop(0)
                kind = a[0]
                if kind == "grasp":
                    self.grasp(h, a[1])
                elif kind == "release":
                    self.release(h, *a[1:])
                elif kind == "move":
                    target = a[1](self) if callable(a[1]) else a[1]
                    n = max(1, int(round(a[2] * self.rate)))
                    current[h] = ["move", self._plan(h, *self._target(target), n), 0, n]
                    last_kind[h] = kind
                    return
                elif kind in ("wait", "idle"):
                    n = int(round(a[1] * self.rate))
                    last_kind[h] = kind
                    if n > 0:
                        current[h] = [kind, None, 0, n]
                        return
                else:
                    raise ValueError(f"unknown action {a!r}: expected move, wait, idle, grasp or release")

        while True:
            for h in queues:
                if h not in current:
                    start_next(h)
            if not current:
                break
            for h, c in current.items():
                c[2] += 1
                if c[0] == "move":
                    self._set(h, c[1](c[2]))
            self._drift_frame({h for h, c in current.items() if c[0] != "idle"})
            self._record()
            for h in [h for h, c in current.items() if c[2] >= c[3]]:
                del current[h]
        self._last_active = {h for h, k in last_kind.items() if k != "idle"}
        return self

    def brush(
        self,
        hand,
        obj,
        duration: float,
        push: float = 0.005,
        clearance: float = 0.04,
        length: float = 0.24,
        height: float = 0.02,
        direction=None,
        approach: float | None = None,
    ):
        """``hand`` sweeps past ``obj`` without grasping it, nudging it by ``push`` metres.

        The sweep is a straight minimum-jerk pass of ``length`` metres over ``duration``
        seconds, horizontal, ``clearance`` metres to the side of the object's centre and
        ``height`` above it, along ``direction`` (default: from the hand towards the object),
        on the side where the hand already is. The hand first moves to the start of the pass
        (over ``approach`` seconds, default ``0.8 * duration``). While the hand goes by, the
        object slides ``push`` away from it and along the sweep, and turns a little, smoothly.
        No label is recorded: nothing is grasped.
        """
        if self.holder(obj):
            raise ValueError(f"brush: {obj!r} is held by {self.holder(obj)[0]!r}")
        p0 = self.current[obj][:3, 3].copy()
        h0 = self.current[hand][:3, 3]
        d = np.array([1.0, 0.0, 0.0]) if direction is None else np.array(direction, float)
        if direction is None and np.linalg.norm((p0 - h0)[:2]) > 1e-6:
            d = np.array([*(p0 - h0)[:2], 0.0])
        d[2] = 0.0
        d /= np.linalg.norm(d)
        side_n = np.array([-d[1], d[0], 0.0])
        side = 1.0 if np.dot(h0 - p0, side_n) >= 0 else -1.0
        lateral = side * clearance * side_n + [0, 0, height]
        a, b = p0 + lateral - 0.5 * length * d, p0 + lateral + 0.5 * length * d
        self.move(hand, a, 0.8 * duration if approach is None else approach)
        u = 0.6 * d - 0.8 * side * side_n
        u /= np.linalg.norm(u)
        yaw = -side * 0.5 * push / 0.04
        w = clearance + 0.03
        T_obj0 = self.current[obj].copy()
        hand_T = self.current[hand].copy()
        n = max(1, int(round(duration * self.rate)))
        for k in range(1, n + 1):
            s = k / n
            s = 10 * s**3 - 15 * s**4 + 6 * s**5
            along = (s - 0.5) * length
            g = np.clip((along + w) / (2 * w), 0.0, 1.0)
            g = g * g * (3 - 2 * g)
            T = hand_T.copy()
            T[:3, 3] = a + s * (b - a)
            self._set(hand, T)
            To = T_obj0.copy()
            To[:3, :3] = Rotation.from_rotvec([0, 0, g * yaw]).as_matrix() @ T_obj0[:3, :3]
            To[:3, 3] = p0 + g * push * u
            self.current[obj] = To
            self._drift_frame({hand})
            self._record()
        self._last_active = {hand}
        return self

    def _drift_params(self) -> dict:
        r = self.drift_rng
        return {
            "f": r.uniform(0.08, 0.3, (2, 3, 3)),
            "phase": r.uniform(0, 2 * np.pi, (2, 3, 3)),
            "w": r.dirichlet(np.ones(3), size=(2, 3)),
            "tau": r.uniform(0, 60),
            "idle": 0.0,
        }

    # velocity scale per axis: the speed peaks at about ``drift`` over ten seconds (at most
    # 1.25 * drift), less vertically; excursions of a few cm (median 4 cm in 10 s at 0.03)
    DRIFT_AXES = 1.25 * np.array([1.0, 1.0, 0.4]) / np.sqrt(2.16)
    DRIFT_TURN = 2.0  # rad/s of turn per m/s of drift
    DRIFT_RAMP = 0.8  # s from rest to full drift

    def _drift_frame(self, active):
        """One frame of wander for every empty hand not in ``active`` (no-op without ``drift``)."""
        if self.drift <= 0:
            return
        dt = 1.0 / self.rate
        for h, p in self._drifts.items():
            if h in active or self.held[h]:
                p["idle"] = 0.0
                continue
            p["idle"] += dt
            p["tau"] += dt
            e = min(1.0, p["idle"] / self.DRIFT_RAMP)
            e = e * e * (3 - 2 * e)
            v = (p["w"] * np.sin(2 * np.pi * p["f"] * p["tau"] + p["phase"])).sum(axis=-1)  # (2, 3) in [-1, 1]
            T = self.current[h].copy()
            T[:3, 3] += e * dt * self.drift * self.DRIFT_AXES * v[0]
            turn = e * dt * self.drift * self.DRIFT_TURN / np.sqrt(3) * v[1]
            T[:3, :3] = _rotvec_matrix(turn) @ T[:3, :3]
            self.current[h] = T

    def hide(self, name, t0: float, t1: float):
        """Mark ``name`` not visible from ``t0`` to before ``t1`` (s) in the recording."""
        self.hidden.append((name, t0, t1))
        return self

    # -- result -------------------------------------------------------------------------------
    def demonstration(
        self, labels: bool = True, glitches: float | None = None, dropouts: float | None = None
    ) -> Demonstration:
        """The recording so far, with tracking noise, hidden spans and, if their rates (per second,
        default the constructor's) are positive, recording defects: *glitches*, a position jump
        of 3-10 cm in a random direction of a random object (hands included) for one frame (a
        quarter of them two frames), and *dropouts*, a random object hidden for 2-6 frames.
        What was applied is listed in ``self.defects`` (object, first frame, frames, [size])."""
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
        self.defects = {"glitches": [], "dropouts": []}
        rate_g = self.glitches if glitches is None else glitches
        if rate_g > 0 and T > 0:
            r = self.glitch_rng
            for _ in range(r.poisson(rate_g * T / self.rate)):
                o, f = int(r.integers(O)), int(r.integers(T))
                n = 1 if r.random() < 0.75 else 2
                d = r.normal(size=3)
                size = r.uniform(0.03, 0.10)
                poses[f : f + n, o, :3, 3] += size * d / np.linalg.norm(d)
                self.defects["glitches"].append((self.names[o], f, min(n, T - f), float(size)))
        rate_d = self.dropouts if dropouts is None else dropouts
        if rate_d > 0 and T > 0:
            r = self.dropout_rng
            for _ in range(r.poisson(rate_d * T / self.rate)):
                o, f, n = int(r.integers(O)), int(r.integers(T)), int(r.integers(2, 7))
                visible[f : f + n, o] = False
                self.defects["dropouts"].append((self.names[o], f, min(n, T - f)))
        return Demonstration(
            tuple(self.names), np.array(self.manip), t, poses, visible, events=tuple(self.labels) if labels else ()
        )
