"""The report of a run: ``report.json``, what was achieved and why not, written atomically on every exit."""

from __future__ import annotations

import json
from dataclasses import asdict, dataclass, field
from pathlib import Path

from py_trees.common import Status

from ..files import atomic_write

INTERRUPTED = "interrupted before the run ended"


@dataclass
class Report:
    """The outcome of one run (the fields of ``report.json``, ``docs/formats.md``).

    ``success`` is the tree's success *and* every success predicate of the task on the final
    scene; ``reason`` says why not, in one line; ``steps`` times the root's children and
    ``nodes`` has each skill node's last result, keyed by its path in the tree (``root / parent /
    node``); ``notes`` what the run did that a user should hear of (an edited tree kept aside).
    """

    task: str
    seed: int
    success: bool = False
    tree_status: str = "running"
    reason: str = INTERRUPTED
    predicates: dict[str, bool] = field(default_factory=dict)
    steps: list[dict] = field(default_factory=list)
    nodes: dict[str, dict] = field(default_factory=dict)
    sim_time_s: float = 0.0
    wall_time_s: float | None = None
    notes: list[str] = field(default_factory=list)
    video: str | None = None

    def to_dict(self) -> dict:
        """The report as the JSON object of ``report.json``."""
        return asdict(self)

    def write(self, out: Path) -> Path:
        """Write ``out/report.json`` atomically (a reader never sees half a report)."""
        return atomic_write(Path(out) / "report.json", json.dumps(self.to_dict(), indent=2) + "\n")


def failure_reason(node) -> str:
    """The last failure a sparta-bt node, a Script or a Timeout reported under ``node`` (composites' messages say
    less)."""
    from ..tree.nodes import NODE_TYPES

    best = node.feedback_message or ""
    for n in node.iterate():
        own = type(n).__name__ in NODE_TYPES or type(n).__name__ in ("Script", "Timeout")
        if own and n.status == Status.FAILURE and n.feedback_message:
            msg = n.feedback_message
            prefix = f"{n.name}: "  # the node's full (dotted) name, then what it says
            best = f"{n.name.rsplit('.', 1)[-1]}: {msg[len(prefix) :]}" if msg.startswith(prefix) else msg
    return best
