"""Argument types and output helpers shared by the commands: checked numbers, seeds, output paths, tables."""

from __future__ import annotations

import argparse
from pathlib import Path

from ..files import LocatedError, check_output
from ..registry import PluginError

VERBOSITY = 0  # -1 with -q (results and errors only), 0 by default, 1 with -v (progress and debug lines too)


def set_verbosity(level: int) -> None:
    """Set how much the commands print (``sparta-bt -q`` -1, default 0, ``-v`` 1), and Python logging's
    level for ``sparta_bt`` to match (ERROR, WARNING, DEBUG; with -q, Python warnings go through it too)."""
    import logging

    global VERBOSITY
    VERBOSITY = level
    log = logging.getLogger("sparta_bt")
    log.setLevel({-1: logging.ERROR, 0: logging.WARNING}.get(level, logging.DEBUG))
    if not log.handlers:
        handler = logging.StreamHandler()
        handler.setFormatter(logging.Formatter("%(levelname)s %(name)s: %(message)s"))
        log.addHandler(handler)
    logging.captureWarnings(level < 0)
    logging.getLogger("py.warnings").setLevel(logging.ERROR if level < 0 else logging.WARNING)


def say(*parts) -> None:
    """Print a progress line (what a command is doing), unless ``-q``."""
    if VERBOSITY >= 0:
        print(*parts, flush=True)


def debug(*parts) -> None:
    """Print a debug line (files read, parameters used, timings) with ``-v`` only."""
    if VERBOSITY > 0:
        print("debug:", *parts, flush=True)


def progress():
    """A progress bar on the console for loops over demonstrations, subsets or episodes (none with ``-q``)."""
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

    return Progress(
        TextColumn("{task.description}"),
        BarColumn(),
        MofNCompleteColumn(),
        TimeElapsedColumn(),
        console=console(),
        transient=False,
        disable=VERBOSITY < 0,
    )


def settings(pairs) -> dict:
    """``--set key=value`` pairs, values parsed as YAML scalars (``0.2``, ``true``, ``A``)."""
    import yaml

    out = {}
    for item in pairs or []:
        key, sep, value = item.partition("=")
        if not sep or not key:
            raise PluginError(f"--set {item!r}: expected KEY=VALUE, e.g. --set alpha_MI=0.2")
        out[key.strip()] = yaml.safe_load(value)
    return out


def console():
    """The rich console: the terminal's width, or 160 columns when output goes to a file or pipe."""
    from rich.console import Console

    console = Console()
    return console if console.is_terminal else Console(width=160)


def int_arg(lo: int, hi: int):
    """An argparse type: a whole number in ``lo..hi``."""

    def parse(text: str) -> int:
        import re

        if not re.fullmatch(r"[+-]?[0-9]{1,20}", text):
            raise argparse.ArgumentTypeError(f"expected a whole number, got {text[:40]!r}")
        v = int(text)
        if not lo <= v <= hi:
            raise argparse.ArgumentTypeError(f"expected a whole number in {lo}..{hi}, got {v}")
        return v

    return parse


def float_arg(lo: float, hi: float, low_open: bool = False):
    """An argparse type: a finite number in ``lo..hi`` (above ``lo`` with ``low_open``)."""

    def parse(text: str) -> float:
        try:
            v = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected a number, got {text[:40]!r}") from None
        if not (lo < v <= hi if low_open else lo <= v <= hi):  # also refuses NaN
            raise argparse.ArgumentTypeError(
                f"expected a number {'>' if low_open else '>='} {lo:g} and <= {hi:g}, got {text[:40]}"
            )
        return v

    return parse


def write_json(path, data) -> None:
    """Write ``data`` as JSON to ``path`` (a table command's ``--json``), atomically, and say so."""
    import json

    from ..files import atomic_write

    atomic_write(path, json.dumps(data, indent=2, default=str))
    print(f"wrote {path}")


def json_arg(parser) -> None:
    """Add ``--json FILE`` to a command that prints a table: the same rows, as JSON."""
    parser.add_argument("--json", metavar="FILE", type=out_path(".json"), help="also write the table as JSON")


def out_path(*suffixes: str, folder: bool = False):
    """An argparse type: a path to write (a file with one of ``suffixes``, or a folder), checked now."""

    def parse(text: str) -> str:
        if not text:
            raise argparse.ArgumentTypeError("expected a path")
        if suffixes and Path(text).suffix.lower() not in suffixes:
            raise argparse.ArgumentTypeError(f"{text[:80]}: expected a file name ending {' or '.join(suffixes)}")
        try:
            check_output(text, folder=folder)
        except LocatedError as exc:
            raise argparse.ArgumentTypeError(str(exc)) from None
        return text

    return parse


SEED = int_arg(0, 2**32 - 1)


IMAGE = (".png", ".svg", ".pdf", ".jpg")


def parallel_args(parser, what: str) -> None:
    """``--workers``, ``--scheduler`` and ``--resume`` for a command that runs many ``what`` at once
    (:mod:`sparta_bt.run.pool`)."""
    parser.add_argument(
        "--workers",
        type=int_arg(1, 1024),
        default=None,
        help=f"{what} at once, each in its own process (default: the cores)",
    )
    parser.add_argument(
        "--scheduler", metavar="ADDRESS", help=f"run the {what} on this Dask scheduler (tcp://HOST:PORT)"
    )
    parser.add_argument("--resume", action="store_true", help=f"skip the {what} --json FILE already has")


def group(sub, name: str, help: str):
    """A command whose subcommands are required (``sparta-bt demos info``, ``sparta-bt tree show``...)."""
    group = sub.add_parser(name, help=help).add_subparsers(dest=f"{name}_command", metavar="SUBCOMMAND")
    group.required = True
    return group


def bridge_port(text: str) -> int:
    """``--port``: the first of the bridge's three ports."""
    import re

    from ..bridge.protocol import check_port

    if not re.fullmatch(r"[0-9]{1,5}", text):
        raise argparse.ArgumentTypeError(f"expected a port number (digits), got {text[:40]!r}")
    try:
        return check_port(int(text))
    except ValueError as exc:
        raise argparse.ArgumentTypeError(str(exc).removeprefix("port: ")) from None


def add_camera_options(parser) -> None:
    """``--azimuth``, ``--elevation``, ``--distance`` (the task's framing when left out) and ``--no-labels``."""
    parser.add_argument(
        "--azimuth",
        type=float_arg(-360.0, 360.0),
        metavar="DEG",
        help="camera direction about the scene (default: from the robot's front left)",
    )
    parser.add_argument(
        "--elevation", type=float_arg(-89.0, 89.0), metavar="DEG", help="camera height angle (default 28)"
    )
    parser.add_argument(
        "--distance",
        type=float_arg(0.2, 50.0),
        metavar="M",
        help="camera distance (default: what fits the table and robot)",
    )
    parser.add_argument("--no-labels", action="store_true", help="draw no object names")
