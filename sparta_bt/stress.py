"""Stress demonstrations: labelled kinematic recordings whose hard phenomena switch on one by one.

Each scenario is a function ``scenario(seed, n=8, **switches)`` that returns ``n``
labelled :class:`~sparta_bt.demo.Demonstration` objects (a :class:`StressDemos` list, whose
``info`` says what the set file records). They are made with :class:`sparta_bt.synthetic.Script`
and meant for evaluating a learner on data it was not tuned on: what varies between
demonstrations is what varies between human recordings (object layout by a few cm, hand
speeds and durations by up to 30 %, pauses, the recording rate 20, 30 or 60 Hz (each rate
in every 8 consecutive demonstrations: 3, 3 and 2 of them), tracking
noise of 1-3 mm and 0.5-1.5 deg), and every scenario adds its own difficulty, on by
default and off by a keyword argument:

- ``two_hands``: both hands carry at once (``parallel``: some demonstrations with identical
  motion vectors, the rest offset in time), idle hands drift (``drift``);
- ``glitchy``: tracking jumps (``glitches``), short dropouts (``dropouts``) and a hand that
  brushes a distractor without grasping it (``brush``);
- ``handover``: the right hand passes a box to the left (a merge and a split); ``drift``;
- ``interleaved``: fork and knife, one hand each, their grasps and releases in a different
  order from demonstration to demonstration (``interleave``);
- ``renamed``: every object's name changes per demonstration (``rename``; column order too)
  and identity lives only in a features sidecar (``features``);
- ``one_failed``: one demonstration of the set is a failed recording (``corrupt``);
- ``waypoint``: the held cup dwells tipped over a bowl on its way (``recur``; without, it
  pauses upright at a different place each time, which is no waypoint).

Every scenario uses the hands ``left_hand`` and ``right_hand`` and 1-3 static distractors;
the common switches ``noise`` (tracking noise) and ``drift`` (idle-hand wander, m/s peak)
apply to all. :func:`write_set` writes one scenario as CSV demonstrations with sidecars and
a set file ``NAME.yaml`` (name, description, demos, reference, extras);
``python -m sparta_bt.stress OUT_DIR`` writes them all (the shipped ``tasks/stress``).

Demonstration ``k`` of a scenario depends only on ``(seed, k)`` and the switches, so fewer
demonstrations are a prefix of more (except the choice of the corrupted one in
``one_failed``, which is drawn among ``n``).
"""

from __future__ import annotations

import argparse
import itertools
import json
import sys
from pathlib import Path
from typing import Callable, cast

import numpy as np
import yaml
from scipy.spatial.transform import Rotation

from .demo import Demonstration, write_csv
from .events import Event
from .files import atomic_write
from .synthetic import Script

__all__ = [
    "SCENARIOS",
    "StressDemos",
    "two_hands",
    "glitchy",
    "handover",
    "interleaved",
    "renamed",
    "one_failed",
    "waypoint",
    "write_set",
    "write_all",
    "regenerate",
    "BASE_SEED",
    "DECIMALS",
]

HANDS = ("left_hand", "right_hand")
TABLE_Z = 0.75
RATE_CYCLE = (20.0, 20.0, 20.0, 30.0, 30.0, 30.0, 60.0, 60.0)  # every 8 demonstrations, shuffled
DISTRACTORS = ("book", "phone", "sponge", "jar", "remote", "apple", "bottle", "keys")
HOME = {"left_hand": np.array([0.30, 0.38, 1.00]), "right_hand": np.array([0.30, -0.38, 1.00])}
HAND_YAW = {"left_hand": -0.5, "right_hand": 0.5}
BASE_SEED = 7000
DECIMALS = 5
DRIFT = 0.03  # m/s, the default idle-hand drift where a scenario switches it on


class StressDemos(list):
    """A scenario's demonstrations; ``info`` holds what its set file records besides them."""

    def __init__(self, demos=(), info: dict | None = None):
        super().__init__(demos)
        self.info = dict(info or {})


# --------------------------------------------------------------------------------------
# One take: the per-demonstration variation


class _Take:
    """Rate, noise, speeds and a random stream for one demonstration."""

    def __init__(self, seed: int, k: int, name: str):
        # a stream per (scenario, seed, k): demonstration k does not depend on n
        self.rng = np.random.default_rng([seed, k, _SALT[name]])
        r = self.rng
        cycle = np.random.default_rng([seed, 98, _SALT[name]]).permutation(RATE_CYCLE)
        self.rate = float(cycle[k % len(cycle)])
        self.noise_pos = float(r.uniform(0.001, 0.003))
        self.noise_rot = float(np.deg2rad(r.uniform(0.5, 1.5)))
        self.seed = int(r.integers(2**31))
        self.speed = {h: float(r.uniform(0.8, 1.2)) for h in HANDS}

    def script(self, noise=True, drift=0.0, glitches=0.0, dropouts=0.0) -> Script:
        return Script(
            rate=self.rate,
            noise_pos=self.noise_pos if noise else 0.0,
            noise_rot=self.noise_rot if noise else 0.0,
            seed=self.seed,
            drift=drift,
            glitches=glitches,
            dropouts=dropouts,
        )

    def d(self, hand: str, nominal: float) -> float:
        """A motion's duration: nominal, scaled by the hand's speed and a little per motion (<= +-30 %)."""
        return nominal * float(np.clip(self.speed[hand] * self.rng.uniform(0.9, 1.1), 0.7, 1.3))

    def pause(self, lo: float = 0.15, hi: float = 0.5) -> float:
        return float(self.rng.uniform(lo, hi))

    def jitter(self, r: float, z: float = 0.0) -> np.ndarray:
        return np.array([*self.rng.uniform(-r, r, 2), z])

    def frames(self, seconds: float) -> int:
        return int(round(seconds * self.rate))


_SALT = {"two_hands": 1, "glitchy": 2, "handover": 3, "interleaved": 4, "renamed": 5, "one_failed": 6, "waypoint": 7}


def _drift(value, default: float) -> float:
    if value is True:
        return default
    return float(value or 0.0)


def _rate(value, default: float) -> float:
    if value is True:
        return default
    return float(value or 0.0)


# --------------------------------------------------------------------------------------
# Scene and motion helpers


def _yaw(R) -> float:
    return float(np.arctan2(R[1, 0], R[0, 0]))


def _rz(a) -> np.ndarray:
    return Rotation.from_rotvec([0.0, 0.0, a]).as_matrix()


def _add_hands(s: Script, take: _Take) -> dict:
    """Both hands at a jittered home; returns hand -> (xyz, rotvec) of that home."""
    homes = {}
    for h in HANDS:
        xyz = HOME[h] + take.jitter(0.03, take.rng.uniform(-0.02, 0.02))
        rv = Rotation.from_euler(
            "xyz", [*take.rng.uniform(-0.1, 0.1, 2), HAND_YAW[h] + take.rng.uniform(-0.2, 0.2)]
        ).as_rotvec()
        s.add_hand(h, xyz, rv)
        homes[h] = (xyz, rv)
    return homes


