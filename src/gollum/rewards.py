"""Rewards and returns (paper §Experiments).

The env computes the reward terms of each step in ``info["reward_terms"]``
(as Gymnasium's ant_v5 does), from its odometry and its motors, never from
hidden simulator state; a reward is a small spec that picks one term and
says how its return is formed (:data:`REWARDS`):

- ``speed``: r = v, the progress along the commanded direction (m/s), the
  term ``progress``;
- ``cot``: the inverse cost of transport r = m g v / (Σ_u P_u + P_s) (m the
  robot's mass, P_u the electrical power of motor u, P_s what the robot
  draws at rest), the term ``inverse_cot`` (:func:`inverse_cot`); its return
  adds the episode's minimum (paper). The paper's r has no P_s; without it
  a step on which the body flies (the servos carry only their legs, Σ P
  0.5–1.3 W) pays 20–55 times a walking step, and a learner is paid for
  lunging (docs/results_analysis.md). MORF's P_s is its 18 XM430s'
  standby draw, 12 V × 40 mA each = 8.64 W (ROBOTIS e-Manual, XM430-W350:
  standby current 40 mA); a body without a stated standby draw has P_s = 0;
- ``paper-cot``: the paper's r = m g v / Σ_u P_u, without P_s (the term
  ``inverse_cot_paper``; its return adds the minimum as ``cot``'s): what
  the paper's robot was scored by, so what the conditions are calibrated
  against (``benchmarks/conditions.py``).

Returns over an episode of T steps:

- ``horizon`` (paper): R[t] = Σ_{τ=t}^{t+H} r[τ], H = 14, and for the cost
  of transport R[t] = Σ_{τ=t}^{t+H} r[τ] + min_{τ∈[t,t+H]} r[τ]; steps whose
  horizon runs past the episode are cut short (and left out of learning);
- ``mean_to_end`` (authors' code): R[t] = mean(r[t:]) (plus the min term for
  the cost of transport).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np

GRAVITY = 9.81
RewardName = Literal["speed", "cot", "paper-cot"]
ReturnMode = Literal["horizon", "mean_to_end"]


def inverse_cot(mass: float, velocity: float, power: float) -> float:
    """r = m g v / P (dimensionless) of a robot of ``mass`` kg drawing
    ``power`` W in all (Σ P_u + P_s, or the motors' Σ P_u alone); 0 when
    nothing is drawn."""
    return mass * GRAVITY * float(velocity) / power if power > 1e-6 else 0.0


def cost_of_transport(mass: float, velocity: float, power: float) -> float | None:
    """CoT = P / (m g v) (dimensionless) of a robot of ``mass`` kg drawing
    ``power`` W at ``velocity`` m/s; None when it does not move forward."""
    return float(power) / (mass * GRAVITY * float(velocity)) if velocity > 1e-6 else None


def total_power(info: dict[str, Any]) -> float:
    """Σ_u P_u of one step's ``info["power"]`` (W); NaN for a robot that
    reports no power (the contract's minimal env, docs/robots.md)."""
    power = info.get("power")
    return float(np.add.reduce(power)) if power is not None else math.nan


def reward_terms(
    mass: float, velocity: float, power: np.ndarray, standby: float = 0.0
) -> dict[str, float]:
    """The terms every robot env of GOLLUM reports: ``progress`` (m/s),
    ``inverse_cot`` (of a robot of ``mass`` kg drawing ``standby`` W at rest)
    and ``inverse_cot_paper`` (the paper's, the motors' power alone)."""
    motors = float(np.sum(power))  # once a step, for both terms
    return {
        "progress": float(velocity),
        "inverse_cot": inverse_cot(mass, velocity, motors + standby),
        "inverse_cot_paper": inverse_cot(mass, velocity, motors),
    }


@dataclass(frozen=True)
class Reward:
    """A reward: the term of ``info["reward_terms"]`` it is, and whether its
    return adds the minimum over the horizon (paper, cost of transport)."""

    term: str
    with_min: bool = False


REWARDS: dict[str, Reward] = {
    "speed": Reward("progress"),
    "cot": Reward("inverse_cot", with_min=True),
    "paper-cot": Reward("inverse_cot_paper", with_min=True),
}


def reward_spec(name: str) -> Reward:
    """The reward called ``name`` (a clear error for an unknown one)."""
    try:
        return REWARDS[name]
    except KeyError:
        raise ValueError(f"unknown reward {name!r}; choose one of {sorted(REWARDS)}") from None


def reward(name: RewardName, info: dict[str, Any]) -> float:
    """The reward called ``name`` of one step (its term in ``info``)."""
    term = reward_spec(name).term
    try:
        return float(info["reward_terms"][term])
    except KeyError:
        raise ValueError(
            f"the robot's step info has no reward term {term!r} in info['reward_terms'] "
            "(the env contract: docs/robots.md)"
        ) from None


def returns(
    r: np.ndarray, mode: ReturnMode = "mean_to_end", horizon: int = 14, with_min: bool = False
) -> np.ndarray:
    """Return R[t] for each step of one episode's rewards ``r`` (see module doc)."""
    r = np.asarray(r, dtype=float)
    t_max = len(r)
    if mode == "mean_to_end":
        out = np.cumsum(r[::-1])[::-1] / np.arange(t_max, 0, -1)
        low = np.minimum.accumulate(r[::-1])[::-1]
    elif mode == "horizon":
        cs = np.concatenate([[0.0], np.cumsum(r)])
        end = np.minimum(np.arange(t_max) + horizon + 1, t_max)
        out = cs[end] - cs[:t_max]
        padded = np.concatenate([r, np.full(horizon, np.inf)])
        low = np.lib.stride_tricks.sliding_window_view(padded, horizon + 1).min(axis=1)
    else:
        raise ValueError(f"return mode must be 'horizon' or 'mean_to_end', got {mode!r}")
    return out + low if with_min else out


def complete_steps(t_max: int, mode: ReturnMode, horizon: int, cut: int) -> int:
    """How many leading steps have a return that is not cut short."""
    return t_max - horizon if mode == "horizon" else t_max - cut
