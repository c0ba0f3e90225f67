"""Tracking glitches treated as unseen frames, before segmentation.

Real trackers jump: a single frame (sometimes two) lands centimetres away and the next one
is back. Such a frame would look like motion to every window that contains it, so it would
raise mutual information with whatever moves nearby, break resting tests and cut edges.
:func:`mask_glitches` hides those frames (``visible = False``); the learner already treats
hidden frames as unobserved everywhere (MI needs a fully visible window, edges neither
end nor extend on hidden frames, goals take the nearest visible pose).

A frame t of an object is a glitch when its position is far from where its neighbours put
it (a quadratic through frames t-3, t-2, t+2 and t+3, all visible, read at t: so a glitch
of one or two frames does not pull the prediction) *and* that distance is not explained by
the object's motion: the residual ``r_t = |x_t - prediction|`` must exceed both ``scale`` times the
object's robust noise level (median absolute second difference, as in the MI noise floor,
never below 1 mm) and three times the motion's own local curvature (the median of the
second differences' magnitudes over t-4..t+4, which two outlying frames do not move), and
the straight lines from either side must agree with each other better than with x_t (a
jump that comes back, not a step). A smooth motion, however fast, stays close to the
quadratic through its neighbours; a jump and return does not.
"""

from __future__ import annotations

import numpy as np
from numpy.lib.stride_tricks import sliding_window_view

from ..geometry import norm3
from .stats import nanmedian

MIN_NOISE = 1e-3  # m: the noise level is taken to be at least this


def _residuals(x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """|x_t - prediction| and |left - right| ``(T, O)`` (NaN where a frame or a predictor is hidden).

    The prediction is a quadratic through t-3, t-2, t+2, t+3 (leaving out t and its
    neighbours), read at t; left and right are the straight-line extrapolations to t from
    (t-3, t-2) and from (t+3, t+2). A glitch jumps away and comes back, so the two sides
    agree with each other and not with x_t; a step (a short, abrupt move) has sides that
    disagree by the step.
    """
    O = x.shape[1]
    pad = np.full((3, O, 3), np.nan)
    xp = np.concatenate([pad, x, pad])
    m3, m2, p2, p3 = xp[:-6], xp[1:-5], xp[5:-1], xp[6:]
    pred = 0.9 * (m2 + p2) - 0.4 * (m3 + p3)
    left, right = 3 * m2 - 2 * m3, 3 * p2 - 2 * p3
    return norm3(x - pred), norm3(left - right)


def _local_curvature(x: np.ndarray, at: tuple[np.ndarray, ...] | None = None) -> np.ndarray:
    """Median |second difference| over t-4..t+4 ``(T, O)``: how much the motion itself bends.

    With ``at`` (frame and object indices, as ``np.nonzero`` gives them), only there: ``(len,)``.
    """
    T, O = x.shape[:2]
    curv = np.full((T, O), np.nan)
    curv[1:-1] = norm3(x[2:] - 2 * x[1:-1] + x[:-2])
    cpad = np.concatenate([np.full((4, O), np.nan), curv, np.full((4, O), np.nan)])
    if at is None:
        return nanmedian(sliding_window_view(cpad, 9, axis=0))
    t, o = at
    return nanmedian(cpad[t[:, None] + np.arange(9), o[:, None]])


def glitch_frames(demo, scale: float = 5.0, max_rounds: int = 20) -> np.ndarray:
    """(T, O) bool: visible frames whose position is a tracking glitch (see the module docstring).

    Frames are taken out one local maximum at a time (within +-3 frames), since a glitch
    also throws off the prediction of the frames around it until it is removed.
    """
    vis = np.asarray(demo.visible)
    T, O = vis.shape
    out = np.zeros((T, O), bool)
    if T < 7:
        return out
    x = np.where(vis[..., None], demo.poses[..., :3, 3], np.nan)  # (T, O, 3)
    dd = x[2:] - 2 * x[1:-1] + x[:-2]
    mad = np.nan_to_num(nanmedian(np.moveaxis(np.abs(dd), 0, -1)))  # (O, 3)
    noise = np.maximum(np.sqrt(np.sum((mad / 0.6745) ** 2 / 6.0, axis=-1)), MIN_NOISE)  # (O,) 3-D noise std
    for _ in range(max_rounds):
        r, sides = _residuals(x)
        with np.errstate(invalid="ignore"):
            bad = np.isfinite(r) & (r > scale * noise[None, :]) & (sides < r)
            if bad.any():  # the motion's own curvature (a median per frame) only where it can decide
                at = np.nonzero(bad)
                bad[at] = r[at] > 3.0 * np.nan_to_num(_local_curvature(x, at), nan=np.inf)
        if not bad.any():
            break
        rr = np.where(bad, r, -1.0)
        rp = np.concatenate([np.full((3, O), -1.0), rr, np.full((3, O), -1.0)])
        peak = bad & (rr >= sliding_window_view(rp, 7, axis=0).max(axis=-1))
        out |= peak
        x[peak] = np.nan
    return out


def mask_glitches(demo, scale: float = 5.0):
    """``demo`` with its glitch frames hidden (the same object if there are none)."""
    g = glitch_frames(demo, scale)
    if not g.any():
        return demo
    return demo.with_visible(np.asarray(demo.visible) & ~g)
