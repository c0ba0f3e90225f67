"""Medians over the last axis, as the learners take them over whole trajectories.

:func:`median` is ``np.median(a, axis=-1)``, the same values (a zero may differ in sign), by
one partition. For rows of an even length numpy's median partitions at both middle elements
and at the last one (to find NaN), which takes about six times as long as one partition at
the upper middle element: the lower one is then the largest of the elements before it.
:func:`nanmedian` is the median of each row's finite values.
"""

from __future__ import annotations

import numpy as np


def median(a) -> np.ndarray:
    """``np.median(a, axis=-1)``, the same values (an array with a NaN goes to ``np.median``)."""
    a = np.asarray(a, dtype=float)
    n = a.shape[-1]
    if n < 2 or np.isnan(a).any():
        return np.median(a, axis=-1)
    h = n // 2
    part = np.partition(a, h, axis=-1)
    if n % 2:
        return part[..., h].copy()
    return (part[..., :h].max(axis=-1) + part[..., h]) / 2


def nanmedian(a) -> np.ndarray:
    """Median over the last axis of the finite values (NaN where there are none), without warnings."""
    a = np.asarray(a, dtype=float)
    whole = np.isfinite(a).all(axis=-1)
    if whole.all():
        return median(a)
    out = np.empty(a.shape[:-1])
    out[whole] = median(a[whole])
    part = a[~whole]
    srt = np.sort(part, axis=-1)  # NaNs sort last
    n = np.isfinite(part).sum(axis=-1)
    lo = np.take_along_axis(srt, np.clip((n - 1) // 2, 0, None)[..., None], -1)[..., 0]
    hi = np.take_along_axis(srt, np.clip(n // 2, 0, a.shape[-1] - 1)[..., None], -1)[..., 0]
    out[~whole] = np.where(n > 0, 0.5 * (lo + hi), np.nan)
    return out
