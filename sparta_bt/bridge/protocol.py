"""The bridge protocol: versioned msgpack messages between the executive and the robot side.

Every message is a msgpack map ``{"v": VERSION, "type": T, "seq": n, "t": seconds, ...}``
with ``0 <= seq < 2**53``. A client that holds the robot puts its session token in
``session``; the robot side refuses commands, heartbeats and ``mode`` requests without the
owner's token, except ``stop`` and ``estop``, which it obeys from anyone.

| channel | pattern | types |
|---|---|---|
| state (robot -> executive) | PUB / SUB, latest wins | ``state``: ``q``, ``qd`` (joint name -> value; a joint not measured now is absent), ``held`` (arm -> object or None), ``objects`` (name -> ``{pose: 16 floats row-major, stamp, valid}``; an object without a finite pose is absent), ``last_cmd`` (the owner's last accepted seq; -1 without an owner), ``owner`` (the public id of the session that holds the robot, or None), ``stopped`` (the arms are held still), ``estop`` (an e-stop is latched), ``stop_latched`` (a stop is latched), ``tick`` (the robot periods stepped: a state published when a command is applied between two periods has the period's) |
| commands (executive -> robot) | PUSH / PULL | ``command`` (``mode``: position or velocity, ``names``, ``values``), ``gripper`` (``side``, ``action``: open or close, ``effort``), ``heartbeat``: each with the owner's ``session`` and a ``seq`` above the session's last accepted one by at most 2**16 (``MAX_JUMP``); ``stop``, ``estop``: from anyone, ``session`` and ``seq`` not checked |
| requests | REQ (or DEALER) / ROUTER, one frame each way | ``hello`` (``takeover``: bool, optional; ``session``: the one this client holds, to keep it) -> ``reply`` with ``version``, ``server``, ``session`` (the secret token), ``owner`` (its public id), ``last_seq`` (the session's last accepted seq: its commands go on above it), ``watchdog`` and ``lease`` (seconds); ``describe`` -> ``reply`` with ``joints`` (names, lower, upper, velocity), ``base`` (16 floats) and ``dt``; ``mode`` (``mode``: run clears a stop, idle latches one, resume clears a stop and an e-stop; the owner's ``session``) -> ``reply`` with ``mode``, ``estop``, ``stop_latched``; a reply's ``seq`` is its request's; anything malformed or refused -> ``error`` (``seq`` 0) with ``reason`` |

:func:`decode` checks everything and raises :class:`ProtocolError` (never another exception)
for bytes that are not msgpack, a wrong version, an unknown type or a field of the wrong
shape.
"""

from __future__ import annotations

import math
import time

import msgpack

VERSION = 3
MAX_BYTES = 1 << 20
MAX_SEQ = 1 << 53  # sequence numbers stay exact as doubles on every side
MAX_JUMP = 1 << 16  # how far past the last accepted seq a command may jump
MAX_PORT = 65533  # the bridge uses a port and the next two
TYPES = ("state", "command", "gripper", "stop", "estop", "heartbeat", "hello", "describe", "mode", "reply", "error")
COMMANDS = ("command", "gripper", "stop", "estop", "heartbeat")
REQUESTS = ("hello", "describe", "mode")


class ProtocolError(ValueError):
    """Bytes that are not a valid message of this protocol version; the message says what is wrong."""

    pass


def check_port(port, field: str = "port") -> int:
    """``port`` (an int or its digits) as the first of the bridge's three ports, or ValueError naming ``field``."""
    if isinstance(port, str) and port.isascii() and port.isdigit() and len(port) <= 5:
        port = int(port)
    if not isinstance(port, int) or isinstance(port, bool) or not 1 <= port <= MAX_PORT:
        raise ValueError(
            f"{field}: expected a port number from 1 to {MAX_PORT} (the bridge uses it and the next two), got {port!r}"
        )
    return port


def encode(kind: str, seq: int, **fields) -> bytes:
    """The msgpack bytes of a ``kind`` message with sequence number ``seq``, stamped with this side's wall-clock time.

    Only the type is checked (ValueError for an unknown one), not the fields.
    """
    if kind not in TYPES:
        raise ValueError(f"unknown message type {kind!r}")
    return msgpack.packb({"v": VERSION, "type": kind, "seq": int(seq), "t": time.time(), **fields}, use_bin_type=True)


def _num(x) -> bool:
    return isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x)


_NUMBERS = {int, float}


def _nums(xs) -> bool:
    """Whether every item of the decoded list or map view ``xs`` is a finite integer or float (not a bool).

    msgpack decodes to exact ``int`` and ``float``, so the types are compared exactly; all of it at C speed, since a
    state's joints and poses are most of what a client decodes every period.
    """
    return set(map(type, xs)) <= _NUMBERS and all(map(math.isfinite, xs))


def _names(xs) -> bool:
    """Whether every item of ``xs`` is a string."""
    return set(map(type, xs)) <= {str}


