"""What an attack class counts (:class:`Tally`) and how it keeps a case quiet."""

from __future__ import annotations

import contextlib
import os
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any


@dataclass
class Tally:
    """Cases tried and the ones that got through (with a few examples)."""

    tried: int = 0
    through: int = 0
    examples: list[str] = field(default_factory=list)

    def add(self, got_through: bool, example: str) -> None:
        """Count one case; keep the first examples of those that got through."""
        self.tried += 1
        if got_through:
            self.through += 1
            if len(self.examples) < 5:
                self.examples.append(example[:200])


def quiet(f: Callable[[], Any]) -> Any:  # noqa: ANN401 - whatever f returns
    """``f()`` with its standard output and error swallowed."""
    with open(os.devnull, "w") as null:
        with contextlib.redirect_stdout(null), contextlib.redirect_stderr(null):
            return f()
