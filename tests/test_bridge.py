"""The ZeroMQ bridge: protocol, the robot side's safety, the executive through real sockets."""

import json
import signal
import socket
import subprocess
import sys
import threading
import time
import types

import msgpack
import numpy as np
import pytest
import zmq
from conftest import ROOT
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from sparta_bt.bridge import protocol as P
from sparta_bt.bridge.client import BridgeBackend, BridgeError, BridgeLost
from sparta_bt.bridge.server import NullAdapter, RobotServer
from sparta_bt.testing import free_port

EYE = [float(x) for x in np.eye(4).reshape(-1)]
VALID = [
    P.encode("command", 3, session="ab" * 16, mode="position", names=["a", "b"], values=[0.1, 0.2]),
    P.encode("gripper", 4, session="ab" * 16, side="right", action="close", effort=10.0),
    P.encode("hello", 1, takeover=True),
    P.encode("mode", 2, session="ab" * 16, mode="resume"),
    P.encode("heartbeat", 5, session="ab" * 16),
    P.encode("estop", 0),
    P.encode("describe", 7),
    P.encode(
        "state",
        9,
        q={"a": 1.0},
        qd={"a": 0.0},
        held={"right": None},
        last_cmd=3,
        owner="1234abcd",
        stopped=False,
        estop=False,
        stop_latched=True,
        tick=4,
        objects={"cup": {"pose": EYE, "stamp": 1.0, "valid": True}},
    ),
]


def test_every_message_type_round_trips():
    for raw in VALID:
        m = P.decode(raw)
        assert m["v"] == P.VERSION and isinstance(m["seq"], int)


def test_the_decoder_refuses_sequence_numbers_beyond_2_53():
    assert P.decode(P.encode("heartbeat", P.MAX_SEQ - 1))["seq"] == P.MAX_SEQ - 1
    for seq in (P.MAX_SEQ, 2**63, 2**64 - 1, -1):
        with pytest.raises(P.ProtocolError, match="seq"):
            P.decode(msgpack.packb({"v": P.VERSION, "type": "heartbeat", "seq": seq, "t": 1.0}))


def mutate(data: st.DataObject) -> bytes:
    kind = data.draw(st.sampled_from(["bytes", "truncate", "version", "field", "type", "nan"]))
    base = data.draw(st.sampled_from(VALID))
    if kind == "bytes":
        return data.draw(st.binary(max_size=200))
    if kind == "truncate":
        return base[: data.draw(st.integers(0, len(base) - 1))]
    m = msgpack.unpackb(base, raw=False)
    if kind == "version":
        m["v"] = data.draw(st.sampled_from([0, 1, 3, 99, "2", None]))
    elif kind == "type":
        m["type"] = data.draw(st.sampled_from(["stat", "", 7, None, "COMMAND", "x" * 10000]))
    elif kind == "nan":
        m["t"] = float("nan")
    else:
        key = data.draw(st.sampled_from(sorted(k for k in m if k not in ("v", "type"))))
        m[key] = data.draw(st.sampled_from(JUNK))
    return msgpack.packb(m, use_bin_type=True)


JUNK = [None, "x", -1, [1, "a"], {"a": "b"}, 1e400, True, 2**53, 2**63, "s" * 65, b"\x00"]


@settings(max_examples=600, deadline=None, derandomize=True)
@given(data=st.data())
def test_malformed_messages_are_rejected_with_protocol_errors_only(data):
    raw = mutate(data)
    try:
        P.decode(raw)
    except P.ProtocolError as exc:
        assert len(str(exc)) < 200  # an error reply never echoes a large field back
    # anything else propagates and fails the test


class Robot:
    """A NullAdapter server in a thread of this process, for tests that look inside it."""

    def __init__(self, **kw):
        self.port = free_port()
        kw = {"rate": 200.0, "watchdog": 0.1, "lease": 0.5, **kw}
        adapter = kw.pop("adapter", None) or NullAdapter(dt=1.0 / kw["rate"])
        self.server = RobotServer(adapter, port=self.port, **kw)
        self.thread = threading.Thread(target=self.server.serve, daemon=True)
        self.thread.start()
        self.address = f"tcp://127.0.0.1:{self.port}"

    @property
    def q(self):
        return float(self.server.adapter.q[0])

    def ticks(self, n: int = 3):
        """Wait for ``n`` more loop iterations."""
        end = self.server.ticks + n
        while self.server.ticks < end and self.thread.is_alive():
            time.sleep(0.001)

    def stop(self):
        self.server.running = False
        self.thread.join(5)


@pytest.fixture
def robot():
    r = Robot()
    yield r
    assert r.thread.is_alive(), "the server died"
    r.stop()


class Raw:
    """Bare sockets to a server: what any other process that reaches its ports can send."""

    def __init__(self, port):
        self.port = port
        self.ctx = zmq.Context()
        self.push = self._socket(zmq.PUSH, 1)

    def _socket(self, kind, offset):
        s = self.ctx.socket(kind)
        s.setsockopt(zmq.LINGER, 0)
        s.connect(f"tcp://127.0.0.1:{self.port + offset}")
        return s

    def send(self, kind, seq, **fields):
        self.push.send(P.encode(kind, seq, **fields))

    def request(self, frames, kind=zmq.REQ, wait=2.0):
        """Every reply (a list of frames) that comes back to one request."""
        s = self._socket(kind, 2)
        try:
            s.send_multipart(frames)
            replies = []
            while s.poll(wait * 1000 if not replies else 100):
                replies.append(s.recv_multipart())
                if kind == zmq.REQ:
                    break
            return replies
        finally:
            s.close(0)

    def ask(self, kind, **fields) -> dict:
        (reply,) = self.request([P.encode(kind, 1, **fields)])
        return P.decode(reply[-1])

    def close(self):
        self.push.close(0)
        self.ctx.term()


def test_fuzzed_sockets_never_take_the_server_down(robot):
    server = robot.server
    raw = Raw(robot.port)
    rng = np.random.default_rng(0)
    bad = []
    for k in range(500):
        base = VALID[k % len(VALID)]
        choice = k % 4
        if choice == 0:
            bad.append(rng.bytes(int(rng.integers(0, 100))))
        elif choice == 1:
            bad.append(base[: int(rng.integers(0, len(base)))])
        elif choice == 2:
            m = msgpack.unpackb(base, raw=False)
            m["v"] = 7
            bad.append(msgpack.packb(m))
        else:
            bad.append(P.encode("command", 10, mode="fly", names=["j0"], values=[1.0]))
    for b in bad:
        raw.push.send(b)
    for b in bad[:50]:  # requests too: each gets an error reply
        (reply,) = raw.request([b])
        assert P.decode(reply[-1])["type"] == "error"
    robot.ticks(5)
    client = BridgeBackend(robot.address)
    assert client.request("hello")["version"] == P.VERSION  # still serving
    assert server.rejected + server.refused >= 550  # turned away (a malformed command of no session: refused)
    client.close()
    raw.close()


