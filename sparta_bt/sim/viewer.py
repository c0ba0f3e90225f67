"""A window onto a simulated scene, drawn in a process of its own so that drawing never slows the physics.

PyBullet's own window (``connect(GUI)``) processes every command of its client between two
redraws: under a software OpenGL (a laptop without a GPU driver, Xvfb) each call then
waits for a frame, and a control period takes 55 ms (10 ms with shadows off). So the
physics always runs headless (a control period takes about 4 ms), and a :class:`Viewer` keeps a second copy of the scene in
a child process, connected to PyBullet's window, to which the simulation sends the robot's
joints and the objects' poses at most ``fps`` times per simulated second. When the window
falls behind, frames are dropped, not queued: the run keeps its pace.

The window shows the scene from the task's default camera (:class:`~.camera.Camera`), with
PyBullet's side panels, camera previews and shadows off, each object's name above it and a
status line (the run's time and active node) at its top left. :meth:`Viewer.hold` keeps it
open until the user closes it.
"""

from __future__ import annotations

import contextlib
import os
import secrets
import subprocess
import sys
import tempfile
import threading
import time
from multiprocessing.connection import Client, Listener
from pathlib import Path
from typing import Any

from ..files import LocatedError

FPS = 30.0  # frames per simulated second sent to the window at most
START_S = 60.0  # how long the window may take to open


class ViewerError(LocatedError):
    """The window could not be opened (no display, no OpenGL): what PyBullet said."""

    def __init__(self, reason: str):
        super().__init__(None, None, reason)


def _serve(conn) -> None:
    """The child process: build the scene of the spec that arrives in PyBullet's window, then show each frame."""
    from .world import World

    spec = conn.recv()
    try:
        world = World(spec.pop("task"), connection="window", **spec)
    except Exception as exc:  # no display: the parent says so
        conn.send(f"{type(exc).__name__}: {exc}")
        return
    conn.send("ready")
    p, kw = world.p, world.kw
    status = ""
    try:
        while world.window_open():
            if not conn.poll(0.05):
                continue
            msg = conn.recv()
            while msg != "close" and conn.poll(0):  # only the newest frame is drawn
                msg = conn.recv()
            if msg == "close":
                break
            if msg.get("q") is not None and world.robot is not None:
                p.resetJointStatesMultiDof(world.robot, world.movable, [[float(v)] for v in msg["q"]], **kw)
            for name, (pos, orn) in msg.get("bodies", {}).items():
                body = world.bodies.get(name, world.hands.get(name))
                if body is not None:
                    p.resetBasePositionAndOrientation(body, pos, orn, **kw)
            for name, beads in msg.get("beads", {}).items():
                for b, (pos, orn) in zip(world.beads.get(name, []), beads):
                    p.resetBasePositionAndOrientation(b, pos, orn, **kw)
            if msg.get("status") and msg["status"] != status:
                status = msg["status"]
                world.status(status)
    except (EOFError, OSError):  # the parent is gone
        pass
    except Exception:
        if world.window_open():  # not the user closing the window while a frame was drawn
            raise
    world.close()


