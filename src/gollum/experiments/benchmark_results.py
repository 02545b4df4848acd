"""The results sections read from the benchmark JSON files alone
(``benchmarks/results/``): the comparisons, the tuning searches, the XAI
comparisons and the lifelong-learning league, for ``docs/results.md``
(:func:`gollum.experiments.results.write_results`), or rewritten in place
without the experiment runs (:func:`refresh_benchmark_sections`)."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np

from gollum.atomic import write_text
from gollum.envs import DEFAULT_ROBOT
from gollum.experiments.methods import METHODS
from gollum.viz import plots


def _league(stats: dict[str, Any]) -> list[str]:
    """The statistics block of one sequence as tables, one per reference
    (``full``, and any other ``<reference>_minus_this``): IQM of the average
    performance with its 95 % CI, and reference − variant with its CI and
    the verdict, in the sequence's reward and in speed."""
    refs = sorted(
        {
            k.removesuffix("_minus_this")
            for row in stats.values()
            for k in row
            if k.endswith("_minus_this")
        },
        key=lambda r: (r != "full", r),
    )

    def ci(x: dict[str, float], key: str, f: str) -> str:
        return f"{x[key]:{f}} [{x['lo']:{f}}, {x['hi']:{f}}]"

    out: list[str] = []
    for ref in refs:
        out += [
            f"\nIQM over seeds with stratified-bootstrap 95 % CIs (rliable); {ref} − variant: "
            "the difference of IQMs, its CI and the verdict (ahead only where the CI "
            "excludes 0).\n",
            f"| variant | IQM reward | {ref} − variant (reward) | IQM speed (cm/s) | "
            f"{ref} − variant (speed) |",
            "|---|---|---|---|---|",
        ]
        for variant, row in stats.items():
            gap = row.get(f"{ref}_minus_this", {})
            cells = [variant]
            for metric, f in (("reward", ".3f"), ("speed", ".1f")):
                cells.append(ci(row[metric], "iqm", f))
                d = gap.get(metric)
                cells.append(f"{ci(d, 'difference', '+' + f)} {d['verdict']}" if d else "")
            out.append("| " + " | ".join(cells) + " |")
    return out


def _section(path: Path, out: list[str], title: str, intro: str, columns: list[str]) -> Any:  # noqa: ANN401
    """Start a section on the JSON at ``path``; its content, or None if absent."""
    if not path.exists():
        return None
    out.append(f"\n## {title} (`{path}`)\n")
    out.append(intro + "\n")
    out.append("| " + " | ".join(columns) + " |")
    out.append("|" + "---|" * len(columns))
    return json.loads(path.read_text())


def _settings(settings: dict[str, Any]) -> str:
    """A method's settings as table text (numbers in short form)."""
    return ", ".join(
        f"{k} {v:g}" if isinstance(v, float) else f"{k} {v}" for k, v in settings.items()
    )


def _comparison(path: Path, out: list[str], title: str, command: str) -> None:
    """A baseline comparison of ``benchmarks/compare_flat.py``, if it ran."""
    d = _section(
        path,
        out,
        title,
        "Speed at episodes 100 and 200 (cm/s, mean [min, max] over seeds), t-test "
        "against GOLLUM; mean electrical power of all motors (W) and cost of transport "
        "P̄ / (m g v̄) over the 10 episodes before 200 (— where the run predates power "
        f"records); `{command}`.",
        [
            "method",
            "settings",
            "seeds",
            "episode 100",
            "episode 200",
            "p (200)",
            "power (W)",
            "CoT",
            "paper (200)",
        ],
    )
    if d is None:
        return
    for m, row in d["speed_cm_s"].items():  # compare writes them in the registry's order
        cells = [
            f"{row[k]['mean']:.2f} [{row[k]['min']:.1f}, {row[k]['max']:.1f}]" if k in row else "—"
            for k in ("100", "200")
        ]
        p = d["p_vs_gollum"].get(m, {}).get("200")
        n = len(d.get("seeds_per_method", {}).get(m, [])) or d["seeds"]
        chosen = _settings(d.get("settings", {}).get(m, {}))
        power, cot = d.get("power_w", {}).get(m), d.get("cot", {}).get(m)
        out.append(
            f"| {m} | {chosen or 'default'} | {n} | {cells[0]} | {cells[1]} | "
            f"{'' if p is None else f'{p:.3g}'} | {'—' if power is None else f'{power:.1f}'} | "
            f"{'—' if cot is None else f'{cot:.2f}'} | "
            f"{METHODS[m].paper if m in METHODS else ''} |"
        )


