"""User files: reading them safely, naming what is wrong, and writing them without loss.

Every file a user hands sparta-bt (a task, a skeleton, a tree, a demonstration and its
sidecars) is read through this module, and every file it writes is written through it:

- :class:`LocatedError` is the one shape of a user-facing error: ``file:line: reason``;
  the readers' own errors (``TaskError``, ``SkeletonFormatError``, ...) derive from it.
- :func:`read_text` decodes a file with the encoding it declares (a byte-order mark, or an
  XML declaration), UTF-8 otherwise, or refuses it in one line.
- :func:`load_yaml` reads YAML with the line of every mapping and list, refuses anchors and
  aliases (an alias "bomb" expands a few lines into gigabytes) and nesting deeper than
  :data:`MAX_DEPTH`.
- :func:`brief` writes a value into a message without ever writing much of it.
- :func:`check_output` says before any work starts whether a path can be written;
  :func:`atomic_write` replaces a file only when the new one is complete, and leaves no
  temporary file behind whatever happens.
"""

from __future__ import annotations

import codecs
import math
import os
import re
import reprlib
import stat
import tempfile
from pathlib import Path
from typing import Any, Callable

import yaml

MAX_DEPTH = 64  # nesting of YAML collections
MAX_BYTES = 256 << 20  # a text file larger than this is refused


class LocatedError(ValueError):
    """What a user gave that cannot be used, and where: ``file:line:column: reason``.

    Every error a user can act on derives from it (a bad file, an unknown plugin, a robot
    description that does not fit its URDF, a bridge address or a robot side that refuses),
    so the command line prints it as one line and exits with status 2. ``path`` is the file
    (or the address, or ``None`` when the reason says it all); ``line`` and ``column`` count
    from 1 (a table's column may be named instead) and are ``None`` when unknown.
    """

    def __init__(self, path, line: int | None, reason: str, column: int | str | None = None):
        self.path = None if path is None else str(path)
        self.line, self.column, self.reason = line, column, reason
        where = ":".join(str(x) for x in (path, line, column if line else None) if x is not None and x != "")
        super().__init__(f"{where}: {reason}" if where else reason)


# ---- values in messages ------------------------------------------------------------------

_repr = reprlib.Repr()
_repr.maxstring = _repr.maxother = 60
_repr.maxlist = _repr.maxdict = _repr.maxtuple = _repr.maxset = 6
_repr.maxlevel = 3


def brief(value) -> str:
    """A short, bounded repr of ``value`` for an error message (numpy scalars as plain numbers)."""
    if hasattr(value, "item") and getattr(value, "ndim", 1) == 0:
        value = value.item()
    return _repr.repr(value)


def finite(x) -> bool:
    """A real number (not a bool) that is neither NaN nor infinite."""
    return isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x)


# ---- reading text ------------------------------------------------------------------------

_BOMS = (
    (codecs.BOM_UTF32_LE, "utf-32"),
    (codecs.BOM_UTF32_BE, "utf-32"),
    (codecs.BOM_UTF8, "utf-8-sig"),
    (codecs.BOM_UTF16_LE, "utf-16"),
    (codecs.BOM_UTF16_BE, "utf-16"),
)
_XML_DECL = re.compile(rb"""^<\?xml[^>]*?encoding\s*=\s*["']([A-Za-z0-9._-]+)["']""")


