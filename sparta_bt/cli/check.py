"""``sparta-bt check``: read files as sparta-bt would and say what is wrong with each, by line."""

from __future__ import annotations

import sys
from pathlib import Path

from ..files import LocatedError
from .args import json_arg, write_json


def check_file(path) -> str:
    """What a user file is, after reading it as sparta-bt would (a :class:`LocatedError` if it is not usable)."""
    path = Path(path)
    suffix = path.suffix.lower()
    if path.is_dir():
        from ..demo import load_dir

        demos = load_dir(path)
        return f"folder of {len(demos)} demonstrations"
    if suffix in (".csv", ".npz"):
        from ..demo import load

        d = load(path)
        return f"demonstration: {d.n_objects} objects, {d.n_frames} frames, {len(d.events)} labels"
    if suffix == ".xml":
        from ..tree import xml as tree_xml

        root = tree_xml.load(path)
        return f"tree: {sum(1 for _ in root.iterate())} nodes"
    if suffix in (".yaml", ".yml"):
        from ..files import load_yaml

        raw = load_yaml(path, "YAML file")
        if isinstance(raw, dict) and "format_version" in raw:
            from ..skeleton import TaskSkeleton

            sk = TaskSkeleton.load(path)
            return f"skeleton: {len(sk.steps)} steps, {len(sk.objects)} objects"
        from ..task import load_any_task

        t = load_any_task(path)
        if hasattr(t, "objects"):
            return f"task {t.name!r}: {len(t.objects)} objects, {len(t.success)} success predicates"
        return f"demonstration set {t.name!r}"
    raise LocatedError(
        path,
        None,
        "expected a task, set or skeleton (.yaml), a tree (.xml) or a demonstration (.csv, .npz, or a folder of them)",
    )


def cmd_check(args) -> int:
    """Check each file as sparta-bt would read it; exit 2 if any is unusable."""
    bad = 0
    rows = []
    for f in args.files:
        try:
            what = check_file(f)
            print(f"ok     {f}: {what}")
            rows.append({"file": str(f), "ok": True, "what": what})
        except LocatedError as exc:
            bad += 1
            print(f"error: {exc}", file=sys.stderr)
            rows.append({"file": str(f), "ok": False, "error": str(exc)})
    if args.json:
        write_json(args.json, {"files": rows})
    return 2 if bad else 0


def add_commands(sub) -> None:
    """Add this module's commands to the ``sparta-bt`` subparsers ``sub``."""
    chk = sub.add_parser("check", help="read files as sparta-bt would and say what is wrong with each, by line")
    chk.add_argument(
        "files",
        nargs="+",
        metavar="FILE",
        help="task / set / skeleton YAML, tree XML, demonstration CSV / NPZ or a folder of them",
    )
    json_arg(chk)
    chk.set_defaults(func=cmd_check)