def _add_distractors(
    s: Script,
    take: _Take,
    avoid,
    k: int | None = None,
    names=DISTRACTORS,
    region=((0.35, 0.95), (-0.5, 0.5)),
    gap: float = 0.12,
) -> list[str]:
    """1-3 (or ``k``) static distractors from ``names``, at least ``gap`` from ``avoid`` and each other."""
    r = take.rng
    k = int(r.integers(1, 4)) if k is None else k
    chosen = [str(x) for x in r.choice(names, size=k, replace=False)]
    taken = [np.asarray(a, float)[:2] for a in avoid]
    for name in chosen:
        for _ in range(500):
            xy = np.array([r.uniform(*region[0]), r.uniform(*region[1])])
            if all(np.linalg.norm(xy - a) >= gap for a in taken):
                break
        taken.append(xy)
        s.add(name, [*xy, TABLE_Z + r.uniform(0.01, 0.05)], [0, 0, r.uniform(-np.pi, np.pi)])
    return chosen


def _grasp_at(take: _Take, hand: str, obj: str, above: float = 0.05, spread: float = 0.3):
    """Target of a reach to grasp ``obj`` from above: a little off-centre, yaw set by the object's."""
    off = take.jitter(0.01, above + take.rng.uniform(-0.005, 0.005))
    dyaw = HAND_YAW[hand] + take.rng.uniform(-spread, spread)
    tilt = take.rng.uniform(-0.08, 0.08, 2)

    def target(s: Script):
        T = s.current[obj]
        R = Rotation.from_euler("xyz", [*tilt, _yaw(T[:3, :3]) + dyaw])
        return (T[:3, 3] + off, R.as_rotvec())

    return target


def _up(hand: str, dz: float):
    return lambda s: s.current[hand][:3, 3] + [0.0, 0.0, dz]


def _place(hand: str, obj: str, goal_xyz, up: float = 0.0, yaw: float | None = None):
    """Target of ``hand`` that puts held ``obj`` at ``goal_xyz`` (+ ``up``), turned to world ``yaw`` if given."""
    goal = np.asarray(goal_xyz, float)

    def target(s: Script):
        rel = s.held[hand][obj]
        R = s.current[hand][:3, :3]
        if yaw is not None:
            R = _rz(yaw - _yaw(s.current[obj][:3, :3])) @ R
        return (goal + [0.0, 0.0, up] - R @ rel[:3, 3], Rotation.from_matrix(R).as_rotvec())

    return target


def _pick_place(
    take: _Take,
    hand: str,
    obj: str,
    goal_xyz,
    yaw=None,
    home=None,
    lift: float = 0.10,
    approach: float = 1.0,
    carry: float = 1.2,
    hover: int = 0,
    grasp_above: float = 0.05,
    place=None,
) -> list:
    """The actions of one pick-and-place by ``hand`` (see :meth:`Script.parallel`): reach,
    pause, grasp, lift, carry to above the goal, lower, pause, release, and with ``home``
    a retreat up and home. ``place(up)`` may give the placement targets instead of
    ``goal_xyz`` and ``yaw``."""
    d = lambda x: take.d(hand, x)  # noqa: E731
    place = place or (lambda up: _place(hand, obj, goal_xyz, up, yaw))
    lift = lift * take.rng.uniform(0.8, 1.2)
    acts = [
        ("move", _grasp_at(take, hand, obj, grasp_above), d(approach)),
        ("wait", take.pause(0.15, 0.45)),
        ("grasp", obj),
        ("wait", take.pause(0.08, 0.2)),
        ("move", _up(hand, lift), d(0.5)),
        ("move", place(lift), d(carry)),
    ]
    if hover:
        acts.append(("wait", hover / take.rate))
    acts += [
        ("move", place(0.0), d(0.55)),
        ("wait", take.pause(0.1, 0.35)),
        ("release",),
        ("wait", take.pause(0.08, 0.25)),
    ]
    if home is not None:
        acts += [("move", _up(hand, 0.08), d(0.45)), ("move", home, d(1.0))]
    return acts


def _event_frames(acts, rate: float) -> list[int]:
    """Frame counts (from the start of the track) at which each grasp/release of ``acts`` happens."""
    f, out = 0, []
    for a in acts:
        if a[0] == "move":
            f += max(1, int(round(a[2] * rate)))
        elif a[0] in ("wait", "idle"):
            f += int(round(a[1] * rate))
        else:
            out.append(f)
    return out


def _track_frames(acts, rate: float) -> int:
    f = 0
    for a in acts:
        if a[0] == "move":
            f += max(1, int(round(a[2] * rate)))
        elif a[0] in ("wait", "idle"):
            f += int(round(a[1] * rate))
    return f


def _with_hover(acts, frames: int, rate: float) -> list:
    """``acts`` with a hover of ``frames`` before the lowering that precedes the (first) release."""
    if frames <= 0:
        return acts
    k = next(i for i, a in enumerate(acts) if a[0] == "release")
    lower = max(i for i in range(k) if acts[i][0] == "move")
    return acts[:lower] + [("wait", frames / rate)] + acts[lower:]


def _label_keys(demo) -> list[tuple]:
    return [(e.type, tuple(sorted(e.objects)), e.to, tuple(sorted(e.manipulators))) for e in demo.events]


def _finish(s: Script, take: _Take, tail: tuple = (0.3, 0.8)) -> Demonstration:
    s.wait(take.pause(*tail))
    return s.demonstration()


# --------------------------------------------------------------------------------------
# a. two hands at once