def read_text(
    path, what: str = "file", error: Callable[[Any, int | None, str], Exception] = LocatedError, xml: bool = False
) -> str:
    """The text of ``path``: decoded by its byte-order mark, its XML declaration (``xml``) or as UTF-8.

    Anything else (a missing file, a folder, bytes that are not in the encoding) is one
    ``error`` naming the file, the line of the first bad byte and what was expected.
    """
    path = Path(path)
    try:
        if path.is_dir():
            raise error(path, None, f"is a folder; expected a {what}")
        if not stat.S_ISREG(path.stat().st_mode):  # a FIFO or a device would block or never end
            raise error(path, None, f"is not a regular file; expected a {what}")
        with open(path, "rb") as fh:
            data = fh.read(MAX_BYTES + 1)
        if len(data) > MAX_BYTES:
            raise error(path, None, f"larger than {MAX_BYTES >> 20} MiB; expected a {what}")
    except FileNotFoundError:
        raise error(path, None, f"no such {what}") from None
    except OSError as exc:
        raise error(path, None, f"cannot read this {what}: {exc.strerror}") from None
    encoding = next((enc for bom, enc in _BOMS if data.startswith(bom)), None)
    if encoding is None and xml:
        m = _XML_DECL.match(data)
        if m:
            encoding = m.group(1).decode("ascii")
            try:
                known = codecs.lookup(encoding)._is_text_encoding
            except LookupError:
                known = False
            if not known:
                raise error(
                    path, 1, f"declares encoding {brief(encoding)}, which is not a text encoding Python knows"
                ) from None
    encoding = encoding or "utf-8"
    try:
        text = data.decode(encoding)
    except UnicodeDecodeError as exc:
        line = data[: exc.start].count(b"\n") + 1
        raise error(path, line, f"not {encoding} text (byte {exc.start}); save the {what} as UTF-8") from None
    except (LookupError, UnicodeError) as exc:
        raise error(path, None, f"cannot be decoded as {brief(encoding)} ({brief(str(exc))})") from None
    return text.lstrip("\ufeff")


# ---- YAML with lines, without aliases ------------------------------------------------------


class Map(dict):
    """A YAML mapping that remembers its own line (``line``) and each key's (``lines``)."""

    line: int = 0
    lines: dict


class List(list):
    """A YAML list that remembers its own line and each item's (``item_lines``)."""

    line: int = 0
    item_lines: list


class _Loader(yaml.SafeLoader):
    """Safe YAML with line numbers, no aliases, bounded nesting; only true/false are booleans
    (so that ``on: plate`` stays a key)."""

    def __init__(self, stream):
        super().__init__(stream)
        self._depth = 0

    def construct_object(self, node, deep=False):
        try:
            return super().construct_object(node, deep)
        except (ValueError, OverflowError, TypeError, AttributeError, IndexError, KeyError) as exc:
            # PyYAML's constructors fail with these on values they cannot build: a date like 2001-13-45 or
            # !!timestamp 2001-02-30, !!int abc, a 5,000-digit integer
            raise yaml.constructor.ConstructorError(
                None, None, f"cannot read this value ({brief(str(exc))})", node.start_mark
            ) from None

    def compose_node(self, parent, index):
        if self.check_event(yaml.AliasEvent):
            event = self.peek_event()
            raise yaml.composer.ComposerError(
                None, None, "anchors and aliases (*name) are not allowed here; write the value out", event.start_mark
            )
        event = self.peek_event()
        if getattr(event, "anchor", None) is not None:
            raise yaml.composer.ComposerError(
                None, None, "anchors (&name) are not allowed here; write the value out", event.start_mark
            )
        self._depth += 1
        try:
            if self._depth > MAX_DEPTH:
                raise yaml.composer.ComposerError(
                    None, None, f"nested deeper than {MAX_DEPTH} levels", event.start_mark
                )
            return super().compose_node(parent, index)
        finally:
            self._depth -= 1


_Loader.yaml_implicit_resolvers = {
    k: [(tag, rx) for tag, rx in v if tag != "tag:yaml.org,2002:bool"]
    for k, v in yaml.SafeLoader.yaml_implicit_resolvers.items()
}
_Loader.add_implicit_resolver(
    "tag:yaml.org,2002:bool", re.compile(r"^(?:true|True|TRUE|false|False|FALSE)$"), list("tTfF")
)


def _map(loader, node):
    m = Map()
    m.line = node.start_mark.line + 1
    m.lines = {}
    for k, v in node.value:
        key = loader.construct_object(k, deep=True)
        try:
            hash(key)
        except TypeError:
            raise yaml.constructor.ConstructorError(
                None, None, "a mapping key must be a plain value", k.start_mark
            ) from None
        m[key] = loader.construct_object(v, deep=True)
        m.lines[key] = k.start_mark.line + 1
    return m


def _seq(loader, node):
    s = List(loader.construct_object(v, deep=True) for v in node.value)
    s.line = node.start_mark.line + 1
    s.item_lines = [v.start_mark.line + 1 for v in node.value]
    return s


