"""The results table: each claim of the paper next to what this project measures.

Reads the experiment directories under ``runs/`` (the newest per experiment
and ablation), computes each claim over seeds with a t-test (scipy; paired by
seed when both sides have the same seeds) and writes ``docs/results.md``.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from scipy import stats

from gollum.atomic import write_text
from gollum.experiments.benchmark_results import FALLS_SHORT, benchmark_sections
from gollum.experiments.runner import seed_dirs
from gollum.experiments.summary import WINDOW, segments
from gollum.runs import Records, read_config


def find_runs(root: Path) -> dict[tuple[str, str], list[Path]]:
    """(experiment, ablation) → the finished seed run directories of its newest run."""
    found: dict[tuple[str, str], tuple[str, list[Path]]] = {}
    for d in sorted(root.iterdir()) if root.exists() else []:
        parts = d.name.split("__")
        if not d.is_dir() or len(parts) not in (3, 4):
            continue
        key, when = (parts[0], parts[1]), parts[-1]
        runs = [r for r in seed_dirs(d) if (r / "network.npz").exists()]  # finished runs
        if runs and (key not in found or when >= found[key][0]):
            found[key] = (when, runs)
    return {k: v for k, (_, v) in found.items()}


def _seed(d: Path) -> int:
    return int(read_config(d)["seed"])


def _segment_reward(d: Path, index: int, where: str = "first") -> float:
    seg = segments(Records.load(d))[index]
    return float(seg[f"reward_{where}"])


def _per_seed(runs: list[Path], f) -> dict[int, float]:  # noqa: ANN001
    return {_seed(d): f(d) for d in runs}


def _compare(a: dict[int, float], b: dict[int, float]) -> str:
    common = sorted(set(a) & set(b))
    if len(common) >= 2:
        p = stats.ttest_rel([a[s] for s in common], [b[s] for s in common]).pvalue
    elif len(a) >= 2 and len(b) >= 2:
        p = stats.ttest_ind(list(a.values()), list(b.values())).pvalue
    else:
        return "n/a"
    return f"{p:.3g}"


def _fmt(values: dict[int, float], scale: float = 1.0, unit: str = "") -> str:
    v = np.array(list(values.values())) * scale
    return f"{v.mean():.2f}{unit} [{v.min():.2f}, {v.max():.2f}] (n={len(v)})"


def _flat(runs: dict, out: list[str]) -> None:
    r = runs.get(("flat", "none"))
    if not r:
        out.append("| flat speed at episode 100 / 200 | ≈ 5 / ≈ 10 cm/s | not run | |")
        return
    for mark, paper in ((100, "≈ 5 cm/s"), (200, "≈ 10 cm/s")):

        def at(d: Path, mark: int = mark) -> float:
            s = Records.load(d).column("learn/speed_cm_s")
            return float(s[mark - WINDOW : mark].mean()) if len(s) >= mark else float("nan")

        out.append(
            f"| flat speed at episode {mark} | {paper} | {_fmt(_per_seed(r, at), unit=' cm/s')} | |"
        )


def _ratio_claims(runs: dict, out: list[str]) -> None:
    """Recall on 0° after slopes, supplementary gains, transfer head start."""

    def before(d: Path) -> float:
        return float(segments(Records.load(d))[0]["reward_last"])

    def after(d: Path) -> float:
        s = segments(Records.load(d))
        back = len(s) > 1 and s[-1]["condition"] == s[0]["condition"]
        return float(s[-1]["reward_first"]) if back else float("nan")

    base_after = _per_seed(runs[("slopes", "none")], after) if ("slopes", "none") in runs else {}
    for ablation, paper in (("none", "recalled and improved"), ("no-neurogenesis", "≈ 20 %")):
        r = runs.get(("slopes", ablation))
        label = f"recall on 0° after slopes, {ablation}: reward back on 0° / before the slopes"
        if not r:
            out.append(f"| {label} | {paper} | not run | |")
            continue
        b_, a_ = _per_seed(r, before), _per_seed(r, after)
        if all(np.isnan(v) for v in a_.values()):
            out.append(f"| {label} | {paper} | not reached (runs end before the return to 0°) | |")
            continue
        mean_before = float(np.mean(list(b_.values())))
        ratio = float(np.nanmean(list(a_.values()))) / max(abs(mean_before), 1e-9)
        p = _compare(a_, base_after) if ablation != "none" else ""
        out.append(f"| {label} | {paper} | {100 * ratio:.0f} % ({_fmt(a_)} / {_fmt(b_)}) | {p} |")
    cases = (
        ("slopes", -1, "+40 %", "back on 0° after the slopes"),
        ("slopes-dysfunction", 4, "+60 %", "10° slope + RF2 frozen"),
    )
    for exp, seg, paper, where in cases:
        a, b = runs.get((exp, "none")), runs.get((exp, "no-supplementary"))
        label = f"supplementary learning gain, {where} (last 10 episodes)"
        if a and b:
            ra = _per_seed(a, lambda d, s=seg: _segment_reward(d, s, "last"))
            rb = _per_seed(b, lambda d, s=seg: _segment_reward(d, s, "last"))
            mean_a = float(np.mean(list(ra.values())))
            mean_b = float(np.mean(list(rb.values())))
            gain = 100 * (mean_a / max(abs(mean_b), 1e-9) - 1)
            measured = f"{gain:+.0f} % ({_fmt(ra)} vs {_fmt(rb)})"
            out.append(f"| {label} | {paper} | {measured} | {_compare(ra, rb)} |")
        else:
            out.append(f"| {label} | {paper} | not run | |")
    a, b = runs.get(("slopes", "none")), runs.get(("slopes", "naive-init"))
    label = (
        "head start after a later growth (reward, 10 episodes after each growth but the "
        "first): direct transfer vs naive init"
    )
    if a and b:
        ra, rb = _per_seed(a, head_start), _per_seed(b, head_start)
        ra = {k: v for k, v in ra.items() if np.isfinite(v)}
        rb = {k: v for k, v in rb.items() if np.isfinite(v)}
        measured = f"{_fmt(ra)} vs {_fmt(rb)}" if ra and rb else "no later growth"
        out.append(f"| {label} | 0.36 vs ≈ 0.0 | {measured} | {_compare(ra, rb)} |")
    else:
        out.append(f"| {label} | 0.36 vs ≈ 0.0 | not run | |")


def head_start(d: Path) -> float:
    """Mean reward of the 10 episodes after every growth but the first (where
    direct transfer and naive initialisation copy different subnetworks)."""
    rec = Records.load(d)
    reward = rec.column("learn/reward")
    grows = [e for e, kind, _ in rec.growth() if kind == "grow"][1:]
    if not grows:
        return float("nan")
    return float(np.mean([reward[e + 1 : e + 1 + WINDOW].mean() for e in grows]))


def _growth(runs: dict, out: list[str]) -> None:
    out.append("\n## Subnetworks grown and skills reused\n")
    out.append("| experiment | subnetworks (per seed) | segments → skills used (seed 0 or first) |")
    out.append("|---|---|---|")
    for exp in ("flat", "slopes", "slopes-dysfunction", "terrains"):
        r = runs.get((exp, "none"))
        if not r:
            out.append(f"| {exp} | not run | |")
            continue
        ks = [int(Records.load(d).column("growth/n_subnetworks")[-1]) for d in r]
        segs = "; ".join(f"{s['condition']}: {s['skills']}" for s in segments(Records.load(r[0])))
        out.append(f"| {exp} | {ks} | {segs} |")


def ablation_figures(runs: dict, images: Path) -> list[Path]:
    """Per experiment: reward curves of every variant that ran (min–max over seeds)."""
    from gollum.viz.plots import learning_curves

    out = []
    for exp in sorted({e for e, _ in runs}):
        variants = {a: r for (e, a), r in runs.items() if e == exp}
        curves = {
            a: np.array([Records.load(d).column("learn/reward") for d in r])
            for a, r in sorted(variants.items())
        }
        changes = Records.load(next(iter(variants.values()))[0]).changes()
        out.append(
            learning_curves(curves, changes, images / f"{exp}_variants.png", ylabel="reward")
        )
    return out


def write_results(root: Path, path: Path, benchmarks: Path | None = None) -> Path:
    """Write the results table (markdown) and its figures next to ``path``.

    ``benchmarks`` (the benchmark JSON files) defaults to
    ``benchmarks/results`` beside the runs directory ``root``; a missing
    folder is a clear error, not silently missing sections.
    """
    benchmarks = benchmarks or root.parent / "benchmarks" / "results"
    if not benchmarks.is_dir():
        raise FileNotFoundError(
            f"{benchmarks}: no benchmark results folder (give it with --benchmarks)"
        )
    runs = find_runs(root)
    out = [
        "# Results: the paper's claims and this project's measurements",
        "",
        "Produced by `gollum results` from the experiment directories in "
        f"`{root}` (`gollum experiment NAME --ablation A --seeds N`). Values are "
        "mean [min, max] over seeds; rewards are the mean of 10 episodes; p is "
        "a t-test against the full method (paired by seed).",
        "",
        "Commands: `gollum experiment flat --seeds 5`; `gollum experiment slopes --ablation A "
        "--seeds 5` for A in none, no-neurogenesis, no-supplementary, naive-init; "
        "`gollum experiment slopes-dysfunction --ablation A --seeds 5` and "
        "`gollum experiment terrains --ablation A --seeds 5` for the same A; then "
        "`gollum results --out docs/results.md`.",
        "",
        "| claim | paper | measured | p |",
        "|---|---|---|---|",
    ]
    _flat(runs, out)
    _ratio_claims(runs, out)
    _growth(runs, out)
    out += benchmark_sections(benchmarks, path.parent / "images")
    out.append(FALLS_SHORT + "[results_analysis.md](results_analysis.md).")
    figures = ablation_figures(runs, path.parent / "images")
    if figures:
        out.append("\n## Learning curves of the variants (reward, min–max over seeds)\n")
        out += [f"![{f.stem}](images/{f.name})" for f in figures]
    path.parent.mkdir(parents=True, exist_ok=True)
    write_text(path, "\n".join(out) + "\n")
    return path