def test_a_flood_of_large_commands_from_another_client_does_not_stall_the_loop():
    """A client without the robot pushes a hundred commands of 1 MB (33,000 names). Each was read whole before its
    session was looked at, up to 256 a tick: one tick took most of a second, the watchdog stood still with it. Now
    a command from anyone but the owner is read no further than its envelope, and a tick reads commands for at
    most a quarter of a period; the next ticks read the rest, and every one is turned away."""
    port = free_port()
    server = RobotServer(NullAdapter(dt=1.0 / 60.0), port=port, rate=60.0)
    raw = Raw(port)
    try:
        names = ["j0"] * 33000
        big = msgpack.packb(
            {
                "v": P.VERSION,
                "type": "command",
                "seq": 1,
                "t": 0.0,
                "mode": "position",
                "names": names,
                "values": [0.0] * len(names),
                "session": "x" * 32,
            },
            use_bin_type=True,
        )
        assert len(big) < P.MAX_BYTES
        for _ in range(100):
            raw.push.send(big)
        time.sleep(0.5)  # all of them queued at the server
        longest, ticks = 0.0, 0
        while server.refused + server.rejected < 100 and ticks < 1000:
            t = time.perf_counter()
            server.tick()
            longest, ticks = max(longest, time.perf_counter() - t), ticks + 1
        assert server.refused == 100 and server.rejected == 0
        assert longest < 0.1, (  # a stall of the loop, not a slow machine
            f"one tick took {longest * 1e3:.0f} ms, the period is {server.period * 1e3:.0f} ms"
        )
    finally:
        raw.close()
        server.close()


def test_every_request_gets_exactly_one_reply_whatever_its_frames(robot):
    """Hole 1: a two-frame request used to kill the server (REP: 'Operation cannot be accomplished')."""
    raw = Raw(robot.port)
    hello = P.encode("hello", 1)
    (reply,) = raw.request([hello, b"x"])  # REQ, two frames: the report's message
    m = P.decode(reply[-1])
    assert m["type"] == "error" and "one frame" in m["reason"]
    for frames, kind in [
        ([b""], zmq.REQ),  # an empty body
        ([hello, b"x", b"y"], zmq.REQ),
        ([b"", hello, b"x"], zmq.DEALER),  # REQ-like envelope, two frames
        ([b""], zmq.DEALER),  # a delimiter and nothing after it
        ([b"x", b"y"], zmq.DEALER),
    ]:  # no delimiter, two frames
        replies = raw.request(frames, kind)
        assert len(replies) == 1 and P.decode(replies[0][-1])["type"] == "error", frames
    replies = raw.request([P.encode("describe", 5)], zmq.DEALER)  # no delimiter: the same envelope back
    assert len(replies) == 1 and len(replies[0]) == 1 and P.decode(replies[0][0])["joints"]["names"][0] == "j0"
    replies = raw.request([b"", P.encode("describe", 6)], zmq.DEALER)
    assert len(replies) == 1 and replies[0][0] == b"" and P.decode(replies[0][1])["seq"] == 6
    assert raw.ask("hello")["session"]
    assert robot.thread.is_alive() and robot.server.rejected == 6
    raw.close()


def steps(client, n=5, **command):
    for _ in range(n):
        if command:
            client.command(["j0"], **command)
        client.step()


def test_stop_and_estop_work_from_anyone_whatever_their_seq_and_latch(robot):
    """Hole 2: a heartbeat with seq 2**63 used to make every later command, the e-stop included, stale."""
    server = robot.server
    owner = BridgeBackend(robot.address)
    raw = Raw(robot.port)
    raw.send("heartbeat", 2**63)  # refused by the decoder
    raw.send("heartbeat", 2**63, session=owner.session)
    raw.send("heartbeat", P.MAX_SEQ, session=owner.session)
    robot.ticks()
    assert server.rejected == 3
    good = owner.seq
    owner.seq += P.MAX_JUMP  # the owner's own jump past the bound: refused
    steps(owner, 1, positions=[1.0])
    assert robot.q == 0.0 and server.owner.seq == good
    owner.seq = good
    steps(owner, 3, positions=[0.5])
    assert robot.q == 0.5

    raw.send("estop", 10)  # no session, any seq: the report's e-stop
    robot.ticks()
    steps(owner, 3, positions=[1.0])
    assert owner.state["estop"] and owner.state["stopped"] and robot.q == 0.5
    assert raw.ask("mode", mode="resume")["type"] == "error"  # only the owner clears it ...
    assert raw.ask("mode", mode="resume", session=owner.owner)["type"] == "error"  # (its public id is no token)
    assert owner.request("mode", mode="run")["estop"] is True  # ... and only with resume
    steps(owner, 3, positions=[1.0])
    assert robot.q == 0.5
    assert owner.request("mode", mode="resume")["estop"] is False
    steps(owner, 3, positions=[1.0])
    assert robot.q == 1.0

    raw.send("stop", P.MAX_SEQ - 1, session="not a session")  # a stop latches until run or resume
    robot.ticks()
    steps(owner, 3, positions=[0.0])
    assert owner.state["stop_latched"] and robot.q == 1.0
    assert owner.request("mode", mode="run")["stop_latched"] is False
    steps(owner, 3, positions=[0.0])
    assert robot.q == 0.0
    assert owner.request("mode", mode="idle")["stop_latched"] is True  # idle latches a stop too
    steps(owner, 3, positions=[1.0])
    assert robot.q == 0.0
    owner.close()
    raw.close()


def test_only_the_owner_feeds_the_watchdog_which_drops_the_command(robot):
    """Hole 3: heartbeats from another process used to keep a dead client's velocity command moving the robot."""
    server = robot.server
    owner = BridgeBackend(robot.address)
    steps(owner, 3, velocities=[0.5])
    assert server.adapter.qd[0] == pytest.approx(0.5)
    other = Raw(robot.port)
    fakes = [None, "0" * 32, owner.owner, owner.session[:-1]]  # no session, a made-up one, the public id
    last = time.monotonic()  # the owner falls silent here
    k = 0
    while not server.adapter.stopped and time.monotonic() - last < 1.0:
        k += 1
        other.send("heartbeat", owner.seq + k, session=fakes[k % len(fakes)])
        time.sleep(0.002)
    assert server.adapter.stopped and time.monotonic() - last < server.watchdog + 0.05
    q = robot.q
    for j in range(50):  # more of them change nothing
        other.send("heartbeat", owner.seq + k + j, session=fakes[j % len(fakes)])
        time.sleep(0.004)
    assert robot.q == q and np.all(server.adapter.qd == 0) and server.pending is None
    steps(owner, 10)  # the owner is back, heartbeats only:
    assert robot.q == q and owner.state["stopped"]  # the dropped command stays dropped
    steps(owner, 3, velocities=[0.5])
    assert robot.q > q
    assert server.refused >= k + 50
    owner.close()
    other.close()