def two_hands(seed: int, n: int = 8, parallel: bool = True, drift=True, noise: bool = True) -> StressDemos:
    """Left hand: cup onto the coaster; right hand: bowl onto the mat, both carries at once.

    With ``parallel``, half the demonstrations (in a seeded order) lift and carry both
    with identical motion vectors over the same frames (grasps up to 0.2 s apart, releases
    0.1-0.35 s apart); the others start the two carries 0.3-2 s apart, both objects held at
    once for a while. Idle empty hands drift (``drift``, m/s, or True for 3 cm/s).
    """
    drift = _drift(drift, DRIFT)
    cycle = np.random.default_rng([seed, 99, 1]).permutation([True, False] * 4)
    modes = [bool(cycle[k % 8]) and parallel for k in range(n)]
    demos, takes = [], []
    for k in range(n):
        take = _Take(seed, k, "two_hands")
        s = take.script(noise, drift)
        r = take.rng
        cup0 = np.array([0.52, 0.22, TABLE_Z + 0.05]) + take.jitter(0.03)
        bowl0 = np.array([0.52, -0.22, TABLE_Z + 0.03]) + take.jitter(0.03)
        if modes[k]:
            D = np.array([r.uniform(0.18, 0.28), r.uniform(-0.06, 0.06), 0.005])
            cup1, bowl1 = cup0 + D, bowl0 + D
        else:
            cup1 = np.array([0.78, 0.16, TABLE_Z + 0.055]) + take.jitter(0.04)
            bowl1 = np.array([0.78, -0.2, TABLE_Z + 0.035]) + take.jitter(0.04)
        # where the person put each object relative to its support: within 1.5 cm of the centre
        coaster = cup1 - [0, 0, 0.05 + 0.0025] + take.jitter(0.015)
        mat = bowl1 - [0, 0, 0.03 + 0.0025] + take.jitter(0.015)
        s.add("cup", cup0, [0, 0, r.uniform(-np.pi, np.pi)]).add("bowl", bowl0, [0, 0, r.uniform(-np.pi, np.pi)])
        s.add("coaster", coaster, [0, 0, r.uniform(-np.pi, np.pi)]).add("mat", mat, [0, 0, r.uniform(-0.2, 0.2)])
        distractors = _add_distractors(s, take, [cup0, bowl0, cup1, bowl1, HOME["left_hand"], HOME["right_hand"]])
        homes = _add_hands(s, take)
        s.wait(take.pause(0.3, 0.8))
        objs = {"left_hand": "cup", "right_hand": "bowl"}
        goals = {"left_hand": cup1, "right_hand": bowl1}
        if modes[k]:
            first = HANDS[int(r.integers(2))]
            second = HANDS[1 - HANDS.index(first)]
            reach = {h: take.frames(take.d(h, 1.1)) for h in HANDS}
            arrive = max(reach.values()) + take.frames(take.pause(0.2, 0.4))
            dgrasp = max(1, take.frames(take.pause(0.0, 0.2)))  # never on one frame: no order to label
            tracks = {}
            for h in HANDS:
                hold = arrive - reach[h] + (dgrasp if h == second else 0)
                tracks[h] = [
                    ("move", _grasp_at(take, h, objs[h]), reach[h] / take.rate),
                    ("wait", hold / take.rate),
                    ("grasp", objs[h]),
                ]
            s.parallel({h: tracks[h] for h in (first, second)})
            s.wait(take.pause(0.1, 0.25))
            lift = np.array([0, 0, 0.1 * r.uniform(0.8, 1.2)])
            pos = {h: s.current[h][:3, 3] for h in HANDS}
            s.move_many({h: pos[h] + lift for h in HANDS}, take.d(first, 0.5))
            carry = np.array([*(cup1 - cup0)[:2], 0.0])
            s.move_many({h: pos[h] + lift + carry for h in HANDS}, take.d(first, 1.3))
            s.move_many({h: pos[h] + (cup1 - cup0) for h in HANDS}, take.d(first, 0.55))
            s.wait(take.pause(0.1, 0.3))
            drel = take.frames(take.pause(0.1, 0.35))
            tracks = {}
            for h in (first, second):
                tracks[h] = ([("wait", drel / take.rate)] if h == second else []) + [
                    ("release",),
                    ("wait", take.pause(0.1, 0.3)),
                    ("move", _up(h, 0.08), take.d(h, 0.45)),
                    ("move", homes[h], take.d(h, 1.0)),
                ]
            s.parallel(tracks)
        else:
            first = HANDS[int(r.integers(2))]
            second = HANDS[1 - HANDS.index(first)]
            acts = {h: _pick_place(take, h, objs[h], goals[h], home=homes[h]) for h in HANDS}
            g1, r1 = _event_frames(acts[first], take.rate)
            g2, r2 = _event_frames(acts[second], take.rate)
            lo, hi = take.frames(0.3), r1 - g2 - take.frames(0.3)  # second grasp before first release
            if hi < lo:
                acts[first] = _with_hover(acts[first], lo - hi, take.rate)
                r1 += lo - hi
                hi = lo
            offset = int(r.integers(lo, max(lo, min(hi, take.frames(2.0))) + 1))
            if abs(g2 + offset - g1) < take.frames(0.1):  # grasps apart, too
                offset += take.frames(0.2)
            if abs((r2 + offset) - r1) < take.frames(0.15):  # releases apart, never one frame
                acts[second] = _with_hover(acts[second], take.frames(0.3), take.rate)
            acts[second] = [("idle", offset / take.rate)] + acts[second]
            s.parallel({first: acts[first], second: acts[second]})
        demo = _finish(s, take)
        keys = [(e.type, next(iter(e.objects)), e.to) for e in demo.events]
        assert all(x[0] == "add" for x in keys) and len(keys) == 4, keys
        assert max(keys.index(("add", o, h)) for h, o in objs.items()) < min(
            keys.index(("add", o, "world")) for o in objs.values()
        ), keys
        demos.append(demo)
        takes.append({"rate": take.rate, "mode": "parallel" if modes[k] else "offset", "distractors": distractors})
    return StressDemos(demos, {"takes": takes})


# --------------------------------------------------------------------------------------
# b. glitches, dropouts, a brush


