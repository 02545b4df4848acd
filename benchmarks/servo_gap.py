"""What the paper's servos cost GOLLUM and the CPG-RBF, one servo property at a time.

The paper-sim profile (docs/environment.md, "Servo profiles") differs from
the XM430 datasheet's in two properties: its torque–speed line (4.8 N·m,
at most 1.8 rad/s, vs 4.1 N·m and 4.8 rad/s) and a stiffer position loop
(59.9 rad/s of no-load speed per rad of error vs 19.0). This trains GOLLUM
and CPG-RBF + PI^BB (published settings, flat floor, 200 episodes, seeds
0…n−1) under each profile, then walks every trained controller for 200
steps (the first 50 left out) under four servos: the datasheet's,
the datasheet's line with paper-sim's stiffness (``stiff``), paper-sim's
line with the datasheet's stiffness (``capped``), and paper-sim. Per walk: speed,
power and the TC joints' reach (the swing of the joint angle over the swing
of its target: 1 = the leg follows its command). Per controller, from its
walk under its own profile: its fastest target (the 95th percentile over
steps of |Δq|/Δt, fastest joint; rad/s) and the TC joints' short phase (the
share of steps in which a TC target moves in its rarer direction: 0.5 for
a sine, ≈ 0.25 for a swing between two of four via points).

Each CPG-RBF's gait is also fitted into a one-ring GOLLUM network (its
commanded targets under its own profile as a demonstration,
:func:`gollum.demonstration.imitate`: τ matched to its period, W_M by
least squares; rows ``gollum fitted to cpg-rbf <profile>``): can the
network express that gait, whatever its learner finds?

``--taus`` also trains GOLLUM under paper-sim with τ fixed at each value
(``tau.sigma=0``: a slower cycle gives the swing more time; rows ``gollum
paper-sim τ <τ>``; the default learns each skill's τ), and GOLLUM is
trained under paper-sim with the paper's motor layer too (one W_M column
per joint, τ fixed: ``PAPER_MOTOR``, the default before the defaults
search; row ``gollum paper-sim paper motor``).
JSON: ``runs`` (method, profile [, variant] → ``trained``: the speed of the last
10 training episodes {mean, min, max} over seeds; ``walks``: servo →
{speed_cm_s, power_w, reach_tc}; ``fastest_target_rad_s``;
``short_phase_tc``; means over seeds), ``servos``, ``seeds``, ``episodes``.
"""

from __future__ import annotations

import itertools
import sys
import tempfile
from collections.abc import Callable
from dataclasses import asdict, replace
from pathlib import Path
from typing import Any

import numpy as np

from gollum.atomic import write_json
from gollum.baselines.cpg_rbf_pibb import for_body
from gollum.demonstration import Demonstration, imitate
from gollum.demonstration.fit import start
from gollum.envs.morf import constants as K
from gollum.envs.morf.env import CONTROL_HZ, MorfEnv
from gollum.envs.morf.servo import SERVOS, ServoProfile
from gollum.experiments.backends import sweep_parser, unordered
from gollum.experiments.compare import progress, train
from gollum.experiments.methods import method, saved_cpg_rbf
from gollum.experiments.summary import WINDOW, spread
from gollum.learning.config import PAPER_MOTOR
from gollum.network import NetworkConfig, load

PROFILES = {"datasheet": "gollum/MORF-v0", "paper-sim": "gollum/MORF-papersim-v0"}
"""The training profiles → their env ids."""


def speed_per_error(p: ServoProfile) -> float:
    """The no-load joint speed per rad of position error (1/s), kp / (damping + kv)."""
    return p.kp / (p.damping + p.kv)


def crossed(line: ServoProfile, gains: ServoProfile, name: str) -> ServoProfile:
    """``line``'s torque–speed line (stall torque, no-load speed) with
    ``gains``' speed per rad of error (and its kv)."""
    kp = speed_per_error(gains) * (line.damping + gains.kv)
    return replace(line, name=name, kp=kp, kv=gains.kv)


