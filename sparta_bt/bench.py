"""Benchmarks behind ``sparta-bt bench [NAME]``: each prints its figures and the ratios it claims.

Every benchmark returns its details and ``figures``: one :func:`figure` per claim, with its
value, its unit, its target where it has one (and whether the run met it) and the
reference measured in the same run where one exists; ``sparta-bt bench`` without a name
runs them all and ends with the table of every figure. ``--small`` runs a reduced size
(what CI runs, to keep the code path alive); the default is the full size that the figures
in ``docs/performance.md`` come from (targets are stated at the full size).
"""

from __future__ import annotations

import json
import os
import tempfile
import time
from pathlib import Path

import numpy as np

from .files import atomic_write
from .testing import SHARED, boxed_scenes, free_port, random_demo


def figure(name: str, value: float, unit: str, target: str | None = None, reference: float | None = None) -> dict:
    """One figure: ``target`` is ``"<= X"`` or ``">= X"`` (in ``unit``); ``met`` says whether ``value`` keeps it."""
    f = {"name": name, "value": float(value), "unit": unit, "target": target, "met": None, "reference": reference}
    if target is not None:
        op, bound = target.split()
        f["met"] = bool(value <= float(bound)) if op == "<=" else bool(value >= float(bound))
    return f


def _median_time(fn, repeats: int, warm: bool = False) -> float:
    """The median of ``repeats`` timed calls of ``fn``, after one untimed call with ``warm`` (a process's first
    call pays for its imports and for the memory it first takes)."""
    if warm:
        fn()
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
        r: dict = {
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
    r["figures"] = [
        figure("read a CSV demonstration", r["read_csv_s"] * 1e3, "ms", "<= 1000"),
        figure("read it as NPZ", r["read_npz_s"] * 1e3, "ms"),
    ]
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
    reps = 1 if small else 5
    fit_s = _median_time(lambda: learner.fit(demos), reps, warm=not small)
    serial_s = _median_time(lambda: learn.create("sparta", n_jobs=1).fit(demos), reps, warm=not small)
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
    real = _boxed_segmentation(small, 1 if small else 3)
    r = {
        "demos": n_demos,
        "objects": n_objects,
        "frames": n_frames,
        "boxed": real,
        "fit_s": fit_s,
        "fit_serial_s": serial_s,
        "cores": os.cpu_count(),
        "target_fit_s": 0.5,
        "eds": float(found),
        "mi_windows": windows,
        "mi_naive_us_per_window": naive_s / windows * 1e6,
        "mi_vectorised_us_per_window": exact_s / windows * 1e6,
        "mi_pruned_us_per_window": pruned_s / windows * 1e6,
        "vectorised_over_naive": naive_s / exact_s,
        "pruned_over_naive": naive_s / pruned_s,
        "figures": [
            figure("SparTa fit", fit_s, "s", "<= 0.5"),
            figure("SparTa fit, serial", serial_s, "s"),
            figure("windowed MI, pruned", pruned_s / windows * 1e6, "us/window", reference=naive_s / windows * 1e6),
            *(
                [figure(f"segmentation of {real['scenes']} BoxED scenes, serial", real["segment_s"], "s")]
                if real
                else []
            ),
        ],
    }
    print(
        f"learn: sparta fit of {n_demos} demonstrations x {n_objects} objects x {n_frames} frames"
        f" (median of {reps}{', after one untimed' if not small else ''}): {fit_s:.2f} s on {os.cpu_count()} cores (target <= 0.5 s at 8 x 20 x 3000),"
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
    if real:
        print(
            f"  segmentation of {real['scenes']} BoxED scenes (real VR recordings, {real['frames']} frames in all,"
            f" prepared beforehand), serial: {real['segment_s']:.2f} s, the longest scene {real['longest_s'] * 1e3:.0f} ms"
        )
    else:
        print(f"  (no BoxED scenes under {SHARED / 'data' / 'boxed'}: their segmentation is not measured)")
    return r


def _boxed_segmentation(small: bool, reps: int) -> dict | None:
    """Serial sparta segmentation of the BoxED scenes (four with ``small``), if they are there: real
    recordings, whose objects turn over (on the synthetic demonstrations they hardly turn)."""
    from . import learn
    from .importers.boxed import read_scene

    scenes = boxed_scenes()[: 4 if small else None]
    if not scenes:
        return None
    learner = learn.create("sparta", n_jobs=1)
    demos = [learner.prepare(read_scene(p)) for p in scenes]
    each = [_median_time(lambda d=d: learner.events(d), reps) for d in demos]
    return {
        "scenes": len(scenes),
        "frames": int(sum(len(d.t) for d in demos)),
        "segment_s": float(sum(each)),
        "longest_s": float(max(each)),
    }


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
    """FK plus Jacobian of the PR2 right arm and torso (median and p99 us per call): the chain as it runs
    (Pinocchio where installed) and the numpy chain, the reference, in the same run."""
    from .robot import load_robot

    robot = load_robot("pr2")
    joints = ["torso_lift_joint", *robot.groups["right_arm"]]
    chain = robot.chain(joints, "r_gripper_tool_frame")
    numpy_chain = robot.chain(joints, "r_gripper_tool_frame", engine="numpy")
    rng = np.random.default_rng(0)
    Q = robot.home_vector(joints) + rng.uniform(-0.3, 0.3, (64, 8))
    n = 500 if small else 5000
    k = iter(range(10**9))
    r = _stats(_timed(lambda: chain.fk_jacobian(Q[next(k) % 64]), n))
    r["engine"] = "pinocchio" if chain.engine is not None else "numpy"
    r["numpy"] = _stats(_timed(lambda: numpy_chain.fk_jacobian(Q[next(k) % 64]), n))
    print(
        f"robot: FK + 6x8 Jacobian, PR2 right arm + torso, {n} calls ({r['engine']}): median {r['median_us']:.1f} us "
        f"(target <= 10 us), p99 {r['p99_us']:.1f} us; the numpy chain (reference, same run): median "
        f"{r['numpy']['median_us']:.1f} us"
    )
    r["figures"] = [
        figure("FK + 6x8 Jacobian, median", r["median_us"], "us", "<= 10", reference=r["numpy"]["median_us"])
    ]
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
    ctl = LikelihoodQP(chain, ControllerConfig(velocity_scale={"torso_lift_joint": 5.0}))
    path = ctl.run(home, goal, obj, refs).path
    a_max = np.full(8, 1.5)
    reps = 3 if small else 20
    out["toppra_ms_per_path"] = float(np.median(_timed(lambda: retime(path, ctl.v_max, a_max), reps))) * 1e3
    out["pink_piqp"] = _pink_ticks(chain, LikelihoodQP(chain, ControllerConfig()), home, T, n)  # the ticks' limits
    if out["pink_piqp"]:
        print(
            f"  {'pink + piqp':12s} median {out['pink_piqp']['median_us']:7.1f} us   p99 "
            f"{out['pink_piqp']['p99_us']:7.1f} us   (the reference: the same chain, pose and joint limits)"
        )
    else:
        print("  pink + piqp: no reference (needs pink, `pip install pin-pink`, and the chain in Pinocchio)")
    stream = Stream(8, 0.01, ctl.v_max, a_max, np.full(8, 20.0))
    stream.reset(home)
    target = np.full(8, 0.5)
    out["ruckig_update"] = _stats(_timed(lambda: stream.track(target), 200 if small else 2000))
    print(f"  toppra retiming of a {len(path)}-tick QP path: {out['toppra_ms_per_path']:.1f} ms per path")
    print(
        f"  ruckig update: median {out['ruckig_update']['median_us']:.1f} us, p99 {out['ruckig_update']['p99_us']:.1f} us"
    )
    pink = out["pink_piqp"]["median_us"] if out["pink_piqp"] else None
    out["figures"] = [
        figure(
            f"control tick, {s}, median",
            t["median_us"],
            "us",
            "<= 100" if s == "piqp-dense" else None,
            pink if s == "piqp-dense" else None,
        )
        for s, t in out["ticks"].items()
    ] + [
        figure("toppra retiming of a path", out["toppra_ms_per_path"], "ms"),
        figure("ruckig update, median", out["ruckig_update"]["median_us"], "us"),
    ]
    print("  (target: the piqp-dense tick <= 100 us median, ahead of pink + piqp on the same machine)")
    return out


def _pink_ticks(chain, ctl, home, T, n: int) -> dict | None:
    """The reference for the control tick: pink (differential IK on qpsolvers, with Pinocchio) and piqp, one step
    (its FK and Jacobians, the frame task's error and Jacobian, the QP with the joints' position and velocity limits,
    the solve) on the same chain as a Pinocchio model, toward the same pose; None without pink or Pinocchio.

    Not quite the same problem: pink's frame task weighs position and orientation alike (the tick whitens them by the
    goal's covariance), and its QP has no rows for the tool's speed limits (the tick's has 12)."""
    try:
        import pink
        import pinocchio as pin
        from pink.tasks import FrameTask
    except ImportError:
        return None
    engine = getattr(chain, "engine", None)
    if engine is None or not hasattr(engine, "model"):
        return None
    model = engine.model.copy()
    model.lowerPositionLimit, model.upperPositionLimit = ctl.lo.copy(), ctl.hi.copy()  # inf: no limit, to pink too
    model.velocityLimit = ctl.v_max.copy()
    config = pink.Configuration(model, model.createData(), home.copy())
    task = FrameTask("tip", position_cost=1.0, orientation_cost=1.0)
    task.set_target(pin.SE3(T[:3, :3].copy(), T[:3, 3].copy()))
    dt, times = ctl.cfg.dt, []
    for _ in range(n):
        t0 = time.perf_counter()
        v = pink.solve_ik(config, [task], dt, solver="piqp")
        config.integrate_inplace(v, dt)  # the next step's FK and Jacobians
        times.append(time.perf_counter() - t0)
    return _stats(times)


def null_server(port: int, rate: float, duration: float, wait: str = "spin"):
    """A bridge server with a NullAdapter in a subprocess, waiting between periods as ``wait`` says."""
    import subprocess
    import sys

    code = (
        "from sparta_bt.bridge.server import RobotServer, NullAdapter; "
        f"RobotServer(NullAdapter(dt={1.0 / rate}), port={port}, rate={rate}, watchdog=1.0, wait={wait!r})"
        f".serve(duration={duration})"
    )
    return subprocess.Popen([sys.executable, "-c", code])


def echo(port: int, duration: float) -> None:
    """The reference for the bridge's round trip: bare pyzmq on the same sockets and messages, no robot.

    It answers ``hello`` and publishes, for every command, a state that echoes it; it waits as the server does,
    spinning on its sockets and yielding its core.
    """
    import zmq

    from .bridge import protocol as P
    from .bridge.server import sched_yield

    ctx = zmq.Context()
    pub, pull, rep = ctx.socket(zmq.PUB), ctx.socket(zmq.PULL), ctx.socket(zmq.REP)
    for s, p in ((pub, port), (pull, port + 1), (rep, port + 2)):
        s.setsockopt(zmq.LINGER, 0)
        s.bind(f"tcp://127.0.0.1:{p}")
    poller = zmq.Poller()
    poller.register(pull, zmq.POLLIN)
    poller.register(rep, zmq.POLLIN)
    state: dict = {"q": {}, "qd": {}, "held": {}, "objects": {}, "owner": None, "stopped": False}
    seq, end, quiet = 0, time.monotonic() + duration, time.monotonic()
    while time.monotonic() < end:
        ready = dict(poller.poll(0))  # spinning and yielding, as the bridge server does while a client holds it
        if not ready:
            if time.monotonic() - quiet > 0.01:  # a state now and then, as a robot side's stream (a client waits
                seq, quiet = seq + 1, time.monotonic()  # for one before hello)
                pub.send(P.encode("state", seq, last_cmd=-1, tick=seq, estop=False, stop_latched=False, **state))
            sched_yield()
            continue
        quiet = time.monotonic()
        if rep in ready:
            rep.recv()
            rep.send(P.encode("reply", 0, session="echo"))
        if pull in ready:
            m = P.decode(pull.recv())
            seq += 1
            pub.send(P.encode("state", seq, last_cmd=m["seq"], tick=seq, estop=False, stop_latched=False, **state))
    ctx.destroy(linger=0)


def bench_bridge(small: bool) -> dict:
    """Command-to-state round trips through a bridge server on loopback at 500 and 1000 Hz (us), and states lost."""
    import zmq

    from .bridge import protocol as P
    from .bridge.server import sched_yield

    seconds = 1.0 if small else 10.0
    out: dict = {}
    print(f"bridge: command -> state round trip on loopback, {seconds:.0f} s per rate (server in a subprocess)")
    import subprocess
    import sys

    runs = ((500.0, "500Hz"), (1000.0, "1000Hz"), (500.0, "500Hz poll"), (1000.0, "echo"))
    for rate, label in runs:
        port = free_port()
        if label == "echo":  # the reference: bare pyzmq, same messages
            code = f"from sparta_bt.bench import echo; echo({port}, {seconds + 3.0})"
            proc = subprocess.Popen([sys.executable, "-c", code])
        else:  # the server as `bridge serve --sim` runs it (spinning between periods), and sleeping in poll
            proc = null_server(port, rate, seconds + 3.0, wait="poll" if label.endswith("poll") else "spin")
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
                if not sub.poll(0):  # spinning, as a client at these rates would, and giving the core up to a
                    sched_yield()  # thread waiting for it (ZeroMQ's I/O threads carry the command and the state)
                while sub.poll(0):
                    m = P.decode(sub.recv(), expect={"state"})
                    seqs.append(m["seq"])
                    c = m["last_cmd"]
                    if c in sent:
                        rtt.append(time.perf_counter() - sent.pop(c))
            received = np.array(seqs)
            lost = int(np.sum(np.diff(received) - 1)) if len(received) > 1 else 0
            r = {**_stats(rtt), "commands": k, "states": int(len(received)), "states_lost": lost}
            out[label] = r
            print(
                f"  {label:>10s}: round trip median {r['median_us'] / 1e3:.2f} ms, p99 {r['p99_us'] / 1e3:.2f} ms; "
                f"{r['states']} states received, {lost} lost"
            )
        finally:
            for s in (push, sub, req):
                s.close(0)
            ctx.term()
            proc.wait(timeout=seconds + 10)
    ref, poll = out["echo"], out["500Hz poll"]
    out["figures"] = [
        f
        for rate, r in out.items()
        if rate not in ("echo", "500Hz poll")
        for f in (
            figure(
                f"bridge round trip at {rate}, median", r["median_us"] / 1e3, "ms", "<= 0.3", ref["median_us"] / 1e3
            ),
            figure(f"bridge round trip at {rate}, p99", r["p99_us"] / 1e3, "ms", "<= 1", ref["p99_us"] / 1e3),
            figure(f"bridge states lost at {rate}", r["states_lost"], "states", "<= 0"),
        )
    ]
    out["figures"] += [  # the server that keeps no core busy (`bridge serve --wait poll`, the default with --ros)
        figure("bridge round trip at 500Hz, server sleeping in poll, median", poll["median_us"] / 1e3, "ms"),
        figure("bridge round trip at 500Hz, server sleeping in poll, p99", poll["p99_us"] / 1e3, "ms"),
    ]
    print(
        "  (targets: median <= 0.3 ms, p99 <= 1 ms, 0 lost, for the server as `bridge serve --sim` runs it, spinning "
        "between periods; poll: sleeping, no target; echo: bare pyzmq, the same messages, the reference)"
    )
    return out


def _period_ms(world, n: int) -> float:
    """Median milliseconds of the physics of one 1/60 s control period of ``world`` (one :meth:`World.step` of the
    period's steps, its servos set for them, as a run's period is), after one simulated second to settle."""
    world.step(int(round(1.0 / world.dt)))
    steps = max(1, int(round((1.0 / 60.0) / world.dt)))
    return float(np.median(_timed(lambda: world.step(steps), n))) * 1e3


def bench_sim(small: bool) -> dict:
    """A headless toast run's execution (learned beforehand) in simulated seconds per second, and the cost of the
    physics of one control period of its scene, against the same scene with the robot's URDF as it is (every joint
    and link)."""
    from unittest import mock

    from .robot import load_robot
    from .robot.model import ROBOTS_DIR
    from .run import learn_task, run_task
    from .sim import world as W
    from .task import load_task

    task = load_task(ROBOTS_DIR.parent / "tasks" / "toast.yaml")
    skeleton = learn_task(task)
    load_robot(task.robot_config)  # the process's one-time imports (yourdfpy, Pinocchio, toppra) are not the run's
    import toppra  # noqa: F401

    from .robot.pinocchio_chain import available

    available()

    seeds = [5000] if small else [5000, 5001, 5002]
    runs = []
    with tempfile.TemporaryDirectory() as tmp:
        for seed in seeds:
            t0 = time.perf_counter()
            rep = run_task(task, seed=seed, skeleton=skeleton, out_dir=Path(tmp) / str(seed))
            runs.append(
                {"seed": seed, "success": rep.success, "sim_s": rep.sim_time_s, "wall_s": time.perf_counter() - t0}
            )
    sim_s, wall_s = sum(r["sim_s"] for r in runs), sum(r["wall_s"] for r in runs)
    n = 100 if small else 1000
    with W.World(task) as w:
        period, steps, dt = _period_ms(w, n), max(1, int(round((1.0 / 60.0) / w.dt))), w.dt
    with W.World(task, arms={"right"}) as w:
        one_arm = _period_ms(w, n)  # as the run simulates it: its tree names the right arm only
    with mock.patch.object(W, "sim_urdf", lambda model, arms=None: model.urdf_path), W.World(task) as w:
        full = _period_ms(w, n)  # the reference: the URDF's 45 joints and 87 links, as PyBullet loads it
    r: dict = {
        "runs": runs,
        "realtime_factor": sim_s / wall_s,
        "period_ms": period,
        "period_ms_one_arm": one_arm,
        "period_ms_full_urdf": full,
        "succeeded": sum(r["success"] for r in runs),
    }
    r["figures"] = [
        figure("toast run, simulated over execution time", sim_s / wall_s, "x real time", ">= 10"),
        figure("physics of one control period, toast scene", period, "ms", reference=full),
        figure("the same, the right arm only (as a toast run simulates it)", one_arm, "ms"),
    ]
    print(
        f"sim: toast, seeds {seeds[0]}..{seeds[-1]}, learned beforehand: {sim_s:.1f} s simulated in {wall_s:.1f} s "
        f"of execution = {r['realtime_factor']:.1f}x real time (target >= 10x); {r['succeeded']}/{len(runs)} achieved"
    )
    print(
        f"  physics of one 1/60 s control period of the toast scene ({steps} steps of 1/{1 / dt:.0f} s), median: {period:.3f} ms;"
        f" with the URDF as it is (45 joints, 87 links; the reference, same run): {full:.3f} ms; with the right arm"
        f" only, as a toast run simulates it: {one_arm:.3f} ms"
    )
    return r


BENCHES = {
    "demo-io": bench_demo_io,
    "learn": bench_learn,
    "robot": bench_robot,
    "control": bench_control,
    "bridge": bench_bridge,
    "sim": bench_sim,
}


def main(args) -> int:
    """Run benchmark ``args.name`` (every one without a name; reduced with ``args.small``), write the figures as JSON
    to ``args.json`` if given (by benchmark name)."""
    names = [args.name] if args.name else list(BENCHES)
    results = {}
    for name in names:
        results[name] = BENCHES[name](args.small)
    print(f"\n{'figure':58s} {'value':>12s}  {'target':>12s}  met  reference (same run)")
    for name in names:
        for f in results[name]["figures"]:
            met = {True: "yes", False: "NO", None: ""}[f["met"]]
            ref = "" if f["reference"] is None else f"{f['reference']:.3g} {f['unit']}"
            print(f"{name + ': ' + f['name']:58s} {f['value']:12.3g}  {f['target'] or '':>12s}  {met:3s}  {ref}")
    if args.json:
        atomic_write(args.json, json.dumps(results, indent=2))
        print(f"wrote {args.json}")
    return 0
