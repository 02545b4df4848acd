"""What defines a run: :class:`RunConfig` (the run directory's
``config.json``), the software that shaped its numbers, and how two runs'
settings differ."""

from __future__ import annotations

import functools
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

from gollum.envs import DEFAULT_ROBOT, registered_id
from gollum.envs.conditions import Condition, Schedule
from gollum.learning.config import LearnerConfig, without_idle
from gollum.learning.evaluate import EVALUATION_STEPS
from gollum.learning.profiles import DEFAULT_PROFILE, profile
from gollum.learning.versions import upgraded
from gollum.network import NetworkConfig
from gollum.network.layers import NeuronConstants


@dataclass(frozen=True)
class RunConfig:
    """Everything that defines a run (written to ``config.json``).

    Attributes:
        schedule: the conditions over episodes.
        learner: the learner's constants.
        network: the network's fixed hyper-parameters.
        seed: seed of the env reset and of the exploration noise.
        env_id: a registered Gymnasium env meeting the contract of
            docs/robots.md (``gollum/MORF-v0``, ``gollum/MORF-amputated-v0``,
            ``gollum/Ant-v0``, ``gollum/HalfCheetah-v0``, or one's own).
        record_activity: keep every step's layer signals (FB, I', I, C, B,
            PM, M) in ``activity/episode_NNNNN.npz`` for activity figures.
        evaluation_steps: control steps of each frozen evaluation at the end
            of a segment (:mod:`gollum.learning.evaluate`; 0: none).
        profile: the named profile the learner and network configs were
            built from (:mod:`gollum.learning.profiles`), recorded for the
            reader; the configs themselves are what runs.
    """

    schedule: Schedule
    learner: LearnerConfig = field(default_factory=LearnerConfig)
    network: NetworkConfig = field(default_factory=NetworkConfig)
    seed: int = 0
    env_id: str = DEFAULT_ROBOT
    record_activity: bool = False
    evaluation_steps: int = EVALUATION_STEPS
    profile: str = DEFAULT_PROFILE

    def __post_init__(self) -> None:
        profile(self.profile)  # a clear error for an unknown name
        if self.evaluation_steps < 0:
            raise ValueError(
                f"RunConfig.evaluation_steps must be >= 0, got {self.evaluation_steps}"
            )

    def to_json(self) -> dict[str, Any]:
        """JSON-ready form."""
        return {
            "schedule": {
                "episodes": self.schedule.episodes,
                "changes": [[e, c.to_dict()] for e, c in self.schedule.changes],
            },
            "learner": asdict(self.learner),
            "network": asdict(self.network),
            "seed": self.seed,
            "env_id": self.env_id,
            "record_activity": self.record_activity,
            "evaluation_steps": self.evaluation_steps,
            "profile": self.profile,
            "software": software(),
        }

    @classmethod
    def from_json(cls, d: dict[str, Any]) -> RunConfig:
        """Inverse of :meth:`to_json` (a ``ValueError`` naming what is wrong)."""
        try:
            return cls._from_json(d)
        except (KeyError, TypeError, AttributeError, IndexError) as e:
            what = f"missing {e}" if isinstance(e, KeyError) else str(e)
            raise ValueError(f"not a valid run configuration ({what})") from None

    @classmethod
    def _from_json(cls, d: dict[str, Any]) -> RunConfig:
        changes = tuple(
            (_typed(e, int, "a change's episode"), Condition.from_dict(c))
            for e, c in d["schedule"]["changes"]
        )
        net = dict(d["network"])
        net["constants"] = NeuronConstants(**net["constants"])
        return cls(
            schedule=Schedule(changes, _typed(d["schedule"]["episodes"], int, "episodes")),
            learner=LearnerConfig.from_dict(upgraded(d["learner"])),  # a file of any version
            network=NetworkConfig(**net),
            seed=_typed(d["seed"], int, "seed"),
            env_id=registered_id(str(d["env_id"]), "config.json"),
            record_activity=_typed(d.get("record_activity", False), bool, "record_activity"),
            evaluation_steps=_typed(d.get("evaluation_steps", 0), int, "evaluation_steps"),
            profile=str(d.get("profile", DEFAULT_PROFILE)),
        )


def _typed(value: Any, kind: type, name: str) -> Any:  # noqa: ANN401 - a JSON value
    """``value`` if it is a ``kind`` (a bool is no int, a string no bool:
    ``"no"`` must not read as true); a ``TypeError`` naming ``name`` else."""
    if isinstance(value, kind) and (kind is bool or not isinstance(value, bool)):
        return value
    raise TypeError(f"{name} must be {kind.__name__}, got {value!r}")


SHAPING = ("mujoco", "gymnasium", "numpy", "scipy")
"""The libraries whose versions shape a run's numbers (the physics, the
env wrappers, the numerics), recorded beside gollum's own."""


@functools.cache
def software() -> dict[str, str]:
    """The package version, the versions of :data:`SHAPING` and, in a git
    checkout, its commit (recorded in ``config.json``; not read back: a
    config of another version still runs)."""
    import subprocess
    from importlib import metadata

    from gollum.version import __version__

    out = {"gollum": __version__}
    out |= {name: metadata.version(name) for name in SHAPING}
    try:
        commit = subprocess.run(
            ["git", "rev-parse", "HEAD"],
            cwd=Path(__file__).parent,
            capture_output=True,
            text=True,
            timeout=5,
        )
        if commit.returncode == 0:
            out["git_commit"] = commit.stdout.strip()
    except (OSError, subprocess.TimeoutExpired):
        pass
    return out


def settings(config: RunConfig | dict[str, Any]) -> dict[str, Any]:
    """What defines the run in ``config`` (or its JSON, of any version): its
    JSON without the software versions, which may differ between the start
    and a resume, with the learner's config as this version writes it and
    without its fields that change nothing in the run
    (:func:`gollum.learning.config.without_idle`)."""
    d = config.to_json() if isinstance(config, RunConfig) else config
    learner = without_idle(asdict(LearnerConfig.from_dict(upgraded(d["learner"]))))
    return {k: v for k, v in d.items() if k != "software"} | {"learner": learner}


def differences(a: RunConfig | dict[str, Any], b: RunConfig | dict[str, Any]) -> list[str]:
    """The settings (dotted names, ``learner.tau.sigma``) that differ between
    two run configurations (or their :func:`settings`)."""

    def flat(d: Any, prefix: str = "") -> dict[str, Any]:  # noqa: ANN401 - a JSON value
        if isinstance(d, dict):
            return {k: v for key, x in d.items() for k, v in flat(x, f"{prefix}{key}.").items()}
        return {prefix[:-1]: d}

    fa, fb = (flat(settings(x)) for x in (a, b))
    return sorted(k for k in fa.keys() | fb.keys() if fa.get(k) != fb.get(k))
