"""Figures of a run, from its records alone (paper Figs. expprimarylearning a–d,
expsuplementarylearning, rewardcomparesim)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from gollum.atomic import write_figure  # noqa: E402
from gollum.network.structure import NEURONS_PER_SUBNETWORK  # noqa: E402
from gollum.runs import Records  # noqa: E402


def save_figure(fig, path: Path, **savefig: Any) -> Path:  # noqa: ANN001, ANN401
    """Lay out (tightly, unless the figure has its own layout engine), save
    as PNG atomically (creating folders, never through a link) and close
    ``fig``."""
    if fig.get_layout_engine() is None:
        fig.tight_layout()
    try:
        return write_figure(fig, path, **savefig)
    finally:
        plt.close(fig)


TITLE_PAD = 34
"""Points between an axes and its title, room for the condition labels."""


def _mark_changes(ax, changes: list[tuple[int, str]]) -> None:  # noqa: ANN001
    for episode, label in changes:
        ax.axvline(episode, color="0.6", lw=0.8, ls="--")
        ax.text(
            episode,
            1.01,
            label,
            transform=ax.get_xaxis_transform(),
            rotation=30,
            va="bottom",
            ha="left",
            fontsize=8,
            color="0.3",
        )


def learning_curves(
    curves: dict[str, np.ndarray],
    changes: list[tuple[int, str]],
    path: Path,
    ylabel: str = "speed (cm/s)",
    smooth: int = 10,
) -> Path:
    """Mean and min–max band over seeds (rows) per method, smoothed."""
    fig, ax = plt.subplots(figsize=(9, 4))
    _curves(ax, curves, changes, ylabel, smooth)
    return save_figure(fig, path)


def _curves(  # noqa: ANN001
    ax, curves: dict[str, np.ndarray], changes: list[tuple[int, str]], ylabel: str, smooth: int
) -> None:
    for name, runs in curves.items():
        runs = np.atleast_2d(runs)
        kernel = np.ones(smooth) / smooth
        sm = np.array([np.convolve(r, kernel, mode="valid") for r in runs])
        x = np.arange(sm.shape[1]) + smooth
        band = ", min–max over seeds" if len(runs) > 1 else ""
        line = ax.plot(x, sm.mean(axis=0), label=f"{name} (n={len(runs)}{band})")[0]
        if len(runs) == 1:  # thin: each episode
            every = np.arange(runs.shape[1]) + 1  # episode e ends at e + 1
            ax.plot(every, runs[0], color=line.get_color(), lw=0.6, alpha=0.35)
        else:  # thin: each seed
            ax.plot(x, sm.T, color=line.get_color(), lw=0.5, alpha=0.35)
            ax.fill_between(x, sm.min(axis=0), sm.max(axis=0), alpha=0.15)
    _mark_changes(ax, changes)
    ax.set_xlabel(
        f"episode (thick: running mean of the last {smooth}; thin: each episode, or each seed)"
    )
    ax.set_ylabel(ylabel)
    ax.grid(alpha=0.3)
    ax.legend(loc="best", fontsize=8)  # condition labels sit above the axes


def comparison_figure(
    speeds: dict[str, np.ndarray], energy: dict[str, tuple[np.ndarray, np.ndarray]], path: Path
) -> Path:
    """Left: speed per episode, min–max bands over seeds (rows). Right: each
    seed's speed against its cost of transport at the end (one colour per
    method, as on the left; the mean a large marker)."""
    fig, (ax, ax_cot) = plt.subplots(1, 2, figsize=(12, 4), gridspec_kw={"width_ratios": (2.2, 1)})
    _curves(ax, speeds, [], "speed per gait cycle (cm/s)", 10)
    plotted = 0
    for i, (name, (v, cot)) in enumerate(energy.items()):
        colour = f"C{list(speeds).index(name) if name in speeds else i}"
        paid = np.asarray(cot) > 0  # a log axis: a run at no cost (standing still) is left out
        v, cot = np.asarray(v)[paid], np.asarray(cot)[paid]
        ax_cot.scatter(cot, v, color=colour, alpha=0.5, s=18)
        if len(cot):
            ax_cot.scatter([np.mean(cot)], [np.mean(v)], color=colour, s=90, edgecolor="k")
        plotted += len(cot)
    if plotted:
        ax_cot.set_xscale("log")
    ax_cot.set_xlabel("cost of transport P / (m g v), last 10 episodes")
    ax_cot.set_ylabel("speed (cm/s)")
    ax_cot.grid(alpha=0.3, which="both")
    ax_cot.set_title("faster is up, cheaper is left", fontsize=9)
    return save_figure(fig, path)


def value_figure(rec: Records, path: Path) -> Path:
    """Return with the value prediction and its boundary, growth events (Fig. a)."""
    e = rec.column("episode")
    v, vd = rec.column("learn/value"), rec.column("learn/value_bound")
    fig, ax = plt.subplots(figsize=(9, 3.5))
    ax.plot(e, rec.column("learn/return"), lw=0.8, label="return R")
    ax.plot(e, v, lw=1.2, label="value V")
    ax.fill_between(e, v - vd, v + vd, alpha=0.2, label="V ± Vδ")
    for ep, kind, _ in rec.growth():
        ax.axvline(ep, color="red" if kind == "grow" else "orange", lw=1.2)
    _mark_changes(ax, rec.changes())
    ax.set_xlabel("episode")
    ax.set_ylabel("return")
    ax.legend(fontsize=8, loc="lower left")
    ax.grid(alpha=0.3)
    ax.set_title(
        "value prediction and boundary (red: growth, orange: reuse)", fontsize=9, pad=TITLE_PAD
    )
    return save_figure(fig, path)


UNITS = {"pitch": "rad", "hue_mean": "hue, 0–1", "hue_std": "hue, 0–1"}
"""Units of the named feedback signals (motor flags are 0/1)."""


def observation_figure(rec: Records, path: Path, sensors: tuple[str, ...] = ()) -> Path:
    """Every feedback signal with its prediction and band (Fig. b): the
    continuous sensors one panel each with their units, the 18
    motor-dysfunction flags together as one strip (dark = frozen)."""
    keys = [k for k in rec.rows[0] if k.startswith("obs/") and k.endswith("/actual")]
    all_names = tuple(k.removeprefix("obs/").removesuffix("/actual") for k in keys)
    every_flag = [n for n in all_names if n.endswith("_dysfunction")]
    names = sensors or tuple(n for n in all_names if n not in every_flag)
    flags = [n for n in every_flag if rec.column(f"obs/{n}/actual").any()]  # motors ever frozen
    e = rec.column("episode")
    rows = len(names) + bool(flags)
    fig, axes = plt.subplots(rows, 1, figsize=(9, 1.9 * rows), sharex=True)
    axes = np.atleast_1d(axes)
    for ax, name in zip(axes, names, strict=False):
        ax.plot(e, rec.column(f"obs/{name}/actual"), lw=0.8, label="actual")
        ax.plot(e, rec.column(f"obs/{name}/predicted"), lw=1.2, label="predicted O")
        lower, upper = rec.column(f"obs/{name}/lower"), rec.column(f"obs/{name}/upper")
        ax.fill_between(e, lower, upper, alpha=0.2, label="O ± Oδ")
        ax.set_ylabel(f"{name} ({UNITS.get(name, '')})".replace(" ()", ""), fontsize=8)
        ax.grid(alpha=0.3)
    if flags:
        ax = axes[-1]
        strip = np.array([rec.column(f"obs/{n}/actual") for n in flags])
        ax.imshow(
            strip,
            aspect="auto",
            cmap="Greys",
            vmin=0,
            vmax=1,
            interpolation="nearest",
            extent=(e[0] - 0.5, e[-1] + 0.5, len(flags) - 0.5, -0.5),
        )
        ax.set_yticks(range(len(flags)), [n.removesuffix("_dysfunction") for n in flags])
        ax.tick_params(axis="y", labelsize=5)
        ax.set_ylabel("motor frozen (0/1)", fontsize=8)
    axes[0].legend(fontsize=7, loc="upper right")
    axes[-1].set_xlabel("episode")
    return save_figure(fig, path)


def kappa_figure(kappa: np.ndarray, path: Path) -> Path:
    """The connection matrix κ with subnetwork blocks (Fig. c)."""
    from matplotlib.patches import Patch

    fig, ax = plt.subplots(figsize=(4.8, 4.8))
    ax.imshow(kappa, cmap="Greys", vmin=0, vmax=1)
    n = kappa.shape[0]
    for b in range(0, n + 1, NEURONS_PER_SUBNETWORK):
        ax.axhline(b - 0.5, color="tab:blue", lw=0.6)
        ax.axvline(b - 0.5, color="tab:blue", lw=0.6)
    step = max(1, n // 16)
    ax.set_xticks(range(0, n, step))
    ax.set_yticks(range(0, n, step))
    ax.set_xlabel("to neuron C_c")
    ax.set_ylabel("from neuron C_r")
    ax.set_title(f"κ ({n // NEURONS_PER_SUBNETWORK} subnetworks)", fontsize=9)
    ax.legend(
        handles=[
            Patch(color="black", label="transition C_r → C_c"),
            Patch(color="tab:blue", label="skill (4-neuron ring) borders"),
        ],
        loc="upper center",
        bbox_to_anchor=(0.5, -0.12),
        fontsize=7,
        ncol=2,
        frameon=False,
    )
    return save_figure(fig, path)


def skills_figure(rec: Records, path: Path) -> Path:
    """Primary skill activation and supplementary contribution over episodes (Fig. d)."""
    e = rec.column("episode")
    fig, axes = plt.subplots(2, 1, figsize=(9, 5), sharex=True)
    for ax, key, title in (
        (axes[0], "contrib/primary", "primary skill contribution"),
        (axes[1], "contrib/supplementary", "supplementary contribution"),
    ):
        m = rec.matrix(key)
        ax.stackplot(e, m.T, labels=[f"skill {k}" for k in range(m.shape[1])])
        ax.set_ylim(0, 1)
        ax.set_ylabel("share")
        ax.set_title(title, fontsize=9, pad=TITLE_PAD)
        _mark_changes(ax, rec.changes())
    axes[0].legend(fontsize=7, loc="lower left", ncol=6)
    axes[1].set_xlabel("episode")
    return save_figure(fig, path)


def health_figure(rec: Records, path: Path) -> Path:
    """Ring health over episodes: stalled steps and grown skills never active."""
    e = rec.column("episode")
    fig, axes = plt.subplots(2, 1, figsize=(9, 3.6), sharex=True)
    for ax, key, title in (
        (axes[0], "health/stalled_steps", "steps the C ring did not advance for a period"),
        (axes[1], "health/never_active", "grown subnetworks never active"),
    ):
        ax.step(e, rec.column(key), where="post", color="tab:red")
        ax.set_ylim(bottom=0)
        ax.set_title(title, fontsize=9, pad=TITLE_PAD)
        _mark_changes(ax, rec.changes())
    axes[1].set_xlabel("episode")
    return save_figure(fig, path)


def supplementary_matrix_figure(w_pm: np.ndarray, path: Path) -> Path:
    """Magnitude ratio of the supplementary connections: from the bases of
    skill k (columns) to the premotor patterns of skill j (rows)
    (Fig. expsuplementarylearning)."""
    k = w_pm.shape[0] // NEURONS_PER_SUBNETWORK
    blocks = np.abs(w_pm).reshape(k, NEURONS_PER_SUBNETWORK, k, NEURONS_PER_SUBNETWORK).sum((1, 3))
    ratio = blocks / np.maximum(blocks.sum(axis=0, keepdims=True), 1e-12)
    fig, ax = plt.subplots(figsize=(4.5, 4))
    im = ax.imshow(ratio, cmap="viridis", vmin=0, vmax=1)
    for (i, j), v in np.ndenumerate(ratio):
        ax.text(
            j, i, f"{v:.2f}", ha="center", va="center", fontsize=7, color="w" if v < 0.5 else "k"
        )
    ax.set_xticks(range(k), [str(i) for i in range(k)])
    ax.set_yticks(range(k), [str(i) for i in range(k)])
    ax.set_xlabel("active skill (bases B)")
    ax.set_ylabel("patterns used (PM)")
    fig.colorbar(im, ax=ax, shrink=0.8)
    return save_figure(fig, path)


def _heatmap(ax, m: np.ndarray, segments: list[str], conditions: list[str], bound: float):  # noqa: ANN001, ANN202
    """Draw one frozen-evaluation matrix on ``ax``; the image, for a colorbar."""
    im = ax.imshow(m, cmap="RdBu", vmin=-bound, vmax=bound, aspect="auto")
    for (i, j), v in np.ndenumerate(m):
        if np.isfinite(v):  # light text on the dark ends of the scale
            colour = "white" if abs(v) > 0.6 * bound else "black"
            ax.text(j, i, f"{v:.1f}", ha="center", va="center", fontsize=8, color=colour)
    ax.set_xticks(range(len(conditions)), conditions, rotation=30, ha="right", fontsize=8)
    ax.set_yticks(range(len(segments)), segments, fontsize=8)
    return im


def _bound(matrices: list[np.ndarray]) -> float:
    finite = [np.nanmax(np.abs(m)) for m in matrices if np.isfinite(m).any()]
    return max(float(max(finite)) if finite else 1.0, 1e-9)


def evaluation_figure(
    matrix: np.ndarray,
    segments: list[str],
    conditions: list[str],
    path: Path,
    title: str = "",
) -> Path:
    """The frozen-evaluation matrix R[segment][condition] as a heatmap
    (progress in cm/s; rows: the segment after which the network was
    evaluated; columns: the condition it walked on)."""
    m = np.asarray(matrix, dtype=float)
    fig, ax = plt.subplots(figsize=(1.4 * len(conditions) + 3.2, 0.42 * len(segments) + 1.8))
    im = _heatmap(ax, m, segments, conditions, _bound([m]))
    ax.set_xlabel("evaluated on (learning off)")
    ax.set_ylabel("after segment")
    if title:
        ax.set_title(title, fontsize=9)
    fig.colorbar(im, ax=ax, shrink=0.8, label="progress (cm/s)")
    return save_figure(fig, path)


def evaluation_grid(
    matrices: dict[str, np.ndarray],
    segments: list[str],
    conditions: list[str],
    path: Path,
    title: str = "",
) -> Path:
    """Every method's frozen-evaluation matrix of one sequence side by side,
    on one colour scale (progress in cm/s)."""
    ms = {k: np.asarray(v, dtype=float) for k, v in matrices.items()}
    cols = min(4, len(ms))
    rows = -(-len(ms) // cols)
    w, h = 1.1 * len(conditions) + 2.6, 0.36 * len(segments) + 1.6
    fig, axes = plt.subplots(rows, cols, figsize=(w * cols, h * rows), squeeze=False)
    bound = _bound(list(ms.values()))
    for i, (ax, (name, m)) in enumerate(zip(axes.flat, ms.items(), strict=False)):
        im = _heatmap(ax, m, segments, conditions, bound)
        ax.set_title(name, fontsize=9)
        # every panel has the same rows and columns: label them once, on the
        # left column and under the lowest panel of each column
        ax.tick_params(labelleft=i % cols == 0, labelbottom=i + cols >= len(ms))
    for ax in axes.flat[len(ms) :]:
        ax.axis("off")
    if title:
        fig.suptitle(title, fontsize=10)
    fig.colorbar(im, ax=axes, shrink=0.6, label="progress (cm/s)")
    fig.set_layout_engine("constrained")
    return save_figure(fig, path)


def league_figure(
    statistics: dict[str, dict[str, Any]],
    path: Path,
    metric: str = "reward",
    xlabel: str | None = None,
    ours: str = "full",
) -> Path:
    """IQM ± its 95 % CI of every method's average performance, one panel
    per sequence (``statistics``: sequence → method → {metric: {iqm, lo, hi}};
    the method ``ours`` in red; ``xlabel`` default: the average performance
    in ``metric``). The robots benchmark draws its speeds with it too."""
    fig, axes = plt.subplots(
        1, len(statistics), figsize=(3.2 * len(statistics), 4.2), squeeze=False
    )
    for ax, (sequence, methods) in zip(axes[0], statistics.items(), strict=True):
        names = list(methods)
        iqm = np.array([methods[n][metric]["iqm"] for n in names])
        lo = np.array([methods[n][metric]["lo"] for n in names])
        hi = np.array([methods[n][metric]["hi"] for n in names])
        y = np.arange(len(names))
        colours = ["tab:red" if n == ours else "tab:blue" for n in names]
        ax.barh(y, iqm, color=colours, alpha=0.6)
        ax.errorbar(iqm, y, xerr=[iqm - lo, hi - iqm], fmt="none", ecolor="k", capsize=2, lw=1)
        ax.set_yticks(y, names, fontsize=8)
        ax.invert_yaxis()
        ax.set_title(sequence, fontsize=9)
        ax.set_xlabel(xlabel or f"IQM average performance ({metric})", fontsize=8)
    return save_figure(fig, path)
