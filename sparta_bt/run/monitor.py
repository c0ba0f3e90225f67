"""A live view of a run's tree in the browser, and the replay of a recorded run.

``sparta-bt run ... --monitor [PORT]`` serves ``monitor.html`` (shipped with the package: no
build step, no CDN) on 127.0.0.1: the tree drawn as nested boxes, each coloured by its status
as the run ticks, with the node's feedback message, the run's (simulated) time and the step
under way. ``sparta-bt trace replay runs/NAME`` serves the same page over the run's
``trace.jsonl`` and ``tree.xml`` with a time slider.

The page reads JSON: ``/tree`` (the nodes, numbered parents first as BehaviorTree.CPP and
Groot2 number them: ``uid``, ``parent``, ``name``, ``type``, and ``mode``: live or replay),
``/status`` (live: ``t``, ``status`` and ``message`` by uid, the ``step`` under way, ``done``)
and ``/frames`` (replay: one ``{t, status, message}`` per recorded time).
"""

from __future__ import annotations

import json
import threading
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from pathlib import Path

from ..tree.xml import preorder, short_name

PAGE = Path(__file__).with_name("monitor.html")


def tree_nodes(root) -> list[dict]:
    """The nodes of ``root``'s tree, parents first: ``{uid, parent, name, type}``."""
    nodes = preorder(root)
    uid = {id(n): k + 1 for k, n in enumerate(nodes)}
    return [
        {
            "uid": uid[id(n)],
            "parent": uid.get(id(n.parent)) if n.parent is not None else None,
            "name": short_name(n.name),
            "type": type(n).__name__,
        }
        for n in nodes
    ]


def frames_of(records: list[dict]) -> list[dict]:
    """The status of every node at each recorded time of a trace (its records with a ``uid``)."""
    status: dict[int, str] = {}
    message: dict[int, str] = {}
    frames: list[dict] = []
    for r in records:
        if r.get("uid") is None:
            continue
        if frames and frames[-1]["t"] != r["t"] or not frames:
            frames.append({"t": r["t"], "status": {}, "message": {}})
        status[r["uid"]] = r["status"]
        message[r["uid"]] = r["message"]
        frames[-1]["status"], frames[-1]["message"] = dict(status), dict(message)
    return frames


class Monitor:
    """Serves the page for ``root``'s tree on ``host:port`` (0: any free port; ``url`` says which).

    Live (``frames`` None): :meth:`update` takes the statuses after each tick (a post-tick handler) and
    ``clock()`` the run's time. Replay: ``frames`` from :func:`frames_of`.
    """

    def __init__(self, root, port: int = 0, host: str = "127.0.0.1", clock=None, frames: list | None = None):
        self.root, self.clock, self.frames = root, clock, frames
        self.nodes = preorder(root)
        self.tree = {"mode": "live" if frames is None else "replay", "nodes": tree_nodes(root)}
        self.lock = threading.Lock()
        self.snapshot = {"t": 0.0, "status": {}, "message": {}, "step": "", "done": False}
        monitor = self

        class Handler(BaseHTTPRequestHandler):
            def do_GET(self):  # noqa: N802 - the http.server name
                if self.path in ("/", "/index.html"):
                    return self._send(PAGE.read_bytes(), "text/html; charset=utf-8")
                if self.path == "/tree":
                    return self._send(json.dumps(monitor.tree).encode(), "application/json")
                if self.path == "/status":
                    with monitor.lock:
                        body = json.dumps(monitor.snapshot).encode()
                    return self._send(body, "application/json")
                if self.path == "/frames" and monitor.frames is not None:
                    return self._send(json.dumps(monitor.frames).encode(), "application/json")
                self.send_error(404)

            def _send(self, body: bytes, kind: str):
                self.send_response(200)
                self.send_header("Content-Type", kind)
                self.send_header("Content-Length", str(len(body)))
                self.send_header("Cache-Control", "no-store")
                self.end_headers()
                self.wfile.write(body)

            def log_message(self, *args):  # quiet: the run prints its own progress
                pass

        self.server = ThreadingHTTPServer((host, port), Handler)
        self.url = f"http://{host}:{self.server.server_address[1]}/"
        self.thread = threading.Thread(target=self.server.serve_forever, name="monitor", daemon=True)
        self.thread.start()

    def update(self, tree=None, done: bool = False) -> None:
        """Take every node's status, feedback message and the run's time now (after a tick)."""
        step = next((n for n in self.root.children if n.status.name == "RUNNING"), None) if self.root.children else None
        snap = {
            "t": round(float(self.clock()), 3) if self.clock else 0.0,
            "status": {k + 1: n.status.name for k, n in enumerate(self.nodes)},
            "message": {k + 1: n.feedback_message for k, n in enumerate(self.nodes) if n.feedback_message},
            "step": short_name(step.name) if step is not None else "",
            "done": done,
        }
        with self.lock:
            self.snapshot = snap

    def close(self) -> None:
        """Stop serving."""
        self.server.shutdown()
        self.server.server_close()
