"""GOLLUM and CPG-RBF + PI^BB at matched gait frequencies (flat floor, speed reward).

Speed is stride × frequency, so a comparison of learners is only fair at the
same gait cycle. GOLLUM's cycle is set by τ (0.18, the paper's, gives 22
steps), the CPG-RBF's by φ = 2π / period (the comparison uses 30 steps, one
cycle per 30-step episode). This runs both at about 28, 22 and 15 steps per
cycle (GOLLUM τ 0.10, 0.18, 0.38), 5 seeds, 200 episodes, and reports the
speed at episodes 100 and 200 (mean of 10 episodes; mean [min, max] over
seeds). Writes JSON with ``speed_cm_s`` (run → episode → {mean, min, max}).
``--env`` runs another robot (e.g. ``gollum/Ant-v0``; the cycles are
GOLLUM's on MORF, its ring's period does not depend on the body).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from gollum.atomic import write_json
from gollum.envs import DEFAULT_ROBOT
from gollum.experiments.backends import start_all, sweep_parser
from gollum.experiments.compare import MARKS, train
from gollum.experiments.summary import at_marks
from gollum.network import NetworkConfig

CYCLES = {28: 0.10, 22: 0.18, 15: 0.38}
"""Steps per gait cycle → GOLLUM's τ giving it (measured ring periods)."""


def one(args: tuple[str, int, int, int, str]) -> tuple[str, int, int, list[float]]:
    """Per-episode speeds of one (method, cycle, seed) on the robot ``env_id``."""
    method, cycle, seed, episodes, env_id = args
    ring = {"network": NetworkConfig(tau=CYCLES[cycle]), "tau.sigma": 0.0}  # τ held there
    settings = {"period": cycle} if method == "cpg-rbf" else ring
    run = train(method, seed, episodes, settings=settings, env_id=env_id)
    return method, cycle, seed, run.speed_cm_s


def main() -> None:
    parser = sweep_parser(__doc__, Path("benchmarks/results/gait_frequency.json"))
    parser.add_argument("--env", default=DEFAULT_ROBOT, help="the robot (default: MORF)")
    args = parser.parse_args()
    jobs = [
        (m, c, s, args.episodes, args.env)
        for m in ("gollum", "cpg-rbf")
        for c in CYCLES
        for s in range(args.seeds)
    ]
    done = start_all(one, jobs, args.workers, args.backend, args.address).get()
    table: dict[str, dict[str, dict[str, float]]] = {}
    for m in ("gollum", "cpg-rbf"):
        for c in CYCLES:
            a = np.array([v for mm, cc, _, v in done if (mm, cc) == (m, c)])
            key = f"{m} {c} steps" + (f" (tau {CYCLES[c]})" if m == "gollum" else "")
            table[key] = at_marks(a, MARKS, 2)
    print(f"{'run':28s} " + " ".join(f"{'ep ' + str(k):>20s}" for k in MARKS))
    for key, row in table.items():
        cells = [f"{v['mean']:6.2f} [{v['min']:.1f}, {v['max']:.1f}]" for v in row.values()]
        print(f"{key:28s} " + " ".join(f"{c:>20s}" for c in cells))
    args.json.parent.mkdir(parents=True, exist_ok=True)
    result = {"speed_cm_s": table, "seeds": args.seeds, "episodes": args.episodes, "env": args.env}
    write_json(args.json, result)


if __name__ == "__main__":
    main()