def test_one_owner_takeover_and_lease(robot):
    """Hole 4: anyone used to command the robot, and a second client's hello used to succeed silently."""
    server = robot.server
    raw = Raw(robot.port)
    for k in range(1, 20):  # never said hello
        raw.send("command", k, mode="position", names=["j0"], values=[1.0])
    robot.ticks()
    assert robot.q == 0.0 and server.refused == 19 and server.owner is None
    first = BridgeBackend(robot.address)
    steps(first, 3, positions=[0.5])
    assert robot.q == 0.5 and first.state["owner"] == first.owner
    with pytest.raises(
        BridgeError,
        match=rf"held by another client \(session {first.owner}, since [0-9:]+\); "
        "pass takeover",
    ) as refused:
        BridgeBackend(robot.address)
    assert first.session not in str(refused.value)  # the token stays secret
    second = BridgeBackend(robot.address, takeover=True)
    assert second.owner != first.owner and server.adapter.stopped  # the robot stopped first
    first.command(["j0"], positions=[1.0])
    with pytest.raises(BridgeError, match="another client took over the robot") as took:
        first.step()
    assert not isinstance(took.value, BridgeLost)  # nothing to wait for: the tree halts
    assert robot.q == 0.5
    t = time.monotonic()
    assert first.reconnect(5.0) is False and time.monotonic() - t < 1.5  # refused at once
    steps(second, 3, positions=[0.25])
    assert robot.q == 0.25
    time.sleep(server.lease + 0.1)  # the owner falls silent for its lease
    assert server.owner is None
    third = BridgeBackend(robot.address)  # a new hello gets the robot
    steps(third, 3, positions=[0.0])
    assert robot.q == 0.0
    with pytest.raises(BridgeError, match=r"took over the robot \(session [0-9a-f]+\) while this client was silent"):
        second.step()
    time.sleep(server.lease + 0.1)  # a lapsed session is taken back if free
    steps(third, 3, positions=[0.5])
    assert robot.q == 0.5
    for c in (first, second, third):
        c.close()
    raw.close()


def _targets_by_numpy(server, m):
    """The limited targets of command ``m`` as arrays, the rules of RobotServer._apply written with numpy (the oracle
    the server's joint-by-joint floats must match bit for bit); returns (names, targets, sent, applied) after it."""
    sent, applied, a = server.sent.copy(), server.applied.copy(), server.adapter
    measured = {n for n, x in a.state()["q"].items() if np.isfinite(x)}  # an unmeasured joint is not commanded
    for n in m["names"]:
        if n in server.index and n not in measured:  # and its next target starts from where it is then
            sent[server.index[n]] = applied[server.index[n]] = np.nan
    names = [n for n in m["names"] if n in server.index and n in measured]
    vals = np.array([v for n, v in zip(m["names"], m["values"]) if n in server.index and n in measured], float)
    k = np.array([server.index[n] for n in names], int)
    q = np.array([a.state()["q"][n] for n in names])
    vmax = np.where(np.isfinite(a.velocity[k]), a.velocity[k], 3.0)
    dt = min(a.dt, server.period)
    last = np.where(np.isfinite(sent[k]), sent[k], q)
    sent[k] = last
    prev = np.where(np.isfinite(applied[k]), applied[k], last)
    if m["mode"] == "velocity":
        target = last + np.clip(vals, -vmax, vmax) * dt
    else:
        target = last + np.clip(vals - last, -vmax * dt, vmax * dt)
    target = np.clip(target, prev - vmax * dt, prev + vmax * dt)
    lead = vmax * server.MAX_LEAD
    target = np.clip(np.clip(target, q - lead, q + lead), server.lo[k], server.hi[k])
    applied[k] = target
    return names, target, sent, applied


def test_the_limited_targets_are_the_numpy_rules_bit_for_bit():
    """Random robots (infinite velocity limits, one-sided and signed-zero joint limits), commands (position and
    velocity, unknown and repeated names) and states (after stops, a joint exactly at a limit, a joint measured as
    NaN, joints the robot held instead of moving): the targets sent, and the server's last and applied targets, are
    bit for bit those of the rules written with numpy arrays; no target is ever NaN."""
    rng = np.random.default_rng(7)
    choose = lambda *xs: xs[rng.integers(len(xs))]  # noqa: E731
    seen_in_all = 0
    for case in range(40):
        n = int(rng.integers(1, 6))
        adapter = NullAdapter(n=n, dt=float(choose(0.002, 0.01, 1 / 60)))
        adapter.velocity = np.array([choose(np.inf, 0.5, 2.0, float(rng.uniform(0.01, 4))) for _ in range(n)])
        adapter.lower = np.array([choose(-np.inf, -0.0, float(rng.uniform(-2, 0))) for _ in range(n)])
        adapter.upper = np.array([choose(np.inf, 0.0, float(rng.uniform(0, 2))) for _ in range(n)])
        server = RobotServer(adapter, port=free_port(), rate=float(choose(100.0, 500.0)), realtime=False)
        unmeasured_seen = 0
        sent_to: list = []
        holds: list = []  # the joints the robot holds instead of moving, this command (as a ROS arm may)

        def apply(names, positions, f=adapter.apply, log=sent_to, held=holds):
            log.append((names, positions))
            f(names, positions)
            return [x for x in names if x not in held] if held else None

        adapter.apply = apply
        try:
            for seq in range(50):
                holds[:] = [x for x in adapter.names if rng.random() < 0.1]
                if rng.random() < 0.1:  # a stop: the next command starts from where the joints are
                    server.sent[:] = server.applied[:] = np.nan
                if rng.random() < 0.1:
                    adapter.q[:] = np.where(
                        (rng.random(n) < 0.5) & np.isfinite(adapter.lower), adapter.lower, adapter.q
                    )
                unmeasured = rng.random() < 0.15
                if unmeasured:  # a failed encoder: the joint is not moved, whatever the command
                    broken = int(rng.integers(n))
                    adapter.q[broken] = np.nan
                pool = [*adapter.names, "unknown"]
                names = [pool[int(i)] for i in rng.integers(len(pool), size=int(rng.integers(1, 2 * n + 2)))]
                values = [float(choose(0.0, -0.0, rng.normal(0, 2))) for _ in names]
                m = {"seq": seq, "mode": choose("position", "velocity"), "names": names, "values": values}
                want_names, want, want_sent, want_applied = _targets_by_numpy(server, m)
                server.pending, period_end = m, bool(rng.random() < 0.5)
                server._apply(period_end=period_end)
                got_names, got = sent_to.pop()
                if period_end:
                    want_sent[[server.index[x] for x in want_names]] = want
                for x in holds:  # held: its next target starts from where the joint is
                    if x in want_names:
                        want_sent[server.index[x]] = want_applied[server.index[x]] = np.nan
                unmeasured_seen += bool(unmeasured and adapter.names[broken] in names)
                assert got_names == want_names
                assert np.array_equal(np.array(got, float), want, equal_nan=True)
                assert np.signbit(np.array(got, float)).tolist() == np.signbit(want).tolist()
                assert np.array_equal(server.sent, want_sent, equal_nan=True), case
                assert np.array_equal(server.applied, want_applied, equal_nan=True), case
                assert np.isfinite(np.array(got, float)).all()
                if unmeasured:
                    assert adapter.names[broken] not in got_names
                    adapter.q[broken] = 0.0
                adapter.step()
            assert server.unmeasured >= unmeasured_seen  # each counted (a joint may be named more than once)
            seen_in_all += unmeasured_seen
        finally:
            server.close()
    assert seen_in_all > 20  # the cases did command joints nobody measured


