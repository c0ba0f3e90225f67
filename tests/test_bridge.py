"""The ZeroMQ bridge: protocol, the robot side's safety, the executive through real sockets."""
import json
import os
import signal
import subprocess
import sys
import threading
import time
import types

import msgpack
import numpy as np
import pytest
import zmq
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from conftest import ROOT
from sparta_bt.bench import free_port, null_server
from sparta_bt.bridge import protocol as P
from sparta_bt.bridge.client import BridgeBackend, BridgeError
from sparta_bt.bridge.server import NullAdapter, RobotServer

VALID = [
    P.encode("command", 3, mode="position", names=["a", "b"], values=[0.1, 0.2]),
    P.encode("gripper", 4, side="right", action="close", effort=10.0),
    P.encode("hello", 1), P.encode("mode", 2, mode="resume"), P.encode("heartbeat", 5),
    P.encode("state", 9, q={"a": 1.0}, qd={"a": 0.0}, held={"right": None}, last_cmd=3,
             objects={"cup": {"pose": [float(x) for x in np.eye(4).reshape(-1)], "stamp": 1.0, "valid": True}}),
]


def test_every_message_type_round_trips():
    for raw in VALID:
        m = P.decode(raw)
        assert m["v"] == P.VERSION and isinstance(m["seq"], int)


def mutate(data: st.DataObject) -> bytes:
    kind = data.draw(st.sampled_from(["bytes", "truncate", "version", "field", "type", "nan"]))
    base = data.draw(st.sampled_from(VALID))
    if kind == "bytes":
        return data.draw(st.binary(max_size=200))
    if kind == "truncate":
        return base[: data.draw(st.integers(0, len(base) - 1))]
    m = msgpack.unpackb(base, raw=False)
    if kind == "version":
        m["v"] = data.draw(st.sampled_from([0, 2, 99, "1", None]))
    elif kind == "type":
        m["type"] = data.draw(st.sampled_from(["stat", "", 7, None, "COMMAND"]))
    elif kind == "nan":
        m["t"] = float("nan")
    else:
        key = data.draw(st.sampled_from(sorted(k for k in m if k not in ("v", "type"))))
        m[key] = data.draw(st.sampled_from([None, "x", -1, [1, "a"], {"a": "b"}, 1e400, True]))
    return msgpack.packb(m, use_bin_type=True)


@settings(max_examples=600, deadline=None)
@given(data=st.data())
def test_malformed_messages_are_rejected_with_protocol_errors_only(data):
    raw = mutate(data)
    try:
        P.decode(raw)
    except P.ProtocolError:
        pass   # anything else propagates and fails the test


@pytest.fixture
def null_robot():
    port = free_port()
    server = RobotServer(NullAdapter(dt=0.005), port=port, rate=200.0, watchdog=0.1)
    th = threading.Thread(target=server.serve, kwargs={"duration": 30.0}, daemon=True)
    th.start()
    yield server, port
    server.running = False
    th.join(5)


def test_fuzzed_sockets_never_take_the_server_down(null_robot):
    server, port = null_robot
    ctx = zmq.Context()
    push = ctx.socket(zmq.PUSH)
    push.connect(f"tcp://127.0.0.1:{port + 1}")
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
    for raw in bad:
        push.send(raw)
    req = ctx.socket(zmq.REQ)
    req.connect(f"tcp://127.0.0.1:{port + 2}")
    for raw in bad[:50]:                                  # requests too: each gets an error reply
        req.send(raw)
        assert req.poll(2000)
        assert P.decode(req.recv())["type"] == "error"
    time.sleep(0.3)
    client = BridgeBackend(f"tcp://127.0.0.1:{port}")
    assert client.request("hello")["version"] == P.VERSION   # still serving
    assert server.rejected >= 550
    client.close()
    for s in (push, req):
        s.close(0)
    ctx.term()


def test_watchdog_limits_and_stale_commands(null_robot):
    server, port = null_robot
    client = BridgeBackend(f"tcp://127.0.0.1:{port}")
    client.command(["j0"], positions=[10.0])          # beyond the joint limit: clipped
    client.step()
    time.sleep(0.05)
    client.step()
    assert client.joint_state()["j0"] == pytest.approx(np.pi)
    seq = client.seq
    client.seq = 5                                      # an old sequence number: dropped
    client.command(["j0"], positions=[0.0])
    time.sleep(0.05)
    client.step()
    assert client.joint_state()["j0"] == pytest.approx(np.pi)
    client.seq = seq
    time.sleep(0.3)                                     # nothing sent: the watchdog stops the robot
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


def test_killing_the_client_stops_the_robot_within_the_watchdog(null_robot):
    server, port = null_robot
    code = ("import time; from sparta_bt.bridge.client import BridgeBackend; "
            f"b = BridgeBackend('tcp://127.0.0.1:{port}'); k = 0\n"
            "while True:\n    k += 1; b.command(['j0'], positions=[0.001 * (k % 500)]); b.step()")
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


def test_an_unauthorised_client_is_refused(tmp_path):
    from sparta_bt.bridge.keys import keygen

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
        (other / "server.key").write_bytes((keys / "server.key").read_bytes())   # knows the server, is not known
        with pytest.raises(BridgeError, match="refused|no reply"):
            BridgeBackend(f"tcp://127.0.0.1:{port}", keys=other)
    finally:
        server.running = False
        th.join(5)