_D, _P = SERVOS["datasheet"], SERVOS["paper-sim"]
WALK_SERVOS: dict[str, ServoProfile] = {
    "datasheet": _D,
    "stiff": crossed(_D, _P, "stiff"),
    "capped": crossed(_P, _D, "capped"),
    "paper-sim": _P,
}
"""The servos each trained controller walks under: the two profiles, and
each of paper-sim's two properties alone."""
METHODS = ("gollum", "cpg-rbf")
STEPS, SETTLE = 200, 50
TC = np.array([j.endswith("_TC") for j in K.JOINTS])
Job = tuple[str, str, int, int, str, dict[str, Any]]
"""(method, training profile, seed, episodes, the variant's name ('' for
the published settings) and its settings)."""


Step = Callable[[np.ndarray], np.ndarray]
"""observation → joint targets."""


def policy(name: str, folder: Path) -> Callable[[MorfEnv], Step]:
    """The saved controller of method ``name`` in ``folder``, made for an env."""
    if name == "gollum":
        return lambda env: load(folder / method(name).controller).step
    weights, period = saved_cpg_rbf(folder)
    return lambda env: for_body(env, period, weights).step


def imitation(targets: np.ndarray, env: MorfEnv) -> Callable[[MorfEnv], Step]:
    """A one-ring GOLLUM network whose W_M is fitted to ``targets`` (a
    controller's commanded joint targets; :func:`gollum.demonstration.imitate`,
    no refinement on the robot), replayed from its reset."""
    demo = Demonstration((np.arange(len(targets)) + 1) * env.dt, targets, env.output_spec.names)
    fit = imitate(demo, env.output_spec)

    def make(env: MorfEnv) -> Step:
        start(fit.network, fit.context, fit.lead)
        cue = itertools.cycle(fit.context)
        return lambda obs: fit.network.step(next(cue))

    return make


def walk(make: Callable[[MorfEnv], Step], servo: ServoProfile) -> tuple[dict[str, float], Any]:
    """Walk a controller ``STEPS`` steps under ``servo``: (speed, power, the
    TC reach) and its targets, after ``SETTLE`` steps."""
    env = MorfEnv(servo=servo)
    obs, _ = env.reset(seed=0)
    step = make(env)
    rows = []
    for _ in range(STEPS):
        target = np.array(step(obs), dtype=float)
        obs, _, _, _, info = env.step(target)
        rows.append((target, info["joint_position"], info["velocity"], info["power"].sum()))
    targets, angles, speed, power = (np.array(c) for c in zip(*rows[SETTLE:], strict=True))
    span = np.ptp(targets[:, TC], axis=0)
    moving = span > 1e-6  # a joint held still has no reach
    reach = np.ptp(angles[:, TC], axis=0)[moving] / span[moving]
    figures = {
        "speed_cm_s": 100 * float(speed.mean()),
        "power_w": float(power.mean()),
        "reach_tc": float(reach.mean()) if moving.any() else float("nan"),
    }
    return figures, targets


def shape(targets: np.ndarray) -> dict[str, float]:
    """The targets' fastest change (rad/s) and the TC joints' short phase."""
    rate = np.abs(np.diff(targets, axis=0)) * CONTROL_HZ
    d = np.diff(targets[:, TC], axis=0)
    short = np.minimum((d > 0).mean(axis=0), (d < 0).mean(axis=0))
    return {
        "fastest_target_rad_s": float(np.percentile(rate, 95, axis=0).max()),
        "short_phase_tc": float(short.mean()),
    }


def row(make: Callable[[MorfEnv], Step], profile: str) -> tuple[dict[str, Any], Any]:
    """Walks under every servo, the targets' shape under ``profile``, and
    those targets."""
    walks = {s: walk(make, servo) for s, servo in WALK_SERVOS.items()}
    own = walks[profile][1]
    return {"walks": {s: w for s, (w, _) in walks.items()}, **shape(own)}, own


