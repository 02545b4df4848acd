"""Damaged demonstrations, results files and settings, drawn at random."""

from __future__ import annotations

import json
from collections.abc import Callable
from dataclasses import fields
from pathlib import Path
from typing import Any

import numpy as np

from gollum.attacks.files import results_of
from gollum.attacks.tally import Tally
from gollum.demonstration import DemonstrationFileError, load, save
from gollum.demonstration.demonstration import Demonstration
from gollum.envs import DEFAULT_ROBOT
from gollum.experiments.compare import previous_runs
from gollum.experiments.tuning import chosen_settings, load_search
from gollum.faults import mutate, random_damage
from gollum.learning.config import LARGEST, LearnerConfig, leaves
from gollum.learning.profiles import profile
from gollum.network import NetworkConfig


def _fuzz(
    work: Path, cases: int, files: dict[str, bytes], read: Callable[[Path], Any], seed: int
) -> Tally:
    """Each of ``files`` damaged ``cases`` times and read by ``read``: a case
    gets through when reading raises anything but one ``ValueError`` line
    naming the file."""
    rng = np.random.default_rng(seed)
    tally = Tally()
    work.mkdir(parents=True, exist_ok=True)
    for name, data in files.items():
        path = work / name
        for _ in range(cases):
            how = random_damage(rng)
            path.write_bytes(mutate(data, *how))
            try:
                read(path)
                bad = ""
            except ValueError as e:
                bad = "" if str(path) in str(e) and "\n" not in str(e) else f"unclear: {e}"
            except Exception as e:  # noqa: BLE001 - anything else is what the fuzz looks for
                bad = f"{type(e).__name__}: {e}"
            tally.add(bool(bad), f"{name} {how[:3]}: {bad}")
    return tally


def demonstration_fuzz(work: Path, cases: int) -> Tally:
    """Damaged demonstration files (.csv and .npz) loaded."""
    t = np.arange(0.0, 2.0, 0.05)
    demo = Demonstration(t, np.sin(t)[:, None] * [1.0, 0.5], ("LF_TC", "LF_CF"),
                         env_id=DEFAULT_ROBOT)  # fmt: skip
    files = {n: save(demo, work / "clean" / n).read_bytes() for n in ("demo.csv", "demo.npz")}

    def read(path: Path) -> None:
        try:
            load(path)
        except DemonstrationFileError:
            raise
        except ValueError as e:  # a loaded demonstration refused: must name the file too
            raise ValueError(str(e) if str(path) in str(e) else f"{path}: {e}") from None

    return _fuzz(work / "damaged", cases, files, read, seed=1)


def results_fuzz(work: Path, cases: int) -> Tally:
    """Damaged comparison and search files read as a comparison or search
    of their budget would read them."""
    comparison, search = results_of(3)
    files = {
        "compare.json": json.dumps(comparison).encode(),
        "tune.json": json.dumps(search).encode(),
    }

    def read(path: Path) -> None:
        if path.name == "compare.json":
            previous_runs(path, 3, DEFAULT_ROBOT)
        else:
            load_search(path, 3, DEFAULT_ROBOT)
            chosen_settings(path)

    return _fuzz(work, cases, files, read, seed=2)


NASTY: tuple[Any, ...] = (
    float("nan"), float("inf"), -float("inf"), 1e300, -1e300, 1e7, -1, 0, 0.0, 2.5, "abc", "",
    "no", True, None, [1], {"a": 1},
)  # fmt: skip
"""Values a hand-edited or crafted setting may hold."""


def settings_fuzz(work: Path, cases: int) -> Tally:
    """Random settings (a field of LearnerConfig or NetworkConfig, a value of
    :data:`NASTY` or a random number) given to a profile: a case gets through
    when it raises anything but a ``ValueError`` naming the field, or is
    taken with a non-finite or oversized number or a value of another type."""
    rng = np.random.default_rng(3)
    learner = dict(leaves(LearnerConfig()))  # dotted names: growth.patience
    network = {f.name: f.default for f in fields(NetworkConfig) if f.name != "constants"}
    keys = [*learner, *network]
    tally = Tally()
    for _ in range(cases):
        key = str(rng.choice(keys))
        value = NASTY[int(rng.integers(len(NASTY)))] if rng.random() < 0.7 else _number(rng)
        on_learner = key in learner
        try:
            lc, nc = profile("gollum").configs(
                {key: value} if on_learner else {}, {} if on_learner else {key: value}
            )
            taken = dict(leaves(lc))[key] if on_learner else getattr(nc, key)
            default = (learner if on_learner else network)[key]
            bad = "" if _sane(taken, default) else f"taken: {taken!r}"
        except ValueError as e:
            bad = "" if key in str(e) else f"unclear: {e}"
        except Exception as e:  # noqa: BLE001 - anything else is what the fuzz looks for
            bad = f"{type(e).__name__}: {e}"
        tally.add(bool(bad), f"{key}={value!r}: {bad}")
    return tally


def _number(rng: np.random.Generator) -> float | int:
    x = float(rng.normal() * 10.0 ** rng.integers(-3, 9))
    return int(x) if rng.random() < 0.3 else x


def _sane(value: Any, default: Any) -> bool:  # noqa: ANN401 - a setting's value
    """A taken setting: the type of its default (an int where a float is),
    finite and at most :data:`LARGEST` in size."""
    if isinstance(default, bool) or not isinstance(default, int | float):
        return type(value) is type(default)
    if isinstance(value, bool) or not isinstance(value, int | float):
        return False
    return bool(np.isfinite(value)) and abs(value) <= LARGEST