def test_a_spinning_server_spins_only_while_a_client_holds_the_robot():
    """wait="spin" keeps a core busy only for an owner: idle, it sleeps in poll; with an owner (the ticks fed by
    heartbeats) it spins, and a poll server does not."""
    import psutil

    def cpu_per_second(wait, own):
        port = free_port()
        code = (
            "from sparta_bt.bridge.server import RobotServer, NullAdapter; "
            f"RobotServer(NullAdapter(dt=0.01), port={port}, rate=100.0, watchdog=1.0, wait={wait!r}).serve(duration=6)"
        )
        proc = subprocess.Popen([sys.executable, "-c", code])
        client = None
        try:
            time.sleep(1.5)  # the server's imports
            client = BridgeBackend(f"tcp://127.0.0.1:{port}") if own else None
            ps = psutil.Process(proc.pid)
            c0, t0 = sum(ps.cpu_times()[:2]), time.monotonic()
            while time.monotonic() - t0 < 1.0:
                if client is not None:
                    client.step()  # a heartbeat each period: the client keeps the robot
                else:
                    time.sleep(0.01)
            return (sum(ps.cpu_times()[:2]) - c0) / (time.monotonic() - t0)
        finally:
            if client is not None:
                client.close()
            proc.kill()
            proc.wait()

    assert cpu_per_second("spin", own=False) < 0.25
    assert cpu_per_second("poll", own=True) < 0.25
    assert cpu_per_second("spin", own=True) > 0.4


def test_an_unknown_wait_is_refused():
    with pytest.raises(ValueError, match="wait: expected one of spin, poll, got 'sleep'"):
        RobotServer(NullAdapter(), port=free_port(), wait="sleep")


def test_ports_are_validated():
    """Hole 5: ``--port 70000`` used to print that port and bind 4464..4466."""
    for port in (0, 65534, 70000, -1, "x", True):
        with pytest.raises(ValueError, match="port: expected a port number from 1 to 65533"):
            RobotServer(NullAdapter(), port=port)
    for address in ("tcp://127.0.0.1:notaport", "tcp://127.0.0.1:65534", "tcp://127.0.0.1:0", "tcp://127.0.0.1"):
        with pytest.raises(BridgeError, match="bridge address"):
            BridgeBackend(address)
    cli = [sys.executable, "-m", "sparta_bt.cli"]
    r = subprocess.run(
        cli + ["bridge", "serve", "--sim", "x.yaml", "--port", "70000"], check=False, capture_output=True, text=True
    )
    assert r.returncode == 2 and "argument --port: expected a port number from 1 to 65533" in r.stderr
    r = subprocess.run(
        cli + ["run", str(ROOT / "tasks" / "stack.yaml"), "--bridge", "tcp://127.0.0.1:notaport"],
        check=False,
        capture_output=True,
        text=True,
    )
    assert r.returncode == 2 and "Traceback" not in r.stderr and r.stderr.count("\n") == 1
    assert r.stderr.startswith("error: bridge address 'tcp://127.0.0.1:notaport': port: expected")


def test_garbage_connections_neither_block_hello_nor_reach_the_robot(robot):
    """Hole 5: raw TCP connections sending random bytes used to kill the server (read as ZMTP/1.0 frames)."""
    rng = np.random.default_rng(1)
    garbage = []
    for k in range(200):
        s = socket.create_connection(("127.0.0.1", robot.port + k % 3))
        if k % 2:
            s.sendall(rng.bytes(int(rng.integers(1, 2000))))
        garbage.append(s)
    try:
        t = time.perf_counter()
        client = BridgeBackend(robot.address)  # hello, describe, the first state
        assert time.perf_counter() - t < 1.0
        steps(client, 3, positions=[0.5])
        assert robot.q == 0.5 and robot.server.rejected == 0  # no garbage became a message
        t = time.monotonic()
        for s in garbage[::2]:  # silent ones: dropped after the handshake timeout
            s.settimeout(3.0)
            try:
                while s.recv(4096):
                    pass
            except ConnectionResetError:
                pass
        assert time.monotonic() - t < robot.server.handshake + 1.0
        client.close()
    finally:
        for s in garbage:
            s.close()


# ---- a fuzz through the real sockets: the server never dies, every request gets one reply, no non-owner moves it
SEQS = st.one_of(st.integers(0, 3), st.sampled_from([P.MAX_JUMP, P.MAX_SEQ - 1, P.MAX_SEQ, 2**63, 2**64 - 1, -1]))
FIELDS = {
    "command": {"mode": "position", "names": ["j0", "j1"], "values": [0.5, -0.5]},
    "gripper": {"side": "right", "action": "open", "effort": 10.0},
    "mode": {"mode": "resume"},
}


@pytest.fixture(scope="module")
def fuzz_robot():
    r = Robot(rate=1000.0, watchdog=5.0, lease=60.0)  # the owner below feeds it once per example
    r.raw = Raw(r.port)
    r.tokens = []  # every token the owner had: old ones are stale
    yield r
    assert r.thread.is_alive(), "the server died"
    r.raw.close()
    r.stop()


def own(r):
    """The test's client holds the robot, nothing latched, the watchdog fed (a fuzzed takeover may have taken it)."""
    s, o, mine = r.server, r.server.owner, (r.tokens or [None])[-1]
    if o is None or o.token != mine or s.estop or s.stop_latched:
        token = r.raw.ask("hello", takeover=True, session=mine)["session"]
        if token != mine:
            r.tokens.append(token)
        assert r.raw.ask("mode", mode="resume", session=r.tokens[-1])["type"] == "reply"
    assert r.raw.ask("hello", session=r.tokens[-1])["session"] == r.tokens[-1]  # now any command would move it


def wire(data, kinds, sessions) -> bytes:
    """A message of one of ``kinds`` from a client that does not hold the robot, perhaps malformed."""
    kind = data.draw(st.sampled_from(kinds))
    m = {"v": P.VERSION, "type": kind, "seq": data.draw(SEQS), "t": time.time(), **FIELDS.get(kind, {})}
    if kind == "hello":  # a takeover gives the robot to a session nobody knows
        m["takeover"] = data.draw(st.booleans())
    session = sessions[data.draw(st.integers(0, len(sessions) - 1))]
    if session is not None:
        m["session"] = session
    how = data.draw(st.sampled_from(["as is", "as is", "field", "bytes", "truncate"]))
    if how == "field":
        m[data.draw(st.sampled_from(sorted(m)))] = data.draw(st.sampled_from(JUNK))
    raw = msgpack.packb(m, use_bin_type=True)
    if how == "bytes":
        return data.draw(st.binary(max_size=64))
    if how == "truncate":
        return raw[: data.draw(st.integers(0, len(raw) - 1))]
    return raw


