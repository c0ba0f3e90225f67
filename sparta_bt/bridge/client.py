"""BridgeBackend: the Backend protocol over the bridge, for the executive's side.

Connecting says ``hello`` and so takes the robot (``takeover=True`` takes it from another
client, which the robot side otherwise refuses); every command and heartbeat carries the
session's token and an increasing sequence number, and a period without a command sends a
heartbeat instead (the state stream is the other direction's heartbeat). The latest state
wins (a conflating subscription). ``step()`` waits for the next state: when none comes for
``timeout`` seconds (default 0.3) it raises :class:`BridgeLost` (the robot side may come
back: :meth:`BridgeBackend.reconnect`), and when the state says another client holds the
robot, :class:`BridgeError`; so a tree never drives a robot it cannot see or does not hold.
A session that lapsed while this side was silent (learning, a stall) is taken back if
nobody else took the robot meanwhile.
"""

from __future__ import annotations

import time

import numpy as np
import zmq

from ..backend import BackendLost
from ..files import LocatedError
from . import protocol as P


class BridgeError(BackendLost, LocatedError):
    """The bridge cannot go on (refused, another protocol, another client holds the robot): ``ENDPOINT: reason``."""

    def __init__(self, endpoint: str, reason: str):
        LocatedError.__init__(self, endpoint, None, reason)


class BridgeLost(BridgeError):
    """No state or no reply from the robot side: it may come back, and reconnecting may help."""

    recoverable = True


def parse_endpoint(endpoint: str) -> tuple[str, int]:
    """(host, port) of ``tcp://HOST:PORT``, or a :class:`BridgeError` saying what is wrong with it."""
    host, _, port = endpoint.removeprefix("tcp://").rpartition(":")
    if not endpoint.startswith("tcp://") or not host:
        raise BridgeError(f"bridge address {endpoint!r}", "expected tcp://HOST:PORT")
    try:
        return host, P.check_port(port)
    except ValueError as exc:
        raise BridgeError(f"bridge address {endpoint!r}", str(exc)) from None


