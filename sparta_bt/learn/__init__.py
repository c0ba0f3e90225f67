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
from ..files import brief, finite
from .base import EventLearner

GROUP = "sparta_bt.learners"

__all__ = [
    "EventLearner",
    "Learner",
    "available",
    "check_params",
    "create",
    "hyperparameters",
    "learner_class",
    "GROUP",
]


@runtime_checkable
class Learner(Protocol):
    """What the rest of sparta-bt needs of a learner."""

    name: str

    def fit(self, demos, progress=None):
        """Learn a :class:`~sparta_bt.skeleton.TaskSkeleton` from demonstrations; ``progress(1)`` is called per one segmented."""

    def segment(self, demo):
        """The events (:class:`~sparta_bt.events.Event`) this learner finds in one demonstration."""

    def get_params(self) -> dict:
        """The hyperparameters (constructor arguments) and their current values."""


def available() -> list[str]:
    """Names of the installed learner plugins."""
    return sorted(registry.available(GROUP))


def learner_class(name: str):
    """The class of learner plugin ``name`` (a :class:`~sparta_bt.registry.PluginError` if absent)."""
    return registry.load(GROUP, name)


def hyperparameters(name: str) -> dict:
    """Constructor arguments of learner ``name`` and their defaults."""
    sig = inspect.signature(learner_class(name))
    return {k: p.default for k, p in sig.parameters.items() if p.kind in (p.POSITIONAL_OR_KEYWORD, p.KEYWORD_ONLY)}


def create(name: str, **params):
    """An instance of learner ``name``; unknown hyperparameters, values of the wrong type and values
    outside the learner's declared ranges (``PARAM_RANGES``, ``PARAM_CHOICES``) are refused by name."""
    check_params(name, params)
    return learner_class(name)(**params)


def check_params(name: str, params: dict) -> None:
    """A :class:`~sparta_bt.registry.PluginError` naming the first hyperparameter of ``params`` that
    learner ``name`` lacks, or whose value has the wrong type or lies outside its range."""
    cls = learner_class(name)
    sig = inspect.signature(cls)
    known = hyperparameters(name)
    for key, value in params.items():
        if key not in known:
            raise registry.PluginError(f"learner {name!r} has no hyperparameter {key!r} (it has: {', '.join(known)})")
        problem = _value_problem(
            value,
            sig.parameters[key].annotation,
            getattr(cls, "PARAM_RANGES", {}).get(key),
            getattr(cls, "PARAM_CHOICES", {}).get(key),
        )
        if problem:
            raise registry.PluginError(
                f"learner {name!r}, hyperparameter {key!r}: expected {problem}, got {brief(value)}"
            )


def _value_problem(value, annotation, bounds, choices) -> str | None:
    """What ``value`` should have been, or None when it fits the annotation, range and choices."""
    kinds = [k.strip() for k in str(annotation).split("|")] if annotation is not inspect.Parameter.empty else []
    if value is None:
        return None if "None" in kinds or not kinds else "a value, not null"
    if "tuple" in kinds:
        ok = isinstance(value, (list, tuple)) and all(finite(v) for v in value)
        return None if ok else "a list of finite numbers"
    if "bool" in kinds:
        return None if isinstance(value, bool) else "true or false"
    if "int" in kinds and "float" not in kinds:
        if isinstance(value, bool) or not isinstance(value, int):
            return "a whole number" + (f" in {bounds[0]:g}..{bounds[1]:g}" if bounds else "")
    elif "float" in kinds and not finite(value):
        return "a finite number" + (f" in {bounds[0]:g}..{bounds[1]:g}" if bounds else "")
    elif "str" in kinds and not isinstance(value, str):
        return "text" + (f": one of {', '.join(choices)}" if choices else "")
    if bounds and finite(value) and not bounds[0] <= value <= bounds[1]:
        return f"a value in {bounds[0]:g}..{bounds[1]:g}"
    if choices and value not in choices:
        return f"one of {', '.join(choices)}"
    return None
