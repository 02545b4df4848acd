"""GOLLUM (the defaults) against CPG-RBF + PI^BB (and DNN + PPO) on every body,
flat floor, speed reward.

Bodies: ``morf`` (``gollum/MORF-v0``, 18 joints), ``morf-amputated``
(``gollum/MORF-amputated-v0``, 12 joints, the paper's supplementary robot),
the documented adapters ``ant`` (``gollum/Ant-v0``) and ``half-cheetah``
(``gollum/HalfCheetah-v0``), and Gymnasium's MuJoCo bodies by their own ids
through the generic adapter (:mod:`gollum.envs.body`: joints, posture, PD
gains, heading and falls derived from the model): ``ant-v5``,
``half-cheetah-v5``, ``swimmer-v5``, ``hopper-v5``, ``walker2d-v5``
(``--robots`` picks some; the default is the table of docs/robots.md).
Methods (``--methods``): ``gollum``, ``cpg-rbf`` (its indirect encoding
follows the body's ``gait``; one RBF row per joint on a body without one)
and ``ppo``; DroQ's 20 gradient steps per control step cost ≈ 60 × a GOLLUM
run here, so it is left to ``--methods droq``.

Each method learns ``--episodes`` episodes (default 200) from scratch on each
body, ``--seeds`` seeds. Speed at an episode = the mean of the 10 episodes up
to it (cm/s); power the same over the motors' mean power (W). Reported: the
IQM over seeds with its stratified-bootstrap 95 % CI (rliable's statistics,
:mod:`gollum.experiments.statistics`), GOLLUM − CPG-RBF at the last mark
with its CI (ahead / level / behind), and whether each method learned
(speed at the end ≥ 2 × the first 10 episodes' and > 0, the IQM's).

Every finished run is written to ``--json`` at once (the statistics once
every run is in), and a rerun with the same episodes resumes from it (runs
of other robots or methods are kept).
JSON: ``runs`` (robot → method → seed → per-episode ``speed_cm_s`` and
``power_w``), ``summary`` (robot → method → mark → IQM and CI, ``power_w``,
``learned``; robot → ``gollum_vs_cpg-rbf``), ``episodes``, ``seeds``,
``machine``.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np

from gollum.atomic import write_json
from gollum.experiments.backends import machine, sweep_parser, unordered
from gollum.experiments.compare import MARKS, announce, progress, train
from gollum.experiments.statistics import difference, iqm
from gollum.experiments.summary import WINDOW

ROBOTS = {
    "morf": "gollum/MORF-v0",
    "morf-amputated": "gollum/MORF-amputated-v0",
    "ant": "gollum/Ant-v0",
    "half-cheetah": "gollum/HalfCheetah-v0",
    "ant-v5": "Ant-v5",
    "half-cheetah-v5": "HalfCheetah-v5",
    "swimmer-v5": "Swimmer-v5",
    "hopper-v5": "Hopper-v5",
    "walker2d-v5": "Walker2d-v5",
}
TABLE = ("morf", "morf-amputated", "ant-v5", "half-cheetah-v5", "swimmer-v5", "walker2d-v5")
"""The bodies of the issue's table (docs/robots.md)."""
METHODS = ("gollum", "cpg-rbf", "ppo", "droq")
DEFAULT_METHODS = ("gollum", "cpg-rbf", "ppo")


def one_run(job: tuple[str, str, int, int]) -> tuple[str, str, int, dict[str, list[float]]]:
    """Per-episode speeds (cm/s) and powers (W) of one method on one body,
    one seed (the method registry's training, :mod:`gollum.experiments.methods`)."""
    robot, method, seed, episodes = job
    e = train(method, seed, episodes, env_id=ROBOTS[robot])
    return robot, method, seed, {"speed_cm_s": e.speed_cm_s, "power_w": e.power_w}


def window(curves: np.ndarray, mark: int) -> np.ndarray:
    """Each run's mean over the ``WINDOW`` episodes up to ``mark``."""
    return curves[:, mark - WINDOW : mark].mean(axis=1)


def summarise(runs: dict[str, dict[str, list[float]]], episodes: int) -> dict[str, Any]:
    """IQMs with CIs at the marks, power at the last, and whether it learned."""
    speed = np.array([r["speed_cm_s"] for r in runs.values()])
    power = np.array([r["power_w"] for r in runs.values()])
    reported = marks(episodes)
    out: dict[str, Any] = {str(m): iqm(window(speed, m)) for m in reported}
    out["first"] = iqm(window(speed, WINDOW))
    out["power_w"] = iqm(window(power, reported[-1]))
    end, first = out[str(reported[-1])]["iqm"], out["first"]["iqm"]
    out["learned"] = bool(end > 0 and end >= 2 * first)
    return out


