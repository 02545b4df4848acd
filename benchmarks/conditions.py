"""How hard each condition is for the gait learned on the flat floor.

Per seed: learn the flat floor for 200 episodes (the paper's inverse-CoT
reward, :data:`REWARD`, as the paper's continual experiments start), then
walk the frozen gait (learning and exploration off, 10 s on a separate env)
on the flat floor and on every
condition below. ``transfer_ratio`` = frozen reward on the condition ÷ frozen
reward on flat; ``speed_ratio`` the same for forward speed; ``progress_m_25``
the mean forward progress (m) on 25° in those 10 s. With ``--after`` the
network then learns each condition for 150 episodes (from the flat gait) and
``after_learning`` is its frozen reward there ÷ the flat reward.

The target bands are the paper's observations on the physical robot
(Srisuchinnawong & Manoonpong, IJRR 2025, Results): e.g. on the thin mat the
reward fell from ≈ 2.0 to nearly 0, the feet stuck in the thick sponge, the
same gait worked on the rough paver (≈ 2.0), and 25° was beyond the robot
(it slid backwards). ``--networks DIR`` keeps the flat networks, so a change
of the simulated physics is re-measured without relearning; ``--only KEY ...``
re-measures those conditions and keeps the others from the ``--json`` file
(after a change to some terrains only; the flat floor must be unchanged:
checked by its frozen reward, bit for bit).
"""

from __future__ import annotations

import json
import tempfile
from pathlib import Path
from typing import Any

import numpy as np

from gollum.atomic import write_json
from gollum.envs.conditions import PAPER_CONDITIONS, Condition, Schedule
from gollum.experiments.backends import machine, start_all, sweep_parser
from gollum.learning.config import PAPER_MOTOR, LearnerConfig
from gollum.learning.evaluate import frozen
from gollum.learning.loop import RunConfig, advance, learn, start
from gollum.network.io import load, save

BANDS: dict[str, tuple[float, float]] = {
    "slope_10": (0.4, 0.7),
    "slope_15": (0.35, 0.7),
    "slope_25": (-np.inf, 0.1),
    "rf2_frozen": (0.3, 0.6),
    "slope_10_rf2": (-np.inf, 0.15),
    "thin_mat": (-np.inf, 0.25),
    "thick_sponge": (-np.inf, 0.15),
    "rough_paver": (0.8, 1.2),
    "inclined_paver": (0.15, 0.45),
    "gravel": (-np.inf, 0.2),
}
PAPER_AFTER = {
    "thin_mat": 0.5,
    "thick_sponge": 0.3,
    "inclined_paver": 0.3,
    "gravel": 0.6,
    "slope_10_rf2": 0.2,
}
"""The paper's recoveries after learning on the condition (÷ flat reward)."""
CALIBRATION = PAPER_MOTOR
"""The learner the bands are calibrated with: the paper's motor layer, as
the paper's robot learned it (the conditions are the simulator's physics;
GOLLUM's default learner then meets them in benchmarks/continual.py)."""
REWARD = "paper-cot"
"""The paper's inverse cost of transport, the motors' power alone: what the
bands were measured in (:mod:`gollum.rewards`; the league's ``cot`` adds
MORF's standby draw)."""
STEPS = 200
"""10 s of frozen walking at 20 Hz."""


def flat_network(seed: int, networks: Path) -> Path:
    """The seed's network after 200 flat episodes (learned once, then kept)."""
    path = networks / f"flat_seed{seed}.npz"
    if not path.exists():
        learner = LearnerConfig.from_dict({"reward": REWARD, **CALIBRATION})
        config = RunConfig(Schedule.constant(Condition(), 200), learner, seed=seed)
        with tempfile.TemporaryDirectory() as tmp:
            run = learn(config, tmp, progress=False)
            networks.mkdir(parents=True, exist_ok=True)
            save(run.learner.net, path)
    return path


def one_seed(args: tuple[int, Path, bool, list[str]]) -> dict[str, Any]:
    """Frozen transfer (and optionally learning) on the conditions ``keys``."""
    seed, networks, after, keys = args
    net = load(flat_network(seed, networks))
    base = frozen(net, Condition(), REWARD, steps=STEPS, seed=seed)
    out: dict[str, Any] = {"seed": seed, "flat_reward": base.reward, "flat_speed": base.speed_cm_s}
    for key in keys:
        c = PAPER_CONDITIONS[key]
        e = frozen(net, c, REWARD, steps=STEPS, seed=seed)
        out[key] = {
            "reward": e.reward,
            "speed_cm_s": e.speed_cm_s,
            "transfer_ratio": e.reward / base.reward,
            "speed_ratio": e.speed_cm_s / base.speed_cm_s,
        }
        if after:
            out[key]["after_learning"] = learned_on(net, c, seed) / base.reward
    return out


def learned_on(net: Any, condition: Condition, seed: int) -> float:  # noqa: ANN401
    """Frozen reward after 150 episodes of learning on ``condition`` from ``net``."""
    learner = LearnerConfig.from_dict({"reward": REWARD, **CALIBRATION})
    config = RunConfig(Schedule.constant(condition, 150), learner, seed=seed)
    with tempfile.TemporaryDirectory() as tmp:
        run = start(config, tmp, network=net)
        try:
            advance(run, progress=False)
        finally:
            run.close()
        return frozen(run.learner.net, condition, REWARD, steps=STEPS, seed=seed).reward


