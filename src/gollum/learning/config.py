"""Every constant of the learner in one frozen dataclass (paper §Dual Layer Learning)."""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, fields
from typing import Any

from gollum.learning.strategies import STRATEGIES
from gollum.learning.versions import current
from gollum.rewards import REWARDS, ReturnMode, RewardName

LARGEST = 1e6
"""No setting is larger in size: a rate, bound or count of 1e300 is a typo,
and would overflow the update or never end the episode."""
PAPER_GROWTH: dict[str, Any] = {"growth": "paper", "growth_patience": 1}
"""The growth constants of the paper."""
PAPER_MOTOR: dict[str, Any] = {"encoding": "joint", "tau_sigma": 0.0}
"""The paper's motor layer: one W_M column per joint, τ fixed."""
ENCODINGS = ("joint", "gait", "sided")
"""The motor encodings of W_M (:attr:`LearnerConfig.encoding`)."""
LINKS = ("weights", "blend")
"""How W_PM's cross links are learned (:attr:`LearnerConfig.supplementary_links`)."""


@dataclass(frozen=True)
class LearnerConfig:
    """Dual learning, critics and neurogenesis (paper §Dual Layer Learning,
    §Neurogenesis; defaults from the authors' code where the paper is silent).

    Attributes:
        steps_per_episode: control steps per episode (paper: 30 at 20 Hz).
        replay: N, episodes kept and replayed by every update.
        reward: ``speed`` (r = v), ``cot`` (inverse cost of transport with the
            robot's standby draw) or ``paper-cot`` (the paper's, the motors alone).
        return_mode: ``mean_to_end`` (authors' code) or ``horizon`` (paper).
        horizon: H of the paper's return.
        cut: last steps of an episode left out (returns cut short).
        primary_lr: lr of W_M; effective step η = lr · step_scale.
        primary_sigma: initial σ of W_M exploration (the authors' code: 0.03 in
            [0.001, 0.05]; 0.08 measured faster on flat and slopes,
            docs/learning.md).
        primary_sigma_min: lower bound of that σ.
        primary_sigma_max: upper bound of that σ.
        supplementary_lr: lr of the cross-subnetwork W_PM entries (authors'
            code 0.05 with σ 0.001: every step then sat at its clip, a random
            walk; 0.002 with σ 0.02 beats no supplementary learning on a
            task that needs W_PM, docs/learning.md).
        supplementary_sigma: initial σ of W_PM exploration (authors' code
            0.001 in [0.0001, 0.005]).
        supplementary_sigma_min: lower bound of that σ.
        supplementary_sigma_max: upper bound of that σ.
        step_scale: η = lr · step_scale on the sum of Eq. (rpg).
        sigma_step_scale: σ step = lr · sigma_step_scale on Eq. (rpg_sigma).
        step_clip: each primary parameter step is clipped to ±step_clip.
        supplementary_step_clip: each supplementary step is clipped to this
            (authors' code: 0.1; here one initial σ).
        negative_advantage_scale: negative advantages are multiplied by this.
        advantage_clip: advantages are clipped to ±this.
        mask_epsilon: ε of the primary mask 𝓜 (bases above it are active).
        value_lr: gradient-descent lr of W_V (MSE to R).
        value_iterations: iterations of that fit per episode.
        bound_lr: lr of W_Vd and W_Od (toward the largest deviation); the
            paper says slow (authors' code 1: the bounds then shrink within
            ≈ 5 episodes and the first noisy episodes trigger growth).
        observation_lr: lr of W_O (MSE to FB).
        mismatch_floor: floor of the mismatch thresholds (the authors' code: 0.01).
        neurogenesis: grow new subnetworks (ablation: False).
        growth: when to grow. ``paper``: the value AND the observation
            mismatch (paper §Neurogenesis); ``novelty``: the observation
            mismatches and the feedback is outside every subnetwork's
            template band (no skill has met it), whatever the value says
            (docs/learning.md: a weak skill's value never mismatches, so the
            paper's rule lets it be retrained on a conflicting condition).
        growth_patience: requests for the same novel feedback that must be
            made before a subnetwork grows (1: the paper, at once; 2: a
            one-episode excursion or transient grows nothing).
        growth_memory: episodes a request for growth is remembered: the
            next request for the same novelty must come within this many
            episodes to count toward ``growth_patience`` (episodes served by
            a known skill in between do not reset it).
        template_anchor: episodes a skill is selected in before its
            template and band are anchored (:mod:`gollum.learning.anchors`:
            afterwards its template stays within the anchored band, so a
            gradual change grows new skills instead of dragging one skill's
            template along; 0: no anchor, the paper).
        supplementary: learn the cross-subnetwork W_PM (ablation: False).
        supplementary_links: ``weights`` (the paper: every cross entry of
            W_PM learned on its own) or ``blend`` (beyond the paper: one α
            per pair of kin, the block α I, so the motor output blends
            the two skills' patterns; :mod:`gollum.learning.links`).
        transfer: ``previous`` (copy the previously active subnetwork, direct
            transfer), ``first`` (naive initialisation: copy subnetwork 0) or
            ``helpful`` (copy the previously active one if it still earned a
            positive reward on the episode that asked for growth, else start
            blank: a gait walking the wrong way is a worse start than standing).
        max_subnetworks: growth stops here.
        tau_sigma: σ of each subnetwork's τ exploration, hence of its walking
            frequency (beyond the paper; 0: τ fixed, the paper's; 0.06 and
            the gait encoding: the best trial of the defaults search over
            the five continual sequences and the flat floor,
            benchmarks/tune_continual.py). Learned by
            the rule of Eq. (rpg) with |∇| = 1 on the steps the subnetwork
            owns (:class:`gollum.learning.tau.Timing`); σ starts here (its upper
            bound).
        tau_sigma_min: lower bound of that σ.
        tau_lr: lr of τ; effective step η = lr · tau_sigma², each clipped to
            ±tau_sigma / 2.
        tau_min: the slowest τ (0.08: a 35-step, 0.56 Hz gait cycle at 20 Hz).
        tau_max: the fastest τ (0.5: a 13.6-step, 1.47 Hz cycle, the end of
            the range over which the ring's timing is measured,
            :func:`gollum.network.timing.cycle_steps`). A robot whose joints
            cannot follow that fast declares its ``shortest_cycle`` (control
            steps) and τ stays at that cycle's, lower (MORF: 13.0 steps, its
            XM430s' no-load speed; a Gymnasium body: its PD law's bandwidth;
            :class:`gollum.learning.tau.Timing`).
        encoding: ``joint`` (the paper: one W_M column per joint, learned
            entry by entry) or ``gait`` (the default, beyond the paper: the joints of a
            type share one column per ring, the second leg group of the
            robot's ``gait`` half a cycle late, as the CPG-RBF's indirect
            encoding; one column per joint on a robot without a ``gait``;
            :mod:`gollum.learning.encoding`). A leg group spans both
            sides, so the gait encoding moves left and right alike: it
            walks forward and backward but cannot turn on the spot.
            ``sided``: the gait encoding per side (the robot's ``sides``),
            so left and right legs may differ.
        strategy: the continual-learning field's method on one network in
            place of neurogenesis (:mod:`gollum.learning.strategies`):
            ``none`` (GOLLUM's own, or fine-tuning without neurogenesis),
            ``ewc``, ``packnet`` or ``rehearsal``; the last three need
            ``neurogenesis=False``.
        ewc_lambda: λ of EWC's penalty (its Fisher scaled to mean 1; 0.001
            chosen by benchmarks/tune_continual.py among 0.001, 0.01, 0.1
            and 1, under the paper's motor layer and again under the
            default one, with τ held).
        rehearsal_memory: episodes the rehearsal's reservoir keeps.
        rehearsal_samples: of them, rehearsed by each update.
        rehearsal_cloning: β of the rehearsal's behaviour cloning (0: none;
            0.003 chosen by benchmarks/tune_continual.py among 0, 0.0003,
            0.001 and 0.003 on the five continual sequences, under the
            default motor layer and the standby-counting reward).
        packnet_retrain: share of a task's first segment PackNet retrains
            its kept weights after pruning (the segment's last episodes).
        kin_trials: a skill the I layer hands the robot to walks one
            episode with each other skill's motor weights and τ and adopts
            the best if it beats its own (beyond the paper,
            :mod:`gollum.learning.trials`; off by default until the league
            measures it).
        trial_margin: the share of its own mean reward by which another
            skill's weights must beat it to be adopted.
        trial_every: episodes between two trials of one skill.
        kin_sharing: a skill grown for a condition its source's gait still
            walks shares its motor weights and τ with that source's family
            after every update (beyond the paper,
            :mod:`gollum.learning.kinship`; off by default until the league
            measures it).
        kin_share: the share of the source's mean reward on its own
            condition that the growing episode must still earn for the new
            skill to join the source's family (read by kin sharing and by
            blend links).
    """

    steps_per_episode: int = 30
    replay: int = 8
    reward: RewardName = "speed"
    return_mode: ReturnMode = "mean_to_end"
    horizon: int = 14
    cut: int = 5
    primary_lr: float = 0.5
    primary_sigma: float = 0.08
    primary_sigma_min: float = 0.001
    primary_sigma_max: float = 0.08
    supplementary_lr: float = 0.002
    supplementary_sigma: float = 0.02
    supplementary_sigma_min: float = 0.005
    supplementary_sigma_max: float = 0.05
    step_scale: float = 6e-5
    sigma_step_scale: float = 1e-6
    step_clip: float = 0.1
    supplementary_step_clip: float = 0.02
    negative_advantage_scale: float = 1.0
    advantage_clip: float = 3.0
    mask_epsilon: float = 0.02
    value_lr: float = 2.0
    value_iterations: int = 5
    bound_lr: float = 0.1
    observation_lr: float = 1.0
    mismatch_floor: float = 0.01
    neurogenesis: bool = True
    growth: str = "novelty"
    growth_patience: int = 2
    growth_memory: int = 8
    template_anchor: int = 30
    supplementary: bool = True
    supplementary_links: str = "weights"
    transfer: str = "helpful"
    max_subnetworks: int = 64
    tau_sigma: float = 0.06
    tau_sigma_min: float = 0.005
    tau_lr: float = 0.1
    tau_min: float = 0.08
    tau_max: float = 0.5
    encoding: str = "gait"
    strategy: str = "none"
    ewc_lambda: float = 0.001
    rehearsal_memory: int = 64
    rehearsal_samples: int = 8
    rehearsal_cloning: float = 0.003
    packnet_retrain: float = 0.2
    kin_trials: bool = False
    trial_margin: float = 0.05
    trial_every: int = 30
    kin_sharing: bool = False
    kin_share: float = 0.5

    def __post_init__(self) -> None:
        for f in fields(self):
            value = getattr(self, f.name)
            if isinstance(value, float) and not math.isfinite(value):
                raise ValueError(f"LearnerConfig.{f.name} must be finite, got {value}")
            if isinstance(value, int | float) and abs(value) > LARGEST:
                raise ValueError(
                    f"LearnerConfig.{f.name} must be at most {LARGEST:g} in size, got {value}"
                )
        for name in ("mask_epsilon", "mismatch_floor"):
            if not 0 <= getattr(self, name) < 1:
                raise ValueError(
                    f"LearnerConfig.{name} must be in [0, 1), got {getattr(self, name)}"
                )
        positive = (
            "steps_per_episode replay horizon primary_lr primary_sigma supplementary_lr "
            "supplementary_sigma step_scale sigma_step_scale step_clip supplementary_step_clip "
            "advantage_clip "
            "value_lr value_iterations bound_lr observation_lr max_subnetworks growth_patience "
            "growth_memory ewc_lambda rehearsal_memory rehearsal_samples trial_every"
        ).split()
        for name in positive:
            if not getattr(self, name) > 0:
                raise ValueError(f"LearnerConfig.{name} must be > 0, got {getattr(self, name)}")
        for prefix in ("primary", "supplementary"):
            lo, s0, hi = (getattr(self, f"{prefix}_sigma{x}") for x in ("_min", "", "_max"))
            if not 0 < lo <= s0 <= hi:
                raise ValueError(
                    f"LearnerConfig.{prefix}_sigma_min, {prefix}_sigma and {prefix}_sigma_max "
                    f"must satisfy 0 < min <= sigma <= max, got {lo}, {s0}, {hi}"
                )
        if self.tau_sigma < 0 or (self.tau_sigma and not 0 < self.tau_sigma_min <= self.tau_sigma):
            raise ValueError(
                "LearnerConfig.tau_sigma must be 0 (τ fixed) or >= tau_sigma_min > 0, "
                f"got {self.tau_sigma}, {self.tau_sigma_min}"
            )
        if not (0 < self.tau_min < self.tau_max < 1 and self.tau_lr > 0):
            raise ValueError("LearnerConfig needs 0 < tau_min < tau_max < 1 and tau_lr > 0")
        if not 0 <= self.cut < self.steps_per_episode:
            raise ValueError("LearnerConfig.cut must be in [0, steps_per_episode)")
        if self.return_mode == "horizon" and self.horizon >= self.steps_per_episode:
            raise ValueError("LearnerConfig.horizon must be below steps_per_episode")
        if self.return_mode not in ("horizon", "mean_to_end"):
            raise ValueError(f"LearnerConfig.return_mode unknown: {self.return_mode!r}")
        if self.reward not in REWARDS:
            raise ValueError(
                f"LearnerConfig.reward must be one of {sorted(REWARDS)}, got {self.reward!r}"
            )
        if self.growth not in ("paper", "novelty"):
            raise ValueError(
                f"LearnerConfig.growth must be 'paper' or 'novelty', got {self.growth!r}"
            )
        if self.transfer not in ("previous", "first", "helpful"):
            raise ValueError(
                "LearnerConfig.transfer must be 'previous', 'first' or 'helpful', "
                f"got {self.transfer!r}"
            )
        if self.supplementary_links not in LINKS:
            raise ValueError(
                f"LearnerConfig.supplementary_links must be one of {LINKS}, "
                f"got {self.supplementary_links!r}"
            )
        if self.encoding not in ENCODINGS:
            names = ", ".join(repr(e) for e in ENCODINGS[:-1]) + f" or {ENCODINGS[-1]!r}"
            raise ValueError(f"LearnerConfig.encoding must be {names}, got {self.encoding!r}")
        self._check_strategy()
        if not 0 <= self.packnet_retrain < 1:
            raise ValueError("LearnerConfig.packnet_retrain must be in [0, 1)")
        if self.rehearsal_cloning < 0:
            raise ValueError("LearnerConfig.rehearsal_cloning must be >= 0 (0: no cloning)")
        if self.template_anchor < 0:
            raise ValueError("LearnerConfig.template_anchor must be >= 0 (0: no anchor)")
        if self.trial_margin < 0:
            raise ValueError("LearnerConfig.trial_margin must be >= 0")
        if self.kin_trials and not self.neurogenesis:
            raise ValueError("LearnerConfig.kin_trials needs neurogenesis (skills to try)")
        if self.kin_sharing and not self.neurogenesis:
            raise ValueError("LearnerConfig.kin_sharing needs neurogenesis (skills to share)")
        if not 0 < self.kin_share <= 1:
            raise ValueError(f"LearnerConfig.kin_share must be in (0, 1], got {self.kin_share}")
        if not 0 <= self.negative_advantage_scale <= 1:
            raise ValueError("LearnerConfig.negative_advantage_scale must be in [0, 1]")

    def _check_strategy(self) -> None:
        if self.strategy not in STRATEGIES:
            raise ValueError(
                f"LearnerConfig.strategy must be one of {list(STRATEGIES)}, got {self.strategy!r}"
            )
        if self.strategy != "none" and self.neurogenesis:
            raise ValueError(
                f"LearnerConfig.strategy={self.strategy!r} runs on one network: "
                "set neurogenesis=False"
            )
        if self.strategy == "packnet" and self.encoding != "joint":
            raise ValueError(
                "LearnerConfig.strategy='packnet' packs W_M entry by entry: use encoding='joint'"
            )

    @classmethod
    def from_dict(cls, values: dict[str, Any]) -> LearnerConfig:
        """Build from a mapping; unknown keys are a clear error, and so is a
        retired field at any value but the one it keeps
        (:data:`gollum.learning.versions.RETIRED`)."""
        values = current(values)  # a retired field is dropped, or an error
        defaults = {f.name: f.default for f in fields(cls)}
        unknown = sorted(set(values) - set(defaults))
        if unknown:
            raise ValueError(f"unknown LearnerConfig field(s): {', '.join(unknown)}")
        for name, value in values.items():
            kind = type(defaults[name])
            ok = isinstance(value, kind) and not (kind is not bool and isinstance(value, bool))
            if kind is float and isinstance(value, int) and not isinstance(value, bool):
                ok = True
            if not ok:
                raise ValueError(f"LearnerConfig.{name} must be {kind.__name__}, got {value!r}")
        return cls(**values)


