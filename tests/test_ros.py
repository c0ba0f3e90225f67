"""The PR2 side of the bridge on a real ROS 1 master: the stand-in, ``bridge serve --ros``, the executive.

Needs ROS 1 (Debian's ``ros-core`` and ``python3-rospy``) importable from this interpreter:
CI runs this file in a venv of Debian's python3 made with ``--system-site-packages``
(``.ci/run``); elsewhere it skips, saying so.
"""

import json
import os
import shutil
import signal
import subprocess
import sys
import threading
import time

import pytest
from conftest import ROOT

from sparta_bt.testing import free_port

rospy = pytest.importorskip(
    "rospy", reason="ROS 1 is not importable here: run this file in a venv of Debian's python3 with ros-core (.ci/run)"
)
if shutil.which("rosmaster") is None:
    pytest.skip("no rosmaster on PATH (Debian: apt-get install ros-core)", allow_module_level=True)

TOAST = ROOT / "tasks" / "toast.yaml"


def cli(*args, env, **kw):
    return subprocess.Popen([sys.executable, "-m", "sparta_bt.cli", *args], env=env, **kw)


@pytest.fixture(scope="module")
def master():
    """A ROS master on 127.0.0.1 at a free port, and the environment that points at it."""
    port = free_port(1)
    env = {**os.environ, "ROS_MASTER_URI": f"http://127.0.0.1:{port}", "ROS_HOSTNAME": "127.0.0.1"}
    proc = subprocess.Popen(
        ["rosmaster", "--core", "-p", str(port)], env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL
    )
    os.environ.update({k: env[k] for k in ("ROS_MASTER_URI", "ROS_HOSTNAME")})  # this process's own node too
    try:
        import rosgraph

        end = time.monotonic() + 20
        while time.monotonic() < end:
            try:
                rosgraph.Master("/probe").getPid()
                break
            except Exception:
                time.sleep(0.2)
        else:
            pytest.fail("the ROS master did not come up")
        yield env
    finally:
        proc.kill()
        proc.wait()


def test_serve_ros_without_a_master_fails_in_seconds_with_one_line():
    env = {**os.environ, "ROS_MASTER_URI": f"http://127.0.0.1:{free_port(1)}", "ROS_HOSTNAME": "127.0.0.1"}
    t0 = time.monotonic()
    r = subprocess.run(
        [sys.executable, "-m", "sparta_bt.cli", "bridge", "serve", "--ros", "--port", str(free_port())],
        env=env,
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert r.returncode == 2 and time.monotonic() - t0 < 15
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: ROS master http://127.0.0.1:") and "roscore" in lines[0], (
        r.stderr
    )


def test_toast_through_real_ros_and_killing_the_executive_stops_the_arms_within_the_watchdog(master, tmp_path):
    """The stand-in (a simulated PR2 behind the PR2 controllers' topics), ``bridge serve --ros`` and
    ``sparta-bt run --bridge``: the task is achieved through ROS messages. Then a second run is killed: the
    server's watchdog holds the arms through ROS (one trajectory to where they are) within the watchdog."""
    from sensor_msgs.msg import JointState
    from trajectory_msgs.msg import JointTrajectory

    port = free_port()
    procs = [cli("bridge", "pr2-standin", str(TOAST), env=master, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL)]
    try:
        assert "PR2 stand-in" in procs[0].stdout.readline().decode()
        procs.append(
            cli(
                "bridge",
                "serve",
                "--ros",
                "--sim-speeds",  # the stand-in is a simulated PR2: its torso as fast as every simulation's
                "--port",
                str(port),
                env=master,
                stdout=subprocess.PIPE,
                stderr=subprocess.PIPE,
            )
        )
        line = procs[1].stdout.readline().decode()
        assert "serving on" in line, procs[1].stderr.read().decode()
        out = tmp_path / "run"
        r = subprocess.run(
            [
                sys.executable,
                "-m",
                "sparta_bt.cli",
                "run",
                str(TOAST),
                "--bridge",
                f"tcp://127.0.0.1:{port}",
                "--output",
                str(out),
            ],
            env=master,
            capture_output=True,
            text=True,
            timeout=400,
        )
        report = json.loads((out / "report.json").read_text())
        assert r.returncode == 0 and report["success"], (report["reason"], r.stderr[-2000:])

        # the kill: listen to the right arm's commands and the joint states from this process
        rospy.init_node("sparta_bt_test", anonymous=True, disable_signals=True)
        commands, states, lock = [], [], threading.Lock()

        def on_command(msg):
            with lock:
                commands.append((time.monotonic(), list(msg.points[-1].positions)))

        def on_state(msg):
            with lock:
                states.append((time.monotonic(), dict(zip(msg.name, msg.velocity))))

        rospy.Subscriber("/r_arm_controller/command", JointTrajectory, on_command)
        rospy.Subscriber("/joint_states", JointState, on_state)
        run = cli(
            "run", str(TOAST), "--bridge", f"tcp://127.0.0.1:{port}", "--output", str(tmp_path / "killed"), env=master
        )
        end = time.monotonic() + 120
        while time.monotonic() < end:  # until the arm is being driven
            with lock:
                moving = [c for c in commands if c[0] > time.monotonic() - 0.5]
            if len(moving) > 5 and run.poll() is None:
                break
            time.sleep(0.05)
        assert run.poll() is None, "the second run ended before it drove the arm"
        time.sleep(1.0)
        run.send_signal(signal.SIGKILL)
        killed = time.monotonic()
        run.wait()
        time.sleep(1.5)
        with lock:
            after = [c for c in commands if c[0] > killed]
            late = [s for s in states if s[0] > killed + 1.0]
        watchdog = 0.1
        assert after, "no command after the kill: the arms were not held"
        # until the watchdog runs out the server goes on towards the last command; then one stop, and nothing
        stop_t = after[-1][0]
        assert stop_t - killed <= watchdog + 0.1, stop_t - killed
        assert time.monotonic() - stop_t > 1.0  # nothing in the last second
        arm = [n for n in late[-1][1] if n.startswith("r_") and not n.startswith("r_gripper")]
        assert max(abs(late[-1][1][n]) for n in arm) < 0.02  # at rest a second later
    finally:
        for p in procs:
            p.kill()
            p.wait()
