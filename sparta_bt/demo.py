"""Demonstrations: the immutable :class:`Demonstration`, its CSV and NPZ forms, and resampling.

A demonstration is one recording of a task: the poses of every tracked object over time,
whether each was observed, which objects are manipulators, a feature vector per object and,
optionally, the events a correct segmentation must find (its labels).

The CSV long form and its sidecars are specified in ``docs/formats.md``. Readers validate
everything and raise :class:`DemoFormatError`, which names the file, the line, the column
and what was expected; a bad file never ends in another exception. Writers replace files
atomically, so an interrupted write never leaves a half-written demonstration behind.
"""

from __future__ import annotations

import csv
import io
import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from scipy.spatial.transform import Rotation

from . import geometry
from .events import EVENT_TYPES, WORLD, Event
from .features import NameFeatures
from .files import LocatedError, atomic_write, brief, load_yaml, read_text

__all__ = [
    "DemoFormatError",
    "Demonstration",
    "read_csv",
    "write_csv",
    "read_npz",
    "write_npz",
    "load",
    "load_dir",
    "save",
    "CSV_COLUMNS",
]

CSV_COLUMNS = ("t", "object", "manipulator", "visible", "x", "y", "z", "qx", "qy", "qz", "qw")
POSE_COLUMNS = CSV_COLUMNS[4:]
QUAT_TOLERANCE = 1e-3
NPZ_FORMAT_VERSION = 1
POSITION_BOUND = 100.0  # metres: a position farther from the origin is a tracking error
ROTATION_TOLERANCE = 1e-3  # an NPZ rotation block may differ this much from a rotation


class DemoFormatError(LocatedError):
    """A demonstration file that cannot be read; says where (file, line, column) and why."""

    def __init__(self, path, line: int | None, column: str | None, reason: str):
        super().__init__(path, line, f"column {column!r}: {reason}" if column is not None else reason)
        self.column, self.reason = column, reason  # a CSV column is named, not counted


# --------------------------------------------------------------------------------------
# The Demonstration


def _frozen(a: np.ndarray) -> np.ndarray:
    a = np.array(a, copy=True)
    a.setflags(write=False)
    return a