def _tuning(path: Path, out: list[str]) -> None:
    """The fair-tuning grid of ``benchmarks/tune_flat.py``, if it ran."""
    env = json.loads(path.read_text()).get("env_id", DEFAULT_ROBOT) if path.exists() else ""
    d = _section(
        path,
        out,
        f"Fair tuning on {env}: the same grid for every method",
        "Four trials per method (two settings × two values: the published or "
        "default one and a larger one, the default trial first), each scored by "
        "its last-10-episode speed at the end of the budget averaged over the "
        "tuning seeds 100 and 101 (not the "
        f"comparison's), with its mean power; `python benchmarks/tune_flat.py --env {env} "
        f"--json {path}`.",
        ["method", "settings", "score (cm/s)", "power (W)", "chosen"],
    )
    if d is None:
        return
    for m, entry in d["methods"].items():
        for t in entry["trials"]:
            score = "not run" if t.get("score") is None else f"{t['score']:.2f}"
            if t.get("score") is not None and not t.get("complete"):
                score += " (partial)"
            cells = _settings(t["settings"])
            best = t["settings"] == entry.get("chosen")
            mark = ("✓" if entry.get("complete") else "best so far") if best else ""
            power = "—" if t.get("power_w") is None else f"{t['power_w']:.1f}"
            out.append(f"| {m} | {cells} | {score} | {power} | {mark} |")


PAPER_XAI = {
    "sparsity": "GOLLUM 67–84 % sparser",
    "tree_depth": "GOLLUM 30 % shallower",
    "tree_nodes": "GOLLUM 70 % fewer",
    "fidelity_mse": "GOLLUM lowest",
    "fidelity_r2": "",
}


def _xai(path: Path, out: list[str], which: str) -> None:
    """An XAI comparison of ``gollum interpret --compare``, if it ran."""
    stored = json.loads(path.read_text()) if path.exists() else {}
    methods = list(stored.get("metrics", {}))
    env = stored.get("env_id", DEFAULT_ROBOT)
    command = "gollum interpret --compare --controllers DIR" + (
        f" --env {env}" if env != DEFAULT_ROBOT else ""
    )
    d = _section(
        path,
        out,
        f"Interpretability metrics, controllers of the {which} comparison",
        f"Mean [min, max] over seeds of the controllers trained by the {which} "
        "comparison above; p: t-test against GOLLUM; protocol in "
        f"docs/interpretability.md; `{command}`.",
        ["metric", *methods, "paper"],
    )
    if d is None:
        return
    for f, paper in PAPER_XAI.items():
        cells = []
        for m in methods:
            if f not in d["metrics"][m]:
                cells.append("—")
                continue
            v = np.asarray(d["metrics"][m][f], dtype=float)
            cell = f"{v.mean():.3g} [{v.min():.3g}, {v.max():.3g}]"
            p = d["p_vs_gollum"].get(m, {}).get(f)
            if p is not None and np.isfinite(p):
                cell += f" (p {p:.2g})"
            cells.append(cell)
        out.append(f"| {f} | " + " | ".join(cells) + f" | {paper} |")