def serve_task(task, port):
    return subprocess.Popen([sys.executable, "-m", "sparta_bt.cli", "bridge", "serve", "--sim", str(task),
                             "--port", str(port)], stdout=subprocess.PIPE, stderr=subprocess.DEVNULL)


def wait_for(proc):
    line = proc.stdout.readline().decode()
    assert "serving on" in line, line


def test_toast_through_the_bridge(tmp_path):
    from sparta_bt.executive import run_task
    from sparta_bt.task import load_task

    port = free_port()
    proc = serve_task(ROOT / "tasks" / "toast.yaml", port)
    try:
        wait_for(proc)
        backend = BridgeBackend(f"tcp://127.0.0.1:{port}")
        # resume_wait: a loaded machine may stall the server process for a moment; the run goes on after it
        report = run_task(load_task(ROOT / "tasks" / "toast.yaml"), backend=backend, out_dir=tmp_path / "run",
                          resume_wait=5.0)
        assert report["success"], report
        backend.close()
    finally:
        proc.kill()
        proc.wait()


def test_killing_the_server_halts_the_tree_and_the_run_resumes(tmp_path):
    from sparta_bt.executive import run_task
    from sparta_bt.task import load_task

    task = load_task(ROOT / "tasks" / "stack.yaml")
    port = free_port()
    procs = [serve_task(ROOT / "tasks" / "stack.yaml", port)]
    wait_for(procs[0])
    backend = BridgeBackend(f"tcp://127.0.0.1:{port}")
    killed = {}

    def kill_and_restart():
        time.sleep(3.0)
        procs[0].send_signal(signal.SIGKILL)
        killed["wall"] = time.perf_counter()
        time.sleep(1.5)
        procs.append(serve_task(ROOT / "tasks" / "stack.yaml", port))

    th = threading.Thread(target=kill_and_restart)
    start = time.perf_counter()
    th.start()
    try:
        report = run_task(task, backend=backend, out_dir=tmp_path / "run", resume_wait=20.0)
        th.join()
        trace = [json.loads(x) for x in (tmp_path / "run" / "trace.jsonl").read_text().splitlines() if x]
        halted = [r for r in trace if r.get("event") == "halted"]
        resumed = [r for r in trace if r.get("event") == "resumed"]
        assert halted and "the robot side is gone" in halted[0]["message"]
        assert halted[0]["wall"] - (killed["wall"] - start) <= 0.5      # halted within 0.5 s of the kill
        assert resumed and resumed[0]["wall"] > halted[0]["wall"]
        after = [r for r in trace if "node" in r and r["t"] >= 0 and trace.index(r) > trace.index(resumed[0])]
        assert after, "nothing ran after the server came back"
        assert report["tree_status"] in ("success", "failure", "running")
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

    def Subscriber(topic, kind, cb):
        subscribers[topic] = cb

    rospy = types.SimpleNamespace(init_node=lambda *a, **k: None, Publisher=Publisher, Subscriber=Subscriber,
                                  Rate=lambda hz: types.SimpleNamespace(sleep=lambda: None), Duration=lambda s: s)
    mods = {"rospy": rospy}
    for mod, names in {"sensor_msgs.msg": ["JointState"], "geometry_msgs.msg": ["PoseStamped"],
                       "trajectory_msgs.msg": ["JointTrajectory", "JointTrajectoryPoint"],
                       "pr2_controllers_msgs.msg": ["Pr2GripperCommand"]}.items():
        mods[mod] = types.SimpleNamespace(**{n: Msg for n in names})
        mods[mod.split(".")[0]] = types.SimpleNamespace()
    for k, v in mods.items():
        monkeypatch.setitem(sys.modules, k, v)
    from sparta_bt.bridge.ros import RosAdapter
    from sparta_bt.robot import load_robot

    robot = load_robot("pr2")
    ad = RosAdapter(robot, topics={"joint_states": "/js"})
    assert set(subscribers) == {"/js", "/sparta_bt/object_poses"}
    subscribers["/js"](Msg(name=["r_elbow_flex_joint", "x"], position=[-1.0, 3.0], velocity=[0.1, 0.0]))
    assert ad.state()["q"]["r_elbow_flex_joint"] == -1.0
    pose = Msg(header=Msg(frame_id="cup"), pose=Msg(position=Msg(x=1.0, y=0.0, z=0.7), orientation=Msg(x=0, y=0, z=0, w=1)))
    subscribers["/sparta_bt/object_poses"](pose)
    assert ad.state()["objects"]["cup"]["valid"] and ad.state()["objects"]["cup"]["pose"][3] == 1.0
    ad.apply(["r_shoulder_pan_joint"], [0.3])
    topic, msg = published[-1]
    assert topic == "/r_arm_controller/command" and msg.joint_names == list(robot.groups["right_arm"])
    assert msg.points[0].positions[0] == 0.3 and msg.points[0].positions[3] == -1.0
    ad.gripper("left", "close")
    assert published[-1][0] == "/l_gripper_controller/command" and published[-1][1].position == 0.0
    ad.stop()
    assert ad.stopped
