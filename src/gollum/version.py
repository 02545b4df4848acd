"""The installed package's version (``0+unknown`` in a source tree that is
not installed), for records, reports and ``gollum --version``."""

from __future__ import annotations

from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("gollum-locomotion")
except PackageNotFoundError:  # a source tree that is not installed
    __version__ = "0+unknown"
