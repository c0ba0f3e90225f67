"""The tree file against BehaviorTree.CPP itself (``behaviortreepy``: Python bindings of BT.CPP 4.x).

Both directions: a tree sparta-bt writes loads and runs in BT.CPP, and trees of BT.CPP's
standard nodes run in sparta-bt tick for tick as they do in BT.CPP. Leaves are scripted
(their names say what they return at each tick), and both sides log every leaf tick.
"""

import re
import time
import xml.etree.ElementTree as ET

import pytest
from conftest import ROOT

bt = pytest.importorskip("behaviortreepy", reason="BehaviorTree.CPP's Python bindings (pip install behaviortreepy)")

import py_trees  # noqa: E402
from py_trees.common import Status  # noqa: E402

from sparta_bt import learn  # noqa: E402
from sparta_bt.robot import load_robot  # noqa: E402
from sparta_bt.task import load_task  # noqa: E402
from sparta_bt.tree import xml as tx  # noqa: E402
from sparta_bt.tree.compile import compile_skeleton  # noqa: E402
from sparta_bt.tree.nodes import NODE_TYPES  # noqa: E402
from sparta_bt.tree.standard import Standard  # noqa: E402

CUSTOM = set(NODE_TYPES)


def _script(name: str) -> list[str]:
    """``"A:RF|RS"``: the first activation returns RUNNING then FAILURE, the second RUNNING then SUCCESS (the last repeats)."""
    return name.split(":", 1)[1].split("|")


def _bt_cpp_run(xml_text: str, leaves: list[str], ticks: int = 40):
    """Tick a tree in BT.CPP until it is done: (root statuses per tick, leaf log)."""
    log: list[tuple[int, str, str]] = []
    state = {"tick": 0, "activation": {}, "step": {}}
    factory = bt.BehaviorTreeFactory()

    def status(letter):
        return {"R": bt.NodeStatus.RUNNING, "S": bt.NodeStatus.SUCCESS, "F": bt.NodeStatus.FAILURE}[letter]

    def make(leaf_id):
        def start(node):
            name = node.name()
            k = state["activation"].get(name, 0)
            state["activation"][name] = k + 1
            state["step"][name] = 0
            return advance(node)

        def advance(node):
            name = node.name()
            script = _script(name)
            act = script[min(state["activation"][name] - 1, len(script) - 1)]
            i = state["step"][name]
            state["step"][name] = i + 1
            letter = act[min(i, len(act) - 1)]
            log.append((state["tick"], name, letter))
            return status(letter)

        def halted(node):
            log.append((state["tick"], node.name(), "halted"))

        factory.register_simple_stateful_action(leaf_id, start, advance, halted)

    def check(node):  # a condition: every tick its own activation, one letter
        name = node.name()
        k = state["activation"].get(name, 0)
        state["activation"][name] = k + 1
        script = _script(name)
        letter = script[min(k, len(script) - 1)][0]
        log.append((state["tick"], name, letter))
        return status(letter)

    for leaf_id in leaves:
        make(leaf_id)
    factory.register_simple_condition("Check", check)
    tree = factory.create_tree_from_text(xml_text)
    roots = []
    for k in range(ticks):
        state["tick"] = k
        s = tree.tick_exactly_once()
        roots.append({bt.NodeStatus.RUNNING: "R", bt.NodeStatus.SUCCESS: "S", bt.NodeStatus.FAILURE: "F"}[s])
        if s != bt.NodeStatus.RUNNING:
            break
    return roots, log, tree


class Scripted(Standard, py_trees.behaviour.Behaviour):
    """The same scripted leaf on py_trees (its name says what it returns)."""

    PORTS: dict = {}
    log: list = []
    clock = 0
    activations: dict = {}

    def __init__(self, name: str, **kwargs):
        super().__init__(name=name, **kwargs)

    def initialise(self):
        name = tx.short_name(self.name)
        Scripted.activations[name] = Scripted.activations.get(name, 0) + 1
        self.step = 0

    def update(self):
        name = tx.short_name(self.name)
        script = _script(name)
        act = script[min(Scripted.activations[name] - 1, len(script) - 1)]
        letter = act[min(self.step, len(act) - 1)]
        self.step += 1
        Scripted.log.append((Scripted.clock, name, letter))
        return {"R": Status.RUNNING, "S": Status.SUCCESS, "F": Status.FAILURE}[letter]

    def terminate(self, new_status):
        if new_status == Status.INVALID and self.status == Status.RUNNING:
            Scripted.log.append((Scripted.clock, tx.short_name(self.name), "halted"))


class Leaf(Standard, py_trees.behaviour.Behaviour):
    """A skill standing in: it succeeds, and says it ran."""

    PORTS: dict = {}
    seen: list = []

    def __init__(self, name, **kw):
        super().__init__(name=name, **kw)

    def update(self):
        Leaf.seen.append(tx.short_name(self.name))
        return Status.SUCCESS


