"""Events: the topological changes of manipulation graphs (SparTa Sec. IV-B).

One type serves both the labels of a demonstration (its ``events.yaml`` sidecar) and what
a learner's segmentation emits, so metrics compare like with like:

- ``add``: the non-manipulator ``objects`` join the graph of manipulator ``to`` (a grasp),
  or the world graph when ``to == "world"`` (a release);
- ``merge``: the graphs of two ``manipulators`` become connected;
- ``split``: a connected graph of two ``manipulators`` falls apart into two.

A learner may fill the optional fields: ``t`` (seconds), ``frame`` (index into the
demonstration's time grid) and ``graph`` (every member of the receiving graph after the
event, which skeleton extraction needs). Labels say nothing about ``graph``.
"""

from __future__ import annotations

from dataclasses import dataclass, field

EVENT_TYPES = ("add", "merge", "split")
WORLD = "world"


@dataclass(frozen=True)
class Event:
    """A labelled or detected event: an Add, a Merge or a Split (see the module docstring).

    An Add moves ``objects`` into graph ``to`` (a manipulator, or ``"world"``); a Merge or
    Split joins or separates the graphs of two ``manipulators``. ``t`` (s) and ``frame`` say
    when, where known; ``graph`` is the receiving graph's members (not compared).
    """

    type: str
    objects: frozenset[str] = frozenset()
    to: str | None = None
    manipulators: frozenset[str] = frozenset()
    t: float | None = None
    frame: int | None = None
    graph: frozenset[str] = field(default=frozenset(), compare=False)

    def __post_init__(self):
        if self.type not in EVENT_TYPES:
            raise ValueError(f"event type {self.type!r}: expected one of {', '.join(EVENT_TYPES)}")
        object.__setattr__(self, "objects", frozenset(self.objects))
        object.__setattr__(self, "manipulators", frozenset(self.manipulators))
        object.__setattr__(self, "graph", frozenset(self.graph))
        if self.type == "add":
            if not self.objects or not self.to:
                raise ValueError("an add event needs 'objects' and 'to'")
        elif len(self.manipulators) != 2:
            raise ValueError(f"a {self.type} event needs exactly two 'manipulators'")

    def key(self) -> tuple:
        """What two events must share to be the same event (time and graph aside)."""
        if self.type == "add":
            return ("add", self.objects, self.to)
        return (self.type, self.manipulators)

    def to_dict(self) -> dict:
        """The event's YAML / JSON form: type, objects and ``to`` or manipulators, and ``t`` if known."""
        d: dict = {"type": self.type}
        if self.type == "add":
            d["objects"] = sorted(self.objects)
            d["to"] = self.to
        else:
            d["manipulators"] = sorted(self.manipulators)
        if self.t is not None:
            d["t"] = round(float(self.t), 6)
        return d

    def __str__(self) -> str:
        when = f" @ {self.t:.2f}s" if self.t is not None else ""
        if self.type == "add":
            return f"add({', '.join(sorted(self.objects))} -> {self.to}){when}"
        return f"{self.type}({', '.join(sorted(self.manipulators))}){when}"
