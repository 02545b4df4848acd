"""A run's checkpoint: its whole state as named arrays, written atomically,
from a background thread while the next episode runs (:mod:`gollum.learning.loop`)."""

from __future__ import annotations

import json
import threading
import time
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from gollum.atomic import write_npz
from gollum.learning.run_config import settings
from gollum.network.io import network_arrays
from gollum.runs import CHECKPOINT, check_finite, write_checkpoint

if TYPE_CHECKING:
    from gollum.learning.loop import Run


def checkpoint_arrays(run: Run) -> dict[str, np.ndarray]:
    """The run's whole state as named arrays, copied (a snapshot the run
    can go on from while it is written)."""
    arrays: dict[str, Any] = {f"net/{k}": v for k, v in network_arrays(run.learner.net).items()}
    arrays.update({f"learner/{k}": v for k, v in run.learner.state_arrays().items()})
    state = run.env.get_state()  # arrays and JSON-able values (docs/robots.md)
    arrays.update({f"env/{k}": v for k, v in state.items() if isinstance(v, np.ndarray)})
    meta = {k: v for k, v in state.items() if not isinstance(v, np.ndarray)}
    arrays["env/meta"] = np.array(json.dumps(meta))
    arrays["obs"] = run.obs
    arrays["config"] = np.array(json.dumps(settings(run.config)))
    return {k: np.array(v, copy=True) for k, v in arrays.items()}


def checkpoint(run: Run) -> Path:
    """Atomically write the run's whole state to ``checkpoint.npz``."""
    return write_checkpoint(run.directory, checkpoint_arrays(run))


WRITE_DELAY = 0.015
"""Seconds a checkpoint write waits, so that the next control step (on a
robot: within a few ms of the sensor reading) does not compete with it for
the interpreter."""


class CheckpointWriter:
    """Writes each episode's checkpoint from a background thread, one at a
    time, so the next episode does not wait for the disk (the fsync of an
    atomic write: 8–15 ms here, a third of a 50 ms control step on a robot).

    The snapshot is taken and checked for non-finite numbers at once (the
    error is the caller's, as before); only the file is written later.
    :meth:`join` waits for it and re-raises what the write raised. A kill
    while it writes leaves the previous checkpoint, and resuming from it
    drops the records after it (:func:`gollum.runs.keep_records`) and
    repeats the episode, bit for bit."""

    def __init__(self) -> None:
        self._thread: threading.Thread | None = None
        self._error: BaseException | None = None

    def submit(self, run: Run) -> None:
        """Write ``run``'s checkpoint (after the previous one is written)."""
        arrays = checkpoint_arrays(run)
        check_finite(run.directory, arrays)
        self.join()
        thread = threading.Thread(target=self._write, args=(run.directory, arrays))
        thread.start()  # kept only once started: a Ctrl-C in between must not leave one to join
        self._thread = thread

    def _write(self, directory: Path, arrays: dict[str, np.ndarray]) -> None:
        try:
            time.sleep(WRITE_DELAY)  # the next control step first
            write_npz(directory / CHECKPOINT, arrays)  # checked by submit()
        except BaseException as e:  # noqa: BLE001 - handed to the caller by join()
            self._error = e

    def join(self) -> None:
        """Wait for the write in flight; raise its error, if any."""
        if self._thread is not None:
            self._thread.join()
            self._thread = None
        error, self._error = self._error, None
        if error is not None:
            raise error
