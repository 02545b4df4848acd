"""The methods compared: one registry, a method one entry.

Each :class:`Method` says how to train it on a robot (returning its speed
and power per episode, :class:`Episodes`, and saving the trained controller
in a folder), which file that controller is, how to roll the saved
controller out for the XAI metrics (:mod:`gollum.interpret.controllers`),
its display name, the paper's speed at episode 200 on the flat floor (Fig.
rewardcomparesim), its fair tuning grid (:mod:`gollum.experiments.tuning`)
and its rough CPU cost.

The comparison (:mod:`gollum.experiments.compare`), the tuning, the XAI
comparison, ``gollum interpret`` and the results table all read this
registry; nothing else lists the methods.
"""

from __future__ import annotations

import tempfile
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from gollum.atomic import write_npz
from gollum.envs import DEFAULT_ROBOT
from gollum.interpret.controllers import Rollout, cpg_rbf_rollout, dnn_rollout, gollum_rollout

Grid = dict[str | tuple[str, ...], tuple[Any, ...]]


@dataclass(frozen=True)
class Episodes:
    """One training run, per episode: the mean forward speed (cm/s) and the
    mean power drawn by all motors (W, the env's ``info["power"]``)."""

    speed_cm_s: list[float]
    power_w: list[float]


Train = Callable[[int, int, "Path | None", dict[str, Any], str], Episodes]
"""(seed, episodes, folder to save the controller or None, settings, env id)
→ its :class:`Episodes`; a training that also takes ``log_dir`` writes its
own TensorBoard logs there (:func:`gollum.experiments.compare.train`)."""


@dataclass(frozen=True)
class Method:
    """One method of the comparisons.

    Attributes:
        name: its id (``gollum compare --methods``).
        display: its name in figures and tables.
        controller: the file its trained controller is saved as.
        train: see :data:`Train`; ``settings`` override its defaults.
        rollout: (controller folder, env id) → the XAI rollout.
        grid: the tuning grid, setting → values (a tuple of settings set
            together), the default first.
        paper: the paper's flat-floor speed at episode 200.
        cpu_minutes: rough CPU minutes of a 200-episode run on this
            project's 2-core machine.
    """

    name: str
    display: str
    controller: str
    train: Train
    rollout: Callable[[Path, str], Any]
    grid: Grid
    paper: str
    cpu_minutes: float


def _train_gollum(
    seed: int, episodes: int, save: Path | None, settings: dict[str, Any], env_id: str
) -> Episodes:
    """GOLLUM from scratch; ``settings`` are LearnerConfig fields, plus
    ``network`` (a NetworkConfig; default the paper's, τ 0.18) and
    ``command`` (the commanded direction, default forward)."""
    from gollum.envs.conditions import Condition, Schedule
    from gollum.learning.config import LearnerConfig
    from gollum.learning.loop import RunConfig, run_episode, start
    from gollum.network import NetworkConfig
    from gollum.network import save as save_network

    settings = dict(settings)
    network = settings.pop("network", None) or NetworkConfig()
    schedule = Schedule.constant(Condition(command=settings.pop("command", "forward")), episodes)
    config = RunConfig(
        schedule, LearnerConfig.from_dict(settings), network, seed=seed, env_id=env_id
    )
    with tempfile.TemporaryDirectory() as tmp:
        run = start(config, tmp)
        records = [run_episode(run) for _ in range(episodes)]
        if save is not None:
            save.mkdir(parents=True, exist_ok=True)
            save_network(run.learner.net, save / GOLLUM.controller)
        return Episodes(
            [r["learn/speed_cm_s"] for r in records], [r["learn/power_w"] for r in records]
        )


def _train_cpg_rbf(
    seed: int, episodes: int, save: Path | None, settings: dict[str, Any], env_id: str
) -> Episodes:
    """CPG-RBF + PI^BB; ``settings``: ``sigma0``, ``h``, ``period``."""
    from gollum.baselines.cpg_rbf_pibb import train
    from gollum.envs import make_env

    out = train(make_env(env_id), episodes, seed, **settings)
    if save is not None:
        save.mkdir(parents=True, exist_ok=True)
        c = out["controller"]
        write_npz(save / CPG_RBF.controller, {"weights": c.weights, "period": c.period})
    return Episodes(list(out["speeds"]), list(out["powers"]))


