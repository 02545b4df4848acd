"""What ``gollum demo`` runs."""

from __future__ import annotations

from pathlib import Path

from gollum.network.examples import pitch_schedule, two_skill_network
from gollum.viz.activity import plot_activity, record


def network_demo(out: Path) -> Path:
    """Run the two-skill example network through a level → slope → level
    pitch schedule and save its neural-activity figure; return the PNG path."""
    net = two_skill_network()
    feedback = pitch_schedule(n_steps=160, switch_on=40, switch_off=100)
    net.reset(feedback[0])
    signals = record(net, feedback)
    return plot_activity(
        signals,
        out / "neural_activity.png",
        title="Two skills: level (grey) → slope 0.2 rad (colour) → level",
    )
