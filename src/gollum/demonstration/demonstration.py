"""A demonstration: joint angles over time, optional context features and
segment labels, as a file (CSV or NPZ).

CSV: an optional first line ``# env: <robot id>``, a header
``time,<joint>,…,ctx:<feature>,…,segment`` and one row per sample (context
columns are those named ``ctx:…``; ``segment`` is optional and only used to
score the replay, never to fit). NPZ: arrays ``time`` (T),
``q`` (T × J), ``joint_names`` (J), optionally ``context`` (T × F),
``context_names`` (F), ``segment`` (T) and ``env_id``.
"""

from __future__ import annotations

import csv
import io
import os
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from gollum.atomic import read_npz, write_npz, write_text
from gollum.envs import registered_id

CONTEXT_PREFIX = "ctx:"
ENV_LINE = "# env: "
MAX_SAMPLES = 100_000
"""The longest demonstration :meth:`Demonstration.at_rate` makes; a longer
one is refused before anything is allocated (times given in milliseconds
would otherwise ask for a thousand times the memory)."""


class DemonstrationFileError(ValueError):
    """A demonstration file is missing, unreadable or inconsistent."""


@dataclass(frozen=True)
class Demonstration:
    """Demonstrated joint angles, sampled at the control rate or any rate.

    Attributes:
        time: sample times (s), strictly increasing, shape (T,).
        q: joint angles (rad), shape (T, J).
        joint_names: the J joints, in the robot's action order.
        context: context features the teacher gave (a cue, a command),
            shape (T, F); F = 0 when there are none.
        context_names: the F feature names.
        segment: a label per sample (for scoring only), or empty.
        env_id: the robot it was recorded on ("" if unknown).
    """

    time: np.ndarray
    q: np.ndarray
    joint_names: tuple[str, ...]
    context: np.ndarray = field(default_factory=lambda: np.zeros((0, 0)))
    context_names: tuple[str, ...] = ()
    segment: tuple[str, ...] = ()
    env_id: str = ""

    def __post_init__(self) -> None:
        time = np.asarray(self.time, dtype=float)
        q = np.asarray(self.q, dtype=float)
        if time.ndim != 1 or time.size < 2:
            raise ValueError("a demonstration needs at least 2 samples (time of shape (T,))")
        if not np.isfinite(time).all() or not (np.diff(time) > 0).all():
            raise ValueError("demonstration times must be finite and strictly increasing")
        if q.shape != (time.size, len(self.joint_names)) or not self.joint_names:
            raise ValueError(
                f"q must have shape (T, J) = ({time.size}, {len(self.joint_names)}), got {q.shape}"
            )
        if not np.isfinite(q).all():
            raise ValueError("demonstrated joint angles contain NaN or Inf")
        context = np.asarray(self.context, dtype=float)
        if context.size == 0:
            context = np.zeros((time.size, 0))
        if context.shape != (time.size, len(self.context_names)):
            raise ValueError(
                f"context must have shape (T, F) = ({time.size}, {len(self.context_names)}), "
                f"got {context.shape}"
            )
        if not np.isfinite(context).all():
            raise ValueError("demonstration context contains NaN or Inf")
        if self.segment and len(self.segment) != time.size:
            raise ValueError(f"segment needs one label per sample ({time.size})")
        for name, value in (("time", time), ("q", q), ("context", context)):
            value.setflags(write=False)
            object.__setattr__(self, name, value)
        object.__setattr__(self, "joint_names", tuple(self.joint_names))
        object.__setattr__(self, "context_names", tuple(self.context_names))
        object.__setattr__(self, "segment", tuple(str(s) for s in self.segment))

    @property
    def n_samples(self) -> int:
        """T."""
        return self.time.size

    def at_rate(self, hz: float) -> Demonstration:
        """The demonstration resampled at ``hz`` from its first sample: joint
        angles linearly interpolated, context and labels held from the last
        sample at or before each new time."""
        if not np.isfinite(hz) or hz <= 0:
            raise ValueError(f"rate must be positive and finite, got {hz}")
        duration = float(self.time[-1] - self.time[0])
        if duration * hz > MAX_SAMPLES:
            raise ValueError(
                f"resampling {duration:g} s at {hz:g} Hz would make {duration * hz:.3g} samples, "
                f"more than {MAX_SAMPLES} ({MAX_SAMPLES / 20 / 60:.0f} min at 20 Hz): "
                "demonstration times are in seconds (were they in milliseconds?)"
            )
        t = np.arange(self.time[0], self.time[-1] + 0.5 / hz, 1.0 / hz)
        t = t[t <= self.time[-1] + 1e-9]
        held = np.clip(np.searchsorted(self.time, t + 1e-9, side="right") - 1, 0, None)
        q = np.column_stack([np.interp(t, self.time, self.q[:, j]) for j in range(self.q.shape[1])])
        return Demonstration(
            t,
            q,
            self.joint_names,
            self.context[held],
            self.context_names,
            tuple(self.segment[i] for i in held) if self.segment else (),
            self.env_id,
        )

    def spans(self) -> list[tuple[str, int, int]]:
        """(name, start, stop) of each segment: runs of equal labels, else runs
        of equal context, else the whole demonstration. A label or context
        seen before gets its occurrence number (``walk``, ``walk (2)``)."""
        if self.segment:
            keys: list[object] = list(self.segment)
        elif self.context.shape[1]:
            keys = [tuple(row) for row in self.context]
        else:
            return [("demonstration", 0, self.n_samples)]
        starts = [0] + [i for i in range(1, len(keys)) if keys[i] != keys[i - 1]]
        out: list[tuple[str, int, int]] = []
        seen: dict[str, int] = {}
        for a, b in zip(starts, [*starts[1:], len(keys)], strict=True):
            base = self.segment[a] if self.segment else _context_name(self, a)
            seen[base] = seen.get(base, 0) + 1
            out.append((base if seen[base] == 1 else f"{base} ({seen[base]})", a, b))
        return out


