"""The robot side of the bridge: serves a robot (simulated, or the PR2 through ROS) over ZeroMQ.

:class:`RobotServer` runs one loop at ``rate`` Hz: it drains the command socket, keeps the
newest valid command (by sequence number; older or repeated ones are dropped), answers
requests, applies the command within the robot's limits whatever the client sent, steps the
adapter and publishes the state. Safety does not depend on the client:

- a **watchdog** stops the arms (holds them where they are, zero velocity) when no valid
  command or heartbeat arrived for ``watchdog`` seconds (default 0.1);
- position targets are clipped to the joint limits and to what the velocity limits allow in
  one period; velocity commands are clipped to the velocity limits;
- an ``estop`` message stops the arms and latches: commands are ignored until a ``mode``
  request with ``resume``;
- malformed messages are counted and dropped (requests get an ``error`` reply).

Sockets bind to 127.0.0.1 unless told otherwise; with a key folder (``sparta-bt bridge
keygen``) the server uses ZeroMQ CURVE and refuses every client whose public key is not in
``clients/``.
"""
from __future__ import annotations

import time

import numpy as np
import zmq

from . import protocol as P


class SimAdapter:
    """The Backend of a PyBullet world, as the server's robot."""

    def __init__(self, backend, robot):
        self.backend = backend
        self.robot = robot
        names = [n for n in robot.movable_joints if n in backend.world.joint_index]
        self.names = names
        self.lower, self.upper = robot.limits(names, soft=False)
        self.velocity = robot.velocity_limits(names)
        self.dt = backend.control_dt
        self.stopped = False

    def describe(self) -> dict:
        f = lambda a: [float(x) if np.isfinite(x) else None for x in a]  # noqa: E731
        return {"names": self.names, "lower": f(self.lower), "upper": f(self.upper), "velocity": f(self.velocity)}

    def base(self) -> list:
        return [float(x) for x in self.backend.base_pose().reshape(-1)]

    def state(self) -> dict:
        q, qd = self.backend.world.joint_state()
        objects = {n: {"pose": [float(x) for x in T.reshape(-1)], "stamp": self.backend.time(), "valid": True}
                   for n, T in self.backend.object_poses().items()}
        held = {side: self.backend.holding(side) for side in self.robot.arms}
        return {"q": {n: float(q[n]) for n in self.names}, "qd": {n: float(qd[n]) for n in self.names},
                "held": held, "objects": objects, "sim_time": self.backend.time()}

    def apply(self, names, positions):
        self.stopped = False
        self.backend.command(names, positions=positions)

    def gripper(self, side, action):
        self.backend.gripper(side, action)

    def stop(self):
        """Hold every arm joint where it is now."""
        q, _ = self.backend.world.joint_state()
        self.backend.command(self.names, positions=[q[n] for n in self.names])
        self.stopped = True

    def step(self):
        self.backend.step()


class NullAdapter:
    """A robot of ``n`` joints that follows every command at once (for protocol tests and benchmarks)."""

    def __init__(self, n: int = 8, dt: float = 0.002):
        self.names = [f"j{k}" for k in range(n)]
        self.lower, self.upper = np.full(n, -np.pi), np.full(n, np.pi)
        self.velocity = np.full(n, 1e3)
        self.q = np.zeros(n)
        self.qd = np.zeros(n)
        self.dt = dt
        self.stopped = False
        self.t = 0.0

    def describe(self):
        return {"names": self.names, "lower": self.lower.tolist(), "upper": self.upper.tolist(),
                "velocity": self.velocity.tolist()}

    def base(self):
        return np.eye(4).reshape(-1).tolist()

    def state(self):
        return {"q": dict(zip(self.names, self.q.tolist())), "qd": dict(zip(self.names, self.qd.tolist())),
                "held": {}, "objects": {}, "sim_time": self.t}

    def apply(self, names, positions):
        self.stopped = False
        idx = [self.names.index(n) for n in names]
        new = np.array(positions, float)
        self.qd[idx] = (new - self.q[idx]) / self.dt
        self.q[idx] = new

    def gripper(self, side, action):
        pass

    def stop(self):
        self.qd[:] = 0.0
        self.stopped = True

    def step(self):
        self.t += self.dt