@dataclass(frozen=True, eq=False)
class Demonstration:
    """One recording, validated on construction and immutable afterwards.

    ``names (O,)``, ``manipulator (O,) bool``, ``t (T,)`` strictly increasing seconds,
    ``poses (T, O, 4, 4)`` world poses (NaN where not visible), ``visible (T, O) bool``,
    ``features (O, F)`` (from the object names when not given), ``events`` (labels, may be
    empty) and ``source`` (the file it came from, if any).
    """

    names: tuple[str, ...]
    manipulator: np.ndarray
    t: np.ndarray
    poses: np.ndarray
    visible: np.ndarray
    # None is accepted and replaced by features from the names in __post_init__: never None afterwards
    features: np.ndarray = None  # type: ignore[assignment]
    events: tuple[Event, ...] = ()
    source: str | None = field(default=None)

    def __post_init__(self):
        names = tuple(str(n) for n in self.names)
        O = len(names)
        if len(set(names)) != O:
            raise ValueError("object names must be unique")
        t = np.asarray(self.t, dtype=float).reshape(-1)
        T = len(t)
        manip = np.asarray(self.manipulator, dtype=bool).reshape(-1)
        visible = np.asarray(self.visible, dtype=bool)
        poses = np.asarray(self.poses, dtype=float)
        if manip.shape != (O,):
            raise ValueError(f"manipulator has shape {manip.shape}, expected ({O},)")
        if visible.shape != (T, O):
            raise ValueError(f"visible has shape {visible.shape}, expected ({T}, {O})")
        if poses.shape != (T, O, 4, 4):
            raise ValueError(f"poses has shape {poses.shape}, expected ({T}, {O}, 4, 4)")
        if not np.all(np.isfinite(t)):
            raise ValueError("t holds NaN or inf")
        if T > 1 and np.any(np.diff(t) <= 0):
            raise ValueError("t must be strictly increasing")
        if not np.all(np.isfinite(poses[visible])):
            raise ValueError("a visible pose holds NaN or inf")
        poses = poses.copy()
        poses[~visible] = np.nan
        feats = NameFeatures()(names) if self.features is None else np.asarray(self.features, float)
        if feats.ndim != 2 or feats.shape[0] != O:
            raise ValueError(f"features has shape {feats.shape}, expected ({O}, F)")
        events = tuple(self.events)
        for ev in events:
            _check_event_objects(ev, names, manip)
        object.__setattr__(self, "names", names)
        object.__setattr__(self, "manipulator", _frozen(manip))
        object.__setattr__(self, "t", _frozen(t))
        object.__setattr__(self, "visible", _frozen(visible))
        object.__setattr__(self, "poses", _frozen(poses))
        object.__setattr__(self, "features", _frozen(feats))
        object.__setattr__(self, "events", events)

    # ---- views -------------------------------------------------------------------------
    @property
    def n_frames(self) -> int:
        """Number of frames T."""
        return len(self.t)

    @property
    def n_objects(self) -> int:
        """Number of tracked objects O, manipulators included."""
        return len(self.names)

    @property
    def duration(self) -> float:
        """Seconds from the first frame to the last (0 for fewer than two frames)."""
        return float(self.t[-1] - self.t[0]) if len(self.t) > 1 else 0.0

    @property
    def rate(self) -> float:
        """Median frame rate in Hz (0 for fewer than two frames)."""
        return float(1.0 / np.median(np.diff(self.t))) if len(self.t) > 1 else 0.0

    @property
    def manipulators(self) -> tuple[str, ...]:
        """Names of the manipulators (hands), in object order."""
        return tuple(n for n, m in zip(self.names, self.manipulator) if m)

    def index(self, name: str) -> int:
        """The index of object ``name`` in ``names``; a KeyError naming it if absent."""
        try:
            return self.names.index(name)
        except ValueError:
            raise KeyError(f"no object {name!r} in this demonstration") from None

    def with_events(self, events) -> "Demonstration":
        """The same recording with other labels."""
        return Demonstration(
            self.names, self.manipulator, self.t, self.poses, self.visible, self.features, tuple(events), self.source
        )

    def with_visible(self, visible) -> "Demonstration":
        """The same recording with another visibility mask ``(T, O)``."""
        return Demonstration(
            self.names,
            self.manipulator,
            self.t,
            self.poses,
            np.asarray(visible, bool),
            self.features,
            self.events,
            self.source,
        )

    def renamed(self, names) -> "Demonstration":
        """The same recording with other object names (labels follow), features kept."""
        names = tuple(str(n) for n in names)
        m = dict(zip(self.names, names))
        events = tuple(
            Event(
                e.type,
                frozenset(m[o] for o in e.objects),
                m.get(e.to, e.to) if e.to else e.to,
                frozenset(m[o] for o in e.manipulators),
                e.t,
                e.frame,
            )
            for e in self.events
        )
        return Demonstration(
            names, self.manipulator, self.t, self.poses, self.visible, self.features, events, self.source
        )

    def equals(self, other: "Demonstration", atol: float = 1e-9) -> bool:
        """Same objects, flags, times, visibility, labels, and poses and features to ``atol``."""
        return (
            self.names == other.names
            and np.array_equal(self.manipulator, other.manipulator)
            and self.t.shape == other.t.shape
            and np.allclose(self.t, other.t, atol=atol, rtol=0)
            and np.array_equal(self.visible, other.visible)
            and np.allclose(self.poses[self.visible], other.poses[other.visible], atol=atol, rtol=0)
            and self.features.shape == other.features.shape
            and np.allclose(self.features, other.features, atol=atol, rtol=0)
            and [e.to_dict() for e in self.events] == [e.to_dict() for e in other.events]
        )

    # ---- resampling ----------------------------------------------------------------------
    def resample(self, rate: float) -> "Demonstration":
        """This demonstration on a uniform grid of ``rate`` Hz from its first to its last frame.

        Visibility is held from the last original frame at or before each new time. A pose is
        interpolated (linearly in position, slerp in rotation) only between two consecutive
        visible original frames; at the end of a visible span it is held, never interpolated
        across a gap in the observations.
        """
        if not rate > 0:
            raise ValueError(f"rate must be positive, got {rate}")
        if self.n_frames < 2:
            return self
        n = int(np.floor(self.duration * rate + 1e-9)) + 1
        tn = self.t[0] + np.arange(n) / rate
        k = np.clip(np.searchsorted(self.t, tn, side="right") - 1, 0, self.n_frames - 1)
        k1 = np.minimum(k + 1, self.n_frames - 1)
        span = self.t[k1] - self.t[k]
        alpha = np.where(span > 0, (tn - self.t[k]) / np.where(span > 0, span, 1.0), 0.0)
        vis = self.visible[k]  # (n, O) hold-last
        both = vis & self.visible[k1]
        a = np.where(both, alpha[:, None], 0.0)  # (n, O)
        P0 = np.nan_to_num(self.poses[k])  # (n, O, 4, 4)
        P1 = np.where(both[..., None, None], np.nan_to_num(self.poses[k1]), P0)
        pos = P0[..., :3, 3] + a[..., None] * (P1[..., :3, 3] - P0[..., :3, 3])
        eye = np.eye(3)
        R0 = np.where(vis[..., None, None], P0[..., :3, :3], eye)
        R1 = np.where(vis[..., None, None], P1[..., :3, :3], eye)
        r0 = Rotation.from_matrix(R0.reshape(-1, 3, 3))
        delta = (r0.inv() * Rotation.from_matrix(R1.reshape(-1, 3, 3))).as_rotvec()
        rot = (r0 * Rotation.from_rotvec(delta * a.reshape(-1, 1))).as_matrix()
        poses = np.zeros((n, self.n_objects, 4, 4))
        poses[..., :3, :3] = rot.reshape(n, self.n_objects, 3, 3)
        poses[..., :3, 3] = pos
        poses[..., 3, 3] = 1.0
        return Demonstration(self.names, self.manipulator, tn, poses, vis, self.features, self.events, self.source)


