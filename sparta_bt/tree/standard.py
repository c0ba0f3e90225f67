"""BehaviorTree.CPP v4's standard nodes, on py_trees, with BT.CPP's semantics.

A tree file is BT.CPP XML, so the nodes a BT.CPP user reaches for mean here what they mean
there (BT.CPP 4.x's ``src/controls``, ``src/decorators`` and ``src/actions``):

- controls: ``Sequence`` (resumes its running child, starts again after a failure),
  ``SequenceWithMemory`` (also resumes the child that failed), ``ReactiveSequence`` and
  ``ReactiveFallback`` (tick from the first child every tick), ``Fallback``, ``Parallel``
  (``success_count``, ``failure_count``; negative counts from the number of children),
  ``IfThenElse`` and ``WhileDoElse`` (two or three children);
- decorators: ``Inverter``, ``ForceSuccess``, ``ForceFailure``, ``RetryUntilSuccessful``
  (``num_attempts``), ``Repeat`` (``num_cycles``), ``KeepRunningUntilFailure``, ``Delay``
  (``delay_msec``), ``Timeout`` (``msec``), ``RunOnce`` (``then_skip``);
- leaves: ``AlwaysSuccess``, ``AlwaysFailure``, ``Sleep`` (``msec``), ``Script`` and
  ``ScriptCondition`` (``code``; :mod:`.script`).

Times are the backend's (simulated seconds in simulation), from the context a tree is set up
with (``tree.setup(context=...)``), else the wall clock. Departures, for a tree that must
neither hang nor need a status py_trees lacks: BT.CPP's SKIPPED is SUCCESS here (RunOnce
with ``then_skip``); a retry or repeat that loops without end (``-1``) runs one attempt per
tick instead of looping within the tick.
"""

from __future__ import annotations

import re
import time
from typing import ClassVar

import py_trees
from py_trees.common import Status

from ..files import brief
from .nodes import TypedNode
from .ports import BOOL, Port, PortError, Text, port

DONE = (Status.SUCCESS, Status.FAILURE)


class Integer(Text):
    """A whole number (``-1``: without end), at most seven digits."""

    def __init__(self, lo: int = -1):
        self.lo = lo

    def parse(self, text: str, what: str = "value") -> int:
        """The number, at least :attr:`lo`."""
        if not re.fullmatch(r"-?[0-9]{1,7}", str(text)) or int(text) < self.lo:
            raise PortError(f"{what}: expected a whole number >= {self.lo} (at most 7 digits), got {brief(text)}")
        return int(text)


class Milliseconds(Integer):
    """A duration in whole milliseconds, 0 or more."""

    def __init__(self):
        super().__init__(0)


COUNT = Integer(-(10**6))  # a Parallel's counts (negative: from the number of children)
ATTEMPTS = Integer(-1)
MSEC = Milliseconds()
CODE = Text()


class Standard(TypedNode):
    """A standard node: its ports in ``PORTS`` (as sparta-bt's nodes declare theirs), its clock from the context."""

    PORTS: ClassVar[dict[str, Port]] = {}

    def setup(self, **kwargs):
        """Take the shared context (its backend's clock)."""
        self.context = kwargs.get("context", getattr(self, "context", None))

    def now(self) -> float:
        """Seconds on the backend's clock (simulated time), or the wall clock without a context."""
        ctx = getattr(self, "context", None)
        return ctx.backend.time() if ctx is not None else time.monotonic()


def _run(child: py_trees.behaviour.Behaviour):
    """Tick ``child`` (yielding what its tick yields); returns its status."""
    for node in child.tick():
        yield node
    return child.status


def _started_now(child: py_trees.behaviour.Behaviour, before: Status) -> bool:
    """Whether ``child`` started and finished within this tick (BT.CPP then lets the tree tick again
    before a loop goes on: the next attempt or cycle starts at the next tick)."""
    return before != Status.RUNNING


def _halt(child: py_trees.behaviour.Behaviour) -> None:
    if child.status == Status.RUNNING:
        child.stop(Status.INVALID)


