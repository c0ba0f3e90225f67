"""Trees on disk: BehaviorTree.CPP v4 XML, written here and read with py_trees' own parser.

:func:`to_xml` writes a py_trees tree of sparta-bt nodes (and py_trees' Sequence, Selector
and Retry) as ``<root BTCPP_format="4">`` with one ``<BehaviorTree>`` and a
``<TreeNodesModel>`` that declares every custom node and its ports, so that Groot2 opens
it. :func:`load` validates a (possibly edited) file first, so that a mistake comes back as
one :class:`TreeFileError` with its line number (malformed XML, an unknown node type, a
missing or mistyped port, an unknown object), and then builds the tree with
``py_trees.parsers.behaviour_tree_xml``. Writing what was read gives the same text.
"""
from __future__ import annotations

import re
import xml.parsers.expat
from dataclasses import dataclass, field
from pathlib import Path
from xml.sax.saxutils import quoteattr

import numpy as np
import py_trees

from ..files import LocatedError, atomic_write, brief, read_text
from .nodes import NODE_TYPES, Hold, parse_vector

BUILTIN = {"Sequence": {"memory"}, "Selector": {"memory"}, "Fallback": {"memory"}, "Retry": {"num_failures"},
           "Parallel": {"success_count", "failure_count"}}
MODEL_KIND = {"Grasp": "Action", "Place": "Action", "Hold": "Decorator", "IsHolding": "Condition", "AtGoal": "Condition"}


MAX_DEPTH = 64                 # nesting of tree elements
SD_RANGE = (1e-6, 1e3)         # a goal's standard deviations (m, rad) a controller can use
TIME_RANGE = (1e-3, 1e6)       # seconds of a node's timeout


_DECL_ENCODING = re.compile(r"""^(<\?xml[^>]*?)\s+encoding\s*=\s*["'][^"']*["']""")


class TreeFileError(LocatedError):
    """A tree file that cannot be used: file, line and reason."""


@dataclass
class _El:
    tag: str
    attrs: dict
    line: int
    children: list = field(default_factory=list)


def _parse(text: str, path) -> _El:
    root: list[_El] = []
    stack: list[_El] = []
    p = xml.parsers.expat.ParserCreate()

    def start(tag, attrs):
        if len(stack) >= MAX_DEPTH:
            raise TreeFileError(path, p.CurrentLineNumber, f"elements nested deeper than {MAX_DEPTH} levels")
        el = _El(tag, dict(attrs), p.CurrentLineNumber)
        (stack[-1].children if stack else root).append(el)
        stack.append(el)

    p.StartElementHandler = start
    p.EndElementHandler = lambda tag: stack.pop()
    text = _DECL_ENCODING.sub(r"\1", text, count=1)   # decoded already: the declared encoding no longer applies
    try:
        p.Parse(text, True)
    except xml.parsers.expat.ExpatError as exc:
        raise TreeFileError(path, exc.lineno, f"malformed XML: {xml.parsers.expat.ErrorString(exc.code)}") from None
    if not root:
        raise TreeFileError(path, 1, "empty file: expected <root BTCPP_format=\"4\">")
    return root[0]


