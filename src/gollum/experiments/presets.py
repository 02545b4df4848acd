"""The paper's four experiments, two sequences of conflicting skills, and the
paper's ablations, as run configurations.

| experiment          | schedule (the paper's Results)               | reward |
|---------------------|-----------------------------------------------|--------|
| flat                | flat floor, 200 episodes                      | speed  |
| slopes              | 0° → 10° → 15° → 25° → 0°, 650 episodes       | cot    |
| slopes-dysfunction  | 0° → 10° → 0° → RF2 frozen → 10° + RF2 → …    | cot    |
| terrains            | flat → mat → sponge → mat → paver → incline → gravel | cot |
| directions          | forward → backward → forward → left → right → backward → forward | speed |
| leg-loss            | intact → middle legs lost → intact → lost     | speed  |
| held-out            | rough paver → thin mat, backward → 15° + RF2  | speed  |
|                     | frozen → middle legs lost, right → paver      |        |

(150 episodes per segment in directions and leg-loss; 110, 120, 90, 110,
110 in ``held-out``, designed after GOLLUM's defaults were chosen and
tuned on nothing: every method meets it untuned.)

Ablations (paper): ``no-neurogenesis`` (one subnetwork forever),
``no-supplementary`` (W_PM never learned), ``naive-init`` (new subnetworks
copy the first one instead of the previously active one); ``paper-growth``
is the paper's growth rule (value AND observation mismatch, at once, always
copying the previously active skill) in place of this project's
(docs/learning.md). The default motor layer (beyond the paper: W_M in the
gait encoding, :mod:`gollum.learning.encoding`, and each skill's τ learned
with σ_τ 0.06 within 0.08–0.5, the defaults search's best,
``benchmarks/tune_continual.py``) has four ablations: ``fixed-tau`` (the
paper's fixed τ), ``joint-encoding`` (one W_M column per joint),
``sided-encoding`` (the gait encoding per side, so left and right may
differ) and ``paper-motor`` (both of the paper's: one column per joint and
τ fixed, the default before the search).
``ewc``, ``packnet`` and ``rehearsal`` are the continual-learning field's
methods on one network in place of neurogenesis
(:mod:`gollum.learning.strategies`); ``no-neurogenesis`` is fine-tuning.
PackNet prunes and freezes W_M entry by entry, which the gait encoding's
shared weights do not allow, and one τ serves every task it packs: it runs
on the paper's motor layer.
"""

from __future__ import annotations

from typing import Any

from gollum.envs import DEFAULT_ROBOT
from gollum.envs.conditions import PRESETS, Schedule
from gollum.learning import profiles
from gollum.learning.config import PAPER_MOTOR, LearnerConfig
from gollum.learning.loop import RunConfig
from gollum.learning.profiles import DEFAULT_PROFILE
from gollum.network import NetworkConfig
from gollum.rewards import RewardName

EXPERIMENTS = (
    "flat",
    "slopes",
    "slopes-dysfunction",
    "terrains",
    "directions",
    "leg-loss",
    "held-out",
)
SPEED_REWARD = ("flat", "directions", "leg-loss", "held-out")
ABLATIONS: dict[str, dict[str, Any]] = {
    "none": {},
    "no-neurogenesis": {"neurogenesis": False},
    "no-supplementary": {"supplementary.on": False},
    "naive-init": {"growth.transfer": "first"},
    "paper-growth": profiles.PAPER_RULE,
    "fixed-tau": {"tau.sigma": 0.0},
    "joint-encoding": {"encoding": "joint"},
    "sided-encoding": {"encoding": "sided"},
    "paper-motor": PAPER_MOTOR,
    "ewc": {"neurogenesis": False, "strategy": "ewc"},
    "packnet": {"neurogenesis": False, "strategy": "packnet", **PAPER_MOTOR},
    "rehearsal": {"neurogenesis": False, "strategy": "rehearsal"},
    "kin-trials": {"kin_trials": True},
    "kin-sharing": {"kin_sharing": True},
    "blend-links": {
        "supplementary": {
            "links": "blend",
            "sigma": 0.1,
            "sigma_min": 0.02,
            "sigma_max": 0.2,
            "lr": 0.3,
            "step_clip": 0.05,
        }
    },
}


def default_config(
    experiment: str,
    ablation: str = "none",
    seed: int = 0,
    episodes: int | None = None,
    learner: LearnerConfig | None = None,
    network: NetworkConfig | None = None,
    record_activity: bool = False,
    scale: float | None = None,
    env_id: str = DEFAULT_ROBOT,
    profile: str = DEFAULT_PROFILE,
) -> RunConfig:
    """The run configuration of ``experiment`` under ``ablation``.

    ``episodes`` cuts the schedule at that episode (changes after it are
    dropped: 20 episodes of ``slopes`` never leave the level floor);
    ``scale`` instead stretches every segment by that factor, keeping every
    condition in order (``scale=0.1``: 65 episodes of ``slopes``, 16 per 0°,
    7 per 10°, …); ``learner`` replaces the default learner constants
    (the ablation and the experiment's reward are applied on top);
    ``record_activity`` keeps every step's layer signals (``gollum activity``);
    ``env_id`` the robot (docs/robots.md); ``profile`` the named profile
    whose learner and network values are the base (:mod:`gollum.learning.profiles`).
    """
    if experiment not in EXPERIMENTS:
        raise ValueError(f"unknown experiment {experiment!r}; choose one of {list(EXPERIMENTS)}")
    if ablation not in ABLATIONS:
        raise ValueError(f"unknown ablation {ablation!r}; choose one of {list(ABLATIONS)}")
    schedule = PRESETS[experiment]
    if scale is not None:
        schedule = schedule.scaled(scale)
    if episodes is not None:
        if episodes < 1:
            raise ValueError(f"episodes must be >= 1, got {episodes}")
        changes = tuple((e, c) for e, c in schedule.changes if e < episodes)
        schedule = Schedule(changes, episodes)
    reward: RewardName = "speed" if experiment in SPEED_REWARD else "cot"
    base_learner, base_network = profiles.profile(profile).configs()
    learner = (learner or base_learner).updated({"reward": reward, **ABLATIONS[ablation]})
    return RunConfig(
        schedule,
        learner,
        network or base_network,
        seed,
        env_id=env_id,
        record_activity=record_activity,
        profile=profile,
    )
