"""Learning task skeletons from demonstrations: the Learner protocol, the shared pipeline, plugins.

A learner follows the scikit-learn estimator pattern: hyperparameters are constructor
arguments with the method's defaults, ``get_params()`` reads them back from the signature,
``fit(demos)`` returns a :class:`~sparta_bt.skeleton.TaskSkeleton` and ``segment(demo)``
returns the events it finds in one demonstration (for evaluation).

    from sparta_bt import learn
    learner = learn.create("sparta", alpha_MI=0.2)
    skeleton = learner.fit(demos)
    print(skeleton.report)           # which demonstrations were used, which set aside and why

Most learners share everything but segmentation: :class:`EventLearner` (:mod:`.base`) is
``fit = segment -> match -> extract``, built from :mod:`.graphs` (edges -> G_t -> G_s ->
events), :mod:`.matching` (objects across demonstrations, k-assignment) and
:mod:`.extraction` (consensus template, activated objects, candidate scoring, goals,
partial order). A plugin (entry-point group ``sparta_bt.learners``) implements only
``edges(demo)``.
"""
from __future__ import annotations

import inspect
from typing import Protocol, runtime_checkable

from .. import registry
from .base import EventLearner

GROUP = "sparta_bt.learners"

__all__ = ["EventLearner", "Learner", "available", "create", "hyperparameters", "learner_class", "GROUP"]


@runtime_checkable
class Learner(Protocol):
    """What the rest of sparta-bt needs of a learner."""

    name: str

    def fit(self, demos, progress=None): ...

    def segment(self, demo): ...

    def get_params(self) -> dict: ...


def available() -> list[str]:
    """Names of the installed learner plugins."""
    return sorted(registry.available(GROUP))


def learner_class(name: str):
    """The class of learner plugin ``name`` (a :class:`~sparta_bt.registry.PluginError` if absent)."""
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
