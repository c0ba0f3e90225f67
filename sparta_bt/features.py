"""Object features: a vector per object, for matching objects across demonstrations.

The SparTa method scores an object match by the similarity ``f_n . f_m`` of feature vectors
(Sec. IV-C). A recording may bring its own vectors in a ``NAME.features.csv`` sidecar
(visual or text embeddings); that sidecar always wins. Without one, a provider makes them
from object names. Providers are plugins in the entry-point group ``sparta_bt.features``:
a callable that takes a list of names and returns an ``(O, F)`` array.

The default provider, :class:`NameFeatures`, decides by the *class name*: the object name
without an instance suffix (``cup_1``, ``cup_2`` and ``cup`` are all class ``cup``). The
vector is a normalised bag of hashed character trigrams of the class name plus a constant
component, so that equal classes have similarity 1, different classes a similarity that is
small but positive (the match score takes its logarithm), and it is deterministic across
runs and machines (it uses SHA-1, not Python's salted ``hash``).
"""

from __future__ import annotations

import hashlib
import re

import numpy as np

from . import registry

GROUP = "sparta_bt.features"
_SUFFIX = re.compile(r"[_\-\s]*\d+$")


def class_name(name: str) -> str:
    """``cup_1`` -> ``cup``; ``002_masterchef_can_3`` -> ``002_masterchef_can``; ``cup`` -> ``cup``."""
    stripped = _SUFFIX.sub("", name)
    return (stripped or name).lower()


class NameFeatures:
    """Deterministic feature vectors from object class names (see the module docstring)."""

    def __init__(self, dim: int = 64, floor: float = 0.15):
        if dim < 2:
            raise ValueError("dim must be at least 2")
        self.dim = dim
        self.floor = floor

    def vector(self, name: str) -> np.ndarray:
        """The unit feature vector ``(dim,)`` of ``name``'s class name."""
        cls = f"^{class_name(name)}$"
        v = np.zeros(self.dim)
        for i in range(len(cls) - 2):
            h = hashlib.sha1(cls[i : i + 3].encode()).digest()
            v[1 + int.from_bytes(h[:4], "little") % (self.dim - 1)] += 1.0
        v /= max(float(np.linalg.norm(v)), 1e-12)
        v[0] = self.floor / np.sqrt(1 - self.floor**2)  # a shared positive component
        return v / np.linalg.norm(v)

    def __call__(self, names) -> np.ndarray:
        """Feature vectors ``(O, dim)`` of the object ``names``, one row each."""
        return np.stack([self.vector(n) for n in names]) if len(names) else np.zeros((0, self.dim))


def provider(name: str = "names"):
    """An instance of the feature provider plugin ``name``."""
    obj = registry.load(GROUP, name)
    return obj() if isinstance(obj, type) else obj


MATCH_FLOOR = 0.5  # similarities below this are all "no match" alike


def similarity(fa: np.ndarray, fb: np.ndarray, eps: float = 1e-6) -> np.ndarray:
    """Cosine similarities ``(A, B)`` between rows, clipped to ``[eps, 1]`` so their log is finite."""
    na = fa / np.maximum(np.linalg.norm(fa, axis=1, keepdims=True), 1e-12)
    nb = fb / np.maximum(np.linalg.norm(fb, axis=1, keepdims=True), 1e-12)
    return np.clip(na @ nb.T, eps, 1.0)
