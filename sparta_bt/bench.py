"""Benchmarks behind ``sparta-bt bench NAME``: each prints its figures and the ratios it claims.

``--small`` runs a reduced size (what CI runs, to keep the code path alive); the default is
the full size that the figures in ``docs/performance.md`` come from.
"""

from __future__ import annotations

import json
import os
import tempfile
import time
from pathlib import Path

import numpy as np

from .files import atomic_write
from .testing import free_port, random_demo


def _median_time(fn, repeats: int) -> float:
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return float(np.median(times))


def bench_demo_io(small: bool) -> dict:
    """Reading and writing a demonstration as CSV, and reading it as NPZ: median seconds and their ratio."""
    from .demo import read_csv, read_npz, write_csv, write_npz

    n_objects, n_frames = (6, 300) if small else (26, 2000)
    demo = random_demo(n_objects, n_frames)
    with tempfile.TemporaryDirectory() as tmp:
        csv_path, npz_path = Path(tmp) / "d.csv", Path(tmp) / "d.npz"
        write_csv(demo, csv_path, sidecars=False)
        write_npz(demo, npz_path)
        reps = 5
        r = {
            "objects": n_objects,
            "frames": n_frames,
            "rows": n_objects * n_frames,
            "csv_bytes": csv_path.stat().st_size,
            "read_csv_s": _median_time(lambda: read_csv(csv_path, sidecars=False), reps),
            "write_csv_s": _median_time(lambda: write_csv(demo, csv_path, sidecars=False), reps),
            "read_npz_s": _median_time(lambda: read_npz(npz_path), reps),
        }
    r["csv_over_npz_read"] = r["read_csv_s"] / r["read_npz_s"]
    r["target_read_csv_s"] = 1.0
    print(
        f"demo-io: {n_objects} objects x {n_frames} frames ({r['rows']} rows, {r['csv_bytes'] / 1e6:.1f} MB CSV), median of {reps}"
    )
    print(
        f"  read CSV   {r['read_csv_s'] * 1e3:8.1f} ms   (target <= {r['target_read_csv_s'] * 1e3:.0f} ms at 26 x 2000)"
    )
    print(f"  write CSV  {r['write_csv_s'] * 1e3:8.1f} ms")
    print(f"  read NPZ   {r['read_npz_s'] * 1e3:8.1f} ms   (CSV/NPZ read ratio {r['csv_over_npz_read']:.1f}x)")
    return r


def pick_place_demo(n_objects: int, n_frames: int, seed: int = 0, rate: float = 30.0):
    """A noisy kinematic demonstration: one hand moves objects among static ones until n_frames."""
    from .synthetic import Script

    rng = np.random.default_rng(seed)
    s = Script(rate=rate, noise_pos=0.002, noise_rot=np.deg2rad(1), seed=seed)
    for k in range(n_objects - 1):
        s.add(f"object_{k}", [*rng.uniform(-0.6, 0.6, 2), 0.8], [0, 0, rng.uniform(-3, 3)])
    s.add_hand("right_hand", [0, -0.6, 1.1])
    k = 0
    while len(s.frames) < n_frames:
        o = f"object_{k % (n_objects - 1)}"
        k += 1
        p0 = s.current[o][:3, 3]
        s.move("right_hand", p0 + [0, 0, 0.05], rng.uniform(0.8, 1.5)).wait(0.3).grasp("right_hand", o)
        goal = p0[:2]
        while np.linalg.norm(goal - p0[:2]) < 0.2:  # a carry, not a nudge
            goal = rng.uniform(-0.6, 0.6, 2)
        s.move("right_hand", [*goal, 0.85], rng.uniform(1.0, 2.0)).release("right_hand")
        s.wait(0.3).move("right_hand", [0, -0.6, 1.1], 1.0).wait(rng.uniform(0.2, 1.0))
    d = s.demonstration()
    from .demo import Demonstration

    return Demonstration(
        d.names,
        d.manipulator,
        d.t[:n_frames],
        d.poses[:n_frames],
        d.visible[:n_frames],
        events=tuple(e for e in d.events if e.t < d.t[n_frames - 1] - 1.0),
    )


