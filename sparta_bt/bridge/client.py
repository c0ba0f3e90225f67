"""BridgeBackend: the Backend protocol over the bridge, for the executive's side.

The latest state wins (a conflating subscription); commands carry increasing sequence
numbers, and a period without a command sends a heartbeat instead (the state stream is the
other direction's heartbeat). ``step()`` waits for the next state; when none comes for ``timeout`` seconds
(default 0.3) it raises :class:`BridgeError`, so a tree never drives a robot it cannot see.
"""
from __future__ import annotations

import time

import numpy as np
import zmq

from . import protocol as P


class BridgeError(RuntimeError):
    pass


class BridgeBackend:
    def __init__(self, endpoint: str = "tcp://127.0.0.1:5555", keys=None, timeout: float = 0.3):
        if not endpoint.startswith("tcp://") or ":" not in endpoint[6:]:
            raise BridgeError(f"bridge address {endpoint!r}: expected tcp://HOST:PORT")
        host, port = endpoint[6:].rsplit(":", 1)
        self.endpoint, self.host, self.port = endpoint, host, int(port)
        self.timeout = timeout
        self.keys = keys
        self.seq = int(time.time() * 1000)          # increasing across reconnections
        self.state = None
        self.ctx = zmq.Context()
        self._connect()

    def _socket(self, kind, port):
        s = self.ctx.socket(kind)
        s.setsockopt(zmq.LINGER, 0)
        if self.keys is not None:
            from .keys import client_options

            for opt, val in client_options(self.keys).items():
                s.setsockopt(opt, val)
        if kind == zmq.SUB:
            s.setsockopt(zmq.CONFLATE, 1)
            s.setsockopt(zmq.SUBSCRIBE, b"")
        s.connect(f"tcp://{self.host}:{port}")
        return s

    def _connect(self):
        self.sub = self._socket(zmq.SUB, self.port)
        self.push = self._socket(zmq.PUSH, self.port + 1)
        reply = self.request("hello")
        if reply.get("version") != P.VERSION:
            raise BridgeError(f"{self.endpoint} speaks protocol {reply.get('version')}, this side {P.VERSION}")
        d = self.request("describe")
        self.base = np.array(d["base"], float).reshape(4, 4)
        self.control_dt = float(d["dt"])
        self._wait_state(2.0)

    def request(self, kind, **fields) -> dict:
        req = self._socket(zmq.REQ, self.port + 2)
        try:
            self.seq += 1
            req.send(P.encode(kind, self.seq, **fields))
            if not req.poll(1000):
                raise BridgeError(f"no reply from {self.endpoint} (not running, or it refused this client's key)")
            m = P.decode(req.recv(), expect={"reply", "error"})
            if m["type"] == "error":
                raise BridgeError(f"{self.endpoint}: {m.get('reason')}")
            return m
        finally:
            req.close(0)

    def _wait_state(self, timeout):
        if not self.sub.poll(timeout * 1000):
            raise BridgeError(f"no state from {self.endpoint} for {timeout:.1f} s: the robot side is gone")
        self.state = P.decode(self.sub.recv(), expect={"state"})

    def reconnect(self, wait: float) -> bool:
        """Try to reach the robot side again for up to ``wait`` seconds."""
        end = time.monotonic() + wait
        while time.monotonic() < end:
            try:
                for s in (self.sub, self.push):
                    s.close(0)
                self._connect()
                return True
            except (BridgeError, zmq.ZMQError):
                time.sleep(0.2)
        return False

    # ---- Backend protocol --------------------------------------------------------------------
    def joint_state(self):
        return dict(self.state["q"])

    def object_poses(self):
        return {n: np.array(o["pose"], float).reshape(4, 4) for n, o in self.state["objects"].items() if o["valid"]}

    def base_pose(self):
        return self.base

    def _send(self, kind, **fields):
        self.seq += 1
        self.sent = True
        self.push.send(P.encode(kind, self.seq, **fields), zmq.NOBLOCK)

    def command(self, joint_names, positions=None, velocities=None):
        if positions is not None:
            self._send("command", mode="position", names=list(joint_names), values=[float(v) for v in positions])
        else:
            self._send("command", mode="velocity", names=list(joint_names), values=[float(v) for v in velocities])

    def gripper(self, side, action):
        self._send("gripper", side=side, action=action, effort=50.0)

    def holding(self, side):
        return self.state["held"].get(side)

    def time(self):
        return float(self.state.get("sim_time", self.state["t"]))

    def step(self):
        if not getattr(self, "sent", False):
            self._send("heartbeat")          # a waiting tree is still here: keep the watchdog fed
        self.sent = False
        last = self.state["seq"]
        end = time.monotonic() + self.timeout
        while True:
            left = end - time.monotonic()
            if left <= 0 or not self.sub.poll(left * 1000):
                raise BridgeError(f"no state from {self.endpoint} for {self.timeout:.1f} s: the robot side is gone")
            m = P.decode(self.sub.recv(), expect={"state"})
            if m["seq"] != last:
                self.state = m
                return

    def estop(self):
        self._send("estop")

    def close(self):
        for s in (self.sub, self.push):
            s.close(0)
        self.ctx.term()
