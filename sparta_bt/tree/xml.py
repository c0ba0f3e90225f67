"""Trees on disk: BehaviorTree.CPP v4 XML, written and read here only (built with py_trees' parser).

A tree is first a model, :class:`TreeNode` (tag, attributes, children): :func:`element`
makes one node with its declared ports written by their types, :func:`document` wraps a
tree as ``<root BTCPP_format="4">`` with one ``<BehaviorTree>`` and a ``<TreeNodesModel>``
that declares every custom node and its ports (so that Groot2 opens it), and
:func:`write` is the one writer of its text. :func:`to_xml` writes a py_trees tree of
sparta-bt's and BT.CPP's nodes (:mod:`.standard`) the same way. :func:`load` validates a (possibly edited) file first, so that a mistake comes back as
one :class:`TreeFileError` with its line number (malformed XML, an unknown node type, a
missing or mistyped port, an unknown object), and then builds the tree with
``py_trees.parsers.behaviour_tree_xml``. Writing what was read gives the same text.
"""

from __future__ import annotations

import re
import xml.parsers.expat
from collections.abc import Iterable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any
from xml.sax.saxutils import escape, quoteattr

import py_trees

from ..files import LocatedError, atomic_write, brief, read_text
from .nodes import NODE_TYPES
from .ports import ARM, Port, PortError, unknown_object
from .standard import CHILDREN, STANDARD

MAX_DEPTH = 64  # nesting of tree elements, SubTrees expanded too
MAX_NODES = 10000  # nodes of the tree with its SubTrees expanded (a few SubTrees of SubTrees can make billions)


_DECL_ENCODING = re.compile(r"""^(<\?xml[^>]*?)\s+encoding\s*=\s*["'][^"']*["']""")


class TreeFileError(LocatedError):
    """A tree file that cannot be used: file, line and reason."""


@dataclass
class TreeNode:
    """One element of a tree file: its tag, attributes (in order), children, text and (when read) line."""

    tag: str
    attrs: dict[str, str]
    children: list[TreeNode] = field(default_factory=list)
    text: str = ""
    line: int | None = None


KEY = re.compile(r"^\{[^{}]+\}$")  # a blackboard reference: the value is read when the node runs
LEGACY = {  # what trees written before the tree file was BT.CPP's used, and what BT.CPP names it
    "Retry": "<RetryUntilSuccessful num_attempts=...> (the same number of attempts)",
    "Selector": "<Fallback> (or <ReactiveFallback>)",
}
SUBTREE = "SubTree"


def node_class(tag: str, nodes: dict | None = None) -> Any:
    """The class of node type ``tag``: an application's own (``nodes``), sparta-bt's or BT.CPP's; KeyError if none."""
    for table in (nodes or {}, NODE_TYPES, STANDARD):
        if tag in table:
            return table[tag]
    raise KeyError(tag)


def declared_ports(tag: str, nodes: dict | None = None) -> dict[str, Port]:
    """The ports of node type ``tag`` (see :func:`node_class`); KeyError if none has that tag."""
    return node_class(tag, nodes).PORTS


def _kind(cls) -> str:
    return getattr(cls, "MODEL_KIND", "Action")


def element(tag: str, name: str, children: Iterable[TreeNode] = (), **values: object) -> TreeNode:
    """A node of type ``tag`` named ``name``: its ports in declared order, written by their types, defaults filled in."""
    ports = declared_ports(tag)
    unknown = set(values) - set(ports)
    if unknown:
        raise ValueError(f"<{tag}> has no port {sorted(unknown)[0]!r}")
    attrs = {"name": name}
    for k, info in ports.items():  # BT.CPP's controls are written with every port they have
        if k in values:
            attrs[k] = info.format(values[k])
        elif info.has_default:
            attrs[k] = str(info.default_value)
    return TreeNode(tag, attrs, list(children))


# ---- reading ------------------------------------------------------------------------------