CONTINUAL_COLUMNS = {
    "average_performance": ("average R", "{:.4f}"),
    "forgetting": ("forgetting", "{:.0%}"),
    "forgetting_speed": ("forgetting (speed)", "{:.0%}"),
    "forgetting_pooled": ("forgetting pooled", "{:.0%}"),
    "forgetting_pooled_speed": ("forgetting pooled (speed)", "{:.0%}"),
    "forward_transfer": ("forward transfer", "{:.2f}"),
    "forward_transfer_difference": ("FT difference", "{:+.4f}"),
    "selection_accuracy": ("selection", "{:.2f}"),
    "recovery": ("recovered ≤ 5 ep", "{:.0%}"),
    "growths": ("growths", "{:.1f}"),
    "false_growths": ("false growths", "{:.1f}"),
    "stalled_episodes": ("stalled episodes", "{:.1f}"),
    "deadlocks": ("deadlocks restarted", "{:.1f}"),
}


def _continual(path: Path, out: list[str], images: Path) -> None:
    """The frozen-evaluation metrics of ``benchmarks/continual.py``, per
    sequence: a table of the variants, their statistics and one figure of
    every variant's performance matrix; then the IQM ± CI of every variant
    on every sequence (reward, speed)."""
    if not path.exists():
        return
    d = json.loads(path.read_text())
    out.append(f"\n## Forgetting by frozen evaluation (`{path}`)\n")
    out.append(
        "After every segment the network is evaluated with learning and exploration "
        "off on every condition of the sequence (5 s each, a separate env); metrics as "
        "Continual World defines them, adapted in docs/experiments.md; mean over "
        f"seeds; `python benchmarks/continual.py --seeds {d['seeds']} --json {path}`."
    )
    for experiment, block in d.items():
        if not isinstance(block, dict):
            continue
        variants = {k: v for k, v in block.items() if k not in ("supplementary", "statistics")}
        labels = next(iter(variants.values()))["per_seed"][0]["conditions"]
        out.append(f"\n### {experiment}\n")
        head = ["variant", "seeds", *(c for c, _ in CONTINUAL_COLUMNS.values())]
        head += [f"final {c} (cm/s)" for c in labels]
        out += ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
        for variant, row in variants.items():
            cells = [
                "—" if row.get(k) is None else f.format(row[k])
                for k, (_, f) in CONTINUAL_COLUMNS.items()
            ]
            speeds = [f"{row['final_speed_cm_s'][c]:.1f}" for c in labels]
            name = f"{variant} †" if "carried" in row else variant
            out.append(f"| {name} | {row['seeds']} | " + " | ".join(cells + speeds) + " |")
        carried = [f"{v}: {row['carried']}" for v, row in variants.items() if "carried" in row]
        if carried:
            out.append("\n† kept from an earlier commit, " + "; ".join(carried) + ".")
        if "statistics" in block:
            out += _league(block["statistics"])
        if "supplementary" in block:
            t = block["supplementary"]
            out.append(
                f"\nSupplementary learning: average R {t['full']:.4f} with, "
                f"{t['no_supplementary']:.4f} without (Welch p {t['p_welch']:.2g})."
            )
        rows = variants["full" if "full" in variants else next(iter(variants))]["per_seed"][0]
        f = plots.evaluation_grid(
            {v: np.array(row["matrix_speed_cm_s"]) for v, row in variants.items()},
            rows["segments"],
            labels,
            images / f"continual_{experiment}.png",
            f"{experiment}: frozen progress after each segment (cm/s, mean over seeds)",
        )
        out.append(f"\n![{experiment}: every method's performance matrix](images/{f.name})")
    stats = {e: b["statistics"] for e, b in d.items() if isinstance(b, dict) and "statistics" in b}
    for metric in ("reward", "speed"):
        if stats:
            f = plots.league_figure(stats, images / f"continual_league_{metric}.png", metric)
            out.append(f"\n![IQM ± 95 % CI per method and sequence ({metric})](images/{f.name})")
    out += _continual_world(d)


CONTINUAL_WORLD = (
    ("PackNet, CW20 (Wołczyk et al., NeurIPS 2021)", "0.80", "−0.003", "0.18"),
    ("ClonEx-SAC, CW20 (Wołczyk et al., NeurIPS 2022)", "—", "—", "0.54"),
)
"""Continual World's records (success rates of Meta-World tasks, SAC-based), for scale."""


