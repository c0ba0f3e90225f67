"""sparta-bt: learn what a demonstrated task achieves, and run it as a behaviour tree on a PR2."""

from importlib.metadata import PackageNotFoundError
from importlib.metadata import version as _version

try:
    __version__ = _version("sparta-bt")
except PackageNotFoundError:  # running from a source tree that is not installed
    __version__ = "0+unknown"