def parse(text: str, path="<tree>") -> TreeNode:
    """The element tree of XML ``text`` with line numbers (:class:`TreeFileError` if malformed)."""
    root: list[TreeNode] = []
    stack: list[TreeNode] = []
    p = xml.parsers.expat.ParserCreate()

    def start(tag: str, attrs: dict[str, str]) -> None:
        if len(stack) >= MAX_DEPTH:
            raise TreeFileError(path, p.CurrentLineNumber, f"elements nested deeper than {MAX_DEPTH} levels")
        el = TreeNode(tag, dict(attrs), line=p.CurrentLineNumber)
        (stack[-1].children if stack else root).append(el)
        stack.append(el)

    p.StartElementHandler = start
    p.EndElementHandler = lambda tag: stack.pop()
    text = _DECL_ENCODING.sub(r"\1", text, count=1)  # decoded already: the declared encoding no longer applies
    try:
        p.Parse(text, True)
    except xml.parsers.expat.ExpatError as exc:
        raise TreeFileError(path, exc.lineno, f"malformed XML: {xml.parsers.expat.ErrorString(exc.code)}") from None
    if not root:
        raise TreeFileError(path, 1, 'empty file: expected <root BTCPP_format="4">')
    return root[0]


def _check_node(
    el: TreeNode, path, objects: set | None, trees: dict, nodes: dict | None, seen: tuple = (), walk=None, depth=0
) -> None:
    walk = [0] if walk is None else walk  # the nodes seen so far, SubTrees expanded
    walk[0] += 1
    if walk[0] > MAX_NODES:
        raise TreeFileError(path, el.line, f"the tree has more than {MAX_NODES} nodes with its SubTrees expanded")
    if depth >= MAX_DEPTH:
        raise TreeFileError(path, el.line, f"nodes nested deeper than {MAX_DEPTH} levels with the SubTrees expanded")
    if el.tag == SUBTREE:
        _check_subtree(el, path, objects, trees, nodes, seen, walk, depth)
        return
    try:
        cls = node_class(el.tag, nodes)
    except KeyError:
        hint = f"; BT.CPP names it {LEGACY[el.tag]}" if el.tag in LEGACY else ""
        known = ", ".join(sorted({*NODE_TYPES, *(nodes or {})}) + sorted(STANDARD) + [SUBTREE])
        raise TreeFileError(path, el.line, f"unknown node type <{el.tag[:60]}>{hint}; known: {known}") from None
    ports = cls.PORTS
    standard = el.tag in STANDARD and el.tag not in (nodes or {})
    for k in el.attrs:
        if k != "name" and k not in ports:
            if k == "memory" and el.tag in ("Sequence", "Fallback"):
                raise TreeFileError(
                    path,
                    el.line,
                    f"<{el.tag}>: BT.CPP's {el.tag} has no 'memory' port: it resumes its running child; "
                    f"<Reactive{el.tag}> ticks from the first child every tick",
                )
            also = f" (ports: {', '.join(ports)})" if ports else " (it has no ports)"
            raise TreeFileError(path, el.line, f"<{el.tag}>: unknown port {brief(k)}{also}")
    for k, info in ports.items():
        if info.required and k not in el.attrs:
            raise TreeFileError(path, el.line, f"<{el.tag}>: missing port {k!r}")
    for k, info in ports.items():
        if k not in el.attrs:
            continue
        value = el.attrs[k]
        if KEY.match(value):
            continue  # read from the blackboard when the node runs
        try:
            info.parse(value, f"port {k!r}")
        except PortError as exc:
            raise TreeFileError(path, el.line, f"<{el.tag}>: {exc}") from None
        if objects is not None and (name := unknown_object(info, value, objects)) is not None:
            raise TreeFileError(path, el.line, f"<{el.tag}>: port {k!r}: unknown object {brief(name)}")
    kind, n = _kind(cls), len(el.children)
    if el.tag in CHILDREN and standard:
        lo, hi = CHILDREN[el.tag]
        if not lo <= n <= hi:
            raise TreeFileError(path, el.line, f"<{el.tag}> must have {lo} or {hi} children, not {n}")
    elif kind == "Decorator" and n != 1:
        raise TreeFileError(path, el.line, f"<{el.tag}> must have exactly one child")
    elif kind == "Control" and n == 0:
        raise TreeFileError(path, el.line, f"<{el.tag}> must have at least one child")
    elif kind in ("Action", "Condition") and n:
        raise TreeFileError(path, el.line, f"<{el.tag}> takes no children")
    if el.tag == "Parallel" and standard:
        for k in ("success_count", "failure_count"):
            if KEY.match(el.attrs.get(k, "")):
                continue  # read from the blackboard when the node runs
            c = ports[k].parse(el.attrs.get(k, ports[k].default_value), k)
            if c == 0 or abs(c) > n + (1 if c < 0 else 0):
                raise TreeFileError(path, el.line, f"<Parallel>: {k} {c}: expected 1..{n} or -1..-{n + 1}")
    for c in el.children:
        _check_node(c, path, objects, trees, nodes, seen, walk, depth + 1)


