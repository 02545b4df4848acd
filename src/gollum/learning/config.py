"""Every constant of the learner (paper §Dual Layer Learning, §Neurogenesis):
one frozen dataclass, :class:`LearnerConfig`, with a nested group for each
optimiser and one for growth. Each field's meaning is written beside it;
where a default was measured, docs/learning.md gives the measurement.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterator
from dataclasses import dataclass, fields, is_dataclass, replace
from typing import Any

from gollum.learning.strategies import STRATEGIES
from gollum.learning.versions import RENAMED, current
from gollum.rewards import REWARDS, ReturnMode, RewardName

LARGEST = 1e6
"""No setting is larger in size: a rate, bound or count of 1e300 is a typo,
and would overflow the update or never end the episode."""
PAPER_GROWTH: dict[str, Any] = {"growth.rule": "paper", "growth.patience": 1}
"""The growth constants of the paper."""
PAPER_MOTOR: dict[str, Any] = {"encoding": "joint", "tau.sigma": 0.0}
"""The paper's motor layer: one W_M column per joint, τ fixed."""
ENCODINGS = ("joint", "gait", "sided")
"""The motor encodings of W_M (:attr:`LearnerConfig.encoding`)."""
LINKS = ("weights", "blend")
"""How W_PM's cross links are learned (:attr:`Supplementary.links`)."""
RULES = ("paper", "novelty")
"""When to grow (:attr:`Growth.rule`)."""
TRANSFERS = ("previous", "first", "helpful")
"""What a new subnetwork copies (:attr:`Growth.transfer`)."""


@dataclass(frozen=True)
class Search:
    """One PGPE learner, Eqs. (rpg) and (rpg_sigma) (:class:`gollum.learning.pgpe.PGPE`):
    W_M's (:attr:`LearnerConfig.primary`) and W_PM's (:attr:`LearnerConfig.supplementary`)."""

    lr: float
    """Its lr; the effective step is η = lr · :attr:`LearnerConfig.step_scale`."""
    sigma: float
    """The initial σ of its exploration (one draw ε ~ N(0, σ²) per episode)."""
    sigma_min: float
    """The lower bound of σ."""
    sigma_max: float
    """The upper bound of σ."""
    step_clip: float
    """Each parameter's step is clipped to ±this."""


@dataclass(frozen=True)
class Supplementary(Search):
    """The supplementary learning of W_PM's cross-subnetwork entries."""

    on: bool = True
    """Learn W_PM's cross entries at all (the ablation: False)."""
    links: str = "weights"
    """``weights`` (the paper: every cross entry of W_PM learned on its own)
    or ``blend`` (beyond the paper: one α per pair of kin, the block α I, so
    the motor output blends the two skills' patterns; :mod:`gollum.learning.links`)."""


@dataclass(frozen=True)
class TauSearch:
    """Each subnetwork's τ, hence its walking frequency, explored and learned
    (beyond the paper; :class:`gollum.learning.tau.Timing`): the rule of
    Eq. (rpg) with |∇| = 1 on the steps the subnetwork owns, its step
    lr · σ² clipped to ±σ / 2, σ starting at its upper bound."""

    sigma: float = 0.06
    """σ of the exploration, and its upper bound (0: τ fixed, the paper's)."""
    sigma_min: float = 0.005
    """The lower bound of that σ."""
    lr: float = 0.1
    """Its lr; the effective step is η = lr · σ²."""
    min: float = 0.08
    """The slowest τ (0.08: a 35-step, 0.56 Hz gait cycle at 20 Hz)."""
    max: float = 0.5
    """The fastest τ (0.5: a 13.6-step, 1.47 Hz cycle, the end of the range
    over which the ring's timing is measured, :func:`gollum.network.timing.cycle_steps`).
    A robot whose joints cannot follow that fast declares its
    ``shortest_cycle`` (control steps) and τ stays at that cycle's, lower
    (MORF: 13.0 steps, its XM430s' no-load speed)."""


