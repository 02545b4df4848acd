"""Fault injection on run directories: kills, damaged files, NaN, two writers.

- ``kills``: ``--runs`` runs of 600 flat episodes, each SIGKILLed ``--kills``
  times at random moments (spread over the run by its progress: each kill
  after a random number of episodes and a random part of a second, seeded)
  and resumed;
  a kill *survived* when its run ends with records equal to an uninterrupted
  run's. ``corrupted_checkpoints``: checkpoints left unreadable by a kill.
- ``fuzz_cases`` / ``tracebacks`` / ``changed_files``: random damage (bit
  flips, truncation, inserted bytes, zeroed spans, emptied files) to the
  checkpoint, network, records and config of a finished run, each read back
  by resuming the run (or loading its network): a traceback is any error
  other than one clear ``ValueError`` line naming the file.
- ``silent_nan``: the non-finite inputs of :data:`gollum.faults.NAN_PROBES`
  that were not refused.
- ``concurrent_writers_refused``: a second ``gollum learn`` into a directory
  being written exits 2 naming the first one's PID.
- ``attacks``: what others send (:mod:`gollum.attacks`), each class with the
  cases tried and the ones that got through (goal 0): crafted controllers
  that ran code, writes outside the run directory through links, imports
  from ids in files, results lost to a second budget, silently misread
  configs and checkpoints, non-finite numbers in written JSON, ROS messages
  that killed the node or passed the joint limits (when ROS 1 is installed),
  and fuzzing of demonstrations, results files and settings
  (``--fuzz`` cases each; the settings get four times as many).
"""

from __future__ import annotations

import argparse
import functools
import tempfile
from pathlib import Path

import numpy as np

from gollum.atomic import write_json
from gollum.envs.conditions import Condition, Schedule
from gollum.experiments.backends import machine
from gollum.faults import (
    NAN_PROBES,
    READERS,
    cli,
    kill_and_resume,
    mutate,
    probe,
    random_damage,
    writing,
)
from gollum.learning.loop import RunConfig, learn


def kills(runs: int, per_run: int, tmp: Path) -> dict:
    """Kill-and-resume over several runs sharing one reference run."""
    config = RunConfig(Schedule.constant(Condition(), 600), seed=5)
    reference = tmp / "reference"
    learn(config, reference, progress=False)
    tried = survived = mid = corrupted = 0
    for i in range(runs):
        apart = config.schedule.episodes // (per_run + 1)  # kills spread over the whole run
        r = kill_and_resume(config, tmp / f"killed{i}", per_run, i, reference, apart)
        tried += r.tried
        mid += r.killed_mid_run
        corrupted += r.corrupted_checkpoints
        survived += r.tried if r.identical else 0
        print(f"  run {i}: {r}", flush=True)
    return {"tried": tried, "survived": survived, "mid_run": mid, "corrupted": corrupted}


def fuzz(cases_per_file: int, tmp: Path, seed: int = 0) -> dict:
    """Random damage to every kind of run file."""
    run = tmp / "finished"
    learn(RunConfig(Schedule.constant(Condition(), 8), seed=5), run, progress=False)
    rng = np.random.default_rng(seed)
    out = {"fuzz_cases": 0, "tracebacks": 0, "changed_files": 0, "loaded": 0, "examples": []}
    for target in READERS:
        for _ in range(cases_per_file):
            how = random_damage(rng)
            p = probe(run, tmp / "work", target, lambda data, how=how: mutate(data, *how))
            out["fuzz_cases"] += 1
            out["loaded"] += p.outcome == "loaded"
            out["changed_files"] += p.changed
            if p.outcome == "traceback":
                out["tracebacks"] += 1
                out["examples"].append(f"{target} {how[:3]}: {p.message[:200]}")
    return out


def silent_nan() -> list[str]:
    """Names of the NaN probes that were not refused."""
    silent = []
    for name, f in NAN_PROBES.items():
        try:
            f()
            silent.append(name)
        except (ValueError, FloatingPointError):
            pass
    return silent


def second_writer_refused(tmp: Path) -> bool:
    """Start a long ``gollum learn``; a second one of the same settings into
    its directory must exit 2 naming the first's PID (one of other settings
    is refused before it reaches the lock: docs/reliability.md)."""
    run = tmp / "shared"
    with writing(run) as pid:
        second = cli("learn", "--episodes", "400", "--out", str(run))
    return second.returncode == 2 and f"process {pid}" in second.stderr


def attacks(cases: int, tmp: Path) -> dict:
    """Every attack class of :mod:`gollum.attacks` (ROS only where installed)."""
    import shutil

    from gollum.attacks import ATTACKS, misread_runs

    run = tmp / "finished"  # made by fuzz()
    out = {}
    tallies = {"silently misread configs and checkpoints": lambda: misread_runs(run, tmp / "m")}
    for name, attack in ATTACKS.items():
        if name.startswith("ROS") and not shutil.which("roscore"):
            print(f"  {name}: not run (no roscore: make ros)", flush=True)
            continue
        n = 4 * cases if name == "fuzz: settings" else cases
        tallies[name] = functools.partial(attack, tmp / name.replace(" ", "_"), n)
    for name, run_attack in tallies.items():
        t = run_attack()
        out[name] = {"tried": t.tried, "through": t.through, "examples": t.examples}
        print(f"  {name}: {t.through} of {t.tried} got through", flush=True)
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", type=Path, help="write results here")
    parser.add_argument("--runs", type=int, default=10, help="killed runs")
    parser.add_argument("--kills", type=int, default=10, help="kills per run")
    parser.add_argument("--fuzz", type=int, default=300, help="cases per kind of file")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as d:
        tmp = Path(d)
        k = kills(args.runs, args.kills, tmp)
        f = fuzz(args.fuzz, tmp)
        nan = silent_nan()
        refused = second_writer_refused(tmp)
        received = attacks(args.fuzz, tmp)
    fuzzed = {k: v for k, v in received.items() if k.startswith("fuzz")}
    result = {
        "kills": {"tried": k["tried"], "survived": k["survived"], "mid_run": k["mid_run"]},
        "corrupted_checkpoints": k["corrupted"],
        "fuzz_cases": f["fuzz_cases"],
        "tracebacks": f["tracebacks"],
        "changed_files": f["changed_files"],
        "fuzz_loaded": f["loaded"],
        "traceback_examples": f["examples"],
        "silent_nan": len(nan),
        "silent_nan_probes": nan,
        "nan_probes": len(NAN_PROBES),
        "concurrent_writers_refused": refused,
        "attacks": received,
        "attacks_through": sum(v["through"] for v in received.values()),
        "received_fuzz_cases": sum(v["tried"] for v in fuzzed.values()),
        "received_fuzz_tracebacks": sum(v["through"] for v in fuzzed.values()),
        "machine": machine(),
    }
    print(
        f"kills survived {k['survived']}/{k['tried']} ({k['mid_run']} mid-run), "
        f"corrupted checkpoints {k['corrupted']}"
    )
    print(
        f"fuzz: {f['fuzz_cases']} cases, {f['tracebacks']} tracebacks, "
        f"{f['changed_files']} files changed, {f['loaded']} loaded"
    )
    print(f"silent NaN: {len(nan)} of {len(NAN_PROBES)}; second writer refused: {refused}")
    print(
        f"received files and messages: {result['attacks_through']} of "
        f"{sum(v['tried'] for v in received.values())} cases got through "
        f"({result['received_fuzz_cases']} fuzz cases, "
        f"{result['received_fuzz_tracebacks']} tracebacks)"
    )
    if args.json:
        write_json(args.json, result)


if __name__ == "__main__":
    main()
