"""The robot side of the bridge: serves a robot (simulated, or the PR2 through ROS) over ZeroMQ.

:class:`RobotServer` runs one loop at ``rate`` Hz: it drains the command socket, answers
requests, applies the owner's newest command within the robot's limits whatever the client
sent, steps the adapter and publishes the state (``tick``: the periods stepped). Between two
periods it watches its sockets, answers a request at once, and applies an owner's command
as soon as it arrives, publishing the state that follows (the same ``tick``), so a command
reaches the robot without waiting for the next period. While a client holds the robot it
watches them by spinning (``wait="spin"``, the default: one core busy, which it gives up,
``sched_yield``, to any thread waiting for that core, such as ZeroMQ's I/O threads that
carry the messages); with ``wait="poll"``, and while nobody holds the robot, it sleeps in
``poll`` until a message or the next period (no core busy; each message waits for the
thread to wake, about 0.1 ms of median on a 2-core machine). Safety does not depend on the
client:

- **one owner**: ``hello`` gives the robot to a session (a secret token) when nobody holds
  it; commands, heartbeats and ``mode`` requests from any other client are refused. A second
  client gets the robot only by asking ``takeover`` (the robot first stops), or after the
  owner was silent for ``lease`` seconds (default 1);
- a **watchdog** stops the arms (holds them where they are, zero velocity) and drops the
  pending command when the owner sent nothing valid for ``watchdog`` seconds (default 0.1);
  nobody else can feed it;
- ``stop`` and ``estop`` are obeyed from anyone, whatever their sequence number, and latch:
  a stop until the owner asks ``mode`` ``run`` or ``resume``, an e-stop until it asks
  ``resume`` (``mode`` ``idle`` latches a stop too);
- the owner's commands must carry increasing sequence numbers, at most ``MAX_JUMP`` apart;
- the target sent to the robot moves at most the velocity limit's worth per period from the
  last one sent (from where the joints are after a stop), never leads the measured joints by
  more than ``MAX_LEAD`` seconds at the velocity limit (a blocked joint is not pushed ever
  harder) and stays within the joint limits; velocity commands are clipped to the velocity
  limits and integrated the same way; a joint whose measured position is not a number (a
  failed encoder, a joint state with NaN) is not commanded at all (``unmeasured`` counts it)
  nor published (the state leaves it out), and once measured again it waits for a command
  newer than the last one it missed; a joint the adapter held instead of moving (its
  ``apply`` returns the joints it commanded) starts its next target from where it is;
- malformed messages are counted and dropped; every request gets exactly one reply (an
  ``error`` for a malformed or refused one), whatever its frames;
- a peer that does not finish the ZeroMQ handshake within ``handshake`` seconds (default 1)
  is dropped, and raw bytes are never parsed into messages (see :meth:`RobotServer._bind`).

Sockets bind to 127.0.0.1 unless told otherwise; with a key folder (``sparta-bt bridge
keygen``) the server uses ZeroMQ CURVE and refuses every client whose public key is not in
``clients/``.
"""

from __future__ import annotations

import itertools
import math
import os
import secrets
import time
from dataclasses import dataclass, field

import numpy as np
import zmq

from . import protocol as P

sched_yield = getattr(os, "sched_yield", lambda: time.sleep(0))  # POSIX only; elsewhere, the nearest


def _waiting(sock: zmq.Socket) -> bool:
    """Whether a message waits on ``sock`` (asked of ZeroMQ directly: a refused non-blocking receive raises, which
    cost a tenth of a round trip)."""
    return bool(int(sock.getsockopt(zmq.EVENTS)) & zmq.POLLIN)


def _clip(x: float, lo: float, hi: float) -> float:
    """``x`` within ``lo..hi`` as numpy's clip gives it for one float: a bound on a tie (signed zeros), and NaN
    wherever ``x`` or a bound is NaN (Python's ``min`` and ``max`` would drop a NaN bound and so a limit)."""
    x = x if (x != x or x > lo) else lo
    return x if (x != x or x < hi) else hi


