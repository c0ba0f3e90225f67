"""The process's memory policy: keep what the allocator frees, for the arrays that follow.

The learner works in whole-recording numpy arrays, megabytes each, made and dropped many
times per demonstration. glibc's malloc gives large freed blocks back to the system (each
block above its mmap threshold, and the top of the heap once more than its trim threshold
is free there), so the next array of that size is faulted in again a page at a time
(3,345 page faults in one benchmark demonstration's segmentation). On this project's 2-core
virtual machine that was about a tenth of a fit (``sparta-bt bench learn``:
``docs/performance.md``).

:func:`keep_freed_memory` raises both thresholds so that freed blocks stay in the process
for reuse. The ``sparta-bt`` command calls it at start; a program that fits in its own
process can call it too. Memory then stays at its peak until the process ends.
"""

from __future__ import annotations

import ctypes
import os
import sys

M_TRIM_THRESHOLD = -1  # glibc's mallopt parameters (malloc.h)
M_MMAP_THRESHOLD = -3
MMAP_THRESHOLD = 32 << 20  # bytes: glibc's largest (blocks above it are still mapped and given back)
TRIM_THRESHOLD = 1 << 30  # bytes of free memory at the heap's top before it is given back
USER_SETTINGS = ("MALLOC_MMAP_THRESHOLD_", "MALLOC_TRIM_THRESHOLD_", "MALLOC_TOP_PAD_", "MALLOC_MMAP_MAX_")


def keep_freed_memory() -> bool:
    """Have glibc's malloc keep freed blocks of up to 32 MB for reuse; whether it did.

    Nothing is changed (False) off Linux, with a C library that has no ``mallopt``, or
    where the user set malloc's own (``GLIBC_TUNABLES``, or ``MALLOC_TRIM_THRESHOLD_`` and the like).
    """
    if not sys.platform.startswith("linux"):
        return False
    if "glibc.malloc." in os.environ.get("GLIBC_TUNABLES", "") or any(k in os.environ for k in USER_SETTINGS):
        return False
    try:
        mallopt = ctypes.CDLL(None).mallopt  # the process's own C library
    except (OSError, AttributeError):
        return False
    mallopt.argtypes, mallopt.restype = [ctypes.c_int, ctypes.c_int], ctypes.c_int
    return bool(mallopt(M_MMAP_THRESHOLD, MMAP_THRESHOLD)) and bool(mallopt(M_TRIM_THRESHOLD, TRIM_THRESHOLD))