def one(job: Job) -> list[dict[str, Any]]:
    """Train (method, profile, seed), then walk it under every servo; a
    CPG-RBF's gait also fitted into a GOLLUM ring and walked."""
    name, profile, seed, episodes, variant, settings = job
    with tempfile.TemporaryDirectory() as tmp:
        run = train(name, seed, episodes, Path(tmp), settings, PROFILES[profile])
        figures, targets = row(policy(name, Path(tmp)), profile)
    key = f"{name} {profile}" + (f" {variant}" if variant else "")
    out = [{"row": key, "job": job, "trained": float(np.mean(run.speed_cm_s[-WINDOW:])), **figures}]
    if name == "cpg-rbf":
        try:
            fitted, _ = row(imitation(targets, MorfEnv(servo=SERVOS[profile])), profile)
        except ValueError as e:  # a gait not learned yet (a short budget): nothing to fit
            print(f"{key} seed {seed}: not fitted ({e})", file=sys.stderr)
        else:
            out.append({"row": f"gollum fitted to {key}", "job": job, **fitted})
    return out


def _label(done: list[dict[str, Any]]) -> str:
    name, profile, seed, _, variant, _ = done[0]["job"]
    label = f", {variant}" if variant else ""
    return f"done: {name} under {profile}{label}, seed {seed}: {done[0]['trained']:.2f} cm/s"


def summarise(done: list[dict[str, Any]]) -> dict[str, Any]:
    """Per row, the mean over seeds of every figure; the trained speed with
    its spread."""
    out: dict[str, Any] = {}
    for key in dict.fromkeys(d["row"] for d in done):
        runs = [d for d in done if d["row"] == key]
        walks = {
            s: {f: round(float(np.mean([r["walks"][s][f] for r in runs])), 3) for f in w}
            for s, w in runs[0]["walks"].items()
        }
        fitted = "trained" not in runs[0]  # a fitted gait: nothing trained
        trained = {} if fitted else {"trained": spread([r["trained"] for r in runs], 2)}
        out[key] = {
            **trained,
            "walks": walks,
            **{
                f: round(float(np.mean([r[f] for r in runs])), 3)
                for f in ("fastest_target_rad_s", "short_phase_tc")
            },
        }
    return out


def print_table(rows: dict[str, Any]) -> None:
    """Per controller: trained speed; per servo: cm/s, W, TC reach; the
    targets' fastest change and short phase."""
    servos = list(WALK_SERVOS)
    print(
        f"{'controller (trained under)':36s} {'trained':>7s} "
        + " ".join(f"{s + ': cm/s W reach':>22s}" for s in servos)
        + f" {'fastest':>7s} {'short':>5s}"
    )
    for key, r in rows.items():
        cells = (r["walks"][s] for s in servos)
        walks = " ".join(
            f"{w['speed_cm_s']:10.1f} {w['power_w']:5.0f} {w['reach_tc']:5.2f}" for w in cells
        )
        print(
            f"{key:36s} {r['trained']['mean'] if 'trained' in r else float('nan'):7.2f} {walks} "
            f"{r['fastest_target_rad_s']:7.2f} {r['short_phase_tc']:5.2f}"
        )


def main() -> None:
    parser = sweep_parser(__doc__)
    parser.add_argument(
        "--taus", default="0.12,0.09", help="GOLLUM's fixed τ values under paper-sim ('' none)"
    )
    args = parser.parse_args()
    if args.episodes < WINDOW:
        parser.error(f"--episodes must be at least {WINDOW}")
    variants: dict[str, dict[str, Any]] = {
        f"τ {t}": {"network": NetworkConfig(tau=float(t)), "tau.sigma": 0.0}
        for t in args.taus.split(",")
        if t
    }
    variants["paper motor"] = dict(PAPER_MOTOR)
    seeds = range(args.seeds)
    jobs: list[Job] = [
        (m, p, s, args.episodes, "", {}) for m in METHODS for p in PROFILES for s in seeds
    ]
    jobs += [
        ("gollum", "paper-sim", s, args.episodes, v, c) for v, c in variants.items() for s in seeds
    ]
    finished = unordered(one, jobs, args.workers, args.backend, args.address)
    ordered = sorted(progress(finished, len(jobs), _label), key=lambda d: jobs.index(d[0]["job"]))
    done = [r for rows in ordered for r in rows]
    rows = summarise(done)
    print_table(rows)
    if args.json:
        result = {
            "runs": rows,
            "servos": {k: asdict(v) for k, v in WALK_SERVOS.items()},
            "seeds": args.seeds,
            "episodes": args.episodes,
            "steps": STEPS,
            "settle": SETTLE,
        }
        write_json(args.json, result)


if __name__ == "__main__":
    main()