@settings(max_examples=200, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow])
@given(data=st.data())
def test_fuzzed_messages_and_requests_through_the_sockets(fuzz_robot, data):
    """About 650 commands and 400 requests: the server never dies, every request gets exactly one reply,
    and nothing from a client that does not hold the robot moves it (while its owner keeps the watchdog fed)."""
    r, server = fuzz_robot, fuzz_robot.server
    own(r)
    stale = (["f" * 32] * 2 + r.tokens[:-1])[-2:]  # tokens the owner held before, if any
    sessions = [None, "", "f" * 32, server.owner.id, *stale]  # anything but the owner's token (6 choices:
    # a fixed shape keeps hypothesis's draws stable)
    for _ in range(data.draw(st.integers(0, 6))):
        r.raw.push.send(wire(data, ["command", "gripper", "heartbeat", "stop", "estop"], sessions))
    requests = []
    for _ in range(data.draw(st.integers(1, 3))):
        frames = [
            data.draw(st.sampled_from([b"", b"x", b"\xff" * 10]))
            if data.draw(st.integers(0, 3)) == 0
            else wire(data, ["hello", "describe", "mode", "state"], sessions)
            for _ in range(data.draw(st.integers(1, 3)))
        ]
        requests.append([b"", *frames] if data.draw(st.booleans()) else frames)
    if data.draw(st.booleans()):
        for frames in requests:  # one REQ socket each
            (reply,) = r.raw.request(frames)
            assert P.decode(reply[-1])["type"] in ("reply", "error")
    else:
        dealer = r.raw._socket(zmq.DEALER, 2)  # all at once: count the replies
        for frames in requests:
            dealer.send_multipart(frames)
        replies = []
        while len(replies) < len(requests) and dealer.poll(2000):
            replies.append(dealer.recv_multipart())
        assert len(replies) == len(requests) and not dealer.poll(5), requests  # exactly one each
        assert all(P.decode(m[-1])["type"] in ("reply", "error") for m in replies)
        dealer.close(0)
    r.ticks(3)
    assert r.thread.is_alive()
    assert np.all(server.adapter.q == 0) and server.pending is None  # no non-owner moved it


def test_watchdog_limits_and_stale_commands(robot):
    client = BridgeBackend(robot.address)
    client.command(["j0"], positions=[10.0])  # beyond the joint limit: clipped
    client.step()
    time.sleep(0.05)
    client.step()
    assert client.joint_state()["j0"] == pytest.approx(np.pi)
    seq = client.seq
    client.seq = 0  # an old sequence number: dropped
    client.command(["j0"], positions=[0.0])
    time.sleep(0.05)
    client.step()
    assert client.joint_state()["j0"] == pytest.approx(np.pi)
    client.seq = seq
    time.sleep(0.3)  # nothing sent: the watchdog stops the robot
    client.step()
    assert client.state["stopped"]
    client.estop()
    time.sleep(0.05)
    client.command(["j0"], positions=[1.0])
    time.sleep(0.05)
    client.step()
    assert client.state["estop"] and client.joint_state()["j0"] == pytest.approx(np.pi)
    assert client.request("mode", mode="resume")["estop"] is False
    client.command(["j0"], positions=[1.0])
    time.sleep(0.05)
    client.step()
    assert client.joint_state()["j0"] == pytest.approx(1.0)
    client.close()


def test_a_loop_faster_than_the_robot_still_keeps_its_velocity_limit():
    port = free_port()
    adapter = NullAdapter(dt=0.01)  # the robot's period; the loop runs ten times as often
    adapter.velocity[:] = 1.0  # rad/s
    server = RobotServer(adapter, port=port, rate=1000.0, watchdog=0.1)
    th = threading.Thread(target=server.serve, kwargs={"duration": 20.0}, daemon=True)
    th.start()
    client = BridgeBackend(f"tcp://127.0.0.1:{port}")
    try:
        start = time.monotonic()
        while time.monotonic() - start < 0.2:
            client.command(["j0"], positions=[1.0])
            client.step()
        moved, elapsed = float(adapter.q[0]), time.monotonic() - start
        assert 0.0 < moved <= 1.0 * elapsed + 0.01, (moved, elapsed)
    finally:
        client.close()
        server.running = False
        th.join(5)


class LaggingAdapter(NullAdapter):
    """One joint that follows its target as a PD loop does, 30 % of the error per period (it lags a moving
    target), or not at all when ``blocked``."""

    def __init__(self):
        super().__init__(n=1, dt=0.01)
        self.velocity[:] = 1.0
        self.target = self.q.copy()
        self.blocked = False

    def apply(self, names, positions):
        self.stopped = False
        self.target[:] = positions

    def stop(self):
        self.target = self.q.copy()
        self.stopped = True

    def step(self):
        if not self.blocked:
            self.q += 0.3 * (self.target - self.q)
        self.t += self.dt


def test_a_lagging_joint_gets_there_at_its_velocity_limit_and_a_blocked_one_is_not_pushed_further():
    """The target moves from the last target by the velocity limit per period, not from the measured joint
    (which lags it: pulled back there every period, the joint crawled at a third of its limit); a joint
    that does not follow is never led by more than MAX_LEAD seconds at the limit."""
    from sparta_bt.bridge.server import Session

    adapter = LaggingAdapter()
    server = RobotServer(adapter, port=free_port(), realtime=False, watchdog=0.1)
    server.owner = Session(heard=time.monotonic())
    go = {"type": "command", "seq": 1, "mode": "position", "names": ["j0"], "values": [1.0]}
    try:
        targets, ticks = [0.0], 0
        while adapter.q[0] < 0.99 and ticks < 400:
            server.owner.heard = time.monotonic()
            server.pending = go
            server.tick()
            targets.append(float(adapter.target[0]))
            ticks += 1
        assert np.max(np.abs(np.diff(targets))) <= 1.0 * adapter.dt + 1e-12  # the velocity limit, per period
        assert ticks <= 120, ticks  # 1 rad at 1 rad/s in 0.01 s periods: 100, plus the lag
        adapter.blocked = True
        server.pending = {**go, "values": [-1.0]}
        for _ in range(100):
            server.owner.heard = time.monotonic()
            server.tick()
            assert adapter.q[0] - adapter.target[0] <= 1.0 * server.MAX_LEAD + 1e-12
        assert adapter.q[0] - adapter.target[0] == pytest.approx(server.MAX_LEAD)
        server.owner.heard -= 0.5  # silent past the watchdog, not the lease: stopped, the next target starts there
        server.tick()
        assert adapter.stopped and adapter.target[0] == adapter.q[0]
        adapter.blocked = False
        server.owner.heard = time.monotonic()
        server.pending = {**go, "values": [0.0]}
        server.tick()
        assert abs(adapter.target[0] - adapter.q[0]) <= 1.0 * adapter.dt + 1e-12
    finally:
        server.close()


