"""Mutation check of the growth and dual-learning mechanisms: would the tests
catch each one broken?

Each entry of :data:`MUTATIONS` breaks one mechanism the project keeps (a
name, the paper's or the project's reason for it, and ``(file, text,
replacement)`` edits whose text occurs exactly once). Each is applied to a
temporary copy of the project (never to the checkout), the growth and
learning tests (:data:`TESTS`) run there, and the mutation is ``caught`` if
at least one test fails, ``survived`` otherwise. A text that no longer occurs
is ``moved``: the code changed and the entry must follow it
(``tests/test_mutation_list.py`` checks that in CI). Goal: every mutation
caught.

    python benchmarks/mutation.py [--only M1 M2 ...] [--json benchmarks/results/mutation.json]

With ``--only``, the JSON keeps the other mutations' earlier results.
"""

from __future__ import annotations

import argparse
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

from gollum.atomic import write_json

ROOT = Path(__file__).resolve().parents[1]
TESTS = (
    "tests/learning/test_growth_soundness.py",
    "tests/learning/test_neurogenesis.py",
    "tests/learning/test_learning_rules.py",
    "tests/network/test_network_dynamics.py",
    "tests/network/test_network_outputs.py",
    "tests/learning/test_learning_loop.py",
    "tests/learning/test_profiles.py",
    "tests/learning/test_strategies.py",
    "tests/envs/test_ros_link.py",
    "tests/network/test_network_compiled.py",
    "tests/learning/test_kin_trials.py",
    "tests/learning/test_kinship.py",
    "tests/learning/test_blend_links.py",
)
L = "src/gollum/learning/learner.py"
R = "src/gollum/learning/replay.py"
N = "src/gollum/learning/neurogenesis.py"
C = "src/gollum/learning/critics.py"
S = "src/gollum/network/structure.py"
P = "src/gollum/network/control.py"
H = "src/gollum/learning/health.py"
T = "src/gollum/learning/tau.py"
G = "src/gollum/learning/gate.py"
CFG = "src/gollum/learning/config.py"
EWC = "src/gollum/learning/strategies/ewc.py"
PACK = "src/gollum/learning/strategies/packnet.py"
REH = "src/gollum/learning/strategies/rehearsal.py"
PGPE = "src/gollum/learning/pgpe.py"
JIT = "src/gollum/network/compiled.py"
KIN = "src/gollum/learning/trials.py"
FAM = "src/gollum/learning/kinship.py"
LNK = "src/gollum/learning/links.py"
Edit = tuple[str, str, str]

