"""Read an X window dump (XWD, as ``Xvfb -fbdir`` keeps its screen) into an RGB array: screenshots under Xvfb."""

from __future__ import annotations

import struct
from pathlib import Path

import numpy as np


def read_xwd(path) -> np.ndarray:
    """The ``(H, W, 3)`` uint8 picture of the 24/32-bit TrueColor XWD file at ``path``."""
    data = Path(path).read_bytes()
    h = struct.unpack(">25I", data[:100])
    header, width, height, byte_order, bpp, bpl, ncolors = h[0], h[4], h[5], h[7], h[11], h[12], h[19]
    masks = h[14:17]
    if bpp != 32:
        raise ValueError(f"{path}: {bpp} bits per pixel, expected 32")
    start = header + 12 * ncolors
    raw = np.frombuffer(data, dtype="<u4" if byte_order == 0 else ">u4", count=height * bpl // 4, offset=start)
    px = raw.reshape(height, bpl // 4)[:, :width]
    out = np.empty((height, width, 3), np.uint8)
    for k, m in enumerate(masks):
        shift = (m & -m).bit_length() - 1
        out[..., k] = (px & m) >> shift
    return out
