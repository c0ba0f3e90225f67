"""Waiting on ZeroMQ sockets to the microsecond, without spinning.

``zmq.Poller.poll`` takes whole milliseconds, so a loop that must act at a sub-millisecond
instant either oversleeps or spins through its last millisecond; at 1 kHz it spins all the
time. A spinning loop takes a whole core from ZeroMQ's own I/O threads (one per context,
each side's), which is where a round trip's tail came from on a two-core machine.
:func:`readable` waits in ``select`` on the sockets' notification descriptors instead
(``zmq.FD``, microsecond timeouts) and asks each socket's ``zmq.EVENTS`` whether a message is
really there: the descriptor only says that the socket's state may have changed, so it is
always checked before blocking.
"""

from __future__ import annotations

import select
import time

import zmq


def readable(sockets, timeout: float) -> list:
    """The ``sockets`` with a message waiting, as soon as one has one or after ``timeout`` seconds (then empty)."""
    end = time.monotonic() + max(0.0, timeout)
    fds = [s.getsockopt(zmq.FD) for s in sockets]
    while True:
        ready = [s for s in sockets if s.getsockopt(zmq.EVENTS) & zmq.POLLIN]
        left = end - time.monotonic()
        if ready or left <= 0:
            return ready
        select.select(fds, [], [], left)
