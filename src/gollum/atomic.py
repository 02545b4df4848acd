"""Safe files: atomic writes (temporary file in the same folder, fsync,
rename), a lock for files that several processes update, and ``.npz``
reads that fail with one clear error.

A crash at any moment leaves either the old file or the new one, never half
of one (network files, run checkpoints, records and configs rely on it).
Processes that update one file (two comparisons of different methods
writing one JSON) read and write it inside :func:`locked`, so neither
loses what the other wrote.
"""

from __future__ import annotations

import contextlib
import fcntl
import glob
import io
import json
import os
import tempfile
import zipfile
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import IO, Any

import numpy as np


def _replace(path: Path, mode: str, write: Callable[[IO[Any]], object]) -> Path:
    """Write ``path`` through a temporary file renamed over it. A link at
    ``path`` is replaced, never written through; a folder that is itself a
    link is refused (it would carry the write outside the directory)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    if path.parent.is_symlink():
        raise OSError(
            f"{path.parent} is a symbolic link: refusing to write {path.name} through it "
            "(remove the link, or point the command at the folder itself)"
        )
    fd, tmp = tempfile.mkstemp(
        dir=path.parent, prefix=f".{path.name}.{os.getpid()}.", suffix=".tmp"
    )
    try:
        with os.fdopen(fd, mode) as f:
            write(f)
            f.flush()
            os.fsync(f.fileno())
        os.chmod(tmp, 0o644)  # mkstemp makes 0600; these are ordinary data files
        os.replace(tmp, path)
    except OSError as e:  # a full disk names no file by itself: say which, and what is kept
        Path(tmp).unlink(missing_ok=True)
        kept = "the old file is kept" if path.exists() else "nothing was written"
        raise OSError(e.errno, f"{path}: could not write it ({e.strerror or e}); {kept}") from None
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path


def _remove_orphans(path: Path) -> None:
    """Delete the temporaries of ``path`` (``.NAME.PID.*.tmp``) that a
    writer killed mid-write left: those whose process no longer runs. A
    live writer's temporary is left to it."""
    for tmp in path.parent.glob(f".{glob.escape(path.name)}.*.tmp"):
        pid = tmp.name[len(path.name) + 2 :].split(".", 1)[0]
        if pid.isdigit() and not _alive(int(pid)):
            tmp.unlink(missing_ok=True)


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True  # another user's process
    return True


@contextlib.contextmanager
def locked(path: Path) -> Iterator[None]:
    """Hold the exclusive lock of ``path`` (``flock`` on ``.<name>.lock``
    beside it; other processes wait) while the block reads and rewrites it."""
    path.parent.mkdir(parents=True, exist_ok=True)
    with open_lock(path.parent / f".{path.name}.lock") as f:
        fcntl.flock(f, fcntl.LOCK_EX)
        try:
            yield
        finally:
            fcntl.flock(f, fcntl.LOCK_UN)


def open_lock(path: Path) -> IO[str]:
    """``path`` opened for reading and writing, created if missing, never
    truncated and never through a symbolic link (``O_NOFOLLOW``: a link
    planted as the lock file cannot make the lock's writes land elsewhere)."""
    try:
        fd = os.open(path, os.O_RDWR | os.O_CREAT | os.O_NOFOLLOW, 0o644)
    except OSError as e:
        if path.is_symlink():
            raise OSError(f"{path} is a symbolic link: refusing to use it as a lock") from None
        raise e
    return os.fdopen(fd, "r+")


def write_npz(path: Path, arrays: dict[str, Any], compressed: bool = False) -> Path:
    """Write ``arrays`` to ``path`` atomically; return the path."""
    save = np.savez_compressed if compressed else np.savez
    return _replace(path, "wb", lambda f: save(f, **arrays))


def write_bytes(path: Path, data: bytes) -> Path:
    """Write ``data`` to ``path`` atomically; return the path."""
    return _replace(path, "wb", lambda f: f.write(data))


def write_figure(fig: Any, path: Path, **savefig: Any) -> Path:  # noqa: ANN401 - a matplotlib Figure
    """Save a matplotlib figure as PNG to ``path`` atomically."""
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=100, **savefig)
    return write_bytes(path, buffer.getvalue())


def write_text(path: Path, text: str) -> Path:
    """Write ``text`` to ``path`` atomically; return the path."""
    return _replace(path, "w", lambda f: f.write(text))


def write_json(path: Path, value: Any, indent: int = 2) -> Path:  # noqa: ANN401 - any JSON value
    """Atomically write ``value`` as indented JSON with a final newline. JSON
    has no NaN or infinity: a non-finite number is written as ``null`` (an
    undefined metric), so every file parses with a strict JSON reader."""
    text = json.dumps(finite(value), indent=indent, allow_nan=False)
    _remove_orphans(path)  # results files: a killed writer's temporary goes with the next write
    return write_text(path, text + "\n")


def finite(value: Any) -> Any:  # noqa: ANN401 - any JSON value
    """``value`` with every non-finite float (NaN, ±inf) replaced by ``None``."""
    if isinstance(value, float | np.floating):
        return float(value) if np.isfinite(value) else None
    if isinstance(value, dict):
        return {k: finite(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [finite(v) for v in value]
    return value


def read_npz(path: Path, error: type[ValueError], what: str, advice: str = "") -> dict[str, Any]:
    """Every array of ``path``; any failure (a damaged file fails anywhere in
    numpy's reader) becomes one ``error`` naming the file and ``what`` it is."""
    try:
        with np.load(path, allow_pickle=False) as data:
            return {k: data[k] for k in data.files}
    except Exception as e:  # noqa: BLE001 - see the docstring
        tail = f"; {advice}" if advice else ""
        why = f"{type(e).__name__}: {e}"
        if "pickled" in str(e) or "Object arrays" in str(e):  # numpy's text invites unpickling
            why = "not an .npz of plain arrays; pickles are never loaded, they can run code"
        elif isinstance(e, zipfile.BadZipFile):
            why = f"not an .npz file ({e})"
        raise error(f"{path}: unreadable {what} ({why}){tail}") from None
