"""``sparta-bt tree show|render`` and ``trace show|replay``: look at trees and at what a run did."""

from __future__ import annotations

import sys
from pathlib import Path

from ..files import atomic_write
from .args import console, group, int_arg, json_arg, out_path, write_json


def cmd_tree_show(args) -> int:
    """Print a tree file as an outline: each node's type, name and ports (the goals' numbers left out)."""
    from ..files import read_text
    from ..tree import xml as tree_xml

    text = read_text(Path(args.file), "tree file", tree_xml.TreeFileError, xml=True)
    tree_xml.load(args.file)  # every check of a run first
    print(tree_xml.outline(text, args.file))
    return 0


def cmd_tree_render(args) -> int:
    """Draw a tree file with Graphviz (or write its .dot file when Graphviz is absent)."""
    import shutil
    import subprocess

    from ..files import read_text
    from ..tree import xml as tree_xml

    text = read_text(Path(args.file), "tree file", tree_xml.TreeFileError, xml=True)
    dot = tree_xml.dot(text, args.file)
    out = Path(args.output)
    dot_path = out.with_suffix(".dot")
    atomic_write(dot_path, dot)
    if out.suffix == ".dot":
        print(f"wrote {dot_path}")
        return 0
    fmt = out.suffix[1:]
    if shutil.which("dot") is None:
        print(
            f"Graphviz 'dot' is not installed, so no {fmt} was drawn; wrote {dot_path} "
            f"(render it with: dot -T{fmt} {dot_path} -o {out})"
        )
        return 0
    image = subprocess.run(["dot", f"-T{fmt}", str(dot_path)], capture_output=True, check=True).stdout
    atomic_write(out, image)
    print(f"wrote {out} and {dot_path}")
    return 0


def _ports_of(tree_file: Path) -> dict[str, str]:
    """Node name -> its ports (the goals' numbers left out) in the run's ``tree.xml``, if it is there and readable."""
    from ..tree import xml as tree_xml

    try:
        model = tree_xml.parse(tree_file.read_text(encoding="utf-8"), tree_file)
    except (OSError, UnicodeDecodeError, tree_xml.TreeFileError):
        return {}
    out: dict[str, str] = {}
    for bt in model.children:
        stack = list(bt.children)
        while stack:
            el = stack.pop()
            stack.extend(el.children)
            shown = [f"{k}={v}" for k, v in el.attrs.items() if k not in ("name", *tree_xml.GOAL_PORTS) and v != ""]
            if el.attrs.get("name") and shown:
                out[el.attrs["name"]] = " ".join(shown)
    return out


def cmd_trace_replay(args) -> int:
    """Serve the monitor page over a recorded run (its ``trace.jsonl`` and ``tree.xml``) until interrupted."""
    import time

    from ..run import read_trace
    from ..run.monitor import Monitor, frames_of
    from ..tree import xml as tree_xml

    folder = Path(args.folder)
    root = tree_xml.load(folder / "tree.xml")
    frames = frames_of(read_trace(folder / "trace.jsonl"))
    if not frames:
        print(f"error: {folder / 'trace.jsonl'}: no node statuses with uids (older than the monitor?)", file=sys.stderr)
        return 2
    page = Monitor(root, port=args.port, frames=frames)
    print(f"replay of {folder} ({len(frames)} frames): {page.url}  (Ctrl-C to stop)", flush=True)
    try:
        while True:
            time.sleep(3600)
    finally:
        page.close()


def cmd_trace_show(args) -> int:
    """A timeline of a run's node statuses (``trace.jsonl``), with the run's halts and resumptions; each node's
    type, and its ports from the run's ``tree.xml`` beside the trace."""
    from rich.markup import escape  # node names and messages are the user's text, not markup
    from rich.table import Table

    from ..run import read_trace

    table = Table(title=str(args.file))
    ports = _ports_of(Path(args.file).with_name("tree.xml"))
    for col in ("t [s]", "node", "type", "ports", "status", "message"):
        table.add_column(col)
    colours = {"RUNNING": "yellow", "SUCCESS": "green", "FAILURE": "red", "INVALID": "dim"}
    records = read_trace(args.file)
    for r in records:
        if r["status"] == "INVALID" and not args.all:
            continue
        msg = r["message"]
        own = f"{r['node']}: "  # a node's message starts with its own dotted name: keep what it says
        if own in msg:
            msg = msg[msg.index(own) + len(own) :]
        status = f"[{colours[r['status']]}]{r['status']}[/]" if r["status"] in colours else escape(r["status"])
        cells = (r["node"], r.get("type", ""), ports.get(r["node"], ""))
        table.add_row(f"{r['t']:.2f}", *(escape(c) for c in cells), status, escape(msg[:100]))
    console().print(table)
    if args.json:
        shown = [r for r in records if args.all or r["status"] != "INVALID"]
        write_json(args.json, {"trace": str(args.file), "records": shown})
    return 0


def add_commands(sub) -> None:
    """Add this module's commands to the ``sparta-bt`` subparsers ``sub``."""
    tsub = group(sub, "tree", "inspect behaviour-tree files")
    tshow = tsub.add_parser("show", help="the tree as an outline: each node's type, name and ports")
    tshow.add_argument("file", metavar="tree.xml")
    tshow.set_defaults(func=cmd_tree_show)
    trender = tsub.add_parser("render", help="draw the tree (Graphviz if installed, else the .dot file)")
    trender.add_argument("file", metavar="tree.xml")
    trender.add_argument(
        "-o", "--output", required=True, metavar="tree.svg", type=out_path(".svg", ".png", ".pdf", ".dot")
    )
    trender.set_defaults(func=cmd_tree_render)

    trsub = group(sub, "trace", "inspect run traces")
    trshow = trsub.add_parser("show", help="a timeline of node statuses")
    trshow.add_argument("file", metavar="trace.jsonl")
    trshow.add_argument("--all", action="store_true", help="also show INVALID (reset) entries")
    json_arg(trshow)
    trshow.set_defaults(func=cmd_trace_show)
    trrep = trsub.add_parser("replay", help="a run's tree in the browser, with a time slider over its trace")
    trrep.add_argument("folder", metavar="runs/NAME", help="a run's folder (trace.jsonl and tree.xml)")
    trrep.add_argument("--port", type=int_arg(0, 65535), default=0, help="127.0.0.1:PORT (default: a free one)")
    trrep.set_defaults(func=cmd_trace_replay)