def test_an_unmeasured_joint_is_left_out_of_the_state_and_the_client_drives_the_others(robot):
    """A joint whose encoder fails (NaN) is absent from the published state, which stays all numbers: the
    client goes on (it refused the whole state before), commands to the other joints still move them, and
    what needs the lost joint gets a BackendLost that names it; once measured again, it is back, and a command
    newer than the one it missed moves it."""
    from sparta_bt.backend import BackendLost, positions

    adapter = robot.server.adapter
    b = BridgeBackend(robot.address)
    try:
        adapter.q[3] = np.nan
        for _ in range(3):
            b.step()
        assert set(b.joint_state()) == {f"j{k}" for k in range(8) if k != 3}
        assert "j3" not in b.joint_velocities()
        b.command(["j0", "j3"], positions=[0.05, 0.2])
        for _ in range(3):
            b.step()
        assert abs(b.joint_state()["j0"] - 0.05) < 1e-9 and np.isnan(adapter.q[3])  # j3 is not moved
        assert positions(b, ["j0", "j1"]).tolist() == [b.joint_state()["j0"], 0.0]
        with pytest.raises(BackendLost, match="joint j3 is not measured"):
            positions(b, ["j2", "j3"])
        with pytest.raises(BackendLost, match="joint r_elbow is not a joint of this robot"):  # a mismatched description
            positions(b, ["j2", "r_elbow"])
        adapter.q[3] = 0.0
        for _ in range(3):
            b.step()
        assert b.joint_state()["j3"] == 0.0  # measured again: the command it missed does not move it
        b.command(["j0", "j3"], positions=[0.05, 0.2])
        for _ in range(3):
            b.step()
        assert b.joint_state()["j3"] == 0.2  # a newer one does
        adapter.qd[5] = np.nan  # a velocity that is not a number: the joint's velocity is left out
        b.step()
        b.step()
        assert "j5" in b.joint_state() and "j5" not in b.joint_velocities()
    finally:
        b.close()


class _Tracked(NullAdapter):
    """A NullAdapter that sees a cup, at ``self.pose``."""

    pose = np.eye(4)

    def state(self):
        st = super().state()
        st["objects"] = {"cup": {"pose": self.pose.reshape(-1).tolist(), "stamp": self.t, "valid": True}}
        return st


def test_an_object_pose_that_is_not_finite_is_left_out_of_the_state():
    """A tracker that gives NaN for a pose: the object is out of sight for the client (it refused the whole
    state before, which halted every run)."""
    r = Robot(adapter=_Tracked(dt=1.0 / 200.0))
    b = BridgeBackend(r.address)
    try:
        b.step()
        assert set(b.object_poses()) == {"cup"}
        r.server.adapter.pose = np.full((4, 4), np.nan)
        b.step()
        b.step()
        assert b.object_poses() == {}
    finally:
        b.close()
        r.stop()


def test_killing_the_client_stops_the_robot_within_the_watchdog(robot):
    server, port = robot.server, robot.port
    code = (
        "import time; from sparta_bt.bridge.client import BridgeBackend; "
        f"b = BridgeBackend('tcp://127.0.0.1:{port}'); k = 0\n"
        "while True:\n    k += 1; b.command(['j0'], positions=[0.001 * (k % 500)]); b.step()"
    )
    proc = subprocess.Popen([sys.executable, "-c", code])
    try:
        deadline = time.monotonic() + 10
        while server.adapter.stopped and time.monotonic() < deadline:
            time.sleep(0.01)
        assert not server.adapter.stopped, "the client never drove the robot"
        time.sleep(0.3)
        proc.send_signal(signal.SIGKILL)
        killed = time.monotonic()
        while not server.adapter.stopped and time.monotonic() - killed < 1.0:
            time.sleep(0.002)
        assert server.adapter.stopped
        assert time.monotonic() - killed <= server.watchdog + 0.05
        assert np.all(server.adapter.qd == 0)
    finally:
        proc.kill()
        proc.wait()


def _hello_from(source: str, port: int, options: dict):
    """The type of the reply to ``hello`` sent from the address ``source`` with CURVE ``options``, or None."""
    ctx = zmq.Context()
    try:
        s = ctx.socket(zmq.REQ)
        s.setsockopt(zmq.LINGER, 0)
        for opt, val in options.items():
            s.setsockopt(opt, val)
        s.connect(f"tcp://{source}:0;127.0.0.1:{port + 2}")
        s.send(P.encode("hello", 1))
        return P.decode(s.recv())["type"] if s.poll(2000) else None
    finally:
        ctx.destroy(linger=0)


def test_an_unauthorised_client_is_refused(tmp_path):
    from sparta_bt.bridge.keys import client_options, keygen

    keys = tmp_path / "keys"
    keygen(keys)
    port = free_port()
    server = RobotServer(NullAdapter(), port=port, rate=200.0, keys=keys)
    th = threading.Thread(target=server.serve, kwargs={"duration": 20.0}, daemon=True)
    th.start()
    try:
        good = BridgeBackend(f"tcp://127.0.0.1:{port}", keys=keys)
        assert good.request("hello")["version"] == P.VERSION
        good.close()
        other = tmp_path / "other"
        keygen(other)
        (other / "server.key").write_bytes((keys / "server.key").read_bytes())  # knows the server, is not known
        with pytest.raises(BridgeError, match="refused|no reply"):
            BridgeBackend(f"tcp://127.0.0.1:{port}", keys=other)
        # a known key from another address (the executive on another machine than the robot's) is accepted
        assert _hello_from("127.0.0.2", port, client_options(keys)) == "reply"
        assert _hello_from("127.0.0.2", port, client_options(other)) is None
    finally:
        server.running = False
        th.join(5)


def serve_task(task, port):
    return subprocess.Popen(
        [sys.executable, "-m", "sparta_bt.cli", "bridge", "serve", "--sim", str(task), "--port", str(port)],
        stdout=subprocess.PIPE,
        stderr=subprocess.DEVNULL,
    )


def wait_for(proc):
    line = proc.stdout.readline().decode()
    assert "serving on" in line, line


def test_toast_through_the_bridge(tmp_path):
    from sparta_bt.run import learn_task, run_task
    from sparta_bt.task import load_task

    task = load_task(ROOT / "tasks" / "toast.yaml")
    skeleton = learn_task(task)  # as `run --bridge` does: learn, then take the robot
    port = free_port()
    proc = serve_task(ROOT / "tasks" / "toast.yaml", port)
    backend = None
    try:
        wait_for(proc)
        backend = BridgeBackend(f"tcp://127.0.0.1:{port}")
        # resume_wait: a loaded machine may stall the server process for a moment; the run goes on after it
        report = run_task(task, skeleton=skeleton, backend=backend, out_dir=tmp_path / "run", resume_wait=5.0)
        assert report.success, report
    finally:
        if backend is not None:
            backend.close()  # a context left to the garbage collector can block in term()
        proc.kill()
        proc.wait()


