"""The part of BehaviorTree.CPP's scripting language that ``Script`` and ``ScriptCondition`` run.

Statements are separated by ``;``; each is an assignment ``name := expr`` (or ``name = expr``)
or an expression; the value of the last is the result. Expressions: numbers, ``'text'``,
``true``/``false``, blackboard entries by name (the entries a port reads as ``{name}``), ``+ -
* /``, comparisons ``== != < <= > >=``, ``&& || !`` and parentheses. Nothing else is
evaluated (no calls, no attribute access), so a tree file cannot run code.
"""

from __future__ import annotations

import ast
import operator
import re

import py_trees


class ScriptError(ValueError):
    """Code outside the subset, or a name with no value on the blackboard."""


_TOKEN = re.compile(
    r"\s*(?:(\d+\.\d*|\.\d+|\d+)|('[^']*')|([A-Za-z_][A-Za-z0-9_]*)|(:=|==|!=|<=|>=|&&|\|\||[-+*/<>()!=]))"
)
MAX_TEXT = 100_000  # characters a script's text may grow to (a repeated text)
_BIN = {ast.Add: operator.add, ast.Sub: operator.sub, ast.Mult: operator.mul, ast.Div: operator.truediv}
_CMP = {
    ast.Eq: operator.eq,
    ast.NotEq: operator.ne,
    ast.Lt: operator.lt,
    ast.LtE: operator.le,
    ast.Gt: operator.gt,
    ast.GtE: operator.ge,
}


def _python(expr: str) -> str:
    """The expression in Python's syntax (tokens checked)."""
    out, pos = [], 0
    expr = expr.strip()
    while pos < len(expr):
        m = _TOKEN.match(expr, pos)
        if not m or m.end() == pos:
            raise ScriptError(f"unexpected {expr[pos : pos + 20]!r}")
        number, text, name, op = m.groups()
        pos = m.end()
        if number:
            out.append(number)
        elif text:
            out.append(repr(text[1:-1]))
        elif name:
            out.append({"true": "True", "false": "False"}.get(name, name))
        else:
            out.append({"&&": " and ", "||": " or ", "!": " not ", ":=": "=", "=": "="}.get(op, op))
    return " ".join(out)


def _value(node: ast.AST, read):
    if isinstance(node, ast.Constant) and isinstance(node.value, (int, float, str, bool)):
        return node.value
    if isinstance(node, ast.Name):
        return read(node.id)
    if isinstance(node, ast.UnaryOp) and isinstance(node.op, (ast.Not, ast.USub, ast.UAdd)):
        v = _value(node.operand, read)
        try:
            return (not v) if isinstance(node.op, ast.Not) else (-v if isinstance(node.op, ast.USub) else +v)
        except TypeError as exc:
            raise ScriptError(str(exc)) from None
    if isinstance(node, ast.BinOp) and type(node.op) in _BIN:
        a, b = _value(node.left, read), _value(node.right, read)
        if isinstance(node.op, ast.Mult) and any(isinstance(v, str) for v in (a, b)):
            n = b if isinstance(a, str) else a
            if isinstance(n, int) and len(a if isinstance(a, str) else b) * max(n, 0) > MAX_TEXT:
                raise ScriptError(f"a text longer than {MAX_TEXT} characters")
        try:
            return _BIN[type(node.op)](a, b)
        except (TypeError, ZeroDivisionError, OverflowError, ValueError) as exc:
            raise ScriptError(str(exc)) from None
    if isinstance(node, ast.BoolOp):
        values = (_value(v, read) for v in node.values)
        return all(values) if isinstance(node.op, ast.And) else any(values)
    if isinstance(node, ast.Compare) and all(type(o) in _CMP for o in node.ops):
        left = _value(node.left, read)
        for op, right_node in zip(node.ops, node.comparators):
            right = _value(right_node, read)
            try:
                if not _CMP[type(op)](left, right):
                    return False
            except TypeError as exc:
                raise ScriptError(str(exc)) from None
            left = right
        return True
    raise ScriptError(f"not in the script subset: {ast.dump(node)[:60]}")


def run(code: str, blackboard=None):
    """Run ``code`` against the blackboard (py_trees' by default); returns the last statement's value."""
    storage = blackboard if blackboard is not None else _PyTreesBlackboard()
    result = None
    for statement in (s for s in code.split(";") if s.strip()):
        text = _python(statement)
        try:
            tree = ast.parse(text, mode="exec")
        except SyntaxError:
            raise ScriptError(f"cannot read {statement.strip()[:60]!r}") from None
        except (RecursionError, MemoryError):  # nested thousands deep
            raise ScriptError(f"nested too deeply to read: {statement.strip()[:60]!r}") from None
        if len(tree.body) != 1:
            raise ScriptError(f"one statement at a time: {statement.strip()[:60]!r}")
        node = tree.body[0]
        try:
            result = _statement(node, storage, statement)
        except RecursionError:
            raise ScriptError(f"nested too deeply to run: {statement.strip()[:60]!r}") from None
    return result


def _statement(node: ast.AST, storage, statement: str):
    """Run one parsed statement; its value."""
    if isinstance(node, ast.Assign) and len(node.targets) == 1 and isinstance(node.targets[0], ast.Name):
        result = _value(node.value, storage.get)
        storage.set(node.targets[0].id, result)
        return result
    if isinstance(node, ast.Expr):
        return _value(node.value, storage.get)
    raise ScriptError(f"not an assignment or an expression: {statement.strip()[:60]!r}")


class _PyTreesBlackboard:
    """Entries at the blackboard's root, where a port's ``{name}`` points."""

    def get(self, name: str):
        try:
            return py_trees.blackboard.Blackboard.get(f"/{name}")
        except KeyError:
            raise ScriptError(f"no blackboard entry {name!r}") from None

    def set(self, name: str, value) -> None:
        py_trees.blackboard.Blackboard.set(f"/{name}", value)