def _check_event_objects(ev: Event, names, manip) -> None:
    known = dict(zip(names, manip))
    for o in ev.objects:
        if o not in known:
            raise ValueError(f"event {ev} names unknown object {o!r}")
        if known[o]:
            raise ValueError(f"event {ev}: {o!r} is a manipulator; 'objects' lists non-manipulators")
    if ev.type == "add" and ev.to != WORLD and not known.get(ev.to, False):
        raise ValueError(f"event {ev}: 'to' must be a manipulator of this demonstration or 'world'")
    for m in ev.manipulators:
        if not known.get(m, False):
            raise ValueError(f"event {ev}: {m!r} is not a manipulator of this demonstration")


# --------------------------------------------------------------------------------------
# CSV


def _floats(values, path, lines, column, required) -> np.ndarray:
    """Parse a column of strings; only rows where ``required`` must parse and be finite."""
    try:
        out = np.array(values, dtype=float)
    except ValueError:
        out = np.full(len(values), np.nan)
        for i, v in enumerate(values):
            try:
                out[i] = float(v)
            except ValueError:
                if required[i]:
                    raise DemoFormatError(path, int(lines[i]), column, f"expected a number, got {brief(v)}") from None
    bad = required & ~np.isfinite(out)
    if bad.any():
        i = int(np.argmax(bad))
        raise DemoFormatError(
            path, int(lines[i]), column, f"expected a finite number in a visible row, got {brief(values[i])}"
        )
    return out


def _flags(values, path, lines, column) -> np.ndarray:
    arr = np.array([v.strip() for v in values])
    ok = (arr == "0") | (arr == "1")
    if not ok.all():
        i = int(np.argmax(~ok))
        raise DemoFormatError(path, int(lines[i]), column, f"expected 0 or 1, got {brief(values[i])}")
    return arr == "1"