def _on(name: str, default: Any = False) -> Callable[[dict[str, Any]], bool]:
    return lambda values: values.get(name, default) != default


SWITCHED: dict[str, Callable[[dict[str, Any]], bool]] = {
    **dict.fromkeys(("kin_trials", "trial_margin", "trial_every"), _on("kin_trials")),
    "kin_sharing": _on("kin_sharing"),
    "kin_share": lambda v: _on("kin_sharing")(v) or _on("supplementary_links", "weights")(v),
    "supplementary_links": _on("supplementary_links", "weights"),
}
"""Fields that mean nothing, or what every run did before they existed,
unless the mechanism that reads them is on (the test, on a config's mapping)."""


def idle_fields(values: dict[str, Any]) -> set[str]:
    """The fields of a learner config's mapping that change nothing in its
    run: the constants of the continual-learning strategies it does not use
    (:attr:`gollum.learning.strategies.Strategy.constants`: EWC's λ does not
    change a GOLLUM run) and those of a mechanism that is off
    (:data:`SWITCHED`). Left out of a run's settings
    (:func:`gollum.learning.run_config.settings`), so runs of versions
    before such a field keep their settings and resume."""
    used = values.get("strategy", "none")
    idle = {n for name, s in STRATEGIES.items() if name != used for n in s.constants}
    return idle | {name for name, read in SWITCHED.items() if not read(values)}
