"""``report.html``: one self-contained page per run (figures, summary, config)."""

from __future__ import annotations

import base64
import html
import json
from pathlib import Path

from gollum.atomic import write_text
from gollum.experiments.summary import summarise
from gollum.learning.evaluate import EVALUATION, Evaluations
from gollum.learning.loop import RunConfig
from gollum.network.io import load
from gollum.runs import Records, read_config
from gollum.version import __version__
from gollum.viz import plots


def figures(run_dir: Path) -> list[Path]:
    """Draw every figure of a run into ``run_dir/figures``."""
    rec = Records.load(run_dir)
    out = run_dir / "figures"
    paths = [
        plots.learning_curves(
            {"GOLLUM": rec.column("learn/speed_cm_s")}, rec.changes(), out / "learning_curve.png"
        ),
        plots.value_figure(rec, out / "value.png"),
        plots.observation_figure(rec, out / "observation.png"),
        plots.skills_figure(rec, out / "skills.png"),
    ]
    if "health/stalled_steps" in rec.rows[0]:
        paths.append(plots.health_figure(rec, out / "health.png"))
    if (run_dir / EVALUATION).exists():
        paths.append(evaluation_heatmap(run_dir, out / "evaluation.png"))
    if (run_dir / "network.npz").exists():
        net = load(run_dir / "network.npz")
        paths.append(plots.kappa_figure(net.structure.kappa, out / "kappa.png"))
        paths.append(plots.supplementary_matrix_figure(net.params.W_PM, out / "supplementary.png"))
    drawn = set(paths)
    return paths + sorted(p for p in out.glob("neural_activity*.png") if p not in drawn)


def evaluation_heatmap(run_dir: Path, path: Path) -> Path:
    """The run's frozen-evaluation matrix (``evaluation.json``) as a heatmap."""
    e = Evaluations.load(run_dir)
    schedule = RunConfig.from_json(read_config(run_dir)).schedule
    rows = [f"{schedule.at(n - 1).label} (ep {n})" for n in e.episodes]
    return plots.evaluation_figure(
        e.matrix("speed_cm_s"), rows, [c.label for c in e.conditions], path
    )


CAPTIONS = {
    "learning_curve": "Forward speed per episode (thin) and its running mean over 10 "
    "episodes (thick); condition changes marked",
    "value": "Return, value prediction V and its lower bound V − Vδ: growth fires when the "
    "return leaves the bound while the observation leaves its band",
    "observation": "Feedback, its prediction O and the band O ± Oδ",
    "skills": "Primary (which skill's bases are active) and supplementary (whose patterns "
    "are drawn on) skill contributions",
    "health": "Ring health: steps the C ring did not advance for a period; grown skills "
    "never active",
    "evaluation": "Frozen evaluation: the network after each segment walking every "
    "condition with learning off (progress along the command, cm/s); a drop down a "
    "column is forgetting",
    "kappa": "κ, the transitions between the C neurons (one 4-neuron ring per skill)",
    "supplementary": "Supplementary connections W_PM between skills",
    "neural_activity": "The layers of the trained network walking (FB, I', I, C, B, PM, M)",
    "neural_activity_two_skills": "A hand-made two-skill network switching skills",
}
"""Caption of each figure a run can have (also its alt text)."""


def _img(path: Path) -> str:
    data = base64.b64encode(path.read_bytes()).decode()
    caption = html.escape(CAPTIONS.get(path.stem, path.stem.replace("_", " ")))
    return (
        f'<figure><img src="data:image/png;base64,{data}" alt="{caption}">'
        f"<figcaption>{caption}</figcaption></figure>"
    )


def _table(summary: dict) -> str:
    rows = "".join(
        f"<tr><td>{html.escape(s['condition'])}</td><td>{s['start']}–{s['stop']}</td>"
        f"<td>{s['reward_first']:.3f}</td><td>{s['reward_last']:.3f}</td>"
        f"<td>{s['speed_last_cm_s']:.1f}</td><td>{s['skills']}</td></tr>"
        for s in summary["segments"]
    )
    return (
        "<table><tr><th>condition</th><th>episodes</th><th>reward (first 10)</th>"
        "<th>reward (last 10)</th><th>speed, last 10 (cm/s)</th><th>skills used</th></tr>"
        f"{rows}</table>"
    )


def _health(summary: dict) -> str:
    h = summary.get("health")
    if h is None:
        return "not recorded (a run from before the health records)"
    return (
        f"{h['stalled_steps']} step(s) on which the C ring did not advance for a whole period; "
        f"{h['never_active']} grown subnetwork(s) never active"
    )


REPORT = "report.html"
"""A run's page; written last, so a run that has it has its summary and figures."""


def write_report(run_dir: str | Path) -> Path:
    """Summary, figures and ``report.html`` for a run; return the HTML path."""
    run_dir = Path(run_dir)
    summary = summarise(run_dir)
    images = "".join(_img(p) for p in figures(run_dir))
    config = html.escape(json.dumps(read_config(run_dir), indent=2))
    page = f"""<!doctype html><html><head><meta charset="utf-8">
<title>GOLLUM run {html.escape(run_dir.name)}</title>
<style>body{{font-family:sans-serif;max-width:1000px;margin:auto}}img{{max-width:100%}}
table{{border-collapse:collapse}}td,th{{border:1px solid #ccc;padding:3px 8px}}</style></head><body>
<h1>GOLLUM run {html.escape(run_dir.name)}</h1>
<p>{summary["episodes"]} episodes; final speed {summary["final_speed_cm_s"]:.1f} cm/s
(mean of the last 10 episodes); {summary["subnetworks"]} subnetwork(s);
{len(summary["growth"])} growth/reuse event(s); {summary["falls"]} fall(s).
Ring health: {_health(summary)}.</p>
{_table(summary)}
{images}
<h2>Configuration</h2><pre>{config}</pre>
<p><small>gollum {html.escape(__version__)}</small></p></body></html>"""
    return write_text(run_dir / REPORT, page)