@dataclass(frozen=True)
class Growth:
    """When a subnetwork grows and what it starts from (paper §Neurogenesis;
    :mod:`gollum.learning.neurogenesis`, :mod:`gollum.learning.gate`)."""

    rule: str = "novelty"
    """``paper``: the value AND the observation mismatch (paper §Neurogenesis);
    ``novelty``: the observation mismatches and the feedback is outside
    every subnetwork's template band (no skill has met it), whatever the
    value says (a weak skill's value never mismatches, so the paper's rule
    lets it be retrained on a conflicting condition)."""
    patience: int = 2
    """Requests for the same novel feedback made before a subnetwork grows
    (1: the paper, at once; 2: a one-episode excursion grows nothing)."""
    memory: int = 8
    """Episodes a request is remembered: the next request for the same
    novelty must come within this many to count toward :attr:`patience`."""
    template_anchor: int = 30
    """Episodes a skill is selected in before its template and band are
    anchored (:mod:`gollum.learning.anchors`: a gradual change then grows
    new skills instead of dragging one template along; 0: never, the paper)."""
    transfer: str = "helpful"
    """``previous`` (copy the previously active subnetwork, direct transfer),
    ``first`` (naive initialisation: copy subnetwork 0) or ``helpful`` (copy
    the previously active one if it still earned a positive reward on the
    episode that asked for growth, else start blank)."""
    max_subnetworks: int = 64
    """Growth stops here (recorded as ``growth/event`` = ``cap``)."""
    mismatch_floor: float = 0.01
    """The floor of the mismatch thresholds (the authors' code: 0.01)."""