class _Flow(Standard):
    """A control or decorator whose tick is BT.CPP's: :meth:`step` returns the status, ticking children as it goes."""

    def tick(self):
        if self.status != Status.RUNNING:
            self.fresh()
            self.initialise()
        status = yield from self.step()
        if status == Status.RUNNING:
            self.status = Status.RUNNING
        else:
            self.stop(status)
        yield self

    def fresh(self) -> None:
        """Called when the node starts (it was not running)."""

    def step(self):
        """The node's tick: a generator over ticked nodes that returns the node's status."""
        raise NotImplementedError
        yield

    def stop(self, new_status: Status = Status.INVALID) -> None:
        """Halt (``INVALID``) or finish; a halt also resets the node's own state."""
        if new_status == Status.INVALID:
            self.halted()
        super().stop(new_status)

    def halted(self) -> None:
        """Called when the node is halted."""


# ---- controls -----------------------------------------------------------------------------


class Sequence(Standard, py_trees.composites.Sequence):
    """BT.CPP's Sequence: the running child is resumed; after a failure the next tick starts from the first."""

    MODEL_KIND = "Control"

    def __init__(self, name: str, children=None, **kwargs):
        super().__init__(name=name, memory=True, children=children, **kwargs)


class ReactiveSequence(Standard, py_trees.composites.Sequence):
    """Every tick from the first child (a running child is halted when an earlier one fails)."""

    MODEL_KIND = "Control"

    def __init__(self, name: str, children=None, **kwargs):
        super().__init__(name=name, memory=False, children=children, **kwargs)


class Fallback(Standard, py_trees.composites.Selector):
    """BT.CPP's Fallback: children in turn until one succeeds; the running child is resumed."""

    MODEL_KIND = "Control"

    def __init__(self, name: str, children=None, **kwargs):
        super().__init__(name=name, memory=True, children=children, **kwargs)


class ReactiveFallback(Standard, py_trees.composites.Selector):
    """Every tick from the first child; a running child is halted when an earlier one succeeds."""

    MODEL_KIND = "Control"

    def __init__(self, name: str, children=None, **kwargs):
        super().__init__(name=name, memory=False, children=children, **kwargs)


class _Control(_Flow, py_trees.composites.Composite):
    MODEL_KIND = "Control"

    def __init__(self, name: str, children=None, **kwargs):
        super().__init__(name=name, children=children, **kwargs)


class SequenceWithMemory(_Control):
    """A Sequence that also resumes, at the next tick, the child that failed (it starts again only after success)."""

    def __init__(self, name: str, children=None, **kwargs):
        super().__init__(name=name, children=children, **kwargs)
        self.index = 0

    def step(self):
        """One tick, as the class says."""
        while self.index < len(self.children):
            child = self.children[self.index]
            before = child.status
            status = yield from _run(child)
            if status == Status.RUNNING:
                return Status.RUNNING
            if status == Status.FAILURE:
                return Status.FAILURE
            self.index += 1
            if _started_now(child, before) and self.index < len(self.children):
                return Status.RUNNING
        self.index = 0
        return Status.SUCCESS


class Parallel(_Control):
    """Ticks every child not yet done; SUCCESS once ``success_count`` have succeeded, FAILURE once
    ``failure_count`` have failed or success can no longer be reached (negative counts: the number of
    children plus one plus the count, so -1 is all of them); the others are halted then."""

    PORTS = {
        "success_count": port(COUNT, "children that must succeed (-1: all)", "-1"),
        "failure_count": port(COUNT, "children whose failure fails the node (-1: all)", "1"),
    }

    def fresh(self) -> None:
        """Reset the state of a new run."""
        self.done: dict[int, Status] = {}

    def _threshold(self, name: str) -> int:
        k = self.port(name)
        return len(self.children) + k + 1 if k < 0 else k

    def step(self):
        """One tick, as the class says."""
        need_s, need_f = self._threshold("success_count"), self._threshold("failure_count")
        for i, child in enumerate(self.children):
            if i not in self.done:
                status = yield from _run(child)
                if status in DONE:
                    self.done[i] = status
            successes = sum(s == Status.SUCCESS for s in self.done.values())
            failures = sum(s == Status.FAILURE for s in self.done.values())
            if successes >= need_s or (len(self.children) - failures < need_s or failures >= need_f):
                for c in self.children:
                    _halt(c)
                return Status.SUCCESS if successes >= need_s else Status.FAILURE
        return Status.RUNNING


class IfThenElse(_Control):
    """The first child decides: SUCCESS ticks the second, FAILURE the third (or fails); the decision
    stands until the chosen branch finishes."""

    def fresh(self) -> None:
        """Reset the state of a new run."""
        self.branch = 0

    def step(self):
        """One tick, as the class says."""
        if self.branch == 0:
            cond = yield from _run(self.children[0])
            if cond == Status.RUNNING:
                return Status.RUNNING
            if cond == Status.FAILURE and len(self.children) < 3:
                return Status.FAILURE
            self.branch = 1 if cond == Status.SUCCESS else 2
        status = yield from _run(self.children[self.branch])
        if status != Status.RUNNING:
            self.branch = 0
        return status

    def halted(self) -> None:
        """Forget the branch under way."""
        self.branch = 0