MUTATIONS: dict[str, tuple[str, list[Edit]]] = {
    "M1": (
        "primary mask 𝓜 without the per-step own mask",
        [(R, "mask = (e.B > c.mask_epsilon) & own", "mask = (e.B > c.mask_epsilon)")],
    ),
    "M2": (
        "critics fitted on all bases (no own mask)",
        [(R, "            b_own[:t],", "            nb[:t],")],
    ),
    "M3": (
        "M1 and M2 together",
        [
            (R, "mask = (e.B > c.mask_epsilon) & own", "mask = (e.B > c.mask_epsilon)"),
            (R, "            b_own[:t],", "            nb[:t],"),
        ],
    ),
    "M4": (
        "critic step capped at 1/λ (oscillates)",
        [(C, "lr = min(lr, 0.5 / max(lam, 1e-12))", "lr = min(lr, 1.0 / max(lam, 1e-12))")],
    ),
    "M5": ("critic step cap removed", [(C, "lr = min(lr, 0.5 / max(lam, 1e-12))", "lr = lr")]),
    "M6": (
        "growth links only ring 0 to the new ring",
        [
            (S, "kappa[firsts, n_old + 1] = True", "kappa[firsts[:1], n_old + 1] = True"),
            (S, "kappa[n_old, firsts + 1] = True", "kappa[n_old, firsts[:1] + 1] = True"),
        ],
    ),
    "M7": (
        "soft I' into the I layer (no winner-take-all)",
        [
            (
                P,
                "np.maximum(pre[2 * n :] + self._tau_s[k], 0.0, out=x[2 * n : 3 * n])",
                "np.maximum(pre[2 * n :] + (self.params.tau * self._ip if self._ip is not None"
                " else self._tau_s[k]), 0.0, out=x[2 * n : 3 * n])",
            )
        ],
    ),
    "M8": (
        "mismatch on all steps (settled-steps filter removed)",
        [
            (
                N,
                "keep = settled(episode)[:t]",
                "keep = np.ones(t, dtype=bool)",
            )
        ],
    ),
    "M9": (
        "growth patience ignored",
        [(G, "if self.pending.count < c.growth.patience:", "if False:")],
    ),
    "M10": (
        "the episode waiting for growth is learned",
        [
            (
                L,
                "            self.replay.drop_newest()\n",
                "            self._finite_update(episode)\n",
            )
        ],
    ),
    "M11": (
        "replay not cleared on growth",
        [(L, "        self.replay.clear()\n", "        pass\n")],
    ),
    "M12": (
        "primary mask of the newest episode's active rows removed",
        [
            (
                L,
                "mask_m = active_rows[:, None] & self.strategy.trainable()",
                "mask_m = np.ones(self.theta_M.shape, dtype=bool) & self.strategy.trainable()",
            )
        ],
    ),
    "M13": (
        "supplementary mask of the newest episode's active columns removed",
        [(L, "mask_pm = self._cross() & active_rows[None, :]", "mask_pm = self._cross()")],
    ),
    "M14": (
        "supplementary per-step column mask removed",
        [(R, "return rows, cols * self.mask", "return rows, cols")],
    ),
    "M15": (
        "a reuse names a skill the I layer does not select (I' not routed to it)",
        [(L, "            self.gate.route(decision, episode)\n", "")],
    ),
    "M16": (
        "templates ignored: grow on any observation mismatch",
        [(N, "        if held.any():\n", "        if False:\n")],
    ),
    "M17": (
        "a blank skill keeps the copied W_M",
        [(L, "p.W_M[rows] = p.W_V[rows] = 0.0", "p.W_V[rows] = 0.0")],
    ),
    "M18": (
        "helpful transfer inverted",
        [
            (
                N,
                'if cfg.growth.transfer == "helpful" and float(np.mean(episode.r)) <= 0:',
                'if cfg.growth.transfer == "helpful" and float(np.mean(episode.r)) > 0:',
            )
        ],
    ),
    "M19": (
        "I' not refitted after growth",
        [
            (
                L,
                "        net.params.W_Vd[rows] = 1.0\n        self.gate.fit_selection()\n",
                "        net.params.W_Vd[rows] = 1.0\n",
            )
        ],
    ),
    "M20": (
        "a new skill's band set to 1 (holds every later condition)",
        [
            (
                L,
                "net.params.W_Od[rows] = band",
                "net.params.W_Od[rows] = 1.0",
            )
        ],
    ),
    "M21": (
        "supplementary constants of the authors' code (lr 0.05, clip 0.1)",
        [
            (
                CFG,
                "lr=0.002, sigma=0.02, sigma_min=0.005, sigma_max=0.05, step_clip=0.02",
                "lr=0.05, sigma=0.02, sigma_min=0.005, sigma_max=0.05, step_clip=0.1",
            ),
        ],
    ),
    "M22": (
        "value mismatch always true",
        [
            (
                N,
                "return Mismatch(value_gap < 0, obs_gap > 0, value_gap, obs_gap)",
                "return Mismatch(True, obs_gap > 0, value_gap, obs_gap)",
            )
        ],
    ),
    "M23": (
        "ring health never counts a stall",
        [(H, "stalled += self.dwell > period", "stalled += 0")],
    ),
    "M24": (
        "exploration noise only for the skill the episode starts in (the authors' code)",
        [
            (
                L,
                "        if self.encoding:\n            eps_m = self.encoding.draw(eps_m)\n",
                "        if self.encoding:\n            eps_m = self.encoding.draw(eps_m)\n"
                "        _r = self.net.structure.neurons(int(np.argmax(self.net.B)) // 4)\n"
                "        _z = np.zeros_like(eps_m)\n"
                "        _z[_r] = eps_m[_r]\n"
                "        eps_m = _z\n",
            )
        ],
    ),
    "M25": (
        "any two novelties count as the same",
        [
            (
                N,
                "return bool(np.linalg.norm(fb - pending)",
                "return True or bool(np.linalg.norm(fb - pending)",
            )
        ],
    ),
    "M26": (
        "a growth request is never forgotten",
        [(G, "if p.count and index - p.episode > c.growth.memory:", "if False:")],
    ),
    "M27": (
        "critics of skills not selected in the newest episode move",
        [(C, "w[rows] = new[rows]", "w[:] = new")],
    ),
    "M28": (
        "growth at max_subnetworks recorded as nothing",
        [(N, 'return Decision("cap", active, test)', 'return Decision("none", active, test)')],
    ),
    "M29": (
        "patience reset by an episode a known skill serves (requests in a row)",
        [
            (
                G,
                '        if decision.kind != "grow":\n            return decision\n',
                '        if decision.kind != "grow":\n'
                "            self.pending = Pending.none(self.net.n_feedback)\n"
                "            return decision\n",
            )
        ],
    ),
    "M30": (
        "no warning at max_subnetworks",
        [(G, 'if decision.kind == "cap" and not self._capped:', "if False:")],
    ),
    "M31": (
        "templates never anchored (a gradual change drags one skill along)",
        [("src/gollum/learning/anchors.py", "self.episodes[skills] += 1", "pass")],
    ),
    "M34": (
        "reuse the first skill that holds the feedback, not the nearest",
        [
            (
                N,
                "return winner if distance[winner] <= distance.min() else int(distance.argmin())",
                "return int(np.flatnonzero(held)[0])",
            )
        ],
    ),
    "M35": (
        "I' not retrained on today's templates before a growth request counts",
        [
            (
                L,
                "                self.gate.fit_selection()\n                asked = decide(",
                "                asked = decide(",
            )
        ],
    ),
    "M37": (
        "critics read the own bases as a share of every basis (not among themselves)",
        [(R, "        b_own /= np.maximum(b_own.sum(axis=1, keepdims=True), 1e-9)\n", "")],
    ),
    "M32": (
        "links='tree' ignored (every ring linked with every other)",
        [
            (
                P,
                "self.structure.grow(link)",
                "self.structure.grow(None)",
            )
        ],
    ),
    "M33": (
        "a tree's new ring hangs from the skill it copies, not the previously active one",
        [(L, "source, parent=active)", "source)")],
    ),
    "M38": (
        "EWC's penalty never applied (fine-tuning under EWC's name)",
        [(EWC, "return proximal(theta, self.lam * self.importance, self.anchor)", "return theta")],
    ),
    "M39": (
        "PackNet's packed weights keep learning on a return to their task",
        [
            (
                PACK,
                "return np.zeros(self.shape, dtype=bool)\n        if self.task in self.pruned:",
                "return np.ones(self.shape, dtype=bool)\n        if self.task in self.pruned:",
            )
        ],
    ),
    "M40": (
        "PackNet evaluates every task with every weight (no task-aware mask)",
        [(PACK, "        return np.where(visible, theta, 0.0)", "        return theta")],
    ),
    "M41": (
        "rehearsal without behaviour cloning",
        [(REH, "        if not rehearsed or not self.cloning:", "        if True:")],
    ),
    "M42": (
        "rehearsal keeps the first episodes only (no reservoir replacement)",
        [(REH, "        if j < self.memory:", "        if False:")],
    ),
    "M43": (
        "a step answering stale feedback (a robot link's delay past its bound) still trains",
        [(L, '            self._trace["S"][-1] = NO_SKILL', "            pass")],
    ),
    "M44": (
        "a grown network's supplementary update on the rows 𝓜 opens, not its columns",
        [(PGPE, "np.flatnonzero(mask.any(axis=0))", "np.flatnonzero(mask.any(axis=1))")],
    ),
    "M45": (
        "an episode with no settled step tested on all its steps (a stall grows a duplicate)",
        [
            (
                N,
                "return Mismatch(False, False, 0.0, 0.0)",
                "keep = np.ones(t, dtype=bool)",
            )
        ],
    ),
    "M46": (
        "a deadlocked C layer left as it is (the ring never advances again)",
        [(P, "elif np.add.reduce(c) - top > 0.5 and self._deadlocked():", "elif False:")],
    ),
    "M47": (
        "two C neurons on at once taken for a hand-over whether or not κ links them",
        [(P, "return not (kappa[a, b] or kappa[b, a])", "return False")],
    ),
    "M48": (
        "a deadlock restarted at the first ring's first neuron, not the selected skill's",
        [(P, "self._x[NEURONS_PER_SUBNETWORK * k] = 1.0", "self._x[0] = 1.0")],
    ),
    "M50": (
        "EWC leaves a learned τ free (one ring's τ drifts to each new task)",
        [
            (
                EWC,
                "return proximal(tau, self.lam * self.tau_importance, self.tau_anchor)",
                "return tau",
            )
        ],
    ),
    "M51": (
        "the learner skips the strategy's step after each τ update",
        [
            (
                T,
                "tau = after(np.clip(tau, self.tau_lo, self.tau_hi))",
                "tau = np.clip(tau, self.tau_lo, self.tau_hi)",
            )
        ],
    ),
    "M49": (
        "the deadlocks not recorded per episode",
        [(H, '"health/deadlocks": int(deadlocks),', '"health/deadlocks": 0,')],
    ),
    "M52": (
        "a learned τ ignores the robot's shortest gait cycle",
        [(T, "self.tau_hi = min(c.tau.max, bound)", "self.tau_hi = c.tau.max")],
    ),
    "M53": (
        "the compiled step drives the first ring's selection neurons, not the selected ring's",
        [(JIT, "drive = tau[i] if i // R == k else 0.0", "drive = tau[i] if i // R == 0 else 0.0")],
    ),
    "M54": (
        "the compiled step never asks for the deadlock test",
        [(JIT, "        check = True\n", "        check = False\n")],
    ),
    "M55": (
        "a kin trial adopts weights that beat the skill's own by less than the margin",
        [(KIN, "self.scores[best] <= own + self.margin * abs(own)", "self.scores[best] <= own")],
    ),
    "M56": (
        "a kin trial's episodes are learned from",
        [(L, "learn = learn and not trial and bool(", "learn = learn and bool(")],
    ),
    "M57": (
        "a kin trial walks the skill's own weights with every candidate",
        [
            (
                KIN,
                "net.params.W_M[rows(s)] = theta_M[rows(k)]",
                "net.params.W_M[rows(s)] = theta_M[rows(s)]",
            )
        ],
    ),
    "M58": (
        "a kin trial goes on when the I layer leaves the skill under trial",
        [(KIN, "if np.mean(e.selected == s) < 0.5:", "if False:")],
    ),
    "M59": (
        "a new skill joins its source's family whatever its gait earned",
        [(FAM, "now >= self.share * reference", "True")],
    ),
    "M60": (
        "a blank skill joins the family of the skill it was not copied from",
        [(FAM, "kin = source >= 0 and reference > 0", "kin = reference > 0")],
    ),
    "M61": (
        "kin sharing hands on the weights but not τ",
        [(FAM, "tau[k], sigma_tau[k] = tau[skill], sigma_tau[skill]", "pass")],
    ),
    "M62": (
        "the skill selected on the fewest steps sets its family's pattern",
        [(FAM, "key=lambda s: (steps[s], s)", "key=lambda s: (-steps[s], s)")],
    ),
    "M63": (
        "blend links' updates are not tied back to one α per block",
        [(LNK, "return tied(theta), tied(sigma, np.ones((P, P)))", "return theta, sigma")],
    ),
    "M64": (
        "blend links explore every entry of a block on its own",
        [(LNK, "first = _blocks(eps)[:, 0, :, 0] * self.kinship.together()", "return eps")],
    ),
    "M66": (
        "blend links learned between skills that are not kin",
        [
            (
                LNK,
                "np.kron(self.kinship.together(), np.eye(P, dtype=bool))",
                "np.kron(np.ones_like(self.kinship.together()), np.eye(P, dtype=bool))",
            )
        ],
    ),
    "M67": (
        "blend links explored between skills that are not kin",
        [
            (
                LNK,
                "first = _blocks(eps)[:, 0, :, 0] * self.kinship.together()",
                "first = _blocks(eps)[:, 0, :, 0]",
            )
        ],
    ),
    "M65": (
        "tying a block overwrites the own blocks too",
        [(LNK, "_blocks(out)[own, :, own, :] = b[own, :, own, :]", "pass")],
    ),
}