@dataclass(frozen=True)
class LearnerConfig:
    """Dual learning, critics and neurogenesis (paper §Dual Layer Learning,
    §Neurogenesis; defaults from the authors' code where the paper is
    silent). Built from a mapping by :meth:`from_dict`, whose keys may also
    be dotted paths (``growth.patience``) or the flat names of files of
    version 1 (:data:`gollum.learning.versions.RENAMED`)."""

    steps_per_episode: int = 30
    """Control steps per episode (paper: 30 at 20 Hz)."""
    replay: int = 8
    """N, episodes kept and replayed by every update."""
    reward: RewardName = "speed"
    """``speed`` (r = v), ``cot`` (inverse cost of transport with the robot's
    standby draw) or ``paper-cot`` (the paper's, the motors alone)."""
    return_mode: ReturnMode = "mean_to_end"
    """``mean_to_end`` (authors' code) or ``horizon`` (paper)."""
    horizon: int = 14
    """H of the paper's return."""
    cut: int = 5
    """Last steps of an episode left out (returns cut short)."""
    primary: Search = Search(lr=0.5, sigma=0.08, sigma_min=0.001, sigma_max=0.08, step_clip=0.1)
    """W_M's learner (the authors' code: σ 0.03 in [0.001, 0.05]; 0.08 walks
    faster on flat and slopes, docs/learning.md)."""
    supplementary: Supplementary = Supplementary(
        lr=0.002, sigma=0.02, sigma_min=0.005, sigma_max=0.05, step_clip=0.02
    )
    """W_PM's cross entries' learner (the authors' code: lr 0.05, σ 0.001 in
    [0.0001, 0.005], clip 0.1: every step then sat at its clip, a random
    walk; docs/learning.md)."""
    step_scale: float = 6e-5
    """η = lr · step_scale on the sum of Eq. (rpg), both PGPE learners."""
    sigma_step_scale: float = 1e-6
    """σ step = lr · sigma_step_scale on Eq. (rpg_sigma), both PGPE learners."""
    negative_advantage_scale: float = 1.0
    """Negative advantages are multiplied by this."""
    advantage_clip: float = 3.0
    """Advantages are clipped to ±this."""
    mask_epsilon: float = 0.02
    """ε of the primary mask 𝓜 (bases above it are active)."""
    value_lr: float = 2.0
    """Gradient-descent lr of W_V (MSE to R)."""
    value_iterations: int = 5
    """Iterations of that fit per episode."""
    bound_lr: float = 0.1
    """lr of W_Vd and W_Od (toward the largest deviation); the paper says
    slow (the authors' code 1: the bounds then shrink within ≈ 5 episodes
    and the first noisy episodes trigger growth)."""
    observation_lr: float = 1.0
    """lr of W_O (MSE to FB)."""
    neurogenesis: bool = True
    """Grow new subnetworks (the ablation: False)."""
    growth: Growth = Growth()
    """When to grow and what a new subnetwork starts from."""
    tau: TauSearch = TauSearch()
    """Each skill's τ learned (0.06 with the gait encoding: the best trial
    of the defaults search, benchmarks/tune_continual.py)."""
    encoding: str = "gait"
    """``joint`` (the paper: one W_M column per joint, learned entry by entry)
    or ``gait`` (the default, beyond the paper: the joints of a type share
    one column per ring, the second leg group of the robot's ``gait`` half
    a cycle late, as the CPG-RBF's indirect encoding; one column per joint
    on a robot without a ``gait``; :mod:`gollum.learning.encoding`). A leg
    group spans both sides, so the gait encoding walks forward and backward
    but cannot turn on the spot. ``sided``: the gait encoding per side (the
    robot's ``sides``), so left and right legs may differ."""
    strategy: str = "none"
    """The continual-learning field's method on one network in place of
    neurogenesis (:mod:`gollum.learning.strategies`): ``none`` (GOLLUM's own,
    or fine-tuning without neurogenesis), ``ewc``, ``packnet`` or
    ``rehearsal``; the last three need ``neurogenesis=False``."""
    ewc_lambda: float = 0.001
    """λ of EWC's penalty (its Fisher scaled to mean 1; chosen by
    benchmarks/tune_continual.py among 0.001, 0.01, 0.1 and 1)."""
    rehearsal_memory: int = 64
    """Episodes the rehearsal's reservoir keeps."""
    rehearsal_samples: int = 8
    """Of them, rehearsed by each update."""
    rehearsal_cloning: float = 0.003
    """β of the rehearsal's behaviour cloning (0: none; chosen by
    benchmarks/tune_continual.py among 0, 0.0003, 0.001 and 0.003)."""
    packnet_retrain: float = 0.2
    """Share of a task's first segment PackNet retrains its kept weights
    after pruning (the segment's last episodes)."""
    kin_trials: bool = False
    """A skill the I layer hands the robot to walks one episode with each
    other skill's motor weights and τ and adopts the best if it beats its
    own (beyond the paper, :mod:`gollum.learning.trials`; off until the
    league measures it)."""
    trial_margin: float = 0.05
    """The share of its own mean reward by which another skill's weights
    must beat it to be adopted."""
    trial_every: int = 30
    """Episodes between two trials of one skill."""
    kin_sharing: bool = False
    """A skill grown for a condition its source's gait still walks shares
    its motor weights and τ with that source's family after every update
    (beyond the paper, :mod:`gollum.learning.kinship`; off until the league
    measures it)."""
    kin_share: float = 0.5
    """The share of the source's mean reward on its own condition that the
    growing episode must still earn for the new skill to join the source's
    family (read by kin sharing and by blend links)."""

    def __post_init__(self) -> None:
        for name, value in leaves(self):
            if isinstance(value, float) and not math.isfinite(value):
                raise ValueError(f"LearnerConfig.{name} must be finite, got {value}")
            if isinstance(value, int | float) and abs(value) > LARGEST:
                raise ValueError(
                    f"LearnerConfig.{name} must be at most {LARGEST:g} in size, got {value}"
                )
        values = dict(leaves(self))
        for name in ("mask_epsilon", "growth.mismatch_floor"):
            if not 0 <= values[name] < 1:
                raise ValueError(f"LearnerConfig.{name} must be in [0, 1), got {values[name]}")
        positive = (
            "steps_per_episode replay horizon primary.lr primary.sigma supplementary.lr "
            "supplementary.sigma step_scale sigma_step_scale primary.step_clip "
            "supplementary.step_clip advantage_clip value_lr value_iterations bound_lr "
            "observation_lr growth.max_subnetworks growth.patience growth.memory ewc_lambda "
            "rehearsal_memory rehearsal_samples trial_every"
        ).split()
        for name in positive:
            if not values[name] > 0:
                raise ValueError(f"LearnerConfig.{name} must be > 0, got {values[name]}")
        for group in ("primary", "supplementary"):
            lo, s0, hi = (values[f"{group}.sigma{x}"] for x in ("_min", "", "_max"))
            if not 0 < lo <= s0 <= hi:
                raise ValueError(
                    f"LearnerConfig.{group}.sigma_min, {group}.sigma and {group}.sigma_max "
                    f"must satisfy 0 < min <= sigma <= max, got {lo}, {s0}, {hi}"
                )
        self._check_tau()
        if not 0 <= self.cut < self.steps_per_episode:
            raise ValueError("LearnerConfig.cut must be in [0, steps_per_episode)")
        if self.return_mode == "horizon" and self.horizon >= self.steps_per_episode:
            raise ValueError("LearnerConfig.horizon must be below steps_per_episode")
        choices = {
            "return_mode": ("horizon", "mean_to_end"),
            "reward": tuple(sorted(REWARDS)),
            "growth.rule": RULES,
            "growth.transfer": TRANSFERS,
            "supplementary.links": LINKS,
            "encoding": ENCODINGS,
        }
        for name, allowed in choices.items():
            if values[name] not in allowed:
                names = ", ".join(repr(a) for a in allowed[:-1]) + f" or {allowed[-1]!r}"
                raise ValueError(f"LearnerConfig.{name} must be {names}, got {values[name]!r}")
        self._check_strategy()
        self._check_mechanisms()

    def _check_tau(self) -> None:
        t = self.tau
        if t.sigma < 0 or (t.sigma and not 0 < t.sigma_min <= t.sigma):
            raise ValueError(
                "LearnerConfig.tau.sigma must be 0 (τ fixed) or >= tau.sigma_min > 0, "
                f"got {t.sigma}, {t.sigma_min}"
            )
        if not (0 < t.min < t.max < 1 and t.lr > 0):
            raise ValueError("LearnerConfig needs 0 < tau.min < tau.max < 1 and tau.lr > 0")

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
        if not 0 <= self.packnet_retrain < 1:
            raise ValueError("LearnerConfig.packnet_retrain must be in [0, 1)")
        if self.rehearsal_cloning < 0:
            raise ValueError("LearnerConfig.rehearsal_cloning must be >= 0 (0: no cloning)")

    def _check_mechanisms(self) -> None:
        if self.growth.template_anchor < 0:
            raise ValueError("LearnerConfig.growth.template_anchor must be >= 0 (0: no anchor)")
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

    @classmethod
    def from_dict(cls, values: dict[str, Any]) -> LearnerConfig:
        """The defaults with ``values`` (see :meth:`updated`)."""
        return cls().updated(values)

    def updated(self, values: dict[str, Any]) -> LearnerConfig:
        """This config with ``values`` on top: a group's value is a mapping of
        its own (in part: the rest stay as they are), a key may be a dotted
        path (``growth.patience``) or a flat name of version 1
        (:data:`gollum.learning.versions.RENAMED`). An unknown key is a clear
        error, and so is a retired field at any value but the one it keeps
        (:data:`gollum.learning.versions.RETIRED`)."""
        return _build(self, nested(current(values)), "")