def saved_cpg_rbf(folder: Path) -> tuple[np.ndarray, int]:
    """The weights and CPG period of the CPG-RBF saved in ``folder`` (a file
    from before the period was saved: the comparison's 30 steps)."""
    with np.load(folder / CPG_RBF.controller) as f:
        return f["weights"], int(f["period"]) if "period" in f else 30


def _train_deep(algorithm: str) -> Train:
    def train(
        seed: int,
        episodes: int,
        save: Path | None,
        settings: dict[str, Any],
        env_id: str,
        log_dir: Path | None = None,
    ) -> Episodes:
        from gollum.baselines import deep

        run: Callable[..., tuple[list[float], list[float]]] = getattr(deep, algorithm)
        return Episodes(*run(episodes, seed, save=save, env_id=env_id, log_dir=log_dir, **settings))

    train.__doc__ = f"DNN + {algorithm.upper()} (gollum.baselines.deep.{algorithm})."
    return train


def _rollout_gollum(folder: Path, env_id: str) -> Any:  # noqa: ANN401 - a Rollout
    return gollum_rollout(folder / GOLLUM.controller, env_id=env_id)


def _rollout_cpg_rbf(folder: Path, env_id: str) -> Any:  # noqa: ANN401 - a Rollout
    return cpg_rbf_rollout(*saved_cpg_rbf(folder), env_id=env_id)


def _rollout_deep(algorithm: str) -> Callable[[Path, str], Any]:
    def run(folder: Path, env_id: str) -> Any:  # noqa: ANN401 - a Rollout
        return dnn_rollout(folder, algorithm, env_id=env_id)

    return run


GOLLUM = Method(
    "gollum",
    "GOLLUM",
    "network.npz",
    _train_gollum,
    _rollout_gollum,
    # LearnerConfig: its walking frequency fixed (the paper's τ 0.18) or
    # learned (σ_τ 0.06, docs/learning.md), and its motor encoding, the
    # paper's one column per joint or the gait encoding (the CPG-RBF's
    # tripods, gollum.learning.encoding)
    {"tau.sigma": (0.06, 0.0), "encoding": ("gait", "joint")},
    "≈ 10",
    0.1,
)
CPG_RBF = Method(
    "cpg-rbf",
    "CPG-RBF",
    "cpg_rbf.npz",
    _train_cpg_rbf,
    _rollout_cpg_rbf,
    {"sigma0": (0.02, 0.04), "h": (10.0, 20.0)},  # the published σ₀ and h, and twice each
    "≈ 5",
    0.1,
)
PPO = Method(
    "ppo",
    "DNN+PPO",
    "ppo.pt",
    _train_deep("ppo"),
    _rollout_deep("ppo"),
    {"learning_rate": (3e-4, 1e-3), "log_std_init": (-1.0, -0.5)},
    "≈ 2",
    2.0,
)
DROQ = Method(
    "droq",
    "DNN+DroQ",
    "droq.pt",
    _train_deep("droq"),
    _rollout_deep("droq"),
    # learning rate, and target entropy −|A|/2 and −|A| (MORF: |A| = 18)
    {"learning_rate": (3e-4, 1e-3), "target_entropy": (-9.0, -18.0)},
    "≈ 2",
    45.0,  # 20 critic updates per step: 17–75 CPU minutes as measured (docs/baselines.md)
)
METHODS: dict[str, Method] = {m.name: m for m in (GOLLUM, CPG_RBF, PPO, DROQ)}
REFERENCE = GOLLUM.name
"""The method every other is tested against (``p_vs_gollum``): this project's."""
"""Every method, in the order of tables and figures (fixed colours)."""


def method(name: str) -> Method:
    """The method called ``name``, or a clear error listing them."""
    try:
        return METHODS[name]
    except KeyError:
        raise ValueError(f"unknown method {name!r}; choose from {list(METHODS)}") from None


def rollout(name: str, folder: str | Path, env_id: str = DEFAULT_ROBOT) -> Rollout:
    """The rollout of the controller of the method ``name`` saved in
    ``folder`` by ``gollum compare`` (on the robot ``env_id``)."""
    from gollum.baselines.saved import refuse_pickles

    folder, m = Path(folder), method(name)
    if not (folder / m.controller).exists():
        refuse_pickles(folder)
        raise FileNotFoundError(f"no {m.controller} in {folder} (write it with gollum compare)")
    rollout_of: Rollout = m.rollout(folder, env_id)
    return rollout_of
