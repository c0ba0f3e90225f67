"""Import BoxED scenes (VR grocery packing) into sparta-bt demonstrations.

A BoxED scene folder holds ``PickPlace_dataset.json`` (packing order and, per pick, the
gripper's pose in the object's frame), one ``<id>_trajectory.json`` per packed object (its
world pose during its carry only, about 20 Hz, milliseconds on the scene clock) and
``initial_objects.json`` (every object at scene start, under other names).

The import makes one :class:`~sparta_bt.demo.Demonstration` per scene:

- Frame: Unity's left-handed, y-up frame becomes right-handed and z-up: positions are
  mirrored in z and then rotated +90 degrees about x, ``p' = C p`` with ``C = Rx(90) S``,
  ``S = diag(1, 1, -1)``; orientations become ``R' = C R S`` (the object frames are mirrored
  too, so every ``R'`` is a proper rotation).
- Time: a uniform grid at ``rate`` Hz (default 20, the recording's rate) from ``margin``
  seconds before the first carry to ``margin`` after the last.
- Objects: every packed object rests at its first carry sample before its carry, follows
  its trajectory (linear / slerp interpolation) during it and rests at its last sample
  afterwards. Objects of ``initial_objects.json`` that were never packed are static
  distractors at their initial pose. An object that was packed twice has only its last
  carry recorded (the scene files keep one trajectory per object); that carry is used.
- Grippers: there is no hand track, so a gripper is synthesised during each carry as
  ``T_world_gripper = T_world_object . T_object_gripper`` from the pick's
  ``pickRotation``/``pickTranslation``; it is not visible outside carries. Carries go to
  ``right_hand``; a carry that overlaps another goes to ``left_hand``.
- Names: the class (the id up to ``(Clone)``) in snake case with an instance number,
  ``005_tomato_soup_can_1``; features then come from the class names.
- Labels: per packed object, in the order of the carries, one grasp
  (``add [obj] -> hand``) and one release (``add [obj] -> world``).
"""

from __future__ import annotations

import json
import re
from pathlib import Path

import numpy as np
from scipy.optimize import linear_sum_assignment
from scipy.spatial.transform import Rotation, Slerp

from ..demo import DemoFormatError, Demonstration
from ..events import WORLD, Event

S = np.diag([1.0, 1.0, -1.0])
C = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]]) @ S
HANDS = ("right_hand", "left_hand")


def class_of(object_id: str) -> str:
    """``"004 sugar box(Clone)-8620"`` -> ``"004 sugar box"``; ``"004 sugar box-23"`` -> the same."""
    return re.split(r"\(Clone\)|-\d+$", object_id)[0].strip()


def slug(cls: str) -> str:
    """A class as an object name: lower case, runs of other characters as ``_`` (``004 sugar box`` -> ``004_sugar_box``)."""
    return re.sub(r"[^0-9a-z]+", "_", cls.lower()).strip("_")


def _load_json(path: Path, what: str):
    try:
        return json.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise DemoFormatError(path, None, None, f"missing: a BoxED scene needs its {what}") from None
    except json.JSONDecodeError as exc:
        raise DemoFormatError(path, exc.lineno, None, f"malformed JSON: {exc.msg}") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise DemoFormatError(path, None, None, f"cannot read: {exc}") from None


