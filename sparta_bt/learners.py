"""The Learner protocol and the registry of learner plugins (group ``sparta_bt.learners``).

A learner follows the scikit-learn estimator pattern: hyperparameters are constructor
arguments with the method's defaults, ``fit(demos)`` returns a :class:`TaskSkeleton`, and
``segment(demo)`` returns the events it finds in one demonstration (for evaluation).

    from sparta_bt import learners
    learner = learners.create("sparta", alpha_MI=0.2)
    skeleton = learner.fit(demos)
"""
from __future__ import annotations

import inspect
from typing import Protocol, runtime_checkable

from . import registry

GROUP = "sparta_bt.learners"


@runtime_checkable
class Learner(Protocol):
    name: str

    def fit(self, demos, progress=None): ...

    def segment(self, demo): ...

    def get_params(self) -> dict: ...


def available() -> list[str]:
    return sorted(registry.available(GROUP))


def learner_class(name: str):
    return registry.load(GROUP, name)


def hyperparameters(name: str) -> dict:
    """Constructor arguments of learner ``name`` and their defaults."""
    sig = inspect.signature(learner_class(name))
    return {k: p.default for k, p in sig.parameters.items()
            if p.kind in (p.POSITIONAL_OR_KEYWORD, p.KEYWORD_ONLY)}


def create(name: str, **params):
    """An instance of learner ``name``; unknown hyperparameters are refused by name."""
    cls = learner_class(name)
    known = hyperparameters(name)
    unknown = [k for k in params if k not in known]
    if unknown:
        raise registry.PluginError(
            f"learner {name!r} has no hyperparameter {unknown[0]!r} (it has: {', '.join(known)})")
    return cls(**params)
