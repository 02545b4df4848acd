"""Reading a run directory's records back (``records.csv``)."""

from __future__ import annotations

import csv
import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np


@dataclass(frozen=True)
class Records:
    """The per-episode records of one run, as columns."""

    rows: list[dict[str, Any]]

    @classmethod
    def load(cls, run_dir: str | Path) -> Records:
        """Parse ``run_dir/records.csv`` (numbers and JSON lists decoded)."""
        path = Path(run_dir) / "records.csv"
        if not path.exists():
            raise FileNotFoundError(f"{run_dir}: no records.csv (not a run directory?)")
        with path.open() as f:
            return cls([{k: _decode(v) for k, v in r.items()} for r in csv.DictReader(f)])

    def __len__(self) -> int:
        return len(self.rows)

    def column(self, key: str) -> np.ndarray:
        """One numeric column over episodes."""
        return np.array([float(r[key]) for r in self.rows])

    def matrix(self, key: str) -> np.ndarray:
        """A list-valued column (per-subnetwork shares), zero-padded: E × K."""
        lists = [r[key] for r in self.rows]
        k = max(len(x) for x in lists)
        return np.array([list(x) + [0.0] * (k - len(x)) for x in lists])

    def changes(self) -> list[tuple[int, str]]:
        """(episode, condition label) where the condition changes."""
        out, last = [], None
        for r in self.rows:
            if r["condition"] != last:
                out.append((int(r["episode"]), str(r["condition"])))
                last = r["condition"]
        return out

    def growth(self) -> list[tuple[int, str, int]]:
        """(episode, event, source/target subnetwork) of each grow or reuse."""
        return [
            (int(r["episode"]), str(r["growth/event"]), int(r["growth/source"]))
            for r in self.rows
            if r["growth/event"] != "none"
        ]


def _decode(v: str) -> Any:
    if v.startswith("["):
        return json.loads(v)
    try:
        return float(v) if any(c in v for c in ".eE") or v.lstrip("-").isdigit() else v
    except ValueError:
        return v
