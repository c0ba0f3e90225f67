"""The SparTa learner: sparse task skeletons from demonstrations (SparTa, Sections III-IV).

    from sparta_bt import demo, learners
    skeleton = learners.create("sparta").fit(demo.load_dir("tasks/toast/demos"))

Pipeline: :mod:`.segmentation` (windowed MVN mutual information, connectivity models,
back-propagation, resting distributions, pruning, G_s and events), :mod:`.matching`
(objects across demonstrations as a k-assignment problem) and :mod:`.extraction`
(activated objects, E^-, candidate matching, entropy scoring, Gaussian goals).
Hyperparameters default to the paper's (Sec. V: alpha_w=8, alpha_Z=3, alpha_MI=0.18,
alpha_e=0.1, alpha_A=0.5); the others are this implementation's and documented where used.
"""
from __future__ import annotations

import os
from concurrent.futures import ThreadPoolExecutor

from .extraction import Extractor
from .matching import match_objects
from .segmentation import SegmentParams, segment

__all__ = ["SpartaLearner", "SegmentParams", "segment", "match_objects"]


class SpartaLearner:
    """Estimator: hyperparameters in the constructor, ``fit(demos)`` returns a TaskSkeleton.

    - ``alpha_w`` window length (frames); ``alpha_Z`` high-MI observations before an edge's
      connectivity model forms; ``alpha_MI`` MI trigger (nats); ``alpha_e`` connectivity
      likelihood below which an edge ends; ``alpha_A`` fraction of demonstrations in which
      an object must be grasped to count as activated.
    - ``alpha_rest`` p-value of the resting distribution below which an object counts as
      moving (pruning); ``positions_only`` segment on positions only (for noisy rotations);
      ``floor_scale`` observation-noise floor as a multiple of the estimated noise variance;
      ``min_edge_std`` smallest spread of a connectivity model (m).
    - ``matching``: k-assignment solver, ``"A"`` (algorithm A) or ``"local"`` (several
      orders plus local search); ``minimize``: reduce world references to the lowest-entropy
      one; ``goal_floor_pos`` / ``goal_floor_rot``: variance floors of goal Gaussians
      (m^2, rad^2); ``rate``: resample demonstrations to this rate (Hz) first, or keep them.
    - ``n_jobs``: demonstrations segmented in parallel threads (numpy releases the GIL in
      its array work); None uses every available core, 1 is serial. Results do not depend on it.
    """

    name = "sparta"

    def __init__(self, alpha_w: int = 8, alpha_Z: int = 3, alpha_MI: float = 0.18, alpha_e: float = 0.1,
                 alpha_A: float = 0.5, alpha_rest: float = 0.01, positions_only: bool = False,
                 floor_scale: float = 10.0, min_edge_std: float = 0.005, matching: str = "A",
                 minimize: bool = False, goal_floor_pos: float = 1e-5, goal_floor_rot: float = 1e-4,
                 rate: float | None = None, n_jobs: int | None = None):
        self.alpha_w = alpha_w
        self.alpha_Z = alpha_Z
        self.alpha_MI = alpha_MI
        self.alpha_e = alpha_e
        self.alpha_A = alpha_A
        self.alpha_rest = alpha_rest
        self.positions_only = positions_only
        self.floor_scale = floor_scale
        self.min_edge_std = min_edge_std
        self.matching = matching
        self.minimize = minimize
        self.goal_floor_pos = goal_floor_pos
        self.goal_floor_rot = goal_floor_rot
        self.rate = rate
        self.n_jobs = n_jobs

    def get_params(self) -> dict:
        return {k: getattr(self, k) for k in (
            "alpha_w", "alpha_Z", "alpha_MI", "alpha_e", "alpha_A", "alpha_rest", "positions_only",
            "floor_scale", "min_edge_std", "matching", "minimize", "goal_floor_pos", "goal_floor_rot", "rate",
            "n_jobs")}

    def _params(self) -> SegmentParams:
        if int(self.alpha_w) < 3:
            raise ValueError(f"alpha_w must be at least 3 frames, got {self.alpha_w}")
        return SegmentParams(alpha_w=int(self.alpha_w), alpha_Z=int(self.alpha_Z), alpha_MI=float(self.alpha_MI),
                             alpha_e=float(self.alpha_e), alpha_rest=float(self.alpha_rest),
                             positions_only=bool(self.positions_only), floor_scale=float(self.floor_scale),
                             min_edge_std=float(self.min_edge_std))

    def _prepare(self, demo):
        return demo.resample(self.rate) if self.rate else demo

    def segmentation(self, demo):
        """The full segmentation of one demonstration (edges, MI, G_s, events)."""
        return segment(self._prepare(demo), self._params())

    def segment(self, demo):
        """The events found in one demonstration."""
        return self.segmentation(demo).events

    def fit(self, demos, progress=None):
        demos = [self._prepare(d) for d in demos]
        if not demos:
            raise ValueError("fit needs at least one demonstration")
        prm = self._params()

        def one(d):
            ev = segment(d, prm).events
            if progress:
                progress(1)
            return ev

        workers = self.n_jobs if self.n_jobs else (os.cpu_count() or 1)
        if workers > 1 and len(demos) > 1:
            with ThreadPoolExecutor(max_workers=min(workers, len(demos))) as pool:
                events = list(pool.map(one, demos))
        else:
            events = [one(d) for d in demos]
        phi = match_objects(demos, method=self.matching)
        ex = Extractor(demos, events, phi, alpha_A=self.alpha_A, minimize=self.minimize,
                       goal_floor=(self.goal_floor_pos, self.goal_floor_rot))
        return ex.run(self.name, self.get_params())
