"""Deep-RL controllers saved in formats that cannot carry code.

stable-baselines3's ``model.save`` zip and ``VecNormalize.save`` are pickles
(cloudpickle): loading one someone sent runs whatever it holds. So a trained
PPO or DroQ policy is kept as

- ``ppo.pt`` / ``droq.pt``: its weights, a state dict of tensors, read back
  with ``torch.load(weights_only=True)`` (tensors and plain containers only);
- ``ppo.json`` / ``droq.json``: the policy's keyword arguments;
- ``ppo_normalization.npz``: PPO's observation statistics of VecNormalize as
  arrays (mean, var, clip, epsilon), read with ``allow_pickle=False``;

and the policy is rebuilt from the robot's spaces and loaded with those
weights. A folder that holds only the pickled files of an older gollum is
refused with the command that converts it once (:func:`convert`), which
says that it trusts the files.
"""

from __future__ import annotations

import io
import json
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from gollum.atomic import write_bytes, write_json, write_npz

PICKLED = {"ppo": ("ppo.zip", "vecnormalize.pkl"), "droq": ("droq.zip",)}
"""The pickle files older versions saved, per algorithm."""


class PickledControllerError(ValueError):
    """A controller folder holds only pickles, which are never loaded unasked."""


def policy_file(algorithm: str) -> str:
    """The weights file of ``algorithm``'s policy (the controller file)."""
    return f"{algorithm}.pt"


def refuse_pickles(folder: Path) -> None:
    """A clear error if ``folder`` holds an older gollum's pickled controller."""
    pickled = [n for names in PICKLED.values() for n in names if (folder / n).exists()]
    if pickled:
        raise PickledControllerError(
            f"{folder} holds a controller saved as pickles ({', '.join(pickled)}), which can "
            "run code when loaded; if you trust where it came from, convert it once with "
            f"`gollum convert-controller {folder} --trust`"
        )


def save(folder: Path, algorithm: str, model: Any, vec: Any = None) -> None:  # noqa: ANN401
    """Keep ``model``'s policy (and ``vec``'s observation statistics) in ``folder``."""
    import torch

    buffer = io.BytesIO()
    torch.save(model.policy.state_dict(), buffer)
    write_bytes(folder / policy_file(algorithm), buffer.getvalue())
    kwargs = {k: v for k, v in model.policy_kwargs.items() if isinstance(v, (int, float, list))}
    write_json(folder / f"{algorithm}.json", {"algorithm": algorithm, "policy_kwargs": kwargs})
    if vec is not None:
        write_npz(
            folder / f"{algorithm}_normalization.npz",
            {
                "mean": np.asarray(vec.obs_rms.mean),
                "var": np.asarray(vec.obs_rms.var),
                "clip": np.array(vec.clip_obs),
                "epsilon": np.array(vec.epsilon),
            },
        )


def load(
    folder: Path,
    algorithm: str,
    env: Any,  # noqa: ANN401
) -> tuple[Any, Callable[[np.ndarray], np.ndarray]]:
    """(policy, observation normalisation) of ``algorithm`` saved in
    ``folder``, rebuilt for ``env``'s spaces (the env it was trained in).
    Never unpickles."""
    import torch

    weights = folder / policy_file(algorithm)
    if not weights.is_file():
        refuse_pickles(folder)
        raise FileNotFoundError(f"no {weights.name} in {folder} (write it with gollum compare)")
    settings = json.loads((folder / f"{algorithm}.json").read_text())
    policy = _policy(algorithm, env, settings.get("policy_kwargs", {}))
    try:
        state = torch.load(weights, map_location="cpu", weights_only=True)
        policy.load_state_dict(state)
    except Exception as e:  # noqa: BLE001 - whatever a damaged or foreign file breaks
        raise ValueError(f"{weights}: not a {algorithm} policy of this robot ({e})") from None
    policy.set_training_mode(False)
    return policy, _normalization(folder / f"{algorithm}_normalization.npz")


def _policy(algorithm: str, env: Any, kwargs: dict[str, Any]) -> Any:  # noqa: ANN401
    """A fresh policy of ``algorithm`` for ``env``'s spaces, as the model built it."""
    if algorithm == "ppo":
        from stable_baselines3.common.policies import ActorCriticPolicy

        return ActorCriticPolicy(env.observation_space, env.action_space, lambda _: 0.0, **kwargs)
    if algorithm == "droq":
        from gollum.baselines.droq import DroQPolicy

        return DroQPolicy(env.observation_space, env.action_space, lambda _: 0.0, **kwargs)
    raise ValueError(f"unknown algorithm {algorithm!r}")


def actor(algorithm: str, policy: Any) -> tuple[Any, Callable[[Any], Any]]:  # noqa: ANN401
    """A loaded policy's actor as (its hidden MLP, a ``Sequential``; the head
    from the MLP's last activations to the action in [−1, 1]): PPO's mean
    action clipped, as its rollout clips it; DroQ's mean through tanh, its
    squashed deterministic action."""
    import torch

    if algorithm == "ppo":
        return policy.mlp_extractor.policy_net, lambda z: policy.action_net(z).clamp(-1.0, 1.0)
    return policy.actor.latent_pi, lambda z: torch.tanh(policy.actor.mu(z))


def _normalization(path: Path) -> Callable[[np.ndarray], np.ndarray]:
    """VecNormalize's observation normalisation from ``path`` (the identity
    without one)."""
    if not path.is_file():
        return lambda obs: obs
    with np.load(path, allow_pickle=False) as f:
        mean, var = f["mean"], f["var"]
        clip, eps = float(f["clip"]), float(f["epsilon"])
    return lambda obs: np.clip((obs - mean) / np.sqrt(var + eps), -clip, clip)


def convert(folder: Path, algorithm: str, trust: bool) -> Path:
    """Rewrite the pickled controller of an older gollum in ``folder`` as
    :func:`save` does. Unpickling runs whatever the files hold: refused
    unless ``trust`` says the files are trusted."""
    if not trust:
        raise PickledControllerError(
            f"converting {folder} loads its pickles, which can run code: pass --trust only "
            "for files you made or trust"
        )
    names = PICKLED[algorithm]
    if algorithm == "ppo":
        import pickle

        from stable_baselines3 import PPO

        model = PPO.load(folder / names[0], device="cpu")
        with open(folder / names[1], "rb") as f:
            vec = pickle.load(f)  # noqa: S301 -- the user said they trust it
        save(folder, algorithm, model, vec)
    else:
        from gollum.baselines.droq import DroQ

        save(folder, algorithm, DroQ.load(folder / names[0], device="cpu"))
    return folder / policy_file(algorithm)
