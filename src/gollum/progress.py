"""Progress of long work, with the time left: a tqdm bar in a terminal; in a
log (standard error not a terminal: ``make demo > log``, CI, a batch job),
one plain line at every tenth of the work instead of a redrawn bar."""

from __future__ import annotations

import sys
import time
from typing import IO, Any


def bar(total: int, initial: int = 0, unit: str = "ep", enabled: bool = True) -> Any:  # noqa: ANN401
    """A progress bar of ``total`` ``unit``s (``initial`` already done):
    tqdm's in a terminal, :class:`Lines` in a log, nothing if not ``enabled``."""
    from tqdm import tqdm

    if enabled and not sys.stderr.isatty():
        return Lines(total, initial, unit, sys.stderr)
    return tqdm(total=total, initial=initial, unit=unit, dynamic_ncols=True, disable=not enabled)


class Lines:
    """tqdm's ``update`` / ``set_postfix`` / ``write`` / ``close`` as plain
    lines: ``120/200 ep (60 %), 3.1 ep/s, 39 s elapsed, 26 s left, speed=…``."""

    def __init__(self, total: int, initial: int, unit: str, stream: IO[str]) -> None:
        self.total, self.n, self.unit, self.stream = total, initial, unit, stream
        self._start, self._from = time.monotonic(), initial
        self._postfix = ""
        self._next = self._mark_after(initial)

    def _mark_after(self, n: int) -> int:
        step = max(1, self.total // 10)
        return min(self.total, (n // step + 1) * step)

    def update(self, k: int = 1) -> None:
        """``k`` more done; a line when a tenth of the work is passed."""
        self.n += k
        if self.n >= self._next:
            self._line()
            self._next = self._mark_after(self.n)

    def set_postfix(self, **values: Any) -> None:  # noqa: ANN401
        """Figures shown at the end of the next line."""
        self._postfix = ", ".join(f"{k}={v}" for k, v in values.items())

    def write(self, text: str) -> None:
        """A line of its own (a finished run)."""
        print(text, file=self.stream, flush=True)

    def close(self) -> None:
        """Nothing to clear (tqdm's interface)."""

    def __enter__(self) -> Lines:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def _line(self) -> None:
        elapsed = time.monotonic() - self._start
        rate = (self.n - self._from) / elapsed if elapsed > 0 else 0.0
        left = (self.total - self.n) / rate if rate > 0 else float("nan")
        text = (
            f"{self.n}/{self.total} {self.unit} ({100 * self.n / max(self.total, 1):.0f} %), "
            f"{rate:.2f} {self.unit}/s, {elapsed:.0f} s elapsed, {left:.0f} s left"
        )
        self.write(text + (f", {self._postfix}" if self._postfix else ""))