def merged(kept: list[dict[str, Any]], new: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """Per-seed results: ``kept`` with ``new``'s conditions replaced. Refuses
    when the flat floor's frozen reward moved (then nothing kept is valid)."""
    if [k["seed"] for k in kept] != [n["seed"] for n in new]:
        raise SystemExit("--only: the --json file holds other seeds; rerun every condition")
    for k, n in zip(kept, new, strict=True):
        if k["flat_reward"] != n["flat_reward"]:
            seed = n["seed"]
            raise SystemExit(f"--only: seed {seed}'s flat reward moved; rerun every condition")
    return [{**k, **n} for k, n in zip(kept, new, strict=True)]


def figure(result: dict[str, Any], path: Path) -> Path:
    """Bar chart: each condition's reward ratio (and after learning) against its band."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    keys = list(PAPER_CONDITIONS)
    x = np.arange(len(keys))
    fig, ax = plt.subplots(figsize=(9, 3.8))
    for i, k in enumerate(keys):
        lo, hi = BANDS[k]
        ax.add_patch(
            plt.Rectangle((i - 0.4, max(lo, -0.5)), 0.8, hi - max(lo, -0.5), color="0.88", zorder=0)
        )
    ratios = [result["transfer_ratio"][k] for k in keys]
    ax.bar(x - 0.17, ratios, 0.34, label="flat gait, frozen", color="tab:blue")
    if "after_learning" in result:
        after = [result["after_learning"][k] for k in keys]
        ax.bar(x + 0.17, after, 0.34, label="after 150 episodes there", color="tab:orange")
    ax.axhline(0, color="k", lw=0.6)
    ax.set_xticks(x, [k.replace("_", " ") for k in keys], rotation=30, ha="right", fontsize=8)
    ax.set_ylabel("reward ÷ flat-floor reward")
    top = max([1.3, *ratios, *(result.get("after_learning", {}).values())]) + 0.1
    ax.set_ylim(-0.6, top)
    ax.set_title("Conditions vs the paper's observations (grey: target band)", fontsize=9)
    ax.legend(fontsize=8, loc="upper left")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def main() -> None:
    parser = sweep_parser(__doc__, episodes=None)
    parser.add_argument("--networks", type=Path, default=Path("runs/conditions_networks"))
    parser.add_argument("--after", action="store_true", help="also learn 150 episodes on each")
    parser.add_argument(
        "--only", nargs="+", choices=list(PAPER_CONDITIONS), help="re-measure these; keep the rest"
    )
    args = parser.parse_args()
    if args.only and not (args.json and args.json.exists()):
        parser.error("--only needs the --json file whose other conditions it keeps")
    keys = args.only or list(PAPER_CONDITIONS)
    jobs = [(s, args.networks, args.after, keys) for s in range(args.seeds)]
    seeds = start_all(one_seed, jobs, args.workers, args.backend, args.address).get()
    if args.only:
        seeds = merged(json.loads(args.json.read_text())["per_seed"], seeds)
    result: dict[str, Any] = {"transfer_ratio": {}, "speed_ratio": {}, "bands": {}, "inside": {}}
    print(f"{'condition':<16} {'reward ratio':>13} {'band':>14} {'speed ratio':>12}")
    for key in PAPER_CONDITIONS:
        ratio = float(np.mean([s[key]["transfer_ratio"] for s in seeds]))
        speed = float(np.mean([s[key]["speed_ratio"] for s in seeds]))
        lo, hi = BANDS[key]
        result["transfer_ratio"][key], result["speed_ratio"][key] = ratio, speed
        result["bands"][key] = [None if np.isinf(lo) else lo, hi]
        result["inside"][key] = bool(lo <= ratio <= hi)
        band = f"{'' if np.isinf(lo) else lo}–{hi}"
        mark = "" if result["inside"][key] else "  OUT"
        print(f"{key:<16} {ratio:13.2f} {band:>14} {speed:12.2f}{mark}")
    steps_s = STEPS / 20
    result["progress_m_25"] = float(
        np.mean([s["slope_25"]["speed_cm_s"] for s in seeds]) / 100 * steps_s
    )
    print(f"progress on 25° in {steps_s:g} s: {result['progress_m_25']:.2f} m")
    if args.after:
        result["after_learning"] = {
            k: float(np.mean([s[k]["after_learning"] for s in seeds])) for k in PAPER_CONDITIONS
        }
        result["paper_after"] = PAPER_AFTER
        for k, v in result["after_learning"].items():
            print(f"after 150 episodes on {k}: {v:.2f} (paper {PAPER_AFTER.get(k, '—')})")
    result["seeds"] = args.seeds
    result["per_seed"] = seeds
    result["machine"] = machine()
    if args.json:
        write_json(args.json, result)
        figure(result, args.json.with_suffix(".png"))


if __name__ == "__main__":
    main()