def marks(episodes: int) -> list[int]:
    """The episodes reported: those of ``MARKS`` reached, else the last."""
    return [m for m in MARKS if m <= episodes] or [episodes]


def read_runs(path: Path | None, episodes: int) -> dict[str, Any]:
    """The finished runs in ``path`` of this many episodes (none if other)."""
    if path is None or not path.exists():
        return {}
    held = json.loads(path.read_text())
    return held.get("runs", {}) if held.get("episodes") == episodes else {}


def report(runs: dict[str, Any], episodes: int, seeds: int) -> dict[str, Any]:
    """The JSON: every run, and the summary of each body and method with
    all its seeds."""
    summary: dict[str, Any] = {}
    for robot, by_method in runs.items():
        row = {m: summarise(r, episodes) for m, r in by_method.items() if len(r) >= min(seeds, 2)}
        if "gollum" in row and "cpg-rbf" in row:
            mark = marks(episodes)[-1]
            a, b = (
                np.array([r["speed_cm_s"] for r in by_method[m].values()])
                for m in ("gollum", "cpg-rbf")
            )
            row["gollum_vs_cpg-rbf"] = difference(window(a, mark), window(b, mark))
        summary[robot] = row
    return {
        "runs": runs,
        "summary": summary,
        "episodes": episodes,
        "seeds": seeds,
        "machine": machine(),
    }


def print_table(summary: dict[str, Any], episodes: int) -> None:
    """IQM [95 % CI] per body and method at each mark, power, learned."""
    shown = [str(m) for m in marks(episodes)]
    print(
        f"{'body':<17}{'method':<9}"
        + "".join(f"{'ep ' + m:>22}" for m in shown)
        + f"{'power W':>10}  learned"
    )
    for robot, row in summary.items():
        for method, s in row.items():
            if method.startswith("gollum_vs"):
                ci = f"{s['difference']:+.1f} [{s['lo']:+.1f}, {s['hi']:+.1f}]"
                print(f"{'':<17}GOLLUM − CPG-RBF at {shown[-1]}: {ci} {s['verdict']}")
                continue
            cells = "".join(
                f"{s[m]['iqm']:8.1f} [{s[m]['lo']:5.1f},{s[m]['hi']:5.1f}]" for m in shown
            )
            learned = "yes" if s["learned"] else "no"
            print(f"{robot:<17}{method:<9}{cells}{s['power_w']['iqm']:10.2f}  {learned}")


def figure(summary: dict[str, Any], episodes: int, path: Path) -> Path:
    """Each body's IQM speed at the last mark with its CI, per method."""
    from gollum.viz.plots import league_figure

    mark = str(marks(episodes)[-1])
    panels = {
        r: {m: s for m, s in row.items() if not m.startswith("gollum_vs")}
        for r, row in summary.items()
    }
    return league_figure(panels, path, mark, f"IQM speed at episode {mark} (cm/s)", "gollum")


def label(result: tuple[str, str, int, dict[str, list[float]]]) -> str:
    """One line per finished run."""
    robot, method, seed, curves = result
    return f"{robot} {method} seed {seed}: {np.mean(curves['speed_cm_s'][-WINDOW:]):.1f} cm/s"


def main() -> None:
    parser = sweep_parser(__doc__)
    parser.add_argument("--robots", nargs="+", choices=list(ROBOTS), default=list(TABLE))
    parser.add_argument("--methods", nargs="+", choices=METHODS, default=list(DEFAULT_METHODS))
    args = parser.parse_args()
    runs = read_runs(args.json, args.episodes)
    jobs = [
        (r, m, s, args.episodes)
        for r in args.robots
        for m in args.methods
        for s in range(args.seeds)
        if str(s) not in runs.get(r, {}).get(m, {})
    ]
    announce([m for _, m, _, _ in jobs], args.episodes, args.workers)
    results = unordered(one_run, jobs, args.workers, args.backend, args.address)
    for robot, method, seed, curves in progress(results, len(jobs), label):
        runs.setdefault(robot, {}).setdefault(method, {})[str(seed)] = curves
        if args.json:  # resumable at once; the statistics once every run is in
            write_json(args.json, {"runs": runs, "episodes": args.episodes, "seeds": args.seeds})
    result = report(runs, args.episodes, args.seeds)
    print_table(result["summary"], args.episodes)
    if args.json:
        write_json(args.json, result)
        figure(result["summary"], args.episodes, args.json.with_suffix(".png"))


if __name__ == "__main__":
    main()