def _csv_rows(path: Path, text: str):
    """(line numbers, rows) of the non-blank, non-comment lines."""
    numbered = [(i + 1, ln) for i, ln in enumerate(text.splitlines()) if ln.strip() and not ln.lstrip().startswith("#")]
    if not numbered:
        raise DemoFormatError(path, 1, None, "empty file: expected a header row and data rows")
    rows = []
    for line, text_line in numbered:  # one record per line: a quoted field never spans lines
        if '"' not in text_line:
            rows.append(text_line.split(","))
            continue
        try:
            rows.append(next(csv.reader([text_line], strict=True)))
        except csv.Error as exc:
            raise DemoFormatError(path, line, None, f"malformed CSV: {exc}") from None
    return [n for n, _ in numbered], rows


def read_csv(path, sidecars: bool = True, max_position: float = POSITION_BOUND) -> Demonstration:
    """Read a demonstration in the CSV long form (and its sidecars, unless ``sidecars=False``).

    A visible position farther than ``max_position`` metres from the origin on any axis is
    refused with its line (a tracker that lost an object may report 1e30).
    """
    path = Path(path)
    lines, rows = _csv_rows(path, _read_text(path))
    header = [h.strip() for h in rows[0]]
    for c in CSV_COLUMNS:
        if c not in header:
            raise DemoFormatError(path, lines[0], c, f"missing column; the header must name {', '.join(CSV_COLUMNS)}")
    if len(set(header)) != len(header):
        dup = next(h for h in header if header.count(h) > 1)
        raise DemoFormatError(path, lines[0], dup, "column named twice in the header")
    data, dlines = rows[1:], np.array(lines[1:])
    if not data:
        raise DemoFormatError(path, lines[0], None, "no data rows after the header")
    width = len(header)
    for r, ln in zip(data, dlines):
        if len(r) != width:
            raise DemoFormatError(path, int(ln), None, f"expected {width} fields, got {len(r)}")
    cols = dict(zip(header, zip(*data)))
    n = len(data)

    t = _floats(cols["t"], path, dlines, "t", np.ones(n, bool))
    back = np.diff(t) < 0
    if back.any():
        i = int(np.argmax(back)) + 1
        raise DemoFormatError(
            path, int(dlines[i]), "t", f"time goes backwards ({t[i]:g} after {t[i - 1]:g}); rows must be in time order"
        )
    objects = [o.strip() for o in cols["object"]]
    for i, o in enumerate(objects):
        if not o:
            raise DemoFormatError(path, int(dlines[i]), "object", "expected an object name, got an empty field")
    manip = _flags(cols["manipulator"], path, dlines, "manipulator")
    vis = _flags(cols["visible"], path, dlines, "visible")
    vals = {c: _floats(cols[c], path, dlines, c, vis) for c in POSE_COLUMNS}

    names = list(dict.fromkeys(objects))
    oidx = _index(objects, names)
    frame_t, fidx = np.unique(t, return_inverse=True)
    key = fidx * len(names) + oidx
    order = np.argsort(key, kind="stable")
    dup = np.flatnonzero(np.diff(key[order]) == 0)
    if dup.size:
        i = int(order[dup[0] + 1])
        raise DemoFormatError(
            path, int(dlines[i]), "object", f"a second row for object {brief(objects[i])} at t={t[i]:g}"
        )
    first = np.full(len(names), -1)
    first[oidx[::-1]] = np.arange(n)[::-1]
    changed = manip != manip[first[oidx]]
    if changed.any():
        i = int(np.argmax(changed))
        raise DemoFormatError(
            path,
            int(dlines[i]),
            "manipulator",
            f"the manipulator flag of {brief(objects[i])} changes (it was {int(manip[first[oidx[i]]])} "
            f"on line {int(dlines[first[oidx[i]]])}); it must be constant per object",
        )
    quat = np.stack([vals[c] for c in ("qx", "qy", "qz", "qw")], axis=1)
    norm = np.linalg.norm(quat, axis=1)
    off = vis & ~(np.abs(norm - 1.0) <= QUAT_TOLERANCE)
    if off.any():
        i = int(np.argmax(off))
        raise DemoFormatError(
            path, int(dlines[i]), "qx,qy,qz,qw", f"quaternion norm {norm[i]:.6g} is not 1 (tolerance {QUAT_TOLERANCE})"
        )
    for c in ("x", "y", "z"):
        far = vis & (np.abs(vals[c]) > max_position)
        if far.any():
            i = int(np.argmax(far))
            raise DemoFormatError(
                path,
                int(dlines[i]),
                c,
                f"position {vals[c][i]:g} m is beyond the plausible bound of {max_position:g} m (a tracking error?)",
            )
    T, O = len(frame_t), len(names)
    visible = np.zeros((T, O), bool)
    visible[fidx[vis], oidx[vis]] = True
    poses = np.full((T, O, 4, 4), np.nan)
    xyz = np.stack([vals[c] for c in ("x", "y", "z")], axis=1)
    poses[fidx[vis], oidx[vis]] = geometry.from_xyz_quat(xyz[vis], quat[vis] / norm[vis, None])
    m = np.zeros(O, bool)
    m[oidx] = manip
    if T > 1 and np.any(np.diff(frame_t) <= 0):  # unique() sorts; guards float oddities
        raise DemoFormatError(path, None, "t", "frame times are not increasing")
    demo = Demonstration(tuple(names), m, frame_t, poses, visible, source=str(path))
    return _with_sidecars(demo, path) if sidecars else demo