def bench_learn(small: bool) -> dict:
    """A sparta fit (parallel and serial, seconds), its EDS, and windowed MI per window (us): naive, vectorised, pruned."""
    from . import learn
    from .metrics import eds

    n_demos, n_objects, n_frames = (3, 8, 600) if small else (8, 20, 3000)
    demos = [pick_place_demo(n_objects, n_frames, seed=s) for s in range(n_demos)]
    learner = learn.create("sparta")
    reps = 1 if small else 3
    fit_s = _median_time(lambda: learner.fit(demos), reps)
    serial_s = _median_time(lambda: learn.create("sparta", n_jobs=1).fit(demos), reps)
    found = np.mean([eds(d.events, learner.segment(d)) for d in demos])

    from sparta_learner import mi

    d = demos[0]
    cut = min(n_frames, 300)
    x, mask = mi.features(d)
    x, mask = x[:cut], mask[:cut]
    floor = mi.noise_floor(x, mask)
    iu, ju = np.triu_indices(d.n_objects, 1)
    pairs = np.stack([iu, ju], axis=1)
    windows = (cut - 7) * len(pairs)
    naive_s = _median_time(lambda: mi.windowed_mi_naive(x, mask, floor, 8, pairs), 1)
    exact_s = _median_time(lambda: mi.windowed_mi(x, mask, floor, 8, pairs), 3)
    pruned_s = _median_time(lambda: mi.windowed_mi(x, mask, floor, 8, pairs, threshold=0.18), 3)
    r = {
        "demos": n_demos,
        "objects": n_objects,
        "frames": n_frames,
        "fit_s": fit_s,
        "fit_serial_s": serial_s,
        "cores": os.cpu_count(),
        "target_fit_s": 2.0,
        "eds": float(found),
        "mi_windows": windows,
        "mi_naive_us_per_window": naive_s / windows * 1e6,
        "mi_vectorised_us_per_window": exact_s / windows * 1e6,
        "mi_pruned_us_per_window": pruned_s / windows * 1e6,
        "vectorised_over_naive": naive_s / exact_s,
        "pruned_over_naive": naive_s / pruned_s,
    }
    print(
        f"learn: sparta fit of {n_demos} demonstrations x {n_objects} objects x {n_frames} frames"
        f" (median of {reps}): {fit_s:.2f} s on {os.cpu_count()} cores (target <= 2 s at 8 x 20 x 3000),"
        f" {serial_s:.2f} s serial (n_jobs=1); EDS on them {found:.2f}"
    )
    print(f"  windowed MI on {windows} windows ({len(pairs)} pairs x {cut - 7} windows):")
    print(f"    per-window np.cov + det  {r['mi_naive_us_per_window']:7.2f} us/window")
    print(
        f"    vectorised, every window {r['mi_vectorised_us_per_window']:7.2f} us/window  ({r['vectorised_over_naive']:.0f}x faster)"
    )
    print(
        f"    vectorised + exact bound {r['mi_pruned_us_per_window']:7.2f} us/window  ({r['pruned_over_naive']:.0f}x faster)"
    )
    return r


def _stats(times) -> dict:
    t = np.asarray(times) * 1e6
    return {"median_us": float(np.median(t)), "p99_us": float(np.percentile(t, 99))}


def _timed(fn, n):
    out = []
    for _ in range(n):
        t0 = time.perf_counter()
        fn()
        out.append(time.perf_counter() - t0)
    return out


def bench_robot(small: bool) -> dict:
    """FK plus Jacobian of the PR2 right arm and torso: median and p99 microseconds per call."""
    from .robot import load_robot

    robot = load_robot("pr2")
    joints = ["torso_lift_joint", *robot.groups["right_arm"]]
    chain = robot.chain(joints, "r_gripper_tool_frame")
    rng = np.random.default_rng(0)
    Q = robot.home_vector(joints) + rng.uniform(-0.3, 0.3, (64, 8))
    n = 500 if small else 5000
    k = iter(range(10**9))
    r = _stats(_timed(lambda: chain.fk_jacobian(Q[next(k) % 64]), n))
    r["target_median_us"] = 100.0
    print(
        f"robot: FK + 6x8 Jacobian, PR2 right arm + torso, {n} calls: median {r['median_us']:.1f} us "
        f"(target <= 100 us), p99 {r['p99_us']:.1f} us"
    )
    return r


def bench_control(small: bool) -> dict:
    """One likelihood-QP tick per installed solver (median and p99 us), a toppra retiming (ms), a ruckig update (us)."""
    from . import geometry
    from .control.likelihood import AttachedObject, Goal, Term
    from .control.qp import ControllerConfig, LikelihoodQP, solvers
    from .control.smoothing import Stream, retime
    from .robot import load_robot

    robot = load_robot("pr2")
    joints = ["torso_lift_joint", *robot.groups["right_arm"]]
    chain = robot.chain(joints, "r_gripper_tool_frame")
    home = robot.home_vector(joints)
    T = chain.fk(home + np.r_[0.05, 0.3, 0.2, -0.2, 0.3, 0.1, 0.2, 0.1])
    goal = Goal([Term("base", geometry.to_6d(T), np.diag([1e-4] * 3 + [1e-3] * 3))])
    obj, refs = AttachedObject(chain), {"base": np.eye(4)}
    n = 300 if small else 3000
    out: dict = {"ticks": {}}
    print(f"control: one tick (FK, Jacobian, residuals, QP build and solve), 8 DOF, {n} ticks along a run")
    for solver in solvers():
        ctl = LikelihoodQP(chain, ControllerConfig(solver=solver))
        q = home.copy()
        times = []
        for _ in range(n):
            t0 = time.perf_counter()
            qdot, _, _ = ctl.tick(q, goal, obj, refs)
            times.append(time.perf_counter() - t0)
            q = q + qdot * ctl.cfg.dt
        out["ticks"][solver] = _stats(times)
        print(
            f"  {solver:12s} median {out['ticks'][solver]['median_us']:7.1f} us   p99 {out['ticks'][solver]['p99_us']:7.1f} us"
        )
    out["target_median_us"] = 150.0
    ctl = LikelihoodQP(chain, ControllerConfig(velocity_scale={"torso_lift_joint": 5.0}))
    path = ctl.run(home, goal, obj, refs).path
    a_max = np.full(8, 1.5)
    reps = 3 if small else 20
    out["toppra_ms_per_path"] = float(np.median(_timed(lambda: retime(path, ctl.v_max, a_max), reps))) * 1e3
    stream = Stream(8, 0.01, ctl.v_max, a_max, np.full(8, 20.0))
    stream.reset(home)
    target = np.full(8, 0.5)
    out["ruckig_update"] = _stats(_timed(lambda: stream.track(target), 200 if small else 2000))
    print(f"  toppra retiming of a {len(path)}-tick QP path: {out['toppra_ms_per_path']:.1f} ms per path")
    print(
        f"  ruckig update: median {out['ruckig_update']['median_us']:.1f} us, p99 {out['ruckig_update']['p99_us']:.1f} us"
    )
    return out


