"""Rewards and returns (paper §Experiments).

Both rewards are computed from the env's ``info`` only (odometry velocity and
per-motor electrical power), never from hidden simulator state.

- speed: r = v, the forward speed along the heading (m/s);
- inverse cost of transport: r = m g v / Σ_u P_u (m = 4.7 kg), with the
  electrical power P_u of each motor.

Returns over an episode of T steps:

- ``horizon`` (paper): R[t] = Σ_{τ=t}^{t+H} r[τ], H = 14, and for the cost
  of transport R[t] = Σ_{τ=t}^{t+H} r[τ] + min_{τ∈[t,t+H]} r[τ]; steps whose
  horizon runs past the episode are cut short (and left out of learning);
- ``mean_to_end`` (authors' code): R[t] = mean(r[t:]) (plus the min term for
  the cost of transport).
"""

from __future__ import annotations

from typing import Any, Literal

import numpy as np

GRAVITY = 9.81
ROBOT_MASS = 4.7
RewardName = Literal["speed", "cot"]
ReturnMode = Literal["horizon", "mean_to_end"]


def speed_reward(info: dict[str, Any]) -> float:
    """r = v (m/s)."""
    return float(info["velocity"])


def inverse_cot_reward(info: dict[str, Any], mass: float = ROBOT_MASS) -> float:
    """r = m g v / Σ P_u (dimensionless); 0 when no power is drawn."""
    power = float(np.sum(info["power"]))
    return mass * GRAVITY * float(info["velocity"]) / power if power > 1e-6 else 0.0


REWARDS = {"speed": speed_reward, "cot": inverse_cot_reward}


def reward(name: RewardName, info: dict[str, Any]) -> float:
    """The reward called ``name`` of one step."""
    try:
        return REWARDS[name](info)
    except KeyError:
        raise ValueError(f"unknown reward {name!r}; choose one of {sorted(REWARDS)}") from None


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
