"""Programming by demonstration: both showcases recorded, fitted and replayed.

Showcases (``gollum.demonstration.MOTIONS``): ``morf-showcase`` (MORF walks,
turns on the spot, waves its right front leg, walks again: 4 segments, 3
distinct) and ``pusher-showcase`` (Gymnasium's Pusher arm pushes, sweeps,
pushes again: 3 segments, 2 distinct). Each is recorded from the scripted
teacher (``gollum demo-record``) and fitted with replays on the robot
(``gollum imitate``). Variants, to show what the defaults buy: ``default``;
``no-dwell`` (a teacher that never holds a key pose: a pure raised-cosine
blend); ``no-cue-lead`` (the context given at the ring's switching cycle
start, not a quarter period before); ``own-onset`` (every cycle's key poses
rotated by one, so the parts no longer share their first action).

JSON: ``rms_error_rad`` (showcase → segment → RMS joint error of the replay,
default variant), ``worst_joint_rms_rad`` (same, the worst joint's),
``subnetworks``, ``segments`` (count) and ``distinct`` (distinct parts) per
showcase, ``iterations`` (replay refinements to reach the error),
``fit_seconds`` (timing, growth and the first fit, one core) and
``total_seconds`` (with the replays), ``variants`` (variant → showcase →
worst segment RMS and subnetworks), ``machine``.
"""

from __future__ import annotations

import argparse
import platform
import time
from dataclasses import replace
from pathlib import Path
from typing import Any

import gymnasium as gym

import gollum.envs  # noqa: F401 - registers the robots
from gollum.atomic import write_json
from gollum.demonstration import MOTIONS, ImitationConfig, imitate, record
from gollum.demonstration.replay import on_robot
from gollum.experiments.backends import machine

VARIANTS = ("default", "no-dwell", "no-cue-lead", "own-onset")


def one(showcase: str, variant: str) -> dict[str, Any]:
    """Record, fit and replay one showcase under one variant."""
    motion = MOTIONS[showcase]
    if variant == "no-dwell":
        motion = replace(motion, dwell=0.0)
    if variant == "own-onset":
        parts = tuple((replace(c, poses=(*c.poses[1:], c.poses[0])), n) for c, n in motion.parts)
        motion = replace(motion, parts=parts)
    cfg = ImitationConfig(cue_lead=0.0) if variant == "no-cue-lead" else ImitationConfig()
    env = gym.make(motion.env_id).unwrapped
    demo = record(env, motion)
    start = time.perf_counter()
    fit = imitate(demo, env.output_spec, on_robot(env), cfg)
    total = time.perf_counter() - start
    env.close()
    return {
        "segments": fit.segments,
        "subnetworks": fit.network.n_subnetworks,
        "distinct": len(motion.cues),
        "iterations": len(fit.history) - 1,
        "fit_seconds": fit.fit_seconds,
        "total_seconds": total,
        "tau": fit.tau,
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", type=Path, help="write results here")
    args = parser.parse_args()
    runs = {v: {s: one(s, v) for s in MOTIONS} for v in VARIANTS}
    default = runs["default"]
    out = {
        "rms_error_rad": {
            s: {x["segment"]: x["rms_rad"] for x in r["segments"]} for s, r in default.items()
        },
        "worst_joint_rms_rad": {
            s: {x["segment"]: x["worst_joint_rms_rad"] for x in r["segments"]}
            for s, r in default.items()
        },
        "subnetworks": {s: r["subnetworks"] for s, r in default.items()},
        "segments": {s: len(r["segments"]) for s, r in default.items()},
        "distinct": {s: r["distinct"] for s, r in default.items()},
        "skills": {s: [x["skill"] for x in r["segments"]] for s, r in default.items()},
        "iterations": {s: r["iterations"] for s, r in default.items()},
        "fit_seconds": {s: round(r["fit_seconds"], 2) for s, r in default.items()},
        "total_seconds": {s: round(r["total_seconds"], 2) for s, r in default.items()},
        "variants": {
            v: {
                s: {
                    "worst_segment_rms_rad": max(x["rms_rad"] for x in r["segments"]),
                    "subnetworks": r["subnetworks"],
                }
                for s, r in per.items()
            }
            for v, per in runs.items()
        },
        "machine": f"{machine()}, {platform.python_version()}",
    }
    print(f"{'showcase':<16} {'segment':<12} {'skill':>5} {'RMS rad':>8} {'worst joint':>11}")
    for s, r in default.items():
        for x in r["segments"]:
            print(
                f"{s:<16} {x['segment']:<12} {x['skill']:>5} {x['rms_rad']:>8.4f} "
                f"{x['worst_joint_rms_rad']:>11.3f}"
            )
        print(
            f"{s:<16} {r['subnetworks']} subnetworks for {r['distinct']} distinct parts, "
            f"{r['iterations']} refinement(s), fit {r['fit_seconds']:.1f} s, "
            f"with replays {r['total_seconds']:.1f} s"
        )
    print(f"\n{'variant':<12} " + " ".join(f"{s:>28}" for s in MOTIONS))
    for v, per in out["variants"].items():
        cells = [
            f"{p['worst_segment_rms_rad']:.4f} rad, {p['subnetworks']} subnets"
            for p in per.values()
        ]
        print(f"{v:<12} " + " ".join(f"{c:>28}" for c in cells))
    if args.json:
        write_json(args.json, out)


if __name__ == "__main__":
    main()
