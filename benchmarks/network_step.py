"""µs per GollumNetwork.step, with and without the motor gradient, and ms and
MB per learning update (``GollumLearner.end_episode``), vs K.

Prints a table and writes JSON with keys ``us_per_step``,
``us_per_step_with_grad``, ``us_per_step_compiled`` (the same step in
compiled code, ``GOLLUM_COMPILED=1``; K → µs), ``ms_per_update`` and
``mb_per_update`` (the update's peak of new allocations, tracemalloc) and
``params_per_subnetwork``. The update is timed on a network whose last
skill is selected, after 30 steps, with the replay full (issue 38's goal:
K = 256 ≤ 150 ms and ≤ 200 MB).
Reference (issue): the authors' PyTorch network takes 260–425 µs per
forward + backward step on one CPU thread; goal K = 4 step + gradient ≤ 26 µs
and K = 256 at most 20× the cost of K = 16.
"""

from __future__ import annotations

import argparse
import platform
import time
import tracemalloc
from pathlib import Path

import numpy as np

from gollum.atomic import write_json
from gollum.experiments.backends import machine
from gollum.learning.config import LearnerConfig
from gollum.learning.learner import GollumLearner
from gollum.network import GollumNetwork, OutputSpec, gradients
from gollum.network.classifier import fit_selection

N_FEEDBACK, N_JOINTS = 21, 18
KS = (1, 4, 16, 64, 256)


def build(k: int, compiled: bool = False) -> GollumNetwork:
    """A K-subnetwork MORF-sized network (each grown from the previous),
    stepping in compiled code if ``compiled``."""
    net = GollumNetwork(N_FEEDBACK, OutputSpec.uniform(N_JOINTS), compiled=compiled)
    rng = np.random.default_rng(0)
    for source in range(k - 1):
        net.grow(source)
    net.params.W_M[:] = rng.normal(0, 0.3, net.params.W_M.shape)
    net.reset()
    return net


EPISODE = 30


ROUNDS = 10
"""Each variant's time is its best of this many rounds, the variants of one K
taking turns round by round, so a burst of load elsewhere on the machine
slows one round of each, not all rounds of one."""


