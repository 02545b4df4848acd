"""CPG-RBF network + PI^BB (Thor & Manoonpong), adapted to the 20 Hz MORF env.

Source: Thor's CPG-RBFN framework (its CPG, RBF and PI^BB code). Written here: no
library has it.

- **CPG**: a two-neuron SO(2) oscillator, o ← tanh(W o), W = α [[cos φ,
  sin φ], [−sin φ, cos φ]], α = 1.01, o₀ = (0.2012, 0). The original runs at
  60 Hz with φ = 0.015π (a 134-step, 2.2 s cycle). Here φ = 2π/30 so that one
  gait cycle is one 30-step episode at 20 Hz (1.5 s), every PI^BB rollout
  sees exactly one cycle, and the cycle length matches GOLLUM's episode.
- **RBF**: 20 Gaussian kernels k_i = exp(−‖o − c_i‖²/β), β = 0.04, centred on
  20 points of the limit cycle equally spaced in time (the original's
  `calculateCenters`); a delay line gives k_i^d, the kernels half a cycle ago.
- **Indirect tripod encoding**, 60 parameters: θ_{g,l} = Σ_i W[g, i] k_i for
  legs LF, LH, RM and Σ_i W[g, i] k_i^d for LM, RF, RH, g ∈ {TC, CF, FT}.
  The outputs are added to the same standing posture GOLLUM uses (the
  original's weights encode the posture in the weights; its CoppeliaSim
  joint zero differs from this model's) and clipped to the joint limits.
- **PI^BB**: 8 rollouts per iteration, each θ + ε_k with ε_k ~ N(0, σ²);
  s_k = exp(h (J_k − min J)/(max J − min J)), h = 10; θ ← θ + Σ p_k ε_k,
  p_k = s_k/Σ s. Noise schedule: iteration 0 none, iteration 1 2σ₁, then
  σ₀·0.995ⁿ, σ₀ = 0.02 (walking). One rollout = one episode of the same
  length as GOLLUM's, so budgets compare in episodes.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from gollum.envs import DEFAULT_ROBOT, make_env
from gollum.envs.contract import optional
from gollum.envs.rollout import drive
from gollum.learning.evaluate import EVALUATION_STEPS, Evaluation, Evaluations, segment_ends
from gollum.network.output import Gait, OutputSpec, gait_encoding
from gollum.rewards import reward, total_power
from gollum.runs import RECORDS, append_record

N_KERNELS = 20
ALPHA = 1.01
BETA = 0.04
START = (0.2012, 0.0)


def so2_weights(phi: float, alpha: float = ALPHA) -> np.ndarray:
    """W of the SO(2) oscillator."""
    c, s = np.cos(phi), np.sin(phi)
    return alpha * np.array([[c, s], [-s, c]])


def limit_cycle(phi: float, warmup: int = 2000) -> np.ndarray:
    """States of one period on the limit cycle (period ≈ 2π/φ steps)."""
    w, o = so2_weights(phi), np.array(START)
    for _ in range(warmup):
        o = np.tanh(w @ o)
    period = int(round(2 * np.pi / phi))
    states = []
    for _ in range(period):
        o = np.tanh(w @ o)
        states.append(o)
    return np.array(states)


@dataclass
class CpgRbf:
    """The CPG-RBF controller (see the module docstring).

    Attributes:
        spec: the body's output spec (joints, standing posture, limits).
        period: steps per gait cycle (30 = one episode at 20 Hz).
        weights: W, one row per joint type (indirect encoding: MORF's TC,
            CF, FT) or per joint (direct encoding).
        gait: two groups of legs in anti-phase, the indirect encoding
            (MORF's tripods; a four-legged body's diagonal pairs, a trot):
            joints named ``LEG_TYPE`` (the env contract, docs/robots.md)
            share their type's row, the second group half a cycle late. None:
            the direct encoding, q = q₀ + W k, one row per joint.
    """

    spec: OutputSpec
    period: int = 30
    weights: np.ndarray | None = None
    gait: Gait | None = None

    def __post_init__(self) -> None:
        self.phi = 2 * np.pi / self.period
        self._w = so2_weights(self.phi)
        cycle = limit_cycle(self.phi)
        idx = np.linspace(0, len(cycle), N_KERNELS, endpoint=False).astype(int)
        self.centres = cycle[idx]
        self.types, self.delayed = gait_encoding(self.spec, self.gait)
        self.offsets, self.lower, self.upper = self.spec.offsets, self.spec.lower, self.spec.upper
        if self.weights is None:
            self.weights = initial_weights(self.spec, self.gait)
        self.reset()

    def reset(self) -> None:
        """CPG at its start state, pre-run for one cycle (fills the delay line)."""
        self.o = np.array(START)
        self.history: deque[np.ndarray] = deque(maxlen=self.period // 2 + 1)
        for _ in range(2 * self.period):
            self._advance()

    def _advance(self) -> None:
        self.o = np.tanh(self._w @ self.o)
        self.history.append(self.o.copy())

    def kernels(self, o: np.ndarray) -> np.ndarray:
        """k_i(o), 20."""
        return np.exp(-np.sum((o - self.centres) ** 2, axis=1) / BETA)

    def step(self, observation: np.ndarray | None = None) -> np.ndarray:
        """Advance the CPG; joint targets (action order). Open loop: ignores
        ``observation``."""
        self._advance()
        k, kd = self.kernels(self.o), self.kernels(self.history[0])
        assert self.weights is not None
        now, late = self.weights @ k, self.weights @ kd  # per joint type (or joint)
        q = self.offsets + np.where(self.delayed, late[self.types], now[self.types])
        self.activity = np.concatenate([k, kd])
        return np.clip(q, self.lower, self.upper)


@dataclass
class PIBB:
    """Policy improvement with black-box optimisation (the update of §3).

    Attributes:
        theta: parameters (any shape).
        sigma0: initial exploration std (0.02 for walking).
        rollouts: rollouts per iteration (8).
        h: temperature (10).
        decay: σ decay per iteration (0.995).
        boost: σ multiplier in iteration 1 (2).
    """

    theta: np.ndarray
    sigma0: float = 0.02
    rollouts: int = 8
    h: float = 10.0
    decay: float = 0.995
    boost: float = 2.0
    iteration: int = 0

    def sigma(self) -> float:
        """σ of the current iteration (0 in iteration 0)."""
        if self.iteration == 0:
            return 0.0
        s = self.sigma0 * self.decay**self.iteration
        return self.boost * s if self.iteration == 1 else s

    def ask(self, rng: np.random.Generator) -> list[np.ndarray]:
        """The noise ε_k of each rollout of this iteration."""
        return [rng.normal(0.0, 1.0, self.theta.shape) * self.sigma() for _ in range(self.rollouts)]

    def tell(self, noises: list[np.ndarray], fitness: np.ndarray) -> np.ndarray:
        """θ ← θ + Σ p_k ε_k; returns the probabilities p."""
        j = np.asarray(fitness, dtype=float)
        span = j.max() - j.min()
        ratio = (j - j.min()) / span if span > 0 else np.zeros_like(j)
        s = np.exp(self.h * ratio)
        p = s / s.sum()
        self.theta = self.theta + sum(pk * e for pk, e in zip(p, noises, strict=True))
        self.iteration += 1
        return p


def initial_weights(spec: OutputSpec, gait: Gait | None = None) -> np.ndarray:
    """Zero offsets from the standing posture (the posture is in ``offsets``):
    one row of 20 per joint type (indirect encoding) or per joint (direct)."""
    return np.zeros((int(gait_encoding(spec, gait)[0].max()) + 1, N_KERNELS))


def for_body(body: Any, period: int, weights: np.ndarray | None = None) -> CpgRbf:  # noqa: ANN401
    """The controller for a robot env: its output spec, and the indirect
    encoding of its ``gait`` where it has leg groups (the direct one otherwise)."""
    return CpgRbf(body.output_spec, period, weights, optional(body, "gait"))


def rollout(  # noqa: ANN001
    env, controller: CpgRbf, steps: int, reward_name: str = "speed"
) -> tuple[float, float, float]:
    """``steps`` control steps of ``controller`` on ``env`` (no reset): the
    mean reward, the mean progress (m/s) and the mean power drawn (W, all
    motors)."""
    rewards, speeds, powers = [], [], []
    for _, info in drive(env, controller.step, None, steps):
        rewards.append(reward(reward_name, info))  # type: ignore[arg-type]
        speeds.append(info["velocity"])
        powers.append(total_power(info))
    return float(np.mean(rewards)), float(np.mean(speeds)), float(np.mean(powers))


def run_pibb(
    pibb: PIBB,
    rng: np.random.Generator,
    episodes: int,
    episode: Callable[[int, np.ndarray], float],
) -> None:
    """PI^BB over ``episodes`` rollouts back to back: rollout ``e`` runs with
    θ + ε (``episode(e, θ + ε)`` returns its fitness); θ is updated after each
    complete iteration of ``pibb.rollouts`` (a cut-short last one is not)."""
    done = 0
    while done < episodes:
        noises = pibb.ask(rng)[: episodes - done]
        fitness = [episode(done + i, pibb.theta + eps) for i, eps in enumerate(noises)]
        done += len(noises)
        if len(noises) == pibb.rollouts:
            pibb.tell(noises, np.array(fitness))


def train(  # noqa: ANN001
    env,
    episodes: int,
    seed: int = 0,
    steps: int = 30,
    sigma0: float = 0.02,
    h: float = 10.0,
    period: int | None = None,
) -> dict:
    """Learn with PI^BB on ``env`` for ``episodes`` rollouts back to back
    (no simulation reset, as GOLLUM); returns per-episode speeds (cm/s) and
    powers (W) and the final controller. ``period`` is the CPG cycle in steps (default:
    ``steps``, one cycle per rollout). The encoding follows the env's
    ``gait`` (MORF's tripods, the amputated MORF's trot), or is direct (one
    row of W per joint of its ``output_spec``) for a body without one."""
    rng = np.random.default_rng(seed)
    env.reset(seed=seed)
    controller = for_body(env.unwrapped, period or steps)
    pibb = PIBB(initial_weights(controller.spec, controller.gait), sigma0, h=h)
    speeds: list[float] = []
    powers: list[float] = []

    def episode(_: int, theta: np.ndarray) -> float:
        controller.weights = theta
        fitness, _v, power = rollout(env, controller, steps)
        speeds.append(100.0 * fitness)
        powers.append(power)
        return fitness

    run_pibb(pibb, rng, episodes, episode)
    controller.weights = pibb.theta
    return {"speeds": speeds, "powers": powers, "controller": controller, "pibb": pibb}


def fine_tune(  # noqa: ANN001
    schedule, reward_name: str, seed: int, directory: Path, steps: int = 30
) -> Evaluations:
    """PI^BB through ``schedule`` on one env never reset (the condition
    switches at its episode, as GOLLUM's loop does), one rollout per episode;
    at every segment end the frozen controller (θ, no noise) walks
    :data:`gollum.learning.evaluate.EVALUATION_STEPS` steps on each distinct
    condition on a separate env. Writes ``records.csv`` (per episode:
    condition, progress, reward) and ``evaluation.json`` in ``directory``."""
    directory.mkdir(parents=True, exist_ok=True)
    (directory / RECORDS).unlink(missing_ok=True)
    rng = np.random.default_rng(seed)
    env = make_env(DEFAULT_ROBOT, schedule.at(0))
    env.reset(seed=seed)
    controller = for_body(env, steps)
    pibb = PIBB(initial_weights(controller.spec, controller.gait))
    evaluations = Evaluations.empty(schedule)
    ends = set(segment_ends(schedule))

    def episode(e: int, theta: np.ndarray) -> float:
        condition = schedule.at(e)
        if condition != env.condition:
            env.set_condition(condition)
        controller.weights = theta
        r, v, _ = rollout(env, controller, steps, reward_name)
        record = {
            "episode": e,
            "condition": condition.label,
            "learn/reward": r,
            "learn/speed_cm_s": 100.0 * v,
            "growth/active": 0,
            "growth/event": "none",
        }
        append_record(directory, record)
        if e + 1 in ends:
            evaluations.episodes.append(e + 1)
            evaluations.results.append(
                [_frozen(pibb.theta, c, reward_name, seed, steps) for c in evaluations.conditions]
            )
            evaluations.owners.append([0] * len(evaluations.conditions))
        return r

    run_pibb(pibb, rng, schedule.episodes, episode)
    env.close()
    evaluations.save(directory)
    return evaluations


def _frozen(theta: np.ndarray, condition, reward_name: str, seed: int, period: int) -> Evaluation:  # noqa: ANN001
    """The CPG-RBF with weights θ on ``condition``, learning off."""
    env = make_env(DEFAULT_ROBOT, condition)
    try:
        env.reset(seed=seed)
        r, v, _ = rollout(env, for_body(env, period, theta.copy()), EVALUATION_STEPS, reward_name)
    finally:
        env.close()
    return Evaluation(r, 100.0 * v, (1.0,))