class PassThrough(Standard, py_trees.decorators.Decorator):
    """A Hold standing in: its child's status."""

    PORTS: dict = {}
    MODEL_KIND = "Decorator"

    def __init__(self, name, child, **kw):
        super().__init__(name=name, child=child, **kw)

    def update(self):
        return self.decorated.status


def _sparta_run(xml_text: str, leaves: list[str], ticks: int = 40, pause: float = 0.0):
    Scripted.log, Scripted.clock, Scripted.activations = [], 0, {}
    py_trees.blackboard.Blackboard.clear()
    root = tx.loads(xml_text, nodes={**{leaf: Scripted for leaf in leaves}, "Check": Scripted})
    root.setup_with_descendants()
    roots = []
    for k in range(ticks):
        Scripted.clock = k
        if pause:
            time.sleep(pause)
        root.tick_once()
        roots.append({Status.RUNNING: "R", Status.SUCCESS: "S", Status.FAILURE: "F"}[root.status])
        if root.status != Status.RUNNING:
            break
    return roots, Scripted.log, root


def _doc(body: str, subtrees: str = "") -> str:
    return (
        '<root BTCPP_format="4" main_tree_to_execute="main">'
        f'<BehaviorTree ID="main">{body}</BehaviorTree>{subtrees}</root>'
    )


CASES = {
    "Sequence resumes the running child, restarts after a failure": (
        '<RetryUntilSuccessful num_attempts="3"><Sequence>'
        '<Step name="a:S"/><Step name="b:RF|RS"/><Step name="c:S"/></Sequence></RetryUntilSuccessful>'
    ),
    "SequenceWithMemory resumes the failed child": (
        '<RetryUntilSuccessful num_attempts="3"><SequenceWithMemory>'
        '<Step name="a:S"/><Step name="b:F|S"/><Step name="c:S"/></SequenceWithMemory></RetryUntilSuccessful>'
    ),
    "ReactiveSequence ticks from the first child, halting the runner": (
        '<ReactiveSequence><Check name="cond:S|S|F"/><Step name="act:RRRRS"/></ReactiveSequence>'
    ),
    "Fallback": '<Fallback><Step name="x:RF"/><Step name="y:F"/><Step name="z:RS"/></Fallback>',
    "ReactiveFallback": '<ReactiveFallback><Check name="p:F|F|S"/><Step name="q:RRRRS"/></ReactiveFallback>',
    "Parallel, all must succeed": (
        '<Parallel success_count="-1" failure_count="1"><Step name="p1:RRS"/><Step name="p2:RS"/></Parallel>'
    ),
    "Parallel, one failure fails": (
        '<Parallel success_count="-1" failure_count="1"><Step name="f1:RRRRS"/><Step name="f2:RF"/></Parallel>'
    ),
    "Parallel, two of three": (
        '<Parallel success_count="2" failure_count="2">'
        '<Step name="t1:RS"/><Step name="t2:RRRF"/><Step name="t3:RRS"/></Parallel>'
    ),
    "IfThenElse": (
        '<Sequence><IfThenElse><Step name="if1:RS"/><Step name="then1:RS"/><Step name="else1:S"/></IfThenElse>'
        '<IfThenElse><Step name="if2:F"/><Step name="then2:S"/><Step name="else2:RS"/></IfThenElse></Sequence>'
    ),
    "WhileDoElse": (
        '<WhileDoElse><Check name="w:S|S|F|F"/><Step name="do:RRRRS"/><Step name="else:RS"/></WhileDoElse>'
    ),
    "Inverter, ForceSuccess, ForceFailure": (
        '<Sequence><Inverter><Step name="i:RF"/></Inverter><ForceSuccess><Step name="fs:F"/></ForceSuccess>'
        '<Inverter><ForceFailure><Step name="ff:RS"/></ForceFailure></Inverter></Sequence>'
    ),
    "RetryUntilSuccessful retries in the same tick": (
        '<RetryUntilSuccessful num_attempts="4"><Step name="r:F|F|RS"/></RetryUntilSuccessful>'
    ),
    "RetryUntilSuccessful gives up": '<RetryUntilSuccessful num_attempts="2"><Step name="g:F"/></RetryUntilSuccessful>',
    "Repeat": '<Repeat num_cycles="3"><Step name="rep:RS"/></Repeat>',
    "Repeat stops at a failure": '<Repeat num_cycles="5"><Step name="rf:S|S|F"/></Repeat>',
    "KeepRunningUntilFailure": '<KeepRunningUntilFailure><Step name="k:S|RS|F"/></KeepRunningUntilFailure>',
    "RunOnce": (
        '<Repeat num_cycles="3"><Sequence><RunOnce><Step name="once:RS"/></RunOnce>'
        '<Step name="each:S"/></Sequence></Repeat>'
    ),
    "AlwaysSuccess, AlwaysFailure": (
        '<Sequence><AlwaysSuccess/><Fallback><AlwaysFailure/><Step name="after:S"/></Fallback></Sequence>'
    ),
    "Script, ScriptCondition and a {key} port": (
        '<Sequence><Script code="n := 2; ok := n &lt; 3 &amp;&amp; !(n == 1)"/><ScriptCondition code="ok"/>'
        '<RetryUntilSuccessful num_attempts="{n}"><Step name="key:F|S"/></RetryUntilSuccessful></Sequence>'
    ),
}


