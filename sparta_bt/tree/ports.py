"""Typed ports: what a node's attribute in a tree file may hold, read and written in one place.

A tree file holds every port as text. Each port type here has ``parse(text, what)``, which
gives the value or raises :class:`PortError` saying the form it expected (``what`` names
the port in the message), and ``format(value)``, which writes a value as the file holds
it. Nodes declare their ports as :class:`Port` (py_trees' port information plus the port
type), so that the nodes, the validation of a file and its ``<TreeNodesModel>`` all read
the same declarations.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
from py_trees.ports import NoDataAvailable, PortInformation

from ..files import brief
from ..skeleton import MEAN_BOUND


class PortError(ValueError):
    """A port's text that is not of the port's type (the message says what was expected)."""


class Text:
    """Any text (a node's step label, a Parallel's counts)."""

    def parse(self, text: str, what: str = "value") -> Any:
        """The text itself."""
        return str(text)

    def format(self, value: Any) -> str:
        """The value as text."""
        return str(value)


class ObjectName(Text):
    """The name of a scene object (or ``world``); a file is checked against the scene's objects."""

    def names(self, text: str) -> list[str]:
        """The object names the text holds (one), for the check against the scene."""
        return [text]


class ObjectNames(ObjectName):
    """Names of scene objects separated by spaces, possibly none (the objects riding on a held one)."""

    def parse(self, text: str, what: str = "value") -> tuple[str, ...]:
        """The names, in order."""
        return tuple(str(text).split())

    def format(self, value: Any) -> str:
        """The names separated by spaces."""
        return value if isinstance(value, str) else " ".join(value)

    def names(self, text: str) -> list[str]:
        """Each name the text holds."""
        return list(self.parse(text))


@dataclass(frozen=True)
class Choice(Text):
    """One of a few words (an arm: right or left)."""

    words: tuple[str, ...]

    def parse(self, text: str, what: str = "value") -> str:
        """The word, if it is one of :attr:`words`."""
        if text not in self.words:
            raise PortError(f"{what}: expected {' or '.join(self.words)}, got {brief(text)}")
        return text


@dataclass(frozen=True)
class Vector(Text):
    """``n`` finite numbers separated by spaces (or commas): a goal mean ``x y z rx ry rz``."""

    n: int = 6

    def parse(self, text: str, what: str = "value") -> np.ndarray:
        """The numbers as an array of shape ``(n,)``."""
        try:
            v = np.array([float(x) for x in str(text).replace(",", " ").split()])
        except ValueError:
            raise PortError(f"{what}: expected {self.n} numbers, got {brief(text)}") from None
        if v.shape != (self.n,) or not np.all(np.isfinite(v)):
            raise PortError(f"{what}: expected {self.n} finite numbers, got {brief(text)}")
        return v

    def format(self, value: Any) -> str:
        """Each number with six significant digits."""
        return " ".join(f"{float(x):.6g}" for x in value)


class Pose(Vector):
    """A relative pose ``x y z rx ry rz`` (m, rotation vector in rad): within a skeleton's bound on a goal's mean
    position (100 m), turned at most 2 pi."""

    def parse(self, text: str, what: str = "value") -> np.ndarray:
        """The six numbers."""
        v = super().parse(text, what)
        if np.abs(v[:3]).max() > MEAN_BOUND or np.abs(v[3:]).max() > 2 * np.pi or np.linalg.norm(v[3:]) > 2 * np.pi:
            raise PortError(
                f"{what}: expected a position within {MEAN_BOUND:g} m and a rotation of at most 2 pi, got {brief(text)}"
            )
        return v


@dataclass(frozen=True)
class Spreads(Vector):
    """``n`` standard deviations (m, rad) that a controller can use: each within ``lo..hi``."""

    lo: float = 1e-6
    hi: float = 1e3

    def parse(self, text: str, what: str = "value") -> np.ndarray:
        """The standard deviations as an array of shape ``(n,)``."""
        v = super().parse(text, what)
        if np.any(v < self.lo) or np.any(v > self.hi):
            raise PortError(f"{what}: standard deviations must lie in {self.lo:g}..{self.hi:g}")
        return v


@dataclass(frozen=True)
class Correlations(Vector):
    """The 15 correlations of a 6D Gaussian above its diagonal, row by row (x-y, x-z, ..., rx-rz, ry-rz):
    each in -1..1, together a positive-definite correlation matrix."""

    n: int = 15

    def parse(self, text: str, what: str = "value") -> np.ndarray:
        """The correlations as an array of shape ``(15,)`` (all zero for an empty text)."""
        if not str(text).strip():
            return np.zeros(self.n)
        v = super().parse(text, what)
        C = correlation_matrix(v)
        if np.any(np.abs(v) >= 1.0) or np.linalg.eigvalsh(C)[0] <= 1e-9:
            raise PortError(f"{what}: expected correlations in -1..1 that make a positive-definite matrix")
        return v


def correlation_matrix(c) -> np.ndarray:
    """The 6x6 correlation matrix of the 15 correlations above its diagonal (row by row)."""
    C = np.eye(6)
    C[np.triu_indices(6, 1)] = c
    return C + np.triu(C, 1).T