class WhileDoElse(_Control):
    """The first child is ticked every tick: while it succeeds the second runs, else the third (or FAILURE);
    the other branch is halted when the condition changes."""

    def step(self):
        """One tick, as the class says."""
        cond = yield from _run(self.children[0])
        if cond == Status.RUNNING:
            return Status.RUNNING
        if cond == Status.SUCCESS:
            if len(self.children) == 3:
                _halt(self.children[2])
            return (yield from _run(self.children[1]))
        if len(self.children) == 3:
            _halt(self.children[1])
            return (yield from _run(self.children[2]))
        return Status.FAILURE


# ---- decorators ---------------------------------------------------------------------------


class _Decorator(_Flow, py_trees.decorators.Decorator):
    MODEL_KIND = "Decorator"

    def __init__(self, name: str, child, **kwargs):
        super().__init__(name=name, child=child, **kwargs)

    def update(self) -> Status:
        """Unused: the tick is :meth:`step`'s."""
        return self.status


class Inverter(_Decorator):
    """SUCCESS for FAILURE and FAILURE for SUCCESS."""

    def step(self):
        """One tick, as the class says."""
        status = yield from _run(self.decorated)
        return {Status.SUCCESS: Status.FAILURE, Status.FAILURE: Status.SUCCESS}.get(status, status)


class ForceSuccess(_Decorator):
    """SUCCESS when the child finishes, whatever it returned."""

    def step(self):
        """One tick, as the class says."""
        status = yield from _run(self.decorated)
        return Status.SUCCESS if status in DONE else status


class ForceFailure(_Decorator):
    """FAILURE when the child finishes, whatever it returned."""

    def step(self):
        """One tick, as the class says."""
        status = yield from _run(self.decorated)
        return Status.FAILURE if status in DONE else status


class RetryUntilSuccessful(_Decorator):
    """Tick the child again after a failure, within the same tick, up to ``num_attempts`` attempts."""

    PORTS = {"num_attempts": port(ATTEMPTS, "attempts (-1: without end)")}

    def fresh(self) -> None:
        """Reset the state of a new run."""
        self.tries = 0

    def step(self):
        """One tick, as the class says (``num_attempts`` read every tick, as BT.CPP's RetryNode reads it)."""
        limit = self.port("num_attempts")
        while limit < 0 or self.tries < limit:
            before = self.decorated.status
            status = yield from _run(self.decorated)
            if status != Status.FAILURE:
                if status == Status.SUCCESS:
                    self.tries = 0
                return status
            self.tries += 1
            if (limit < 0 or self.tries < limit) and (_started_now(self.decorated, before) or limit < 0):
                return Status.RUNNING  # the next attempt at the next tick (an endless retry never hangs a tick)
        self.tries = 0
        return Status.FAILURE


class Repeat(_Decorator):
    """Tick the child again after a success, within the same tick, ``num_cycles`` times; FAILURE at once."""

    PORTS = {"num_cycles": port(ATTEMPTS, "repetitions (-1: without end)")}

    def fresh(self) -> None:
        """Reset the state of a new run."""
        self.count = 0

    def step(self):
        """One tick, as the class says."""
        limit = self.port("num_cycles")
        while limit < 0 or self.count < limit:
            before = self.decorated.status
            status = yield from _run(self.decorated)
            if status != Status.SUCCESS:
                if status == Status.FAILURE:
                    self.count = 0
                return status
            self.count += 1
            if (limit < 0 or self.count < limit) and (_started_now(self.decorated, before) or limit < 0):
                return Status.RUNNING
        self.count = 0
        return Status.SUCCESS


class KeepRunningUntilFailure(_Decorator):
    """RUNNING while the child succeeds (it starts again), FAILURE when it fails."""

    def step(self):
        """One tick, as the class says."""
        status = yield from _run(self.decorated)
        return Status.FAILURE if status == Status.FAILURE else Status.RUNNING


