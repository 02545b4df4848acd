"""What ``gollum demo`` (``make demo``) runs: GOLLUM learning to walk."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from gollum.envs import make_env
from gollum.envs.conditions import Condition, Schedule
from gollum.envs.rollout import drive
from gollum.experiments.report import write_report
from gollum.experiments.runner import stamp
from gollum.experiments.summary import summarise
from gollum.learning.loop import RunConfig, learn
from gollum.network import load
from gollum.network.examples import pitch_schedule, two_skill_network
from gollum.runs import read_config
from gollum.viz.activity import plot_activity, record


@dataclass(frozen=True)
class DemoResult:
    """Where the demo's outputs are and what it measured."""

    run_dir: Path
    speeds: dict[str, float]
    final: float
    subnetworks: int
    previous: Path | None = None

    def __str__(self) -> str:
        marks = ", ".join(f"episode {e}: {v:.1f} cm/s" for e, v in self.speeds.items())
        marks = marks or f"final: {self.final:.1f} cm/s"
        return (
            f"GOLLUM learned to walk on the flat floor ({marks}; mean of 10 episodes)\n"
            f"subnetworks: {self.subnetworks}\n"
            f"report:  {self.run_dir / 'report.html'}\n"
            f"figures: {self.run_dir / 'figures'}"
            + (f"\nthe previous demo was kept in {self.previous}" if self.previous else "")
        )


def network_demo(out: Path) -> Path:
    """The two-skill example network through level → slope → level; saves its
    neural-activity figure (paper Figure "method")."""
    net = two_skill_network()
    feedback = pitch_schedule(n_steps=160, switch_on=40, switch_off=100)
    net.reset(feedback[0])
    return plot_activity(
        record(net, feedback),
        out / "neural_activity_two_skills.png",
        title="Two skills: level (grey) → slope 0.2 rad (colour) → level",
    )


def trained_activity(run_dir: Path, steps: int = 80) -> Path:
    """Neural activity of the run's trained network walking on the level
    floor (its robot's)."""
    net = load(run_dir / "network.npz")
    env = make_env(RunConfig.from_json(read_config(run_dir)).env_id)
    obs, _ = env.reset(seed=0)
    net.reset(obs)
    rows = []
    for _ in drive(env, net.step, obs, steps):
        rows.append(net.signals)
    signals = {k: np.array([r[k] for r in rows]) for k in rows[0]}
    signals["FB"] = signals["FB"][:, [0, 19, 20]]  # pitch, hue mean, hue std
    return plot_activity(
        signals,
        run_dir / "figures" / "neural_activity.png",
        title="Trained network walking (FB: pitch, hue mean, hue std)",
    )


def learning_demo(out: Path, episodes: int = 200, seed: int = 0) -> DemoResult:
    """Learn on the flat floor (speed reward) and write the report."""
    previous = None
    if out.exists() and any(out.iterdir()):
        if not (out / "config.json").exists():
            raise ValueError(f"{out} exists and is not a run directory; choose another --out")
        previous = out.with_name(f"{out.name}-{stamp()}")
        out.rename(previous)  # keep the previous demo (and what was written into it)
    learn(RunConfig(Schedule.constant(Condition(), episodes), seed=seed), out)
    trained_activity(out)
    network_demo(out / "figures")
    write_report(out)  # once, with the activity figures
    summary = summarise(out)
    return DemoResult(
        out, summary["speed_cm_s_at"], summary["final_speed_cm_s"], summary["subnetworks"], previous
    )