def _check_node(el: _El, path, objects: set | None):
    if el.tag in BUILTIN:
        unknown = set(el.attrs) - BUILTIN[el.tag] - {"name"}
        if unknown:
            raise TreeFileError(path, el.line, f"<{el.tag}>: unknown attribute {brief(sorted(unknown)[0])}")
        if "memory" in el.attrs and el.attrs["memory"] not in ("true", "false"):
            raise TreeFileError(path, el.line, f"<{el.tag}>: memory {brief(el.attrs['memory'])}: expected true or false")
        if el.tag == "Parallel":
            sc, fc = el.attrs.get("success_count", "-1"), el.attrs.get("failure_count", "1")
            if sc not in ("-1", str(len(el.children))):
                raise TreeFileError(path, el.line, f"<Parallel>: success_count {sc!r}: expected -1 or the number of "
                                                   f"children ({len(el.children)}): every child must succeed")
            if fc != "1":
                raise TreeFileError(path, el.line, f"<Parallel>: failure_count {fc!r}: expected 1 (one failing child "
                                                   "fails the Parallel)")
        if el.tag == "Retry":
            if len(el.children) != 1:
                raise TreeFileError(path, el.line, "<Retry> must have exactly one child")
            if not re.fullmatch(r"[0-9]{1,6}", el.attrs.get("num_failures", "")) or int(el.attrs["num_failures"]) < 1:
                raise TreeFileError(path, el.line, "<Retry>: num_failures must be a whole number >= 1")
        for c in el.children:
            _check_node(c, path, objects)
        return
    cls = NODE_TYPES.get(el.tag)
    if cls is None:
        known = ", ".join(sorted(NODE_TYPES) + sorted(BUILTIN))
        raise TreeFileError(path, el.line, f"unknown node type <{el.tag[:60]}>; known: {known}")
    ports = cls.INPUT_PORTS
    for k in el.attrs:
        if k != "name" and k not in ports:
            raise TreeFileError(path, el.line, f"<{el.tag}>: unknown port {brief(k)} (ports: {', '.join(ports)})")
    for k, info in ports.items():
        if info.required and k not in el.attrs:
            raise TreeFileError(path, el.line, f"<{el.tag}>: missing port {k!r}")
    a = el.attrs
    try:
        if "mean" in a:
            parse_vector(a["mean"], 6, "port 'mean'")
        if "sd" in a:
            sd = parse_vector(a["sd"], 6, "port 'sd'")
            if np.any(sd < SD_RANGE[0]) or np.any(sd > SD_RANGE[1]):
                raise ValueError(f"port 'sd': standard deviations must lie in {SD_RANGE[0]:g}..{SD_RANGE[1]:g}")
        if "timeout" in a:
            _number(a["timeout"], "port 'timeout'", "seconds", *TIME_RANGE)
        if "tolerance" in a:
            _number(a["tolerance"], "port 'tolerance'", "a tolerance", 1e-9, 1e6)
    except ValueError as exc:
        raise TreeFileError(path, el.line, f"<{el.tag}>: {exc}") from None
    if "arm" in a and a["arm"] not in ("right", "left"):
        raise TreeFileError(path, el.line, f"<{el.tag}>: port 'arm': expected right or left, got {brief(a['arm'])}")
    if objects is not None:
        for k in ("object", "reference"):
            if k in a and a[k] not in objects and a[k] != "world":
                raise TreeFileError(path, el.line, f"<{el.tag}>: port {k!r}: unknown object {brief(a[k])}")
    if cls is Hold and len(el.children) != 1:
        raise TreeFileError(path, el.line, "<Hold> must have exactly one child")
    if cls is not Hold and el.children:
        raise TreeFileError(path, el.line, f"<{el.tag}> takes no children")
    for c in el.children:
        _check_node(c, path, objects)


def _number(text: str, what: str, unit: str, lo: float, hi: float) -> float:
    try:
        v = float(text)
    except ValueError:
        v = float("nan")
    if not lo <= v <= hi:           # also refuses NaN
        raise ValueError(f"{what}: expected {unit} in {lo:g}..{hi:g}, got {brief(text)}")
    return v


def validate(text: str, path="<tree>", objects: set | None = None) -> str:
    """Check a tree file; returns the main tree's ID or raises :class:`TreeFileError`."""
    root = _parse(text, path)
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
    return main


def load(path, objects: set | None = None) -> py_trees.behaviour.Behaviour:
    """Validate and build the tree of a BT.CPP v4 file (with py_trees' XML parser)."""
    path = Path(path)
    return loads(read_text(path, "tree file", TreeFileError, xml=True), path, objects)


def loads(text: str, path="<tree>", objects: set | None = None) -> py_trees.behaviour.Behaviour:
    """Validate and build the tree of BT.CPP v4 ``text`` (``path`` names it in errors and for imports)."""
    path = Path(path)
    main = validate(text, path, objects)
    registry = {**py_trees.ports.get_ports_registry(), **NODE_TYPES}
    try:
        root = _build(text, main, registry, path.parent)
    except Exception as exc:  # the parser's own errors, located as well as it can
        raise TreeFileError(path, None, f"py_trees could not build the tree: {brief(str(exc))}") from None
    tree = next(t for t in _parse(text, path).children if t.tag == "BehaviorTree" and t.attrs.get("ID") == main)
    _parallel_policies(tree.children[0], root)
    return root


def _build(text: str, main: str, registry: dict, folder: Path):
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