def time_per_step(net: GollumNetwork, grad: str, steps: int) -> float:
    """Mean µs per step over ``steps`` steps (whole episodes).

    ``grad``: ``"none"``; ``"call"`` = ``motor_gradient()`` after every step;
    ``"episode"`` = what the learner does: keep raw and M each step and take
    |∂M/∂W_M| for the whole 30-step episode in one vectorised call.
    """
    fb = np.random.default_rng(1).normal(size=N_FEEDBACK)
    t0 = time.perf_counter()
    for _ in range(steps // EPISODE):
        raws, ms = [], []
        for _ in range(EPISODE):
            net.step(fb)
            if grad == "call":
                net.motor_gradient()
            elif grad == "episode":
                raws.append(net.premotor_raw)
                ms.append(net.signals_M)
        if grad == "episode":
            gradients.motor_gradient(np.array(raws), np.array(ms), net.output.gains)
    return (time.perf_counter() - t0) / (steps - steps % EPISODE) * 1e6


def best_times(k: int, steps: int) -> dict[str, float]:
    """Best-of-:data:`ROUNDS` µs per step of each variant at ``k``
    (NumPy step, + gradient per episode, + gradient per call, compiled)."""
    variants = {
        "none": (build(k), "none"),
        "episode": (build(k), "episode"),
        "call": (build(k), "call"),
        "compiled": (build(k, compiled=True), "none"),
    }
    best = dict.fromkeys(variants, np.inf)
    for _ in range(ROUNDS):
        for name, (net, grad) in variants.items():
            best[name] = min(best[name], time_per_step(net, grad, steps))
    return best


def update_cost(k: int, episodes: int = 14) -> tuple[float, float]:
    """Best ms of ``end_episode`` after each of ``episodes`` episodes (the
    replay fills over the first 10), and its peak MB of new allocations.
    Each skill has its own feedback template; the last one is met."""
    rng = np.random.default_rng(0)
    net = build(k)
    net.params.W_O[:] = np.repeat(rng.normal(0, 1, (k, N_FEEDBACK)), 4, axis=0)
    fit_selection(net.params, net.structure, max_iter=50)
    fb = net.params.W_O[4 * (k - 1)].copy()
    net.reset(fb)
    learner = GollumLearner(
        net,
        LearnerConfig.from_dict({"neurogenesis": False, "growth.max_subnetworks": 1024}),
        seed=0,
    )
    times, peak = [], 0.0
    for e in range(episodes):
        learner.begin_episode(fb)
        for _ in range(EPISODE):
            learner.act(fb)
            learner.reward(float(rng.normal()))
        measure = e == episodes - 1
        if measure:
            tracemalloc.start()
        t0 = time.perf_counter()
        learner.end_episode()
        times.append(time.perf_counter() - t0)
        if measure:
            peak = tracemalloc.get_traced_memory()[1] / 2**20
            tracemalloc.stop()
    return 1e3 * min(times[10:-1]), peak


def params_per_subnetwork() -> dict[str, int]:
    """Non-zero-capable parameters one growth adds (W_PM cross entries excluded
    in ``sparse``: they are all zero until supplementary learning uses them)."""
    one, two = build(1), build(2)
    added = {
        name: int(getattr(two.params, name).size - getattr(one.params, name).size)
        for name in one.params.arrays()
    }
    w_pm_cross = added.pop("W_PM") - 4  # the new block's fixed identity diagonal
    sparse = sum(added.values())
    return {"sparse": sparse, "W_PM_cross_entries": w_pm_cross, **added}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", type=Path, help="write results here")
    parser.add_argument("--repeat", type=int, default=900, help="steps per round")
    args = parser.parse_args()
    if args.repeat < EPISODE:
        parser.error(f"--repeat must be at least one episode ({EPISODE} steps)")
    plain, grad, call, fast, update, memory = {}, {}, {}, {}, {}, {}
    build(1, compiled=True).step(np.zeros(N_FEEDBACK))  # compiled (or read from numba's cache)
    print(
        f"{'K':>5} {'µs/step':>10} {'+grad (episode)':>16} {'+grad (per call)':>17} "
        f"{'compiled':>9} {'ms/update':>10} {'MB/update':>10}"
    )
    for k in KS:
        best = best_times(k, args.repeat)
        plain[k], grad[k], call[k], fast[k] = (
            best[v] for v in ("none", "episode", "call", "compiled")
        )
        update[k], memory[k] = update_cost(k)
        print(
            f"{k:>5} {plain[k]:>10.1f} {grad[k]:>16.1f} {call[k]:>17.1f} {fast[k]:>9.1f} "
            f"{update[k]:>10.2f} {memory[k]:>10.2f}"
        )
    per_sub = params_per_subnetwork()
    ratio = grad[256] / grad[16]
    print(f"K=256 / K=16 (with grad): {ratio:.1f}x;  params per subnetwork: {per_sub}")
    if args.json:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        result = {
            "us_per_step": {str(k): round(v, 2) for k, v in plain.items()},
            "us_per_step_with_grad": {str(k): round(v, 2) for k, v in grad.items()},
            "us_per_step_with_grad_per_call": {str(k): round(v, 2) for k, v in call.items()},
            "us_per_step_compiled": {str(k): round(v, 2) for k, v in fast.items()},
            "ratio_k256_over_k16": round(ratio, 2),
            "ratio_k256_over_k16_compiled": round(fast[256] / fast[16], 2),
            "ms_per_update": {str(k): round(v, 3) for k, v in update.items()},
            "mb_per_update": {str(k): round(v, 2) for k, v in memory.items()},
            "params_per_subnetwork": per_sub,
            "machine": machine(),
            "python": platform.python_version(),
            "numpy": np.__version__,
        }
        write_json(args.json, result)


if __name__ == "__main__":
    main()