def _short(x) -> str:
    """``repr(x)``, cut so that an error reply never echoes a large field back."""
    r = repr(x)
    return r if len(r) <= 40 else r[:37] + "..."


def _need(cond, what):
    if not cond:
        raise ProtocolError(what)


def _check_state(m):
    for k in ("q", "qd"):
        v = m.get(k)
        if not (isinstance(v, dict) and _names(v.keys()) and _nums(v.values())):
            raise ProtocolError(f"state.{k}: expected a map of joint names to numbers")
    _need(
        isinstance(m.get("held"), dict)
        and all(isinstance(a, str) and (b is None or isinstance(b, str)) for a, b in m["held"].items()),
        "state.held: expected arm -> object or nil",
    )
    objs = m.get("objects")
    _need(isinstance(objs, dict), "state.objects: expected a map")
    for name, o in objs.items():
        _need(isinstance(name, str) and isinstance(o, dict), "state.objects: expected name -> {pose, stamp, valid}")
        pose = o.get("pose")
        if not (isinstance(pose, list) and len(pose) == 16 and _nums(pose)):
            raise ProtocolError(f"state.objects.{name}.pose: expected 16 numbers")
        if not (_num(o.get("stamp")) and isinstance(o.get("valid"), bool)):
            raise ProtocolError(f"state.objects.{name}: stamp and valid")
    _need(
        isinstance(m.get("last_cmd"), int) and not isinstance(m["last_cmd"], bool),
        "state.last_cmd: expected an integer",
    )
    _need(m.get("owner") is None or isinstance(m["owner"], str), "state.owner: expected a session id or nil")
    for k in ("stopped", "estop", "stop_latched"):
        if not isinstance(m.get(k), bool):
            raise ProtocolError(f"state.{k}: expected true or false")
    _need(
        isinstance(m.get("tick"), int) and not isinstance(m["tick"], bool) and m["tick"] >= 0,
        "state.tick: expected a count of periods",
    )


def _check_command(m):
    _need(m.get("mode") in ("position", "velocity"), "command.mode: expected position or velocity")
    names, values = m.get("names"), m.get("values")
    _need(isinstance(names, list) and _names(names), "command.names: expected strings")
    _need(
        isinstance(values, list) and len(values) == len(names) and _nums(values),
        "command.values: expected one finite number per name",
    )


def _check_gripper(m):
    _need(m.get("side") in ("right", "left"), "gripper.side: expected right or left")
    _need(m.get("action") in ("open", "close"), "gripper.action: expected open or close")
    _need(m.get("effort") is None or (_num(m["effort"]) and m["effort"] >= 0), "gripper.effort: expected >= 0")


CHECKS = {
    "state": _check_state,
    "command": _check_command,
    "gripper": _check_gripper,
    "hello": lambda m: _need(
        m.get("takeover") is None or isinstance(m["takeover"], bool), "hello.takeover: expected true or false"
    ),
    "mode": lambda m: _need(m.get("mode") in ("run", "idle", "resume"), "mode.mode: expected run, idle or resume"),
}


def decode(data: bytes, expect=None, body: bool = True) -> dict:
    """A validated message, or :class:`ProtocolError` saying what is wrong with it; with ``body=False`` only its
    envelope (version, type, seq, time, session), the rest left to :func:`check_body` (a server checks who sent
    a command before it pays for reading thousands of values)."""
    if not isinstance(data, (bytes, bytearray, memoryview)) or len(data) > MAX_BYTES:
        raise ProtocolError("expected at most 1 MiB of msgpack")
    try:
        m = msgpack.unpackb(bytes(data), raw=False, strict_map_key=False)
    except Exception as exc:
        raise ProtocolError(f"not a msgpack message ({type(exc).__name__})") from None
    _need(isinstance(m, dict), "expected a map")
    if m.get("v") != VERSION:
        raise ProtocolError(f"protocol version {_short(m.get('v'))}: this side speaks {VERSION}")
    kind = m.get("type")
    if kind not in TYPES:
        raise ProtocolError(f"unknown message type {_short(kind)}")
    if not (expect is None or kind in expect):
        raise ProtocolError(f"unexpected message type {kind!r} here")
    seq = m.get("seq")
    _need(
        isinstance(seq, int) and not isinstance(seq, bool) and 0 <= seq < MAX_SEQ,
        "seq: expected an integer in [0, 2**53)",
    )
    _need(_num(m.get("t")), "t: expected a time in seconds")
    _need(
        m.get("session") is None or (isinstance(m["session"], str) and len(m["session"]) <= 64),
        "session: expected a session token",
    )
    return check_body(m) if body else m


def check_body(m: dict) -> dict:
    """``m`` (a :func:`decode` of its envelope) with its type's own fields validated, or :class:`ProtocolError`."""
    check = CHECKS.get(m["type"])
    if check:
        check(m)
    return m
