"""The process's memory policy (sparta_bt.memory): freed arrays are reused, not faulted in again."""

import platform
import subprocess
import sys
import textwrap

import pytest

pytestmark = pytest.mark.skipif(
    not sys.platform.startswith("linux") or platform.libc_ver()[0] != "glibc", reason="a glibc policy"
)

WORK = textwrap.dedent(
    """
    import resource, sys
    import numpy as np

    def faults():
        return resource.getrusage(resource.RUSAGE_SELF).ru_minflt

    def work():  # arrays of 8-25 MB, made and dropped as the learner makes them
        for mb in [12, 20, 8, 25, 16]:
            x = np.ones((mb << 20) // 8)
            y = x * 2
            del x, y

    {setup}
    work()
    before = faults()
    work()
    work()
    print(faults() - before)
    """
)


def _faults(setup: str) -> int:
    code = WORK.format(setup=setup)
    env = {"PATH": "/usr/bin:/bin"}  # no GLIBC_TUNABLES or MALLOC_* from the caller
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, check=True)
    return int(out.stdout.split()[-1])


def test_the_command_keeps_freed_memory_for_the_next_arrays():
    cli = "from sparta_bt.cli import main\ntry:\n    main(['--version'])\nexcept SystemExit:\n    pass"
    assert _faults("pass") > 1000  # glibc's own policy: the blocks go back to the system and fault in again
    assert _faults(cli) < 50


def test_the_policy_stands_aside_for_the_users_own_malloc_settings(monkeypatch):
    from sparta_bt.memory import keep_freed_memory

    monkeypatch.setenv("GLIBC_TUNABLES", "glibc.malloc.trim_threshold=0")
    assert keep_freed_memory() is False
    monkeypatch.delenv("GLIBC_TUNABLES")
    monkeypatch.setenv("MALLOC_TRIM_THRESHOLD_", "0")
    assert keep_freed_memory() is False