def _check_subtree(el: TreeNode, path, objects, trees: dict, nodes, seen: tuple, walk, depth: int) -> None:
    """A ``<SubTree ID=...>``: the tree it names exists and is valid; the other attributes remap its ports."""
    sub = el.attrs.get("ID")
    if sub is None:
        raise TreeFileError(path, el.line, "<SubTree> needs an ID naming a <BehaviorTree>")
    if sub not in trees:
        raise TreeFileError(path, el.line, f"<SubTree>: no <BehaviorTree ID={brief(sub)}> in the file")
    if sub in seen:
        raise TreeFileError(path, el.line, f"<SubTree ID={brief(sub)}> includes itself")
    if el.children:
        raise TreeFileError(path, el.line, "<SubTree> takes no children")
    auto = el.attrs.get("_autoremap", "false")
    if auto not in ("true", "false"):
        raise TreeFileError(path, el.line, f"<SubTree>: _autoremap {brief(auto)}: expected true or false")
    body = trees[sub]
    _check_node(body.children[0], path, objects, trees, nodes, (*seen, sub), walk, depth + 1)


def validate(text: str, path="<tree>", objects: set | None = None, nodes: dict | None = None) -> str | None:
    """Check a tree file; returns the main tree's ID or raises :class:`TreeFileError`."""
    return _validated(text, path, objects, nodes)[0]


def _validated(text: str, path, objects: set | None, nodes: dict | None = None) -> tuple[str | None, TreeNode]:
    root = parse(text, path)
    if root.tag != "root" or root.attrs.get("BTCPP_format") != "4":
        raise TreeFileError(path, root.line, 'expected <root BTCPP_format="4">')
    trees = [c for c in root.children if c.tag == "BehaviorTree"]
    if not trees:
        raise TreeFileError(path, root.line, "no <BehaviorTree> in the file")
    main = root.attrs.get("main_tree_to_execute", trees[0].attrs.get("ID"))
    tree = next((t for t in trees if t.attrs.get("ID") == main), None)
    if tree is None:
        raise TreeFileError(path, root.line, f"main_tree_to_execute names no <BehaviorTree ID={brief(main)}>")
    for t in trees:
        if len(t.children) != 1:
            raise TreeFileError(path, t.line, "a <BehaviorTree> holds exactly one root node")
    by_id: dict = {}
    for t in trees:
        if t.attrs.get("ID") in by_id:  # BT.CPP refuses it; py_trees would build the last, which was not checked
            raise TreeFileError(path, t.line, f"a second <BehaviorTree ID={brief(t.attrs.get('ID'))}>: IDs are unique")
        by_id[t.attrs.get("ID")] = t
    _check_node(tree.children[0], path, objects, by_id, nodes, (main,))
    return main, tree


def load(path, objects: set | None = None, nodes: dict | None = None) -> py_trees.behaviour.Behaviour:
    """Validate and build the tree of a BT.CPP v4 file (with py_trees' XML parser); ``nodes`` adds an
    application's own node types (tag -> class with ``PORTS``, as sparta-bt's nodes declare them)."""
    path = Path(path)
    return loads(read_text(path, "tree file", TreeFileError, xml=True), path, objects, nodes)


def loads(
    text: str, path="<tree>", objects: set | None = None, nodes: dict | None = None
) -> py_trees.behaviour.Behaviour:
    """Validate and build the tree of BT.CPP v4 ``text`` (``path`` names it in errors and for imports)."""
    path = Path(path)
    main, _ = _validated(text, path, objects, nodes)
    registry = {**py_trees.ports.get_ports_registry(), **STANDARD, **NODE_TYPES, **(nodes or {})}
    try:
        return _build(text, main, registry, path.parent)
    except Exception as exc:  # the parser's own errors, located as well as it can
        raise TreeFileError(path, None, f"py_trees could not build the tree: {brief(str(exc))}") from None


def _build(text: str, main: str | None, registry: dict, folder: Path):
    """py_trees' parser over the validated text (from a UTF-8 copy: the file may use another encoding)."""
    import os
    import tempfile

    from py_trees.parsers.behaviour_tree_xml import parse_behaviour_tree_xml

    text = _DECL_ENCODING.sub(r"\1", text, count=1)
    fd, tmp = tempfile.mkstemp(suffix=".xml")
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            fh.write(text)
        return parse_behaviour_tree_xml(tmp, main_tree_id=main, node_registry=registry, search_paths=[str(folder)])
    finally:
        os.unlink(tmp)