def _read_text(path: Path) -> str:
    return read_text(path, "demonstration file", _DemoError)


def _DemoError(path, line, reason):
    return DemoFormatError(path, line, None, reason)


def _index(objects, names) -> np.ndarray:
    lookup = {n: i for i, n in enumerate(names)}
    return np.fromiter((lookup[o] for o in objects), dtype=int, count=len(objects))


def sidecar_paths(path) -> tuple[Path, Path]:
    """The ``NAME.features.csv`` and ``NAME.events.yaml`` files that belong to ``NAME.csv``/``.npz``."""
    path = Path(path)
    stem = path.with_suffix("")
    return Path(f"{stem}.features.csv"), Path(f"{stem}.events.yaml")


def _with_sidecars(demo: Demonstration, path: Path) -> Demonstration:
    fpath, epath = sidecar_paths(path)
    feats = read_features(fpath, demo.names) if fpath.exists() else demo.features
    events = read_events(epath, demo.names, demo.manipulator) if epath.exists() else demo.events
    return Demonstration(demo.names, demo.manipulator, demo.t, demo.poses, demo.visible, feats, events, demo.source)


def read_features(path, names) -> np.ndarray:
    """The ``features.csv`` sidecar: ``object,f0,...,fK``, one row for every object."""
    path = Path(path)
    lines, rows = _csv_rows(path, _read_text(path))
    header = [h.strip() for h in rows[0]]
    if not header or header[0] != "object" or len(header) < 2:
        raise DemoFormatError(path, lines[0], "object", "expected a header 'object,f0,f1,...'")
    index = {n: i for i, n in enumerate(names)}
    feats = np.full((len(names), len(header) - 1), np.nan)
    seen: set[str] = set()
    for ln, r in zip(lines[1:], rows[1:]):
        if len(r) != len(header):
            raise DemoFormatError(path, ln, None, f"expected {len(header)} fields, got {len(r)}")
        name = r[0].strip()
        if name not in index:
            raise DemoFormatError(
                path, ln, "object", f"unknown object {brief(name)}; the demonstration has {', '.join(names)}"
            )
        if name in seen:
            raise DemoFormatError(path, ln, "object", f"a second row for object {brief(name)}")
        seen.add(name)
        for c, v in zip(header[1:], r[1:]):
            try:
                x = float(v)
            except ValueError:
                raise DemoFormatError(path, ln, c, f"expected a number, got {brief(v)}") from None
            if not np.isfinite(x):
                raise DemoFormatError(path, ln, c, f"expected a finite number, got {brief(v)}")
            feats[index[name], header.index(c) - 1] = x
    missing = [n for n in names if n not in seen]
    if missing:
        raise DemoFormatError(path, None, "object", f"no feature row for {', '.join(missing)}")
    return feats


