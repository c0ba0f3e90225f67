"""The ``sparta-bt`` command: one module per command group, each thin (parse, call the library, print).

Errors a user can act on (a bad file, an unknown plugin, a bridge that refuses: every
:class:`~sparta_bt.files.LocatedError`) are printed as one ``error:`` line with the location
and exit with status 2; an interrupted command (Ctrl-C, SIGTERM) exits with 130.
"""

from __future__ import annotations

import argparse
import signal
import sys

from .. import __version__
from ..files import LocatedError
from . import bench, bridge, check, demos, learn, run, sim, tree
from .args import set_verbosity

GROUPS = (demos, learn, sim, run, bridge, tree, check, bench)


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of every ``sparta-bt`` command."""
    p = argparse.ArgumentParser(
        prog="sparta-bt",
        description=("Learn what a demonstrated manipulation task achieves and run it as a behaviour tree."),
    )
    p.add_argument("--version", action="version", version=f"sparta-bt {__version__}")
    _verbosity_args(p, None)
    sub = p.add_subparsers(dest="command", metavar="COMMAND")
    sub.required = True
    for module in GROUPS:
        module.add_commands(sub)
    for command in _subparsers(p):  # also after the command: sparta-bt eval ... -q
        _verbosity_args(command, argparse.SUPPRESS)
    return p


def _verbosity_args(parser, default) -> None:
    """``-v/--verbose`` and ``-q/--quiet`` (the top level's defaults; a command's leave the top level's be)."""
    g = parser.add_mutually_exclusive_group()
    kw = {} if default is None else {"default": default}
    g.add_argument("-v", "--verbose", action="store_true", help="also print progress details and debug lines", **kw)
    g.add_argument("-q", "--quiet", action="store_true", help="print only results and errors", **kw)


def _subparsers(parser):
    """Every command and command group below ``parser``."""
    for action in parser._actions:
        choices = action.choices if isinstance(action.choices, dict) else {}
        for sp in choices.values():  # a subparsers action: its choices are the commands' parsers
            if isinstance(sp, argparse.ArgumentParser):
                yield sp
                yield from _subparsers(sp)


def _interrupt(signum, frame):
    raise KeyboardInterrupt


def main(argv=None) -> int:
    """Run ``sparta-bt`` with ``argv`` (default: the process's arguments); the exit status."""
    import threading

    from ..memory import keep_freed_memory

    keep_freed_memory()  # the learner's arrays reuse freed memory (sparta_bt.memory)
    if threading.current_thread() is threading.main_thread() and signal.getsignal(signal.SIGTERM) is signal.SIG_DFL:
        signal.signal(signal.SIGTERM, _interrupt)  # a terminated run still writes its report
    parser = build_parser()
    args = parser.parse_args(argv)
    if args.verbose and args.quiet:
        parser.error("-v/--verbose and -q/--quiet: give one")
    set_verbosity(1 if args.verbose else -1 if args.quiet else 0)
    try:
        return int(args.func(args) or 0)
    except LocatedError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    except OSError as exc:  # a path the user gave that cannot be read or written
        where = f"{exc.filename}: " if exc.filename else ""
        print(f"error: {where}{exc.strerror or exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return 130