def _continual_world(d: dict[str, Any]) -> list[str]:
    """GOLLUM's average performance, forgetting and forward transfer per
    sequence in Continual World's form, beside that benchmark's records."""
    out = [
        "\n### In Continual World's form\n",
        "Continual World reports average success (0–1), forgetting as an absolute drop "
        "of success and forward transfer as the normalised AUC gain; here average "
        "performance is in each sequence's reward, forgetting relative to the best, "
        "forward transfer the same AUC ratio against a run from scratch (docs/experiments.md). "
        "The forms match, the scales do not: the records are for scale only.\n",
        "| | average performance | forgetting | forward transfer |",
        "|---|---|---|---|",
    ]
    for experiment, block in d.items():
        row = block.get("full") if isinstance(block, dict) else None
        if row:
            cells = [
                f"{row['average_performance']:.3f}",
                f"{row['forgetting']:.3f}",
                f"{row['forward_transfer']:.2f}",
            ]
            out.append(f"| GOLLUM, {experiment} | " + " | ".join(cells) + " |")
    out += [f"| {name} | {a} | {f} | {t} |" for name, a, f, t in CONTINUAL_WORLD]
    return out


def benchmark_sections(benchmarks: Path, images: Path) -> list[str]:
    """The sections read from the benchmark JSON files alone: comparisons,
    tuning, XAI, forgetting by frozen evaluation."""
    out: list[str] = []
    _comparison(
        benchmarks / "compare_flat.json",
        out,
        "Flat floor: GOLLUM and the baselines, published settings",
        "python benchmarks/compare_flat.py --seeds 5",
    )
    _comparison(
        benchmarks / "compare_flat_tuned.json",
        out,
        "Flat floor: each method with its tuned settings",
        "python benchmarks/compare_flat.py --seeds 5 --settings benchmarks/results/tune_flat.json",
    )
    _comparison(
        benchmarks / "compare_flat_papersim.json",
        out,
        "Flat floor, the authors' servo profile (paper-sim): published settings",
        "python benchmarks/compare_flat.py --seeds 5 --env gollum/MORF-papersim-v0 "
        "--json benchmarks/results/compare_flat_papersim.json",
    )
    _comparison(
        benchmarks / "compare_flat_papersim_tuned.json",
        out,
        "Flat floor, the authors' servo profile (paper-sim): tuned settings",
        "python benchmarks/compare_flat.py --seeds 5 --env gollum/MORF-papersim-v0 "
        "--settings benchmarks/results/tune_flat_papersim.json "
        "--json benchmarks/results/compare_flat_papersim_tuned.json",
    )
    _tuning(benchmarks / "tune_flat.json", out)
    _tuning(benchmarks / "tune_flat_papersim.json", out)
    _xai(benchmarks / "xai_compare.json", out, "published-settings")
    _xai(benchmarks / "xai_compare_tuned.json", out, "tuned")
    _xai(benchmarks / "xai_compare_papersim_tuned.json", out, "paper-sim tuned")
    _continual(benchmarks / "continual.json", out, images)
    return out


FALLS_SHORT = "\nWhere this falls short of the paper, and why: "


def refresh_benchmark_sections(path: Path, benchmarks: Path) -> Path:
    """Rewrite the benchmark sections of an existing results file in place
    (from its first comparison header to the closing pointer), keeping the
    sections read from the experiment runs, for when those runs are not on
    this machine."""
    text = path.read_text()
    start = text.find("\n## Flat floor")
    end = text.find(FALLS_SHORT)
    if start < 0 or end < start:
        raise ValueError(f"{path} has no benchmark sections to refresh (write it with runs)")
    body = "\n".join(benchmark_sections(benchmarks, path.parent / "images"))
    write_text(path, text[:start] + body + text[end:])
    return path
