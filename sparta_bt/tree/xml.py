"""Trees on disk: BehaviorTree.CPP v4 XML, written and read here only (built with py_trees' parser).

A tree is first a model, :class:`TreeNode` (tag, attributes, children): :func:`element`
makes one node with its declared ports written by their types, :func:`document` wraps a
tree as ``<root BTCPP_format="4">`` with one ``<BehaviorTree>`` and a ``<TreeNodesModel>``
that declares every custom node and its ports (so that Groot2 opens it), and
:func:`write` is the one writer of its text. :func:`to_xml` writes a py_trees tree of
sparta-bt nodes (and py_trees' Sequence, Selector, Parallel and Retry) the same way. :func:`load` validates a (possibly edited) file first, so that a mistake comes back as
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
from xml.sax.saxutils import escape, quoteattr

import py_trees

from ..files import LocatedError, atomic_write, brief, read_text
from .nodes import BUILTIN, NODE_TYPES
from .ports import ObjectName, Port, PortError

MAX_DEPTH = 64  # nesting of tree elements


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


def declared_ports(tag: str) -> dict[str, Port]:
    """The ports of node type ``tag`` (a sparta-bt node or a control node); KeyError if none has that tag."""
    return BUILTIN[tag] if tag in BUILTIN else NODE_TYPES[tag].PORTS


def element(tag: str, name: str, children: Iterable[TreeNode] = (), **values: object) -> TreeNode:
    """A node of type ``tag`` named ``name``: its ports in declared order, written by their types, defaults filled in."""
    ports = declared_ports(tag)
    unknown = set(values) - set(ports)
    if unknown:
        raise ValueError(f"<{tag}> has no port {sorted(unknown)[0]!r}")
    attrs = {"name": name}
    for k, info in ports.items():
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


def _check_node(el: TreeNode, path, objects: set | None) -> None:
    builtin = el.tag in BUILTIN
    if not builtin and el.tag not in NODE_TYPES:
        known = ", ".join(sorted(NODE_TYPES) + sorted(BUILTIN))
        raise TreeFileError(path, el.line, f"unknown node type <{el.tag[:60]}>; known: {known}")
    ports = declared_ports(el.tag)
    for k in el.attrs:
        if k != "name" and k not in ports:
            what = "attribute" if builtin else "port"
            also = "" if builtin else f" (ports: {', '.join(ports)})"
            raise TreeFileError(path, el.line, f"<{el.tag}>: unknown {what} {brief(k)}{also}")
    if builtin:
        _check_control(el, path)
    else:
        for k, info in ports.items():
            if info.required and k not in el.attrs:
                raise TreeFileError(path, el.line, f"<{el.tag}>: missing port {k!r}")
    for k, info in ports.items():
        if k not in el.attrs and not (builtin and info.required):
            continue
        value = el.attrs.get(k, "")
        try:
            info.parse(value, k if builtin else f"port {k!r}")
        except PortError as exc:
            raise TreeFileError(path, el.line, f"<{el.tag}>: {exc}") from None
        if objects is not None and isinstance(info.kind, ObjectName):
            for name in info.kind.names(value):
                if name not in objects and name != "world":
                    raise TreeFileError(path, el.line, f"<{el.tag}>: port {k!r}: unknown object {brief(name)}")
    if not builtin:
        if NODE_TYPES[el.tag].MODEL_KIND == "Decorator" and len(el.children) != 1:
            raise TreeFileError(path, el.line, f"<{el.tag}> must have exactly one child")
        if NODE_TYPES[el.tag].MODEL_KIND != "Decorator" and el.children:
            raise TreeFileError(path, el.line, f"<{el.tag}> takes no children")
    for c in el.children:
        _check_node(c, path, objects)


def _check_control(el: TreeNode, path) -> None:
    """What py_trees' parser would build differently from BT.CPP: a Parallel's policy, a Retry's one child."""
    if el.tag == "Parallel":
        sc, fc = el.attrs.get("success_count", "-1"), el.attrs.get("failure_count", "1")
        if sc not in ("-1", str(len(el.children))):
            raise TreeFileError(
                path,
                el.line,
                f"<Parallel>: success_count {sc!r}: expected -1 or the number of "
                f"children ({len(el.children)}): every child must succeed",
            )
        if fc != "1":
            raise TreeFileError(
                path, el.line, f"<Parallel>: failure_count {fc!r}: expected 1 (one failing child fails the Parallel)"
            )
    if el.tag == "Retry" and len(el.children) != 1:
        raise TreeFileError(path, el.line, "<Retry> must have exactly one child")