def leaves(config: Any, prefix: str = "") -> Iterator[tuple[str, Any]]:  # noqa: ANN401
    """Each (dotted name, value) of a config and its groups."""
    for f in fields(config):
        value = getattr(config, f.name)
        if is_dataclass(value):
            yield from leaves(value, f"{prefix}{f.name}.")
        else:
            yield f"{prefix}{f.name}", value


def nested(values: dict[str, Any], flat: bool = True) -> dict[str, Any]:
    """A learner config's mapping with each dotted path, and (``flat``: at
    the top) each flat name of version 1 (:data:`gollum.learning.versions.RENAMED`),
    under its group."""
    out: dict[str, Any] = {}
    for key, value in values.items():
        is_group = isinstance(value, dict)
        path = RENAMED[key] if flat and not is_group and key in RENAMED else key
        *groups, leaf = path.split(".")
        into = out
        for i, g in enumerate(groups):
            into = into.setdefault(g, {})
            if not isinstance(into, dict):
                where = ".".join(groups[: i + 1])
                raise ValueError(f"LearnerConfig.{where} is a value, not a group of settings")
        if is_group:
            into.setdefault(leaf, {}).update(nested(value, flat=False))
        else:
            into[leaf] = value
    return out


def _build(base: Any, values: dict[str, Any], prefix: str) -> Any:  # noqa: ANN401
    """A copy of ``base`` (a config or one of its groups) with ``values``,
    each value's type checked against the one it replaces."""
    unknown = sorted(set(values) - {f.name for f in fields(base)})
    if unknown:
        raise ValueError(
            f"unknown LearnerConfig field(s): {', '.join(prefix + u for u in unknown)}"
        )
    built: dict[str, Any] = {}
    for name, value in values.items():
        old = getattr(base, name)
        if is_dataclass(old):
            if not isinstance(value, dict):
                raise ValueError(f"LearnerConfig.{prefix}{name} is a group of settings")
            built[name] = _build(old, value, f"{prefix}{name}.")
            continue
        kind = type(old)
        ok = isinstance(value, kind) and not (kind is not bool and isinstance(value, bool))
        if kind is float and isinstance(value, int) and not isinstance(value, bool):
            ok = True
        if not ok:
            raise ValueError(f"LearnerConfig.{prefix}{name} must be {kind.__name__}, got {value!r}")
        built[name] = value
    return replace(base, **built)