def read_events(path, names, manipulator) -> tuple[Event, ...]:
    """The ``events.yaml`` sidecar (labels), with the line of every bad entry."""
    path = Path(path)
    root = load_yaml(path, "labels file", _DemoError)
    if root is None:
        raise DemoFormatError(path, 1, None, "empty file: expected a mapping with an 'events' list")
    if not isinstance(root, dict):
        raise DemoFormatError(path, 1, None, "expected a mapping with an 'events' list")
    seq = root.get("events")
    if not isinstance(seq, list):
        raise DemoFormatError(
            path, getattr(root, "lines", {}).get("events", 1), "events", "expected a list under 'events'"
        )
    events = []
    # a list from load_yaml carries its items' lines; a !!pairs or !!omap value is a plain list without them
    item_lines = getattr(seq, "item_lines", None) or [getattr(root, "lines", {}).get("events", 1)] * len(seq)
    for item, line in zip(seq, item_lines):
        if not isinstance(item, dict):
            raise DemoFormatError(path, line, None, "expected a mapping such as {type: add, objects: [x], to: hand}")
        kind = item.get("type")
        if kind not in EVENT_TYPES:
            raise DemoFormatError(path, line, "type", f"expected one of {', '.join(EVENT_TYPES)}, got {brief(kind)}")
        for fld in ("objects", "manipulators"):
            if fld in item and not (isinstance(item[fld], list) and all(isinstance(x, str) for x in item[fld])):
                raise DemoFormatError(path, line, fld, "expected a list of object names")
        tval = item.get("t")
        if tval is not None and not (
            isinstance(tval, (int, float)) and not isinstance(tval, bool) and np.isfinite(tval) and tval >= 0
        ):
            raise DemoFormatError(path, line, "t", f"expected a time in seconds >= 0, got {brief(tval)}")
        if "to" in item and not isinstance(item["to"], str):
            raise DemoFormatError(path, line, "to", f"expected an object name or 'world', got {brief(item['to'])}")
        try:
            ev = Event(
                kind,
                frozenset(item.get("objects", ())),
                item.get("to"),
                frozenset(item.get("manipulators", ())),
                None if tval is None else float(tval),
            )
            _check_event_objects(ev, names, np.asarray(manipulator, bool))
        except ValueError as exc:
            raise DemoFormatError(path, line, None, str(exc)) from None
        events.append(ev)
    return tuple(events)


def csv_text(demo: Demonstration, decimals: int | None = None) -> str:
    """The CSV long form of ``demo``: a row per object per frame, empty pose fields when hidden.

    Floats are written in their shortest exact form, or rounded to ``decimals`` places (for
    recordings whose noise makes further digits meaningless; quaternions are then
    renormalised on reading).
    """
    poses = np.where(demo.visible[..., None, None], demo.poses, np.eye(4))
    xyz, quat = geometry.to_xyz_quat(poses.reshape(-1, 4, 4))
    vals = np.concatenate([xyz, quat], axis=1)
    vis = demo.visible.reshape(-1)
    buf = io.StringIO()
    buf.write(",".join(CSV_COLUMNS) + "\n")
    O = demo.n_objects
    for k in range(len(vis)):
        f, o = divmod(k, O)
        tf = repr(float(demo.t[f])) if decimals is None else f"{demo.t[f]:.6f}"
        head = f"{tf},{demo.names[o]},{int(demo.manipulator[o])},{int(vis[k])},"
        if not vis[k]:
            buf.write(head + ",,,,,,\n")
        elif decimals is None:
            buf.write(head + ",".join(repr(float(v)) for v in vals[k]) + "\n")
        else:
            buf.write(head + ",".join(f"{v:.{decimals}f}" for v in vals[k]) + "\n")
    return buf.getvalue()