def validate(text: str, path="<tree>", objects: set | None = None) -> str | None:
    """Check a tree file; returns the main tree's ID or raises :class:`TreeFileError`."""
    return _validated(text, path, objects)[0]


def _validated(text: str, path, objects: set | None) -> tuple[str | None, TreeNode]:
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
    if len(tree.children) != 1:
        raise TreeFileError(path, tree.line, "a <BehaviorTree> holds exactly one root node")
    _check_node(tree.children[0], path, objects)
    return main, tree


def load(path, objects: set | None = None) -> py_trees.behaviour.Behaviour:
    """Validate and build the tree of a BT.CPP v4 file (with py_trees' XML parser)."""
    path = Path(path)
    return loads(read_text(path, "tree file", TreeFileError, xml=True), path, objects)


def loads(text: str, path="<tree>", objects: set | None = None) -> py_trees.behaviour.Behaviour:
    """Validate and build the tree of BT.CPP v4 ``text`` (``path`` names it in errors and for imports)."""
    path = Path(path)
    main, tree = _validated(text, path, objects)
    registry = {**py_trees.ports.get_ports_registry(), **NODE_TYPES}
    try:
        root = _build(text, main, registry, path.parent)
    except Exception as exc:  # the parser's own errors, located as well as it can
        raise TreeFileError(path, None, f"py_trees could not build the tree: {brief(str(exc))}") from None
    _parallel_policies(tree.children[0], root)
    return root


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


def _parallel_policies(el: TreeNode, node) -> None:
    """Give every Parallel BT.CPP's meaning (succeed when all children have; fail when one fails).

    py_trees' parser reads its own ``policy`` attribute, not BT.CPP's ``success_count``; the
    validator allows only success_count = -1 or all children, which is SuccessOnAll.
    """
    if isinstance(node, py_trees.composites.Parallel):
        node.policy = py_trees.common.ParallelPolicy.SuccessOnAll(synchronise=True)
    kids = (
        list(node.children)
        if isinstance(node, py_trees.composites.Composite)
        else [node.decorated]
        if isinstance(node, py_trees.decorators.Decorator)
        else []
    )
    for c_el, c in zip(el.children, kids):
        _parallel_policies(c_el, c)


# ---- writing ------------------------------------------------------------------------------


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


def model_of(node: py_trees.behaviour.Behaviour) -> TreeNode:
    """The tree model of a py_trees tree of sparta-bt nodes and py_trees' Sequence, Selector, Parallel and Retry."""
    name = short_name(node.name)
    if isinstance(node, (py_trees.composites.Sequence, py_trees.composites.Selector)):
        tag = "Sequence" if isinstance(node, py_trees.composites.Sequence) else "Selector"
        return element(tag, name, map(model_of, node.children), memory=node.memory)
    if isinstance(node, py_trees.composites.Parallel):
        return element("Parallel", name, map(model_of, node.children))
    if isinstance(node, py_trees.decorators.Retry):
        return element("Retry", name, [model_of(node.decorated)], num_failures=node.num_failures)
    kind = type(node).__name__
    if kind not in NODE_TYPES:
        raise ValueError(f"cannot write node {node.name!r} of type {kind} as BT.CPP XML")
    children = [model_of(node.decorated)] if isinstance(node, py_trees.decorators.Decorator) else []
    return element(kind, name, children, **_port_values(node))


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
    if not el.children and el.tag not in BUILTIN:  # a control node is written open and closed, even empty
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
