"""Fair tuning on the flat floor: the same 4-trial grid for every method.

Writes ``benchmarks/results/tune_flat.json`` (per method: the trials, their
per-seed last-10-episode speeds and scores, and ``chosen``). Resumes: runs
already in the JSON are skipped. DroQ trials cost ≈ 17–75 CPU minutes a seed.
"""

from __future__ import annotations

from pathlib import Path

from gollum.envs import DEFAULT_ROBOT
from gollum.experiments.backends import sweep_parser
from gollum.experiments.methods import METHODS
from gollum.experiments.tuning import TUNING_SEEDS, table, tune


def main() -> None:
    parser = sweep_parser(__doc__, Path("benchmarks/results/tune_flat.json"), seeds=None)
    parser.add_argument("--methods", default=",".join(METHODS))
    parser.add_argument("--seeds", default=",".join(map(str, TUNING_SEEDS)))
    parser.add_argument("--env", default=DEFAULT_ROBOT, help="the robot (and servo profile)")
    args = parser.parse_args()
    seeds = tuple(int(s) for s in args.seeds.split(","))
    print(
        table(
            tune(
                tuple(args.methods.split(",")),
                seeds,
                args.episodes,
                args.workers,
                args.json,
                args.backend,
                args.address,
                args.env,
            )
        )
    )


if __name__ == "__main__":
    main()