def _parallel_policies(el: _El, node) -> None:
    """Give every Parallel BT.CPP's meaning (succeed when all children have; fail when one fails).

    py_trees' parser reads its own ``policy`` attribute, not BT.CPP's ``success_count``; the
    validator allows only success_count = -1 or all children, which is SuccessOnAll.
    """
    if isinstance(node, py_trees.composites.Parallel):
        node.policy = py_trees.common.ParallelPolicy.SuccessOnAll(synchronise=True)
    kids = list(node.children) if isinstance(node, py_trees.composites.Composite) else \
        [node.decorated] if isinstance(node, py_trees.decorators.Decorator) else []
    for c_el, c in zip(el.children, kids):
        _parallel_policies(c_el, c)


# ---- writing ------------------------------------------------------------------------------

def short_name(name: str) -> str:
    """A node's own name, without the dotted path py_trees' parser gives it."""
    return name.rsplit(".", 1)[-1]


def _port_values(node) -> dict:
    out = {}
    for k, info in type(node).INPUT_PORTS.items():
        try:
            out[k] = str(node.get_input(k))
        except Exception:
            if info.required:
                raise
    return out


def _node_xml(node, depth: int) -> list[str]:
    pad = "  " * depth
    name = short_name(node.name)
    kind = type(node).__name__
    if isinstance(node, (py_trees.composites.Sequence, py_trees.composites.Selector)):
        tag = "Sequence" if isinstance(node, py_trees.composites.Sequence) else "Selector"
        head = f"{pad}<{tag} name={quoteattr(name)} memory={quoteattr(str(node.memory).lower())}>"
        return [head] + [line for c in node.children for line in _node_xml(c, depth + 1)] + [f"{pad}</{tag}>"]
    if isinstance(node, py_trees.composites.Parallel):
        head = f'{pad}<Parallel name={quoteattr(name)} success_count="-1" failure_count="1">'
        return [head] + [line for c in node.children for line in _node_xml(c, depth + 1)] + [f"{pad}</Parallel>"]
    if isinstance(node, py_trees.decorators.Retry):
        head = f"{pad}<Retry name={quoteattr(name)} num_failures=\"{node.num_failures}\">"
        return [head] + _node_xml(node.decorated, depth + 1) + [f"{pad}</Retry>"]
    if kind not in NODE_TYPES:
        raise ValueError(f"cannot write node {node.name!r} of type {kind} as BT.CPP XML")
    attrs = " ".join(f"{k}={quoteattr(v)}" for k, v in _port_values(node).items())
    if isinstance(node, Hold):
        return [f"{pad}<Hold name={quoteattr(name)} {attrs}>"] + _node_xml(node.decorated, depth + 1) + [f"{pad}</Hold>"]
    return [f"{pad}<{kind} name={quoteattr(name)} {attrs}/>"]


def node_models() -> list[str]:
    """The ``<TreeNodesModel>`` lines that declare sparta-bt's nodes and their ports."""
    lines = ["  <TreeNodesModel>"]
    for name, cls in NODE_TYPES.items():
        lines.append(f"    <{MODEL_KIND[name]} ID=\"{name}\">")
        for port, info in cls.INPUT_PORTS.items():
            default = f" default={quoteattr(str(info.default_value))}" if info.has_default else ""
            lines.append(f"      <input_port name=\"{port}\" type=\"std::string\"{default}>"
                         f"{info.description}</input_port>")
        lines.append(f"    </{MODEL_KIND[name]}>")
    lines.append("  </TreeNodesModel>")
    return lines


def to_xml(root, tree_id: str) -> str:
    """BehaviorTree.CPP v4 XML of a tree (with a TreeNodesModel)."""
    lines = ['<?xml version="1.0" encoding="UTF-8"?>',
             f'<root BTCPP_format="4" main_tree_to_execute={quoteattr(tree_id)}>',
             f"  <BehaviorTree ID={quoteattr(tree_id)}>"]
    lines += _node_xml(root, 2)
    lines += ["  </BehaviorTree>"] + node_models() + ["</root>", ""]
    return "\n".join(lines)


def save(text: str, path) -> Path:
    """Write a tree file as UTF-8 (whatever encoding the text was read from)."""
    return atomic_write(path, _DECL_ENCODING.sub(r'\1 encoding="UTF-8"', text, count=1))