# ---- writing ------------------------------------------------------------------------------


def arms_used(text: str, path="<tree>") -> frozenset[str] | None:
    """The arms the nodes of tree ``text`` name in their arm ports (a port the file leaves out: its default), or None
    when one of them names it from the blackboard (``{key}``): then only the running tree knows."""
    arms: set[str] = set()

    def walk(el: TreeNode) -> bool:
        for k, info in getattr(NODE_TYPES.get(el.tag), "PORTS", {}).items():
            if info.kind is ARM:
                value = el.attrs.get(k, str(info.default_value) if info.has_default else None)
                if value is None or "{" in value:
                    return False
                arms.add(value)
        return all(walk(c) for c in el.children)

    return frozenset(arms) if walk(parse(text, path)) else None


def short_name(name: str) -> str:
    """A node's own name, without the dotted path py_trees' parser gives it."""
    return name.rsplit(".", 1)[-1]


def _port_values(node) -> dict[str, str]:
    out = {}
    for k, info in type(node).INPUT_PORTS.items():
        try:
            out[k] = str(node.get_input(k))
        except Exception:
            if info.required:
                raise
    return out


def children_of(node: py_trees.behaviour.Behaviour) -> list:
    """A node's children as the tree file has them: a composite's in order, a decorator's one."""
    if isinstance(node, py_trees.decorators.Decorator):
        return [node.decorated]
    return list(node.children) if isinstance(node, py_trees.composites.Composite) else []


def preorder(root: py_trees.behaviour.Behaviour) -> list:
    """Every node, parents before their children, in file order: node ``k`` of it has uid ``k + 1``, as
    BehaviorTree.CPP numbers a tree's nodes (Groot2, the trace and the monitor all use it)."""
    out = [root]
    for child in children_of(root):
        out += preorder(child)
    return out


def model_of(node: py_trees.behaviour.Behaviour) -> TreeNode:
    """The tree model of a py_trees tree of sparta-bt's and BT.CPP's nodes (and of py_trees' own Sequence,
    Selector, Parallel and Retry, written as the BT.CPP nodes that mean the same)."""
    name = short_name(node.name)
    kids = list(node.children) if isinstance(node, py_trees.composites.Composite) else []
    if isinstance(node, py_trees.decorators.Decorator):
        kids = [node.decorated]
    kind = type(node).__name__
    if kind in NODE_TYPES or kind in STANDARD:
        return element(kind, name, map(model_of, kids), **_port_values(node))
    if isinstance(node, py_trees.composites.Sequence):
        return element("Sequence" if node.memory else "ReactiveSequence", name, map(model_of, kids))
    if isinstance(node, py_trees.composites.Selector):
        return element("Fallback" if node.memory else "ReactiveFallback", name, map(model_of, kids))
    if isinstance(node, py_trees.composites.Parallel):
        every = isinstance(node.policy, py_trees.common.ParallelPolicy.SuccessOnAll)
        return element("Parallel", name, map(model_of, kids), success_count=-1 if every else 1, failure_count=1)
    if isinstance(node, py_trees.decorators.Retry):
        return element("RetryUntilSuccessful", name, map(model_of, kids), num_attempts=node.num_failures)
    raise ValueError(f"cannot write node {node.name!r} of type {kind} as BT.CPP XML")


def nodes_model() -> TreeNode:
    """The ``<TreeNodesModel>`` that declares sparta-bt's nodes and their ports (for Groot2)."""

    def port_el(name: str, info: Port) -> TreeNode:
        attrs = {"name": name, "type": "std::string"}
        if info.has_default:
            attrs["default"] = str(info.default_value)
        return TreeNode("input_port", attrs, text=info.description)

    return TreeNode(
        "TreeNodesModel",
        {},
        [
            TreeNode(cls.MODEL_KIND, {"ID": tag}, [port_el(k, info) for k, info in cls.PORTS.items()])
            for tag, cls in NODE_TYPES.items()
        ],
    )


def document(tree_id: str, body: TreeNode) -> TreeNode:
    """A BT.CPP v4 file's model: one ``<BehaviorTree ID=tree_id>`` holding ``body``, and the nodes' model."""
    return TreeNode(
        "root",
        {"BTCPP_format": "4", "main_tree_to_execute": tree_id},
        [TreeNode("BehaviorTree", {"ID": tree_id}, [body]), nodes_model()],
    )


