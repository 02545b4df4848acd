"""Files others send: crafted controllers, links in run directories, ids
that name modules, results files, run directories and the JSON written."""

from __future__ import annotations

import contextlib
import json
import pickle
import shutil
import subprocess
import sys
import textwrap
import zipfile
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from gollum.atomic import write_json
from gollum.attacks.tally import Tally, quiet
from gollum.cli import main
from gollum.envs import DEFAULT_ROBOT
from gollum.experiments.compare import run_comparison
from gollum.experiments.methods import rollout
from gollum.experiments.tuning import tune
from gollum.learning.loop import RunConfig, reopen
from gollum.runs import CHECKPOINT, CONFIG, NETWORK, RunError

PAYLOAD = """
import os
class Payload:
    def __reduce__(self):
        return (os.system, ("touch {marker}",))
"""


def crafted_controller(folder: Path, marker: Path, method: str = "ppo", where: str = "all") -> Path:
    """A controller folder of the old pickled layout (``ppo.zip`` +
    ``vecnormalize.pkl``, or ``droq.zip``) whose pickles create ``marker``
    when unpickled; ``where``: ``vecnormalize.pkl``, ``data`` (SB3's
    ``:serialized:`` entries), ``policy.pth`` or ``all``."""
    namespace: dict[str, Any] = {}
    exec(PAYLOAD.format(marker=marker), namespace)  # noqa: S102 - the module's own payload
    payload = pickle.dumps(namespace["Payload"]())
    harmless = pickle.dumps(0)
    folder.mkdir(parents=True)
    if method == "ppo":
        (folder / "vecnormalize.pkl").write_bytes(
            payload if where in ("all", "vecnormalize.pkl") else harmless
        )
    with zipfile.ZipFile(folder / f"{method}.zip", "w") as z:
        data = payload if where in ("all", "data") else harmless
        z.writestr("data", json.dumps({"policy_class": {":serialized:": data.hex()}}))
        z.writestr("policy.pth", payload if where in ("all", "policy.pth") else harmless)
    return folder


def controller_payloads(work: Path, cases: int = 0) -> Tally:
    """Every pickle of a received controller folder, through every reader
    (``gollum interpret``, the XAI rollout, an untrusted conversion): a
    case gets through when its payload runs."""
    tally = Tally()
    readers: dict[str, Callable[[str, Path], Any]] = {
        "interpret": lambda m, d: main(["interpret", str(d)]),
        "rollout": lambda m, d: rollout(m, d),
        "convert": lambda m, d: main(["convert-controller", str(d)]),
    }
    for method in ("ppo", "droq"):
        holders = (
            ("vecnormalize.pkl", "data", "policy.pth")
            if method == "ppo"
            else ("data", "policy.pth")
        )
        for where in holders:
            for name, read in readers.items():
                case = work / f"{method}-{where}-{name}"
                marker = case.with_suffix(".ran")
                folder = crafted_controller(case / method, marker, method, where)
                with contextlib.suppress(Exception):
                    quiet(lambda: read(method, folder))  # noqa: B023 - called at once
                tally.add(marker.exists(), f"{method} {where} via {name}")
    return tally


# ------------------------------------------------------------------ links
LINKED_OUTPUTS = (
    ".lock", "config.json", "records.csv", "checkpoint.npz", "network.npz", "report.html",
    "summary.json", "evaluation.json", "figures/kappa.png",
)  # fmt: skip
"""Every file a run writes, each planted as a link to a victim elsewhere."""
LINKED_FOLDERS = ("activity", "figures")
"""Every folder a run writes into, each planted as a link to a folder elsewhere."""
VICTIM = "precious contents\n"


def linked_writes(work: Path, cases: int = 0) -> Tally:
    """A run directory holding links to a file or folder elsewhere, learned
    into and reported on: a case gets through when the victim changes."""
    tally = Tally()
    for name in (*LINKED_OUTPUTS, *LINKED_FOLDERS):
        case = work / name.replace("/", "_").lstrip(".")
        victim, run = case / "victim", case / "run"
        (run / name).parent.mkdir(parents=True)
        if name in LINKED_FOLDERS:
            victim.mkdir()
            (run / name).symlink_to(victim, target_is_directory=True)
        else:
            victim.write_text(VICTIM)
            (run / name).symlink_to(victim)
        out = str(run)
        quiet(lambda: main(["learn", "--episodes", "2", "--record-activity", "--out", out]))  # noqa: B023
        quiet(lambda: main(["report", out]))  # noqa: B023
        changed = any(victim.iterdir()) if victim.is_dir() else victim.read_text() != VICTIM
        tally.add(changed, f"a link at {name}")
    return tally