def test_killing_the_server_halts_the_tree_the_run_resumes_and_a_takeover_halts_it_for_good(tmp_path):
    """The server is killed 3 s into the run and restarted; later a second client is refused, and then
    ``sparta-bt run --takeover`` takes the robot (hole 4: both used to run): the first run halts for good."""
    from sparta_bt.run import run_task
    from sparta_bt.task import load_task

    stack = ROOT / "tasks" / "stack.yaml"
    port = free_port()
    address = f"tcp://127.0.0.1:{port}"
    procs = [serve_task(stack, port)]
    wait_for(procs[0])
    backend = BridgeBackend(address)
    reconnects = []
    reconnect = backend.reconnect
    backend.reconnect = lambda wait: reconnects.append(wait) or reconnect(wait)
    tips = []  # (wall time, the tree's tip) at each change of tip
    events = {}

    def on_tick(t, tip):
        name = getattr(tip, "name", None)
        if not tips or tips[-1][1] != name:
            tips.append((time.perf_counter(), name))

    def tip_changes_after(t0):
        end = time.perf_counter() + 30.0
        while not [w for w, _ in tips if w > t0] and time.perf_counter() < end:
            time.sleep(0.05)

    second = [
        sys.executable,
        "-m",
        "sparta_bt.cli",
        "run",
        str(stack),
        "--bridge",
        address,
        "-o",
        str(tmp_path / "2"),
        "--takeover",
        "--skeleton",  # the first run's: the takeover must not wait for learning, or the first run may finish
        str(tmp_path / "run" / "skeleton.yaml"),
    ]

    def kill_restart_take_over():
        tip_changes_after(0.0)
        time.sleep(3.0)
        procs[0].send_signal(signal.SIGKILL)
        events["killed"] = time.perf_counter()
        time.sleep(1.5)
        procs.append(serve_task(stack, port))
        wait_for(procs[-1])
        tip_changes_after(time.perf_counter())  # the first run has resumed and goes on
        try:
            BridgeBackend(address)
        except BridgeError as exc:
            events["refused"] = str(exc)
        procs.append(subprocess.Popen(second, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))

    th = threading.Thread(target=kill_restart_take_over)
    start = time.perf_counter()
    th.start()
    try:
        report = run_task(
            load_task(stack), backend=backend, out_dir=tmp_path / "run", resume_wait=20.0, on_tick=on_tick
        )
        th.join()
        trace = [json.loads(x) for x in (tmp_path / "run" / "trace.jsonl").read_text().splitlines() if x]
        halted = [r for r in trace if r.get("event") == "halted"]
        resumed = [r for r in trace if r.get("event") == "resumed"]
        assert len(halted) == 2 and "the robot side is gone" in halted[0]["message"]
        assert halted[0]["wall"] - (events["killed"] - start) <= 0.5  # halted within 0.5 s of the kill
        assert len(resumed) == 1 and halted[0]["wall"] < resumed[0]["wall"] < halted[1]["wall"]
        after = [r for r in trace if "node" in r and trace.index(r) > trace.index(resumed[0])]
        assert after, "nothing ran after the server came back"
        assert "the robot is held by another client" in events["refused"] and "--takeover" in events["refused"]
        assert "another client took over the robot" in halted[1]["message"]
        assert report.reason == f"halted: {halted[1]['message']}"
        assert reconnects == [20.0]  # after the kill only: a takeover is not waited out
    finally:
        for p in procs:
            p.kill()
            p.wait()
        backend.close()