def _lines(el: TreeNode, depth: int) -> list[str]:
    pad = "  " * depth
    head = f"{pad}<{el.tag}" + "".join(f" {k}={quoteattr(v)}" for k, v in el.attrs.items())
    if el.text:
        return [f"{head}>{escape(el.text)}</{el.tag}>"]
    if not el.children and _kind(STANDARD.get(el.tag) or NODE_TYPES.get(el.tag)) in ("Action", "Condition"):
        return [f"{head}/>"]
    return [f"{head}>"] + [line for c in el.children for line in _lines(c, depth + 1)] + [f"{pad}</{el.tag}>"]


def write(root: TreeNode) -> str:
    """The text of a file's model (from :func:`document`): UTF-8 XML, two spaces an indent."""
    return "\n".join(['<?xml version="1.0" encoding="UTF-8"?>', *_lines(root, 0), ""])


def node_models() -> list[str]:
    """The ``<TreeNodesModel>`` lines that declare sparta-bt's nodes and their ports."""
    return _lines(nodes_model(), 1)


def to_xml(root: py_trees.behaviour.Behaviour, tree_id: str) -> str:
    """BehaviorTree.CPP v4 XML of a tree (with a TreeNodesModel)."""
    return write(document(tree_id, model_of(root)))


def save(text: str, path) -> Path:
    """Write a tree file as UTF-8 (whatever encoding the text was read from)."""
    return atomic_write(path, _DECL_ENCODING.sub(r'\1 encoding="UTF-8"', text, count=1))


GOAL_PORTS = ("mean", "sd", "correlation", "terms", "inverse", "step", "timeout", "mode")  # not drawn


def dot(text: str, path="<tree>") -> str:
    """Graphviz DOT text of a tree file's main tree: one box per node (its type, its name, and its ports but
    the goal's numbers), SubTrees drawn in place; node names may hold any character."""
    main, tree = _validated(text, path, None)
    trees = {t.attrs.get("ID"): t for t in parse(text, path).children if t.tag == "BehaviorTree"}
    lines = [
        "digraph tree {",
        "  graph [rankdir=TB, ordering=out];",
        '  node [shape=box, fontname="Helvetica", fontsize=10];',
    ]
    count = [0]

    def q(label: str) -> str:
        return '"' + label.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n") + '"'

    def add(el: TreeNode) -> str:
        node_id = f"n{count[0]}"
        count[0] += 1
        if el.tag == SUBTREE:
            body = trees[el.attrs["ID"]].children[0]
            label = f"SubTree {el.attrs['ID']}"
            lines.append(f"  {node_id} [label={q(label)}, style=dashed];")
            lines.append(f"  {node_id} -> {add(body)};")
            return node_id
        name = el.attrs.get("name", "")
        ports = [f"{k}={v}" for k, v in el.attrs.items() if k != "name" and k not in GOAL_PORTS and v != ""]
        label = "\n".join([el.tag, *([name] if name and name != el.tag else []), *ports])
        shape = "" if el.tag in NODE_TYPES else ", style=rounded"
        lines.append(f"  {node_id} [label={q(label)}{shape}];")
        for c in el.children:
            lines.append(f"  {node_id} -> {add(c)};")
        return node_id

    add(tree.children[0])
    lines.append("}")
    return "\n".join(lines) + "\n"


def outline(text: str, path="<tree>") -> str:
    """The main tree of a tree file as indented text: each node's type, its own name and its ports but the
    goal's numbers (SubTrees expanded under their line)."""
    main, tree = _validated(text, path, None)
    trees = {t.attrs.get("ID"): t for t in parse(text, path).children if t.tag == "BehaviorTree"}
    out: list[str] = []

    def add(el: TreeNode, lead: str, branch: str) -> None:
        name = el.attrs.get("name", "")
        ports = " ".join(f"{k}={v}" for k, v in el.attrs.items() if k not in ("name", *GOAL_PORTS) and v != "")
        out.append(
            f"{lead}{branch}{el.tag}"
            + (f"  {name}" if name and name != el.tag else "")
            + (f"  [{ports}]" if ports else "")
        )
        kids = [trees[el.attrs["ID"]].children[0]] if el.tag == SUBTREE else el.children
        inner = lead + ("   " if branch == "└─ " else "│  " if branch else "")
        for i, c in enumerate(kids):
            add(c, inner, "└─ " if i == len(kids) - 1 else "├─ ")

    add(tree.children[0], "", "")
    return "\n".join(out)
