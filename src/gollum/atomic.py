"""Atomic ``.npz`` writes: a temporary file in the same folder, fsync, rename.

A crash at any moment leaves either the old file or the new one, never half
of one (network files and run checkpoints both rely on it).
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path
from typing import Any

import numpy as np


def write_npz(path: Path, arrays: dict[str, Any], compressed: bool = False) -> Path:
    """Write ``arrays`` to ``path`` atomically; return the path."""
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    save = np.savez_compressed if compressed else np.savez
    try:
        with os.fdopen(fd, "wb") as f:
            save(f, **arrays)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path
