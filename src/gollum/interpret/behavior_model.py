"""The behaviour model: skills, their internal states and the transitions
between them, each annotated with the feedback that triggers it
(paper Fig. interpretation c).

Read from κ (which transitions exist) and I' (what triggers them): a
transition C_k → C_i out of a branch fires when I'_i is high, and
I'_i = σ(W_Ip[i]·FB + b_Ip[i]), so the largest |W_Ip[i, j]| name the feedback
signals that select the target skill and the sign says in which direction.
Each skill also reports its rhythm: its τ and the control steps of one gait
cycle at that τ (:func:`gollum.network.timing.ring_period`; at 20 Hz, 22
steps is 0.9 Hz).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from gollum.atomic import write_figure, write_json, write_text
from gollum.network.control import GollumNetwork
from gollum.network.structure import NEURONS_PER_SUBNETWORK
from gollum.network.timing import ring_period


def behavior_model(
    net: GollumNetwork, feedback_names: tuple[str, ...] | None = None, top: int = 3
) -> dict[str, Any]:
    """Skills (with templates and rhythm), internal transitions and skill
    transitions."""
    names = feedback_names or tuple(f"fb{i}" for i in range(net.n_feedback))
    k = net.n_subnetworks
    templates = net.params.W_O.reshape(k, NEURONS_PER_SUBNETWORK, -1).mean(axis=1)
    taus = net.taus
    skills = [
        {
            "id": s,
            "states": list(range(s * NEURONS_PER_SUBNETWORK, (s + 1) * NEURONS_PER_SUBNETWORK)),
            "template": {n: round(float(v), 4) for n, v in zip(names, templates[s], strict=True)},
            "tau": round(float(taus[s]), 4),
            "cycle_steps": round(ring_period(float(taus[s]), min(k, 2)), 1),
        }
        for s in range(k)
    ]
    branches = net.structure.branches()
    sub = net.structure.subnetwork_of()
    transitions = []
    for src, dst in zip(*np.nonzero(net.structure.kappa), strict=True):
        entry: dict[str, Any] = {
            "from": int(src),
            "to": int(dst),
            "from_skill": int(sub[src]),
            "to_skill": int(sub[dst]),
            "feedback_dependent": bool(branches[src]),
        }
        if branches[src]:
            w = net.params.W_Ip[dst]
            order = np.argsort(-np.abs(w))[:top]
            entry["trigger"] = [
                {"feedback": names[j], "weight": round(float(w[j]), 3)} for j in order
            ]
            entry["bias"] = round(float(net.params.b_Ip[dst]), 3)
        transitions.append(entry)
    return {"skills": skills, "transitions": transitions}


def to_dot(model: dict[str, Any]) -> str:
    """Graphviz DOT: one cluster per skill, triggers on the edges."""
    lines = ["digraph gollum {", "  rankdir=LR; node [shape=circle];"]
    for s in model["skills"]:
        lines.append(f'  subgraph cluster_{s["id"]} {{ label="skill {s["id"]}";')
        lines.extend(f"    C{i};" for i in s["states"])
        lines.append("  }")
    for t in model["transitions"]:
        label = ""
        if t.get("trigger"):
            label = "\\n".join(f"{x['feedback']} {x['weight']:+.2f}" for x in t["trigger"])
        style = ", color=red" if t["from_skill"] != t["to_skill"] else ""
        lines.append(f'  C{t["from"]} -> C{t["to"]} [label="{label}"{style}];')
    lines.append("}")
    return "\n".join(lines) + "\n"


def plot_behavior_model(model: dict[str, Any], path: Path) -> Path:
    """Skills as rings of states on a circle; red arrows switch skills."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    k = len(model["skills"])
    centres = {
        s["id"]: (
            3.0 * np.cos(2 * np.pi * s["id"] / max(k, 1)),
            3.0 * np.sin(2 * np.pi * s["id"] / max(k, 1)),
        )
        for s in model["skills"]
    }
    pos = {}
    for s in model["skills"]:
        cx, cy = centres[s["id"]] if k > 1 else (0.0, 0.0)
        for j, i in enumerate(s["states"]):
            a = np.pi / 2 - 2 * np.pi * j / NEURONS_PER_SUBNETWORK
            pos[i] = (cx + np.cos(a), cy + np.sin(a))
    fig, ax = plt.subplots(figsize=(6, 6))
    for t in model["transitions"]:
        (x0, y0), (x1, y1) = pos[t["from"]], pos[t["to"]]
        switch = t["from_skill"] != t["to_skill"]
        ax.annotate(
            "",
            (x1, y1),
            (x0, y0),
            arrowprops={
                "arrowstyle": "->",
                "color": "red" if switch else "0.4",
                "lw": 1.5 if switch else 1,
                "shrinkA": 10,
                "shrinkB": 10,
                "connectionstyle": "arc3,rad=0.15",
            },
        )
        if switch and t.get("trigger"):
            x = t["trigger"][0]
            ax.text(
                (x0 + x1) / 2,
                (y0 + y1) / 2,
                f"{x['feedback']} {x['weight']:+.1f}",
                fontsize=7,
                color="red",
            )
    for i, (x, y) in pos.items():
        ax.add_patch(plt.Circle((x, y), 0.25, color="tab:blue", alpha=0.8))
        ax.text(x, y, f"C{i}", ha="center", va="center", fontsize=7, color="w")
    for s in model["skills"]:
        cx, cy = centres[s["id"]] if k > 1 else (0.0, 0.0)
        rhythm = f"τ {s['tau']:.2f}, {s['cycle_steps']:.0f} steps/cycle"
        ax.text(cx, cy, f"skill {s['id']}\n{rhythm}", ha="center", va="center", fontsize=8)
    if model.get("sequence"):
        taught = " → ".join(f"{s['segment']} (skill {s['skill']})" for s in model["sequence"])
        ax.set_title(f"taught sequence: {taught}", fontsize=8)
    ax.set_aspect("equal")
    ax.axis("off")
    ax.autoscale()
    write_figure(fig, path, bbox_inches="tight")
    plt.close(fig)
    return path


def explain(
    net: GollumNetwork,
    out: Path,
    feedback_names: tuple[str, ...] | None = None,
    sequence: list[dict[str, Any]] | None = None,
) -> dict:
    """Write behavior_model.json / .dot / .png into ``out``; return the model.
    ``sequence`` (a taught demonstration's segments and their skills) is kept
    in the model and written under the figure."""
    model = behavior_model(net, feedback_names)
    if sequence is not None:
        model["sequence"] = sequence
    out.mkdir(parents=True, exist_ok=True)
    write_json(out / "behavior_model.json", model)
    write_text(out / "behavior_model.dot", to_dot(model))
    plot_behavior_model(model, out / "behavior_model.png")
    return model