def _context_name(demo: Demonstration, i: int) -> str:
    row = demo.context[i]
    return demo.context_names[int(np.argmax(row))] if row.max() > 0 else "context 0"


def save(demo: Demonstration, path: str | os.PathLike[str]) -> Path:
    """Write ``demo`` as ``.csv`` or ``.npz`` (by the suffix), atomically."""
    path = Path(path)
    if path.suffix == ".npz":
        arrays = {
            "time": demo.time,
            "q": demo.q,
            "joint_names": np.array(demo.joint_names),
            "context": demo.context,
            "context_names": np.array(demo.context_names, dtype=str),
            "segment": np.array(demo.segment, dtype=str),
            "env_id": np.array(demo.env_id),
        }
        return write_npz(path, arrays)
    if path.suffix != ".csv":
        raise ValueError(f"a demonstration file ends in .csv or .npz, got {path.name!r}")
    out = io.StringIO()
    if demo.env_id:
        out.write(f"{ENV_LINE}{demo.env_id}\n")
    w = csv.writer(out, lineterminator="\n")
    ctx = [CONTEXT_PREFIX + n for n in demo.context_names]
    w.writerow(["time", *demo.joint_names, *ctx, *(["segment"] if demo.segment else [])])
    for i in range(demo.n_samples):
        row = [repr(float(demo.time[i])), *(repr(float(v)) for v in demo.q[i])]
        row += [repr(float(v)) for v in demo.context[i]]
        w.writerow(row + ([demo.segment[i]] if demo.segment else []))
    return write_text(path, out.getvalue())


def load(path: str | os.PathLike[str], env_id: str = "") -> Demonstration:
    """Read a demonstration written by :func:`save` or by hand; raises
    :class:`DemonstrationFileError` naming the file and what is wrong."""
    path = Path(path)
    if not path.is_file():
        raise DemonstrationFileError(f"{path}: no such demonstration file")
    try:
        if path.suffix == ".npz":
            demo = _from_npz(read_npz(path, DemonstrationFileError, "demonstration"), env_id)
        elif path.suffix == ".csv":
            demo = _from_csv(path.read_text(), env_id)
        else:
            raise DemonstrationFileError(f"{path}: a demonstration file ends in .csv or .npz")
        if demo.env_id and not env_id:  # the file's own id: never imports a module
            registered_id(demo.env_id, f"{path}")
        return demo
    except DemonstrationFileError:
        raise
    except (ValueError, KeyError, IndexError) as e:
        raise DemonstrationFileError(f"{path}: invalid demonstration ({e})") from None


def _from_npz(a: dict[str, np.ndarray], env_id: str) -> Demonstration:
    names = tuple(str(n) for n in a.get("context_names", ()))
    return Demonstration(
        a["time"],
        a["q"],
        tuple(str(n) for n in a["joint_names"]),
        a["context"] if names else np.zeros((0, 0)),
        names,
        tuple(str(s) for s in a.get("segment", ())),
        env_id or str(a.get("env_id", "")),
    )


def _from_csv(text: str, env_id: str) -> Demonstration:
    if text.startswith(ENV_LINE):
        first, _, text = text.partition("\n")
        env_id = env_id or first[len(ENV_LINE) :].strip()
    rows = list(csv.reader(io.StringIO(text)))
    if len(rows) < 3 or not rows[0] or rows[0][0] != "time":
        raise ValueError("expected a header starting with 'time' and at least 2 rows")
    header, body = rows[0], [r for r in rows[1:] if r]
    labelled = header[-1] == "segment"
    columns = header[1 : len(header) - labelled]
    ctx = [i for i, c in enumerate(columns) if c.startswith(CONTEXT_PREFIX)]
    joints = [i for i, c in enumerate(columns) if not c.startswith(CONTEXT_PREFIX)]
    if any(len(r) != len(header) for r in body):
        raise ValueError(f"every row must have {len(header)} fields")
    values = np.array([[float(v) for v in r[1 : len(header) - labelled]] for r in body])
    return Demonstration(
        np.array([float(r[0]) for r in body]),
        values[:, joints],
        tuple(columns[i] for i in joints),
        values[:, ctx] if ctx else np.zeros((0, 0)),
        tuple(columns[i][len(CONTEXT_PREFIX) :] for i in ctx),
        tuple(r[-1] for r in body) if labelled else (),
        env_id,
    )
