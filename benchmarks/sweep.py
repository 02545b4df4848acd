"""The same sweep on the local process pool and on a local Ray.

``--runs`` runs (default 8: seeds 0–7 of the paper's ``slopes`` sequence,
650 episodes each, full method) through :func:`gollum.experiments.runner.run_experiment`
with ``backend="local"`` and then ``backend="ray"`` (``--workers`` CPUs each,
default all), each into a fresh directory; wall time of each, and whether
every run's records are identical (they must be: a run depends only on its
config). Run it on an otherwise idle machine.

JSON: ``wall_s`` {``local``, ``ray``}, ``overhead`` (ray ÷ local − 1),
``runs``, ``workers``, ``identical``, ``machine``.
"""

from __future__ import annotations

import argparse
import os
import tempfile
import time
from pathlib import Path

from gollum.atomic import write_json
from gollum.experiments.backends import machine
from gollum.experiments.runner import run_experiment
from gollum.faults import records_without_times


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", type=Path, help="write results here")
    parser.add_argument("--runs", type=int, default=8)
    parser.add_argument("--workers", type=int, default=os.cpu_count() or 1)
    parser.add_argument("--experiment", default="slopes")
    args = parser.parse_args()
    wall, dirs = {}, {}
    with tempfile.TemporaryDirectory() as tmp:
        for backend in ("local", "ray"):
            t0 = time.perf_counter()
            parent = run_experiment(
                args.experiment,
                seeds=args.runs,
                workers=args.workers,
                backend=backend,
                out=Path(tmp) / backend,
            )
            wall[backend] = time.perf_counter() - t0
            dirs[backend] = sorted(p for p in parent.iterdir() if (p / "records.csv").exists())
        identical = all(
            records_without_times(a) == records_without_times(b)
            for a, b in zip(dirs["local"], dirs["ray"], strict=True)
        )
    result = {
        "wall_s": wall,
        "overhead": wall["ray"] / wall["local"] - 1,
        "runs": args.runs,
        "workers": args.workers,
        "experiment": args.experiment,
        "identical": identical,
        "machine": machine(),
    }
    print(f"{'backend':<8}{'wall (s)':>10}")
    for backend, seconds in wall.items():
        print(f"{backend:<8}{seconds:10.1f}")
    print(f"overhead {result['overhead']:+.1%}, identical: {identical}")
    if args.json:
        write_json(args.json, result)


if __name__ == "__main__":
    main()