def glitchy(
    seed: int, n: int = 8, glitches=True, dropouts=True, brush: bool = True, drift=False, noise: bool = True
) -> StressDemos:
    """The right hand puts a block on the plate; before, a hand brushes past a distractor.

    ``glitches`` and ``dropouts``: rates per second (True: 1/s) of tracking jumps of 3-10 cm
    (one or two frames, any object, hands included) and of 2-6-frame dropouts. ``brush``: the
    left or the right hand (seeded) sweeps past a distractor 4-5 cm from its centre and
    nudges it 3-8 mm, with no grasp and no label.
    """
    glitches, dropouts, drift = _rate(glitches, 1.0), _rate(dropouts, 1.0), _drift(drift, DRIFT)
    demos, takes = [], []
    for k in range(n):
        take = _Take(seed, k, "glitchy")
        r = take.rng
        s = take.script(noise, drift, glitches, dropouts)
        block0 = np.array([0.5, -0.12, TABLE_Z + 0.025]) + take.jitter(0.03)
        plate = np.array([0.75, 0.05, TABLE_Z + 0.01]) + take.jitter(0.03)
        goal = plate + [0, 0, 0.025 + 0.01] + take.jitter(0.015)
        s.add("block", block0, [0, 0, r.uniform(-0.6, 0.6)]).add("plate", plate)
        brusher = HANDS[int(r.integers(2))]
        side = 1.0 if brusher == "left_hand" else -1.0
        # the brushed distractor stands on the brushing hand's side, in reach
        brushed_name = str(r.choice(DISTRACTORS))
        brushed = np.array([0.55, side * 0.3, TABLE_Z + 0.03]) + take.jitter(0.03)
        s.add(brushed_name, brushed, [0, 0, r.uniform(-np.pi, np.pi)])
        pool = tuple(x for x in DISTRACTORS if x != brushed_name)
        others = _add_distractors(
            s,
            take,
            [block0, plate, brushed, HOME["left_hand"], HOME["right_hand"]],
            k=int(r.integers(0, 3)),
            names=pool,
        )
        homes = _add_hands(s, take)
        s.wait(take.pause(0.3, 0.8))
        if brush:
            direction = np.array([1.0, -side * r.uniform(0.0, 0.5), 0.0])
            s.brush(
                brusher,
                brushed_name,
                take.d(brusher, 0.9),
                push=r.uniform(0.003, 0.008),
                clearance=r.uniform(0.04, 0.05),
                length=0.22,
                height=r.uniform(0.0, 0.03),
                direction=direction,
                approach=take.d(brusher, 1.0),
            )
            s.wait(take.pause(0.1, 0.3))
        acts = {"right_hand": _pick_place(take, "right_hand", "block", goal, home=homes["right_hand"])}
        if brush and brusher == "left_hand":
            acts["left_hand"] = [("move", homes["left_hand"], take.d("left_hand", 1.0))]
        s.parallel(acts)
        demo = _finish(s, take)
        demos.append(demo)
        takes.append(
            {
                "rate": take.rate,
                "brush": brusher if brush else None,
                "brushed": brushed_name if brush else None,
                "glitches": len(s.defects["glitches"]),
                "dropouts": len(s.defects["dropouts"]),
                "distractors": [brushed_name] + others,
            }
        )
    return StressDemos(demos, {"takes": takes})


# --------------------------------------------------------------------------------------
# c. handover


def handover(seed: int, n: int = 8, drift=True, noise: bool = True) -> StressDemos:
    """The right hand picks the box and holds it out; the left takes it (merge), the right
    lets go (split) and leaves, the left puts the box on the tray. Idle hands drift."""
    drift = _drift(drift, DRIFT)
    demos, takes = [], []
    for k in range(n):
        take = _Take(seed, k, "handover")
        r = take.rng
        s = take.script(noise, drift)
        box0 = np.array([0.55, -0.28, TABLE_Z + 0.04]) + take.jitter(0.03)
        tray = np.array([0.62, 0.3, TABLE_Z + 0.01]) + take.jitter(0.03)
        box_h = np.array([0.52, 0.0, 0.95]) + take.jitter(0.04, r.uniform(-0.04, 0.04))  # where the box is handed over
        goal = tray + [0, 0, 0.04 + 0.01] + take.jitter(0.02)
        yaw0 = r.uniform(-0.3, 0.3)
        s.add("box", box0, [0, 0, yaw0]).add("tray", tray, [0, 0, r.uniform(-0.2, 0.2)])
        distractors = _add_distractors(s, take, [box0, tray, box_h, HOME["left_hand"], HOME["right_hand"]])
        homes = _add_hands(s, take)
        s.wait(take.pause(0.3, 0.8))
        right = [
            ("move", _grasp_at(take, "right_hand", "box", 0.06), take.d("right_hand", 1.0)),
            ("wait", take.pause(0.15, 0.45)),
            ("grasp", "box"),
            ("wait", take.pause(0.08, 0.2)),
            ("move", _up("right_hand", 0.08 * r.uniform(0.8, 1.2)), take.d("right_hand", 0.45)),
            ("move", _place("right_hand", "box", box_h, 0.0, yaw0 + r.uniform(-0.3, 0.3)), take.d("right_hand", 1.2)),
        ]
        fr = _track_frames(right, take.rate)  # holding it out
        # the left hand reaches for the side of the box, arriving 0.1-0.5 s after it stops
        reach = take.frames(take.d("left_hand", 1.2))
        idle = max(0, fr - reach + take.frames(take.pause(0.1, 0.5)))
        side = Rotation.from_euler("xyz", [r.uniform(-1.3, -1.1), 0, HAND_YAW["left_hand"] + r.uniform(-0.2, 0.2)])
        left_at = box_h + [0.0, 0.075, 0.0] + take.jitter(0.01, r.uniform(-0.01, 0.01))
        s.parallel(
            {
                "right_hand": right,
                "left_hand": [
                    ("idle", idle / take.rate),
                    ("move", (left_at + [0, 0.06, 0.03], side.as_rotvec()), reach / take.rate * 0.75),
                    ("move", (left_at, side.as_rotvec()), reach / take.rate * 0.25),
                ],
            }
        )
        s.wait(take.pause(0.1, 0.3)).grasp("left_hand", "box")  # merge
        s.wait(take.pause(0.25, 0.6)).release("right_hand")  # split
        s.parallel(
            {
                "right_hand": [
                    ("wait", take.pause(0.08, 0.2)),
                    ("move", _up("right_hand", 0.06), take.d("right_hand", 0.4)),
                    ("move", homes["right_hand"], take.d("right_hand", 1.0)),
                ],
                "left_hand": [
                    ("wait", take.pause(0.2, 0.4)),
                    (
                        "move",
                        _place("left_hand", "box", goal, 0.08, yaw0 + r.uniform(-0.2, 0.2)),
                        take.d("left_hand", 1.2),
                    ),
                    ("move", _place("left_hand", "box", goal, 0.0), take.d("left_hand", 0.55)),
                    ("wait", take.pause(0.1, 0.3)),
                    ("release",),
                    ("wait", take.pause(0.08, 0.2)),
                    ("move", _up("left_hand", 0.08), take.d("left_hand", 0.45)),
                    ("move", homes["left_hand"], take.d("left_hand", 1.0)),
                ],
            }
        )
        demo = _finish(s, take)
        assert [e.type for e in demo.events] == ["add", "merge", "split", "add"], demo.events
        demos.append(demo)
        takes.append({"rate": take.rate, "distractors": distractors})
    return StressDemos(demos, {"takes": takes})


# --------------------------------------------------------------------------------------
# d. interleaved grasps and releases

ORDERS = tuple(
    o
    for o in itertools.permutations(("Gf", "Rf", "Gk", "Rk"))
    if o.index("Gf") < o.index("Rf") and o.index("Gk") < o.index("Rk")
)