class RobotServer:
    def __init__(self, adapter, host: str = "127.0.0.1", port: int = 5555, keys=None, watchdog: float = 0.1,
                 rate: float | None = None, realtime: bool = True):
        self.adapter = adapter
        self.watchdog = watchdog
        self.period = 1.0 / rate if rate else adapter.dt
        self.realtime = realtime
        self.ctx = zmq.Context()
        self.auth = None
        self.sockets = []
        secure = {}
        if keys is not None:
            from .keys import server_options

            self.auth, secure = server_options(self.ctx, keys)
        self.pub = self._bind(zmq.PUB, host, port, secure)
        self.pull = self._bind(zmq.PULL, host, port + 1, secure)
        self.rep = self._bind(zmq.REP, host, port + 2, secure)
        self.poller = zmq.Poller()
        self.poller.register(self.pull, zmq.POLLIN)
        self.poller.register(self.rep, zmq.POLLIN)
        self.seq = 0
        self.last_cmd = -1
        self.last_valid = time.monotonic()
        self.pending = None
        self.estop = False
        self.rejected = 0
        self.running = True
        self.lo = np.where(np.isfinite(adapter.lower), adapter.lower, -np.inf)
        self.hi = np.where(np.isfinite(adapter.upper), adapter.upper, np.inf)
        self.index = {n: k for k, n in enumerate(adapter.names)}

    def _bind(self, kind, host, port, secure):
        s = self.ctx.socket(kind)
        for opt, val in secure.items():
            s.setsockopt(opt, val)
        s.setsockopt(zmq.LINGER, 0)
        if kind == zmq.PUB:
            s.setsockopt(zmq.SNDHWM, 10000)
        s.bind(f"tcp://{host}:{port}")
        self.sockets.append(s)
        return s

    # ---- one loop iteration ---------------------------------------------------------------------
    def _commands(self):
        while True:
            try:
                raw = self.pull.recv(zmq.NOBLOCK)
            except zmq.Again:
                return
            try:
                m = P.decode(raw, expect={"command", "gripper", "stop", "estop", "heartbeat"})
            except P.ProtocolError:
                self.rejected += 1
                continue
            if m["seq"] <= self.last_cmd:          # stale or out of order
                continue
            self.last_cmd = m["seq"]
            self.last_valid = time.monotonic()
            kind = m["type"]
            if kind == "estop":
                self.estop = True
                self.pending = None
                self.adapter.stop()
            elif self.estop or kind == "heartbeat":
                continue
            elif kind == "stop":
                self.pending = None
                self.adapter.stop()
            elif kind == "gripper":
                self.adapter.gripper(m["side"], m["action"])
            else:
                self.pending = m

    def _requests(self):
        while True:
            try:
                raw = self.rep.recv(zmq.NOBLOCK)
            except zmq.Again:
                return
            try:
                m = P.decode(raw, expect={"hello", "describe", "mode"})
            except P.ProtocolError as exc:
                self.rejected += 1
                self.rep.send(P.encode("error", 0, reason=str(exc)))
                continue
            if m["type"] == "hello":
                self.rep.send(P.encode("reply", m["seq"], version=P.VERSION, server="sparta-bt"))
            elif m["type"] == "describe":
                self.rep.send(P.encode("reply", m["seq"], joints=self.adapter.describe(), base=self.adapter.base(),
                                       dt=float(self.adapter.dt)))
            else:
                if m["mode"] == "resume":
                    self.estop = False
                self.rep.send(P.encode("reply", m["seq"], mode=m["mode"], estop=self.estop))

    def _apply(self):
        m = self.pending
        if m is None:
            return
        st = self.adapter.state()
        names = [n for n in m["names"] if n in self.index]
        vals = np.array([v for n, v in zip(m["names"], m["values"]) if n in self.index], float)
        k = np.array([self.index[n] for n in names], int)
        q = np.array([st["q"][n] for n in names])
        vmax = np.where(np.isfinite(self.adapter.velocity[k]), self.adapter.velocity[k], 3.0)
        if m["mode"] == "velocity":
            target = q + np.clip(vals, -vmax, vmax) * self.adapter.dt
        else:
            target = q + np.clip(vals - q, -vmax * self.adapter.dt, vmax * self.adapter.dt)
        target = np.clip(target, self.lo[k], self.hi[k])
        self.adapter.apply(names, target.tolist())

    def tick(self):
        self._commands()
        self._requests()
        if time.monotonic() - self.last_valid > self.watchdog:
            if not self.adapter.stopped:
                self.adapter.stop()
            self.pending = None
        elif not self.estop:
            self._apply()
        self.adapter.step()
        self.seq += 1
        st = self.adapter.state()
        self.pub.send(P.encode("state", self.seq, last_cmd=self.last_cmd, stopped=self.adapter.stopped,
                               estop=self.estop, **st))

    def serve(self, duration: float | None = None):
        start = time.monotonic()
        nxt = start
        try:
            while self.running and (duration is None or time.monotonic() - start < duration):
                self.tick()
                if self.realtime:
                    nxt += self.period
                    delay = nxt - time.monotonic()
                    if delay > 0:
                        time.sleep(delay)
                    else:
                        nxt = time.monotonic()
        finally:
            self.close()

    def close(self):
        for s in self.sockets:
            s.close(0)
        if self.auth is not None:
            self.auth.stop()
        self.ctx.term()
