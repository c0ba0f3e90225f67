"""Manipulation graphs over time and the events between them (SparTa Sec. III and IV-B).

Learners find *edges*: object pairs ``(i, j)`` connected from frame ``start`` to ``end``
(any object with those four attributes). From them this module builds G_t, the graph of
every frame, keeps the frames where some manipulator's subgraph H_m changes (G_s), and
emits the events between consecutive G_s:

- Merge / Split when two manipulators' graphs join or part;
- Add(G', H_m) for objects that join a manipulator's graph without coming from a graph
  that shares a manipulator with it, and Add(G', world) for objects that leave every
  manipulator graph. Objects that change membership in the same transition and to the
  same graph form one G' (for the world: those that also leave the same graph; two hands
  letting go at once make two Adds). An object that joins a merged graph of several manipulators is
  added to the first of them in name order. Within one transition the order is: Adds to
  manipulators, Merges and Splits, Adds to the world.
"""

from __future__ import annotations

import functools

import numpy as np

from ..events import WORLD, Event


def _components(n: int, links: list[tuple[int, int]]) -> np.ndarray:
    parent = list(range(n))

    def root(a):
        while parent[a] != a:
            parent[a] = parent[parent[a]]
            a = parent[a]
        return a

    for a, b in links:
        ra, rb = root(a), root(b)
        if ra != rb:
            parent[ra] = rb
    return np.array([root(a) for a in range(n)])


def _change_frames(edges, T: int) -> list[int]:
    frames = {0}
    for e in edges:
        frames.add(e.start)
        if e.end + 1 < T:
            frames.add(e.end + 1)
    return sorted(frames)


def _states(edges, T: int, O: int):
    """(frame, component labels (O,)) at every frame where the set of active edges changes."""
    out = []
    for f in _change_frames(edges, T):
        links = [(e.i, e.j) for e in edges if e.start <= f <= e.end]
        out.append((f, _components(O, links)))
    return out


def manipulated(edges, manip: np.ndarray, T: int) -> np.ndarray:
    """(T, O) bool: the object is joined to some manipulator by a path of active edges."""
    O = len(manip)
    out = np.zeros((T, O), bool)
    states = _states(edges, T, O)
    for (f, comp), nxt in zip(states, states[1:] + [(T, None)]):
        held = (comp[:, None] == comp[manip][None, :]).any(axis=1) & ~manip  # np.isin, for a few labels
        out[f : nxt[0]] = held
    return out


def _owners(edges, T: int, O: int, manip: np.ndarray) -> np.ndarray:
    """(T, O) int: per frame, a bit mask of the manipulators whose graph holds each node.

    A manipulator's own entry holds the manipulators joined with it (itself included).
    """
    midx = np.flatnonzero(manip)
    out = np.zeros((T, O), np.int64)
    states = _states(edges, T, O)
    for (f, comp), nxt in zip(states, states[1:] + [(T, None)]):
        row = np.zeros(O, np.int64)
        for b, m in enumerate(midx):
            row |= np.where(comp == comp[m], np.int64(1) << b, 0)
        out[f : nxt[0]] = row
    return out


def _debounce(col: np.ndarray, min_frames: int) -> np.ndarray:
    """Remove interior runs shorter than ``min_frames`` whose neighbours on both sides agree."""
    col = col.copy()
    while True:
        change = np.flatnonzero(np.diff(col)) + 1
        starts = np.concatenate([[0], change])
        ends = np.concatenate([change, [len(col)]])
        done = True
        for k in range(1, len(starts) - 1):
            if ends[k] - starts[k] < min_frames and col[starts[k] - 1] == col[ends[k]]:
                col[starts[k] : ends[k]] = col[starts[k] - 1]
                done = False
                break
        if done:
            return col


