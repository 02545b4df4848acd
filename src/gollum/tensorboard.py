"""Records as TensorBoard scalars (``--tensorboard DIR``).

One event file per run, SB3's convention: ``DIR/<run name>/``. Every numeric
field of an episode's record becomes a scalar at step = episode (a list
field, such as ``contrib/primary``, one scalar per entry:
``contrib/primary/0``, ``contrib/primary/1``, …); text fields (the
condition, the growth event) are left to ``records.csv``. Written through
``torch.utils.tensorboard`` (the ``tensorboard`` extra:
``pip install 'gollum-locomotion[tensorboard]'``).
"""

from __future__ import annotations

from numbers import Real
from pathlib import Path
from typing import Any


class TensorBoard:
    """Write each record passed to it (an ``on_record`` callback)."""

    def __init__(self, log_dir: str | Path) -> None:
        try:
            from torch.utils.tensorboard import SummaryWriter
        except ImportError:
            raise RuntimeError(
                "--tensorboard needs the tensorboard extra: "
                "pip install 'gollum-locomotion[tensorboard]'"
            ) from None
        self.writer = SummaryWriter(str(log_dir))

    def __call__(self, record: dict[str, Any]) -> None:
        step = int(record["episode"])
        for key, value in scalars(record):
            self.writer.add_scalar(key, value, step)
        self.writer.flush()

    def close(self) -> None:
        """Flush and close the event file."""
        self.writer.close()


def scalars(record: dict[str, Any]) -> list[tuple[str, float]]:
    """The record's numeric fields as (tag, value), lists expanded."""
    out: list[tuple[str, float]] = []
    for key, value in record.items():
        if key == "episode" or isinstance(value, bool | str):
            continue
        if isinstance(value, list):
            out += [(f"{key}/{i}", float(v)) for i, v in enumerate(value)]
        elif isinstance(value, Real):
            out.append((key, float(value)))
    return out
