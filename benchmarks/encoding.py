"""GOLLUM's motor encoding: a W_M column per joint, per joint type, or per type and side.

Flat floor, speed reward, published settings otherwise, 200 episodes, seeds
0…n−1, on MORF under both servo profiles and on the amputated MORF (its
trot), with τ fixed (the paper's 0.18) and learned (σ_τ 0.06).
``encoding="gait"`` (:mod:`gollum.learning.encoding`) shares each joint
type's column between the legs of a group of the robot's gait (MORF's
tripods), the other group half a cycle late, as the CPG-RBF's indirect
encoding: 12 weights per ring instead of 72 on MORF; ``"sided"`` shares
them only within a side (24 on MORF). Reports speed at episodes 100 and
200 (mean of the 10 episodes before the mark; mean [min, max] over seeds)
and power at 200; then what each encoding learns of the other commanded
directions on the datasheet MORF (τ fixed, ``--command-episodes``, default
150: the mean of the last 10 episodes).
Writes JSON with ``speed_cm_s`` (run → episode → {mean, min, max}),
``power_w`` (run → W), ``per_seed_200`` (run → list), ``command_cm_s``
(encoding → command → {mean, min, max}), ``seeds``.
"""

from __future__ import annotations

import argparse

import numpy as np

from gollum.atomic import write_json
from gollum.experiments.backends import start_all, sweep_parser
from gollum.experiments.compare import MARKS, train
from gollum.experiments.summary import WINDOW, at_marks, spread
from gollum.learning.config import ENCODINGS

ROBOTS = {
    "datasheet": "gollum/MORF-v0",
    "paper-sim": "gollum/MORF-papersim-v0",
    "amputated": "gollum/MORF-amputated-v0",
}
"""Run name → env id: MORF with either servo profile, the amputated MORF."""
VARIANTS = {
    f"{e}, {t}": {"encoding": e, **tau}
    for tau, t in (({"tau.sigma": 0.0}, "fixed τ"), ({"tau.sigma": 0.06}, "learned τ"))
    for e in ENCODINGS
}
COMMANDS = ("backward", "left")
"""The directions that ask more than walking forward (turning: the sides differ)."""


def one(args: tuple[str, str, int, int]) -> tuple[list[float], list[float]]:
    """Per-episode speeds and powers of one (robot, variant, seed)."""
    robot, variant, seed, episodes = args
    run = train("gollum", seed, episodes, settings=VARIANTS[variant], env_id=ROBOTS[robot])
    return run.speed_cm_s, run.power_w


def one_command(args: tuple[str, str, int, int]) -> float:
    """Mean speed (cm/s) of the last 10 of ``episodes`` learning one
    commanded direction with one encoding, datasheet MORF, τ fixed."""
    encoding, command, seed, episodes = args
    settings = {"encoding": encoding, "command": command, "tau.sigma": 0.0}
    run = train("gollum", seed, episodes, settings=settings, env_id=ROBOTS["datasheet"])
    return float(np.mean(run.speed_cm_s[-WINDOW:]))


def commands(args: argparse.Namespace) -> dict[str, dict[str, dict[str, float]]]:
    """Encoding → command → spread over seeds, printed as a table."""
    cells = [(e, c) for e in ENCODINGS for c in COMMANDS]
    jobs = [(e, c, s, args.command_episodes) for e, c in cells for s in range(args.seeds)]
    done = start_all(one_command, jobs, args.workers, args.backend, args.address).get()
    table: dict[str, dict[str, dict[str, float]]] = {e: {} for e in ENCODINGS}
    for i, (e, c) in enumerate(cells):
        table[e][c] = spread(done[i * args.seeds : (i + 1) * args.seeds], 2)
    print(f"\n{args.command_episodes} episodes per command (cm/s, mean of the last 10)")
    print(f"{'encoding':10s}" + "".join(f"{c:>22s}" for c in COMMANDS))
    for e, row in table.items():
        text = [f"{v['mean']:.2f} [{v['min']:.1f}, {v['max']:.1f}]" for v in row.values()]
        print(f"{e:10s}" + "".join(f"{t:>22s}" for t in text))
    return table


def main() -> None:
    parser = sweep_parser(__doc__)
    parser.add_argument("--command-episodes", type=int, default=150)
    args = parser.parse_args()
    runs = [f"{r}: {v}" for r in ROBOTS for v in VARIANTS]
    jobs = [(*r.split(": "), s, args.episodes) for r in runs for s in range(args.seeds)]
    done = start_all(one, jobs, args.workers, args.backend, args.address).get()
    speed, power, last = {}, {}, {}
    for i, r in enumerate(runs):
        rows = done[i * args.seeds : (i + 1) * args.seeds]
        s, p = np.array([d[0] for d in rows]), np.array([d[1] for d in rows])
        speed[r] = at_marks(s, MARKS, 2)
        power[r] = round(float(p[:, -WINDOW:].mean()), 1)
        last[r] = [round(float(x), 2) for x in s[:, -WINDOW:].mean(axis=1)]
    print(f"{'run':30s} " + " ".join(f"{'ep ' + m:>20s}" for m in speed[runs[0]]) + "  power")
    for r in runs:
        cells = [f"{v['mean']:6.2f} [{v['min']:.1f}, {v['max']:.1f}]" for v in speed[r].values()]
        print(f"{r:30s} " + " ".join(f"{c:>20s}" for c in cells) + f"  {power[r]:5.1f} W")
    directions = commands(args)
    if args.json:
        result = {
            "speed_cm_s": speed,
            "power_w": power,
            "per_seed_200": last,
            "command_cm_s": directions,
            "seeds": args.seeds,
            "episodes": args.episodes,
            "window": WINDOW,
        }
        write_json(args.json, result)


if __name__ == "__main__":
    main()