class SimAdapter:
    """The Backend of a PyBullet world, as the server's robot."""

    def __init__(self, backend, robot):
        self.backend = backend
        self.robot = robot
        simulated = backend.joint_state()
        names = [n for n in robot.movable_joints if n in simulated]
        self.names = names
        self.lower, self.upper = robot.limits(names, soft=False)
        limits = backend.velocity_limits()  # the simulation's, which may be faster than the URDF's
        self.velocity = np.array([limits.get(n, np.inf) for n in names])
        self.dt = backend.control_dt
        self.stopped = False

    def describe(self) -> dict:
        """Joint names with their hard position limits and velocity limits (``None``: unbounded), for ``describe``."""
        f = lambda a: [float(x) if np.isfinite(x) else None for x in a]  # noqa: E731
        return {"names": self.names, "lower": f(self.lower), "upper": f(self.upper), "velocity": f(self.velocity)}

    def base(self) -> list:
        """The robot base's world pose as 16 floats, row-major."""
        return [float(x) for x in self.backend.base_pose().reshape(-1)]

    def positions(self) -> dict:
        """The measured joint positions by name (what a command is limited against)."""
        q = self.backend.joint_state()
        return {n: float(q[n]) for n in self.names}

    def state(self) -> dict:
        """Joint positions and velocities, what each arm holds, every object's pose (always valid: the simulation
        sees them all) and the simulated time.
        """
        qd = self.backend.joint_velocities()
        objects = {
            n: {"pose": [float(x) for x in T.reshape(-1)], "stamp": self.backend.time(), "valid": True}
            for n, T in self.backend.object_poses().items()
        }
        held = {side: self.backend.holding(side) for side in self.robot.arms}
        return {
            "q": self.positions(),
            "qd": {n: float(qd[n]) for n in self.names},
            "held": held,
            "objects": objects,
            "sim_time": self.backend.time(),
        }

    def apply(self, names, positions):
        """Send position targets for the named joints to the simulation."""
        self.stopped = False
        self.backend.command(names, positions=positions)

    def gripper(self, side, action):
        """Open or close the gripper of arm ``side``."""
        self.backend.gripper(side, action)

    def stop(self):
        """Hold every arm joint where it is now."""
        q = self.backend.joint_state()
        self.backend.command(self.names, positions=[q[n] for n in self.names])
        self.stopped = True

    def step(self):
        """Advance the simulation one control period."""
        self.backend.step()


class NullAdapter:
    """A robot of ``n`` joints that follows every command at once (for protocol tests and benchmarks)."""

    def __init__(self, n: int = 8, dt: float = 0.002):
        self.names = [f"j{k}" for k in range(n)]
        self._index = {name: k for k, name in enumerate(self.names)}
        self.lower, self.upper = np.full(n, -np.pi), np.full(n, np.pi)
        self.velocity = np.full(n, 1e3)
        self.q = np.zeros(n)
        self.qd = np.zeros(n)
        self.q_period = np.zeros(n)  # where the joints were when this period began
        self.dt = dt
        self.stopped = False
        self.t = 0.0

    def describe(self):
        """Its joint names with limits of -pi..pi and velocity limits of 1000, for the ``describe`` reply."""
        return {
            "names": self.names,
            "lower": self.lower.tolist(),
            "upper": self.upper.tolist(),
            "velocity": self.velocity.tolist(),
        }

    def base(self):
        """The identity pose as 16 floats."""
        return np.eye(4).reshape(-1).tolist()

    def positions(self):
        """Joint positions by name."""
        return dict(zip(self.names, self.q.tolist()))

    def state(self):
        """Joint positions and velocities by name, nothing held, no objects, and its clock."""
        return {
            "q": self.positions(),
            "qd": dict(zip(self.names, self.qd.tolist())),
            "held": {},
            "objects": {},
            "sim_time": self.t,
        }

    def apply(self, names, positions):
        """Jump the named joints to ``positions``; their velocities become this period's motion over the period."""
        self.stopped = False
        for name, p in zip(names, positions):  # joint by joint: a command names a few, and numpy's per-call
            k = self._index[name]  # cost on arrays this small was most of this robot's share of a round trip
            self.qd[k] = (float(p) - self.q_period[k]) / self.dt
            self.q[k] = p

    def gripper(self, side, action):
        """Ignore a gripper command (it has no grippers)."""
        pass

    def stop(self):
        """Zero the joint velocities (the joints stay where they are)."""
        self.qd[:] = 0.0
        self.q_period = self.q.copy()
        self.stopped = True

    def step(self):
        """Advance its clock by one period ``dt``."""
        self.t += self.dt
        self.q_period = self.q.copy()


