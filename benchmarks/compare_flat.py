"""GOLLUM vs CPG-RBF + PI^BB, DNN + PPO, DNN + DroQ on the flat floor.

Writes ``benchmarks/results/compare_flat.json`` (keys ``speed_cm_s``: method
→ episode → {mean, min, max}; ``seeds``; ``p_vs_gollum``) and a PNG beside it.
DroQ at 20 updates per step costs ≈ 15–18 CPU minutes per seed. Every
trained controller is kept in ``<json stem>_controllers/`` (for ``gollum
interpret --compare --controllers``); ``--settings`` runs each method with
the settings ``benchmarks/tune_flat.py`` chose.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from gollum.experiments.backends import add_arguments
from gollum.experiments.compare import run_comparison
from gollum.experiments.methods import METHODS
from gollum.experiments.tuning import chosen_settings


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", type=Path, default=Path("benchmarks/results/compare_flat.json"))
    parser.add_argument("--methods", default=",".join(METHODS))
    parser.add_argument("--seeds", type=int, default=5)
    parser.add_argument("--episodes", type=int, default=200)
    add_arguments(parser)
    parser.add_argument("--settings", type=Path, help="tune_flat.py JSON: use the chosen settings")
    args = parser.parse_args()
    settings = chosen_settings(args.settings) if args.settings else None
    result = run_comparison(
        tuple(args.methods.split(",")),
        args.seeds,
        args.episodes,
        args.workers,
        args.json,
        settings=settings,
        backend=args.backend,
        address=args.address,
    )
    print(f"{'method':10s} " + " ".join(f"{'ep ' + k:>22s}" for k in ("100", "200")))
    for m, row in result["speed_cm_s"].items():
        cells = [f"{v['mean']:6.2f} [{v['min']:.1f}, {v['max']:.1f}]" for v in row.values()]
        print(f"{m:10s} " + " ".join(f"{c:>22s}" for c in cells))
    print("p vs GOLLUM:", result["p_vs_gollum"])


if __name__ == "__main__":
    main()