def write_csv(
    demo: Demonstration, path, sidecars: bool = True, decimals: int | None = None, features: bool = True
) -> None:
    """Write ``demo`` as CSV; with ``sidecars``, also its features (unless ``features=False``,
    for features that come from names anyway) and, if any, its labels."""
    path = Path(path)
    atomic_write(path, lambda fh: fh.write(csv_text(demo, decimals).encode()))
    if sidecars:
        fpath, epath = sidecar_paths(path)
        if features:
            write_features(demo, fpath)
        if demo.events:
            write_events(demo.events, epath)


def write_features(demo: Demonstration, path) -> None:
    """Write the features sidecar: one row per object, ``object,f0,f1,...``."""
    F = demo.features.shape[1]
    lines = ["object," + ",".join(f"f{i}" for i in range(F))]
    lines += [n + "," + ",".join(repr(float(v)) for v in row) for n, row in zip(demo.names, demo.features)]
    atomic_write(Path(path), lambda fh: fh.write(("\n".join(lines) + "\n").encode()))


def write_events(events, path) -> None:
    """Write the labels sidecar (``events.yaml``): one flow mapping per event."""
    lines = ["events:"] + [f"  - {json.dumps(e.to_dict())}" for e in events]
    atomic_write(Path(path), lambda fh: fh.write(("\n".join(lines) + "\n").encode()))


# --------------------------------------------------------------------------------------
# NPZ

_NPZ_KEYS = ("format_version", "names", "manipulator", "t", "poses", "visible", "features", "events")


def write_npz(demo: Demonstration, path) -> None:
    """The native form: all arrays plus labels as JSON, in one compressed ``.npz``."""
    arrays: dict[str, Any] = dict(
        format_version=np.array(NPZ_FORMAT_VERSION),
        names=np.array(demo.names, dtype=str),
        manipulator=demo.manipulator,
        t=demo.t,
        poses=demo.poses,
        visible=demo.visible,
        features=demo.features,
        events=np.array(json.dumps([e.to_dict() for e in demo.events])),
    )
    atomic_write(Path(path), lambda fh: np.savez_compressed(fh, **arrays))


def read_npz(path, max_position: float = POSITION_BOUND) -> Demonstration:
    """The native form; pose blocks must be rigid transforms within ``max_position`` of the origin."""
    path = Path(path)
    try:
        with np.load(path, allow_pickle=False) as z:
            missing = [k for k in _NPZ_KEYS if k not in z.files]
            if missing:
                raise DemoFormatError(
                    path, None, missing[0], f"missing array; a demonstration NPZ holds {', '.join(_NPZ_KEYS)}"
                )
            a = {k: z[k] for k in _NPZ_KEYS}
    except DemoFormatError:
        raise
    except FileNotFoundError:
        raise DemoFormatError(path, None, None, "no such file") from None
    except Exception as exc:
        raise DemoFormatError(path, None, None, f"not a readable NPZ archive ({brief(str(exc))})") from None
    for k, kinds in (
        ("names", "U"),
        ("manipulator", "b"),
        ("visible", "b"),
        ("t", "fiu"),
        ("poses", "fiu"),
        ("features", "fiu"),
        ("format_version", "iu"),
        ("events", "U"),
    ):
        if a[k].dtype.kind not in kinds:
            raise DemoFormatError(path, None, k, f"unexpected array type {a[k].dtype}")
    for k in ("format_version", "events"):
        if a[k].shape != ():
            raise DemoFormatError(path, None, k, f"expected a single value, got an array of shape {a[k].shape}")
    if int(a["format_version"]) > NPZ_FORMAT_VERSION:
        raise DemoFormatError(
            path,
            None,
            "format_version",
            f"version {int(a['format_version'])} is newer than this sparta-bt reads ({NPZ_FORMAT_VERSION})",
        )
    try:
        labels = json.loads(str(a["events"]))
        if not isinstance(labels, list) or not all(isinstance(d, dict) for d in labels):
            raise ValueError("events: expected a JSON list of event mappings")
        events = tuple(
            Event(
                d["type"],
                frozenset(d.get("objects", ())),
                d.get("to"),
                frozenset(d.get("manipulators", ())),
                d.get("t"),
            )
            for d in labels
        )
        demo = Demonstration(
            tuple(a["names"].tolist()),
            a["manipulator"],
            a["t"],
            a["poses"],
            a["visible"],
            a["features"],
            events,
            str(path),
        )
    except (ValueError, KeyError, TypeError, RecursionError) as exc:
        raise DemoFormatError(path, None, None, f"inconsistent arrays: {brief(str(exc))}") from None
    _check_rigid(demo, path, max_position)
    return demo


