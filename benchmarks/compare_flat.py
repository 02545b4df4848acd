"""GOLLUM vs CPG-RBF + PI^BB, DNN + PPO, DNN + DroQ on the flat floor.

Writes ``benchmarks/results/compare_flat.json`` (keys ``speed_cm_s``: method
→ episode → {mean, min, max}; ``power_w`` and ``cot``: method → value at the
last mark; ``seeds``; ``p_vs_gollum``) and a PNG beside it. ``--env
gollum/MORF-papersim-v0`` runs under the authors' servo profile.
DroQ at 20 updates per step costs ≈ 17–75 CPU minutes per seed. Every
trained controller is kept in ``<json stem>_controllers/`` (for ``gollum
interpret --compare --controllers``); ``--settings`` runs each method with
the settings ``benchmarks/tune_flat.py`` chose. A stopped run resumes: the
seeds the JSON holds (same robot, budget, settings) are kept (``--rerun``
runs them again).
"""

from __future__ import annotations

from pathlib import Path

from gollum.envs import DEFAULT_ROBOT
from gollum.experiments.backends import sweep_parser
from gollum.experiments.compare import run_comparison, table
from gollum.experiments.methods import METHODS
from gollum.experiments.tuning import chosen_settings


def main() -> None:
    parser = sweep_parser(__doc__, Path("benchmarks/results/compare_flat.json"))
    parser.add_argument("--methods", default=",".join(METHODS))
    parser.add_argument("--env", default=DEFAULT_ROBOT, help="the robot (and servo profile)")
    parser.add_argument("--settings", type=Path, help="tune_flat.py JSON: use the chosen settings")
    parser.add_argument("--rerun", action="store_true", help="rerun the seeds the JSON holds")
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
        env_id=args.env,
        rerun=args.rerun,
    )
    print(table(result))


if __name__ == "__main__":
    main()