class Terms(ObjectNames):
    """More Gaussian terms of a goal, separated by ``;``: ``reference: mean (6) | sd (6) | correlations (15)``.

    The correlations may be left out (none); an empty text is no term.
    """

    def parse(self, text: str, what: str = "value") -> tuple:
        """``(reference, mean, sd, correlations)`` per term."""
        out = []
        for k, part in enumerate(t for t in str(text).split(";") if t.strip()):
            where = f"{what}, term {k + 1}"
            ref, colon, rest = part.partition(":")
            fields = rest.split("|")
            if not colon or not ref.strip() or len(ref.split()) != 1 or len(fields) not in (2, 3):
                raise PortError(
                    f"{where}: expected 'reference: mean (6) | sd (6) | correlations (15)', got {brief(part)}"
                )
            mean = POSE.parse(fields[0], f"{where}, mean")
            sd = SPREADS.parse(fields[1], f"{where}, sd")
            corr = CORRELATIONS.parse(fields[2], f"{where}, correlations") if len(fields) == 3 else np.zeros(15)
            out.append((ref.strip(), mean, sd, corr))
        return tuple(out)

    def format(self, value: Any) -> str:
        """Each term as ``reference: mean | sd | correlations``, separated by ``; ``."""
        if isinstance(value, str):
            return value
        return "; ".join(
            f"{ref}: {POSE.format(m)} | {SPREADS.format(sd)} | {CORRELATIONS.format(c)}" for ref, m, sd, c in value
        )

    def names(self, text: str) -> list[str]:
        """The reference of each term."""
        return [p.partition(":")[0].strip() for p in str(text).split(";") if p.strip()]


@dataclass(frozen=True)
class Number(Text):
    """A number within ``lo..hi`` (seconds of a timeout, metres of a tolerance); ``unit`` names it."""

    lo: float
    hi: float
    unit: str

    def parse(self, text: str, what: str = "value") -> float:
        """The number (NaN is refused)."""
        try:
            v = float(text)
        except ValueError:
            v = float("nan")
        if not self.lo <= v <= self.hi:
            raise PortError(f"{what}: expected {self.unit} in {self.lo:g}..{self.hi:g}, got {brief(text)}")
        return v

    def format(self, value: Any) -> str:
        """The number in its shortest form (``40``, ``12.5``)."""
        return f"{float(value):g}"


class Bool(Text):
    """``true`` or ``false``."""

    def parse(self, text: str, what: str = "value") -> bool:
        """The truth value."""
        if text not in ("true", "false"):
            raise PortError(f"{what} {brief(text)}: expected true or false")
        return text == "true"

    def format(self, value: Any) -> str:
        """``true`` or ``false``."""
        return "true" if value else "false"


@dataclass(frozen=True)
class Port(PortInformation):
    """A declared input port: py_trees' port information (the text of the file) and its :attr:`kind`."""

    kind: Text = field(default_factory=Text)

    def parse(self, text: str, what: str) -> Any:
        """The value of the port's ``text`` (:class:`PortError` if it is not of the port's type)."""
        return self.kind.parse(text, what)

    def format(self, value: Any) -> str:
        """The text of ``value`` for the file (text is written as it is)."""
        return value if isinstance(value, str) else self.kind.format(value)


def port(kind: Text, description: str = "", default: str | None = None) -> Port:
    """A port of type ``kind``; required unless it has a ``default`` (as the file would write it). Its value is
    text in the file, or whatever a ``{key}`` reference finds on the blackboard (read by ``kind`` as text)."""
    return Port(data_type=str, required=default is None, description=description, default_value=default, kind=kind)


OBJECT = ObjectName()
OBJECTS = ObjectNames()
ARM = Choice(("right", "left"))
POSE = Pose(6)
SPREADS = Spreads(6)
CORRELATIONS = Correlations()
TERMS = Terms()
SECONDS = Number(1e-3, 1e6, "seconds")
TOLERANCE = Number(1e-9, 1e6, "a tolerance")
BOOL = Bool()
TEXT = Text()


def unknown_object(info: Port, text: str, objects: set) -> str | None:
    """The first object that ``text``, port ``info``'s value, names and ``objects`` (the scene's) lacks; None if
    none does or the port names no objects (``world`` is every scene's)."""
    if isinstance(info.kind, ObjectName):
        return next((o for o in info.kind.names(text) if o not in objects and o != "world"), None)
    return None


def read(node, name: str) -> str:
    """The text of ``node``'s port ``name``: the file's, or what its ``{key}`` finds on the blackboard (any type,
    written as text by the port's type)."""
    try:
        value = node.get_input(name)
    except TypeError:  # a blackboard entry of another type than text (a number a Script wrote)
        value = node.blackboard_client.get(name)
    except NoDataAvailable:
        raise PortError(f"port {name!r}: nothing on the blackboard under its {{key}}") from None
    info = node.PORTS[name]
    return value if isinstance(value, str) else info.format(value)
