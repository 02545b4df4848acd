"""GollumLearner: the episode loop glue of dual learning, critics and neurogenesis.

Per episode (paper §Dual Layer Learning, §Neurogenesis):

1. :meth:`begin_episode` draws one noise sample for W_M (primary) and the
   cross-subnetwork W_PM (supplementary) and explores θ' = θ + ε;
2. :meth:`act` steps the network and keeps the trace (B, raw PM, M, FB,
   the selected subnetwork S, the leading C neuron); :meth:`reward` keeps r
   (a non-finite one is refused);
3. :meth:`end_episode` puts the episode into the replay (last N), restores θ
   and then either grows the network (no weight update that episode; the
   replay is cleared, as in the authors' code) or fits the critics and
   applies both PGPE rules on the replay, and returns the episode's record.
   Before a request for growth counts, I' is retrained on the templates as
   they are now (the paper trains the sensory preprocessing on the
   observation templates; templates move as skills learn, so an I' fitted
   at the last growth can send a known condition to the wrong skill, which
   then does not hold it) and the decision is taken again.
   An episode that asked for growth and is waiting for it (growth patience)
   leaves the replay at once: it trains nothing, no policy, critic or
   template, unless the same novelty comes back and a skill grows for it.

With ``LearnerConfig.tau.sigma`` > 0 each subnetwork's τ (its walking
frequency) is explored and learned the same way (:mod:`gollum.learning.tau`).
With ``kin_trials`` a skill handed the robot first walks its kin's motor
weights and may adopt them (:mod:`gollum.learning.trials`); with
``kin_sharing`` a kin not selected takes the selected skill's W_M, σ_M and τ
(:mod:`gollum.learning.kinship`); W_PM's cross links: :mod:`gollum.learning.links`.

Every update is restricted, step by step, to the subnetwork the I layer
selected at that step (:meth:`gollum.learning.replay.Episode.own`), and as a
whole to the subnetworks selected in the newest episode: a skill learns only
from its own steps while it is selected, so a skill not selected in an
episode keeps its W_M, σ_M, W_PM columns, critics, templates and τ exactly
(older replayed episodes of it do not move it; under ``kin_sharing`` its
kin follow it). Ring health (:mod:`gollum.learning.health`) is recorded.

With ``LearnerConfig.strategy`` one of the continual-learning field's
methods (:mod:`gollum.learning.strategies`, neurogenesis off) shapes the
exploration, the weights run and updated, θ after each update, the older
episodes rehearsed beside the replay (off-policy, each weighted by its
truncated importance ratio; the critics and the advantage scale come from
the replay's episodes alone) and the weights each condition is evaluated
with; the loop tells it each episode's condition (:meth:`set_task`).
"""

from __future__ import annotations

import copy
import json
import math
from typing import Any

import numpy as np

from gollum.learning import critics, links, strategies
from gollum.learning.anchors import TemplateAnchors
from gollum.learning.config import LearnerConfig
from gollum.learning.contributions import primary_contribution, supplementary_contribution
from gollum.learning.encoding import GaitEncoding
from gollum.learning.gate import GrowthGate
from gollum.learning.health import RingHealth
from gollum.learning.kinship import Kinship
from gollum.learning.neurogenesis import BLANK, Decision, Kind, Mismatch, band_of, decide
from gollum.learning.pgpe import PGPE, Sample, truncated_ratio
from gollum.learning.replay import NO_SKILL, Episode, Prepared, Replay
from gollum.learning.strategies import Replayed
from gollum.learning.tau import Timing, motor_sensitivity
from gollum.learning.trials import KinTrials
from gollum.network.control import GollumNetwork
from gollum.network.output import Gait, Sides


