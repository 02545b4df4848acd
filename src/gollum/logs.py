"""Records where researchers look: TensorBoard (``--tensorboard DIR``) and
Weights & Biases (``--wandb PROJECT``).

Every numeric field of an episode's record becomes a scalar at step =
episode (a list field, such as ``contrib/primary``, one scalar per entry:
``contrib/primary/0``, …); text fields (the condition, the growth event)
stay in ``records.csv``. TensorBoard: one event file per run in
``DIR/<run name>/`` (SB3's convention), through tensorboardX (the
``tensorboard`` extra; no torch needed), with the run's configuration as
TensorBoard hyper-parameters (every setting a column of the HPARAMS tab).
Weights & Biases: one run per run directory, named after it, its files in
``<run dir>/wandb/``, offline unless ``WANDB_MODE`` says otherwise (``wandb
sync`` uploads it later; the ``wandb`` extra).
"""

from __future__ import annotations

import os
from collections.abc import Callable
from dataclasses import dataclass
from numbers import Real
from pathlib import Path
from typing import Any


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


def _require(module: str, extra: str) -> Any:  # noqa: ANN401 - a module
    import importlib

    try:
        return importlib.import_module(module)
    except ImportError:
        raise RuntimeError(
            f"--{extra} needs the {extra} extra: pip install 'gollum-locomotion[{extra}]'"
        ) from None


def hyperparameters(config: dict[str, Any]) -> dict[str, bool | str | float | int]:
    """A run's configuration (its config.json) flattened to the dotted
    names and plain values TensorBoard's hyper-parameters take."""
    out: dict[str, bool | str | float | int] = {}
    for key, value in config.items():
        if key == "software":
            continue
        if isinstance(value, dict):
            out.update({f"{key}.{k}": v for k, v in hyperparameters(value).items()})
        elif isinstance(value, bool | str | int | float):
            out[key] = value
        else:  # the schedule's changes, a list
            out[key] = str(value)
    return out


class TensorBoard:
    """Write each record passed to it (an ``on_record`` callback), after the
    run's configuration as hyper-parameters."""

    def __init__(self, log_dir: str | Path, config: dict[str, Any] | None = None) -> None:
        tbx = _require("tensorboardX", "tensorboard")
        self.writer = tbx.SummaryWriter(str(log_dir))
        if config:
            from tensorboardX.summary import hparams

            file_writer = self.writer._get_file_writer()
            for summary in hparams(hyperparameters(config), {"learn/speed_cm_s": 0.0}):
                file_writer.add_summary(summary)

    def __call__(self, record: dict[str, Any]) -> None:
        step = int(record["episode"])
        for key, value in scalars(record):
            self.writer.add_scalar(key, value, step)
        self.writer.flush()

    def close(self) -> None:
        """Flush and close the event file."""
        self.writer.close()


class Wandb:
    """Log each record passed to it to a Weights & Biases run."""

    def __init__(self, project: str, run_dir: Path) -> None:
        wandb = _require("wandb", "wandb")
        self.run = wandb.init(
            project=project,
            name=run_dir.name,
            dir=str(run_dir),
            mode=os.environ.get("WANDB_MODE", "offline"),
        )

    def __call__(self, record: dict[str, Any]) -> None:
        self.run.log(dict(scalars(record)), step=int(record["episode"]))

    def close(self) -> None:
        """Finish the run (its files are complete)."""
        self.run.finish()


@dataclass(frozen=True)
class Logs:
    """Where a run's records go besides ``records.csv``.

    Attributes:
        tensorboard: a folder for TensorBoard event files, or None.
        wandb: a Weights & Biases project, or None.
    """

    tensorboard: str | None = None
    wandb: str | None = None

    def open(self, run_dir: Path, config: dict[str, Any] | None = None) -> Sinks:
        """The sinks of one run of ``config`` (its config.json; call with each
        record, close at the end)."""
        sinks: list[Any] = []
        if self.tensorboard:
            sinks.append(TensorBoard(Path(self.tensorboard) / run_dir.resolve().name, config))
        if self.wandb:
            run_dir.mkdir(parents=True, exist_ok=True)
            sinks.append(Wandb(self.wandb, run_dir))
        return Sinks(sinks)


NO_LOGS = Logs()
"""Records in ``records.csv`` only."""


@dataclass
class Sinks:
    """Several record callbacks as one."""

    sinks: list[Callable[[dict[str, Any]], None]]

    def __call__(self, record: dict[str, Any]) -> None:
        for sink in self.sinks:
            sink(record)

    def close(self) -> None:
        for sink in self.sinks:
            sink.close()  # type: ignore[attr-defined]