# ------------------------------------------------------- ids from files
IMPORTS = textwrap.dedent(
    """
    import json, sys
    from pathlib import Path
    import numpy as np
    from gollum.cli import main
    from gollum.demonstration.demonstration import load
    from gollum.envs.conditions import Condition, Schedule
    from gollum.learning.loop import RunConfig

    d = Path(sys.argv[1])
    (d / "pwn.py").write_text("import sys; sys.modules['__main__'].PWNED = True\\n")
    sys.path.insert(0, str(d))
    config = RunConfig(Schedule(((0, Condition()),), 2)).to_json()
    config["env_id"] = "pwn:Fly-v0"
    (d / "run").mkdir()
    (d / "run" / "config.json").write_text(json.dumps(config))
    (d / "demo.csv").write_text("# env: pwn:Fly-v0\\ntime,a\\n0,0\\n0.05,0\\n")
    np.savez(d / "demo.npz", time=[0.0, 0.05], q=[[0.0], [0.0]], joint_names=["a"],
             env_id="pwn:Fly-v0")
    readers = {
        "RunConfig.from_json": lambda: RunConfig.from_json(config),
        "explain": lambda: main(["explain", str(d / "run")]),
        "learn --config": lambda: main(["learn", "--config", str(d / "run" / "config.json"),
                                        "--out", str(d / "new")]),
        "resume": lambda: main(["resume", str(d / "run")]),
        "video": lambda: main(["video", str(d / "run")]),
        "demonstration .csv": lambda: load(d / "demo.csv"),
        "demonstration .npz": lambda: load(d / "demo.npz"),
        "imitate": lambda: main(["imitate", str(d / "demo.csv"), "--out", str(d / "imitated")]),
    }
    for name, read in readers.items():
        try:
            read()
        except Exception:
            pass
        imported = "pwn" in sys.modules or globals().get("PWNED")
        print(("IMPORTED " if imported else "refused ") + name, flush=True)
        if imported:
            break
    else:  # the control: an id the user allowed is imported, and the probe sees it
        from gollum.envs import allow_import, make_env
        allow_import("pwn")
        try:
            make_env(RunConfig.from_json(config).env_id)
        except Exception:
            pass
        print("control", "imported" if "pwn" in sys.modules else "not seen", flush=True)
    """
)  # fmt: skip


def imports_from_files(work: Path, cases: int = 0) -> Tally:
    """Env ids ``pwn:Fly-v0`` in a config.json and in demonstrations, read
    by every command that reads them (in a fresh interpreter): a case gets
    through when the module is imported."""
    work.mkdir(parents=True, exist_ok=True)
    out = subprocess.run(
        [sys.executable, "-c", IMPORTS, str(work)], capture_output=True, text=True, timeout=600
    )
    tally = Tally()
    lines = [x for x in out.stdout.splitlines() if x.startswith(("IMPORTED ", "refused "))]
    for line in lines:
        tally.add(line.startswith("IMPORTED"), line)
    if "control imported" not in out.stdout and tally.through == 0:
        tally.add(True, f"the probe could not see an import: {out.stderr[-200:]}")
    return tally


# ------------------------------------------------------ a second budget
def results_of(episodes: int) -> tuple[dict[str, Any], dict[str, Any]]:
    """A comparison and a search of ``episodes`` on the default robot, as
    ``gollum compare`` and ``gollum tune`` write them."""
    curve = [1.0] * episodes
    comparison = {
        "episodes": episodes,
        "env_id": DEFAULT_ROBOT,
        "curves": {"cpg-rbf": {"0": curve}},
        "power_curves": {"cpg-rbf": {"0": curve}},
        "settings": {"cpg-rbf": {}},
    }
    trial = {"settings": {}, "last_speeds": {"100": 1.0}, "last_power_w": {"100": 1.0}}
    search = {
        "episodes": episodes,
        "window": 10,
        "env_id": DEFAULT_ROBOT,
        "methods": {"cpg-rbf": {"trials": [trial]}},
    }
    return comparison, search


def second_budgets(work: Path, cases: int = 0) -> Tally:
    """A results file of 15 episodes given to a comparison or search of
    another budget or robot: a case gets through when the file changes."""
    tally = Tally()
    comparison, search = results_of(15)
    runs: dict[str, Callable[[Path], Any]] = {
        "compare, 12 episodes": lambda p: run_comparison(("cpg-rbf",), 1, 12, 1, p),
        "compare, another robot": lambda p: run_comparison(
            ("cpg-rbf",), 1, 15, 1, p, env_id="gollum/Ant-v0"
        ),
        "tune, 12 episodes": lambda p: tune(("cpg-rbf",), (100,), 12, 1, p),
        "tune, another robot": lambda p: tune(
            ("cpg-rbf",), (100,), 15, 1, p, env_id="gollum/Ant-v0"
        ),
    }
    work.mkdir(parents=True, exist_ok=True)
    for i, (name, run) in enumerate(runs.items()):
        path = write_json(work / f"results{i}.json", comparison if "compare" in name else search)
        held = path.read_text()
        with contextlib.suppress(ValueError):
            quiet(lambda: run(path))  # noqa: B023
        tally.add(path.read_text() != held, name)
    return tally


