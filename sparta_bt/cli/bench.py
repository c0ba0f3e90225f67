"""``sparta-bt bench``: benchmarks that print their figures, targets and references."""

from __future__ import annotations

from .args import out_path


def cmd_bench(args) -> int:
    """Run one benchmark and print its figures."""
    from .. import bench

    return bench.main(args)


def add_commands(sub) -> None:
    """Add this module's commands to the ``sparta-bt`` subparsers ``sub``."""
    bench = sub.add_parser("bench", help="benchmarks that print their figures")
    bench.add_argument(
        "name",
        nargs="?",
        choices=["demo-io", "learn", "robot", "control", "bridge", "sim"],
        help="what to measure (all if none)",
    )
    bench.add_argument("--small", action="store_true", help="a small size (as CI runs it)")
    bench.add_argument("--json", metavar="FILE", type=out_path(".json"), help="also write the figures as JSON")
    bench.set_defaults(func=cmd_bench)
