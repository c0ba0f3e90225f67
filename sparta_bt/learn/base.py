"""EventLearner: the pipeline every event-based learner shares (SparTa IV-B to IV-D).

``fit(demos)`` = prepare each demonstration (optional resampling, the plugin's own
cleaning) -> segment it into events (the plugin's part) -> match objects across the
demonstrations (k-assignment on features, :mod:`.matching`) -> extract the skeleton
(consensus template, activated objects, candidate scoring, goals, partial order,
:mod:`.extraction`). A plugin subclasses :class:`EventLearner`, declares its own
hyperparameters in its constructor (with the shared ones below) and implements
``edges(demo)`` (or ``events(demo)``):

    class MyLearner(EventLearner):
        name = "mine"
        def __init__(self, threshold: float = 0.3, alpha_A: float = 0.5, matching: str = "A"):
            super().__init__(alpha_A=alpha_A, matching=matching)
            self.threshold = threshold
        def edges(self, demo):
            return [...]            # objects with i, j, start, end

Shared hyperparameters: ``alpha_A`` (fraction of demonstrations that must show a step),
``matching`` (k-assignment solver), ``minimize`` (keep only the lowest-entropy world
reference), ``goal_floor_pos`` / ``goal_floor_rot`` (variance floors of the goals),
``rate`` (resample to this rate first), ``max_rate`` (resample only what was recorded
faster, to it; a window of frames then spans the same time at any recording rate), ``n_jobs`` (demonstrations segmented in parallel
threads; None uses every core; results do not depend on it), ``waypoints`` (find the
places where a held object dwells, beyond the paper; :mod:`.extraction`, 7) and ``dwell``
(the shortest dwell, seconds).
"""

from __future__ import annotations

import dataclasses
import inspect
import os
from concurrent.futures import ThreadPoolExecutor

import numpy as np

from .extraction import fit_skeleton
from .graphs import graph_events