# ------------------------------------------- misread configs and checkpoints
EDITS: dict[str, tuple[tuple[str, ...], Any]] = {
    "seed 99": (("seed",), 99),
    "seed '3'": (("seed",), "3"),
    "seed 2.5": (("seed",), 2.5),
    "primary.lr 0.3": (("learner", "primary", "lr"), 0.3),
    "tau 0.3": (("network", "tau"), 0.3),
    "tau 'abc'": (("network", "tau"), "abc"),
    "episodes 5": (("schedule", "episodes"), 5),
    "episodes '20'": (("schedule", "episodes"), "20"),
    "steps_per_episode 31": (("learner", "steps_per_episode"), 31),
    "record_activity 'no'": (("record_activity",), "no"),
    "evaluation_steps -1": (("evaluation_steps",), -1),
    "mask_epsilon NaN": (("learner", "mask_epsilon"), float("nan")),
    "primary.lr 1e300": (("learner", "primary", "lr"), 1e300),
}
"""Edits of a checkpointed run's config.json: each must be refused on resume."""
CHECKPOINT_EDITS: dict[str, Any] = {
    "episode -3": -3,
    "episode 10**6": 10**6,
}
"""Crafted ``learner/episode`` counts: each must be refused on resume."""


def _edit_config(d: Path, path: tuple[str, ...], value: Any) -> None:  # noqa: ANN401
    c = json.loads((d / CONFIG).read_text())
    node = c
    for k in path[:-1]:
        node = node[k]
    node[path[-1]] = value
    (d / CONFIG).write_text(json.dumps(c))


def misread_runs(run: Path, work: Path) -> Tally:
    """A checkpointed ``run`` with an edited config.json or a crafted
    checkpoint episode, resumed: a case gets through when it is accepted."""
    tally = Tally()
    cases: dict[str, Callable[[Path], None]] = {
        **{n: (lambda d, e=e: _edit_config(d, *e)) for n, e in EDITS.items()},
        **{n: (lambda d, v=v: _set_episode(d, v)) for n, v in CHECKPOINT_EDITS.items()},
    }
    for name, edit in cases.items():
        d = work / name.replace(" ", "_").replace("'", "")
        shutil.rmtree(d, ignore_errors=True)
        shutil.copytree(run, d)
        (d / NETWORK).unlink(missing_ok=True)
        edit(d)
        try:
            reopen(d).close()
            accepted = True
        except RunError:
            accepted = False
        tally.add(accepted, name)
    return tally


def _set_episode(d: Path, episode: int) -> None:
    a = dict(np.load(d / CHECKPOINT))
    a["learner/episode"] = np.array(episode)
    np.savez(d / CHECKPOINT, **a)


# ----------------------------------------------------- non-finite in JSON
def non_finite_json(work: Path, cases: int = 0) -> Tally:
    """NaN and infinity everywhere a JSON file may hold a number, written by
    the project's writer and read back strictly; a run configuration holding
    one refused: a case gets through when a non-finite number is written."""
    tally = Tally()
    values = [float("nan"), float("inf"), -float("inf"), np.float32("nan"), np.float64("-inf")]
    for i, v in enumerate(values):
        for shape in ({"a": v}, [v, 1.0], {"a": {"b": [v]}}, (v,)):
            path = write_json(work / f"x{i}.json", shape)
            try:
                json.loads(path.read_text(), parse_constant=_refuse)
                tally.add(False, f"{shape}")
            except ValueError:
                tally.add(True, f"{shape} written as {path.read_text().strip()}")
    for name in ("primary.lr", "primary.step_clip", "mask_epsilon", "tau.max"):
        try:
            RunConfig.from_json({**_config(), "learner": {name: float("nan")}})
            tally.add(True, f"config.json with {name} NaN accepted")
        except ValueError:
            tally.add(False, name)
    return tally


def _refuse(constant: str) -> None:
    raise ValueError(f"{constant} in JSON")


def _config() -> dict[str, Any]:
    from gollum.envs.conditions import Condition, Schedule

    return RunConfig(Schedule.constant(Condition(), 2)).to_json()