class Viewer:
    """PyBullet's window onto a copy of a scene (``task``, the ``robot`` model or None, objects at ``poses``,
    free ``hands``, the ``arms`` that move), in a child process; :meth:`show` sends it a frame. Raises :class:`ViewerError` when the
    window cannot open (no display)."""

    def __init__(self, task, robot=None, poses=None, hands=(), with_robot: bool = True, fps: float = FPS, arms=None):
        self.fps = fps
        self.shown: dict | None = None  # the last frame handed to the window
        self._last = -1.0
        self._latest: dict | None = None
        self._wake = threading.Condition()
        self._closing = False
        key = secrets.token_bytes(16)
        folder = tempfile.mkdtemp(prefix="sparta-bt-viewer-")
        listener = Listener(str(Path(folder) / "socket"), family="AF_UNIX", authkey=key)
        package_root = str(Path(__file__).resolve().parents[2])  # the child imports this very sparta_bt
        path = os.pathsep.join(p for p in (package_root, os.environ.get("PYTHONPATH", "")) if p)
        log = tempfile.TemporaryFile()  # the GL driver's and PyBullet's banners, and why a window failed
        self._proc = subprocess.Popen(
            [sys.executable, "-m", "sparta_bt.sim.viewer", listener.address],
            stdin=subprocess.PIPE,
            stdout=log,
            stderr=log,
            # software GL on one core; the child finds the package the parent runs
            env={**os.environ, "LP_NUM_THREADS": os.environ.get("LP_NUM_THREADS", "1"), "PYTHONPATH": path},
        )
        self._conn: Any = None
        reply = ""
        try:
            assert self._proc.stdin is not None
            self._proc.stdin.write(key.hex().encode() + b"\n")
            self._proc.stdin.close()
            self._conn = _accept(listener, self._proc, START_S)
            self._conn.send(
                {
                    "task": task,
                    "robot": robot,
                    "initial_poses": poses,
                    "hands": tuple(hands),
                    "with_robot": with_robot,
                    "arms": arms,  # its robot has the joints of the world it mirrors
                }
            )
            reply = self._conn.recv() if self._conn.poll(START_S) else f"no window after {START_S:.0f} s"
        except (EOFError, OSError):
            reply = ""
        except BaseException:
            self._stop_child()
            raise
        finally:
            listener.close()
            with contextlib.suppress(OSError):
                os.rmdir(folder)
        if reply != "ready":
            self._stop_child()
            if not reply:
                log.seek(0)
                said = [line.strip() for line in log.read().decode(errors="replace").splitlines() if line.strip()]
                errors = [line for line in said if "rror" in line or "annot" in line] or said
                reply = errors[-1] if errors else f"the window's process ended with status {self._proc.returncode}"
            log.close()
            raise ViewerError(
                f"cannot open PyBullet's window ({reply}); is there a display? (headless: run under xvfb-run)"
            )
        log.close()
        self._sender = threading.Thread(target=self._send_loop, name="sparta-bt viewer", daemon=True)
        self._sender.start()

    def _stop_child(self) -> None:
        """Kill the window's process (it failed) and release the connection to it."""
        if self._proc.poll() is None:
            self._proc.kill()
        with contextlib.suppress(subprocess.TimeoutExpired):
            self._proc.wait(5.0)
        if self._conn is not None:
            with contextlib.suppress(OSError):
                self._conn.close()

    def _send_loop(self) -> None:
        """Send the newest frame whenever the socket takes it; frames that arrive meanwhile replace it (the window's
        process, too, draws only the newest of what it has received)."""
        while True:
            with self._wake:
                while self._latest is None and not self._closing:
                    self._wake.wait()
                frame, self._latest = self._latest, None
                closing = self._closing
            try:
                if frame is not None:
                    self._conn.send(frame)
                if closing:
                    self._conn.send("close")
                    return
            except (OSError, EOFError):  # the user closed the window
                return

    def open(self) -> bool:
        """Whether the window is still open (the user may close it)."""
        return self._proc.poll() is None

    def due(self, t: float) -> bool:
        """Whether a frame at simulated time ``t`` is due (at most :attr:`fps` per simulated second)."""
        return t - self._last >= 1.0 / self.fps - 1e-9

    def show(self, t: float, frame: dict) -> None:
        """Send the window ``frame`` (``q``: the robot's movable joints in order, ``bodies``/``beads``: name ->
        (xyz, quaternion), ``status``: a line of text) for simulated time ``t``; dropped when the window lags."""
        self._last = t
        self.shown = frame
        with self._wake:
            self._latest = frame
            self._wake.notify()

    def hold(self) -> None:
        """Wait until the user closes the window (or presses Ctrl-C)."""
        try:
            self._proc.wait()
        except KeyboardInterrupt:
            pass

    def close(self) -> None:
        """Close the window (a second call does nothing)."""
        with self._wake:
            self._closing = True
            self._wake.notify()
        self._sender.join(3.0)
        try:
            self._proc.wait(3.0)
        except subprocess.TimeoutExpired:
            self._proc.kill()
            self._proc.wait(1.0)
        with contextlib.suppress(OSError):
            self._conn.close()


def _accept(listener, proc, timeout: float):
    """The child's connection, or OSError when it ends (or is silent for ``timeout`` s) before connecting."""
    result: list = []
    t = threading.Thread(target=lambda: result.append(listener.accept()), daemon=True)
    t.start()
    deadline = time.monotonic() + timeout
    while t.is_alive() and time.monotonic() < deadline and proc.poll() is None:
        t.join(0.05)
    if not result:
        raise OSError(f"it exited with {proc.poll()}" if proc.poll() is not None else "no connection")
    return result[0]


def main() -> None:
    """The window's process: ``python -m sparta_bt.sim.viewer SOCKET`` with the key on stdin."""
    key = bytes.fromhex(sys.stdin.readline().strip())
    _serve(Client(sys.argv[1], family="AF_UNIX", authkey=key))


if __name__ == "__main__":
    main()


__all__ = ["FPS", "Viewer", "ViewerError"]
