"""The ``sparta-bt`` command: parse arguments, call the library, print results.

Every subcommand is a small function ``cmd_*``; errors a user can act on (a bad file, an
unknown plugin) are printed as one ``error:`` line with the location, and exit with status 2.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

from . import __version__
from .demo import DemoFormatError
from .registry import PluginError

USER_ERRORS: tuple[type[Exception], ...] = (DemoFormatError, PluginError, FileNotFoundError)


def _console():
    from rich.console import Console

    console = Console()
    return console if console.is_terminal else Console(width=160)


# ---- demos -------------------------------------------------------------------------------

def cmd_demos_info(args) -> int:
    from rich.table import Table

    from .demo import demo_files, load

    files: list[Path] = []
    for p in map(Path, args.paths):
        if p.is_dir():
            found = demo_files(p)
            if not found:
                raise DemoFormatError(p, None, None, "no demonstrations (*.csv or *.npz) in this folder")
            files += found
        else:
            files.append(p)
    table = Table(title="demonstrations")
    for col in ("file", "objects", "manipulators", "frames", "rate Hz", "duration s", "visible", "labels"):
        table.add_column(col, justify="left" if col in ("file", "manipulators") else "right")
    for f in files:
        d = load(f)
        table.add_row(f.name, str(d.n_objects), ", ".join(d.manipulators) or "-", str(d.n_frames),
                      f"{d.rate:.1f}", f"{d.duration:.1f}", f"{d.visible.mean():.0%}", str(len(d.events)))
    _console().print(table)
    return 0


def cmd_demos_plot(args) -> int:
    from .demo import load
    from .plots import plot_demo

    out = plot_demo(load(args.file), args.output)
    print(f"wrote {out}")
    return 0


def cmd_demos_import(args) -> int:
    from .importers import boxed

    if args.source != "boxed":
        raise PluginError(f"unknown demonstration source {args.source!r}; known: boxed")
    written = boxed.import_scenes(args.scenes, args.output, rate=args.rate,
                                  progress=lambda p: print(f"wrote {p}"))
    print(f"{len(written)} scene(s) converted into {args.output}")
    return 0


# ---- run ---------------------------------------------------------------------------------

def cmd_run(args) -> int:
    print("sparta-bt run is not available yet: the behaviour-tree executive and the PR2 "
          "simulation are not implemented in this version. Nothing was run.", file=sys.stderr)
    return 3


# ---- bench -------------------------------------------------------------------------------

def cmd_bench(args) -> int:
    from . import bench

    return bench.main(args)


# ---- parser ------------------------------------------------------------------------------

def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="sparta-bt", description=(
        "Learn what a demonstrated manipulation task achieves and run it as a behaviour tree."))
    p.add_argument("--version", action="version", version=f"sparta-bt {__version__}")
    sub = p.add_subparsers(dest="command", metavar="COMMAND")
    sub.required = True

    demos = sub.add_parser("demos", help="inspect, plot and import demonstrations")
    dsub = demos.add_subparsers(dest="demos_command", metavar="SUBCOMMAND")
    dsub.required = True
    info = dsub.add_parser("info", help="a table of demonstrations: objects, frames, rate, visibility")
    info.add_argument("paths", nargs="+", metavar="FILE|DIR")
    info.set_defaults(func=cmd_demos_info)
    plot = dsub.add_parser("plot", help="per-object speed over time, visibility and labels, as an image")
    plot.add_argument("file", metavar="FILE")
    plot.add_argument("-o", "--output", required=True, metavar="OUT.png")
    plot.set_defaults(func=cmd_demos_plot)
    imp = dsub.add_parser("import", help="convert recordings of another format into demonstrations")
    imp.add_argument("source", choices=["boxed"], help="the recording format")
    imp.add_argument("scenes", nargs="+", metavar="SCENE_DIR")
    imp.add_argument("-o", "--output", required=True, metavar="OUT_DIR")
    imp.add_argument("--rate", type=float, default=20.0, help="frame rate of the output grid in Hz (default 20)")
    imp.set_defaults(func=cmd_demos_import)

    run = sub.add_parser("run", help="learn a task and execute it on the PR2 (not available yet)")
    run.add_argument("task", metavar="TASK.yaml")
    run.add_argument("--sim", action="store_true", help="run in the PyBullet simulation")
    run.set_defaults(func=cmd_run)

    bench = sub.add_parser("bench", help="benchmarks that print their figures")
    bench.add_argument("name", choices=["demo-io"], help="what to measure")
    bench.add_argument("--small", action="store_true", help="a small size (as CI runs it)")
    bench.add_argument("--json", metavar="FILE", help="also write the figures as JSON")
    bench.set_defaults(func=cmd_bench)
    return p


def main(argv=None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return int(args.func(args) or 0)
    except USER_ERRORS as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