class EventLearner:
    """Base class of learners whose segmentation yields Add / Merge / Split events."""

    name = "event-learner"

    PARAM_RANGES = {
        "alpha_A": (0.0, 1.0),
        "goal_floor_pos": (1e-12, 1.0),
        "goal_floor_rot": (1e-12, 10.0),
        "rate": (1e-3, 1e4),
        "max_rate": (1e-3, 1e4),
        "n_jobs": (1, 1024),
        "dwell": (0.01, 60.0),
    }
    PARAM_CHOICES = {"matching": ("A", "local", "exact")}
    PARAM_DOCS = {  # name -> (what it means, unit): ``sparta-bt learners`` prints them
        "alpha_A": ("fraction of demonstrations in which a step must be seen (an object grasped)", "fraction"),
        "matching": ("the k-assignment solver that matches objects across demonstrations", "A, local or exact"),
        "minimize": ("keep only the lowest-entropy reference of each goal", "true/false"),
        "goal_floor_pos": ("variance floor of a goal's position spread", "m^2"),
        "goal_floor_rot": ("variance floor of a goal's rotation spread", "rad^2"),
        "rate": ("resample every demonstration to this rate first (none: as recorded)", "Hz"),
        "max_rate": ("resample a demonstration recorded faster than this to it (none: never; rate overrides)", "Hz"),
        "n_jobs": ("demonstrations segmented in parallel threads (none: every core; results do not change)", "threads"),
        "waypoints": ("find where a held object dwells on its way (a waypoint step, beyond the paper)", "true/false"),
        "dwell": ("the shortest dwell that makes a waypoint", "s"),
    }

    def __init__(
        self,
        alpha_A: float = 0.5,
        matching: str = "A",
        minimize: bool = False,
        goal_floor_pos: float = 1e-5,
        goal_floor_rot: float = 1e-4,
        rate: float | None = None,
        n_jobs: int | None = None,
        waypoints: bool = True,
        dwell: float = 0.4,
        max_rate: float | None = None,
    ):
        self.alpha_A = alpha_A
        self.matching = matching
        self.minimize = minimize
        self.goal_floor_pos = goal_floor_pos
        self.goal_floor_rot = goal_floor_rot
        self.rate = rate
        self.max_rate = max_rate
        self.n_jobs = n_jobs
        self.waypoints = waypoints
        self.dwell = dwell

    # -- hyperparameters ------------------------------------------------------------------------
    @classmethod
    def _param_names(cls) -> list[str]:
        sig = inspect.signature(cls.__init__)
        return [
            k for k, p in sig.parameters.items() if k != "self" and p.kind in (p.POSITIONAL_OR_KEYWORD, p.KEYWORD_ONLY)
        ]

    def get_params(self) -> dict:
        """The constructor's arguments and their current values (scikit-learn style)."""
        return {k: getattr(self, k) for k in self._param_names()}

    def set_params(self, **params) -> "EventLearner":
        """Change hyperparameters by name; unknown names are refused."""
        known = set(self._param_names())
        for k, v in params.items():
            if k not in known:
                raise ValueError(f"{self.name}: no hyperparameter {k!r} (it has: {', '.join(sorted(known))})")
            setattr(self, k, v)
        return self

    # -- the plugin's part ------------------------------------------------------------------------
    def prepare(self, demo):
        """The demonstration as segmentation sees it: resampled to ``rate`` when one is set, else to ``max_rate``
        when it was recorded faster (its median frame interval shorter by more than 2%)."""
        if self.rate:
            return demo.resample(self.rate)
        if self.max_rate and demo.rate > 1.02 * self.max_rate:
            return demo.resample(self.max_rate)
        return demo

    def edges(self, demo) -> list:
        """Object pairs connected over frame spans (objects with ``i, j, start, end``)."""
        raise NotImplementedError(f"{type(self).__name__} must implement edges(demo) or events(demo)")

    def events(self, demo) -> list:
        """The events of an already prepared demonstration."""
        return graph_events(demo, self.edges(demo))[1]

    def segment(self, demo) -> list:
        """The events this learner finds in one demonstration, their ``frame`` and ``t`` those of ``demo``'s
        frame nearest the event (a resampled demonstration has frames of its own)."""
        prepared = self.prepare(demo)
        events = self.events(prepared)
        if prepared.t is demo.t or (len(prepared.t) == len(demo.t) and np.array_equal(prepared.t, demo.t)):
            return events
        out = []
        for e in events:
            t = prepared.t[e.frame] if e.frame is not None else e.t
            if t is None:
                out.append(e)
                continue
            k = int(np.clip(np.searchsorted(demo.t, t), 1, len(demo.t) - 1))
            k -= int(t - demo.t[k - 1] <= demo.t[k] - t)  # the nearer of the two frames around t
            out.append(dataclasses.replace(e, frame=k, t=float(demo.t[k])))
        return out

    # -- the shared pipeline ------------------------------------------------------------------------
    def fit(self, demos, progress=None):
        """Learn a :class:`~sparta_bt.skeleton.TaskSkeleton` from demonstrations.

        The skeleton's ``report`` says which demonstrations were used and which were set
        aside (their events disagree with the consensus of the others), and why.
        """
        demos = list(demos)
        if not demos:
            raise ValueError("fit needs at least one demonstration")

        def one(d):
            d = self.prepare(d)  # per demonstration, in the workers too
            ev = self.events(d)
            if progress:
                progress(1)
            return d, ev

        workers = self.n_jobs if self.n_jobs else (os.cpu_count() or 1)
        if workers > 1 and len(demos) > 1:
            with ThreadPoolExecutor(max_workers=min(workers, len(demos))) as pool:
                done = list(pool.map(one, demos))
        else:
            done = [one(d) for d in demos]
        demos, events = [d for d, _ in done], [ev for _, ev in done]
        return fit_skeleton(
            demos,
            events,
            alpha_A=self.alpha_A,
            matching=self.matching,
            minimize=self.minimize,
            goal_floor=(self.goal_floor_pos, self.goal_floor_rot),
            learner=self.name,
            hyperparameters=self.get_params(),
            waypoints=self.waypoints,
            dwell=self.dwell,
        )
