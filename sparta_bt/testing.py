"""Inputs for tests and benchmarks: synthetic demonstrations, free local ports and the shared data.

Kept apart from the benchmarks so that a test never imports ``bench``.
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

SHARED = Path(os.environ.get("SPARTA_BT_SHARED", Path(__file__).resolve().parents[2] / "shared"))
"""The shared data beside this checkout (``SPARTA_BT_SHARED`` to put it elsewhere); tests and benchmarks that
read it skip without it."""


def boxed_scenes() -> list[Path]:
    """The BoxED scene folders under the shared data (each with its ``PickPlace_dataset.json``), if any."""
    root = SHARED / "data" / "boxed"
    if not root.is_dir():
        return []
    return sorted(p for p in root.iterdir() if (p / "PickPlace_dataset.json").is_file())


def random_demo(n_objects: int, n_frames: int, seed: int = 0, rate: float = 30.0):
    """A synthetic demonstration with smooth random motion and a few occlusion gaps."""
    from scipy.spatial.transform import Rotation

    from .demo import Demonstration

    rng = np.random.default_rng(seed)
    t = np.arange(n_frames) / rate
    pos = np.cumsum(rng.normal(0, 0.002, (n_frames, n_objects, 3)), axis=0) + rng.uniform(-0.5, 0.5, (1, n_objects, 3))
    rv = np.cumsum(rng.normal(0, 0.01, (n_frames, n_objects, 3)), axis=0)
    poses = np.zeros((n_frames, n_objects, 4, 4))
    poses[..., :3, :3] = Rotation.from_rotvec(rv.reshape(-1, 3)).as_matrix().reshape(n_frames, n_objects, 3, 3)
    poses[..., :3, 3] = pos
    poses[..., 3, 3] = 1
    visible = np.ones((n_frames, n_objects), bool)
    for o in range(n_objects):
        a = rng.integers(0, n_frames)
        visible[a : a + rng.integers(0, max(2, n_frames // 20)), o] = False
    manip = np.zeros(n_objects, bool)
    manip[: max(1, n_objects // 10)] = True
    names = [f"hand_{i}" if m else f"object_{i}" for i, m in enumerate(manip)]
    return Demonstration(tuple(names), manip, t, poses, visible)


def free_port(n: int = 3) -> int:
    """A base port with ``n`` consecutive free ports on 127.0.0.1."""
    import socket

    for base in range(20000 + (os.getpid() * 7) % 20000, 60000, 3):
        try:
            socks = []
            for k in range(n):
                s = socket.socket()
                s.bind(("127.0.0.1", base + k))
                socks.append(s)
            for s in socks:
                s.close()
            return base
        except OSError:
            for s in socks:
                s.close()
    raise RuntimeError("no free ports")