def _check_rigid(demo: Demonstration, path, max_position: float) -> None:
    """Visible poses are rigid transforms (a rotation and [0 0 0 1]) within the position bound."""
    P = demo.poses[demo.visible]
    if not len(P):
        return
    R = P[:, :3, :3]
    err = np.abs(np.einsum("nji,njk->nik", R, R) - np.eye(3)).max(axis=(1, 2))
    bad = (err > ROTATION_TOLERANCE) | (np.linalg.det(R) < 0) | (np.abs(P[:, 3] - [0, 0, 0, 1]).max(axis=1) > 1e-9)
    far = np.abs(P[:, :3, 3]).max(axis=1) > max_position
    for mask, what in (
        (bad, "is not a rigid transform (orthonormal rotation, det +1, last row 0 0 0 1)"),
        (far, f"has a position beyond the plausible bound of {max_position:g} m"),
    ):
        if mask.any():
            f, o = np.argwhere(demo.visible)[int(np.argmax(mask))]
            raise DemoFormatError(
                path, None, "poses", f"the pose of {brief(demo.names[o])} at frame {f} (t={demo.t[f]:g} s) {what}"
            )


# --------------------------------------------------------------------------------------
# Files and folders


def load(path, max_position: float = POSITION_BOUND) -> Demonstration:
    """A demonstration from ``.csv`` (with sidecars) or ``.npz``."""
    path = Path(path)
    if path.suffix == ".npz":
        return read_npz(path, max_position)
    if path.suffix == ".csv":
        return read_csv(path, max_position=max_position)
    raise DemoFormatError(path, None, None, "expected a .csv or .npz demonstration")


def save(demo: Demonstration, path) -> None:
    """Write ``demo`` as ``.npz`` or as ``.csv`` with sidecars, by the suffix of ``path``."""
    path = Path(path)
    if path.suffix == ".npz":
        write_npz(demo, path)
    elif path.suffix == ".csv":
        write_csv(demo, path)
    else:
        raise ValueError(f"{path}: expected a .csv or .npz file name")


def demo_files(folder) -> list[Path]:
    """The demonstration files of a folder, sorted by name (sidecars excluded)."""
    folder = Path(folder)
    files = [
        p for p in sorted(folder.iterdir()) if p.suffix in (".csv", ".npz") and not p.name.endswith(".features.csv")
    ]
    return files


def load_dir(folder, max_position: float = POSITION_BOUND) -> list[Demonstration]:
    """Every demonstration in ``folder`` (``*.csv`` and ``*.npz``), sorted by file name."""
    folder = Path(folder)
    if not folder.is_dir():
        raise DemoFormatError(folder, None, None, "not a folder")
    files = demo_files(folder)
    if not files:
        raise DemoFormatError(folder, None, None, "no demonstrations (*.csv or *.npz) in this folder")
    return [load(p, max_position) for p in files]


def load_any(path) -> list[Demonstration]:
    """A file as a one-element list, or a folder as :func:`load_dir`."""
    path = Path(path)
    return load_dir(path) if path.is_dir() else [load(path)]
