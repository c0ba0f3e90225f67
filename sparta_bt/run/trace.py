"""The trace of a run: ``trace.jsonl``, one JSON line per node status change, on disk as each tick ends.

:class:`TraceWriter` is a py_trees visitor: the tree visits it on every node as the node is
ticked (so a status that a node holds only within a tick, a failure that a retry answers in
the same tick, is seen), and on every node after the tick (a node that was halted); it
appends and flushes the lines of that tick, so a run that is interrupted (Ctrl-C,
SIGTERM) or killed (SIGKILL, a crash of the simulator) keeps its trace up to its last tick.
It also times the root's children (the task's steps) for the report. :func:`read_trace`
reads a trace back, naming the line of anything that is not a trace record.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any, Callable

import py_trees

from ..files import LocatedError, read_text
from ..tree.xml import preorder, short_name


class TraceWriter(py_trees.visitors.VisitorBase):
    """Writes ``path`` as the tree rooted at ``root`` runs; ``clock()`` gives the run's time in seconds."""

    def __init__(self, path: Path, root: py_trees.behaviour.Behaviour, clock: Callable[[], float]):
        super().__init__(full=False)  # visited as nodes are ticked; finalise() visits the rest
        self.root, self.clock = root, clock
        self.fh = open(path, "w", encoding="utf-8")  # noqa: SIM115 - held for the run, closed by close()
        self.motion_path = Path(path).with_name("motion.jsonl")
        self.motion_path.unlink(missing_ok=True)  # a previous run's, in a reused folder
        self.motion_fh: Any = None  # opened with the first motion record
        self.last: dict[str, str] = {}
        self.live: dict[str, py_trees.behaviour.Behaviour] | None = None  # last seen not INVALID (None: before a tick)
        self.uids = {id(n): k + 1 for k, n in enumerate(preorder(root))}  # as Groot2 and the monitor number them
        self.starts: dict[str, float] = {}
        self.steps: list[dict] = []
        self.now = 0.0
        self.lines: list[str] = []

    def initialise(self) -> None:
        """Before a tick: read the clock once, so every line of the tick carries the same time."""
        self.now = self.clock()
        self.lines = []

    def run(self, behaviour: py_trees.behaviour.Behaviour) -> None:
        """A line when a node's status changed; a step when a root child finished."""
        status = behaviour.status.name
        if self.last.get(behaviour.name) == status:
            return
        self.last[behaviour.name] = status
        if self.live is not None:
            if status == "INVALID":
                self.live.pop(behaviour.name, None)
            else:
                self.live[behaviour.name] = behaviour
        t = self.now
        self.lines.append(
            json.dumps(
                {
                    "t": round(t, 3),
                    "uid": self.uids.get(id(behaviour)),
                    "node": short_name(behaviour.name),
                    "type": type(behaviour).__name__,
                    "status": status,
                    "message": behaviour.feedback_message,
                }
            )
        )
        if behaviour.parent is self.root:
            if status == "RUNNING":
                self.starts[behaviour.name] = t
            elif status in ("SUCCESS", "FAILURE") and behaviour.name in self.starts:
                from .report import failure_reason

                self.steps.append(
                    {
                        "name": short_name(behaviour.name),
                        "status": status.lower(),
                        "duration_s": round(t - self.starts.pop(behaviour.name), 3),
                        "reason": failure_reason(behaviour) if status == "FAILURE" else "",
                    }
                )

    def finalise(self) -> None:
        """After a tick: every node's status as the tick left it (a halt), then the tick's lines reach the file
        (flushed) before the next control period.

        A node that the tick did not visit can only have been halted (made INVALID), so after the first tick only
        the nodes last seen in another status are looked at again, not the whole tree.
        """
        if self.live is None:  # the first tick: every node
            for node in self.root.iterate():
                self.run(node)
            self.live = {n.name: n for n in self.root.iterate() if n.status != py_trees.common.Status.INVALID}
        else:
            for node in list(self.live.values()):
                self.run(node)
        if self.lines:
            self.fh.write("\n".join(self.lines) + "\n")
            self.fh.flush()
            self.lines = []

    def event(self, record: dict) -> None:
        """A line about the run itself (``halted``, ``resumed``), written at once."""
        self.fh.write(json.dumps(record) + "\n")
        self.fh.flush()

    def motion(self, record: dict) -> None:
        """A motion phase's commands (its mode, and q, qd, qdd at every tick) to ``motion.jsonl``, at once."""
        if self.motion_fh is None:
            self.motion_fh = open(self.motion_path, "w", encoding="utf-8")  # noqa: SIM115 - closed by close()
        self.motion_fh.write(json.dumps(record) + "\n")
        self.motion_fh.flush()

    def close(self) -> None:
        """Write what is pending and close the files."""
        if not self.fh.closed:
            self.finalise()
            self.fh.close()
        if self.motion_fh is not None and not self.motion_fh.closed:
            self.motion_fh.close()


def read_trace(path) -> list[dict]:
    """The records of a ``trace.jsonl`` as ``{t, uid, node, type, status, message}`` (``uid``: the node's number,
    1 for the root, parents first; None in older traces and for run events, node ``(run)``).

    A line that is not such a record is a :class:`~sparta_bt.files.LocatedError` naming it.
    """
    path = Path(path)
    records = []
    for k, line in enumerate(read_text(path, "trace file").splitlines(), 1):
        if not line.strip():
            continue
        try:
            r = json.loads(line)
            if "event" in r and "node" not in r:  # a halt or a resume of the run
                r = {"t": r["t"], "node": "(run)", "status": str(r["event"]).upper(), "message": r.get("message")}
            records.append(
                {
                    "t": float(r["t"]),
                    "uid": int(r["uid"]) if isinstance(r.get("uid"), int) else None,
                    "node": str(r["node"]),
                    "type": str(r.get("type") or ""),
                    "status": str(r["status"]),
                    "message": str(r.get("message") or ""),
                }
            )
        except (ValueError, KeyError, TypeError, AttributeError, RecursionError):
            raise LocatedError(path, k, "expected a JSON object with t, node, status") from None
    return records


def read_motion(path) -> list[dict]:
    """The records of a run's ``motion.jsonl``: per phase, its node, arm, mode (``hold``: braking while an
    action waits), start ``t``, ``dt`` and the commanded ``q``, ``qd``, ``qdd`` at every tick (lists per
    joint, in ``joints`` order). A line that is not such a record is a LocatedError naming it."""
    path = Path(path)
    out = []
    for k, line in enumerate(read_text(path, "motion file").splitlines(), 1):
        if not line.strip():
            continue
        try:
            r = json.loads(line)
            if not (
                isinstance(r, dict) and r.get("event") == "motion" and {"t", "dt", "mode", "q", "qd", "qdd"} <= set(r)
            ):
                raise ValueError
        except (ValueError, RecursionError):
            raise LocatedError(path, k, "expected a JSON motion record with t, dt, mode, q, qd, qdd") from None
        out.append(r)
    return out
