"""The neural-activity figure (paper Figure "method"): FB, I', I, C, B, PM, M.

Subnetwork 0 is drawn in grey scale, the others in colour, one panel per
layer, with the time axis in seconds at the control rate.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from gollum.network.control import GollumNetwork  # noqa: E402
from gollum.network.structure import NEURONS_PER_SUBNETWORK  # noqa: E402

LAYERS = ("FB", "I_prime", "I", "C", "B", "PM", "M")
LABELS = {"I_prime": "I'"}


def record(net: GollumNetwork, feedback: np.ndarray) -> dict[str, np.ndarray]:
    """Step ``net`` through ``feedback`` (T × F); return signal → (T × dim)."""
    rows = []
    for fb in feedback:
        net.step(fb)
        rows.append(net.signals)
    return {k: np.array([r[k] for r in rows]) for k in rows[0]}


def _neuron_colours(n: int) -> list[tuple[float, ...]]:
    grey = plt.get_cmap("Greys")
    colour = plt.get_cmap("viridis")
    out: list[tuple[float, ...]] = []
    for i in range(n):
        sub, pos = divmod(i, NEURONS_PER_SUBNETWORK)
        shade = 0.45 + 0.15 * pos
        if sub == 0:
            out.append(grey(shade))
        else:
            out.append(colour((sub - 1 + pos / NEURONS_PER_SUBNETWORK) / max(1, n // 4 - 1)))
    return out


def plot_activity(
    signals: dict[str, np.ndarray], path: str | Path, rate_hz: float = 20.0, title: str = ""
) -> Path:
    """Draw one panel per layer and save as PNG; return the path."""
    t = np.arange(len(signals["C"])) / rate_hz
    n = signals["C"].shape[1]
    colours = _neuron_colours(n)
    fig, axes = plt.subplots(len(LAYERS), 1, figsize=(10, 12), sharex=True)
    for ax, name in zip(axes, LAYERS, strict=True):
        data = signals[name]
        per_neuron = data.shape[1] == n
        for i in range(data.shape[1]):
            c = colours[i] if per_neuron else plt.get_cmap("tab10")(i % 10)
            label = f"{LABELS.get(name, name)}{i + 1}" if data.shape[1] <= 8 else None
            ax.plot(t, data[:, i], color=c, lw=1.4, label=label)
        ax.set_ylabel(LABELS.get(name, name), rotation=0, ha="right", va="center")
        ax.grid(alpha=0.3)
        if data.shape[1] <= 8:
            ax.legend(loc="upper right", ncol=8, fontsize=7, frameon=False)
    axes[-1].set_xlabel("time (s)")
    fig.suptitle(title or "GOLLUM neural activity")
    from gollum.viz.plots import save_figure

    return save_figure(fig, Path(path))


def run_activity(run_dir: str | Path, first: int, last: int, rate_hz: float = 20.0) -> Path:
    """The layer signals of episodes ``first`` … ``last`` of a run recorded
    with ``record_activity`` (Figure "method" for that stretch)."""
    run_dir = Path(run_dir)
    files = [run_dir / "activity" / f"episode_{e:05d}.npz" for e in range(first, last + 1)]
    missing = [f.name for f in files if not f.exists()]
    if missing:
        raise FileNotFoundError(
            f"{run_dir}: no recorded activity for {missing[0]} (run with --record-activity)"
        )
    parts = [dict(np.load(f)) for f in files]
    n = max(p["C"].shape[1] for p in parts)
    signals = {}
    for key in parts[0]:
        rows = [p[key] for p in parts]
        if rows[0].ndim == 2 and rows[0].shape[1] != parts[0]["FB"].shape[1] and key != "M":
            rows = [np.pad(r, ((0, 0), (0, n - r.shape[1]))) for r in rows]  # grown later
        signals[key] = np.concatenate(rows)
    if signals["FB"].shape[1] == 21:
        signals["FB"] = signals["FB"][:, [0, 19, 20]]  # pitch, hue mean, hue std
    return plot_activity(
        signals,
        run_dir / "figures" / f"activity_{first}-{last}.png",
        rate_hz,
        title=f"episodes {first}–{last}",
    )