class BridgeBackend:
    """The :class:`~sparta_bt.backend.Backend` of a robot-side server at ``endpoint`` (``tcp://HOST:PORT``)."""

    def __init__(self, endpoint: str = "tcp://127.0.0.1:5555", keys=None, timeout: float = 0.3, takeover: bool = False):
        host, self.port = parse_endpoint(endpoint)
        self.endpoint, self.host = endpoint, host
        self.timeout = timeout
        self.keys = keys
        self.session = self.owner = None
        self.seq = 0  # the session's command sequence number
        self.requests = 0
        self.state = None
        self.ctx = zmq.Context()
        try:
            self._connect(takeover)
        except BaseException:
            self.ctx.destroy(linger=0)  # a context left to the garbage collector can hang in term()
            raise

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

    def _connect(self, takeover: bool = False):
        self.sub = self._socket(zmq.SUB, self.port)
        self.push = self._socket(zmq.PUSH, self.port + 1)
        self.state = None
        self._hello(takeover)
        d = self.request("describe")
        self.base = np.array(d["base"], float).reshape(4, 4)
        j = d["joints"]
        self.limits = {n: float("inf") if v is None else float(v) for n, v in zip(j["names"], j["velocity"])}
        self.control_dt = float(d["dt"])

    def _hello(self, takeover: bool = False):
        """Take the robot (again, in the same session if it still holds), then wait for a state that says so."""
        reply = self.request("hello", takeover=takeover)
        self.session, self.owner, self.seq = reply["session"], reply["owner"], reply["last_seq"]
        self.lease = float(reply["lease"])
        end = time.monotonic() + 2.0
        while self.state is None or self.state["owner"] != self.owner:
            self._wait_state(end, 2.0)
        self.stepped = time.monotonic()

    def request(self, kind, **fields) -> dict:
        """The reply to one request (with this client's session, if it has one)."""
        req = self._socket(zmq.REQ, self.port + 2)
        try:
            self.requests += 1
            req.send(P.encode(kind, self.requests, session=self.session, **fields))
            if not req.poll(1000):
                raise BridgeLost(self.endpoint, "no reply (not running, or it refused this client's key)")
            try:
                m = P.decode(req.recv(), expect={"reply", "error"})
            except P.ProtocolError as exc:
                raise BridgeError(self.endpoint, str(exc)) from None
            if m["type"] == "error":
                raise BridgeError(self.endpoint, str(m.get("reason")))
            return m
        finally:
            req.close(0)

    def _wait_state(self, deadline, waited):
        """The next state into ``self.state``, or :class:`BridgeLost` once ``deadline`` (``waited`` s) passed."""
        left = deadline - time.monotonic()
        if left <= 0 or not self.sub.poll(left * 1000):
            raise BridgeLost(self.endpoint, f"no state for {waited:.1f} s: the robot side is gone")
        try:
            self.state = P.decode(self.sub.recv(), expect={"state"})
        except P.ProtocolError as exc:
            raise BridgeError(self.endpoint, str(exc)) from None

    def reconnect(self, wait: float) -> bool:
        """Try to reach the robot side again, in the same session if it still holds, for up to ``wait`` seconds.

        False at once when the robot side refuses (another client holds the robot).
        """
        end = time.monotonic() + wait
        while time.monotonic() < end:
            try:
                for s in (self.sub, self.push):
                    s.close(0)
                self._connect()
                return True
            except (BridgeLost, zmq.ZMQError):
                time.sleep(0.2)
            except BridgeError:
                return False
        return False

    # ---- Backend protocol --------------------------------------------------------------------
    def joint_state(self):
        """Joint positions by name, from the latest state."""
        return dict(self.state["q"])

    def joint_velocities(self):
        """Joint velocities by name, from the latest state."""
        return dict(self.state.get("qd", {}))

    def velocity_limits(self):
        """The velocity limits the robot side described (and clips every command to)."""
        return dict(self.limits)

    def object_poses(self):
        """World poses (4x4) of the objects the robot side sees now."""
        return {n: np.array(o["pose"], float).reshape(4, 4) for n, o in self.state["objects"].items() if o["valid"]}

    def base_pose(self):
        """The robot base's world pose (4x4), as the robot side described it."""
        return self.base

    def _send(self, kind, **fields):
        self.seq += 1
        self.sent = True
        self.push.send(P.encode(kind, self.seq, session=self.session, **fields), zmq.NOBLOCK)

    def command(self, joint_names, positions=None, velocities=None):
        """Send position (or velocity) targets for the named joints."""
        if positions is not None:
            self._send("command", mode="position", names=list(joint_names), values=[float(v) for v in positions])
        else:
            self._send("command", mode="velocity", names=list(joint_names), values=[float(v) for v in velocities])

    def gripper(self, side, action):
        """Send ``open`` or ``close`` for the gripper of arm ``side`` (what it releases is not known here)."""
        self._send("gripper", side=side, action=action, effort=50.0)

    def holding(self, side):
        """The object the robot side says arm ``side`` holds (``None`` when it cannot tell)."""
        return self.state["held"].get(side)

    def time(self):
        """The robot side's clock (simulated seconds for a simulated robot)."""
        return float(self.state.get("sim_time", self.state["t"]))

    def step(self):
        """Wait for the next state (one control period); :class:`BridgeLost` or :class:`BridgeError` otherwise."""
        quiet = time.monotonic() - self.stepped
        if not getattr(self, "sent", False):
            self._send("heartbeat")  # a waiting tree is still here: keep the watchdog fed
        self.sent = False
        last = self.state["tick"]  # a period: states between two (a command applied at once) do not count
        end = time.monotonic() + self.timeout
        while self.state["tick"] == last:
            self._wait_state(end, self.timeout)
        owner = self.state["owner"]
        if owner is not None and owner != self.owner:
            why = f" while this client was silent for {quiet:.1f} s, longer than the lease ({self.lease:g} s)"
            raise BridgeError(
                self.endpoint,
                f"another client took over the robot (session {owner}){why if quiet > self.lease else ''}",
            )
        if owner is None:  # this side was silent for a lease (learning, a stall): take the robot back
            self._hello()
        self.stepped = time.monotonic()

    def estop(self):
        """Latch the robot side's emergency stop."""
        self._send("estop")

    def close(self):
        """Close the sockets (the robot side's watchdog then stops the arms)."""
        for s in (self.sub, self.push):
            s.close(0)
        self.ctx.term()