def apply(root: Path, edits: list[Edit]) -> bool:
    """Apply ``edits`` under ``root``; False if a text does not occur exactly once."""
    for path, old, new in edits:
        file = root / path
        text = file.read_text() if file.exists() else ""
        if text.count(old) != 1:
            return False
        file.write_text(text.replace(old, new))
    return True


def check(name: str) -> dict[str, Any]:
    """Apply mutation ``name`` to a temporary copy and run :data:`TESTS` there."""
    what, edits = MUTATIONS[name]
    ignore = shutil.ignore_patterns(
        ".venv", "runs", ".git", "__pycache__", "*.egg-info", ".*_cache"
    )
    with tempfile.TemporaryDirectory() as tmp:
        copy = Path(tmp) / "project"
        shutil.copytree(ROOT, copy, ignore=ignore)
        if not apply(copy, edits):
            return {"mutation": name, "what": what, "result": "moved", "failed": [], "s": 0.0}
        t0 = time.perf_counter()
        env = dict(os.environ, PYTHONPATH=str(copy / "src"))
        cmd = [sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", "-rf", *TESTS]
        out = subprocess.run(cmd, cwd=copy, capture_output=True, text=True, env=env, timeout=1800)
        failed = sorted(set(re.findall(r"FAILED (\S+?)(?: - |\n|$)", out.stdout)))
        if out.returncode not in (0, 1):  # collection or import error: the mutation broke it
            failed = failed or [f"pytest exit {out.returncode}"]
    return {
        "mutation": name,
        "what": what,
        "result": "caught" if failed else "survived",
        "failed": failed,
        "s": round(time.perf_counter() - t0, 1),
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--only", nargs="+", choices=list(MUTATIONS), help="these mutations only")
    ap.add_argument("--json", type=Path, help="write the results here")
    args = ap.parse_args()
    names = args.only or list(MUTATIONS)
    rows = []
    t0 = time.perf_counter()
    for i, name in enumerate(names, 1):
        row = check(name)
        rows.append(row)
        eta = (time.perf_counter() - t0) / i * (len(names) - i)
        first = row["failed"][0] if row["failed"] else ""
        print(f"{name:>4}  {row['result']:<8} {row['what'][:60]:<60} {first}  (ETA {eta:.0f} s)")
    caught = sum(r["result"] == "caught" for r in rows)
    print(f"caught {caught} of {len(rows)}")
    if args.json:
        if args.only and args.json.exists():  # the other mutations' results are kept
            fresh = {r["mutation"]: r for r in rows}
            kept = json.loads(args.json.read_text())["mutations"]
            rows = [fresh.pop(r["mutation"], r) for r in kept if r["mutation"] in MUTATIONS]
            rows += list(fresh.values())
            caught = sum(r["result"] == "caught" for r in rows)
        write_json(
            args.json,
            {"tests": list(TESTS), "caught": caught, "total": len(rows), "mutations": rows},
        )


if __name__ == "__main__":
    main()
