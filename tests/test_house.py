"""The house rules a reader relies on: no module reaches into another's private names, and data flows one way."""

from __future__ import annotations

import ast
import importlib.util
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SOURCES = sorted([*(ROOT / "sparta_bt").rglob("*.py"), *(ROOT / "plugins").rglob("*.py")])


def _private(name: str) -> bool:
    return name.startswith("_") and not (name.startswith("__") and name.endswith("__"))


def _module_name(path: Path) -> str:
    rel = path.relative_to(ROOT / "plugins" if "plugins" in path.parts else ROOT).with_suffix("")
    parts = list(rel.parts)
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _absolute(module: str, level: int, here: str, is_package: bool) -> str:
    if level == 0:
        return module
    base = here.split(".")
    base = base if is_package else base[:-1]
    base = base[: len(base) - (level - 1)]
    return ".".join([*base, module] if module else base)


def _is_module(name: str) -> bool:
    try:
        return importlib.util.find_spec(name) is not None
    except (ImportError, ValueError):
        return False


def private_uses(path: Path) -> list[str]:
    """``file:line: name`` for every private name of another module that ``path`` imports or reads."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    here, is_package = _module_name(path), path.name == "__init__.py"
    modules: dict[str, str] = {}  # local name -> the module it is bound to
    found = []
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom):
            source = _absolute(node.module or "", node.level, here, is_package)
            for alias in node.names:
                if _private(alias.name) and source != here:
                    found.append(f"{path.relative_to(ROOT)}:{node.lineno}: {source}.{alias.name}")
                elif _is_module(f"{source}.{alias.name}"):
                    modules[alias.asname or alias.name] = f"{source}.{alias.name}"
        elif isinstance(node, ast.Import):
            for alias in node.names:
                modules[alias.asname or alias.name.split(".")[0]] = alias.name
    for node in ast.walk(tree):
        if isinstance(node, ast.Attribute) and _private(node.attr) and isinstance(node.value, ast.Name):
            target = modules.get(node.value.id)
            if target is not None and target != here:
                found.append(f"{path.relative_to(ROOT)}:{node.lineno}: {target}.{node.attr}")
    return found


def test_no_module_imports_another_modules_private_names():
    found = [use for p in SOURCES for use in private_uses(p)]
    assert not found, "private names used across modules:\n" + "\n".join(found)


def test_the_checker_sees_a_private_import(tmp_path):
    probe = ROOT / "sparta_bt" / "_house_probe.py"
    probe.write_text("from .tree import xml\nfrom .files import _repr\nx = xml._parse\n")
    try:
        assert [u.split(": ")[1] for u in private_uses(probe)] == ["sparta_bt.files._repr", "sparta_bt.tree.xml._parse"]
    finally:
        probe.unlink()


LAYERS = {  # a package may import only packages of its own layer or below (data flows one way)
    "files": 0,
    "geometry": 0,
    "registry": 1,
    "events": 1,
    "demo": 1,
    "features": 1,
    "metrics": 1,
    "skeleton": 2,
    "learn": 3,
    "task": 4,
    "predicates": 3,
    "robot": 2,
    "control": 3,
    "backend": 2,
    "tree": 4,
    "sim": 4,
    "bridge": 5,
    "run": 6,
}


def test_imports_flow_one_way():
    """demonstrations -> learner -> skeleton -> tree -> skills -> QP -> backend: nothing imports a layer above it."""
    bad = []
    for p in SOURCES:
        if "plugins" in p.parts:
            continue
        here = _module_name(p).split(".")
        if len(here) < 2 or here[1] not in LAYERS:
            continue
        tree = ast.parse(p.read_text(encoding="utf-8"))
        for node in ast.walk(tree):
            if isinstance(node, ast.ImportFrom):
                target = _absolute(node.module or "", node.level, ".".join(here), p.name == "__init__.py").split(".")
                names = [target[1]] if len(target) > 1 else [a.name for a in node.names]
                for name in names:
                    if target[0] == "sparta_bt" and name in LAYERS and LAYERS[name] > LAYERS[here[1]]:
                        bad.append(f"{p.relative_to(ROOT)}:{node.lineno}: {here[1]} imports {name}")
    assert not bad, "\n".join(bad)
