"""``gollum imitate``: fit a demonstration, replay it on the robot, and write
the run directory (network, scores, replay, figure, video)."""

from __future__ import annotations

import time
from dataclasses import asdict, replace
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np

import gollum.envs  # noqa: F401 - registers the robots
from gollum.atomic import write_json, write_npz
from gollum.demonstration.demonstration import Demonstration, load
from gollum.demonstration.fit import Imitation, ImitationConfig, imitate
from gollum.demonstration.replay import film, on_robot
from gollum.network import save

SUMMARY = "imitation.json"
"""The run's scores, timing and taught sequence (read by ``gollum explain``)."""


def make_robot(env_id: str, **render: Any) -> Any:  # noqa: ANN401
    """The unwrapped robot ``env_id`` (a clear error for an unknown one)."""
    try:
        return gym.make(env_id, **render).unwrapped
    except gym.error.Error as e:
        raise ValueError(f"unknown robot {env_id!r} ({e})") from None


def summary(fit: Imitation, demo: Demonstration, cfg: ImitationConfig) -> dict[str, Any]:
    """What ``imitation.json`` holds."""
    return {
        "env_id": demo.env_id,
        "joints": list(demo.joint_names),
        "context_names": list(fit.context_names),
        "tau": fit.tau,
        "period_steps": fit.period_steps,
        "lead": fit.lead,
        "subnetworks": fit.network.n_subnetworks,
        "segments": fit.segments,
        "sequence": [{"segment": s["segment"], "skill": s["skill"]} for s in fit.segments],
        "windows": [list(w) for w in fit.windows],
        "iterations": len(fit.history) - 1,
        "history_rms_rad": fit.history,
        "fit_seconds": fit.fit_seconds,
        "config": asdict(cfg),
    }


def imitate_run(
    demo_path: str | Path,
    out: str | Path,
    env_id: str | None = None,
    video: bool = True,
    config: ImitationConfig | None = None,
) -> dict[str, Any]:
    """Fit ``demo_path`` on its robot (or ``env_id``), replaying it there until
    every segment is within the tolerance; write ``out``/network.npz,
    imitation.json, replay.npz, fit.png and (``video``) video.mp4. Returns
    the summary."""
    cfg = config or ImitationConfig()
    demo = load(demo_path)
    env_id = env_id or demo.env_id
    if not env_id:
        raise ValueError(f"{demo_path}: no robot recorded in it; say which with --env")
    env = make_robot(env_id)
    demo = replace(demo.at_rate(1.0 / env.dt), env_id=env_id)
    start = time.perf_counter()
    fit = imitate(demo, env.output_spec, on_robot(env), cfg)
    out = Path(out)
    info = summary(fit, demo, cfg) | {"total_seconds": time.perf_counter() - start}
    save(fit.network, out / "network.npz")
    write_npz(
        out / "replay.npz",
        {
            "time": demo.time,
            "q_demo": demo.q,
            "q_replay": fit.q_replay,
            "selected": fit.selected,
            "context": fit.context,
        },
    )
    plot_fit(demo, fit, out / "fit.png")
    if video:
        robot = make_robot(env_id, render_mode="rgb_array")
        info["video"] = str(film(robot, fit.network, fit.context, fit.lead, out / "video.mp4"))
        robot.close()
    env.close()
    write_json(out / SUMMARY, info)
    return info


def plot_fit(demo: Demonstration, fit: Imitation, path: Path, joints: int = 4) -> Path:
    """Demonstrated and replayed angles of the ``joints`` that move most,
    the segments shaded and labelled with their skill and RMS error."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from gollum.viz.plots import save_figure

    order = np.argsort(-np.ptp(demo.q, axis=0))[:joints]
    fig, axes = plt.subplots(len(order), 1, figsize=(10, 1.8 * len(order) + 0.6), sharex=True)
    for ax, j in zip(np.atleast_1d(axes), order, strict=True):
        ax.plot(demo.time, demo.q[:, j], color="0.2", lw=1.5, label="demonstration")
        ax.plot(demo.time, fit.q_replay[:, j], color="tab:red", lw=1, label="GOLLUM replay")
        ax.set_ylabel(f"{demo.joint_names[j]}\n(rad)", fontsize=8)
        for s in fit.segments:
            t0, t1 = demo.time[s["start"]], demo.time[s["stop"] - 1]
            ax.axvspan(t0, t1, color=f"C{s['skill']}", alpha=0.12, lw=0)
            if ax is np.atleast_1d(axes)[0]:
                label = f"{s['segment']}: skill {s['skill']}, {s['rms_rad']:.3f} rad"
                ax.text(
                    (t0 + t1) / 2,
                    1.02,
                    label,
                    transform=ax.get_xaxis_transform(),
                    ha="center",
                    va="bottom",
                    fontsize=7,
                )
    np.atleast_1d(axes)[0].legend(loc="lower right", fontsize=7)
    np.atleast_1d(axes)[-1].set_xlabel("time (s)")
    fig.tight_layout()
    return save_figure(fig, path)
