"""Tracking glitches treated as unseen frames, before segmentation.

Real trackers jump: a single frame (sometimes two) lands centimetres away and the next one
is back. Such a frame would look like motion to every window that contains it, so it would
raise mutual information with whatever moves nearby, break resting tests and cut edges.
:func:`mask_glitches` hides those frames (``visible = False``); the learner already treats
hidden frames as unobserved everywhere (MI needs a fully visible window, edges neither
end nor extend on hidden frames, goals take the nearest visible pose).

A frame t of an object is a glitch when its position is far from the median of the five
frames around it (t-2..t+2, visible ones only) *and* that distance is not explained by the
object's motion: the residual ``r_t = |x_t - median|`` must exceed both ``scale`` times the
object's robust noise level (median absolute second difference, as in the MI noise floor,
never below 1 mm) and three times the displacement per frame of the outer neighbours
``|x_{t+2} - x_{t-2}| / 4``. A smooth motion, however fast, stays near its running median;
a jump and return does not. Two-frame glitches are caught too (the median of five is not
moved by two outliers, and the outer neighbours lie outside them).
"""
from __future__ import annotations

import numpy as np
from numpy.lib.stride_tricks import sliding_window_view

MIN_NOISE = 1e-3  # m: the noise level is taken to be at least this


def glitch_frames(demo, scale: float = 10.0) -> np.ndarray:
    """(T, O) bool: visible frames whose position is a tracking glitch (see the module docstring)."""
    vis = np.asarray(demo.visible)
    T, O = vis.shape
    out = np.zeros((T, O), bool)
    if T < 5:
        return out
    x = np.where(vis[..., None], demo.poses[..., :3, 3], np.nan)          # (T, O, 3)
    pad = np.full((2, O, 3), np.nan)
    xp = np.concatenate([pad, x, pad])
    win = sliding_window_view(xp, 5, axis=0)                              # (T, O, 3, 5)
    n_ok = np.isfinite(win[:, :, 0, :]).sum(axis=-1)
    srt = np.sort(win, axis=-1)                                           # NaNs last
    lo = np.clip((n_ok - 1) // 2, 0, 4)
    hi = np.clip(n_ok // 2, 0, 4)
    idx_lo = np.broadcast_to(lo[:, :, None, None], (T, O, 3, 1))
    idx_hi = np.broadcast_to(hi[:, :, None, None], (T, O, 3, 1))
    med = 0.5 * (np.take_along_axis(srt, idx_lo, -1) + np.take_along_axis(srt, idx_hi, -1))[..., 0]
    r = np.linalg.norm(x - med, axis=-1)                                  # (T, O), NaN where hidden
    outer = np.linalg.norm(xp[4:] - xp[:-4], axis=-1) / 4.0               # |x_{t+2} - x_{t-2}| / 4
    dd = x[2:] - 2 * x[1:-1] + x[:-2]
    mad = np.zeros((O, 3))
    seen = np.isfinite(dd[..., 0]).any(axis=0) if len(dd) else np.zeros(O, bool)
    if seen.any():
        mad[seen] = np.nanmedian(np.abs(dd[:, seen]), axis=0)
    noise = np.sqrt(np.nansum(((np.nan_to_num(mad) / 0.6745) ** 2) / 6.0, axis=-1))   # (O,) 3-D noise std
    noise = np.maximum(noise, MIN_NOISE)
    with np.errstate(invalid="ignore"):
        out = vis & (n_ok >= 4) & (r > scale * noise[None, :]) & ~(r <= 3.0 * np.nan_to_num(outer, nan=np.inf))
    return out


def mask_glitches(demo, scale: float = 10.0):
    """``demo`` with its glitch frames hidden (the same object if there are none)."""
    g = glitch_frames(demo, scale)
    if not g.any():
        return demo
    return demo.with_visible(np.asarray(demo.visible) & ~g)
