"""The baseline learner after Merlo et al. (2025), as the SparTa paper describes it (Sec. II, V-A).

Segmentation by histogram mutual information of *motion* and distance thresholds:

- Motion signal: each object's speed (m/s, finite differences of its positions over
  consecutive visible frames), quantised into ``len(speed_bins) + 1`` bins with the fixed
  edges ``speed_bins`` (m/s). *Choice:* the description names motion MI with histograms but
  not the signal or the quantisation; speed with five bins from "resting" to "fast" is the
  simplest signal that does not depend on the frame of reference.
- MI over a sliding window of ``window`` observations (40, as recommended) from the joint
  histogram of the two quantised signals, where both objects are visible in the whole
  window (plug-in estimate, in nats).
- A manipulator and an object interact while that MI is at least ``mi_threshold`` *and*
  their distance is below ``manipulator_distance``; two objects interact while their MI is
  at least ``mi_threshold`` and their distance is below ``object_distance``. So an object
  counts as manipulated only while it moves with a hand: the manipulation ends when the
  object stops moving, whether or not the hand lets go (the property the SparTa paper
  blames for the baseline's lower EDS). *Choice:* defaults 0.25 nats, 0.20 m and 0.12 m,
  set for hand-sized grasp offsets and tabletop objects; a task file can change them under
  ``learner: {name: merlo, params: {...}}``.
- Interactions shorter than ``min_frames`` are dropped (*choice*: 3 frames, against
  single-frame flicker). The window's MI is assigned to its centre frame.

From the interaction edges, G_t, G_s and Add / Merge / Split events, object matching and
skeleton extraction are the shared :class:`sparta_bt.learn.EventLearner` pipeline, the same
as the SparTa learner's, so that only the segmentation differs between the two learners.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.lib.stride_tricks import sliding_window_view

from sparta_bt.learn import EventLearner

__all__ = ["MerloLearner", "histogram_mi"]


@dataclass
class Interaction:
    i: int
    j: int
    start: int
    end: int


def quantised_speed(demo, bins) -> tuple[np.ndarray, np.ndarray]:
    """Speed codes ``(T, O)`` in 0..len(bins) and their validity (both frames visible)."""
    pos = np.where(demo.visible[..., None], demo.poses[..., :3, 3], 0.0)
    T, O = demo.visible.shape
    speed = np.zeros((T, O))
    ok = np.zeros((T, O), bool)
    if T > 1:
        dt = np.diff(demo.t)[:, None]
        speed[1:] = np.linalg.norm(np.diff(pos, axis=0), axis=-1) / dt
        ok[1:] = demo.visible[1:] & demo.visible[:-1]
    return np.digitize(speed, bins), ok


def histogram_mi(a: np.ndarray, b: np.ndarray, ok: np.ndarray, n_bins: int, window: int) -> np.ndarray:
    """Plug-in MI ``(T,)`` of two code sequences over sliding windows (at the window centre)."""
    T = len(a)
    out = np.zeros(T)
    if T < window:
        return out
    joint = a * n_bins + b
    onehot = np.zeros((T + 1, n_bins * n_bins))
    onehot[np.arange(1, T + 1), joint] = 1.0
    counts = np.cumsum(onehot, axis=0)
    win = counts[window:] - counts[:-window]  # (T - w + 1, B*B)
    pxy = win.reshape(-1, n_bins, n_bins) / window
    px, py = pxy.sum(axis=2), pxy.sum(axis=1)
    with np.errstate(divide="ignore", invalid="ignore"):
        terms = np.where(pxy > 0, pxy * np.log(pxy / (px[:, :, None] * py[:, None, :])), 0.0)
    mi = terms.sum(axis=(1, 2))
    full = sliding_window_view(ok, window).all(axis=-1)
    centre = np.arange(len(mi)) + window // 2
    out[centre] = np.where(full, mi, 0.0)
    return out


class MerloLearner(EventLearner):
    """Estimator: hyperparameters in the constructor, ``fit(demos)`` returns a TaskSkeleton."""

    name = "merlo"

    PARAM_RANGES = {
        **EventLearner.PARAM_RANGES,
        "window": (2, 100000),
        "mi_threshold": (0.0, 1e6),
        "manipulator_distance": (0.0, 100.0),
        "object_distance": (0.0, 100.0),
        "min_frames": (1, 100000),
    }

    PARAM_DOCS = {
        **EventLearner.PARAM_DOCS,
        "window": ("observations in the sliding window of the histogram MI", "frames"),
        "mi_threshold": ("motion MI from which two things interact", "nats"),
        "manipulator_distance": ("a hand interacts with an object only nearer than this", "m"),
        "object_distance": ("two objects interact only nearer than this", "m"),
        "speed_bins": ("edges of the speed quantisation", "m/s"),
        "min_frames": ("interactions shorter than this are dropped", "frames"),
    }

    def __init__(
        self,
        window: int = 40,
        mi_threshold: float = 0.25,
        manipulator_distance: float = 0.20,
        object_distance: float = 0.12,
        speed_bins: tuple = (0.01, 0.05, 0.15, 0.4),
        min_frames: int = 3,
        alpha_A: float = 0.5,
        matching: str = "A",
        minimize: bool = False,
    ):
        super().__init__(alpha_A=alpha_A, matching=matching, minimize=minimize)
        self.window = window
        self.mi_threshold = mi_threshold
        self.manipulator_distance = manipulator_distance
        self.object_distance = object_distance
        self.speed_bins = tuple(speed_bins)
        self.min_frames = min_frames

    def interactions(self, demo) -> list[Interaction]:
        """The object pairs whose motion MI and distance say they interact, with their frame spans.

        One :class:`Interaction` per run of at least ``min_frames`` frames in which the
        pair's windowed speed MI is at least ``mi_threshold`` (nats) and their distance is
        below ``manipulator_distance`` (m; with a hand) or ``object_distance`` (m; two
        objects); pairs of two manipulators are never tested.
        """
        if int(self.window) < 2:
            raise ValueError(f"window must be at least 2 observations, got {self.window}")
        codes, ok = quantised_speed(demo, np.asarray(self.speed_bins, float))
        B = len(self.speed_bins) + 1
        manip = np.asarray(demo.manipulator)
        T, O = demo.visible.shape
        out = []
        for i in range(O):
            for j in range(i + 1, O):
                if manip[i] and manip[j]:
                    continue
                mi = histogram_mi(codes[:, i], codes[:, j], ok[:, i] & ok[:, j], B, int(self.window))
                both = demo.visible[:, i] & demo.visible[:, j]
                dist = np.where(
                    both, np.linalg.norm(demo.poses[:, i, :3, 3] - demo.poses[:, j, :3, 3], axis=-1), np.inf
                )
                limit = self.manipulator_distance if (manip[i] or manip[j]) else self.object_distance
                on = (mi >= self.mi_threshold) & (dist < limit)
                m = np.concatenate([[False], on, [False]]).astype(np.int8)
                d = np.diff(m)
                for a, b in zip(np.flatnonzero(d == 1), np.flatnonzero(d == -1)):
                    if b - a >= self.min_frames:
                        out.append(Interaction(i, j, int(a), int(b - 1)))
        return out

    def edges(self, demo) -> list[Interaction]:
        """The segmentation's edges for the shared pipeline: :meth:`interactions`."""
        return self.interactions(demo)
