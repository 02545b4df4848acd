"""DroQ (Hiraoka et al., ICLR 2022) as a small subclass of stable-baselines3 SAC.

From Stable-Baselines3 2.9's SAC source and Hiraoka et al.: SB3's SAC with
``gradient_steps=20`` has three departures from DroQ, fixed here:

1. critics are Linear → Dropout(0.01) → LayerNorm → ReLU (``DroQCritic``);
2. dropout stays ON in the target critic (SB3 puts targets in eval mode);
3. one actor and temperature update per env step (``policy_delay`` = UTD)
   with a mean-Q actor loss (SB3: every gradient step, min-Q).
Everything else is SAC: min-target over 2 critics, entropy backup, polyak
update after every critic step (as in the REDQ/DroQ code).
"""

from __future__ import annotations

from typing import Any

import numpy as np
import torch as th
from stable_baselines3 import SAC
from stable_baselines3.common.policies import ContinuousCritic
from stable_baselines3.common.preprocessing import get_action_dim
from stable_baselines3.common.torch_layers import create_mlp
from stable_baselines3.common.utils import polyak_update
from stable_baselines3.sac.policies import SACPolicy
from torch import nn
from torch.nn import functional as F


def _dropout(rate: float) -> Any:  # noqa: ANN401
    """A Dropout "class" for create_mlp, which passes the feature count to it."""
    return lambda _features: nn.Dropout(rate)


class DroQCritic(ContinuousCritic):
    """Q networks with Dropout + LayerNorm after every hidden linear layer."""

    def __init__(
        self,
        observation_space: Any,  # noqa: ANN401
        action_space: Any,  # noqa: ANN401
        net_arch: list[int],
        features_extractor: Any,  # noqa: ANN401
        features_dim: int,
        activation_fn: type[nn.Module] = nn.ReLU,
        dropout_rate: float = 0.01,
        **kwargs: Any,  # noqa: ANN401
    ) -> None:
        super().__init__(
            observation_space,
            action_space,
            net_arch,
            features_extractor,
            features_dim,
            activation_fn,
            **kwargs,
        )
        in_dim = features_dim + get_action_dim(action_space)
        self.q_networks = []
        for idx in range(self.n_critics):
            layers = create_mlp(
                in_dim,
                1,
                net_arch,
                activation_fn,
                post_linear_modules=[_dropout(dropout_rate), nn.LayerNorm],
            )
            q_net = nn.Sequential(*layers)
            self.add_module(f"qf{idx}", q_net)
            self.q_networks.append(q_net)


class DroQPolicy(SACPolicy):
    """SAC policy with :class:`DroQCritic` and a target critic kept in train mode."""

    def __init__(self, *args: Any, dropout_rate: float = 0.01, **kwargs: Any) -> None:  # noqa: ANN401
        self.dropout_rate = dropout_rate
        super().__init__(*args, **kwargs)

    def make_critic(self, features_extractor=None) -> ContinuousCritic:  # noqa: ANN001
        kwargs = self._update_features_extractor(self.critic_kwargs, features_extractor)
        return DroQCritic(dropout_rate=self.dropout_rate, **kwargs).to(self.device)

    def _build(self, lr_schedule) -> None:  # noqa: ANN001
        super()._build(lr_schedule)
        self.critic_target.set_training_mode(True)  # dropout on in the target (DroQ)

    def set_training_mode(self, mode: bool) -> None:
        super().set_training_mode(mode)
        self.critic_target.set_training_mode(True)


class DroQ(SAC):
    """SAC with DroQ's update schedule (see the module docstring)."""

    def __init__(self, *args: Any, policy_delay: int = 20, **kwargs: Any) -> None:  # noqa: ANN401
        self.policy_delay = policy_delay
        self.actor_updates = 0
        self.critic_updates = 0
        super().__init__(*args, **kwargs)

    def train(self, gradient_steps: int, batch_size: int = 64) -> None:
        self.policy.set_training_mode(True)
        optimizers = [self.actor.optimizer, self.critic.optimizer]
        if self.ent_coef_optimizer is not None:
            optimizers.append(self.ent_coef_optimizer)
        self._update_learning_rate(optimizers)
        critic_losses, actor_losses = [], []
        for step in range(gradient_steps):
            data = self.replay_buffer.sample(batch_size, env=self._vec_normalize_env)  # type: ignore[union-attr]
            discounts = data.discounts if data.discounts is not None else self.gamma
            ent_coef = self._ent_coef()
            with th.no_grad():
                next_actions, next_log_prob = self.actor.action_log_prob(data.next_observations)
                next_q = th.cat(self.critic_target(data.next_observations, next_actions), dim=1)
                next_q = th.min(next_q, dim=1, keepdim=True)[0] - ent_coef * next_log_prob.reshape(
                    -1, 1
                )
                target = data.rewards + (1 - data.dones) * discounts * next_q
            current = self.critic(data.observations, data.actions)
            losses = [F.mse_loss(q, target) for q in current]
            critic_loss = 0.5 * th.stack(losses).sum()
            self.critic.optimizer.zero_grad()
            critic_loss.backward()
            self.critic.optimizer.step()
            polyak_update(self.critic.parameters(), self.critic_target.parameters(), self.tau)
            self.critic_updates += 1
            critic_losses.append(float(critic_loss.detach()))
            if (step + 1) % self.policy_delay == 0 or step == gradient_steps - 1:
                actor_losses.append(self._update_actor(data.observations))
        self._n_updates += gradient_steps
        self.logger.record("train/critic_loss", np.mean(critic_losses))
        if actor_losses:
            self.logger.record("train/actor_loss", np.mean(actor_losses))

    def _ent_coef(self) -> th.Tensor:
        if self.ent_coef_optimizer is not None and self.log_ent_coef is not None:
            return th.exp(self.log_ent_coef.detach())
        return self.ent_coef_tensor

    def _update_actor(self, observations: th.Tensor) -> float:
        """One actor (mean-Q loss) and temperature update."""
        actions_pi, log_prob = self.actor.action_log_prob(observations)
        log_prob = log_prob.reshape(-1, 1)
        if self.ent_coef_optimizer is not None and self.log_ent_coef is not None:
            assert isinstance(self.target_entropy, float)
            loss = -(self.log_ent_coef * (log_prob + self.target_entropy).detach()).mean()
            self.ent_coef_optimizer.zero_grad()
            loss.backward()
            self.ent_coef_optimizer.step()
        q_pi = th.cat(self.critic(observations, actions_pi), dim=1).mean(dim=1, keepdim=True)
        actor_loss = (self._ent_coef() * log_prob - q_pi).mean()
        self.actor.optimizer.zero_grad()
        actor_loss.backward()
        self.actor.optimizer.step()
        self.actor_updates += 1
        return float(actor_loss.detach())