_Loader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _map)
_Loader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_SEQUENCE_TAG, _seq)


def load_yaml(
    path, what: str = "file", error: Callable[[Any, int | None, str], Exception] = LocatedError, text: str | None = None
):
    """The YAML document of ``path`` (its :class:`Map` / :class:`List` carry line numbers)."""
    if text is None:
        text = read_text(path, what, error)
    loader = None
    try:
        loader = _Loader(text)
        return loader.get_single_data()
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        problem = getattr(exc, "problem", None) or str(exc)
        raise error(path, mark.line + 1 if mark else None, f"malformed YAML: {problem}") from None
    except RecursionError:
        raise error(path, None, f"malformed YAML: nested deeper than {MAX_DEPTH} levels") from None
    finally:
        if loader is not None:
            loader.dispose()


def line_of(node, key=None) -> int | None:
    """The line of ``key`` in a :class:`Map` (or of the node itself)."""
    if key is not None and isinstance(getattr(node, "lines", None), dict) and key in node.lines:
        return node.lines[key]
    return getattr(node, "line", None)


# ---- writing -----------------------------------------------------------------------------


class OutputError(LocatedError):
    """A path sparta-bt was asked to write that it cannot write."""


def check_output(path, folder: bool = False, overwrite: bool = True) -> Path:
    """``path`` if a file (or, with ``folder``, a folder) can be written there; else :class:`OutputError`.

    Checked before any work starts: the parent folder exists or can be made, is a folder
    and is writable; a file path is not a folder (and, without ``overwrite``, not an
    existing file); a folder path is not a file.
    """
    trailing = str(path).endswith(("/", os.sep))
    path = Path(path)
    if folder:
        if path.exists() and not path.is_dir():
            raise OutputError(path, None, "is a file; expected a folder to write into")
    elif path.is_dir() or trailing:
        raise OutputError(path, None, "is a folder; expected a file name to write")
    elif path.exists() and not overwrite:
        raise OutputError(path, None, "exists; choose another name or remove it")
    probe = path if folder and path.exists() else path.parent
    while not probe.exists():
        probe = probe.parent
    if not probe.is_dir():
        raise OutputError(path, None, f"cannot be made: {probe} is a file")
    if not os.access(probe, os.W_OK | os.X_OK):
        raise OutputError(path, None, f"cannot write here: {probe} is read-only")
    try:  # what access() cannot see: read-only mounts, special file systems
        fd, tmp = tempfile.mkstemp(prefix=".sparta-bt-probe.", dir=probe)
        os.close(fd)
        os.unlink(tmp)
    except OSError as exc:
        raise OutputError(path, None, f"cannot write in {probe}: {exc.strerror}") from None
    if not folder and path.exists() and not os.access(path, os.W_OK):
        raise OutputError(path, None, "is read-only")
    return path


_UMASK = os.umask(0o022)  # read once: setting it later would race with other threads
os.umask(_UMASK)


def atomic_write(path, data: bytes | str | Callable) -> Path:
    """Write ``data`` (bytes, text, or ``writer(binary_file)``) to ``path`` all or nothing.

    The data goes to a temporary file in the same folder, which replaces ``path`` only when
    complete; on any failure (or an interrupt) the temporary file is removed and ``path``
    is left as it was. A symbolic link is followed (its target is replaced), and an existing
    file keeps its permissions.
    """
    path = Path(os.path.realpath(path))
    try:
        mode = stat.S_IMODE(path.stat().st_mode)
    except OSError:
        mode = 0o666 & ~_UMASK
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    except OSError as exc:
        raise OutputError(path, None, f"cannot write: {exc.strerror}") from None
    try:
        with os.fdopen(fd, "wb") as fh:
            if callable(data):
                data(fh)
            else:
                fh.write(data.encode("utf-8") if isinstance(data, str) else data)
            fh.flush()
            os.fsync(fh.fileno())
        os.chmod(tmp, mode)  # as open() would have made it, or as it was
        os.replace(tmp, path)
    except BaseException as exc:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        if isinstance(exc, OSError):
            raise OutputError(path, None, f"cannot write: {exc.strerror}") from None
        raise
    return path
