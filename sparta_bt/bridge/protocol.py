"""The bridge protocol: versioned msgpack messages between the executive and the robot side.

Every message is a msgpack map ``{"v": VERSION, "type": T, "seq": n, "t": seconds, ...}``.

| channel | pattern | types |
|---|---|---|
| state (robot -> executive) | PUB / SUB, latest wins | ``state``: ``q``, ``qd`` (joint name -> value), ``held`` (arm -> object or None), ``objects`` (name -> ``{pose: 16 floats row-major, stamp, valid}``), ``last_cmd`` (the last applied command's seq), ``stopped``, ``estop`` |
| commands (executive -> robot) | PUSH / PULL, latest wins by seq | ``command`` (``mode``: position or velocity, ``names``, ``values``), ``gripper`` (``side``, ``action``: open or close, ``effort``), ``stop``, ``estop``, ``heartbeat`` |
| requests | REQ / REP | ``hello`` -> ``reply`` with ``version``; ``describe`` -> ``reply`` with ``joints`` (names, lower, upper, velocity) and ``base`` (16 floats); ``mode`` (``mode``: run, idle, resume) -> ``reply``; anything invalid -> ``error`` with ``reason`` |

:func:`decode` checks everything and raises :class:`ProtocolError` (never another exception)
for bytes that are not msgpack, a wrong version, an unknown type or a field of the wrong
shape.
"""
from __future__ import annotations

import math
import time

import msgpack

VERSION = 1
MAX_BYTES = 1 << 20
TYPES = ("state", "command", "gripper", "stop", "estop", "heartbeat", "hello", "describe", "mode", "reply", "error")


class ProtocolError(ValueError):
    pass


def encode(kind: str, seq: int, **fields) -> bytes:
    if kind not in TYPES:
        raise ValueError(f"unknown message type {kind!r}")
    return msgpack.packb({"v": VERSION, "type": kind, "seq": int(seq), "t": time.time(), **fields}, use_bin_type=True)


def _num(x) -> bool:
    return isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x)


def _need(cond, what):
    if not cond:
        raise ProtocolError(what)


def _check_state(m):
    for k in ("q", "qd"):
        _need(isinstance(m.get(k), dict) and all(isinstance(a, str) and _num(b) for a, b in m[k].items()),
              f"state.{k}: expected a map of joint names to numbers")
    _need(isinstance(m.get("held"), dict) and all(isinstance(a, str) and (b is None or isinstance(b, str))
                                                  for a, b in m["held"].items()), "state.held: expected arm -> object or nil")
    objs = m.get("objects")
    _need(isinstance(objs, dict), "state.objects: expected a map")
    for name, o in objs.items():
        _need(isinstance(name, str) and isinstance(o, dict), "state.objects: expected name -> {pose, stamp, valid}")
        _need(isinstance(o.get("pose"), list) and len(o["pose"]) == 16 and all(_num(x) for x in o["pose"]),
              f"state.objects.{name}.pose: expected 16 numbers")
        _need(_num(o.get("stamp")) and isinstance(o.get("valid"), bool), f"state.objects.{name}: stamp and valid")
    _need(isinstance(m.get("last_cmd"), int), "state.last_cmd: expected an integer")


def _check_command(m):
    _need(m.get("mode") in ("position", "velocity"), "command.mode: expected position or velocity")
    names, values = m.get("names"), m.get("values")
    _need(isinstance(names, list) and all(isinstance(n, str) for n in names), "command.names: expected strings")
    _need(isinstance(values, list) and len(values) == len(names) and all(_num(v) for v in values),
          "command.values: expected one finite number per name")


def _check_gripper(m):
    _need(m.get("side") in ("right", "left"), "gripper.side: expected right or left")
    _need(m.get("action") in ("open", "close"), "gripper.action: expected open or close")
    _need(m.get("effort") is None or (_num(m["effort"]) and m["effort"] >= 0), "gripper.effort: expected >= 0")


CHECKS = {"state": _check_state, "command": _check_command, "gripper": _check_gripper,
          "mode": lambda m: _need(m.get("mode") in ("run", "idle", "resume"), "mode.mode: expected run, idle or resume")}


def decode(data: bytes, expect=None) -> dict:
    """A validated message, or :class:`ProtocolError` saying what is wrong with it."""
    if not isinstance(data, (bytes, bytearray, memoryview)) or len(data) > MAX_BYTES:
        raise ProtocolError("expected at most 1 MiB of msgpack")
    try:
        m = msgpack.unpackb(bytes(data), raw=False, strict_map_key=False)
    except Exception as exc:
        raise ProtocolError(f"not a msgpack message ({type(exc).__name__})") from None
    _need(isinstance(m, dict), "expected a map")
    _need(m.get("v") == VERSION, f"protocol version {m.get('v')!r}: this side speaks {VERSION}")
    kind = m.get("type")
    _need(kind in TYPES, f"unknown message type {kind!r}")
    _need(expect is None or kind in expect, f"unexpected message type {kind!r} here")
    _need(isinstance(m.get("seq"), int) and not isinstance(m.get("seq"), bool) and m["seq"] >= 0, "seq: expected an integer >= 0")
    _need(_num(m.get("t")), "t: expected a time in seconds")
    check = CHECKS.get(kind)
    if check:
        check(m)
    return m
