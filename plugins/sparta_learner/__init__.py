"""The SparTa learner: sparse task skeletons from demonstrations (SparTa, Sections III-IV).

    from sparta_bt import demo, learn
    skeleton = learn.create("sparta").fit(demo.load_dir("tasks/toast/demos"))

This plugin is SparTa's segmentation: :mod:`.mi` (windowed MVN mutual information with an
observation-noise floor) and :mod:`.segmentation` (connectivity models, back-propagation,
resting distributions, pruning, hands joined only through what they hold). Matching and
extraction are the shared :class:`sparta_bt.learn.EventLearner` pipeline.
Hyperparameters default to the paper's (Sec. V: alpha_w=8, alpha_Z=3, alpha_MI=0.18,
alpha_e=0.1, alpha_A=0.5); the others are this implementation's and documented where used.
"""

from __future__ import annotations

from sparta_bt.learn import EventLearner
from sparta_bt.learn.clean import mask_glitches

from .segmentation import SegmentParams, segment

__all__ = ["SpartaLearner", "SegmentParams", "segment"]


class SpartaLearner(EventLearner):
    """Estimator: hyperparameters in the constructor, ``fit(demos)`` returns a TaskSkeleton.

    - ``alpha_w`` window length (frames); ``alpha_Z`` high-MI observations before an edge's
      connectivity model forms; ``alpha_MI`` MI trigger (nats); ``alpha_e`` connectivity
      likelihood below which an edge ends; ``alpha_A`` fraction of demonstrations in which
      an object must be grasped to count as activated (and a step must be seen).
    - ``alpha_rest`` p-value of the resting distribution below which an object counts as
      moving (pruning); ``positions_only`` segment on positions only (for noisy rotations);
      ``floor_scale`` observation-noise floor as a multiple of the estimated noise variance;
      ``min_edge_std`` smallest spread of a connectivity model (m); ``glitch_scale``
      tracking glitches (positions this many noise levels off a quadratic through their
      neighbours, not explained by the motion's curvature, and jumping back) are treated as unseen frames (0 turns it off).
    - the shared ones of :class:`~sparta_bt.learn.EventLearner`: ``matching``, ``minimize``,
      ``goal_floor_pos`` / ``goal_floor_rot``, ``rate``, ``n_jobs``, ``waypoints``, ``dwell``, and ``max_rate``,
      30 Hz here: alpha_w counts frames, which the paper's recordings took at 20-30 Hz; a recording at 240 Hz
      would put 33 ms of motion in a window, often less than the noise floor (no edges at all), so what was
      recorded faster is resampled to 30 Hz first.
    """

    name = "sparta"

    PARAM_DOCS = {
        **EventLearner.PARAM_DOCS,
        "alpha_w": ("window of the windowed-Gaussian MI (the paper's alpha_w)", "frames"),
        "alpha_Z": ("high-MI observations before an edge's connectivity model forms (alpha_Z)", "observations"),
        "alpha_MI": ("MI that triggers an edge (alpha_MI)", "nats"),
        "alpha_e": ("connectivity likelihood below which an edge ends (alpha_e)", "likelihood"),
        "alpha_rest": ("p-value of the resting distribution below which an object counts as moving", "p-value"),
        "positions_only": ("segment on positions only (for recordings with noisy rotations)", "true/false"),
        "floor_scale": (
            "the MI's observation-noise floor, as a multiple of the estimated noise variance",
            "x variance",
        ),
        "min_edge_std": ("smallest spread of a connectivity model", "m"),
        "glitch_scale": (
            "positions this many noise levels off their neighbours are unseen frames (0: off)",
            "noise levels",
        ),
    }
    PARAM_RANGES = {
        **EventLearner.PARAM_RANGES,
        "alpha_w": (3, 100000),
        "alpha_Z": (1, 100000),
        "alpha_MI": (0.0, 1e6),
        "alpha_e": (0.0, 1.0),
        "alpha_rest": (0.0, 1.0),
        "floor_scale": (0.0, 1e6),
        "min_edge_std": (0.0, 1.0),
        "glitch_scale": (0.0, 1e6),
    }

    def __init__(
        self,
        alpha_w: int = 8,
        alpha_Z: int = 3,
        alpha_MI: float = 0.18,
        alpha_e: float = 0.1,
        alpha_A: float = 0.5,
        alpha_rest: float = 0.01,
        positions_only: bool = False,
        floor_scale: float = 10.0,
        min_edge_std: float = 0.005,
        glitch_scale: float = 5.0,
        matching: str = "A",
        minimize: bool = False,
        goal_floor_pos: float = 1e-5,
        goal_floor_rot: float = 1e-4,
        rate: float | None = None,
        n_jobs: int | None = None,
        waypoints: bool = True,
        dwell: float = 0.4,
        max_rate: float | None = 30.0,
    ):
        super().__init__(
            alpha_A=alpha_A,
            matching=matching,
            minimize=minimize,
            goal_floor_pos=goal_floor_pos,
            goal_floor_rot=goal_floor_rot,
            rate=rate,
            n_jobs=n_jobs,
            waypoints=waypoints,
            dwell=dwell,
            max_rate=max_rate,
        )
        self.alpha_w = alpha_w
        self.alpha_Z = alpha_Z
        self.alpha_MI = alpha_MI
        self.alpha_e = alpha_e
        self.alpha_rest = alpha_rest
        self.positions_only = positions_only
        self.floor_scale = floor_scale
        self.min_edge_std = min_edge_std
        self.glitch_scale = glitch_scale

    def _params(self) -> SegmentParams:
        if int(self.alpha_w) < 3:
            raise ValueError(f"alpha_w must be at least 3 frames, got {self.alpha_w}")
        return SegmentParams(
            alpha_w=int(self.alpha_w),
            alpha_Z=int(self.alpha_Z),
            alpha_MI=float(self.alpha_MI),
            alpha_e=float(self.alpha_e),
            alpha_rest=float(self.alpha_rest),
            positions_only=bool(self.positions_only),
            floor_scale=float(self.floor_scale),
            min_edge_std=float(self.min_edge_std),
        )

    def prepare(self, demo):
        """The demonstration as segmentation sees it: resampled (``rate``), glitch frames hidden (``glitch_scale``)."""
        demo = super().prepare(demo)
        return mask_glitches(demo, float(self.glitch_scale)) if self.glitch_scale else demo

    def segmentation(self, demo):
        """The full segmentation of one demonstration (edges, MI, G_s, events)."""
        return segment(self.prepare(demo), self._params())

    def edges(self, demo):
        """The connectivity edges of an already prepared demonstration (steps 2-6 of :mod:`.segmentation`)."""
        return segment(demo, self._params()).edges

    def events(self, demo):
        """The Add / Merge / Split events of an already prepared demonstration."""
        return segment(demo, self._params()).events