def _holder(values: dict[str, Any], path: str) -> tuple[dict[str, Any], str]:
    """The mapping that holds dotted ``path`` in a nested mapping (empty if
    its group is absent), and the path's last name."""
    *groups, leaf = path.split(".")
    for g in groups:
        values = values.get(g, {})
    return values, leaf


def _on(path: str, default: Any = False) -> Callable[[dict[str, Any]], bool]:  # noqa: ANN401
    def read(values: dict[str, Any]) -> bool:
        holder, leaf = _holder(values, path)
        return holder.get(leaf, default) != default

    return read


SWITCHED: dict[str, Callable[[dict[str, Any]], bool]] = {
    **dict.fromkeys(("kin_trials", "trial_margin", "trial_every"), _on("kin_trials")),
    "kin_sharing": _on("kin_sharing"),
    "kin_share": lambda v: _on("kin_sharing")(v) or _on("supplementary.links", "weights")(v),
    "supplementary.links": _on("supplementary.links", "weights"),
}
"""Fields (dotted names) that mean nothing, or what every run did before
they existed, unless the mechanism that reads them is on (the test, on a
config's nested mapping)."""


def idle_fields(values: dict[str, Any]) -> set[str]:
    """The fields (dotted names) of a learner config's nested mapping that
    change nothing in its run: the constants of the continual-learning
    strategies it does not use (:attr:`gollum.learning.strategies.Strategy.constants`:
    EWC's λ does not change a GOLLUM run) and those of a mechanism that is
    off (:data:`SWITCHED`). Left out of a run's settings
    (:func:`gollum.learning.run_config.settings`), so runs of versions
    before such a field keep their settings and resume."""
    used = values.get("strategy", "none")
    idle = {n for name, s in STRATEGIES.items() if name != used for n in s.constants}
    return idle | {name for name, read in SWITCHED.items() if not read(values)}


def without_idle(values: dict[str, Any]) -> dict[str, Any]:
    """A learner config's nested mapping without its :func:`idle_fields`
    (changed in place, and returned)."""
    for path in idle_fields(values):
        holder, leaf = _holder(values, path)
        holder.pop(leaf, None)
    return values
