"""The run directory: what is in it, written so a crash never corrupts it, read
back with one clear error when something is wrong.

A run directory holds

| file | written | read |
|---|---|---|
| ``config.json`` | once, at the start (temp file + rename) | :func:`read_config` |
| ``records.csv`` | one row appended per episode | :class:`Records`, :func:`keep_records` |
| ``checkpoint.npz`` | after every episode (temp file + fsync + rename) | :func:`read_checkpoint` |
| ``network.npz`` | at the end of the run | :func:`gollum.network.io.load` |
| ``.lock`` | held (an OS lock) while a process writes the run | :class:`RunLock` |

Every failure to read one of them is a :class:`RunError` whose message names
the file, what is wrong and what to do; the command line prints it as one
line and exits with status 2.
"""

from __future__ import annotations

import csv
import ctypes
import fcntl
import io
import json
import math
import os
import signal
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import IO, Any

import numpy as np

from gollum.atomic import open_lock, read_npz, write_npz, write_text

CONFIG = "config.json"
RECORDS = "records.csv"
CHECKPOINT = "checkpoint.npz"
NETWORK = "network.npz"
LOCK = ".lock"


class RunError(ValueError):
    """A run directory that cannot be used as asked (the message says why and
    what to do)."""


# ------------------------------------------------------------------ lock
class RunLock:
    """An exclusive OS file lock on a run directory, held while writing it.

    A second writer (another process, or another :class:`RunLock` in this
    one) gets a :class:`RunError` naming the holder's PID. The OS releases the
    lock when the holder exits, however it exits.
    """

    def __init__(self, directory: str | Path) -> None:
        self.directory = Path(directory)
        self._file: IO[str] | None = None

    def acquire(self) -> RunLock:
        """Take the lock or raise :class:`RunError`."""
        self.directory.mkdir(parents=True, exist_ok=True)
        f = open_lock(self.directory / LOCK)
        try:
            fcntl.flock(f, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            f.seek(0)
            holder = f.read().strip() or "unknown"
            f.close()
            raise RunError(
                f"{self.directory}: in use by process {holder} (another gollum is writing "
                "this run); wait for it to finish or stop it, then try again"
            ) from None
        f.seek(0)
        f.truncate()
        f.write(f"{os.getpid()}\n")
        f.flush()
        self._file = f
        return self

    def release(self) -> None:
        """Give the lock up (idempotent)."""
        if self._file is not None:
            fcntl.flock(self._file, fcntl.LOCK_UN)
            self._file.close()
            self._file = None

    def __enter__(self) -> RunLock:
        return self.acquire()

    def __exit__(self, *exc: object) -> None:
        self.release()


def die_with_parent() -> None:
    """Have the OS end this process when its parent dies (Linux; a no-op
    elsewhere). The initializer of every worker pool that writes runs, so a
    killed ``gollum experiment`` leaves no worker writing behind it."""
    if not sys.platform.startswith("linux"):
        return
    libc = ctypes.CDLL(None, use_errno=True)
    libc.prctl(PR_SET_PDEATHSIG, signal.SIGKILL)
    if os.getppid() == 1:  # the parent died before the call took effect
        os._exit(1)


PR_SET_PDEATHSIG = 1
"""prctl(2) option: the signal this process gets when its parent dies."""


def remove_stale_temporaries(directory: str | Path) -> list[Path]:
    """Delete the ``.NAME.*.tmp`` files an interrupted atomic write left."""
    stale = sorted(Path(directory).glob(".*.tmp"))
    for p in stale:
        p.unlink(missing_ok=True)
    return stale


# ---------------------------------------------------------------- config
def write_config(directory: Path, config: dict[str, Any]) -> Path:
    """``config.json``, atomically."""
    path = directory / CONFIG
    try:
        text = json.dumps(config, indent=2, allow_nan=False)
    except ValueError:
        raise ValueError(f"{path}: a setting is NaN or infinite; JSON cannot hold it") from None
    write_text(path, text + "\n")
    return path


def read_config(directory: str | Path) -> dict[str, Any]:
    """``config.json`` of a run directory (or that JSON file itself) as a dict
    (a :class:`RunError` if missing or not JSON)."""
    path = Path(directory)
    path, directory = (path, path.parent) if path.is_file() else (path / CONFIG, path)
    try:
        data = json.loads(path.read_text())
    except FileNotFoundError:
        raise RunError(f"{path}: missing; {directory} is not a run directory") from None
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as e:
        raise RunError(f"{path}: not readable JSON ({e}); restore it or start a new run") from None
    if not isinstance(data, dict):
        raise RunError(f"{path}: expected a JSON object; restore it or start a new run")
    return data


# --------------------------------------------------------------- records
def append_record(directory: Path, record: dict[str, Any]) -> None:
    """Append one episode's row (lists as JSON) to ``records.csv``."""
    path = directory / RECORDS
    row = {k: json.dumps(v) if isinstance(v, list) else v for k, v in record.items()}
    if path.is_symlink() or directory.is_symlink():
        raise RunError(f"{path}: a symbolic link; refusing to append records through it")
    new = not path.exists() or path.stat().st_size == 0
    if not new:
        _refuse_other_columns(path, list(row))
    fd = os.open(path, os.O_WRONLY | os.O_APPEND | os.O_CREAT | os.O_NOFOLLOW, 0o644)
    with os.fdopen(fd, "a", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(row))
        if new:
            writer.writeheader()
        writer.writerow(row)
        f.flush()


def _refuse_other_columns(path: Path, columns: list[str]) -> None:
    """A :class:`RunError` if ``path``'s header is not ``columns``: rows of
    another width would make the file unreadable (a run of an older gollum
    resumed by this one). Nothing is written."""
    with open(path, newline="", errors="replace") as f:
        header = next(csv.reader(f), [])
    if header != columns:
        missing = [c for c in columns if c not in header]
        extra = [c for c in header if c not in columns]
        raise RunError(
            f"{path}: its columns are not the ones this gollum records (missing: "
            f"{', '.join(missing) or 'none'}; not recorded any more: {', '.join(extra) or 'none'}"
            f"{'' if missing or extra else '; in another order'}); it was written by another "
            "version: finish it with that version, or start the run again in a new directory"
        )


def keep_records(directory: Path, episodes: int) -> None:
    """Keep the header and the rows of episodes 0 … ``episodes`` − 1, dropping
    what was written after the last checkpoint (temp file + rename).

    Raises :class:`RunError` when fewer rows are there than the checkpoint
    has episodes, or when a kept row is not the episode it should be: the
    records and the checkpoint disagree, and resuming would leave a gap.
    """
    path = directory / RECORDS
    fix = (
        f"restore {RECORDS} from a backup, or start the run again in a new directory "
        "(the checkpoint is left as it is)"
    )
    if not path.exists():
        if episodes == 0:
            return
        raise RunError(f"{path}: missing, but the checkpoint is at episode {episodes}; {fix}")
    lines = path.read_text(errors="replace").splitlines(keepends=True)
    rows = Records.parse(path, "".join(lines[: episodes + 1])).rows if episodes else []
    if len(rows) < episodes:
        raise RunError(
            f"{path}: {len(rows)} episode(s) recorded but the checkpoint is at episode "
            f"{episodes}; {fix}"
        )
    write_text(path, "".join(lines[: episodes + 1]) if episodes else "")


@dataclass
class Records:
    """The per-episode records of one run, as columns (validated on load:
    a header with ``episode``, every row complete, episodes 0, 1, 2, …)."""

    rows: list[dict[str, Any]]
    path: Path | None = None

    @classmethod
    def load(cls, run_dir: str | Path) -> Records:
        """Parse ``run_dir/records.csv`` (numbers and JSON lists decoded)."""
        path = Path(run_dir) / RECORDS
        try:
            text = path.read_text()
        except FileNotFoundError:
            raise RunError(f"{path}: missing; {run_dir} is not a run directory") from None
        except (OSError, UnicodeDecodeError) as e:
            raise RunError(f"{path}: unreadable ({e})") from None
        records = cls.parse(path, text)
        if not records.rows:
            raise RunError(f"{path}: no episodes recorded yet")
        return records

    @classmethod
    def parse(cls, path: Path, text: str) -> Records:
        """Rows of a records text; a :class:`RunError` naming the bad row."""
        reader = csv.DictReader(io.StringIO(text))
        header = reader.fieldnames or []
        if text.strip() and ("episode" not in header or len(set(header)) != len(header)):
            raise RunError(f"{path}: bad header (no 'episode' column or a repeated name)")
        rows = []
        for i, raw in enumerate(reader):
            line = i + 2
            if None in raw or any(v is None for v in raw.values()):
                raise RunError(f"{path}: line {line} has the wrong number of fields")
            row = {k: _decode(v) for k, v in raw.items()}
            if row["episode"] != i:
                raise RunError(f"{path}: line {line} should be episode {i}, not {row['episode']!r}")
            rows.append(row)
        return cls(rows, path)

    def __len__(self) -> int:
        return len(self.rows)

    def frame(self) -> Any:  # noqa: ANN401 - a pandas DataFrame
        """The records as a pandas DataFrame, one row per episode, with no
        JSON in a cell: a list column (one value per skill, ``contrib/…``)
        becomes the columns ``name/0``, ``name/1``, … (empty where a skill
        did not exist yet). Needs pandas."""
        import pandas as pd

        flat = []
        for row in self.rows:
            out: dict[str, Any] = {}
            for k, v in row.items():
                if isinstance(v, list):
                    out.update({f"{k}/{i}": x for i, x in enumerate(v)})
                else:
                    out[k] = v
            flat.append(out)
        return pd.DataFrame(flat)

    def has(self, key: str) -> bool:
        """Whether the records have the column ``key``."""
        return bool(self.rows) and key in self.rows[0]

    def column(self, key: str) -> np.ndarray:
        """One numeric column over episodes."""
        try:
            values = np.array([float(r[key]) for r in self.rows])
        except KeyError:
            raise RunError(f"{self.path or RECORDS}: no column {key!r}") from None
        except (TypeError, ValueError):
            raise RunError(f"{self.path or RECORDS}: column {key!r} is not numeric") from None
        bad = np.flatnonzero(~np.isfinite(values))
        if bad.size:  # gollum never writes one: the file was edited or damaged
            episodes = ", ".join(str(int(self.rows[i]["episode"])) for i in bad[:10])
            raise RunError(
                f"{self.path or RECORDS}: column {key!r} is not finite at episode(s) {episodes}"
                f"{' …' if bad.size > 10 else ''}; restore the file or start the run again"
            )
        return values

    def matrix(self, key: str) -> np.ndarray:
        """A list-valued column (per-subnetwork shares), zero-padded: E × K."""
        lists = [r.get(key) for r in self.rows]
        if not all(isinstance(x, list) and x for x in lists):
            raise RunError(f"{self.path or RECORDS}: column {key!r} is not a list column")
        k = max(len(x) for x in lists if isinstance(x, list))
        return np.array([x + [0.0] * (k - len(x)) for x in lists if isinstance(x, list)])

    def text(self, key: str) -> list[str]:
        """One column as text."""
        if key not in self.rows[0]:
            raise RunError(f"{self.path or RECORDS}: no column {key!r}")
        return [str(r[key]) for r in self.rows]

    def changes(self) -> list[tuple[int, str]]:
        """(episode, condition label) where the condition changes."""
        out, last = [], None
        for e, label in enumerate(self.text("condition")):
            if label != last:
                out.append((e, label))
                last = label
        return out

    def growth(self) -> list[tuple[int, str, int]]:
        """(episode, event, source/target subnetwork) of each grow or reuse."""
        source = self.column("growth/source")
        return [
            (e, kind, int(source[e]))
            for e, kind in enumerate(self.text("growth/event"))
            if kind != "none"
        ]


def _decode(v: str) -> Any:  # noqa: ANN401 - a CSV cell: number, list or text
    if v.startswith("["):
        try:
            return json.loads(v)
        except json.JSONDecodeError:
            return v
    try:
        return float(v) if any(c in v for c in ".eE") or v.lstrip("-").isdigit() else v
    except ValueError:
        return v


# ------------------------------------------------------------ checkpoint
def check_finite(directory: Path, arrays: dict[str, Any]) -> None:
    """A ``FloatingPointError`` naming the first array holding NaN or Inf."""
    for name, value in arrays.items():
        a = np.asarray(value)
        if a.dtype.kind == "f" and not math.isfinite(float(np.add.reduce(a, axis=None))):
            if not np.isfinite(a).all():
                raise FloatingPointError(
                    f"refusing to write {directory / CHECKPOINT}: {name} is not finite "
                    "(the last good checkpoint is kept)"
                )


def write_checkpoint(directory: Path, arrays: dict[str, Any]) -> Path:
    """``checkpoint.npz``, atomically; refused if any number is not finite."""
    check_finite(directory, arrays)
    return write_npz(directory / CHECKPOINT, arrays)


def read_checkpoint(directory: str | Path, required: tuple[str, ...] = ()) -> dict[str, Any]:
    """Every array of ``checkpoint.npz`` (a :class:`RunError` if it is missing,
    unreadable, or lacks one of ``required``)."""
    path = Path(directory) / CHECKPOINT
    if not path.exists():
        raise RunError(f"{path}: missing; nothing to resume (start the run with `gollum learn`)")
    arrays = read_npz(path, RunError, "checkpoint", "the run cannot be resumed, start it again")
    missing = [k for k in required if k not in arrays]
    if missing:
        raise RunError(
            f"{path}: checkpoint lacks {', '.join(missing)}; the run cannot be resumed, "
            "start it again"
        )
    return arrays
