"""Groot2's protocol: sparta-bt's publisher against BehaviorTree.CPP's own (``behaviortreepy.Groot2Publisher``).

The same tree in both, ticked the same way; the same requests to both give replies of the same
structure: the header echoed with a tree id, the tree XML with the same ``_uid`` per node, the
status buffer with the same uids and statuses, an error for a request neither serves.
"""

import struct
import xml.etree.ElementTree as ET

import msgpack
import pytest
import zmq

from sparta_bt.run.groot2 import Groot2Publisher
from sparta_bt.testing import free_port
from sparta_bt.tree.xml import loads

bt = pytest.importorskip("behaviortreepy", reason="BehaviorTree.CPP's Python bindings (pip install behaviortreepy)")

TREE = """<root BTCPP_format="4" main_tree_to_execute="Main">
  <BehaviorTree ID="Main">
    <Sequence name="all">
      <AlwaysSuccess name="first"/>
      <Inverter name="not">
        <AlwaysFailure name="fails"/>
      </Inverter>
      <Fallback name="either">
        <AlwaysFailure name="no"/>
        <AlwaysSuccess name="yes"/>
      </Fallback>
    </Sequence>
  </BehaviorTree>
</root>
"""


def ask(port: int, kind: str, *extra: bytes, rid: int = 77) -> list[bytes]:
    ctx = zmq.Context()
    try:
        s = ctx.socket(zmq.REQ)
        s.setsockopt(zmq.LINGER, 0)
        s.connect(f"tcp://127.0.0.1:{port}")
        s.send_multipart([struct.pack("<BBI", 2, ord(kind), rid), *extra])
        assert s.poll(3000), f"no reply to {kind!r} on port {port}"
        return s.recv_multipart()
    finally:
        ctx.destroy(linger=0)


def uids(xml: bytes) -> list[tuple[str, str]]:
    """(tag, _uid) of every node element, in document order."""
    root = ET.fromstring(xml.decode())
    tree = root.find("BehaviorTree")
    return [(el.tag, el.get("_uid")) for el in tree.iter() if el.get("_uid") is not None]


def statuses(buf: bytes) -> list[tuple[int, int]]:
    return [struct.unpack_from("<HB", buf, 3 * k) for k in range(len(buf) // 3)]


def test_the_groot2_publisher_answers_as_behaviortree_cpp_does():
    ours_root = loads(TREE)
    ours_port = free_port(2)
    tree = py_trees_tree(ours_root)
    ours = Groot2Publisher(ours_root, port=ours_port, tree_id="Main")
    theirs_port = free_port(2)  # after ours is bound: not the same ports
    tree.add_post_tick_handler(ours.update)
    factory = bt.BehaviorTreeFactory()
    theirs_tree = factory.create_tree_from_text(TREE)
    theirs = bt.Groot2Publisher(theirs_tree, theirs_port)  # BT.CPP's (it binds every interface)
    try:
        before = {p: statuses(ask(p, "S")[1]) for p in (ours_port, theirs_port)}
        assert before[ours_port] == before[theirs_port]  # every node idle, the same uids
        tree.tick()
        theirs_tree.tick_once()
        replies = {p: {k: ask(p, k) for k in "TS"} for p in (ours_port, theirs_port)}
        for p, r in replies.items():
            for kind, frames in r.items():
                assert len(frames) == 2 and len(frames[0]) == 22, (p, kind)
                assert frames[0][:6] == struct.pack("<BBI", 2, ord(kind), 77)  # the request's header, echoed
        ours_r, theirs_r = replies[ours_port], replies[theirs_port]
        assert uids(ours_r["T"][1]) == uids(theirs_r["T"][1])
        trees = [ET.fromstring(r["T"][1].decode()).find("BehaviorTree") for r in (ours_r, theirs_r)]
        assert [t.get("ID") for t in trees] == ["Main", "Main"] and all(t.get("_fullpath") is not None for t in trees)
        assert len(uids(ours_r["T"][1])) == 7
        ours_s, theirs_s = statuses(ours_r["S"][1]), statuses(theirs_r["S"][1])
        assert [u for u, _ in ours_s] == [u for u, _ in theirs_s] == [1, 2, 3, 4, 5, 6, 7]
        # what each node ended with: BT.CPP resets finished children to idle (10 + their status)
        assert [s % 10 for _, s in ours_s] == [s % 10 for _, s in theirs_s] == [2, 2, 2, 3, 2, 3, 2]
        assert ours_r["S"][0][6:] == ask(ours_port, "S")[0][6:]  # one tree id for the publisher's life
        for p in (ours_port, theirs_port):
            err = ask(p, "Z")
            assert err[0] == b"error" and len(err) == 2
        bb = ask(ours_port, "B", b"Main")
        assert len(bb) == 2 and isinstance(msgpack.unpackb(bb[1]), dict)
    finally:
        ours.close()
        del theirs


def py_trees_tree(root):
    import py_trees

    t = py_trees.trees.BehaviourTree(root)
    t.setup(timeout=5.0)
    return t


def test_a_run_serves_its_tree_to_groot2_as_it_ticks(tmp_path):
    """``run_task(..., groot2=PORT)`` (``sparta-bt run --groot2``): while toast runs, Groot2's requests see the
    compiled tree with its uids and nodes turn RUNNING, then SUCCESS."""
    import threading
    import time

    from conftest import ROOT

    from sparta_bt.run import learn_task, run_task
    from sparta_bt.task import load_task

    task = load_task(ROOT / "tasks" / "toast.yaml")
    skeleton = learn_task(task)
    port = free_port(2)
    out = {}
    th = threading.Thread(
        target=lambda: out.update(report=run_task(task, seed=1, skeleton=skeleton, out_dir=tmp_path, groot2=port))
    )
    th.start()
    seen = set()
    try:
        tree = None
        end = time.monotonic() + 300
        while th.is_alive() and time.monotonic() < end:
            try:
                if tree is None:
                    tree = uids(ask(port, "T")[1])
                seen |= {s for _, s in statuses(ask(port, "S")[1])}
            except (AssertionError, zmq.ZMQError):
                pass  # not serving yet (learning is done; the tree is being set up) or already closed
            time.sleep(0.05)
    finally:
        th.join(300)
    assert out["report"].success
    assert tree is not None and tree[0][1] == "1" and {"Grasp", "Place", "Hold"} <= {t for t, _ in tree}
    assert 1 in seen and (2 in seen or 12 in seen)  # running, then success
