"""Benchmarks behind ``sparta-bt bench NAME``: each prints its figures and the ratios it claims.

``--small`` runs a reduced size (what CI runs, to keep the code path alive); the default is
the full size that the figures in ``docs/performance.md`` come from.
"""
from __future__ import annotations

import json
import tempfile
import time
from pathlib import Path

import numpy as np


def _median_time(fn, repeats: int) -> float:
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return float(np.median(times))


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


def bench_demo_io(small: bool) -> dict:
    from .demo import read_csv, read_npz, write_csv, write_npz

    n_objects, n_frames = (6, 300) if small else (26, 2000)
    demo = random_demo(n_objects, n_frames)
    with tempfile.TemporaryDirectory() as tmp:
        csv_path, npz_path = Path(tmp) / "d.csv", Path(tmp) / "d.npz"
        write_csv(demo, csv_path, sidecars=False)
        write_npz(demo, npz_path)
        reps = 5
        r = {
            "objects": n_objects, "frames": n_frames, "rows": n_objects * n_frames,
            "csv_bytes": csv_path.stat().st_size,
            "read_csv_s": _median_time(lambda: read_csv(csv_path, sidecars=False), reps),
            "write_csv_s": _median_time(lambda: write_csv(demo, csv_path, sidecars=False), reps),
            "read_npz_s": _median_time(lambda: read_npz(npz_path), reps),
        }
    r["csv_over_npz_read"] = r["read_csv_s"] / r["read_npz_s"]
    r["target_read_csv_s"] = 1.0
    print(f"demo-io: {n_objects} objects x {n_frames} frames ({r['rows']} rows, {r['csv_bytes'] / 1e6:.1f} MB CSV), median of {reps}")
    print(f"  read CSV   {r['read_csv_s'] * 1e3:8.1f} ms   (target <= {r['target_read_csv_s'] * 1e3:.0f} ms at 26 x 2000)")
    print(f"  write CSV  {r['write_csv_s'] * 1e3:8.1f} ms")
    print(f"  read NPZ   {r['read_npz_s'] * 1e3:8.1f} ms   (CSV/NPZ read ratio {r['csv_over_npz_read']:.1f}x)")
    return r


BENCHES = {"demo-io": bench_demo_io}


def main(args) -> int:
    result = BENCHES[args.name](args.small)
    if args.json:
        Path(args.json).write_text(json.dumps({args.name: result}, indent=2))
        print(f"wrote {args.json}")
    return 0