class Refused(Exception):
    """A well-formed message that this client may not send now (the reason goes back to it)."""


@dataclass
class Session:
    """The client that holds the robot: a secret token for its messages, a public id for the state stream."""

    heard: float  # monotonic time of its last valid message
    token: str = field(default_factory=lambda: secrets.token_hex(16))
    id: str = field(default_factory=lambda: secrets.token_hex(4))
    since: float = field(default_factory=time.time)
    seq: int = 0  # its last accepted command sequence number


class RobotServer:
    """Serves ``adapter`` on ``port`` (state), ``port + 1`` (commands), ``port + 2`` (requests), by the module's rules.

    ``watchdog`` and ``lease`` are in seconds; the loop runs every ``1 / rate`` seconds (the adapter's ``dt`` without a
    rate), paced in real time when ``realtime``; ``keys`` is a key folder for CURVE; ``wait`` (``"spin"`` or
    ``"poll"``) is how it waits between periods (the module's docstring).
    """

    WAITS = ("spin", "poll")

    BUDGET = 256  # messages read per socket per tick, in at most a quarter of a period: a flood cannot stall the loop
    MAX_LEAD = 0.2  # s at the velocity limit: how far a target may lead the measured joints

    def __init__(
        self,
        adapter,
        host: str = "127.0.0.1",
        port: int = 5555,
        keys=None,
        watchdog: float = 0.1,
        lease: float = 1.0,
        rate: float | None = None,
        realtime: bool = True,
        handshake: float = 1.0,
        wait: str = "spin",
    ):
        P.check_port(port)
        if wait not in self.WAITS:
            raise ValueError(f"wait: expected one of {', '.join(self.WAITS)}, got {wait!r}")
        self.wait = wait
        self.adapter = adapter
        self.watchdog = watchdog
        self.lease = lease
        self.handshake = handshake
        self.period = 1.0 / rate if rate else adapter.dt
        self.realtime = realtime
        self.ctx = zmq.Context()
        self.auth = None
        self.sockets: list[zmq.Socket] = []
        secure = {}
        if keys is not None:
            from .keys import server_options

            self.auth, secure = server_options(self.ctx, keys)
        self.pub = self._bind(zmq.PUB, host, port, secure)
        self.pull = self._bind(zmq.PULL, host, port + 1, secure)
        self.router = self._bind(zmq.ROUTER, host, port + 2, secure)
        self.seq = 0
        self.ticks = 0  # robot periods stepped
        self.owner: Session | None = None
        self.pending: dict | None = None
        self.estop = False
        self.stop_latched = False
        self.rejected = 0  # malformed messages
        self.refused = 0  # well-formed ones from a client that may not send them
        self.unmeasured = 0  # joints commanded while their measured position was not a number (left alone)
        self.running = True
        self.lo = np.where(np.isfinite(adapter.lower), adapter.lower, -np.inf)
        self.hi = np.where(np.isfinite(adapter.upper), adapter.upper, np.inf)
        self.index = {n: k for k, n in enumerate(adapter.names)}
        self.sent = np.full(len(adapter.names), np.nan)  # each joint's target at the last period (NaN: a stop since)
        # per joint, the seq of the last command it went unmeasured under: measured again, it waits for a newer
        # one (the executive halts when a joint it needs is lost, so an older target would be stale)
        self.lost_seq = np.full(len(adapter.names), -1, np.int64)
        self.applied = np.full(len(adapter.names), np.nan)  # the last target sent at all (a period's or between)

    def _bind(self, kind, host, port, secure):
        """A bound socket that drops peers which do not finish the handshake in time.

        With ZAP on (CURVE turns it on; without keys a ZAP domain does) libzmq refuses
        pre-ZMTP-3 peers, so raw bytes sent to a port are never read as ZMTP/1.0 frames, and
        then as messages; a frame above 1 MiB closes its connection before it is buffered.
        """
        s = self.ctx.socket(kind)
        for opt, val in secure.items():
            s.setsockopt(opt, val)
        if not secure:
            s.setsockopt(zmq.ZAP_DOMAIN, b"sparta-bt")
        s.setsockopt(zmq.HANDSHAKE_IVL, int(self.handshake * 1000))
        s.setsockopt(zmq.MAXMSGSIZE, P.MAX_BYTES)
        s.setsockopt(zmq.LINGER, 0)
        if kind == zmq.PUB:
            s.setsockopt(zmq.SNDHWM, 10000)
        s.bind(f"tcp://{host}:{port}")
        self.sockets.append(s)
        return s

    # ---- one loop iteration ---------------------------------------------------------------------
    def _hold(self):
        """Hold the arms where they are and forget the pending command."""
        self.pending = None
        self.sent[:] = self.applied[:] = np.nan
        self.lost_seq[:] = -1
        self.adapter.stop()

    def _owner_sent(self, m) -> Session:
        """The owner's session, if ``m`` carries its token; else :class:`Refused`."""
        s = self.owner
        token = m.get("session")
        if s is None or not isinstance(token, str) or not secrets.compare_digest(token.encode(), s.token.encode()):
            raise Refused("this client does not hold the robot (say hello first)")
        return s

    def _commands(self) -> bool:
        """Read the commands waiting, for at most a quarter of a period; whether one of the owner's was accepted (to
        apply at once). A command is read whole only once its envelope says it comes from the owner (or is a stop):
        a flood of large commands from anyone else costs their unpacking only."""
        accepted = False
        deadline = time.monotonic() + self.period / 4
        for _ in range(self.BUDGET):
            if not _waiting(self.pull) or time.monotonic() > deadline:
                return accepted
            raw = self.pull.recv(zmq.NOBLOCK)
            try:
                m = P.decode(raw, expect=P.COMMANDS, body=False)
                kind = m["type"]
                if kind not in ("stop", "estop"):
                    s = self._owner_sent(m)
                P.check_body(m)
            except P.ProtocolError:
                self.rejected += 1
                continue
            except Refused:
                self.refused += 1
                continue
            if kind in ("stop", "estop"):  # from anyone, whatever its seq: a stop button always works
                if kind == "estop":
                    self.estop = True
                else:
                    self.stop_latched = True
                self._hold()
                continue
            if not s.seq < m["seq"] <= s.seq + P.MAX_JUMP:  # stale, repeated or a jump
                self.refused += 1
                continue
            s.seq, s.heard = m["seq"], time.monotonic()
            if kind == "heartbeat" or self.estop or self.stop_latched:
                continue
            if kind == "gripper":
                self.adapter.gripper(m["side"], m["action"])
            else:
                self.pending = m
            accepted = True
        return accepted

    def _requests(self):
        deadline = time.monotonic() + self.period / 4
        for _ in range(self.BUDGET):
            if not _waiting(self.router) or time.monotonic() > deadline:
                return
            frames = self.router.recv_multipart(zmq.NOBLOCK)
            # REQ peers put an empty delimiter after the envelope; a DEALER may not: then the envelope is the id
            cut = frames.index(b"", 1) + 1 if b"" in frames[1:] else 1
            envelope, body = frames[:cut], frames[cut:]
            try:
                if len(body) != 1:
                    raise P.ProtocolError(f"expected a request of one frame, got {len(body)}")
                reply = self._answer(P.decode(body[0], expect=P.REQUESTS))
            except P.ProtocolError as exc:
                self.rejected += 1
                reply = P.encode("error", 0, reason=str(exc))
            except Refused as exc:
                self.refused += 1
                reply = P.encode("error", 0, reason=str(exc))
            self.router.send_multipart(envelope + [reply])  # to a peer that is gone (or not reading): dropped

    def _answer(self, m) -> bytes:
        kind, seq = m["type"], m["seq"]
        if kind == "describe":
            return P.encode(
                "reply", seq, joints=self.adapter.describe(), base=self.adapter.base(), dt=float(self.adapter.dt)
            )
        if kind == "hello":
            s = self._hello(m)
            return P.encode(
                "reply",
                seq,
                version=P.VERSION,
                server="sparta-bt",
                session=s.token,
                owner=s.id,
                last_seq=s.seq,
                watchdog=self.watchdog,
                lease=self.lease,
            )
        s = self._owner_sent(m)
        s.heard = time.monotonic()
        if m["mode"] == "idle":
            self.stop_latched = True
            self._hold()
        else:
            self.stop_latched = False
            if m["mode"] == "resume":
                self.estop = False
        return P.encode("reply", seq, mode=m["mode"], estop=self.estop, stop_latched=self.stop_latched)

    def _hello(self, m) -> Session:
        """The session ``m`` gets: its own again, a new one if the robot is free, or by takeover."""
        now, s = time.monotonic(), self.owner
        if s is not None and m.get("session") == s.token:
            s.heard = now
            return s
        if s is not None:
            if not m.get("takeover"):
                since = time.strftime("%H:%M:%S", time.localtime(s.since))
                raise Refused(
                    f"the robot is held by another client (session {s.id}, since {since}); "
                    "pass takeover (sparta-bt run --takeover) to take it"
                )
            self._hold()
        self.owner = Session(heard=now)
        return self.owner

    def _apply(self, period_end: bool = True):
        """Send the pending command to the robot, within its limits; ``period_end``: as this period's target.

        Applied at once (between periods) or at a period's end, a target is within one period's motion
        of the last period's: commands arriving faster than the robot's period never add up to more.
        """
        m = self.pending
        if m is None:
            return
        q = self.adapter.positions()  # not the whole state: a robot's objects are not needed here
        # the shorter of the robot's period and the loop's: a faster loop than the robot
        # (a real robot is not stepped) must not move a joint more than its limit allows
        dt = min(self.adapter.dt, self.period)
        velocity = m["mode"] == "velocity"
        names, targets, rows = [], [], []
        # joint by joint in floats: a command names a few joints, and numpy's per-call cost on arrays this small
        # was most of the round trip (90 us of it)
        for n, v in zip(m["names"], m["values"]):
            k = self.index.get(n)
            if k is None:
                continue
            qk, vmax = float(q[n]), float(self.adapter.velocity[k])
            if not math.isfinite(qk):  # not measured: where the joint is is unknown, so it is not moved
                self.unmeasured += 1
                self.sent[k] = self.applied[k] = np.nan  # once measured again, the next target starts there
                self.lost_seq[k] = m["seq"]
                continue
            if m["seq"] <= self.lost_seq[k]:  # measured again, but this target came while it was not
                continue
            vmax = vmax if math.isfinite(vmax) else 3.0
            step = vmax * dt
            # from the last target, not from the measured joints: a joint tracking its target lags it
            # (by more than one period's motion at speed, or under gravity), and a target pulled back
            # to the measured position every period would never be reached
            last = float(self.sent[k])
            # after a stop: where the joints were when the first command came
            last = last if math.isfinite(last) else qk
            prev = float(self.applied[k])
            prev = prev if math.isfinite(prev) else last
            if velocity:
                target = last + _clip(v, -vmax, vmax) * dt
            else:
                target = last + _clip(v - last, -step, step)
            target = _clip(target, prev - step, prev + step)  # a reversal within a period: no faster either
            lead = vmax * self.MAX_LEAD
            target = _clip(_clip(target, qk - lead, qk + lead), float(self.lo[k]), float(self.hi[k]))
            names.append(n)
            targets.append(float(target))
            rows.append((k, last))
        taken = self.adapter.apply(names, targets)  # the joints the robot took a target for (None: all)
        held = set() if taken is None else set(names) - set(taken)
        # after all of them, so that a joint named twice has both targets from one last target
        for n, (k, last), target in zip(names, rows, targets):
            if n in held:  # the robot held it instead (a ROS arm with a joint nobody measures): start from the joint
                self.sent[k] = self.applied[k] = np.nan
                continue
            self.applied[k] = target
            self.sent[k] = target if period_end else last

    def tick(self):
        """One loop iteration: read commands and requests, then step the robot and publish its state.

        In between it frees the robot when the owner's lease ran out, stops the arms when the watchdog ran out, and
        otherwise applies the pending command unless a stop is latched.
        """
        self._commands()
        self._requests()
        now, s = time.monotonic(), self.owner
        if s is not None and now - s.heard > self.lease:  # the owner is gone: the robot is free again
            self.owner = s = None
        if s is None or now - s.heard > self.watchdog:
            if not self.adapter.stopped:
                self.adapter.stop()
            self.pending = None
            self.sent[:] = self.applied[:] = np.nan
            self.lost_seq[:] = -1
        elif not (self.estop or self.stop_latched):
            self._apply()
        self.adapter.step()
        self.ticks += 1
        self._publish()

    def _publish(self):
        """Publish the robot's state now."""
        s = self.owner
        self.seq += 1
        st = self.adapter.state()
        # a joint not measured now (NaN: a failed encoder) is left out, and so is an object whose pose is not
        # finite: the client then knows they are not, a run that does not use them goes on, and the message's
        # numbers are all finite (it refuses a state that has others)
        q, qd, objects = st["q"], st["qd"], st["objects"]
        if not all(map(math.isfinite, itertools.chain(q.values(), qd.values()))):
            q = {n: v for n, v in q.items() if math.isfinite(v)}
            qd = {n: v for n, v in qd.items() if n in q and math.isfinite(v)}
            st = {**st, "q": q, "qd": qd}
        if not all(all(map(math.isfinite, o["pose"])) for o in objects.values()):
            st = {**st, "objects": {n: o for n, o in objects.items() if all(map(math.isfinite, o["pose"]))}}
        self.pub.send(
            P.encode(
                "state",
                self.seq,
                tick=self.ticks,
                last_cmd=s.seq if s else -1,
                owner=s.id if s else None,
                stopped=self.adapter.stopped,
                estop=self.estop,
                stop_latched=self.stop_latched,
                **st,
            )
        )

    def _between(self, until: float) -> None:
        """Until ``until`` (monotonic s): answer requests at once, and apply each command of the owner as it
        arrives (publishing the state that follows it)."""
        poller = self._poller
        while self.running:
            left = until - time.monotonic()
            if left <= 0:
                return
            # spinning only for a client that holds the robot; polling in whole ms, so that the last one spins and
            # never oversleeps the period
            timeout = 0 if (self.wait == "spin" and self.owner is not None) else int(left * 1000)
            ready = dict(poller.poll(timeout))
            if not ready:
                if timeout == 0:  # spinning: the core to a thread waiting for it (ZeroMQ's I/O threads, say)
                    sched_yield()
                continue
            if self.router in ready:
                self._requests()
            if self.pull in ready and self._commands():
                s = self.owner
                if s is not None and not (self.estop or self.stop_latched):
                    self._apply(period_end=False)
                    self._publish()

    def serve(self, duration: float | None = None):
        """Run :meth:`tick` every period until ``running`` is cleared or ``duration`` seconds passed, then close."""
        start = time.monotonic()
        nxt = start
        self._poller = zmq.Poller()
        self._poller.register(self.pull, zmq.POLLIN)
        self._poller.register(self.router, zmq.POLLIN)
        try:
            while self.running and (duration is None or time.monotonic() - start < duration):
                self.tick()
                if self.realtime:
                    nxt += self.period
                    if nxt > time.monotonic():
                        self._between(nxt)
                    else:
                        nxt = time.monotonic()
        finally:
            self.close()

    def close(self):
        """Close the sockets, stop the authenticator and terminate the ZeroMQ context."""
        for s in self.sockets:
            s.close(0)
        if self.auth is not None:
            self.auth.stop()
        self.ctx.term()