class Delay(_Decorator):
    """Wait ``delay_msec`` before ticking the child (RUNNING meanwhile)."""

    PORTS = {"delay_msec": port(MSEC, "milliseconds before the child is ticked")}

    def fresh(self) -> None:
        """Reset the state of a new run."""
        self.until = self.now() + self.port("delay_msec") / 1000.0

    def step(self):
        """One tick, as the class says."""
        if self.now() < self.until:
            return Status.RUNNING
        return (yield from _run(self.decorated))


class Timeout(_Decorator):
    """FAILURE, the child halted, if it is still running ``msec`` after this node started."""

    PORTS = {"msec": port(MSEC, "milliseconds the child may run")}

    def fresh(self) -> None:
        """Reset the state of a new run."""
        self.msec = self.port("msec")
        self.until = self.now() + self.msec / 1000.0 if self.msec > 0 else None

    def step(self):
        """One tick, as the class says."""
        if self.until is not None and self.now() >= self.until and self.decorated.status == Status.RUNNING:
            _halt(self.decorated)
            self.feedback_message = f"{self.name}: its child ran past {self.msec} ms"
            return Status.FAILURE
        return (yield from _run(self.decorated))


class RunOnce(_Decorator):
    """Run the child once to its end; afterwards SUCCESS without ticking it (``then_skip``), or what it returned."""

    PORTS = {"then_skip": port(BOOL, "after the first run, skip (SUCCESS) instead of repeating its status", "true")}

    def __init__(self, name: str, child, **kwargs):
        super().__init__(name=name, child=child, **kwargs)
        self.result: Status | None = None

    def step(self):
        """One tick, as the class says."""
        if self.result is not None:
            return Status.SUCCESS if self.port("then_skip") else self.result
        status = yield from _run(self.decorated)
        if status in DONE:
            self.result = status
        return status


# ---- leaves -------------------------------------------------------------------------------


class _Leaf(Standard, py_trees.behaviour.Behaviour):
    def __init__(self, name: str, **kwargs):
        super().__init__(name=name, **kwargs)


class AlwaysSuccess(_Leaf):
    """SUCCESS."""

    def update(self) -> Status:
        """SUCCESS."""
        return Status.SUCCESS


class AlwaysFailure(_Leaf):
    """FAILURE."""

    def update(self) -> Status:
        """FAILURE."""
        return Status.FAILURE


class Sleep(_Leaf):
    """RUNNING for ``msec``, then SUCCESS."""

    PORTS = {"msec": port(MSEC, "milliseconds")}

    def initialise(self) -> None:
        """Start the wait."""
        self.until = self.now() + self.port("msec") / 1000.0

    def update(self) -> Status:
        """SUCCESS once the time is up."""
        return Status.SUCCESS if self.now() >= self.until else Status.RUNNING


class Script(_Leaf):
    """Run ``code`` (assignments to blackboard entries, :mod:`.script`); SUCCESS."""

    PORTS = {"code": port(CODE, "assignments, e.g. tries := tries + 1; ok := tries < 3")}

    def update(self) -> Status:
        """Run the code; FAILURE (with the reason) if it cannot run."""
        from . import script

        try:
            script.run(self.port("code"))
        except script.ScriptError as exc:
            self.feedback_message = f"{self.name}: {exc}"
            return Status.FAILURE
        return Status.SUCCESS


class ScriptCondition(_Leaf):
    """SUCCESS if ``code`` (:mod:`.script`) is true, else FAILURE."""

    MODEL_KIND = "Condition"
    PORTS = {"code": port(CODE, "an expression, e.g. tries < 3 && ok")}

    def update(self) -> Status:
        """The truth of the expression."""
        from . import script

        try:
            return Status.SUCCESS if script.run(self.port("code")) else Status.FAILURE
        except script.ScriptError as exc:
            self.feedback_message = f"{self.name}: {exc}"
            return Status.FAILURE


STANDARD: dict[str, type] = {
    cls.__name__: cls
    for cls in (
        Sequence,
        SequenceWithMemory,
        ReactiveSequence,
        Fallback,
        ReactiveFallback,
        Parallel,
        IfThenElse,
        WhileDoElse,
        Inverter,
        ForceSuccess,
        ForceFailure,
        RetryUntilSuccessful,
        Repeat,
        KeepRunningUntilFailure,
        Delay,
        Timeout,
        RunOnce,
        AlwaysSuccess,
        AlwaysFailure,
        Sleep,
        Script,
        ScriptCondition,
    )
}
CHILDREN = {"IfThenElse": (2, 3), "WhileDoElse": (2, 3)}  # besides: decorators one, leaves none