def interleaved(seed: int, n: int = 8, interleave: bool = True, drift=False, noise: bool = True) -> StressDemos:
    """Left hand: fork beside the plate (left of it); right hand: knife beside it (right).

    With ``interleave``, the four events come in each of the six orders allowed by "grasp
    before release" (seeded, every order before any repeats): the carries overlap in some,
    follow one another in others, either hand first. Without it, every demonstration is
    fork, then knife. Consecutive events are 0.35-1.5 s apart.
    """
    drift = _drift(drift, DRIFT)
    perm = np.random.default_rng([seed, 99, 4]).permutation(len(ORDERS))
    orders = [ORDERS[perm[k % len(ORDERS)]] if interleave else ORDERS[0] for k in range(n)]
    assert ORDERS[0] == ("Gf", "Rf", "Gk", "Rk")
    demos, takes = [], []
    for k in range(n):
        take = _Take(seed, k, "interleaved")
        r = take.rng
        s = take.script(noise, drift)
        plate = np.array([0.72, 0.0, TABLE_Z + 0.01]) + take.jitter(0.03)
        fork0 = np.array([0.48, 0.3, TABLE_Z + 0.006]) + take.jitter(0.03)
        knife0 = np.array([0.48, -0.3, TABLE_Z + 0.005]) + take.jitter(0.03)
        fork1 = plate + [0.0, 0.14, -0.004] + take.jitter(0.015)
        knife1 = plate + [0.0, -0.14, -0.005] + take.jitter(0.015)
        s.add("plate", plate).add("fork", fork0, [0, 0, r.uniform(-0.5, 0.5)]).add(
            "knife", knife0, [0, 0, r.uniform(-0.5, 0.5)]
        )
        distractors = _add_distractors(
            s,
            take,
            [plate, fork0, knife0, fork1, knife1, HOME["left_hand"], HOME["right_hand"]],
            region=((0.35, 1.0), (-0.55, 0.55)),
        )
        homes = _add_hands(s, take)
        s.wait(take.pause(0.3, 0.8))
        hand = {"f": "left_hand", "k": "right_hand"}
        acts = {
            "f": _pick_place(
                take, "left_hand", "fork", fork1, yaw=r.uniform(-0.08, 0.08), home=homes["left_hand"], grasp_above=0.03
            ),
            "k": _pick_place(
                take,
                "right_hand",
                "knife",
                knife1,
                yaw=r.uniform(-0.08, 0.08),
                home=homes["right_hand"],
                grasp_above=0.03,
            ),
        }
        nat = {x: _event_frames(a, take.rate) for x, a in acts.items()}  # (grasp, release) frames in the track
        order = orders[k]
        times, t = {}, 0
        for i, ev in enumerate(order):
            if i:
                t += take.frames(r.uniform(0.35, 1.5))
            times[ev] = t
        for x in sorted("fk", key=lambda x: order.index("R" + x)):  # each carry at least its natural length
            short = (nat[x][1] - nat[x][0]) - (times["R" + x] - times["G" + x])
            if short > 0:
                short += take.frames(r.uniform(0.0, 0.4))
                for ev in order[order.index("R" + x) :]:
                    times[ev] += short
        start = {x: times["G" + x] - nat[x][0] for x in "fk"}
        shift = -min(start.values())
        tracks = {}
        for x in "fk":
            hover = (times["R" + x] - times["G" + x]) - (nat[x][1] - nat[x][0])
            tracks[hand[x]] = [("idle", (start[x] + shift) / take.rate)] + _with_hover(acts[x], hover, take.rate)
        s.parallel(tracks)
        demo = _finish(s, take)
        names: dict[tuple[str, str | None], str] = {
            ("fork", "left_hand"): "Gf",
            ("fork", "world"): "Rf",
            ("knife", "right_hand"): "Gk",
            ("knife", "world"): "Rk",
        }
        got = tuple(names[(next(iter(e.objects)), e.to)] for e in demo.events)
        assert got == order, (got, order)
        demos.append(demo)
        takes.append({"rate": take.rate, "order": " ".join(order), "distractors": distractors})
    return StressDemos(demos, {"takes": takes})


# --------------------------------------------------------------------------------------
# e. renamed objects, identity in the features

IDENTITIES = ("cup_blue", "cup_red", "cup_green", "saucer", "spoon", "book", "left_hand", "right_hand")
FEATURE_DIM = 16
FEATURE_SEED = 7401
FEATURE_NOISE = 0.08
# features are rounded to this many decimals: the QR that makes them rounds differently on different CPUs' LAPACK
# kernels in the last digits, and the shipped sets must regenerate byte for byte anywhere
FEATURE_DECIMALS = 8


def identity_features() -> dict[str, np.ndarray]:
    """A fixed unit vector per identity (16-D, seed 7401): a component shared by all (cosine
    0.09 between different identities), one more shared by the three cups (cosine 0.34)."""
    rng = np.random.default_rng(FEATURE_SEED)
    Q, _ = np.linalg.qr(rng.normal(size=(FEATURE_DIM, len(IDENTITIES) + 2)))
    g, c = Q[:, 0], Q[:, 1]
    out = {}
    for i, name in enumerate(IDENTITIES):
        u = Q[:, i + 2]
        if name.startswith("cup_"):
            v = 0.3 * g + 0.5 * c + np.sqrt(1 - 0.09 - 0.25) * u
        else:
            v = 0.3 * g + np.sqrt(1 - 0.09) * u
        out[name] = np.round(v / np.linalg.norm(v), FEATURE_DECIMALS)
    return out