def null_server(port: int, rate: float, duration: float):
    """A bridge server with a NullAdapter in a subprocess."""
    import subprocess
    import sys

    code = (
        "from sparta_bt.bridge.server import RobotServer, NullAdapter; "
        f"RobotServer(NullAdapter(dt={1.0 / rate}), port={port}, rate={rate}, watchdog=1.0).serve(duration={duration})"
    )
    return subprocess.Popen([sys.executable, "-c", code])


def bench_bridge(small: bool) -> dict:
    """Command-to-state round trips through a bridge server on loopback at 500 and 1000 Hz (us), and states lost."""
    import zmq

    from .bridge import protocol as P

    seconds = 1.0 if small else 10.0
    out = {}
    print(f"bridge: command -> state round trip on loopback, {seconds:.0f} s per rate (server in a subprocess)")
    for rate in (500.0, 1000.0):
        port = free_port()
        proc = null_server(port, rate, seconds + 3.0)
        ctx = zmq.Context()
        push, sub, req = ctx.socket(zmq.PUSH), ctx.socket(zmq.SUB), ctx.socket(zmq.REQ)
        sub.setsockopt(zmq.SUBSCRIBE, b"")
        sub.setsockopt(zmq.RCVHWM, 100000)
        push.connect(f"tcp://127.0.0.1:{port + 1}")
        sub.connect(f"tcp://127.0.0.1:{port}")
        req.connect(f"tcp://127.0.0.1:{port + 2}")
        try:
            sub.poll(5000)
            req.send(P.encode("hello", 0))  # the robot obeys only the session that holds it
            if not req.poll(5000):
                raise RuntimeError(f"the bridge server on port {port} did not answer hello")
            session = P.decode(req.recv(), expect={"reply"})["session"]
            sent, rtt, seqs = {}, [], []
            k, period = 0, 1.0 / rate
            t_end = time.perf_counter() + seconds
            nxt = time.perf_counter()
            while time.perf_counter() < t_end:
                now = time.perf_counter()
                if now >= nxt:
                    k += 1
                    sent[k] = now
                    push.send(
                        P.encode(
                            "command", k, session=session, mode="position", names=["j0"], values=[0.001 * (k % 100)]
                        )
                    )
                    nxt += period
                while sub.poll(0):
                    m = P.decode(sub.recv(), expect={"state"})
                    seqs.append(m["seq"])
                    c = m["last_cmd"]
                    if c in sent:
                        rtt.append(time.perf_counter() - sent.pop(c))
            received = np.array(seqs)
            lost = int(np.sum(np.diff(received) - 1)) if len(received) > 1 else 0
            r = {**_stats(rtt), "commands": k, "states": int(len(received)), "states_lost": lost}
            out[f"{rate:.0f}Hz"] = r
            print(
                f"  {rate:5.0f} Hz: round trip median {r['median_us'] / 1e3:.2f} ms, p99 {r['p99_us'] / 1e3:.2f} ms; "
                f"{r['states']} states received, {lost} lost"
            )
        finally:
            for s in (push, sub, req):
                s.close(0)
            ctx.term()
            proc.wait(timeout=seconds + 10)
    return out


BENCHES = {
    "demo-io": bench_demo_io,
    "learn": bench_learn,
    "robot": bench_robot,
    "control": bench_control,
    "bridge": bench_bridge,
}


def main(args) -> int:
    """Run benchmark ``args.name`` (reduced with ``args.small``), write its figures as JSON to ``args.json`` if given."""
    result = BENCHES[args.name](args.small)
    if args.json:
        atomic_write(args.json, json.dumps({args.name: result}, indent=2))
        print(f"wrote {args.json}")
    return 0
