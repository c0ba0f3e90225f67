"""Shared test helpers: where ../shared is (tests that need it skip cleanly without it)."""
from __future__ import annotations

import os
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
SHARED = Path(os.environ.get("SPARTA_BT_SHARED", ROOT.parent / "shared"))
BOXED = SHARED / "data" / "boxed"


def boxed_scenes() -> list[Path]:
    if not BOXED.is_dir():
        return []
    return sorted(p for p in BOXED.iterdir() if p.is_dir())


requires_boxed = pytest.mark.skipif(not boxed_scenes(), reason=f"BoxED scenes not found under {BOXED}")