def test_ros_adapter_against_a_fake_rospy(monkeypatch):
    published = []

    class Msg:
        def __init__(self, **kw):
            self.__dict__.update(kw)

    class Publisher:
        def __init__(self, topic, kind, queue_size=1):
            self.topic = topic

        def publish(self, msg):
            published.append((self.topic, msg))

    subscribers = {}
    first = {"state": None}  # the joint state the robot publishes as soon as the adapter subscribes

    def Subscriber(topic, kind, cb):
        subscribers[topic] = cb
        if first["state"] is not None and topic == "/js":
            cb(first["state"])

    rospy = types.SimpleNamespace(
        init_node=lambda *a, **k: None,
        Publisher=Publisher,
        Subscriber=Subscriber,
        Rate=lambda hz: types.SimpleNamespace(sleep=lambda: None),
        Duration=lambda s: s,
    )
    mods = {"rospy": rospy}
    for mod, names in {
        "sensor_msgs.msg": ["JointState"],
        "geometry_msgs.msg": ["PoseStamped"],
        "trajectory_msgs.msg": ["JointTrajectory", "JointTrajectoryPoint"],
        "pr2_controllers_msgs.msg": ["Pr2GripperCommand"],
    }.items():
        mods[mod] = types.SimpleNamespace(**{n: Msg for n in names})
        mods[mod.split(".")[0]] = types.SimpleNamespace()
    for k, v in mods.items():
        monkeypatch.setitem(sys.modules, k, v)
    from sparta_bt.backend import SOMETHING
    from sparta_bt.bridge.ros import RosAdapter, RosUnavailable
    from sparta_bt.robot import load_robot

    robot = load_robot("pr2")
    # no joint state: the adapter waits for one, commands nothing, and says which topic is silent
    with pytest.raises(RosUnavailable, match="/js: no joint state for .* within 0.05 s"):
        RosAdapter(robot, topics={"joint_states": "/js"}, first_state_s=0.05)
    assert published == []
    names = ["torso_lift_joint", *robot.groups["right_arm"], *robot.groups["left_arm"]]
    first["state"] = Msg(name=names, position=[0.1] * len(names), velocity=[0.0] * len(names))
    ad = RosAdapter(robot, topics={"joint_states": "/js"}, horizon=0.25, stale_s=60.0)  # no joint goes stale here
    assert set(subscribers) == {"/js", "/sparta_bt/object_poses"}
    subscribers["/js"](Msg(name=["r_elbow_flex_joint", "x"], position=[-1.0, 3.0], velocity=[0.1, 0.0]))
    assert ad.state()["q"]["r_elbow_flex_joint"] == -1.0
    pose = Msg(
        header=Msg(frame_id="cup"), pose=Msg(position=Msg(x=1.0, y=0.0, z=0.7), orientation=Msg(x=0, y=0, z=0, w=1))
    )
    subscribers["/sparta_bt/object_poses"](pose)
    assert ad.state()["objects"]["cup"]["valid"] and ad.state()["objects"]["cup"]["pose"][3] == 1.0
    ad.apply(["r_shoulder_pan_joint"], [0.3])
    topic, msg = published[-1]
    assert topic == "/r_arm_controller/command" and msg.joint_names == list(robot.groups["right_arm"])
    assert msg.points[0].positions[0] == 0.3 and msg.points[0].positions[3] == -1.0
    assert msg.points[0].time_from_start == 0.25  # the horizon: reached that long from now
    ad.gripper("left", "close")
    assert published[-1][0] == "/l_gripper_controller/command" and published[-1][1].position == 0.0
    ad.apply(["torso_lift_joint", "r_shoulder_pan_joint"], [0.25, 0.3])  # the QP moves the torso: so does the PR2
    torso = [m for t, m in published if t == "/torso_controller/command"]
    assert torso and torso[-1].joint_names == ["torso_lift_joint"] and torso[-1].points[0].positions == [0.25]
    # holding, sensed from the gripper: the fingers closed on something (4 cm apart, pushing with 20 N)
    fingers = lambda gap, effort: Msg(name=["r_gripper_joint"], position=[gap], velocity=[0.0], effort=[effort])
    subscribers["/js"](fingers(0.04, -20.0))
    assert ad.state()["held"]["right"] is None  # no close was commanded: the gripper is only touching
    ad.gripper("right", "close")
    assert ad.state()["held"] == {"right": SOMETHING, "left": None}  # something: the executive names it
    subscribers["/js"](fingers(0.0005, -20.0))  # closed on nothing: the cup slipped out
    assert ad.state()["held"]["right"] is None
    subscribers["/js"](fingers(0.04, -1.0))  # open wide but not pushing
    assert ad.state()["held"]["right"] is None
    ad.stop()
    assert ad.stopped
    # a joint measured as NaN (a failed encoder): never a NaN goal; its arm (and a torso sent NaN) holds on an
    # empty trajectory, sent once (each one re-latches the hold where the joint is then), and it says so
    assert ad.apply(["r_shoulder_pan_joint"], [0.3]) == ["r_shoulder_pan_joint"]
    subscribers["/js"](Msg(name=["r_elbow_flex_joint"], position=[float("nan")], velocity=[0.0]))
    del published[:]
    assert ad.apply(["r_shoulder_pan_joint", "torso_lift_joint"], [0.3, float("nan")]) == []
    assert [(t, m.points) for t, m in published] == [
        ("/torso_controller/command", []),
        ("/r_arm_controller/command", []),
    ]
    assert ad.apply(["r_shoulder_pan_joint", "l_shoulder_pan_joint"], [0.3, 0.2]) == ["l_shoulder_pan_joint"]
    assert [t for t, m in published[2:]] == ["/l_arm_controller/command"]  # not the right arm's hold again
    del published[:]
    ad.stop()
    by_topic = {t: m for t, m in published}
    assert "/r_arm_controller/command" not in by_topic  # still holding
    assert np.isfinite(by_topic["/l_arm_controller/command"].points[0].positions).all()
    assert np.isfinite(by_topic["/torso_controller/command"].points[0].positions).all()
    subscribers["/js"](Msg(name=["r_elbow_flex_joint"], position=[-1.0], velocity=[0.0]))  # measured again
    assert ad.apply(["r_shoulder_pan_joint"], [0.3]) == ["r_shoulder_pan_joint"]
    assert published[-1][0] == "/r_arm_controller/command" and published[-1][1].points[0].positions[3] == -1.0
    # fewer velocities than names (or none): every named joint is still measured
    subscribers["/js"](Msg(name=["r_elbow_flex_joint", "r_wrist_roll_joint"], position=[-0.9, 0.4], velocity=[0.5]))
    assert ad.state()["q"]["r_wrist_roll_joint"] == 0.4 and ad.state()["qd"]["r_wrist_roll_joint"] == 0.0
    # joint states stop naming the right arm's joints (its driver died): after stale_s they are not measured,
    # so the arm is held and nothing is sent to it; the left arm goes on
    for j in robot.groups["right_arm"]:
        ad.heard[j] -= 2 * ad.stale_s
    q = ad.state()["q"]
    assert all(np.isnan(q[j]) for j in robot.groups["right_arm"]) and np.isfinite(q["l_shoulder_pan_joint"])
    del published[:]
    assert ad.apply(["r_shoulder_pan_joint", "l_shoulder_pan_joint"], [0.3, 0.2]) == ["l_shoulder_pan_joint"]
    assert [(t, m.points) for t, m in published][0] == ("/r_arm_controller/command", [])


def test_the_executive_plans_with_the_velocity_limits_of_the_robot_it_drives():
    """A simulated torso is faster than the URDF's (``sim_velocity_scale``): the served simulation says so, and
    the executive plans with what its backend says (a real PR2's URDF limits through ROS: no scaling)."""
    from sparta_bt.bridge.server import SimAdapter
    from sparta_bt.robot import load_robot
    from sparta_bt.run import controller_config
    from sparta_bt.sim.backend import make_sim
    from sparta_bt.task import load_task

    task = load_task(ROOT / "tasks" / "toast.yaml")
    robot = load_robot(task.robot_config)
    sim = make_sim(task, robot)
    try:
        torso = robot.joints["torso_lift_joint"].velocity
        assert sim.velocity_limits()["torso_lift_joint"] == pytest.approx(4.0 * torso)
        assert controller_config(robot, sim).velocity_scale == {"torso_lift_joint": pytest.approx(4.0)}
        adapter = SimAdapter(sim, robot)
        assert adapter.velocity[adapter.names.index("torso_lift_joint")] == pytest.approx(4.0 * torso)
        urdf = types.SimpleNamespace(
            control_dt=0.01, velocity_limits=lambda: {n: j.velocity for n, j in robot.joints.items()}
        )
        assert controller_config(robot, urdf).velocity_scale == {}
    finally:
        sim.close()


@pytest.mark.parametrize("wait", RobotServer.WAITS)
def test_a_command_is_applied_when_it_arrives_and_many_in_one_period_move_no_more_than_one(wait):
    """Between two periods the server applies an owner's command at once and publishes the state after it (the
    same tick), whether it spins or sleeps in poll: the round trip does not wait for the next period. Ten commands
    within one period move a joint no further than the velocity limit allows in one period."""
    port = free_port()
    adapter = NullAdapter(dt=0.2)  # a slow robot: 5 periods a second
    adapter.velocity[:] = 1.0
    server = RobotServer(adapter, port=port, watchdog=1.0, lease=5.0, wait=wait)
    th = threading.Thread(target=server.serve, kwargs={"duration": 20.0}, daemon=True)
    th.start()
    client = BridgeBackend(f"tcp://127.0.0.1:{port}")
    try:
        client.step()  # just after a period began
        tick = client.state["tick"]
        for k in range(10):
            client.command(["j0"], positions=[1.0 + k])
        end = time.monotonic() + 0.15
        while client.state["last_cmd"] < client.seq and time.monotonic() < end:
            client._wait_state(end, 0.15)
        assert client.state["last_cmd"] == client.seq and client.state["tick"] == tick  # applied within the period
        assert 0.0 < client.joint_state()["j0"] <= 1.0 * 0.2 + 1e-9  # one period's motion at most
        client.step()
        assert client.joint_state()["j0"] <= 2 * 0.2 + 1e-9
    finally:
        client.close()
        server.running = False
        th.join(5)