@pytest.mark.parametrize("case", CASES, ids=lambda c: re.sub(r"\W+", "_", c)[:40])
def test_standard_nodes_tick_as_in_behaviortree_cpp(case):
    text = _doc(CASES[case])
    roots_cpp, log_cpp, _ = _bt_cpp_run(text.replace("<Step ", "<Step "), ["Step"])
    roots_py, log_py, _ = _sparta_run(text, ["Step"])
    assert roots_py == roots_cpp, case
    assert log_py == log_cpp, case


def test_a_subtree_with_remapped_ports_runs_as_in_behaviortree_cpp():
    sub = (
        '<BehaviorTree ID="Attempts"><RetryUntilSuccessful num_attempts="{tries}">'
        '<Step name="s:F|F|S"/></RetryUntilSuccessful></BehaviorTree>'
    )
    body = '<Sequence><Script code="budget := 3"/><SubTree ID="Attempts" tries="{budget}"/></Sequence>'
    text = _doc(body, sub)
    roots_cpp, log_cpp, _ = _bt_cpp_run(text, ["Step"])
    roots_py, log_py, _ = _sparta_run(text, ["Step"])
    assert roots_py == roots_cpp and roots_cpp[-1] == "S" and log_py == log_cpp


def _for_bt_cpp(text: str) -> str:
    """A sparta-bt tree for BT.CPP without sparta-bt's node library: each custom node keeps only its name
    (the bindings cannot declare a Python node's ports), every standard node as written."""
    root = ET.fromstring(text)
    for el in root.iter():
        if el.tag in CUSTOM and root.find("TreeNodesModel") is not None:
            for k in [k for k in el.attrib if k != "name"]:
                del el.attrib[k]
    model = root.find("TreeNodesModel")
    root.remove(model)
    return ET.tostring(root, encoding="unicode")


@pytest.mark.parametrize("task", sorted(p.stem for p in (ROOT / "tasks").glob("*.yaml")))
def test_a_compiled_tree_loads_and_runs_in_behaviortree_cpp(task, tmp_path):
    """Every standard node and control port sparta-bt writes is BT.CPP's; with its skills standing in as
    leaves that succeed, BT.CPP runs the tree to SUCCESS and ticks them in the order sparta-bt does; the
    TreeNodesModel declares every custom node the tree uses, with every port the tree sets."""
    t = load_task(ROOT / "tasks" / f"{task}.yaml")
    skel = learn.create(t.learner, **t.learner_params).fit(t.load_demos())
    text = compile_skeleton(skel, load_robot(t.robot_config), t.name)
    root = ET.fromstring(text)
    model = {m.get("ID"): {p.get("name") for p in m} for m in root.find("TreeNodesModel")}
    used = [el for el in root.find("BehaviorTree").iter() if el.tag in CUSTOM]
    assert used
    for el in used:
        assert el.tag in model and set(el.attrib) - {"name"} <= model[el.tag], el.tag

    order: list[str] = []
    factory = bt.BehaviorTreeFactory()
    for leaf in ("Grasp", "Place", "MoveTo", "Split"):
        factory.register_simple_action(leaf, lambda node: (order.append(node.name()), bt.NodeStatus.SUCCESS)[1])
    factory.register_simple_decorator("Hold", lambda status, node: status)
    tree = factory.create_tree_from_text(_for_bt_cpp(text))
    assert tree.tick_while_running() == bt.NodeStatus.SUCCESS

    Leaf.seen = []
    ours = tx.loads(
        _for_bt_cpp(text).replace("<root", '<root BTCPP_format="4"', 0),
        nodes={"Grasp": Leaf, "Place": Leaf, "MoveTo": Leaf, "Split": Leaf, "Hold": PassThrough},
    )
    ours.setup_with_descendants()
    for _ in range(20):
        ours.tick_once()
        if ours.status != Status.RUNNING:
            break
    assert ours.status == Status.SUCCESS and Leaf.seen == order


def test_time_nodes_load_and_finish_in_behaviortree_cpp():
    """Delay, Timeout and Sleep (wall clock in BT.CPP, the backend's clock in sparta-bt) as BT.CPP reads them."""
    text = _doc(
        '<Sequence><Delay delay_msec="1"><Step name="d:S"/></Delay>'
        '<Fallback><Timeout msec="20"><Sleep msec="1000"/></Timeout><Sleep msec="1"/></Fallback></Sequence>'
    )
    factory = bt.BehaviorTreeFactory()
    factory.register_simple_action("Step", lambda node: bt.NodeStatus.SUCCESS)
    assert factory.create_tree_from_text(text).tick_while_running() == bt.NodeStatus.SUCCESS
    roots, log, _ = _sparta_run(text, ["Step"], ticks=2000, pause=0.001)  # the wall clock, without a context
    assert roots[-1] == "S" and log[-1][1:] == ("d:S", "S")
