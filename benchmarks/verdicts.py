"""The field's statistics on every committed flat-floor comparison: which
words a claim may use.

For each comparison JSON (``benchmarks/results/compare_flat*.json``), at
episodes 100 and 200 (the mean of the last 10 episodes before the mark, per
seed), GOLLUM against every other method: the difference of IQMs with its
stratified-bootstrap 95 % CI, P(GOLLUM > other), Welch's p, and the verdict
(**ahead** only when the CI lies above 0, **behind** below, else **level**;
:mod:`gollum.experiments.statistics`). Reads the committed results, runs
nothing.

    python benchmarks/verdicts.py [--json benchmarks/results/verdicts.json]
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

import numpy as np

from gollum.atomic import write_json
from gollum.experiments import statistics
from gollum.experiments.summary import WINDOW

RESULTS = Path(__file__).resolve().parent / "results"
COMPARISONS = (
    "compare_flat",
    "compare_flat_tuned",
    "compare_flat_papersim",
    "compare_flat_papersim_tuned",
)
MARKS = (100, 200)


def at(curves: dict[str, list[float]], mark: int) -> np.ndarray:
    """Per seed, the mean speed of the ``WINDOW`` episodes before ``mark``."""
    rows = np.asarray([curves[k] for k in sorted(curves, key=int)], dtype=float)
    return rows[:, mark - WINDOW : mark].mean(axis=1)


def verdicts(name: str) -> list[dict[str, Any]]:
    """GOLLUM against every other method of comparison ``name``, at each mark."""
    curves = json.loads((RESULTS / f"{name}.json").read_text())["curves"]
    out = []
    for mark in MARKS:
        mine = at(curves["gollum"], mark)
        for other in (m for m in curves if m != "gollum"):
            theirs = at(curves[other], mark)
            row = {"comparison": name, "episode": mark, "other": other}
            row |= {"gollum_cm_s": float(mine.mean()), "other_cm_s": float(theirs.mean())}
            out.append(row | statistics.difference(mine, theirs))
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--json", type=Path)
    args = ap.parse_args()
    rows = [r for name in COMPARISONS for r in verdicts(name)]
    for r in rows:
        print(
            f"{r['comparison']:<28} ep {r['episode']}  GOLLUM {r['gollum_cm_s']:6.2f} vs "
            f"{r['other']:<8}{r['other_cm_s']:6.2f} cm/s: IQM difference {r['difference']:+6.2f} "
            f"[{r['lo']:+.2f}, {r['hi']:+.2f}]  {r['verdict']:<6} P(>) {r['p_improvement']:.2f}  "
            f"Welch p {r['welch_p']:.3f}"
        )
    if args.json:
        write_json(args.json, {"window": WINDOW, "rows": rows})


if __name__ == "__main__":
    main()