def renamed(
    seed: int, n: int = 8, rename: bool = True, features: bool = True, drift=False, noise: bool = True
) -> StressDemos:
    """The right hand puts the blue cup on the saucer, then the spoon into the cup; a red and a
    green cup (and sometimes a book) stand by.

    With ``rename``, every demonstration names the cups ``cup_1``..``cup_3`` in a shuffled
    order and every other object ``obj_`` + 6 random hex digits (hands keep their names),
    and lists the objects in a shuffled order. With ``features``, every object carries its
    identity's vector (:func:`identity_features`) plus noise of norm 0.08 (renormalised).
    ``info["names"][k]`` maps identity -> name in demonstration k.
    """
    drift = _drift(drift, DRIFT)
    ident = identity_features()
    demos, takes, maps = [], [], []
    for k in range(n):
        take = _Take(seed, k, "renamed")
        r = take.rng
        s = take.script(noise, drift)
        cup0 = np.array([0.5, -0.15, TABLE_Z + 0.045]) + take.jitter(0.03)
        saucer = np.array([0.75, -0.05, TABLE_Z + 0.006]) + take.jitter(0.03)
        spoon0 = np.array([0.45, -0.38, TABLE_Z + 0.008]) + take.jitter(0.03)
        cup1 = saucer + [0, 0, 0.045 + 0.006] + take.jitter(0.01)
        s.add("cup_blue", cup0, [0, 0, r.uniform(-np.pi, np.pi)]).add("saucer", saucer).add(
            "spoon", spoon0, [0, 0, r.uniform(-0.5, 0.5)]
        )
        # the other cups stand where a careless matcher might take them for the blue one
        avoid = [cup0, saucer, spoon0, cup1, HOME["left_hand"], HOME["right_hand"]]
        others = _add_distractors(
            s, take, avoid, k=2, names=("cup_red", "cup_green"), region=((0.4, 0.9), (-0.3, 0.45))
        )
        book = _add_distractors(
            s, take, avoid + [s.current[o][:3, 3] for o in others], k=int(r.integers(0, 2)), names=("book",)
        )
        homes = _add_hands(s, take)
        s.wait(take.pause(0.3, 0.8))
        first = _pick_place(take, "right_hand", "cup_blue", cup1)
        s.parallel({"right_hand": first + [("move", _up("right_hand", 0.08), take.d("right_hand", 0.45))]})
        # the spoon goes into the cup, leaning on its rim
        spoon_in = s.current["cup_blue"][:3, 3] + [0.01, 0.0, 0.04] + take.jitter(0.005)
        tilt = Rotation.from_euler("xyz", [0.0, -r.uniform(0.25, 0.45), r.uniform(-0.3, 0.3)]).as_matrix()

        def spoon_place(up, tilt=tilt, spoon_in=spoon_in):
            def target(script):
                rel = script.held["right_hand"]["spoon"]
                R = tilt @ np.linalg.inv(rel[:3, :3])
                return (spoon_in + [0, 0, up] - R @ rel[:3, 3], Rotation.from_matrix(R).as_rotvec())

            return target

        s.parallel(
            {
                "right_hand": _pick_place(
                    take, "right_hand", "spoon", None, grasp_above=0.03, home=homes["right_hand"], place=spoon_place
                )
            }
        )
        demo = _finish(s, take)
        assert len(demo.events) == 4
        names = {o: o for o in demo.names}
        order = np.arange(demo.n_objects)
        if rename:
            cups = [f"cup_{i}" for i in r.permutation(3) + 1]
            it = iter(cups)
            for o in demo.names:
                if o.startswith("cup_"):
                    names[o] = next(it)
                elif o not in HANDS:
                    names[o] = "obj_" + "".join(r.choice(list("0123456789abcdef"), size=6))
            order = r.permutation(demo.n_objects)
        feats: np.ndarray | None = None
        if features:
            rows = []
            for o in demo.names:
                v = ident[o] + FEATURE_NOISE * _unit(r.normal(size=FEATURE_DIM))
                rows.append(v / np.linalg.norm(v))
            feats = np.round(np.array(rows)[order], FEATURE_DECIMALS)
        demo = _relabel(demo, names, order, feats)
        demos.append(demo)
        maps.append({o: names[o] for o in IDENTITIES if o in names})
        takes.append({"rate": take.rate, "distractors": others + book})
    return StressDemos(
        demos, {"takes": takes, "names": maps, "features": {k: v for k, v in ident.items()} if features else None}
    )


def _unit(v):
    return v / np.linalg.norm(v)


def _relabel(demo: Demonstration, names: dict, order, features) -> Demonstration:
    events = []
    for e in demo.events:
        events.append(
            Event(
                e.type,
                frozenset(names[o] for o in e.objects),
                names.get(e.to, e.to),
                frozenset(names[m] for m in e.manipulators),
                e.t,
            )
        )
    return Demonstration(
        tuple(names[demo.names[i]] for i in order),
        demo.manipulator[order],
        demo.t,
        demo.poses[:, order],
        demo.visible[:, order],
        features,
        tuple(events),
    )


# --------------------------------------------------------------------------------------
# f. one failed recording


def one_failed(
    seed: int,
    n: int = 8,
    corrupt: bool = True,
    corrupted: int | None = None,
    corruption: str | None = None,
    drift=False,
    noise: bool = True,
) -> StressDemos:
    """The right hand puts the block on the plate, then the lid on the block; one demonstration
    of the set is a failed recording, its labels still what the person did.

    ``corrupted``: its index (default: drawn from the seed); ``corruption``: ``"hidden"``
    (block and lid lost by the tracker from before the first grasp to the end) or
    ``"frozen"`` (block and lid reported at their first-frame pose throughout), default drawn
    from the seed. ``corrupt=False``: none is.
    """
    drift = _drift(drift, DRIFT)
    set_rng = np.random.default_rng([seed, 99, 6, n])
    pick, mode = int(set_rng.integers(n)), str(set_rng.choice(["hidden", "frozen"]))
    corrupted = pick if corrupted is None else int(corrupted)
    corruption = mode if corruption is None else corruption
    if corruption not in ("hidden", "frozen"):
        raise ValueError(f"corruption: expected 'hidden' or 'frozen', got {corruption!r}")
    demos, takes = [], []
    for k in range(n):
        take = _Take(seed, k, "one_failed")
        r = take.rng
        s = take.script(noise, drift)
        block0 = np.array([0.5, -0.2, TABLE_Z + 0.025]) + take.jitter(0.03)
        lid0 = np.array([0.48, 0.12, TABLE_Z + 0.008]) + take.jitter(0.03)
        plate = np.array([0.76, -0.02, TABLE_Z + 0.01]) + take.jitter(0.03)
        block1 = plate + [0, 0, 0.01 + 0.025] + take.jitter(0.012)
        s.add("block", block0, [0, 0, r.uniform(-0.6, 0.6)]).add("lid", lid0, [0, 0, r.uniform(-0.6, 0.6)]).add(
            "plate", plate
        )
        distractors = _add_distractors(s, take, [block0, lid0, plate, HOME["left_hand"], HOME["right_hand"]])
        homes = _add_hands(s, take)
        s.wait(take.pause(0.3, 0.8))
        yaw = _yaw(s.current["block"][:3, :3]) + r.uniform(-0.1, 0.1)
        s.parallel(
            {
                "right_hand": _pick_place(take, "right_hand", "block", block1)
                + [("move", _up("right_hand", 0.08), take.d("right_hand", 0.45))]
            }
        )
        lid1 = s.current["block"][:3, 3] + [0, 0, 0.025 + 0.008] + take.jitter(0.006)
        s.parallel(
            {
                "right_hand": _pick_place(
                    take, "right_hand", "lid", lid1, yaw=yaw, home=homes["right_hand"], grasp_above=0.03
                )
            }
        )
        demo = _finish(s, take)
        info = {"rate": take.rate, "distractors": distractors}
        if corrupt and k == corrupted:
            demo = _corrupt(demo, corruption, ("block", "lid"), r)
            info["corruption"] = corruption
        demos.append(demo)
        takes.append(info)
    return StressDemos(
        demos,
        {"takes": takes, "corrupted": [corrupted] if corrupt else [], "corruption": corruption if corrupt else None},
    )


