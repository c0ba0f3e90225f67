"""Plugin discovery through entry points (groups ``sparta_bt.learners``, ``sparta_bt.features``).

A plugin is any installed distribution that declares an entry point in one of these groups;
sparta-bt ships its own plugins the same way, so nothing here knows their names.
"""

from __future__ import annotations

from importlib.metadata import EntryPoint, entry_points

from .files import LocatedError


class PluginError(LocatedError):
    """A plugin that is not installed or does not load, or a hyperparameter it does not have."""

    def __init__(self, reason: str):
        super().__init__(None, None, reason)


def available(group: str) -> dict[str, EntryPoint]:
    """Entry points of ``group`` by name (not yet loaded)."""
    return {ep.name: ep for ep in entry_points(group=group)}


def load(group: str, name: str):
    """The object an entry point names; a :class:`PluginError` names the installed ones otherwise."""
    eps = available(group)
    if name not in eps:
        known = ", ".join(sorted(eps)) or "none"
        raise PluginError(f"no plugin {name!r} in group {group} (installed: {known})")
    try:
        return eps[name].load()
    except Exception as exc:  # a broken plugin must not take the CLI down with a traceback
        raise PluginError(f"plugin {name!r} of group {group} failed to load: {exc}") from exc