def graph_events(demo, edges, min_frames: int = 1):
    """G_s (frames where some manipulator's subgraph changes) and the events between them.

    With ``min_frames > 1``, a change of any node's membership that is undone within fewer
    than ``min_frames`` frames (a release and regrasp, a split and merge, a grasp that
    lets go at once) is not a change: each node's membership is debounced on its own, so
    two real changes of different nodes close together in time both stay.
    """
    T, O = demo.visible.shape
    names = demo.names
    manip = np.asarray(demo.manipulator)
    midx = np.flatnonzero(manip)
    owners = _owners(edges, T, O, manip)
    if min_frames > 1:
        owners = np.stack([_debounce(owners[:, k], min_frames) for k in range(O)], axis=1) if O else owners
    frames = [0] + (np.flatnonzero(np.any(owners[1:] != owners[:-1], axis=1)) + 1).tolist()
    steps: list[tuple[int, dict]] = []
    for f in frames:
        row = owners[f]
        state = {names[m]: frozenset(names[k] for k in range(O) if (row[k] >> b) & 1) for b, m in enumerate(midx)}
        if not steps or steps[-1][1] != state:
            steps.append((f, state))
    # ties within one transition: a release whose hand stayed longer (raw end) comes later,
    # a grasp whose motion began later (onset) too
    hint: dict = {}
    for e in edges:
        if manip[e.i] != manip[e.j]:
            o = names[e.j if manip[e.i] else e.i]
            hint[(e.end + 1, o)] = float(getattr(e, "raw_end", e.end))
            hint[(e.start, o)] = float(getattr(e, "onset", e.start))
    events: list[Event] = []
    for (_, prev), (f, cur) in zip(steps, steps[1:]):
        evs = transition_events(prev, cur, names, manip, f, float(demo.t[f]))
        events += sorted(evs, key=functools.partial(_event_order, hint=hint, frame=f))
    return steps, events


_KIND = {"add": 0, "merge": 1, "split": 1, "release": 2}


def _event_order(ev: Event, hint: dict, frame: int) -> tuple:
    """Sort key of an event within one transition at ``frame``: its kind, then its objects' earliest hint."""
    return (
        _KIND[ev.type if ev.type != "add" or ev.to != WORLD else "release"],
        min(hint.get((frame, o), 0.0) for o in ev.objects) if ev.objects else 0.0,
    )


def transition_events(prev: dict, cur: dict, names, manip, frame: int, t: float) -> list[Event]:
    """The events between two manipulator states of G_s (``{manipulator: members}``) at ``frame``.

    Grasps (Adds to a manipulator graph) come first, then Merges and Splits of two
    manipulators, then releases (Adds to the world, whose graph is every object no
    manipulator holds); ``t`` (s) and ``frame`` are stamped on every event.
    """
    mset = {n for n, m in zip(names, manip) if m}
    objects = [n for n, m in zip(names, manip) if not m]

    def owner_map(state) -> dict:  # object -> the manipulators whose graph holds it (those held only)
        held: dict = {}
        for m, members in state.items():
            for o in members:
                held.setdefault(o, set()).add(m)
        return {o: frozenset(ms) for o, ms in held.items()}

    prev_of, cur_of = owner_map(prev), owner_map(cur)
    nobody: frozenset = frozenset()

    merges: list[Event] = []
    ms = sorted(mset)
    for a_i, a in enumerate(ms):
        for b in ms[a_i + 1 :]:
            was, now = b in prev[a], b in cur[a]
            if now and not was:
                merges.append(Event("merge", manipulators=frozenset([a, b]), t=t, frame=frame, graph=cur[a]))
            elif was and not now:
                merges.append(Event("split", manipulators=frozenset([a, b]), t=t, frame=frame, graph=prev[a]))
    adds: dict[str, set] = {}
    released: dict[frozenset, set] = {}
    for o in objects:
        po, co = prev_of.get(o, nobody), cur_of.get(o, nobody)
        if po == co or (po & co):
            continue
        if co:
            adds.setdefault(min(co), set()).add(o)
        else:
            released.setdefault(po, set()).add(o)
    world = frozenset(o for o in objects if o not in cur_of)
    grasps = [Event("add", frozenset(adds[d]), d, t=t, frame=frame, graph=cur[d]) for d in sorted(adds)]
    releases = [
        Event("add", frozenset(released[src]), WORLD, t=t, frame=frame, graph=world)
        for src in sorted(released, key=lambda s: sorted(s))
    ]
    return grasps + merges + releases