def _corrupt(demo: Demonstration, how: str, objects, rng) -> Demonstration:
    idx = [demo.index(o) for o in objects]
    poses, visible = demo.poses.copy(), demo.visible.copy()
    if how == "hidden":
        first = min(cast(float, e.t) for e in demo.events)  # a Script's labels all have their time
        f0 = int(np.searchsorted(demo.t, first - rng.uniform(0.3, 1.0)))
        visible[max(f0, 1) :, idx] = False
    else:
        poses[:, idx] = poses[0, idx]
        visible[:, idx] = visible[0, idx]
    return Demonstration(demo.names, demo.manipulator, demo.t, poses, visible, demo.features, demo.events)


# --------------------------------------------------------------------------------------
# g. a waypoint while holding


def _hold_at(hand: str, obj: str, xyz, R_obj):
    """Target of ``hand`` that holds ``obj`` at ``xyz`` turned by the rotation matrix ``R_obj``."""
    xyz = np.asarray(xyz, float)

    def target(s: Script):
        rel = s.held[hand][obj]
        R = R_obj @ rel[:3, :3].T
        return (xyz - R @ rel[:3, 3], Rotation.from_matrix(R).as_rotvec())

    return target


def waypoint(seed: int, n: int = 8, recur: bool = True, drift=False, noise: bool = True) -> StressDemos:
    """The right hand picks the cup, holds it still for 0.5-1.2 s on the way, and puts it on the coaster.

    With ``recur`` the cup is held tipped over the bowl (as if pouring: 90-115 degrees, within
    2 cm of one place relative to the bowl), a waypoint of the task. Without, it is held upright
    wherever the hand happens to be (20-35 cm above the table, anywhere over a 50 x 60 cm
    area): pauses that recur in time but not in place, which are no waypoint.
    """
    drift = _drift(drift, DRIFT)
    demos, takes = [], []
    for k in range(n):
        take = _Take(seed, k, "waypoint")
        r = take.rng
        s = take.script(noise, drift)
        cup0 = np.array([0.5, -0.3, TABLE_Z + 0.045]) + take.jitter(0.03)
        bowl = np.array([0.68, 0.0, TABLE_Z + 0.03]) + take.jitter(0.04)
        coaster = np.array([0.45, -0.05, TABLE_Z + 0.003]) + take.jitter(0.03)
        s.add("cup", cup0).add("bowl", bowl).add("coaster", coaster)
        distractors = _add_distractors(s, take, [cup0, bowl, coaster, HOME["left_hand"], HOME["right_hand"]])
        homes = _add_hands(s, take)
        s.wait(take.pause(0.3, 0.8))
        if recur:
            at = bowl + [0.0, -0.07, 0.2] + take.jitter(0.01, r.uniform(-0.01, 0.01))
            R = Rotation.from_euler("x", -np.radians(r.uniform(90.0, 115.0))).as_matrix()
        else:
            at = np.array([r.uniform(0.35, 0.85), r.uniform(-0.4, 0.2), TABLE_Z + r.uniform(0.2, 0.35)])
            R = np.eye(3)
        track = [
            ("move", _grasp_at(take, "right_hand", "cup", 0.06), take.d("right_hand", 1.0)),
            ("wait", take.pause(0.15, 0.4)),
            ("grasp", "cup"),
            ("wait", take.pause(0.08, 0.2)),
            ("move", _up("right_hand", 0.1 * r.uniform(0.8, 1.2)), take.d("right_hand", 0.5)),
            ("move", _hold_at("right_hand", "cup", at, np.eye(3)), take.d("right_hand", 1.0)),
            ("move", _hold_at("right_hand", "cup", at, R), take.d("right_hand", 0.8)),
            ("wait", r.uniform(0.5, 1.2)),
            ("move", _hold_at("right_hand", "cup", at, np.eye(3)), take.d("right_hand", 0.8)),
            ("move", _place("right_hand", "cup", coaster + [0, 0, 0.048], 0.08), take.d("right_hand", 1.0)),
            ("move", _place("right_hand", "cup", coaster + [0, 0, 0.048], 0.0), take.d("right_hand", 0.5)),
            ("wait", take.pause(0.1, 0.3)),
            ("release",),
            ("wait", take.pause(0.08, 0.2)),
            ("move", _up("right_hand", 0.08), take.d("right_hand", 0.45)),
            ("move", homes["right_hand"], take.d("right_hand", 1.0)),
        ]
        s.parallel({"right_hand": track})
        demo = _finish(s, take)
        assert [e.type for e in demo.events] == ["add", "add"], demo.events
        demos.append(demo)
        takes.append({"rate": take.rate, "distractors": distractors})
    return StressDemos(demos, {"takes": takes})


# --------------------------------------------------------------------------------------
# Set files

SCENARIOS: dict[str, Callable[..., StressDemos]] = {
    "two_hands": two_hands,
    "glitchy": glitchy,
    "handover": handover,
    "interleaved": interleaved,
    "renamed": renamed,
    "one_failed": one_failed,
    "waypoint": waypoint,
}

DESCRIPTIONS = {
    "two_hands": "Left hand puts the cup on the coaster while the right puts the bowl on the mat, at the same time.",
    "glitchy": "The right hand puts the block on the plate, in tracking with jumps and dropouts, after a hand brushes a distractor.",
    "handover": "The right hand picks the box and hands it to the left, which puts it on the tray.",
    "interleaved": "The left hand lays the fork left of the plate, the right the knife right of it, in varying interleavings.",
    "renamed": "The blue cup onto the saucer, then the spoon into it; names change per demonstration, identity is in the features.",
    "one_failed": "The block onto the plate, then the lid onto the block; one recording of the set failed.",
    "waypoint": "The right hand holds the cup tipped over the bowl for a while, then puts it on the coaster.",
}

_STEP = "{{objects: [{o}], to: {to}, reference: [{ref}]}}"


def _s(o, to, ref):
    return _STEP.format(o=o, to=to, ref=ref)