class GollumLearner:
    """Online continual learner around one :class:`GollumNetwork`.

    Args:
        network: the controller; its W_M and W_PM are the learner's θ.
        config: every constant of the learner.
        seed: seed of the exploration noise.
        observation_names: names of FB, for the records.
        gait: the robot's two leg groups in anti-phase (the env's
            ``gait``), read by ``config.encoding = "gait"`` and ``"sided"``.
        sides: the robot's left and right legs (the env's ``sides``), read
            by ``config.encoding = "sided"``.
        shortest_cycle: the robot's fewest control steps per gait cycle
            (the env's), which bounds a learned τ (:class:`Timing`).
    """

    def __init__(
        self,
        network: GollumNetwork,
        config: LearnerConfig | None = None,
        seed: int = 0,
        observation_names: tuple[str, ...] | None = None,
        gait: Gait | None = None,
        sides: Sides | None = None,
        shortest_cycle: float | None = None,
    ) -> None:
        self.net = network
        self.config = c = config or LearnerConfig()
        if c.encoding == "sided" and gait is not None and sides is None:
            raise ValueError(
                "encoding='sided' needs the robot's left and right legs (the env's sides); "
                "this robot gives a gait but no sides: use encoding='gait'"
            )
        tied = c.encoding != "joint" and gait is not None  # no gait: one column per joint
        by_side = sides if c.encoding == "sided" else None
        self.encoding = GaitEncoding(network.output, gait, by_side) if tied else None
        self.rng = np.random.default_rng(seed)
        self.observation_names = observation_names or tuple(
            f"fb{i}" for i in range(network.n_feedback)
        )
        self._observation_keys = [
            f"obs/{name}/{x}"
            for name in self.observation_names
            for x in ("actual", "predicted", "upper", "lower")
        ]
        n, na = network.n_neurons, network.output.n_joints
        if self.encoding:
            network.params.W_M[:] = self.encoding.tie(network.params.W_M)
        self.theta_M = network.params.W_M.copy()
        self.theta_PM = network.params.W_PM.copy()
        self.sigma_M = np.full((n, na), c.primary.sigma)
        self.sigma_PM = np.full((n, n), c.supplementary.sigma)
        self.replay = Replay(c.replay)
        self.primary = PGPE.of(c, "primary")
        self.timing = Timing(network.taus, c, shortest_cycle)
        if not np.array_equal(self.timing.theta[:, 0], network.taus):  # τ beyond the robot's bound
            network.set_taus(self.timing.theta[:, 0])
        self.episode = 0
        self.gate = GrowthGate(network, c)
        self.health = RingHealth(network)
        self.anchors = self._fresh_anchors()
        self._trace: dict[str, list[Any]] | None = None
        self._noise = (np.zeros_like(self.theta_M), np.zeros_like(self.theta_PM))
        self._eps_tau = np.zeros(network.n_subnetworks)  # τ' − τ of this episode
        self._memo: dict[int, Prepared] = {}  # id(episode) → what updates read of it
        self.strategy = strategies.make(c, self.theta_M.shape, seed)
        self.trials = KinTrials(c.trial_every, c.trial_margin)
        self.kinship = Kinship(c.kin_share, network.n_subnetworks)
        self.supplementary = links.of(c, self.kinship)

    def _fresh_anchors(self) -> TemplateAnchors:
        c, net = self.config, self.net
        return TemplateAnchors(
            net.n_subnetworks, net.n_feedback, c.growth.template_anchor, c.growth.mismatch_floor
        )

    # ------------------------------------------------------------ episode
    def _cross(self) -> np.ndarray:
        return ~self.net.structure.same_subnetwork()

    def set_task(self, task: int, tasks: int, left: int = 1) -> None:
        """The coming episode is on condition ``task`` of ``tasks`` (the
        schedule's distinct conditions in order), ``left`` episodes before
        its segment ends (this one included): what a task-aware strategy
        is told (:mod:`gollum.learning.strategies`; GOLLUM itself never
        reads it)."""
        theta = self.strategy.set_task(task, tasks, left, self.theta_M, self._replayed)
        if theta is not self.theta_M:  # consolidated or pruned: the network runs the new θ
            self.theta_M = theta
            self.net.params.W_M[:] = theta

    def _replayed(self) -> Replayed:
        """What the replay says of W_M and τ, for a strategy to consolidate."""
        episodes = list(self.replay)
        return Replayed(
            [self._prepared(e).motor for e in episodes],
            self.timing.theta[:, 0].copy(),
            lambda: self.tau_sensitivity(episodes),
        )

    def tau_sensitivity(self, episodes: list[Episode], delta: float = 1e-3) -> np.ndarray:
        """E_t[Σ_j (∂M_j/∂τ_k)²] per subnetwork k of the network at θ over
        ``episodes`` (:func:`gollum.learning.tau.motor_sensitivity`;
        zeros with τ fixed)."""
        if not self.config.tau.sigma:
            return np.zeros(self.net.n_subnetworks)
        weights = (self.strategy.running(self.theta_M), self.theta_PM)
        return motor_sensitivity(self.net, weights, self.timing.theta[:, 0], episodes, delta)

    def network_for(self, task: int) -> GollumNetwork:
        """The network condition ``task`` is evaluated with: the learner's,
        or under a task-aware strategy a copy with that task's W_M."""
        if not self.strategy.task_aware_evaluation:
            return self.net
        net = copy.deepcopy(self.net)
        net.params.W_M[:] = self.strategy.weights_for(task, self.theta_M)
        return net

    def begin_episode(self, fb: np.ndarray | None = None) -> None:  # noqa: ARG002
        """Explore: θ' = θ + ε with one draw ε ~ N(0, σ²) for the episode
        (and τ' = τ + ε_τ within its bounds, when τ is learned); the network
        runs on (the paper's online protocol). ``fb`` is taken for callers of
        earlier versions, whose ``reset_each_episode`` reset to it."""
        self._eps_tau = np.zeros(self.net.n_subnetworks)
        if self.config.tau.sigma:
            tau = self.timing.explore(self.rng)
            self._eps_tau = tau - self.timing.theta[:, 0]
            self.net.set_taus(tau)
        eps_m = self.primary.explore(self.sigma_M, self.rng) * self.strategy.exploration()
        if self.encoding:
            eps_m = self.encoding.draw(eps_m)
        eps_pm = self.supplementary.explore(self.sigma_PM, self.rng) * self._cross()
        if not self.config.supplementary.on:
            eps_pm[:] = 0.0
        self.net.params.W_M[:] = self.strategy.running(self.theta_M) + eps_m
        self.net.params.W_PM[:] = self.theta_PM + eps_pm
        self._noise = (eps_m, eps_pm)
        if self.trials.candidate is not None:  # another skill's weights, exploration off
            self.trials.begin(self.net, self.theta_M, self.theta_PM, self.timing.theta[:, 0])
        self._trace = {"B": [], "raw": [], "M": [], "FB": [], "r": [], "S": [], "lead": []}

    def act(self, fb: np.ndarray) -> np.ndarray:
        """One control step: joint targets for feedback ``fb``."""
        if self._trace is None:
            raise RuntimeError("call begin_episode() before act()")
        q = self.net.step(fb)
        tr = self._trace
        b, raw, m, lead = self.net.trace()
        tr["B"].append(b)
        tr["raw"].append(raw)
        tr["M"].append(m)
        tr["FB"].append(np.asarray(fb, dtype=float))
        tr["S"].append(self.net.selected)
        tr["lead"].append(lead)
        return q

    def reward(self, r: float, fresh: bool = True) -> None:
        """The reward of the last step; ``fresh=False``: the feedback its
        command answered was stale (a robot link's delay beyond its bound),
        so the step trains no skill (:data:`gollum.learning.replay.NO_SKILL`)."""
        if self._trace is None:
            raise RuntimeError("call begin_episode() before reward()")
        r = float(r)
        if not math.isfinite(r):
            raise ValueError(f"reward {r} at step {len(self._trace['r'])} is not finite")
        self._trace["r"].append(r)
        if not fresh:
            self._trace["S"][-1] = NO_SKILL

    def end_episode(self, learn: bool = True) -> dict[str, Any]:
        """Learn from the replay (or grow); return the episode's record.
        ``learn=False``: the episode's feedback was implausible (a sensor
        message anyone could have sent): it is recorded (``growth/event`` =
        ``skipped``) and trains, grows and is remembered for nothing; so is an
        episode whose every step answered stale feedback."""
        tr = self._trace
        if tr is None or len(tr["r"]) != len(tr["B"]) or not tr["r"]:
            raise RuntimeError("each act() needs one reward() before end_episode()")
        eps_m, eps_pm = self._noise
        episode = Episode(
            B=np.array(tr["B"]),
            raw=np.array(tr["raw"]),
            M=np.array(tr["M"]),
            FB=np.array(tr["FB"]),
            r=np.array(tr["r"]),
            eps_M=eps_m,
            W_M=self.net.params.W_M.copy(),
            eps_PM=eps_pm,
            selected=np.array(tr["S"], dtype=int),
            eps_tau=self._eps_tau.copy(),
        )
        health = self.health.update(tr["lead"])
        self._trace = None
        self.net.params.W_M[:] = self.theta_M
        self.net.params.W_PM[:] = self.theta_PM
        if self.config.tau.sigma:
            self.net.set_taus(self.timing.theta[:, 0])
        active = int(primary_contribution(episode.B).mean(axis=0).argmax())
        trial = self.trials.candidate is not None
        learn = learn and not trial and bool(episode.skills().size)  # stale steps: nothing
        if learn:
            self.replay.add(episode)
            self.strategy.remember(episode, self.episode)
            asked = decide(self.net, episode, self._returns(episode), active, self.config)
            if asked.kind == "grow":  # I' may be stale: retrain it on today's templates, ask again
                self.gate.fit_selection()
                asked = decide(self.net, episode, self._returns(episode), active, self.config)
            decision = self.gate.patient(asked, episode, self.episode)
            self.gate.route(decision, episode)
        else:  # a trial, or implausible feedback: recorded, learned from for nothing
            kind: Kind = "trial" if trial else "skipped"
            asked = decision = Decision(kind, active, Mismatch(False, False, 0.0, 0.0))
        record = self._record(episode, active, decision)
        record.update(health)
        if trial:
            record.update(self.trials.end(episode, self.theta_M, self.timing.theta, self.net))
        elif decision.kind == "grow":
            self._grow(decision.subnetwork, episode, active)
            self._consider_trial(self.net.n_subnetworks - 1)
        elif asked.kind == "grow":  # waiting to grow: the foreign episode trains nothing
            self.replay.drop_newest()
        elif learn:
            self.gate.warn_cap(decision, self.episode)
            self._finite_update(episode)
            if self.config.kin_sharing:
                self._share(episode)
            self._consider_trial(active)
        record["growth/n_subnetworks"] = self.net.n_subnetworks
        self.episode += 1
        return record

    # ------------------------------------------------------------ kin
    def _share(self, e: Episode) -> None:
        motor, rows = (self.theta_M, self.sigma_M), self.net.structure.neurons
        self.theta_M, self.sigma_M = self.kinship.hand_on(e.selected, motor, self.timing, rows)
        self.net.params.W_M[:] = self.theta_M
        self.net.set_taus(self.timing.theta[:, 0])

    def _consider_trial(self, skill: int) -> None:
        if self.config.kin_trials:
            theta, taus, rows = self.theta_M, self.timing.theta[:, 0], self.net.structure.neurons
            self.trials.consider(skill, self.episode, theta, taus, rows)

    # ------------------------------------------------------------ learning
    def _returns(self, e: Episode) -> np.ndarray:
        return self._prepared(e).r

    def _prepared(self, e: Episode) -> Prepared:
        """What the updates read of episode ``e`` that depends only on it
        (returns, bases, masks, gradients), computed once while it is in the
        replay instead of at each of the N updates it takes part in."""
        hit = self._memo.get(id(e))
        if hit is None or hit.episode is not e:
            hit = self._memo[id(e)] = Prepared.of(e, self.config, self.net.output.gains)
        return hit

    def _finite_update(self, newest: Episode) -> None:
        """:meth:`_learn`, undone with a clear error if any weight it changes
        came out NaN or infinite (nothing non-finite is ever kept)."""
        p = self.net.params
        names = ("theta_M", "sigma_M", "theta_PM", "sigma_PM")
        keep = {k: getattr(self, k) for k in names}
        timing = copy.copy(self.timing)  # its update replaces θ_τ and σ_τ, never edits them
        critics_before = {k: getattr(p, k).copy() for k in ("W_V", "W_Vd", "W_O", "W_Od")}
        self._learn(newest)
        changed = [getattr(self, k) for k in names] + [getattr(p, k) for k in critics_before]
        changed += [self.timing.theta, self.timing.sigma]
        if all(np.isfinite(a).all() for a in changed):
            if self.config.tau.sigma:
                self.net.set_taus(self.timing.theta[:, 0])
            return
        self.timing = timing
        for k, v in keep.items():
            setattr(self, k, v)
        for k, v in critics_before.items():
            getattr(p, k)[:] = v
        p.W_M[:], p.W_PM[:] = self.theta_M, self.theta_PM
        raise FloatingPointError(
            f"episode {self.episode}: the learning update produced non-finite weights; "
            "it was undone (check the rewards and learning rates)"
        )

    def _learn(self, newest: Episode) -> None:
        """Critics, then primary and supplementary PGPE on the replay (and
        on the strategy's rehearsed episodes)."""
        c = self.config
        recent = list(self.replay)
        older = self.strategy.rehearse(self.episode, len(recent))
        samples = recent + older
        prepared = [self._prepared(e) for e in samples]
        self._memo = {id(e): x for e, x in zip(samples, prepared, strict=True)}
        selected = np.isin(self.net.structure.subnetwork_of(), newest.skills())  # their neurons
        critics.fit(self.net.params, prepared[: len(recent)], selected, c)
        self.anchors.update(self.net.params, newest.skills())
        advantages = critics.advantages(prepared, self.net.params.W_V, c, len(recent))
        active_rows = self._prepared(newest).active
        noise = [e.eps_M for e in recent] + [e.W_M - self.theta_M for e in older]
        rho = [1.0] * len(recent) + [
            truncated_ratio(eps, e.eps_M, self.sigma_M)
            for e, eps in zip(older, noise[len(recent) :], strict=True)
        ]
        primary = [
            Sample(x.motor[0], x.motor[1], w * a, eps)
            for x, a, eps, w in zip(prepared, advantages, noise, rho, strict=True)
        ]
        mask_m = active_rows[:, None] & self.strategy.trainable()
        self.theta_M, self.sigma_M = self.primary.update(
            self.theta_M, self.sigma_M, primary, mask_m
        )
        rehearsed = [(e.W_M, x.motor) for e, x in zip(older, prepared[len(recent) :], strict=True)]
        self.theta_M = self.strategy.after_update(self.theta_M, rehearsed)
        if self.encoding:
            self.theta_M, self.sigma_M = map(self.encoding.tie, (self.theta_M, self.sigma_M))
        if c.supplementary.on and self.net.n_subnetworks > 1:
            supp = [
                Sample(*x.premotor, a, e.eps_PM)
                for e, x, a in zip(samples, prepared, advantages, strict=True)
            ]
            mask_pm = self._cross() & active_rows[None, :]
            self.theta_PM, self.sigma_PM = self.supplementary.update(
                self.theta_PM, self.sigma_PM, supp, mask_pm
            )
        self.net.params.W_M[:] = self.theta_M
        self.net.params.W_PM[:] = self.theta_PM
        if c.tau.sigma:
            after = self.strategy.after_tau_update
            self.timing.update(samples, prepared, advantages, active_rows, after)

    def _grow(self, source: int, newest: Episode, active: int) -> None:
        """Add a subnetwork copied from ``source`` (or, from :data:`BLANK`, a
        copy of the ``active`` one with its motor weights, value and
        supplementary links cleared: a skill learning from standing) with the
        current template."""
        c, net = self.config, self.net
        band = band_of(net, newest, c.growth.mismatch_floor)  # from the templates before it
        new = net.grow(active if source == BLANK else source, parent=active)
        rows = net.structure.neurons(new)
        if source == BLANK:
            p = net.params
            p.W_M[rows] = p.W_V[rows] = 0.0
            p.W_PM[rows, : rows.start] = p.W_PM[: rows.start, rows] = 0.0
        net.params.W_O[rows] = newest.FB.mean(axis=0)
        net.params.W_Od[rows] = band
        net.params.W_Vd[rows] = 1.0
        self.gate.fit_selection()
        self.theta_M = net.params.W_M.copy()
        self.theta_PM = net.params.W_PM.copy()
        self.sigma_M = np.pad(self.sigma_M, ((0, 4), (0, 0)), constant_values=c.primary.sigma)
        self.sigma_PM = np.pad(self.sigma_PM, (0, 4), constant_values=c.supplementary.sigma)
        self.timing.grow(net.taus)
        self.kinship.grow(source, list(self.replay))
        self.replay.clear()
        self._memo = {}
        self.health.grow()
        self.anchors.grow()

    # ------------------------------------------------------------ state
    def state_arrays(self) -> dict[str, Any]:
        """The learner's state (θ, σ, replay, RNG, counters) as named arrays."""
        out: dict[str, Any] = {
            "theta_M": self.theta_M,
            "theta_PM": self.theta_PM,
            "sigma_M": self.sigma_M,
            "sigma_PM": self.sigma_PM,
            "episode": np.array(self.episode),
            "rng": np.array(json.dumps(self.rng.bit_generator.state)),
        }
        out.update(self.timing.state_arrays())
        out.update(self.gate.state_arrays())
        for name, part in self._parts().items():
            out.update({f"{name}/{k}": v for k, v in part.state_arrays().items()})
        out.update(self.replay.state_arrays())
        out.update(self.trials.state_arrays() if self.config.kin_trials else {})
        return out

    def load_state_arrays(self, a: dict[str, Any]) -> None:
        """Inverse of :meth:`state_arrays` (the network is restored separately)."""
        self.theta_M = np.array(a["theta_M"])
        self.theta_PM = np.array(a["theta_PM"])
        self.sigma_M = np.array(a["sigma_M"])
        self.sigma_PM = np.array(a["sigma_PM"])
        self.timing.load_state_arrays(a, self.net.taus)
        self.episode = int(a["episode"])
        self.gate.load_state_arrays(a)
        self.rng.bit_generator.state = json.loads(str(a["rng"]))
        self.anchors = self._fresh_anchors()
        for name, part in self._parts().items():
            n = len(name) + 1
            part.load_state_arrays({k[n:]: v for k, v in a.items() if k.startswith(f"{name}/")})
        self.replay = Replay(self.config.replay)
        self.replay.load_state_arrays(a)
        self.trials.load_state_arrays(a)

    def _parts(self) -> dict[str, Any]:
        """The parts whose state is kept under their name."""
        names = ("health", "anchors", "strategy", "kinship")  # each the attribute's
        return {name: getattr(self, name) for name in names}

    # ------------------------------------------------------------ records
    def _record(self, e: Episode, active: int, decision: Decision) -> dict[str, Any]:
        """What the paper's logs hold for one episode (before its update)."""
        p, r = self.net.params, self._prepared(e).r
        cross = self.sigma_PM[self._cross()] if self.net.n_subnetworks > 1 else np.zeros(1)
        eps = self.net.config.constants.epsilon
        value, observed = critics.record(p, e, r, eps, self._observation_keys)
        return {
            "episode": self.episode,
            "learn/reward": float(e.r.mean()),
            "learn/return": float(r.mean()),
            **value,
            "growth/active": active,
            "growth/event": decision.kind,
            "growth/source": decision.subnetwork,
            "growth/value_gap": decision.mismatch.value_gap,
            "growth/observation_gap": decision.mismatch.observation_gap,
            "contrib/primary": primary_contribution(e.B).mean(axis=0).round(4).tolist(),
            "contrib/supplementary": (
                supplementary_contribution(e.B, p.W_PM).mean(axis=0).round(4).tolist()
            ),
            "sigma/primary": float(self.sigma_M[self.net.structure.neurons(active)].mean()),
            "sigma/supplementary": float(cross.mean()),
            "timing/tau": float(self.timing.theta[active, 0]),
            "timing/explored_tau": float(self.timing.theta[active, 0] + e.eps_tau[active]),
            "sigma/tau": float(self.timing.sigma[active, 0]),
            **observed,
        }
