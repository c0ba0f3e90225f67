"""Shared test helpers: where ../shared is (tests that need it skip cleanly without it)."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from sparta_bt.testing import SHARED, boxed_scenes

ROOT = Path(__file__).resolve().parents[1]
BOXED = SHARED / "data" / "boxed"
__all__ = ["ROOT", "SHARED", "BOXED", "boxed_scenes", "requires_boxed"]

requires_boxed = pytest.mark.skipif(not boxed_scenes(), reason=f"BoxED scenes not found under {BOXED}")


def pytest_addoption(parser):
    parser.addoption("--fuzz-n", type=int, default=0, help="inputs per fuzz test (default: the CI size)")


def pytest_configure(config):
    if config.getoption("--fuzz-n"):
        os.environ["SPARTA_BT_FUZZ_N"] = str(config.getoption("--fuzz-n"))


def pytest_terminal_summary(terminalreporter):
    import sys

    fuzz = sys.modules.get("test_fuzz")
    if fuzz is None or not fuzz.TALLY:
        return
    kinds = sorted({k for k, _ in fuzz.TALLY})
    total = sum(fuzz.TALLY.values())
    for k in kinds:
        terminalreporter.write_line(
            f"fuzz: {k}: {fuzz.TALLY[k, 'ok'] + fuzz.TALLY[k, 'refused']} inputs, "
            f"{fuzz.TALLY[k, 'ok']} accepted, {fuzz.TALLY[k, 'refused']} refused in one line"
        )
    terminalreporter.write_line(
        f"fuzz: {total} inputs in all; every one accepted or refused in one located line "
        "(a traceback or a hang fails its test)"
    )