REFERENCES = {
    "two_hands": f"""\
# Each hand's carry is a chain (its grasp, then its release); the two chains may come in
# any order or interleave. Here both objects are always held at once (the second grasp
# comes before the first release). A release at the very same frame would make one Add of
# both objects; the releases here are always at least 0.1 s apart.
reference:
  - unordered:
      - [{_s("cup", "left_hand", "left_hand")}, {_s("cup", "world", "coaster")}]
      - [{_s("bowl", "right_hand", "right_hand")}, {_s("bowl", "world", "mat")}]
""",
    "glitchy": f"""\
# The brush is not a grasp: no step for the brushed distractor.
reference:
  - {_s("block", "right_hand", "right_hand")}
  - {_s("block", "world", "plate")}
""",
    "handover": f"""\
# The events are add(box -> right_hand), merge(left_hand, right_hand), split(left_hand,
# right_hand), add(box -> world): when the left hand takes the box, the box does not join a
# graph - the two hands' graphs merge - and when the right lets go, the graphs split and the
# box stays with the left. A correct skeleton has four steps: the grasp by the right hand,
# the left hand joining it (a merge step), the right letting go (a split step, relative to
# whatever world objects it finds most certain) and the placement on the tray.
reference:
  - {_s("box", "right_hand", "right_hand")}
  - {{type: merge, objects: [box], to: left_hand, reference: [left_hand]}}
  - {{type: split, objects: [box], to: right_hand, reference: []}}
  - {_s("box", "world", "tray")}
""",
    "interleaved": f"""\
# The demonstrations show the four events in all six orders that put each grasp before its
# release: each hand's carry is a chain (grasp, then release), and the chains interleave.
reference:
  - unordered:
      - [{_s("fork", "left_hand", "left_hand")}, {_s("fork", "world", "plate")}]
      - [{_s("knife", "right_hand", "right_hand")}, {_s("knife", "world", "plate")}]
""",
    "renamed": f"""\
# Canonical identity names: map a skeleton's objects to them by feature similarity with the
# vectors under 'features' (every demonstration names the objects differently, see 'names').
reference:
  - {_s("cup_blue", "right_hand", "right_hand")}
  - {_s("cup_blue", "world", "saucer")}
  - {_s("spoon", "right_hand", "right_hand")}
  - {_s("spoon", "world", "cup_blue")}
""",
    "waypoint": f"""\
# The cup is held still, tipped over the bowl, between its grasp and its release: a waypoint
# step (beyond the paper's Add steps) relative to the bowl.
reference:
  - {_s("cup", "right_hand", "right_hand")}
  - {{type: waypoint, objects: [cup], to: right_hand, reference: [bowl]}}
  - {_s("cup", "world", "coaster")}
""",
    "one_failed": f"""\
# What the person did in every demonstration, the corrupted one included.
reference:
  - {_s("block", "right_hand", "right_hand")}
  - {_s("block", "world", "plate")}
  - {_s("lid", "right_hand", "right_hand")}
  - {_s("lid", "world", "block")}
""",
}

COMMAND = "python -m sparta_bt.stress tasks/stress"


def _flow(obj) -> str:
    return yaml.safe_dump(obj, default_flow_style=True, width=10**6, sort_keys=False).strip()


def demo_name(k: int) -> str:
    return f"demo_{k:02d}.csv"


def write_set(name: str, out_dir, seed: int, n: int = 8, demos: StressDemos | None = None, **switches) -> Path:
    """Write scenario ``name`` (``n`` demonstrations from ``seed``, with ``switches``) as
    ``out_dir/name/demos/demo_KK.csv`` with sidecars (features only where they are not the
    names' own), and its set file ``out_dir/name.yaml``; returns the set file's path. Other
    ``demo_*`` files in that folder are removed. ``demos``: the scenario's result for these
    arguments, if already made."""
    if name not in SCENARIOS:
        raise ValueError(f"unknown scenario {name!r}; expected one of {', '.join(SCENARIOS)}")
    out_dir = Path(out_dir)
    if demos is None:
        demos = SCENARIOS[name](seed, n, **switches)
    if len(demos) != n:
        raise ValueError(f"{len(demos)} demonstrations given for n={n}")
    folder = out_dir / name / "demos"
    folder.mkdir(parents=True, exist_ok=True)
    for old in folder.glob("demo_*"):
        old.unlink()
    for k, d in enumerate(demos):
        write_csv(
            d,
            folder / demo_name(k),
            decimals=DECIMALS,
            features=(name == "renamed" and demos.info.get("features") is not None),
        )
    info = demos.info
    lines = [
        f"# Stress set '{name}', written by sparta_bt.stress (regenerate: {COMMAND}).",
        f"name: stress_{name}",
        f"description: {DESCRIPTIONS[name]}",
        f"demos: {_flow({'dir': f'{name}/demos', 'count': n, 'seed': seed})}",
        f"generator: {_flow({'module': 'sparta_bt.stress', 'scenario': name, 'switches': switches, 'decimals': DECIMALS})}",
        REFERENCES[name].rstrip("\n"),
    ]
    if name == "one_failed":
        lines.append(f"corrupted: {_flow([demo_name(k) for k in info['corrupted']])}")
        lines.append(f"corruption: {info['corruption'] or 'none'}")
    if name == "renamed":
        if info.get("features") is not None:
            lines.append(
                f"# unit vectors per identity ({FEATURE_DIM}-D, seed {FEATURE_SEED}); each demonstration adds noise of norm {FEATURE_NOISE}"
            )
            lines.append("features:")
            lines += [f"  {k}: {json.dumps([round(float(x), 12) for x in v])}" for k, v in info["features"].items()]
        lines.append("# identity -> name, per demonstration")
        lines.append("names:")
        lines += [f"  {demo_name(k)}: {_flow(m)}" for k, m in enumerate(info["names"])]
    lines.append("# per demonstration: recording rate (Hz) and what was varied")
    lines.append("takes:")
    lines += [f"  {demo_name(k)}: {_flow(t)}" for k, t in enumerate(info["takes"])]
    path = out_dir / f"{name}.yaml"
    return atomic_write(path, "\n".join(lines) + "\n")


def write_all(out_dir, seed: int = BASE_SEED, n: int = 8, only=None) -> list[Path]:
    """Every scenario (or those in ``only``), scenario i with seed ``seed + 100 * i``."""
    out = []
    for i, name in enumerate(SCENARIOS):
        if only and name not in only:
            continue
        out.append(write_set(name, out_dir, seed + 100 * i, n))
    return out


def read_set(path) -> dict:
    """A set file as a dict (YAML)."""
    return yaml.safe_load(Path(path).read_text(encoding="utf-8"))


def regenerate(path) -> StressDemos:
    """The demonstrations a set file describes, made afresh from its seed and switches."""
    meta = read_set(path)
    gen = meta.get("generator", {})
    return SCENARIOS[gen["scenario"]](
        int(meta["demos"]["seed"]), int(meta["demos"]["count"]), **(gen.get("switches") or {})
    )


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="python -m sparta_bt.stress", description="Write the stress demonstration sets.")
    p.add_argument("out_dir", help="folder for NAME.yaml and NAME/demos/")
    p.add_argument(
        "--seed", type=int, default=BASE_SEED, help=f"base seed; scenario i uses seed + 100 * i (default {BASE_SEED})"
    )
    p.add_argument("--n", type=int, default=8, help="demonstrations per scenario (default 8)")
    p.add_argument("--only", action="append", choices=list(SCENARIOS), help="write only this scenario (repeatable)")
    a = p.parse_args(argv)
    for path in write_all(a.out_dir, a.seed, a.n, a.only):
        print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
