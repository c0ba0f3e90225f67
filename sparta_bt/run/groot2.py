"""Groot2's live monitor for the tree a run ticks: BehaviorTree.CPP's Groot2 protocol on py_trees.

BT.CPP's ``Groot2Publisher`` serves a ZeroMQ REP socket on ``port`` (and binds a PUB socket on
``port + 1``). Every request is a multipart message whose first frame is 6 bytes
(``<BBI``: protocol 2, the request type, a request id); every reply starts with the same 6
bytes followed by the tree's 16-byte id, and then:

- ``'T'``: the tree as BT.CPP XML, each node with its ``_uid`` (1, 2, ... depth first, as
  BT.CPP numbers them) and the tree element with ``_fullpath``;
- ``'S'``: three bytes per node, ``<HB``: its uid and its status (0 idle, 1 running,
  2 success, 3 failure; a node that went idle after having finished reads 10 + that status);
- ``'B'``: the blackboards named in the second frame (``;``-separated), as msgpack of JSON;
- anything else: ``["error", reason]``, as BT.CPP answers a request it does not serve
  (breakpoints and recording are not offered: Groot2 shows the tree and its statuses).

:class:`Groot2Publisher` takes the statuses after every tick (``tree.add_post_tick_handler``)
and answers from its own thread. It binds 127.0.0.1 unless told otherwise.
"""

from __future__ import annotations

import secrets
import struct
import threading

import msgpack
import py_trees
import zmq
from py_trees.common import Status

from ..tree.xml import children_of, document, model_of, write

PROTOCOL = 2
HEADER = struct.Struct("<BBI")
STATUS = {Status.INVALID: 0, Status.RUNNING: 1, Status.SUCCESS: 2, Status.FAILURE: 3}


class Groot2Publisher:
    """Serves ``root``'s tree (id ``tree_id``) and its statuses to Groot2 on ``host:port`` (REP) and ``port + 1`` (PUB)."""

    def __init__(self, root, port: int = 1667, host: str = "127.0.0.1", tree_id: str = "MainTree"):
        self.root = root
        self.nodes: list = []
        model = model_of(root)
        self._number(root, model)
        body = document(tree_id, model)
        body.children[0].attrs["_fullpath"] = ""
        self.xml = write(body)
        self.uuid = secrets.token_bytes(16)
        self.lock = threading.Lock()
        self.status = bytearray(3 * len(self.nodes))
        self.last = [0] * len(self.nodes)
        for k in range(len(self.nodes)):
            struct.pack_into("<HB", self.status, 3 * k, k + 1, 0)
        self.ctx = zmq.Context()
        self.server = self.ctx.socket(zmq.REP)
        self.publisher = self.ctx.socket(zmq.PUB)
        for s in (self.server, self.publisher):
            s.setsockopt(zmq.LINGER, 0)
        try:
            self.server.bind(f"tcp://{host}:{port}")
            self.publisher.bind(f"tcp://{host}:{port + 1}")
        except zmq.ZMQError:
            self.ctx.destroy(linger=0)
            raise
        self.port = port
        self.running = True
        self.thread = threading.Thread(target=self._serve, name="groot2", daemon=True)
        self.thread.start()

    def _number(self, node, el) -> None:
        """Give ``node`` and its model element ``el`` the next uid, then their children (depth first)."""
        self.nodes.append(node)
        el.attrs["_uid"] = str(len(self.nodes))
        for child, child_el in zip(children_of(node), el.children):
            self._number(child, child_el)

    def update(self, tree=None) -> None:
        """Take every node's status now (a post-tick handler: ``tree.add_post_tick_handler(publisher.update)``)."""
        with self.lock:
            for k, node in enumerate(self.nodes):
                s = STATUS.get(node.status, 0)
                if s:
                    self.last[k] = s
                    code = s
                else:
                    code = 10 + self.last[k] if self.last[k] else 0
                self.status[3 * k + 2] = code

    def _reply(self, frames: list[bytes]) -> list[bytes]:
        if len(frames[0]) != HEADER.size:
            return [b"error", b"wrong request header"]
        _, kind, rid = HEADER.unpack(frames[0])
        head = HEADER.pack(PROTOCOL, kind, rid) + self.uuid
        if kind == ord("T"):
            return [head, self.xml.encode()]
        if kind == ord("S"):
            with self.lock:
                return [head, bytes(self.status)]
        if kind == ord("B"):
            if len(frames) != 2:
                return [b"error", b"must be 2 parts message"]
            bb = dict(py_trees.blackboard.Blackboard.storage)  # the run's thread may add keys meanwhile
            names = [n for n in frames[1].decode(errors="replace").split(";") if n]
            dump = {n: {k.lstrip("/"): str(v) for k, v in bb.items()} for n in names}
            return [head, msgpack.packb(dump)]
        return [b"error", b"Request not recognized"]

    def _serve(self) -> None:
        poller = zmq.Poller()
        poller.register(self.server, zmq.POLLIN)
        while self.running:
            try:
                if not poller.poll(100):
                    continue
                frames = self.server.recv_multipart()
            except zmq.ZMQError:
                break
            try:
                reply = self._reply(frames) if frames else [b"error", b"empty request"]
            except Exception as exc:  # a REP socket owes its reply whatever went wrong
                reply = [b"error", str(exc).encode()]
            try:
                self.server.send_multipart(reply)
            except zmq.ZMQError:
                break

    def close(self) -> None:
        """Stop answering and close the sockets."""
        self.running = False
        self.thread.join(2.0)
        self.ctx.destroy(linger=0)
