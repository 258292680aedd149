"""physplan's version, read from the installed distribution's metadata when first asked for."""

from __future__ import annotations

import importlib.metadata

try:
    __version__ = importlib.metadata.version("physplan")
except importlib.metadata.PackageNotFoundError:  # a source tree without metadata
    __version__ = "0.0.0"