def _convert(R: np.ndarray, p: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Unity (left-handed, y up) rotation(s) and position(s) to right-handed z-up."""
    R2 = C @ R @ S
    return Rotation.from_matrix(R2).as_matrix(), p @ C.T  # from_matrix re-orthonormalises


def _field(path: Path, entry: dict, key: str, shape) -> np.ndarray:
    try:
        a = np.asarray(entry[key], dtype=float)
    except (KeyError, TypeError, ValueError):
        raise DemoFormatError(path, None, key, f"expected a numeric array of shape {shape}") from None
    if a.shape != shape or not np.all(np.isfinite(a)):
        raise DemoFormatError(path, None, key, f"expected finite numbers of shape {shape}, got shape {a.shape}")
    return a


def read_scene(scene: Path, rate: float = 20.0, margin: float = 1.0) -> Demonstration:
    """One BoxED scene folder as a labelled demonstration (see the module docstring)."""
    scene = Path(scene)
    if not scene.is_dir():
        raise DemoFormatError(scene, None, None, "not a folder: expected a BoxED scene folder")
    picks_path = scene / "PickPlace_dataset.json"
    picks = _load_json(picks_path, "PickPlace_dataset.json")
    if not isinstance(picks, list) or not picks:
        raise DemoFormatError(picks_path, None, None, "expected a non-empty list of picks")
    grip = {}
    for entry in picks:  # the last pick of an object is the carry its trajectory holds
        if not isinstance(entry, dict) or "id" not in entry:
            raise DemoFormatError(picks_path, None, "id", "every pick needs an 'id'")
        grip[entry["id"]] = (
            _field(picks_path, entry, "pickRotation", (3, 3)),
            _field(picks_path, entry, "pickTranslation", (3,)),
        )
    carries = []
    for oid, (gR, gp) in grip.items():
        tpath = scene / f"{oid}_trajectory.json"
        samples = _load_json(tpath, f"trajectory of {oid}")
        if not isinstance(samples, list) or not samples:
            raise DemoFormatError(tpath, None, None, "expected a non-empty list of samples")
        ts = np.array([_field(tpath, s, "timeStamp", ()) for s in samples]) / 1000.0
        Rs = np.stack([_field(tpath, s, "rotation", (3, 3)) for s in samples])
        ps = np.stack([_field(tpath, s, "translation", (3,)) for s in samples])
        order = np.argsort(ts, kind="stable")
        ts, Rs, ps = ts[order], Rs[order], ps[order]
        keep = np.concatenate([[True], np.diff(ts) > 0])
        Rs, ps = _convert(Rs[keep], ps[keep])
        Tg = np.eye(4)
        Tg[:3, :3], Tg[:3, 3] = S @ gR @ S, S @ gp  # the object frame is mirrored like the world
        carries.append(dict(id=oid, t=ts[keep], R=Rs, p=ps, grip=Tg))
    carries.sort(key=lambda c: c["t"][0])

    init_path = scene / "initial_objects.json"
    initial = _load_json(init_path, "initial_objects.json")
    if not isinstance(initial, list):
        raise DemoFormatError(init_path, None, None, "expected a list of objects")
    statics = _unpacked(init_path, initial, carries)

    t0 = carries[0]["t"][0] - margin
    t1 = max(c["t"][-1] for c in carries) + margin
    grid = t0 + np.arange(int(np.floor((t1 - t0) * rate)) + 1) / rate
    T = len(grid)

    hands_busy: list[list[tuple[float, float]]] = [[] for _ in HANDS]
    for c in carries:
        a, b = c["t"][0], c["t"][-1]
        h = next((i for i, busy in enumerate(hands_busy) if all(b < s or a > e for s, e in busy)), None)
        if h is None:
            raise DemoFormatError(scene, None, None, f"more than {len(HANDS)} carries overlap at t={a:.2f}s")
        hands_busy[h].append((a, b))
        c["hand"] = HANDS[h]
    hands = [HANDS[i] for i, busy in enumerate(hands_busy) if busy]

    counts: dict[str, int] = {}
    names, poses, visible, events = [], [], [], []

    def instance(cls):
        counts[cls] = counts.get(cls, 0) + 1
        return f"{slug(cls)}_{counts[cls]}"

    hand_poses = {h: np.full((T, 4, 4), np.nan) for h in hands}
    hand_vis = {h: np.zeros(T, bool) for h in hands}
    for c in carries:
        name = instance(class_of(c["id"]))
        P = _track(grid, c["t"], c["R"], c["p"])
        inside = (grid >= c["t"][0]) & (grid <= c["t"][-1])
        hand_poses[c["hand"]][inside] = P[inside] @ c["grip"]
        hand_vis[c["hand"]][inside] = True
        names.append(name)
        poses.append(P)
        visible.append(np.ones(T, bool))
        events += [
            Event("add", frozenset([name]), c["hand"], t=float(c["t"][0] - t0)),
            Event("add", frozenset([name]), WORLD, t=float(c["t"][-1] - t0)),
        ]
    for cls, R, p in statics:
        P = np.eye(4)
        P[:3, :3], P[:3, 3] = R, p
        names.append(instance(cls))
        poses.append(np.broadcast_to(P, (T, 4, 4)))
        visible.append(np.ones(T, bool))
    for hand in hands:
        names.append(hand)
        poses.append(hand_poses[hand])
        visible.append(hand_vis[hand])
    manip = np.array([n in hands for n in names])
    return Demonstration(
        tuple(names),
        manip,
        grid - t0,
        np.stack(poses, axis=1),
        np.stack(visible, axis=1),
        events=tuple(events),
        source=str(scene),
    )


def _track(grid, ts, Rs, ps) -> np.ndarray:
    """Poses on ``grid``: held before and after the samples, interpolated between them."""
    P = np.zeros((len(grid), 4, 4))
    P[:, 3, 3] = 1.0
    tc = np.clip(grid, ts[0], ts[-1])
    for k in range(3):
        P[:, k, 3] = np.interp(tc, ts, ps[:, k])
    if len(ts) == 1:
        P[:, :3, :3] = Rs[0]
    else:
        P[:, :3, :3] = Slerp(ts, Rotation.from_matrix(Rs))(tc).as_matrix()
    return P


def _unpacked(path: Path, initial: list, carries: list) -> list:
    """Initial objects that no carry accounts for, matched per class by position."""
    by_class: dict[str, list] = {}
    for o in initial:
        if not isinstance(o, dict) or "name" not in o:
            raise DemoFormatError(path, None, "name", "every initial object needs a 'name'")
        R, p = _convert(_field(path, o, "rotation", (3, 3)), _field(path, o, "translation", (3,)))
        by_class.setdefault(class_of(o["name"]), []).append((R, p))
    statics = []
    for cls, objs in by_class.items():
        starts = [c["p"][0] for c in carries if class_of(c["id"]) == cls]
        left = list(range(len(objs)))
        if starts:
            cost = np.array([[np.linalg.norm(o[1] - s) for s in starts] for o in objs])
            rows, _ = linear_sum_assignment(cost)
            left = [i for i in left if i not in set(rows)]
        statics += [(cls, objs[i][0], objs[i][1]) for i in left]
    return statics


def import_scenes(scenes, out_dir, rate: float = 20.0, progress=None) -> list[Path]:
    """Convert scene folders into ``out_dir/SCENE.csv`` (+ sidecars); returns the files written."""
    from ..demo import write_csv

    out_dir = Path(out_dir)
    written = []
    for scene in scenes:
        demo = read_scene(Path(scene), rate=rate)
        target = out_dir / f"{Path(scene).name}.csv"
        write_csv(demo, target)
        written.append(target)
        if progress:
            progress(target)
    return written
